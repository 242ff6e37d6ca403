"""Two first runs of the whole-body QP on the iCub: standing still, and reaching with one hand.

They are the controller's sanity checks before the paper's scenarios: balance (waist height,
CoP balancing, posture) keeps the robot standing, and a hand task on top of it reaches a goal.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from vmwbc.errors import VmwbcInputError
from vmwbc.frames import SOLES, WAIST
from vmwbc.model.robot import Robot, load_robot
from vmwbc.runs.control_loop import ControlStep, run_controller
from vmwbc.runs.monitor import foot_tilt_deg
from vmwbc.runs.scenario import BalanceSpec, HandTaskSpec, Scenario
from vmwbc.runs.stack import build_stack
from vmwbc.sim.world import World

DEMOS = ("standing", "reaching")


def demo_scenario(demo: str, robot: Robot, q0: np.ndarray,
                  offset: tuple[float, float, float] = (0.15, 0.0, 0.10),
                  duration: float = 3.0, hand: str = "left_hand") -> Scenario:
    """A demo as a scenario, for :func:`~vmwbc.runs.stack.build_stack`: balance alone (waist
    height, CoP balancing, posture) for 'standing'; for 'reaching', also a hand task from the
    hand's position at ``q0`` to ``offset`` away from it in ``duration`` s (variable weights,
    β = 1)."""
    hands = ()
    if demo == "reaching":
        goal = robot.frame_position(q0, hand) + np.asarray(offset)
        hands = (HandTaskSpec(hand, times=np.array([0.0, duration]), waypoints=goal[None, :],
                              via=None, beta=1.0, kp=40.0, kd=12.6),)
    return Scenario(
        name=f"demo_{demo}", title=f"vmwbc demo {demo}", claims="", path=Path(__file__),
        hands=hands, balance=BalanceSpec(waist_height_weight=1.0, cop_weight=1.0,
                                         cop_limits=True, posture_kp=10.0),
        control_rate=1000.0, goal_margin=0.03, max_scaled_variance=0.99,
        deactivate_at_goal=False, shared_normalizer=False, extra_time=0.5)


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
    robot = load_robot()
    with World(robot) as world:
        q0, _ = world.state()
        stack = build_stack(demo_scenario(demo, robot, q0), "variable", robot, q0, qp=qp)
        hand = stack.hands[0] if stack.hands else None
        controller = stack.controller()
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
