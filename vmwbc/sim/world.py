"""The PyBullet world: the iCub standing on flat ground, driven by joint torques alone (§III).

The paper runs its scenarios in the XDE simulator; this module stands in for it with PyBullet.
The world speaks Pinocchio's conventions only, so that a controller written against
:class:`vmwbc.model.robot.Robot` never sees PyBullet's:

- joints are matched by name and every vector is in :attr:`Robot.joint_names` order;
- the base pose is the pose of the waist *link frame* (PyBullet tracks its inertial frame);
- the base velocity is the linear velocity of the waist origin and the angular velocity,
  both expressed in the waist frame (PyBullet gives the inertial-frame origin's velocity and
  the angular velocity in world axes);
- quaternions are ``(x, y, z, w)`` in both.

The simulated body is the lumped URDF of :class:`Robot` (one link per moving body), with
PyBullet's default link damping turned off, so that its rigid-body dynamics are Pinocchio's.
Joint limits are enforced by PyBullet, torque limits by :meth:`World.apply_torques`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from vmwbc.errors import check_positive
from vmwbc.frames import FREE_FLYER_NQ, FREE_FLYER_NV, GRAVITY, SOLES
from vmwbc.model.robot import Robot, as_sized_vector, load_posture
from vmwbc.model.support import convex_hull
from vmwbc.sim.quiet import silenced_c_output

with silenced_c_output():  # pybullet prints its build time from C when it is imported
    import pybullet as p

#: The physics step, s (1 kHz).
TIME_STEP = 1e-3

class AppliedTorques(NamedTuple):
    """The joint torques sent to the simulator after clipping to the effort limits.

    Attributes:
        tau: the torques applied, N·m, shape (32,), in joint order.
        clipped: names of the joints whose requested torque exceeded its limit.
    """

    tau: np.ndarray
    clipped: tuple[str, ...]


class FootContact(NamedTuple):
    """What the ground does to one foot, measured from PyBullet's contact points.

    Each contact point ``i`` at ``p_i`` (on the ground) carries the force
    ``f_i = λ_i n + μ1_i t1_i + μ2_i t2_i`` on the foot: normal force ``λ_i`` along the ground
    normal ``n`` and two friction components. The foot's contact wrench about the sole frame
    origin ``o`` and its centre of pressure are

    .. math::

        f = \\sum_i f_i, \\qquad m = \\sum_i (p_i - o) \\times f_i, \\qquad
        p_{CoP} = \\frac{\\sum_i λ_i p_i}{\\sum_i λ_i}.

    Attributes:
        force: ``f``, N, in world axes, shape (3,).
        moment: ``m``, N·m, in world axes, about the sole frame origin, shape (3,).
        center_of_pressure: ``p_CoP`` in the world, shape (3,); NaN when the foot is in the air.
        points: the contact points ``p_i`` in the world, shape (K, 3).
        normal_forces: the normal forces ``λ_i``, N, shape (K,).
    """

    force: np.ndarray
    moment: np.ndarray
    center_of_pressure: np.ndarray
    points: np.ndarray
    normal_forces: np.ndarray


class World:
    """A PyBullet world with the iCub standing on a ground plane, under torque control.

    Gravity is ``−9.81 m/s²`` along z; each :meth:`step` advances ``time_step`` seconds.
    The robot starts (and :meth:`reset` returns it) at rest in ``posture``, its soles flat on
    the ground (:meth:`Robot.standing_configuration`). The default velocity motors of PyBullet
    are disabled, so the torques of :meth:`apply_torques` alone drive the joints.

    Args:
        robot: the model whose lumped URDF is simulated.
        posture: joint name -> radians; the ``standing`` posture of ``data/postures`` if None.
        gui: open PyBullet's viewer instead of running headless (DIRECT mode).
        fixed_base: weld the waist to the world (for tests of the joint dynamics only).
        time_step: physics step, s.
        friction: Coulomb friction coefficient μ between the soles and the ground (PyBullet
            multiplies the coefficients of the two bodies; the ground's is 1).
        feet_only_contact: only the feet collide with the ground (the default, twice as fast);
            ``False`` lets every link hit it, to watch a fall to the end.
    """

    def __init__(
        self,
        robot: Robot,
        posture: Mapping[str, float] | None = None,
        *,
        gui: bool = False,
        fixed_base: bool = False,
        time_step: float = TIME_STEP,
        friction: float = 1.0,
        feet_only_contact: bool = True,
    ) -> None:
        self.robot = robot
        self.time_step = check_positive("time_step", time_step)
        friction = check_positive("friction", friction)
        self.standing_configuration = robot.standing_configuration(
            load_posture() if posture is None else posture
        )
        with silenced_c_output():
            self.client = p.connect(p.GUI if gui else p.DIRECT)
            self.body = p.loadURDF(
                str(robot.soles_urdf_path if feet_only_contact and not gui
                    else robot.simulation_urdf_path),
                useFixedBase=fixed_base,
                flags=p.URDF_USE_INERTIA_FROM_FILE,
                physicsClientId=self.client,
            )
        p.setGravity(0.0, 0.0, -GRAVITY, physicsClientId=self.client)
        p.setTimeStep(self.time_step, physicsClientId=self.client)
        plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=self.client)
        self.ground = p.createMultiBody(
            baseMass=0.0, baseCollisionShapeIndex=plane, physicsClientId=self.client
        )
        p.changeDynamics(self.ground, -1, lateralFriction=1.0, physicsClientId=self.client)

        bullet_joints = {
            p.getJointInfo(self.body, index, physicsClientId=self.client)[1].decode(): index
            for index in range(p.getNumJoints(self.body, physicsClientId=self.client))
        }
        self._joints = [bullet_joints[name] for name in robot.joint_names]
        self._frame_links = {
            frame: _bullet_link(robot, frame_id, bullet_joints)
            for frame, frame_id in robot.frame_ids.items()
        }
        for link in [-1, *self._joints]:
            p.changeDynamics(
                self.body,
                link,
                linearDamping=0.0,
                angularDamping=0.0,
                jointDamping=0.0,
                physicsClientId=self.client,
            )
        for sole in SOLES:
            p.changeDynamics(
                self.body,
                self._frame_links[sole],
                lateralFriction=friction,
                physicsClientId=self.client,
            )
        # Only the feet touch the ground (by default): a run stops when a foot tilts 5°, long
        # before any other link could reach the ground. Headless, the other links have no
        # geometry at all (Robot.soles_urdf_path), which makes every physics step cheaper; in the
        # viewer the robot must be seen, and their collisions with the ground are filtered out.
        self._feet_links = {self._frame_links[sole] for sole in SOLES}
        for link in [-1, *self._joints] if feet_only_contact and gui else []:
            if link not in self._feet_links:
                p.setCollisionFilterPair(self.body, self.ground, link, -1, enableCollision=0,
                                         physicsClientId=self.client)
        p.setJointMotorControlArray(
            self.body,
            self._joints,
            p.VELOCITY_CONTROL,
            forces=np.zeros(robot.na),
            physicsClientId=self.client,
        )

        # Pose of the waist's inertial frame (centre of mass, principal axes) in its link frame.
        inertial = p.getDynamicsInfo(self.body, -1, physicsClientId=self.client)
        self._com_in_base = np.array(inertial[3])
        self._com_axes_in_base = pin.Quaternion(np.array(inertial[4]))
        self._joint_name_array = np.array(robot.joint_names)
        self.time = 0.0
        self.reset()

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Disconnect from the PyBullet server."""
        if p.isConnected(self.client):
            p.disconnect(self.client)

    def reset(self) -> None:
        """Return to the standing configuration at rest, at time 0, with no torque commanded."""
        self.set_state(self.standing_configuration, np.zeros(self.robot.nv))
        self._held_torques = np.zeros(self.robot.na)
        self.time = 0.0

    def step(self) -> None:
        """Advance the physics by one time step under the torques last commanded.

        PyBullet forgets a torque command after each step; the world holds the last one
        (a zero-order hold, as a real drive does between two commands) and sends it again.
        """
        p.setJointMotorControlArray(self.body, self._joints, p.TORQUE_CONTROL,
                                    forces=self._held_torques, physicsClientId=self.client)
        p.stepSimulation(physicsClientId=self.client)
        self.time += self.time_step

    def apply_torques(self, tau: np.ndarray) -> AppliedTorques:
        """Command joint torques, clipped to the URDF effort limits, held until the next command.

        Args:
            tau: joint torques, N·m, shape (32,), in :attr:`Robot.joint_names` order.
        """
        tau = self.robot.as_torques(tau)
        limit = self.robot.effort_limit
        self._held_torques = np.minimum(np.maximum(tau, -limit), limit)
        clipped = tuple(self._joint_name_array[self._held_torques != tau])
        return AppliedTorques(self._held_torques, clipped)

    def apply_external_force(self, frame: str, force: np.ndarray) -> None:
        """Push the operational frame ``frame`` with ``force`` (N, world axes) during the next step.

        The force acts at the frame's origin; like torques, it lasts one step.
        """
        self.robot.frame_id(frame)  # refuses an unknown frame, listing the known ones
        force = as_sized_vector("force", force, 3, "a force in world axes, N")
        p.applyExternalForce(
            self.body,
            self._frame_links[frame],
            force,
            self._frame_placement(frame).translation,
            p.WORLD_FRAME,
            physicsClientId=self.client,
        )

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """The robot's configuration and velocity in Pinocchio's convention.

        With ``c`` and ``R_c`` the waist's centre of mass and principal axes in its link frame,
        PyBullet's inertial-frame pose ``(p_I, R_I)`` and velocity ``(v_I, ω)`` (world axes)
        give the link frame pose ``R = R_I R_cᵀ``, ``p = p_I − R c`` and the velocity of its
        origin ``v_o = v_I + ω × (p − p_I)``; Pinocchio wants ``v_b = Rᵀ v_o`` and ``ω_b = Rᵀ ω``.

        Returns:
            ``q`` of shape (39,) and ``v`` of shape (38,) (see :class:`Robot`).
        """
        com_position, com_orientation = p.getBasePositionAndOrientation(
            self.body, physicsClientId=self.client
        )
        com_velocity, angular_velocity = p.getBaseVelocity(self.body, physicsClientId=self.client)
        joints = p.getJointStates(self.body, self._joints, physicsClientId=self.client)
        orientation = (
            pin.Quaternion(np.array(com_orientation)) * self._com_axes_in_base.conjugate()
        ).normalized()
        rotation = orientation.toRotationMatrix()
        com_offset = rotation @ self._com_in_base
        omega = np.array(angular_velocity)
        q = np.empty(self.robot.nq)
        v = np.empty(self.robot.nv)
        q[:3] = np.array(com_position) - com_offset
        q[3:7] = orientation.coeffs()
        q[FREE_FLYER_NQ:] = [joint[0] for joint in joints]
        v[:3] = rotation.T @ (np.array(com_velocity) - pin.skew(omega) @ com_offset)
        v[3:6] = rotation.T @ omega
        v[FREE_FLYER_NV:] = [joint[1] for joint in joints]
        return q, v

    def set_state(self, q: np.ndarray, v: np.ndarray) -> None:
        """Put the robot at configuration ``q`` with velocity ``v`` (Pinocchio's convention).

        The inverse of :meth:`state`: ``p_I = p + R c``, ``R_I = R R_c``, ``ω = R ω_b``,
        ``v_I = R v_b + ω × R c``. The quaternion of ``q`` is normalised first.
        """
        q = self.robot.as_configuration(q)
        v = self.robot.as_velocity(v)
        orientation = pin.Quaternion(q[3:7]).normalized()
        rotation = orientation.toRotationMatrix()
        com_offset = rotation @ self._com_in_base
        omega = rotation @ v[3:6]
        p.resetBasePositionAndOrientation(
            self.body,
            q[:3] + com_offset,
            (orientation * self._com_axes_in_base).coeffs(),
            physicsClientId=self.client,
        )
        p.resetBaseVelocity(
            self.body,
            rotation @ v[:3] + np.cross(omega, com_offset),
            omega,
            physicsClientId=self.client,
        )
        p.resetJointStatesMultiDof(
            self.body, self._joints, q[FREE_FLYER_NQ:, None], v[FREE_FLYER_NV:, None],
            physicsClientId=self.client,
        )

    def foot_contacts(self) -> dict[str, FootContact]:
        """The contact wrench and centre of pressure of each foot (see :class:`FootContact`)."""
        return {sole: self._foot_contact(sole) for sole in SOLES}

    def center_of_pressure(self) -> np.ndarray:
        """The centre of pressure of both feet together, in the world, shape (3,).

        The normal-force-weighted mean of all foot contact points: the point of the ground
        where the ZMP balancing task of §III-C wants it; NaN when neither foot touches.
        """
        feet = self._feet_links
        contacts = [contact for contact in p.getContactPoints(self.body, self.ground,
                                                              physicsClientId=self.client)
                    if contact[3] in feet]
        return _center_of_pressure(np.array([contact[6] for contact in contacts]).reshape(-1, 3),
                                   np.array([contact[9] for contact in contacts]))

    def support_polygon(self) -> np.ndarray:
        """The polygon of support: convex hull of both feet's contact points on the ground.

        Returns:
            its vertices (x, y) in the world, counter-clockwise, shape (K, 2); fewer than 3
            rows when the feet touch the ground at fewer than 3 points.
        """
        points = np.vstack([contact.points[:, :2] for contact in self.foot_contacts().values()])
        return convex_hull(points)

    def _frame_placement(self, frame: str) -> pin.SE3:
        """World placement of an operational frame, from PyBullet's own forward kinematics."""
        link = self._frame_links[frame]
        if link == -1:
            q, _ = self.state()
            link_placement = pin.XYZQUATToSE3(q[:FREE_FLYER_NQ])
        else:
            state = p.getLinkState(
                self.body, link, computeForwardKinematics=True, physicsClientId=self.client
            )
            link_placement = pin.XYZQUATToSE3(np.concatenate([state[4], state[5]]))
        return link_placement * self.robot.model.frames[self.robot.frame_id(frame)].placement

    def _foot_contact(self, sole: str) -> FootContact:
        """Contact wrench and centre of pressure of one foot (see :class:`FootContact`)."""
        contacts = p.getContactPoints(
            self.body, self.ground, self._frame_links[sole], physicsClientId=self.client
        )
        points = np.array([contact[6] for contact in contacts]).reshape(-1, 3)
        normal_forces = np.array([contact[9] for contact in contacts])
        forces = np.array(
            [
                contact[9] * np.array(contact[7])
                + contact[10] * np.array(contact[11])
                + contact[12] * np.array(contact[13])
                for contact in contacts
            ]
        ).reshape(-1, 3)
        r = points - self._frame_placement(sole).translation
        # Σ r_i × f_i, written out: np.cross costs more than the rest of this method on 4 points.
        moment = np.array([r[:, 1] @ forces[:, 2] - r[:, 2] @ forces[:, 1],
                           r[:, 2] @ forces[:, 0] - r[:, 0] @ forces[:, 2],
                           r[:, 0] @ forces[:, 1] - r[:, 1] @ forces[:, 0]])
        return FootContact(
            force=forces.sum(axis=0),
            moment=moment,
            center_of_pressure=_center_of_pressure(points, normal_forces),
            points=points,
            normal_forces=normal_forces,
        )


def _bullet_link(robot: Robot, frame_id: int, bullet_joints: dict[str, int]) -> int:
    """PyBullet link index carrying a Pinocchio frame: the link moved by the frame's joint.

    In PyBullet, link ``j`` is the child of joint ``j`` and the base is link −1.
    """
    joint = robot.model.frames[frame_id].parentJoint
    return -1 if joint == 1 else bullet_joints[robot.model.names[joint]]


def _center_of_pressure(points: np.ndarray, normal_forces: np.ndarray) -> np.ndarray:
    """Normal-force-weighted mean of contact points, shape (3,); NaN without contact force."""
    total = normal_forces.sum()
    if total <= 0.0:
        return np.full(3, np.nan)
    return normal_forces @ points / total
