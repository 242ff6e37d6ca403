r"""What a scenario run is judged by: the metrics of §IV, measured at every control step.

The paper judges a run by the hands' distances to their goals (a goal is reached within 3.0 cm)
and, for the balance perturbation, by the CoP against the polygon of support (Figs. 3–5(c)).
:class:`RunMonitor` turns each control step into a :class:`StepSample` of those quantities, keeps
the extremes for the run's metrics, and says when the robot has fallen; :class:`RunSeries`
turns a run's samples into time series.

The CoP judged against the polygon of support is the one the QP *commands*, the CoP of its contact
wrenches :math:`w_e`: the measured CoP is a weighted mean of the contact points, so it can never
leave their hull, while a commanded CoP outside the feet is one the ground cannot supply, and the
feet roll (the paper's loss of balance, §IV-C). The measured CoP is logged beside it.

A strict run (:class:`~vmwbc.wbc.cascade.StrictWholeBodyQP`) is also judged level by level: each
sample holds every level's error and whether it was solved, and the metrics each level's mean
and largest error, its unsolved steps, and the steps whose hard constraints (level 0) were
infeasible (:meth:`RunMonitor.hierarchy_metrics`). A level's error is the norm of its tasks'
weighted residuals :math:`\lVert W^{1/2}(A\mathbb{X} - b)\rVert` (and of its softened
constraints' violation): a weighted acceleration error, in the tasks' own mixed units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from vmwbc.frames import FREE_FLYER_NQ, LEFT_ARM_JOINTS, SOLES, WAIST
from vmwbc.model.robot import Robot
from vmwbc.model.support import polygon_margin, support_polygon
from vmwbc.runs.control_loop import ControlStep
from vmwbc.wbc.cascade import StrictSolution
from vmwbc.wbc.controller import QPSolution
from vmwbc.wbc.hierarchy import Hierarchy, LevelResult
from vmwbc.wbc.tasks import CoPTask, HandPositionTask, sole_wrench_to_world

#: Balance is lost when a foot tilts more than this (§IV-C's fall).
MAX_FOOT_TILT_DEG = 5.0
#: … or when the waist drops more than this, m.
MAX_WAIST_DROP_M = 0.05


@dataclass(frozen=True)
class HandSample:
    """A hand task at one control step: where the hand is and wants to be, its weights."""

    position: np.ndarray
    reference: np.ndarray
    weights: np.ndarray
    error: np.ndarray
    distance_to_goal: float
    active: bool


@dataclass(frozen=True)
class StepSample:
    """Everything the figures, the recording and the metrics need from one control step.

    ``levels`` (strict runs only, empty otherwise) is every level of the hierarchy, highest
    first, with its error and whether it was solved; a level the step did not reach (its QP
    failed above it) has error NaN. ``feasible`` is False when the hard constraints (level 0) had
    no solution.
    """

    index: int
    t: float
    q: np.ndarray
    hands: dict[str, HandSample]
    commanded_cop: np.ndarray
    measured_cop: np.ndarray
    support_polygon: np.ndarray
    cop_margin_m: float
    max_foot_tilt_deg: float
    waist_drop_m: float
    solve_time_s: float
    qp_success: bool
    levels: tuple[LevelResult, ...] = ()
    feasible: bool = True


def sample_times(samples: Sequence[StepSample]) -> np.ndarray:
    """The time ``t`` of every sample, s."""
    return np.array([sample.t for sample in samples])


def hand_series(samples: Sequence[StepSample], hand: str, field: str) -> np.ndarray:
    """One hand task's ``field`` of :class:`HandSample` (``weights``, ``error``,
    ``distance_to_goal``, ``active``…) at every sample, one row per control step."""
    return np.array([getattr(sample.hands[hand], field) for sample in samples])


@dataclass(frozen=True)
class RunSeries:
    """A run's samples as time series, one value per control step: what a small figure of the
    run draws and what the metrics keep only the extremes of.

    Attributes:
        t: the control instants, s.
        distance_to_goal: per hand, its distance to its goal, m.
        task_error: per hand, the norm of its task error ‖ε‖ (reference minus hand position), m.
        cop_margin_m: the commanded CoP's margin inside the polygon of support (< 0 outside), m.
        foot_tilt_deg: the larger of the two soles' tilts, degrees.
    """

    t: np.ndarray
    distance_to_goal: dict[str, np.ndarray]
    task_error: dict[str, np.ndarray]
    cop_margin_m: np.ndarray
    foot_tilt_deg: np.ndarray

    @classmethod
    def from_samples(cls, samples: Sequence[StepSample]) -> RunSeries:
        """The series of a run's samples (``run_scenario(...).samples``)."""
        hands = samples[0].hands if samples else {}
        return cls(
            t=sample_times(samples),
            distance_to_goal={hand: hand_series(samples, hand, "distance_to_goal")
                              for hand in hands},
            task_error={hand: np.linalg.norm(hand_series(samples, hand, "error"), axis=1)
                        for hand in hands},
            cop_margin_m=np.array([sample.cop_margin_m for sample in samples]),
            foot_tilt_deg=np.array([sample.max_foot_tilt_deg for sample in samples]))


def foot_tilt_deg(rotation: np.ndarray) -> float:
    """The angle between a sole's normal (its z axis) and the vertical, in degrees."""
    return math.degrees(math.acos(max(-1.0, min(1.0, float(rotation[2, 2])))))


@dataclass
class HandRecord:
    """A hand task's running metrics."""

    min_goal_distance_m: float = math.inf
    final_goal_distance_m: float = math.inf
    reached_at_s: float | None = None
    deactivated_at_s: float | None = None

    def as_dict(self) -> dict[str, object]:
        """The task's metrics as JSON-ready values."""
        return {"goal_reached": self.reached_at_s is not None,
                "min_goal_distance_m": self.min_goal_distance_m,
                "final_goal_distance_m": self.final_goal_distance_m,
                "reached_at_s": self.reached_at_s,
                "deactivated_at_s": self.deactivated_at_s}


@dataclass
class RunMonitor:
    """Measures a run step by step: hand distances, foot tilt, waist drop, CoP, QP figures;
    with a ``hierarchy`` (a strict run), each level's error too."""

    robot: Robot
    hand_tasks: list[HandPositionTask]
    cop_task: CoPTask
    waist_height: float
    goal_margin: float
    hierarchy: Hierarchy | None = None
    hands: dict[str, HandRecord] = field(default_factory=dict)
    max_foot_tilt_deg: float = 0.0
    max_waist_drop_m: float = 0.0
    min_cop_margin_m: float = math.inf
    solve_times_s: list[float] = field(default_factory=list)
    failures: int = 0
    joints: tuple[str, ...] = LEFT_ARM_JOINTS
    min_limit_distance: np.ndarray = field(init=False)
    final_limit_distance: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.hands = {task.name: HandRecord() for task in self.hand_tasks}
        self._joint_index = [self.robot.joint_names.index(name) for name in self.joints]
        self.min_limit_distance = np.full(len(self.joints), np.inf)
        self.final_limit_distance = np.full(len(self.joints), np.inf)
        self.level_errors: list[list[float]] = []
        self.level_solved: list[list[bool]] = []
        self.infeasible_steps = 0

    def limit_distance(self, q: np.ndarray) -> np.ndarray:
        """How far each watched joint is from its nearer limit, rad."""
        i = self._joint_index
        joints = q[FREE_FLYER_NQ:][i]
        return np.minimum(joints - self.robot.position_lower[i],
                          self.robot.position_upper[i] - joints)

    def observe(self, step: ControlStep, measured_cop: np.ndarray) -> StepSample:
        """Measure one control step and fold it into the run's metrics."""
        state, t = step.state, step.t
        hands = {}
        for task in self.hand_tasks:
            distance = task.distance_to_goal(state)
            record = self.hands[task.name]
            record.min_goal_distance_m = min(record.min_goal_distance_m, distance)
            record.final_goal_distance_m = distance
            if distance <= self.goal_margin and record.reached_at_s is None:
                record.reached_at_s = t
            reference = task.reference(t).position
            hands[task.name] = HandSample(
                position=task.position(state).copy(), reference=reference,
                weights=task.weights(t), error=reference - task.position(state),
                distance_to_goal=distance, active=task.active)
        net_wrench = sole_wrench_to_world(state, SOLES) @ step.solution.wrench
        commanded = self.cop_task.cop(net_wrench) if net_wrench[2] > 0 else np.full(2, np.nan)
        polygon = support_polygon(self.robot.sole_corners,
                                  {sole: state.frames[sole].placement for sole in SOLES})
        margin = polygon_margin(polygon, commanded)
        tilt = max(foot_tilt_deg(state.frames[sole].placement.rotation) for sole in SOLES)
        drop = float(self.waist_height - state.frames[WAIST].placement.translation[2])
        self.max_foot_tilt_deg = max(self.max_foot_tilt_deg, tilt)
        self.max_waist_drop_m = max(self.max_waist_drop_m, drop)
        self.min_cop_margin_m = min(self.min_cop_margin_m, margin)
        self.final_limit_distance = self.limit_distance(state.q)
        self.min_limit_distance = np.minimum(self.min_limit_distance, self.final_limit_distance)
        self.solve_times_s.append(step.solution.solve_time_s)
        self.failures += not step.solution.success
        levels, feasible = self._levels(step.solution)
        return StepSample(
            index=len(self.solve_times_s) - 1, t=t, q=state.q.copy(), hands=hands,
            commanded_cop=commanded, measured_cop=measured_cop[:2].copy(),
            support_polygon=polygon, cop_margin_m=margin, max_foot_tilt_deg=tilt,
            waist_drop_m=drop, solve_time_s=step.solution.solve_time_s,
            qp_success=step.solution.success, levels=levels, feasible=feasible)

    def _levels(self, solution: QPSolution) -> tuple[tuple[LevelResult, ...], bool]:
        """A strict solution's levels, every level of the hierarchy (NaN where the step did not
        reach it), folded into the level metrics; nothing for a soft run."""
        if self.hierarchy is None or not isinstance(solution, StrictSolution):
            return (), True
        reached = {level.name: level for level in solution.levels}
        levels = tuple(reached.get(level.name, LevelResult(level.name, math.nan, False))
                       for level in self.hierarchy.levels)
        self.level_errors.append([level.error for level in levels])
        self.level_solved.append([level.solved for level in levels])
        self.infeasible_steps += not solution.feasible
        return levels, solution.feasible

    def deactivated(self, name: str, t: float) -> None:
        """Note that hand task ``name`` was deactivated at ``t``."""
        self.hands[name].deactivated_at_s = t

    @property
    def failed_share(self) -> float:
        """The share of the control steps so far whose QP failed (0 before any step)."""
        return self.failures / len(self.solve_times_s) if self.solve_times_s else 0.0

    @property
    def balance_lost(self) -> bool:
        """A foot tilted more than 5° or the waist dropped more than 5 cm."""
        return bool(self.max_foot_tilt_deg > MAX_FOOT_TILT_DEG
                    or self.max_waist_drop_m > MAX_WAIST_DROP_M)

    def hierarchy_metrics(self) -> dict[str, object]:
        """Per level, its tasks, mean and largest error over the steps that reached it and the
        steps it was not solved on; and the steps whose hard constraints were infeasible."""
        errors = np.array(self.level_errors, dtype=float).reshape(-1, len(self.hierarchy.levels))
        solved = np.array(self.level_solved, dtype=bool).reshape(errors.shape)
        levels = {}
        for k, level in enumerate(self.hierarchy.levels):
            reached = errors[:, k][np.isfinite(errors[:, k])]
            levels[level.name] = {
                "tasks": list(level.tasks),
                "mean_error": float(reached.mean()) if reached.size else None,
                "max_error": float(reached.max()) if reached.size else None,
                "unsolved_steps": int((~solved[:, k]).sum())}
        return {"levels": levels, "infeasible_steps": self.infeasible_steps}

    def metrics(self) -> dict[str, object]:
        """The run's tasks, balance and QP metrics (the JSON keys of ``vmwbc run --json``); a
        strict run's also its levels' (:meth:`hierarchy_metrics`, under ``hierarchy``)."""
        strict = {} if self.hierarchy is None else {"hierarchy": self.hierarchy_metrics()}
        return {
            "tasks": {name: record.as_dict() for name, record in self.hands.items()},
            "balance": {"lost": self.balance_lost,
                        "max_foot_tilt_deg": self.max_foot_tilt_deg,
                        "waist_drop_m": self.max_waist_drop_m,
                        "cop_outside_support": bool(self.min_cop_margin_m < 0.0),
                        "min_cop_margin_m": self.min_cop_margin_m
                        if math.isfinite(self.min_cop_margin_m) else None},
            "joints": {name: {"min_limit_distance_deg": float(np.degrees(least)),
                              "final_limit_distance_deg": float(np.degrees(final))}
                       for name, least, final in zip(self.joints, self.min_limit_distance,
                                                     self.final_limit_distance, strict=True)},
            "qp": {"steps": len(self.solve_times_s), "failures": self.failures,
                   "failed_share": self.failed_share,
                   "median_solve_ms": float(np.median(self.solve_times_s) * 1e3)
                   if self.solve_times_s else 0.0},
            **strict,
        }
