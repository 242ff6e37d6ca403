r"""Strict priorities, the reference formulation: a cascade of cvxpy QPs, one per level.

Level :math:`k` of a :class:`~vmwbc.wbc.hierarchy.Hierarchy` minimises its own tasks' weighted
error, with the regularisation :math:`T_0` as in eq. 4, subject to the hard constraints and to
the optima of the levels above, kept as constraints:

.. math::

    \min_{\mathbb{X},\,v_k}\ \tfrac12 \sum_{i \in k} \lVert W_i^{1/2}(A_i\mathbb{X} - b_i)\rVert^2
        + \tfrac12\lVert v_k\rVert^2 + w_0 T_0
    \quad\text{s.t.}\quad A\mathbb{X} = b,\ G\mathbb{X} \preceq h,\quad
    W_j^{1/2}(A_j\mathbb{X} - b_j) = r_j^*,\quad G_l\mathbb{X} \preceq h_l + v_l^*,\quad
    G_k\mathbb{X} \preceq h_k + v_k

for every task :math:`j` and softened constraint :math:`l` of the levels above. An equality-type
task keeps its weighted residual :math:`r_j^*` at the optimum its level reached; an inequality
(a constraint a level holds, :data:`~vmwbc.wbc.hierarchy.SOFTENABLE`) keeps its slack
:math:`v_l^*`, as in the HQP of Escande, Mansard and Wieber (IJRR 2014). A level that cannot be
met thus leaves its least-squares optimum to the levels below, and never fails; a level the
levels above leave no room (DAQP calls its degenerate problem infeasible) keeps their solution;
only level 0, the hard constraints in every level, can be infeasible, which the result reports
(docs/conventions.md: strict priorities, where :math:`T_0`'s place in every level is argued).

Each level's problem is built once with ``cp.Parameter`` s (DPP, as eq. 4 in
:mod:`vmwbc.wbc.controller`), the parameters shared by all levels; a step assigns them, then
solves the levels in order, each handing its optimum to the next. :class:`StrictWholeBodyQP` is
the controller; its fast path is :mod:`vmwbc.wbc.dense_hierarchy`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import cvxpy as cp
import numpy as np
import pinocchio as pin

from vmwbc.frames import SOLES
from vmwbc.model.dynamics import DynamicsState
from vmwbc.model.robot import Robot
from vmwbc.wbc.constraints import Constraint, ConstraintRows
from vmwbc.wbc.controller import (
    ControllerSettings,
    QPSolution,
    WholeBodyQP,
    assign_parameters,
)
from vmwbc.wbc.dense_hierarchy import DenseCascade
from vmwbc.wbc.hierarchy import (
    CascadePlan,
    CascadeResult,
    Hierarchy,
    LevelPlan,
    LevelResult,
    default_hierarchy,
    level_error,
    resolve,
)
from vmwbc.wbc.layout import BLOCKS, VariableLayout
from vmwbc.wbc.tasks import Task, TaskTerm

#: cvxpy's statuses that mean a problem has no feasible point.
INFEASIBLE = (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE)
#: DAQP's proximal weight through cvxpy. cvxpy adds variables of no quadratic cost, so DAQP runs
#: proximal iterations; at cvxpy's default (1e-5) they stopped short on some levels (3e-6 of ‖τ‖
#: off the fast path on a workspace-violation state) or found a degenerate last level infeasible
#: (the constrained configuration); at 1e-6 neither happened on the three scenarios' states.
SOLVER_OPTIONS = {"eps_prox": 1e-6}


class CascadeQP:
    """The levels of a hierarchy as cvxpy problems, built once, solved in order at each step.

    Args:
        layout: the blocks of 𝕏.
        costs, rows: one step's cost terms and constraint rows, for their shapes.
        plan: which terms and rows each level holds (:func:`~vmwbc.wbc.hierarchy.resolve`).
        solver: the solver cvxpy calls (DAQP, for the reason given in
            :class:`~vmwbc.wbc.controller.ControllerSettings`).
    """

    def __init__(self, layout: VariableLayout, costs: list[TaskTerm],
                 rows: list[ConstraintRows], plan: CascadePlan, solver: str = "DAQP") -> None:
        self.plan, self.solver = plan, solver
        self._cost_blocks = [term.block for term in costs]
        self.x = {b: cp.Variable(layout.block_size(b), name=b) for b in BLOCKS}
        # √W A and √W b of every term; the blocks and bound of every row.
        self._costs = [(cp.Parameter(t.matrix.shape), cp.Parameter(t.target.shape))
                       for t in costs]
        self._rows = [({name: cp.Parameter(m.shape) for name, m in row.blocks.items()},
                       cp.Parameter(row.bound.shape)) for row in rows]
        # The optimum of each level, kept below it: r* of its tasks, v* of its softened rows.
        self._kept_residual = {k: cp.Parameter(costs[k].target.shape)
                               for level in plan.levels for k in level.costs}
        self._kept_slack = {k: cp.Parameter(rows[k].bound.shape)
                            for level in plan.levels for k in level.rows}
        self._slack = {k: cp.Variable(rows[k].bound.shape, name=f"v_{rows[k].name}")
                       for level in plan.levels for k in level.rows}
        self.problems = [self._level_problem(k, rows) for k in range(len(plan.levels))]

    def _residual(self, k: int) -> cp.Expression:
        """Term k's weighted residual √W (A x_b − b)."""
        a, b = self._costs[k]
        return a @ self.x[self._cost_blocks[k]] - b

    def _lhs(self, k: int) -> cp.Expression:
        """Row k's left-hand side Σ_b C_b x_b."""
        blocks, _ = self._rows[k]
        return sum(blocks[name] @ self.x[name] for name in blocks)

    def _level_problem(self, index: int, rows: list[ConstraintRows]) -> cp.Problem:
        """Level ``index``'s problem: its tasks, T₀ and its slacks, the levels above kept."""
        level = self.plan.levels[index]
        objective = sum(0.5 * cp.sum_squares(self._residual(k))
                        for k in (*level.costs, *self.plan.regularization))
        objective += sum(0.5 * cp.sum_squares(self._slack[k]) for k in level.rows)
        hard = [self._lhs(k) == self._rows[k][1] if rows[k].equality
                else self._lhs(k) <= self._rows[k][1] for k in self.plan.hard_rows]
        kept = [self._residual(k) == self._kept_residual[k]
                for above in self.plan.levels[:index] for k in above.costs]
        kept += [self._lhs(k) <= self._rows[k][1] + self._kept_slack[k]
                 for above in self.plan.levels[:index] for k in above.rows]
        own = [self._lhs(k) <= self._rows[k][1] + self._slack[k] for k in level.rows]
        return cp.Problem(cp.Minimize(objective), [*hard, *kept, *own])

    def assign(self, costs: list[TaskTerm], rows: list[ConstraintRows]) -> None:
        """Give the parameters this step's values, the weights folded in (√W A, √W b)."""
        assign_parameters(self._costs, self._rows, costs, rows)

    def solve(self) -> CascadeResult:
        """Solve the levels in order, each keeping the optima of those above (never raises).

        A level below the first that the solver finds infeasible has no room left by the levels
        above (their optimum is one of its feasible points): the solution above it stands, and
        that level and the ones below are reported unsolved, their errors there.
        """
        results, solver_time, blocks = [], 0.0, None
        for index, (level, problem) in enumerate(zip(self.plan.levels, self.problems,
                                                     strict=True)):
            try:
                problem.solve(solver=self.solver, warm_start=True, **SOLVER_OPTIONS)
            except cp.error.SolverError as error:
                return CascadeResult(None, f"level {level.name}: solver error: {error}"
                                     .splitlines()[0], True, tuple(results), solver_time)
            stats = problem.solver_stats
            solver_time += (stats.setup_time or 0.0) + (stats.solve_time or math.nan)
            if index > 0 and problem.status in INFEASIBLE:
                results += [self._unsolved(below, blocks) for below in self.plan.levels[index:]]
                break
            if problem.status != cp.OPTIMAL:
                # The hard constraints are in every level: the first level finds them infeasible.
                feasible = not (index == 0 and problem.status in INFEASIBLE)
                status = (f"{problem.status}: the hard constraints" if not feasible
                          else f"level {level.name}: {problem.status}")
                return CascadeResult(None, status, feasible, tuple(results), solver_time)
            residuals = [self._residual(k).value for k in level.costs]
            slacks = [self._slack[k].value for k in level.rows]
            for k, residual in zip(level.costs, residuals, strict=True):
                self._kept_residual[k].value = residual
            for k, slack in zip(level.rows, slacks, strict=True):
                self._kept_slack[k].value = slack
            results.append(LevelResult(level.name, level_error([*residuals, *slacks]), True))
            blocks = {b: self.x[b].value.copy() for b in BLOCKS}
        return CascadeResult(blocks, cp.OPTIMAL, True, tuple(results), solver_time)

    def _unsolved(self, level: LevelPlan, blocks: dict[str, np.ndarray]) -> LevelResult:
        """A level left no room, its error at the solution of the levels above it."""
        residuals = [a.value @ blocks[self._cost_blocks[k]] - b.value
                     for k, (a, b) in ((k, self._costs[k]) for k in level.costs)]
        violations = [np.maximum(sum(self._rows[k][0][name].value @ blocks[name]
                                     for name in self._rows[k][0]) - self._rows[k][1].value, 0.0)
                      for k in level.rows]
        return LevelResult(level.name, level_error([*residuals, *violations]), False)


@dataclass(frozen=True)
class StrictSolution(QPSolution):
    """A :class:`~vmwbc.wbc.controller.QPSolution` with how far each level got.

    Attributes:
        levels: each level's name and error (0 when met), highest first; on failure, the levels
            solved before it.
        feasible: False when the hard constraints (level 0) had no solution.
    """

    levels: tuple[LevelResult, ...]
    feasible: bool


class StrictWholeBodyQP(WholeBodyQP):
    """The whole-body controller with strict priorities: the tasks of eq. 4 in levels.

    Args:
        robot, tasks, settings, soles, constraints: as for
            :class:`~vmwbc.wbc.controller.WholeBodyQP`;
            ``settings.qp`` chooses the path, 'dense' (:mod:`vmwbc.wbc.dense_hierarchy`) or
            'cvxpy' (:class:`CascadeQP`).
        hierarchy: the levels; by default balance ≻ hands and posture
            (:func:`~vmwbc.wbc.hierarchy.default_hierarchy`).

    As :class:`~vmwbc.wbc.controller.WholeBodyQP`, :meth:`solve` never raises: when the hard
    constraints are infeasible or a solver fails it returns the fallback torques, with
    ``feasible`` False in the first case.
    """

    def __init__(self, robot: Robot, tasks: Sequence[Task],
                 settings: ControllerSettings | None = None, soles: tuple[str, ...] = SOLES,
                 hierarchy: Hierarchy | None = None,
                 constraints: Sequence[Constraint] | None = None) -> None:
        super().__init__(robot, tasks, settings, soles, constraints)
        self.hierarchy = hierarchy or default_hierarchy(self.tasks)
        # The rows and their names are the same at every state: read them at the neutral one.
        neutral = self.dynamics(pin.neutral(robot.model), np.zeros(robot.nv))
        _, rows = self.terms(neutral, 0.0)
        self.plan = resolve(self.hierarchy, [task.name for task in self.tasks],
                            [row.name for row in rows], len(self._regularization_terms))
        self._cascade: CascadeQP | None = None
        self._dense_cascade: DenseCascade | None = None

    def solve(self, state: DynamicsState, t: float) -> StrictSolution:
        """Solve the cascade at ``state``, time ``t``; on failure return the fallback."""
        start = time.perf_counter()
        costs, rows = self.terms(state, t)
        if self.settings.qp == "cvxpy":
            if self._cascade is None:
                self._cascade = CascadeQP(self.layout, costs, rows, self.plan,
                                          self.settings.solver)
            self._cascade.assign(costs, rows)
            assembled = time.perf_counter()
            result = self._cascade.solve()
        else:
            if self._dense_cascade is None:
                self._dense_cascade = DenseCascade(self.layout, costs, rows, self.plan)
            self._dense_cascade.assemble(costs, rows)
            assembled = time.perf_counter()
            result = self._dense_cascade.solve()
        timings = (assembled - start, time.perf_counter() - assembled, result.solver_time_s)
        if result.blocks is not None:
            self._last_tau = result.blocks["tau"]
            return StrictSolution(result.blocks["qdd"], result.blocks["wrench"],
                                  result.blocks["tau"], result.status, True, *timings,
                                  levels=result.levels, feasible=True)
        self.failures += 1
        return StrictSolution(np.full(self.layout.nv, np.nan),
                              np.full(self.layout.n_wrench, np.nan), self.fallback_torques(state),
                              result.status, False, *timings, levels=result.levels,
                              feasible=result.feasible)
