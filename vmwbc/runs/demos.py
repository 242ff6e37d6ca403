"""Two first runs of the whole-body QP on the iCub: standing still, and reaching with one hand.

They are the controller's sanity checks before the paper's scenarios: balance (waist height,
CoP balancing, posture) keeps the robot standing, and a hand task on top of it reaches a goal.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

import numpy as np

from vmwbc.errors import VmwbcInputError
from vmwbc.frames import SOLES, WAIST
from vmwbc.method.trajectory import WaypointTrajectory
from vmwbc.method.weights import VarianceWeights
from vmwbc.model.robot import Robot, load_robot
from vmwbc.runs.control_loop import ControlStep, run_controller
from vmwbc.runs.monitor import foot_tilt_deg
from vmwbc.runs.stack import balance_tasks
from vmwbc.sim.world import World
from vmwbc.wbc.controller import ControllerSettings, WholeBodyQP
from vmwbc.wbc.tasks import HandPositionTask

DEMOS = ("standing", "reaching")


def reaching_task(
    robot: Robot, q: np.ndarray, offset: tuple[float, float, float] = (0.15, 0.0, 0.10),
    duration: float = 3.0, hand: str = "left_hand",
) -> HandPositionTask:
    """A hand task from the hand's position to ``offset`` away from it in ``duration`` s."""
    start = robot.frame_position(q, hand)
    trajectory = WaypointTrajectory([start, start + np.asarray(offset)], [0.0, duration])
    return HandPositionTask(hand, hand, trajectory, VarianceWeights(trajectory))


@dataclass(frozen=True)
class DemoReport:
    """How a demo went: drifts from the start, the hand's distance to its goal, QP figures."""

    demo: str
    sim_time_s: float
    wall_time_s: float
    qp_steps: int
    qp_failures: int
    median_solve_ms: float
    waist_height_change_m: float
    com_drift_m: float
    feet_slip_m: float
    max_foot_tilt_deg: float
    final_goal_distance_m: float | None

    def as_dict(self) -> dict[str, object]:
        """The report as a JSON-ready dict."""
        return asdict(self)


def run_demo(
    demo: str, duration: float | None = None, control_rate: float = 1000.0, qp: str = "dense",
) -> DemoReport:
    """Run ``demo`` ('standing', 10 s by default, or 'reaching', 3.5 s) and measure it."""
    if demo not in DEMOS:
        raise VmwbcInputError(f"demo: got {demo!r}, expected one of {', '.join(DEMOS)}")
    settings = ControllerSettings(qp=qp)
    robot = load_robot()
    with World(robot) as world:
        q0, _ = world.state()
        tasks = balance_tasks(robot, q0)
        hand = reaching_task(robot, q0) if demo == "reaching" else None
        controller = WholeBodyQP(robot, [hand, *tasks] if hand else tasks, settings)
        steps: list[ControlStep] = []
        start = time.perf_counter()
        run_controller(world, controller, duration or (3.5 if hand else 10.0), control_rate,
                       steps.append)
        wall = time.perf_counter() - start
    first, last = steps[0].state, steps[-1].state
    waist = np.array([s.state.frames[WAIST].placement.translation[2] for s in steps])
    com = np.array([s.state.com[:2] for s in steps])
    return DemoReport(
        demo=demo,
        sim_time_s=round(steps[-1].t - steps[0].t + 1.0 / control_rate, 9),
        wall_time_s=wall,
        qp_steps=len(steps),
        qp_failures=controller.failures,
        median_solve_ms=float(np.median([s.solution.solve_time_s for s in steps]) * 1e3),
        waist_height_change_m=float(np.abs(waist - waist[0]).max()),
        com_drift_m=float(np.linalg.norm(com - com[0], axis=1).max()),
        feet_slip_m=float(max(np.linalg.norm(last.frames[s].placement.translation[:2]
                                             - first.frames[s].placement.translation[:2])
                              for s in SOLES)),
        max_foot_tilt_deg=max(foot_tilt_deg(step.state.frames[sole].placement.rotation)
                              for step in steps for sole in SOLES),
        final_goal_distance_m=hand.distance_to_goal(last) if hand else None,
    )
