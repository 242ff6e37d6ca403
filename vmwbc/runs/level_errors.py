r"""Each level's error at a run's own solution, for weighted runs as for strict ones.

A strict run reports, at every control step, each level's error: the norm of its tasks' weighted
residuals :math:`\lVert W^{1/2}(A\mathbb{X} - b)\rVert`, stacked
(:func:`~vmwbc.wbc.hierarchy.level_error`). A run of eq. 4 (static or variable weights) has no
levels; :class:`LevelErrors` follows a run of either kind and measures that same quantity for the
levels of a hierarchy at the solution the run applied, so that a weighted and a strict run can be
compared level by level (lesson 08). The weights are the run's own: under variable weights a
hand's residual is weighted by eq. 6, under static or strict ones by :math:`I/\beta`.
"""

from __future__ import annotations

import numpy as np

from vmwbc.errors import VmwbcInputError
from vmwbc.runs.control_loop import ControlStep
from vmwbc.runs.monitor import StepSample
from vmwbc.runs.runner import RunEvent, RunSetup
from vmwbc.wbc.controller import QPSolution
from vmwbc.wbc.hierarchy import Hierarchy, default_hierarchy, level_error
from vmwbc.wbc.tasks.term import TaskTerm


def weighted_residual(term: TaskTerm, solution: QPSolution) -> np.ndarray:
    r"""A task's weighted residual :math:`W^{1/2}(A x - b)` at ``solution``, ``x`` its block of
    𝕏 (eq. 2's error, weighted as in eq. 4)."""
    blocks = {"qdd": solution.qdd, "wrench": solution.wrench, "tau": solution.tau}
    return np.sqrt(term.weights) * (term.matrix @ blocks[term.block] - term.target)


class LevelErrors:
    """A run observer: each level's error at the run's solution, every ``every``-th step.

    Args:
        hierarchy: the levels to measure; by default balance ≻ hands and posture
            (:func:`~vmwbc.wbc.hierarchy.default_hierarchy`), the levels of a default strict run.
            Every name in it must be one of the run's tasks.
        every: measure one control step in this many (the first step is measured).

    Steps whose QP failed are left out (their solution is the fallback torques, no 𝕏).
    """

    def __init__(self, hierarchy: Hierarchy | None = None, every: int = 10) -> None:
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise VmwbcInputError(f"LevelErrors: got every={every!r}, expected a whole number "
                                  "≥ 1")
        self.hierarchy, self.every = hierarchy, every
        self.times: list[float] = []
        self.errors: list[list[float]] = []

    def start(self, setup: RunSetup) -> None:
        """Place the run's tasks in the levels; forget what an earlier run measured."""
        tasks = {task.name: task for task in setup.controller.tasks}
        self.hierarchy = self.hierarchy or default_hierarchy(list(tasks.values()))
        for level in self.hierarchy.levels:
            for name in level.tasks:
                if name not in tasks:
                    raise VmwbcInputError(f"level {level.name!r}: got {name!r}, expected one of "
                                          f"the run's tasks ({', '.join(tasks)})")
        self._tasks = [[tasks[name] for name in level.tasks] for level in self.hierarchy.levels]
        self._steps, self.times, self.errors = 0, [], []

    def step(self, sample: StepSample, step: ControlStep) -> None:
        """Measure every level at this step's solution, if this step is one to measure."""
        measured, self._steps = self._steps % self.every == 0, self._steps + 1
        if not measured or not step.solution.success:
            return
        self.times.append(step.t)
        self.errors.append([level_error([weighted_residual(task.term(step.state, step.t),
                                                           step.solution) for task in tasks])
                            for tasks in self._tasks])

    def event(self, event: RunEvent) -> None:
        """Nothing to do."""

    def finish(self, metrics: dict[str, object]) -> None:
        """Nothing to do."""

    def until(self, t: float) -> np.ndarray:
        """The errors measured at or before ``t``, one row per measured step, one column per
        level."""
        errors = np.array(self.errors, dtype=float).reshape(-1, len(self._tasks))
        return errors[np.array(self.times) <= t + 1e-9]

    def summary(self, until: float = np.inf) -> dict[str, dict[str, float]]:
        """Each level's mean and largest error over the measured steps (up to ``until``, s)."""
        errors = self.until(until)
        if not len(errors):
            raise VmwbcInputError(f"LevelErrors: no step measured up to {until:g} s")
        return {level.name: {"mean_error": float(errors[:, k].mean()),
                             "max_error": float(errors[:, k].max())}
                for k, level in enumerate(self.hierarchy.levels)}
