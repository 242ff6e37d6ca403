"""Run a scenario of §III on the simulated iCub, with static or variable weights, or strict.

The weightings (:class:`~vmwbc.runs.stack.Weighting`) differ only in the hand tasks' weights
and, for *strict*, in how the tasks are traded; everything else (waypoints, gains, balance,
controller) is the scenario's, built by :func:`~vmwbc.runs.stack.build_stack`: *variable* is eq. 6
with the trajectory's GP variance (or its demonstrations', when the scenario gives them),
*static* the same map with the variance forced to zero, :math:`W = I/\\beta`, and *strict*
(beyond the paper) the static weights solved in strict levels: the scenario's
``[[hierarchy]]``, or balance ≻ hands and posture (docs/conventions.md: strict priorities).

A run lasts the longest trajectory plus the scenario's ``extra_time``; it stops early when the
robot falls (status ``fell``) or on Ctrl-C (status ``interrupted``), and its metrics and its
observers (the Rerun recording) are completed in every case. A run whose QP failed on most of
its steps has status ``controller_failed`` (:data:`MAX_FAILED_SHARE`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal, NamedTuple, Protocol

import numpy as np

from vmwbc.errors import check_duration
from vmwbc.method.weights import WeightMap
from vmwbc.model.robot import Robot, load_robot
from vmwbc.runs.control_loop import ControlStep, run_controller
from vmwbc.runs.monitor import RunMonitor, StepSample, hand_series, sample_times
from vmwbc.runs.scenario import Scenario
from vmwbc.runs.stack import Weighting, build_stack, check_weights, strict_hierarchy
from vmwbc.sim.pushes import Push
from vmwbc.sim.world import TIME_STEP, World
from vmwbc.wbc.controller import WholeBodyQP, check_control_rate
from vmwbc.wbc.tasks import HandPositionTask
from vmwbc.wbc.tasks.hand_position import TermFunction

#: A run whose QP failed on more than this share of its control steps ran on fallback torques
#: (the last solved ones) for most of its time: what it shows is not the controller's doing, so
#: its status is ``controller_failed``, whether it completed or fell. One failed step in two is
#: far beyond a sound run's (the paper's scenarios fail on none) and below a broken one's (gains
#: that saturate the solver fail on nearly all).
MAX_FAILED_SHARE = 0.5
Severity = Literal["info", "warning", "error"]


class RunEvent(NamedTuple):
    """Something that happened during a run, at simulated time ``t``.

    ``severity`` is ``"error"`` for a fall or an error, ``"warning"`` for a QP fallback or an
    interruption, ``"info"`` otherwise (a task deactivated, a push, the end of a good run).
    """

    t: float
    text: str
    severity: Severity = "info"


@dataclass(frozen=True)
class RunSetup:
    """What a run is made of, for observers: the robot, its start, its tasks, its controller."""

    scenario: Scenario
    weighting: Weighting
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

    def event(self, event: RunEvent) -> None:
        """Called when something happens: a task deactivated, a QP fallback, a fall, the end."""

    def finish(self, metrics: dict[str, object]) -> None:
        """Called once at the end, even when the run stopped early."""


@dataclass
class RunResult:
    """A finished run: its metrics (the JSON of ``vmwbc run --json``) and every step's sample."""

    metrics: dict[str, object]
    samples: list[StepSample] = field(default_factory=list)
    events: list[RunEvent] = field(default_factory=list)

    def times(self) -> np.ndarray:
        """The time of every control step, s."""
        return sample_times(self.samples)

    def hand_series(self, hand: str, field: str) -> np.ndarray:
        """One hand task's ``field`` (``weights``, ``error``, ``distance_to_goal``, ``active``…)
        at every control step, one row per step."""
        return hand_series(self.samples, hand, field)

    def index_at(self, t: float) -> int:
        """The index of the control step nearest the time ``t``."""
        return int(np.argmin(np.abs(self.times() - t)))

    def describe(self) -> str:
        """The run in a few lines: how it ended, then each hand's closest approach to its goal
        and when it was reached."""
        metrics = self.metrics
        lines = [f"{metrics['weights']}: {metrics['status']} after {metrics['sim_time_s']:.2f} s"]
        for name, task in metrics["tasks"].items():
            when = (f"reached at {task['reached_at_s']:.2f} s" if task["goal_reached"]
                    else "missed")
            lines.append(f"  {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm, {when}")
        return "\n".join(lines)


class _ScenarioRun:
    """One run in progress: it turns control steps into samples, events and deactivations."""

    def __init__(self, scenario: Scenario, world: World, hands: list[HandPositionTask],
                 monitor: RunMonitor, observers: Sequence[RunObserver],
                 pushes: Sequence[Push]) -> None:
        self.scenario, self.world, self.hands = scenario, world, hands
        self.monitor, self.observers, self.pushes = monitor, observers, pushes
        self.result = RunResult(metrics={})

    def event(self, t: float, text: str, severity: Severity = "info") -> None:
        """Note an event and pass it to every observer."""
        event = RunEvent(t, text, severity)
        self.result.events.append(event)
        for observer in self.observers:
            observer.event(event)

    def on_step(self, step: ControlStep) -> bool:
        """Measure a control step; deactivate the hands at their goals (§III-B); go on unless
        the robot fell."""
        sample = self.monitor.observe(step, self.world.center_of_pressure())
        self.result.samples.append(sample)
        for observer in self.observers:
            observer.step(sample, step)
        if not step.solution.success:
            self.event(step.t, f"QP {step.solution.status}: fallback torques applied", "warning")
        if not sample.feasible and self.monitor.infeasible_steps == 1:
            self.event(step.t, "the hard constraints (level 0 of the hierarchy) are infeasible, "
                               "for the first time in the run", "warning")
        if self.scenario.deactivate_at_goal:
            margin = self.scenario.goal_margin
            for task in self.hands:
                if task.active and sample.hands[task.name].distance_to_goal <= margin:
                    task.deactivate()
                    self.monitor.deactivated(task.name, step.t)
                    self.event(step.t, f"{task.name} within {margin * 100:g} cm of its goal: "
                                       "task deactivated")
        return not self.monitor.balance_lost

    def push(self) -> None:
        """Apply the pushes acting at the world's current time (between physics steps)."""
        for each in self.pushes:
            force = each.force_at(self.world.time)
            if force is not None:
                self.world.apply_external_force(each.frame, force)


def run_scenario(
    scenario: Scenario,
    weighting: str,
    *,
    qp: str = "dense",
    duration: float | None = None,
    control_rate: float | None = None,
    observers: Sequence[RunObserver] = (),
    pushes: Sequence[Push] = (),
    weight_map: WeightMap | None = None,
    hand_term: TermFunction | None = None,
) -> RunResult:
    """Run ``scenario`` with ``weighting`` ('static', 'variable' or 'strict') and measure it.

    Args:
        scenario: a scenario from :func:`~vmwbc.runs.scenario.load_scenario`.
        weighting: 'static' (W = I/β), 'variable' (eq. 6), or 'strict': W = I/β inside the
            levels of :func:`~vmwbc.runs.stack.strict_hierarchy` (or the default ones); a
            :class:`~vmwbc.runs.stack.Weighting` or its name.
        qp: the QP path, 'dense' (fast) or 'cvxpy' (the reference formulation).
        duration: simulated seconds; by default the scenario's.
        control_rate: Hz; by default the scenario's.
        observers: followers of the run (see :class:`RunObserver`).
        pushes: external forces on the chest during the run (beyond the paper).
        weight_map, hand_term: replace eqs. 5–6 and the hand tasks' term (see
            :func:`~vmwbc.runs.stack.hand_tasks`).
    """
    weighting = check_weights(weighting)
    strict_hierarchy(scenario)  # a bad hierarchy stops here, before the world is made
    duration = scenario.duration if duration is None else check_duration("duration", duration)
    control_rate = scenario.control_rate if control_rate is None else control_rate
    check_control_rate(control_rate, 1.0 / TIME_STEP)
    robot = load_robot()
    with World(robot) as world:
        q0, _ = world.state()
        stack = build_stack(scenario, weighting, robot, q0, qp=qp, weight_map=weight_map,
                            hand_term=hand_term)
        hands, balance = stack.hands, stack.balance
        for task in hands:  # the trajectories are known: sample them at every control instant
            task.plan(np.arange(round(duration * control_rate)) / control_rate)
        controller = stack.controller()
        monitor = RunMonitor(robot, hands, balance.cop, balance.waist_height.height,
                             scenario.goal_margin,
                             controller.hierarchy if weighting is Weighting.STRICT else None)
        run = _ScenarioRun(scenario, world, hands, monitor, observers, pushes)
        setup = RunSetup(scenario, weighting, robot, q0, hands, control_rate, duration, controller)
        for each in pushes:
            run.event(each.t, f"push of {each.force:g} N along {each.axis} for {each.duration:g} s")
        status = "error"  # until the loop ends; an unexpected exception still closes the run
        start = time.perf_counter()
        try:
            for observer in observers:
                observer.start(setup)
            run_controller(world, controller, duration, control_rate, run.on_step,
                           run.push if pushes else None)
            status = "fell" if monitor.balance_lost else "completed"
            if monitor.balance_lost:
                run.event(world.time, "balance lost (a foot tilted > 5° or the waist dropped "
                                      "> 5 cm)", "error")
            if monitor.failed_share > MAX_FAILED_SHARE:
                status = "controller_failed"
                run.event(world.time, f"the QP failed on {monitor.failures} of "
                                      f"{len(monitor.solve_times_s)} steps "
                                      f"({monitor.failed_share:.0%}, more than "
                                      f"{MAX_FAILED_SHARE:.0%}): the controller failed", "error")
        except KeyboardInterrupt:
            status = "interrupted"
            run.event(world.time, "run interrupted (Ctrl-C)", "warning")
        finally:
            wall = time.perf_counter() - start
            run.result.metrics = {
                "scenario": scenario.name, "claims": scenario.claims, "weights": str(weighting),
                "status": status,
                "sim_time_s": round(len(run.result.samples) / control_rate, 9),
                "wall_time_s": wall, **monitor.metrics()}
            run.event(world.time, f"run {status} after {run.result.metrics['sim_time_s']:g} s",
                      "info" if status == "completed" else
                      "warning" if status == "interrupted" else "error")
            for observer in observers:
                observer.finish(run.result.metrics)
    return run.result
