"""Run a scenario of §III on the simulated iCub, with static or with variable weights.

The two weightings differ only in the hand tasks' weights: *variable* is eq. 6 with the
trajectory's GP variance, *static* is the same map with the variance forced to zero,
:math:`W = I/\\beta` (DESIGN.md §3). Everything else (waypoints, gains, balance, controller) is the
scenario's. A run lasts the longest trajectory plus the scenario's ``extra_time``; it stops early
when the robot falls (status ``fell``) or on Ctrl-C (status ``interrupted``), and its metrics and
its observers (the Rerun recording) are completed in every case.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from vmwbc.control_loop import ControlStep, run_controller
from vmwbc.controller import ControllerSettings, WholeBodyQP, check_control_rate
from vmwbc.errors import VmwbcInputError, check_duration
from vmwbc.monitor import RunMonitor, StepSample
from vmwbc.pushes import Push
from vmwbc.robot import Robot, load_robot
from vmwbc.scenario import Scenario
from vmwbc.simulation import TIME_STEP, World
from vmwbc.tasks import (
    CoPTask,
    HandPositionTask,
    PostureTask,
    Task,
    VarianceWeights,
    WaistHeightTask,
)
from vmwbc.trajectory import WaypointTrajectory

WEIGHTINGS = ("static", "variable")


@dataclass(frozen=True)
class RunSetup:
    """What a run is made of, for observers: the robot, its start, its tasks, its controller."""

    scenario: Scenario
    weights: str
    robot: Robot
    q0: np.ndarray
    hand_tasks: list[HandPositionTask]
    control_rate: float
    duration: float
    controller: WholeBodyQP


class RunObserver(Protocol):
    """Something that follows a run step by step, such as a Rerun recording."""

    def start(self, setup: RunSetup) -> None:
        """Called once before the first control step."""

    def step(self, sample: StepSample, step: ControlStep) -> None:
        """Called after every control step."""

    def event(self, t: float, text: str) -> None:
        """Called when something happens: a task deactivated, a QP fallback, a fall, the end."""

    def finish(self, metrics: dict[str, object]) -> None:
        """Called once at the end, even when the run stopped early."""


@dataclass
class RunResult:
    """A finished run: its metrics (the JSON of ``vmwbc run --json``) and every step's sample."""

    metrics: dict[str, object]
    samples: list[StepSample] = field(default_factory=list)
    events: list[tuple[float, str]] = field(default_factory=list)


def check_weights(weights: str) -> str:
    """'static' or 'variable'."""
    if weights not in WEIGHTINGS:
        raise VmwbcInputError(
            f"--weights: got {weights!r}, expected one of {', '.join(WEIGHTINGS)}")
    return weights


def hand_tasks(scenario: Scenario, robot: Robot, q0: np.ndarray, weights: str,
               ) -> list[HandPositionTask]:
    """The scenario's hand tasks, each from the hand's position at ``q0``, weighted ``weights``."""
    trajectories = {
        spec.name: WaypointTrajectory(
            np.vstack([robot.frame_position(q0, spec.name), spec.waypoints]), spec.times,
            alpha_l=spec.alpha_l, via=spec.via)
        for spec in scenario.hands
    }
    # Eq. 5's one scalar: the largest variance of all the scenario's hands (DESIGN.md §3).
    normalizer = (max(trajectory.max_variance for trajectory in trajectories.values())
                  if scenario.shared_normalizer else None)
    return [
        HandPositionTask(spec.name, spec.name, trajectories[spec.name], VarianceWeights(
            trajectories[spec.name], spec.beta, scenario.max_scaled_variance, normalizer,
            variable=weights == "variable"), kp=spec.kp, kd=spec.kd)
        for spec in scenario.hands
    ]


def balance_tasks(robot: Robot, q0: np.ndarray, waist_height_weight: float = 1.0,
                  cop_weight: float = 1.0, posture_kp: float = 10.0) -> list[Task]:
    """Waist height (§III-A), CoP balancing at the initial CoP (§III-C) and posture, at ``q0``."""
    com = robot.center_of_mass(q0)
    return [WaistHeightTask(robot.frame_position(q0, "waist")[2], weight=waist_height_weight),
            CoPTask(com[:2], robot.total_mass, com[2], weight=cop_weight),
            PostureTask(q0[7:], kp=posture_kp, kd=2.0 * np.sqrt(posture_kp))]


def run_scenario(
    scenario: Scenario,
    weights: str,
    *,
    qp: str = "dense",
    duration: float | None = None,
    control_rate: float | None = None,
    observers: Sequence[RunObserver] = (),
    pushes: Sequence[Push] = (),
) -> RunResult:
    """Run ``scenario`` with ``weights`` ('static' or 'variable') and measure it.

    Args:
        scenario: a scenario from :func:`~vmwbc.scenario.load_scenario`.
        weights: 'static' (W = I/β) or 'variable' (eq. 6).
        qp: the QP path, 'dense' (fast) or 'cvxpy' (the reference formulation).
        duration: simulated seconds; by default the scenario's.
        control_rate: Hz; by default the scenario's.
        observers: followers of the run (see :class:`RunObserver`).
        pushes: external forces on the chest during the run (beyond the paper).
    """
    check_weights(weights)
    duration = scenario.duration if duration is None else check_duration("--duration", duration)
    control_rate = scenario.control_rate if control_rate is None else control_rate
    check_control_rate(control_rate, 1.0 / TIME_STEP)
    settings = ControllerSettings(cop_limits=scenario.balance.cop_limits, qp=qp)
    robot = load_robot()
    with World(robot) as world:
        q0, _ = world.state()
        hands = hand_tasks(scenario, robot, q0, weights)
        for task in hands:  # the trajectories are known: sample them at every control instant
            task.plan(np.arange(round(duration * control_rate)) / control_rate)
        balance = balance_tasks(robot, q0, scenario.balance.waist_height_weight,
                                scenario.balance.cop_weight, scenario.balance.posture_kp)
        controller = WholeBodyQP(robot, [*hands, *balance], settings)
        monitor = RunMonitor(robot, hands, balance[1], robot.frame_position(q0, "waist")[2],
                             scenario.goal_margin)
        result = RunResult(metrics={})
        setup = RunSetup(scenario, weights, robot, q0, hands, control_rate, duration, controller)

        def event(t: float, text: str) -> None:
            result.events.append((t, text))
            for observer in observers:
                observer.event(t, text)

        def on_step(step: ControlStep) -> bool:
            sample = monitor.observe(step, world.center_of_pressure())
            result.samples.append(sample)
            for observer in observers:
                observer.step(sample, step)
            if not step.solution.success:
                event(step.t, f"QP {step.solution.status}: fallback torques applied")
            if scenario.deactivate_at_goal:
                for task in hands:
                    if task.active and sample.hands[task.name].distance_to_goal <= (
                            scenario.goal_margin):
                        task.deactivate()
                        monitor.deactivated(task.name, step.t)
                        event(step.t, f"{task.name} within {scenario.goal_margin * 100:g} cm "
                                      "of its goal: task deactivated")
            return not monitor.balance_lost

        def push() -> None:
            for each in pushes:
                force = each.force_at(world.time)
                if force is not None:
                    world.apply_external_force(each.frame, force)

        for each in pushes:
            event(each.t, f"push of {each.force:g} N along {each.axis} for {each.duration:g} s")
        status = "error"  # until the loop ends; an unexpected exception still closes the run
        start = time.perf_counter()
        try:
            for observer in observers:
                observer.start(setup)
            run_controller(world, controller, duration, control_rate, on_step,
                           push if pushes else None)
            status = "fell" if monitor.balance_lost else "completed"
            if monitor.balance_lost:
                event(world.time, "balance lost (a foot tilted > 5° or the waist dropped > 5 cm)")
        except KeyboardInterrupt:
            status = "interrupted"
            event(world.time, "run interrupted (Ctrl-C)")
        finally:
            wall = time.perf_counter() - start
            result.metrics = {
                "scenario": scenario.name, "claims": scenario.claims, "weights": weights,
                "status": status,
                "sim_time_s": round(len(result.samples) / control_rate, 9),
                "wall_time_s": wall, **monitor.metrics()}
            event(world.time, f"run {status} after {result.metrics['sim_time_s']:g} s")
            for observer in observers:
                observer.finish(result.metrics)
    return result
