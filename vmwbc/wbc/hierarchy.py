r"""Strict priorities as data: the levels of a hierarchy, highest first.

Level 0 is always the hard constraints (the dynamics, the rigid contacts, the limits): every
level keeps them. Below it, each :class:`Level` names the tasks it holds; the weights of its tasks
stay as they are inside it, so one level holding every task is eq. 4 itself. The default is

.. math::  [\text{dynamics, contacts, limits}] \succ [\text{CoP, waist height, upright}]
           \succ [\text{hands, posture}]

The posture shares the hands' level, with its own small weight, as in eq. 4: there it is what
bounds the hands' least-squares optimum along the directions a hand barely moves (an arm
stretched towards a goal out of reach, its shoulder at a limit: the wrists, the neck, the torso's
yaw). Strictly below the hands it cannot, and :math:`T_0` (:math:`10^{-7}` on q̈, against a
hand's 0.1) is too small to: the hands' level then asked up to ~1000 rad/s² of those joints and
every scenario's strict run fell (docs/results.md: strict priorities).

A level may also hold one of the inequality constraints of :data:`SOFTENABLE`: it then leaves
level 0 and becomes that level's objective (its violation, least squares), as inequality tasks
are in the HQP of Escande, Mansard and Wieber (IJRR 2014). The regularisation :math:`T_0` is in
every level's cost (docs/conventions.md: strict priorities). :mod:`vmwbc.wbc.cascade` solves a
hierarchy in cvxpy, :mod:`vmwbc.wbc.dense_hierarchy` as dense QPs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from vmwbc.errors import VmwbcInputError
from vmwbc.wbc.tasks import CoPTask, HandPositionTask, PostureTask, UprightTask, WaistHeightTask

#: The inequality constraints a level may hold instead of level 0: the joint limits' margin
#: (the acceleration bounds of a horizon) and the sole CoP limits are choices of the controller;
#: the friction cone and the torque limits are physics the robot cannot break, and stay hard.
SOFTENABLE = ("joint_limits", "sole_cop")
#: The levels of the default hierarchy, highest first, and the tasks each holds, by type.
DEFAULT_LEVELS = (
    ("balance", (CoPTask, WaistHeightTask, UprightTask)),
    ("hands and posture", (HandPositionTask, PostureTask)),
)


@dataclass(frozen=True)
class Level:
    """One level of a strict hierarchy: a name and the tasks (or softened constraints) in it."""

    name: str
    tasks: tuple[str, ...]

    def __post_init__(self) -> None:
        if isinstance(self.tasks, str) or not all(isinstance(t, str) for t in self.tasks):
            raise VmwbcInputError(f"level {self.name!r}: got tasks {self.tasks!r}, expected a "
                                  "list of task names")
        object.__setattr__(self, "tasks", tuple(self.tasks))
        if not self.tasks:
            raise VmwbcInputError(f"level {self.name!r}: got no tasks, expected at least one")


@dataclass(frozen=True)
class Hierarchy:
    """The levels below the hard constraints, highest priority first."""

    levels: tuple[Level, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "levels", tuple(self.levels))
        if not self.levels:
            raise VmwbcInputError("hierarchy: got no levels, expected at least one")
        seen: dict[str, str] = {}
        for level in self.levels:
            for task in level.tasks:
                if task in seen:
                    raise VmwbcInputError(f"hierarchy: task {task!r} is in two levels, "
                                          f"{seen[task]!r} and {level.name!r}")
                seen[task] = level.name

    @classmethod
    def of(cls, levels: Sequence[tuple[str, Sequence[str]]]) -> Hierarchy:
        """A hierarchy from ``[(name, [task, ...]), ...]``, highest first."""
        return cls(tuple(Level(name, tasks) for name, tasks in levels))


def default_hierarchy(tasks: Sequence[object]) -> Hierarchy:
    """Balance ≻ hands and posture over ``tasks``, each task placed by its type; empty levels
    left out."""
    levels = [(name, [task.name for task in tasks if isinstance(task, types)])
              for name, types in DEFAULT_LEVELS]
    placed = {name for _, names in levels for name in names}
    for task in tasks:
        if task.name not in placed:
            raise VmwbcInputError(f"task {task.name!r}: got a {type(task).__name__}, which no "
                                  "level of the default hierarchy holds; give a hierarchy")
    return Hierarchy.of([(name, names) for name, names in levels if names])


class LevelPlan(NamedTuple):
    """Where one level's objective comes from: indices into a step's costs and rows."""

    name: str
    costs: tuple[int, ...]
    rows: tuple[int, ...]


class CascadePlan(NamedTuple):
    """A hierarchy resolved against a QP's terms: the hard rows, then each level's terms.

    ``regularization`` are the cost terms of :math:`T_0`, in every level's cost.
    """

    hard_rows: tuple[int, ...]
    regularization: tuple[int, ...]
    levels: tuple[LevelPlan, ...]


def resolve(hierarchy: Hierarchy, task_names: Sequence[str], row_names: Sequence[str],
            n_regularization: int) -> CascadePlan:
    """Place a QP's tasks and constraint rows in ``hierarchy``'s levels.

    ``task_names`` are the names of the first cost terms, one per task, the last
    ``n_regularization`` terms are :math:`T_0`'s; ``row_names`` the constraint rows' names. Every
    task must be in a level, every name of a level a task or a row of :data:`SOFTENABLE`.
    """
    tasks = {name: k for k, name in enumerate(task_names)}
    rows = {name: k for k, name in enumerate(row_names)}
    softenable = {name: rows[name] for name in SOFTENABLE if name in rows}
    levels = []
    for level in hierarchy.levels:
        for name in level.tasks:
            if name not in tasks and name not in softenable:
                known = ", ".join([*tasks, *softenable])
                raise VmwbcInputError(f"level {level.name!r}: got {name!r}, expected a task or "
                                      f"a softenable constraint ({known})")
        levels.append(LevelPlan(level.name,
                                tuple(tasks[name] for name in level.tasks if name in tasks),
                                tuple(softenable[name] for name in level.tasks
                                      if name in softenable)))
    placed = {task for level in hierarchy.levels for task in level.tasks}
    for name in tasks:
        if name not in placed:
            raise VmwbcInputError(f"hierarchy: task {name!r} is in no level")
    soft = {k for level in levels for k in level.rows}
    n_tasks = len(task_names)
    return CascadePlan(tuple(k for k in range(len(row_names)) if k not in soft),
                       tuple(range(n_tasks, n_tasks + n_regularization)), tuple(levels))


def level_error(parts: Sequence[np.ndarray]) -> float:
    """A level's error: the norm of its weighted residuals and its slacks, stacked."""
    return float(np.sqrt(sum(float(part @ part) for part in parts)))


class LevelResult(NamedTuple):
    r"""How far one level got: its weighted error :math:`\lVert W^{1/2}(A\mathbb{X} - b)\rVert`
    (with the violation of its softened constraints), 0 when it is met; ``solved`` False when
    the levels above left it no room and their solution stands. Where there is no room, one
    path may call the level infeasible while the other returns the point above it: the same
    solution, not the same flag."""

    name: str
    error: float
    solved: bool


class CascadeResult(NamedTuple):
    """One cascade's solution: 𝕏's blocks (None on failure), a status, whether level 0 was
    feasible, each level's error, and the solver's own time summed over the levels, s."""

    blocks: dict[str, np.ndarray] | None
    status: str
    feasible: bool
    levels: tuple[LevelResult, ...]
    solver_time_s: float
