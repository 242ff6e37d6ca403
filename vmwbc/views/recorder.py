"""Record a run in Rerun: the robot, its tasks and every control step, to watch and to replay.

A :class:`Recorder` is a :class:`~vmwbc.runs.runner.RunObserver` that writes a run into a
``rerun.RecordingStream`` made by :mod:`vmwbc.views.sinks` (a file, a spawned viewer or a served
web viewer), with the layout of :func:`vmwbc.views.blueprint.blueprint`.

The module is one idea, a run into Rerun, and about 400 lines because the entity table below is
written once in the :class:`Recorder` (its static scene, its per-step buffers and their columns)
and the helpers that make its columns fast (:class:`RevoluteJointColumns`) sit beside it.

What is logged where (entity paths)::

    /robot                                 the iCub: URDF visual meshes (rr.urdf), static
    /robot/tf_static                       the URDF's fixed transforms, static
    /robot/base                            the waist (URDF root) pose, from q[:7], per step
    /robot/joints/{joint}                  each joint's transform, per step
    /world/ground                          the ground plane, static
    /world/support_polygon                 the feet's polygon of support at q0, static
    /world/cop                             the measured CoP (point on the ground), per step
    /world/contacts/{sole}                 each sole's contact force (arrow at its CoP), per step
    /tasks/{hand}/waypoints                the waypoints (spheres), static
    /tasks/{hand}/goal                     the goal: a translucent 3 cm sphere, static
    /tasks/{hand}/path                     the desired path, coloured by variance, static
    /tasks/{hand}/variance_tube            ellipsoids of radii σ per DoF along the path (Fig. 1)
    /tasks/{hand}/position, /reference     the hand and its current reference, per step
    /plots/weights/{hand}/{x,y,z}          the task's per-DoF weights (diagonal of W), per step
    /plots/errors/{hand}/{x,y,z}           the position error r_des − p, m, per step
    /plots/distance_to_goal/{hand}         distance from the hand to its goal, m, per step
    /plots/joints/{joint}[/lower|/upper]   the left arm's joints and their limits, rad, per step
    /plots/cop/{measured,commanded}/{x,y}  the CoP, m, per step
    /plots/qp/solve_time_ms, /plots/qp/status   solve time and 1 = solved / 0 = fallback
    /plots/levels/{level}                  a strict run's level errors (NaN where a step failed
                                           above the level), per step; {level} is the level's
                                           name with _ for spaces (posture_and_regularisation)
    /events                                TextLog: task deactivated, QP fallback, fall, end

The URDF's links are named transform frames (``root_link``, ``l_upper_arm``…); the base pose
parents ``root_link`` to :data:`WORLD_FRAME`, the frame of everything under ``/world`` and
``/tasks``. The commanded CoP is NaN at a step where the QP commands no normal force.

Per-step data go on two timelines: ``sim_time`` (a duration, s) and ``step`` (the control step
index). Steps are not logged one ``rr.log`` call at a time: :meth:`Recorder.step` copies the
step's numbers into numpy buffers, and every ``chunk_steps`` steps (and in
:meth:`Recorder.finish`) the buffers go out as columns (``send_columns``), which keeps the cost of
recording small beside the control loop's.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import rerun as rr

from vmwbc.files import OutputError
from vmwbc.frames import FREE_FLYER_NQ, LEFT_ARM_JOINTS, SOLES
from vmwbc.model.support import support_polygon
from vmwbc.runs.control_loop import ControlStep
from vmwbc.runs.monitor import StepSample
from vmwbc.runs.runner import RunEvent, RunSetup
from vmwbc.views.blueprint import (
    AXIS_COLORS,
    HAND_COLORS,
    blueprint,
    level_entity,
    variance_colors,
)
from vmwbc.views.sinks import close_recording
from vmwbc.wbc.cascade import StrictWholeBodyQP
from vmwbc.wbc.tasks import HandPositionTask

AXES = ("x", "y", "z")

ROBOT_ENTITY = "/robot"
WORLD_FRAME = "tf#/world"
"""The frame of the 3D scene: the implicit frame of ``/world``, identical to the root's."""
GOAL_RADIUS_M = 0.03
FORCE_SCALE_M_PER_N = 0.001
"""Arrow length per newton of contact force (the iCub's 324 N make two arrows of ~16 cm)."""
TUBE_STRIDE = 5
"""One ellipsoid of the variance tube every this many path samples (every 50 ms of the path)."""


#: The TextLog level of each event severity.
EVENT_LEVELS = {"info": "INFO", "warning": "WARN", "error": "ERROR"}


def quaternion_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The Hamilton products :math:`a b` of unit quaternions stored ``(x, y, z, w)``, row by row."""
    (ax, ay, az, aw), (bx, by, bz, bw) = np.moveaxis(a, -1, 0), np.moveaxis(b, -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


class RevoluteJointColumns:
    r"""The transforms of one revolute URDF joint at many angles, as columns for ``send_columns``.

    A revolute joint puts its child link at :math:`T = T_{origin}\, \mathrm{Rot}(a, \theta)`:
    the fixed origin (``xyz``, ``rpy``) of the URDF, then a rotation by :math:`\theta` about its
    axis :math:`a`. This is what ``UrdfJoint.compute_transform_columns`` returns, computed with
    numpy: rerun's version converts its result through Python lists, which made it the largest
    cost of a recording (≈ 90 µs per control step for the 32 joints, against ≈ 10 µs here).
    ``tests/test_recording.py`` checks that both agree.

    Args:
        joint: a revolute joint of an ``rr.urdf.UrdfTree``.
    """

    def __init__(self, joint: rr.urdf.UrdfJoint) -> None:
        self.name = joint.name
        self.parent, self.child = joint.parent_link, joint.child_link
        self.translation = np.asarray(joint.origin_xyz, dtype=float)
        self.origin = pin.Quaternion(pin.rpy.rpyToMatrix(*joint.origin_rpy)).coeffs().copy()
        axis = np.asarray(joint.axis, dtype=float)
        self.axis = axis / np.linalg.norm(axis)

    def columns(self, angles: np.ndarray) -> rr.ComponentColumnList:
        """``Transform3D`` columns of the joint at ``angles`` (rad), one row per angle."""
        n, half = len(angles), 0.5 * np.asarray(angles, dtype=float)[:, None]
        rotation = np.hstack([np.sin(half) * self.axis, np.cos(half)])
        return rr.Transform3D.columns(
            translation=np.broadcast_to(self.translation, (n, 3)),
            quaternion=quaternion_product(np.broadcast_to(self.origin, (n, 4)), rotation),
            parent_frame=[self.parent] * n, child_frame=[self.child] * n)


def sole_contact_arrows(step: ControlStep) -> tuple[np.ndarray, np.ndarray]:
    r"""Each sole's contact force in the world and the point it acts at (the sole's CoP).

    The QP's wrench :math:`w_e` holds, per sole, :math:`[f; m]` in the sole frame about its
    origin; the sole's CoP is :math:`(-m_y/f_z,\ m_x/f_z, 0)` in that frame.

    Returns:
        (origins, vectors), each (2, 3), in :data:`SOLES` order; a sole without normal force
        gets its origin and a zero vector.
    """
    origins, vectors, wrench = np.zeros((2, 3)), np.zeros((2, 3)), step.solution.wrench
    for k, sole in enumerate(SOLES):
        placement = step.state.frames[sole].placement
        force, moment = wrench[6 * k:6 * k + 3], wrench[6 * k + 3:6 * k + 6]
        local = (np.array([-moment[1] / force[2], moment[0] / force[2], 0.0])
                 if force[2] > 1e-6 else np.zeros(3))
        origins[k] = placement.rotation @ local + placement.translation
        vectors[k] = placement.rotation @ force
    return origins, vectors


class Recorder:
    """Records a run into a Rerun stream (see the module docstring for what goes where).

    Args:
        stream: where the recording goes (:mod:`vmwbc.views.sinks`: a file, a viewer…).
        chunk_steps: how many control steps are buffered before they are sent as columns (2000,
            10 s at 200 Hz: few, large chunks, which the viewer loads fastest).
    """

    def __init__(self, stream: rr.RecordingStream, chunk_steps: int = 2000) -> None:
        self.stream = stream
        self.chunk_steps = int(chunk_steps)
        self.steps = 0
        self.finished = False
        self.path: Path | None = None
        self.error: OutputError | None = None
        self._setup: RunSetup | None = None
        self._buffers: dict[str, np.ndarray] = {}
        self._rows = 0
        self._last_event_t = 0.0
        self._levels: list[str] = []

    # ---- the RunObserver protocol ----------------------------------------------------------

    def start(self, setup: RunSetup) -> None:
        """Log the static scene, the robot and the tasks' geometry, and send the blueprint."""
        self._setup = setup
        if isinstance(setup.controller, StrictWholeBodyQP):
            self._levels = [level.name for level in setup.controller.hierarchy.levels]
        stream = self.stream
        stream.send_blueprint(blueprint([task.name for task in setup.hand_tasks],
                                        LEFT_ARM_JOINTS, self._levels))
        self._log_robot(setup)
        self._log_world(setup)
        for k, task in enumerate(setup.hand_tasks):
            self._log_task(task, HAND_COLORS[k % len(HAND_COLORS)])
        self._log_series_styles(setup)
        self._allocate(setup)

    def step(self, sample: StepSample, step: ControlStep) -> None:
        """Copy one control step's values into the buffers (sent every ``chunk_steps`` steps)."""
        row, buffers = self._rows, self._buffers
        buffers["step"][row] = sample.index
        buffers["t"][row] = sample.t
        buffers["q"][row] = sample.q
        for name, hand in sample.hands.items():
            buffers[f"{name}/position"][row] = hand.position
            buffers[f"{name}/reference"][row] = hand.reference
            buffers[f"{name}/weights"][row] = hand.weights
            buffers[f"{name}/error"][row] = hand.error
            buffers[f"{name}/distance"][row] = hand.distance_to_goal
        buffers["cop/measured"][row] = sample.measured_cop
        buffers["cop/commanded"][row] = sample.commanded_cop
        buffers["contacts/origins"][row], buffers["contacts/vectors"][row] = (
            sole_contact_arrows(step))
        buffers["qp/solve_time_ms"][row] = sample.solve_time_s * 1e3
        buffers["qp/status"][row] = float(sample.qp_success)
        if self._levels:
            buffers["levels"][row] = [level.error for level in sample.levels]
        self._rows += 1
        self.steps += 1
        if self._rows == self.chunk_steps:
            self._send_buffered_steps()

    def event(self, event: RunEvent) -> None:
        """Log an event of the run as a text log entry at its time, at its severity's level."""
        self._last_event_t = event.t
        self.stream.send_columns(
            "/events", indexes=self._times(np.array([max(self.steps - 1, 0)]), np.array([event.t])),
            columns=rr.TextLog.columns(text=[event.text], level=[EVENT_LEVELS[event.severity]]))

    def finish(self, metrics: dict[str, object]) -> None:
        """Send the buffered steps, then flush and close the stream (a file moves into place).

        Called from the runner's ``finally``: if an exception is stopping the run, a last event
        names it. A file that could not be written does not raise here, where it would stop the
        run's metrics from being returned: :attr:`error` holds the :class:`OutputError`, and
        :attr:`path` stays ``None``.
        """
        if self.finished:
            return
        self.finished = True
        if self._setup is not None:
            self._send_buffered_steps()
        error = sys.exc_info()[1]
        if error is not None and not isinstance(error, KeyboardInterrupt):
            self.event(RunEvent(self._last_event_t,
                                f"run stopped by an error: {type(error).__name__}: {error}",
                                "error"))
        try:
            self.path = close_recording(self.stream)
        except OutputError as error:
            self.error = error

    # ---- static data ------------------------------------------------------------------------

    def _log_robot(self, setup: RunSetup) -> None:
        """The URDF's visual meshes and fixed transforms (collision meshes left out)."""
        self._tree = rr.urdf.UrdfTree.from_file_path(
            setup.robot.urdf_path, entity_path_prefix=ROBOT_ENTITY.lstrip("/"),
            static_transform_entity_path=f"{ROBOT_ENTITY}/tf_static")
        self._joints = [RevoluteJointColumns(self._tree.get_joint_by_name(name))
                        for name in setup.robot.joint_names]
        self._root_frame = self._tree.root_link().name
        chunks = self._tree.stream().drop(
            content=f"{ROBOT_ENTITY}/{self._tree.name}/collision_geometries/**")
        self.stream.send_chunks(chunks)

    def _log_world(self, setup: RunSetup) -> None:
        """The ground and the polygon of support of the feet at ``q0``."""
        log = self.stream.log
        log("/world/ground", rr.Boxes3D(centers=[[0.0, 0.0, -0.005]],
                                        half_sizes=[[1.0, 1.0, 0.005]],
                                        colors=[(200, 200, 200, 255)], fill_mode="solid"),
            static=True)
        hull = support_polygon(setup.robot.sole_corners,
                               {sole: setup.robot.frame_placement(setup.q0, sole)
                                for sole in SOLES})
        outline = np.column_stack([np.vstack([hull, hull[:1]]), np.full(len(hull) + 1, 1e-3)])
        log("/world/support_polygon", rr.LineStrips3D([outline], colors=[(20, 20, 20)],
                                                      radii=[0.002]), static=True)

    def _log_task(self, task: HandPositionTask, color: tuple[int, int, int]) -> None:
        """A hand task's waypoints, goal, path coloured by variance and variance tube."""
        trajectory, prefix, log = task.trajectory, f"/tasks/{task.name}", self.stream.log
        log(f"{prefix}/waypoints", rr.Points3D(trajectory.waypoints, radii=0.012,
                                               colors=[color]), static=True)
        log(f"{prefix}/goal", rr.Ellipsoids3D(centers=[trajectory.goal],
                                              half_sizes=[[GOAL_RADIUS_M] * 3],
                                              colors=[(*color, 70)], fill_mode="solid"),
            static=True)
        path, variance = trajectory.path, trajectory.variance_profile
        colors = variance_colors(0.5 * (variance[:-1] + variance[1:]), trajectory.max_variance)
        log(f"{prefix}/path", rr.LineStrips3D(np.stack([path[:-1], path[1:]], axis=1),
                                              colors=colors, radii=0.003), static=True)
        tube = slice(None, None, TUBE_STRIDE)
        log(f"{prefix}/variance_tube", rr.Ellipsoids3D(
            centers=path[tube], half_sizes=np.sqrt(np.maximum(variance[tube], 0.0)) + 1e-4,
            colors=[(*color, 25)], fill_mode="solid"), static=True)

    def _log_series_styles(self, setup: RunSetup) -> None:
        """Names and colours of the time series (static, one per plotted entity)."""
        log = self.stream.log
        for k, task in enumerate(setup.hand_tasks):
            for kind in ("weights", "errors"):
                for axis in AXES:
                    log(f"/plots/{kind}/{task.name}/{axis}", rr.SeriesLines(
                        names=f"{task.name} {axis}", colors=AXIS_COLORS[axis],
                        widths=2.0 if k == 0 else 1.0), static=True)
            log(f"/plots/distance_to_goal/{task.name}", rr.SeriesLines(
                names=task.name, colors=HAND_COLORS[k % len(HAND_COLORS)]), static=True)
        for joint in LEFT_ARM_JOINTS:
            log(f"/plots/joints/{joint}", rr.SeriesLines(names=joint, colors=(30, 30, 30)),
                static=True)
            for limit in ("lower", "upper"):
                log(f"/plots/joints/{joint}/{limit}", rr.SeriesLines(
                    names=f"{limit} limit", colors=(200, 60, 60), widths=1.0), static=True)
        for which, color in (("measured", (30, 30, 30)), ("commanded", (230, 120, 0))):
            for axis in ("x", "y"):
                log(f"/plots/cop/{which}/{axis}", rr.SeriesLines(
                    names=f"{which} {axis}", colors=color), static=True)
        log("/plots/qp/solve_time_ms", rr.SeriesLines(names="solve time"), static=True)
        log("/plots/qp/status", rr.SeriesPoints(names="solved (1) / fallback (0)"), static=True)
        for k, name in enumerate(self._levels):
            log(level_entity(name), rr.SeriesLines(names=name, colors=HAND_COLORS[
                k % len(HAND_COLORS)]), static=True)

    # ---- per-step columns -------------------------------------------------------------------

    def _allocate(self, setup: RunSetup) -> None:
        """One buffer of ``chunk_steps`` rows per logged quantity."""
        n = self.chunk_steps
        shapes: dict[str, tuple[int, ...]] = {
            "step": (), "t": (), "q": (setup.robot.nq,), "cop/measured": (2,),
            "cop/commanded": (2,), "contacts/origins": (2, 3), "contacts/vectors": (2, 3),
            "qp/solve_time_ms": (), "qp/status": ()}
        if self._levels:
            shapes["levels"] = (len(self._levels),)
        for task in setup.hand_tasks:
            shapes |= {f"{task.name}/position": (3,), f"{task.name}/reference": (3,),
                       f"{task.name}/weights": (3,), f"{task.name}/error": (3,),
                       f"{task.name}/distance": ()}
        self._buffers = {name: np.zeros((n, *shape)) for name, shape in shapes.items()}
        self._buffers["step"] = np.zeros(n, dtype=np.int64)

    @staticmethod
    def _times(steps: np.ndarray, t: np.ndarray) -> list[rr.TimeColumn]:
        """The ``step`` and ``sim_time`` index columns."""
        return [rr.TimeColumn("step", sequence=steps), rr.TimeColumn("sim_time", duration=t)]

    def _send_buffered_steps(self) -> None:
        """Send the buffered rows as columns, one ``send_columns`` per entity."""
        n = self._rows
        if n == 0:
            return
        self._rows = 0
        # Copies: rerun may keep a reference to an array it is sent (a time column is not
        # copied), and the buffers are overwritten by the next steps.
        b = {name: values[:n].copy() for name, values in self._buffers.items()}
        times = self._times(b["step"], b["t"])
        send = self.stream.send_columns
        q = b["q"]

        send(f"{ROBOT_ENTITY}/base", times, rr.Transform3D.columns(
            translation=q[:, :3], quaternion=q[:, 3:FREE_FLYER_NQ], parent_frame=[WORLD_FRAME] * n,
            child_frame=[self._root_frame] * n))
        for k, joint in enumerate(self._joints):
            send(f"{ROBOT_ENTITY}/joints/{joint.name}", times,
                 joint.columns(q[:, FREE_FLYER_NQ + k]))

        for task in self._setup.hand_tasks:
            name = task.name
            send(f"/tasks/{name}/position", times, rr.Points3D.columns(
                positions=b[f"{name}/position"], radii=np.full(n, 0.015)))
            send(f"/tasks/{name}/reference", times, rr.Points3D.columns(
                positions=b[f"{name}/reference"], radii=np.full(n, 0.01)))
            for i, axis in enumerate(AXES):
                send(f"/plots/weights/{name}/{axis}", times,
                     rr.Scalars.columns(scalars=b[f"{name}/weights"][:, i]))
                send(f"/plots/errors/{name}/{axis}", times,
                     rr.Scalars.columns(scalars=b[f"{name}/error"][:, i]))
            send(f"/plots/distance_to_goal/{name}", times,
                 rr.Scalars.columns(scalars=b[f"{name}/distance"]))

        robot = self._setup.robot
        for joint in LEFT_ARM_JOINTS:
            k = robot.joint_names.index(joint)
            send(f"/plots/joints/{joint}", times,
                 rr.Scalars.columns(scalars=q[:, FREE_FLYER_NQ + k]))
            send(f"/plots/joints/{joint}/lower", times,
                 rr.Scalars.columns(scalars=np.full(n, robot.position_lower[k])))
            send(f"/plots/joints/{joint}/upper", times,
                 rr.Scalars.columns(scalars=np.full(n, robot.position_upper[k])))

        for which in ("measured", "commanded"):
            for i, axis in enumerate(("x", "y")):
                send(f"/plots/cop/{which}/{axis}", times,
                     rr.Scalars.columns(scalars=b[f"cop/{which}"][:, i]))
        measured = b["cop/measured"]
        send("/world/cop", times, rr.Points3D.columns(
            positions=np.column_stack([measured, np.full(n, 2e-3)]), radii=np.full(n, 0.01),
            colors=np.tile(np.array([[20, 20, 20, 255]], dtype=np.uint8), (n, 1))))
        for k, sole in enumerate(SOLES):
            send(f"/world/contacts/{sole}", times, rr.Arrows3D.columns(
                origins=b["contacts/origins"][:, k],
                vectors=b["contacts/vectors"][:, k] * FORCE_SCALE_M_PER_N,
                colors=np.tile(np.array([[230, 120, 0, 255]], dtype=np.uint8), (n, 1))))

        send("/plots/qp/solve_time_ms", times, rr.Scalars.columns(scalars=b["qp/solve_time_ms"]))
        send("/plots/qp/status", times, rr.Scalars.columns(scalars=b["qp/status"]))
        for k, name in enumerate(self._levels):
            send(level_entity(name), times, rr.Scalars.columns(scalars=b["levels"][:, k]))
