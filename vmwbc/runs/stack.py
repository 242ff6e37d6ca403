"""One place builds a run's controller stack: the tasks, the controller's settings, its levels.

:func:`build_stack` turns a scenario, a :class:`Weighting` and the robot's start into everything a
run's controller is made of (:class:`ControllerStack`): the hand tasks (eqs. 2–3, weighted by
eqs. 5–6 or statically), the balance tasks (waist height, CoP balancing, posture, §III), the
upright torso where the scenario asks for it, the QP's settings and, for strict priorities, the
levels. :func:`~vmwbc.runs.runner.run_scenario`, the lessons and the course all build their stacks
here; a student's code enters as ``weight_map`` (eqs. 5–6) or ``hand_term`` (the hand task's
term), not threaded through the layers.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import NamedTuple

import numpy as np

from vmwbc.errors import VmwbcInputError
from vmwbc.frames import CHEST, FREE_FLYER_NQ, WAIST
from vmwbc.method.trajectory import make_trajectory
from vmwbc.method.weights import VarianceWeights, WeightMap
from vmwbc.model.robot import Robot
from vmwbc.runs.scenario import Scenario, ScenarioError
from vmwbc.wbc.cascade import StrictWholeBodyQP
from vmwbc.wbc.controller import ControllerSettings, WholeBodyQP
from vmwbc.wbc.hierarchy import SOFTENABLE, Hierarchy, resolve
from vmwbc.wbc.tasks import (
    CoPTask,
    HandPositionTask,
    PostureTask,
    Task,
    UprightTask,
    WaistHeightTask,
)
from vmwbc.wbc.tasks.hand_position import TermFunction


class Weighting(StrEnum):
    """How a run weights its hand tasks; equal to its name (``Weighting.STATIC == "static"``).

    *variable* is eq. 6 with the trajectory's variance; *static* the same map with the variance
    forced to zero, :math:`W = I/\\beta` (docs/conventions.md: static weights); *strict* (beyond
    the paper) keeps the static weights and solves the tasks in strict levels instead of eq. 4's
    one weighted sum (docs/conventions.md: strict priorities).
    """

    STATIC = "static"
    VARIABLE = "variable"
    STRICT = "strict"


#: The paper's two weightings, the pair the claims of §IV compare.
WEIGHTINGS = (Weighting.STATIC, Weighting.VARIABLE)
#: Every weighting.
ALL_WEIGHTINGS = tuple(Weighting)
#: The frames :func:`upright_tasks` keeps upright.
UPRIGHT_FRAMES = (CHEST, WAIST)


class BalanceTasks(NamedTuple):
    """The tasks that keep the robot standing while the hands work, by name."""

    waist_height: WaistHeightTask
    cop: CoPTask
    posture: PostureTask


@dataclass(frozen=True)
class ControllerStack:
    """Everything one run's controller is made of, as :func:`build_stack` builds it."""

    weighting: Weighting
    robot: Robot
    q0: np.ndarray
    hands: list[HandPositionTask]
    balance: BalanceTasks
    stance: list[UprightTask]
    settings: ControllerSettings
    hierarchy: Hierarchy | None

    @property
    def tasks(self) -> list[Task]:
        """Every task, in the controller's order: the hands, balance, the upright torso."""
        return [*self.hands, *self.balance, *self.stance]

    def controller(self, tasks: Sequence[Task] | None = None,
                   settings: ControllerSettings | None = None,
                   robot: Robot | None = None) -> WholeBodyQP:
        """A new controller of these tasks: eq. 4's weighted QP, or for strict priorities the
        cascade of the levels (the scenario's ``[[hierarchy]]`` or the default).

        ``tasks``, ``settings`` or ``robot``, if given, replace the stack's own, for an
        experiment on one controller (some tasks left out, the sole CoP limits off, a robot
        whose soles are moved) that is otherwise this stack's.
        """
        tasks = self.tasks if tasks is None else list(tasks)
        settings = settings or self.settings
        robot = robot or self.robot
        if self.weighting is Weighting.STRICT:
            return StrictWholeBodyQP(robot, tasks, settings, hierarchy=self.hierarchy)
        return WholeBodyQP(robot, tasks, settings)


def build_stack(scenario: Scenario, weighting: str, robot: Robot, q0: np.ndarray, *,
                qp: str = "dense", weight_map: WeightMap | None = None,
                hand_term: TermFunction | None = None) -> ControllerStack:
    """The controller stack of ``scenario`` run with ``weighting`` from the configuration ``q0``.

    Args:
        scenario: a scenario from :func:`~vmwbc.runs.scenario.load_scenario`.
        weighting: 'static', 'variable' or 'strict' (a :class:`Weighting` or its name).
        robot, q0: the robot and its configuration at the start (the tasks' references).
        qp: the QP path, 'dense' (fast) or 'cvxpy' (the reference formulation).
        weight_map, hand_term: replace eqs. 5–6 and the hand tasks' term (see
            :func:`hand_tasks`).
    """
    weighting = check_weights(weighting)
    hierarchy = strict_hierarchy(scenario)
    balance = scenario.balance
    return ControllerStack(
        weighting=weighting, robot=robot, q0=q0,
        hands=hand_tasks(scenario, robot, q0, weighting, weight_map, hand_term),
        balance=balance_tasks(robot, q0, balance.waist_height_weight, balance.cop_weight,
                              balance.posture_kp),
        stance=upright_tasks(robot, q0, balance.torso_weight),
        settings=ControllerSettings(cop_limits=balance.cop_limits, qp=qp),
        hierarchy=hierarchy)


def check_weights(weights: str, name: str = "weights") -> Weighting:
    """'static', 'variable' or 'strict' as a :class:`Weighting`; an error names the argument
    ``name``."""
    if weights not in ALL_WEIGHTINGS:
        raise VmwbcInputError(
            f"{name}: got {weights!r}, expected one of {', '.join(ALL_WEIGHTINGS)}")
    return Weighting(weights)


def task_names(scenario: Scenario) -> list[str]:
    """The names of the tasks :func:`build_stack` gives ``scenario``'s controller, in order."""
    upright = [f"upright_{frame}" for frame in UPRIGHT_FRAMES
               if scenario.balance.torso_weight > 0.0]
    return [*(hand.name for hand in scenario.hands), WaistHeightTask.name, CoPTask.name,
            PostureTask.name, *upright]


def strict_hierarchy(scenario: Scenario) -> Hierarchy | None:
    """The scenario's ``[[hierarchy]]`` checked against its tasks; None for the default.

    Every name must be one of the scenario's tasks (:func:`task_names`) or a constraint a level
    may hold (:data:`~vmwbc.wbc.hierarchy.SOFTENABLE`; the sole CoP rows only with
    ``cop_limits``), every task in exactly one level.
    """
    if not scenario.hierarchy:
        return None
    rows = [name for name in SOFTENABLE if name != "sole_cop" or scenario.balance.cop_limits]
    try:
        hierarchy = Hierarchy.of(scenario.hierarchy)
        resolve(hierarchy, task_names(scenario), rows, 0)
    except VmwbcInputError as error:
        raise ScenarioError(f"{scenario.path}: {error}") from None
    return hierarchy


def hand_tasks(scenario: Scenario, robot: Robot, q0: np.ndarray, weighting: str,
               weight_map: WeightMap | None = None, hand_term: TermFunction | None = None,
               ) -> list[HandPositionTask]:
    """The scenario's hand tasks, each from the hand's position at ``q0``: with variable
    weights (eq. 6) for ``weighting`` 'variable', static ones otherwise.

    ``weight_map`` and ``hand_term`` replace the library's eqs. 5–6 and the hand task's term
    (see :class:`~vmwbc.method.weights.VarianceWeights` and
    :class:`~vmwbc.wbc.tasks.HandPositionTask`): the course runs a student's code with them.
    """
    trajectories = {
        spec.name: make_trajectory(
            np.vstack([robot.frame_position(q0, spec.name), spec.waypoints]), spec.times,
            profile=spec.profile, alpha_l=spec.alpha_l, via=spec.via,
            demonstrations=spec.demonstrations)
        for spec in scenario.hands
    }
    # Eq. 5's one scalar: the largest variance of all the scenario's hands.
    normalizer = (max(trajectory.max_variance for trajectory in trajectories.values())
                  if scenario.shared_normalizer else None)
    if weight_map is not None and normalizer is not None and len(trajectories) > 1:
        raise VmwbcInputError(
            f"weight_map: {scenario.name} shares one normaliser between its hands, while a weight "
            "map normalises each hand by its own largest variance: expected a one-hand scenario")
    return [
        HandPositionTask(spec.name, spec.name, trajectories[spec.name], VarianceWeights(
            trajectories[spec.name], spec.beta, scenario.max_scaled_variance, normalizer,
            variable=weighting == Weighting.VARIABLE, weight_map=weight_map),
            kp=spec.kp, kd=spec.kd, term_of=hand_term)
        for spec in scenario.hands
    ]


def balance_tasks(robot: Robot, q0: np.ndarray, waist_height_weight: float = 1.0,
                  cop_weight: float = 1.0, posture_kp: float = 10.0) -> BalanceTasks:
    """Waist height (§III-A), CoP balancing at the initial CoP (§III-C) and posture, at ``q0``."""
    com = robot.center_of_mass(q0)
    return BalanceTasks(
        waist_height=WaistHeightTask(height=robot.frame_position(q0, WAIST)[2],
                                     weight=waist_height_weight),
        cop=CoPTask(com[:2], robot.total_mass, com[2], weight=cop_weight),
        posture=PostureTask(q0[FREE_FLYER_NQ:], kp=posture_kp, kd=2.0 * np.sqrt(posture_kp)))


def upright_tasks(robot: Robot, q0: np.ndarray, weight: float) -> list[UprightTask]:
    """The chest and the waist kept upright with static ``weight`` (beyond §III-A); none at 0."""
    if weight <= 0.0:
        return []
    return [UprightTask(axis=robot.frame_placement(q0, frame).rotation.T @ np.array([0, 0, 1.0]),
                        frame=frame, weight=weight, name=f"upright_{frame}")
            for frame in UPRIGHT_FRAMES]  # each frame's axis that is vertical at q0
