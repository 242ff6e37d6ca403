r"""Strict priorities, the fast path: the cascade of :mod:`vmwbc.wbc.cascade` as dense QPs.

The same levels, the same terms and rows, the same kept optima, written in
:math:`y = [\ddot q;\ w_e]` with the torques eliminated as in :mod:`vmwbc.wbc.dense_qp`
(:math:`\tau = Ty + t_0`), and each level solved by DAQP from a cold start. Level :math:`k`'s QP
is in :math:`z = [y;\ v_k]`:

.. math::

    \min_z\ \tfrac12 y^T (H_0 + \bar A_k^T \bar A_k) y + (f_0 - \bar A_k^T \bar b_k)^T y
        + \tfrac12 \lVert v_k \rVert^2
    \quad\text{s.t.}\quad \text{level 0's rows},\quad
    \bar A_j y = \bar b_j + r_j^*,\quad \bar G_l y \le \bar h_l + v_l^*,\quad
    \bar G_k y - v_k \le \bar h_k

where :math:`H_0, f_0` are :math:`T_0`'s, :math:`\bar A_k = W_k^{1/2} A_k` stacks the level's
task rows with their weights folded in (in :math:`y`), :math:`\bar G_k, \bar h_k` its softened
constraints, and :math:`j, l` run over the levels above. :math:`T_0` makes every level's Hessian
positive definite, as DAQP requires.

**Cold starts.** Where the levels above leave a level almost no room (a joint at its limit under
a hand out of reach: the kept rows and the active limits are then more than the unknowns),
whether DAQP finds the room depends on where it starts. Warm-started from the previous step's
active set, it found room where the cvxpy cascade, which starts cold, did not, and the two
paths' τ parted by 40 %; started cold, they agree but on a few degenerate states, an open
problem (docs/conventions.md: strict priorities).

Why not DAQP's own hierarchical mode (its ``break_points``): it takes each level as constraints
to soften, normalises their rows, so that the weights inside a level are lost, and meets each
level to its primal tolerance (~1e-6), not to machine precision (docs/conventions.md: strict
priorities).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from vmwbc.wbc.constraints import ConstraintRows
from vmwbc.wbc.dense_qp import (
    INFEASIBLE,
    MINUS_INFINITY,
    DenseAssembler,
    DenseQP,
    DenseSolver,
    TorqueMap,
)
from vmwbc.wbc.hierarchy import CascadePlan, CascadeResult, LevelResult, level_error
from vmwbc.wbc.layout import BLOCKS, VariableLayout
from vmwbc.wbc.tasks import TaskTerm


class Rows(NamedTuple):
    """Rows ``matrix @ y`` against ``bound``, in y = [q̈; w_e]."""

    matrix: np.ndarray
    bound: np.ndarray


def in_y(blocks: dict[str, np.ndarray], bound: np.ndarray, torques: TorqueMap,
         columns: dict[str, slice]) -> Rows:
    """Rows Σ_b C_b x_b against ``bound`` in y, τ replaced by T y + t₀."""
    matrix = np.zeros((bound.size, torques.matrix.shape[1]))
    bound = np.array(bound, dtype=float)
    for name, block in blocks.items():
        if name == "tau":
            matrix += block @ torques.matrix
            bound -= block @ torques.offset
        else:
            matrix[:, columns[name]] += block
    return Rows(matrix, bound)


def stack(parts: list[Rows], n: int) -> Rows:
    """Rows one above the other (none: zero rows of width ``n``)."""
    if not parts:
        return Rows(np.zeros((0, n)), np.zeros(0))
    return Rows(np.vstack([p.matrix for p in parts]), np.concatenate([p.bound for p in parts]))


class LevelRows(NamedTuple):
    """One level's objective in y: its weighted task rows Ā, b̄ and its softened rows Ḡ, h̄."""

    tasks: Rows
    softened: Rows


class DenseCascade:
    """The cascade of a hierarchy as dense QPs, one DAQP solve per level.

    Args:
        layout: the blocks of 𝕏.
        costs, rows: one step's cost terms and constraint rows, for their shapes.
        plan: which terms and rows each level holds (:func:`~vmwbc.wbc.hierarchy.resolve`).
    """

    def __init__(self, layout: VariableLayout, costs: list[TaskTerm],
                 rows: list[ConstraintRows], plan: CascadePlan) -> None:
        self.plan = plan
        self.columns = {name: layout.block(name) for name in BLOCKS}
        self._n = layout.nv + layout.n_wrench
        self._hard = DenseAssembler(layout, *self._level_zero(costs, rows))
        self._levels: list[LevelRows] = []

    def _level_zero(self, costs: list[TaskTerm], rows: list[ConstraintRows]
                    ) -> tuple[list[TaskTerm], list[ConstraintRows]]:
        """T₀'s terms and the hard rows."""
        return ([costs[k] for k in self.plan.regularization],
                [rows[k] for k in self.plan.hard_rows])

    def assemble(self, costs: list[TaskTerm], rows: list[ConstraintRows]) -> None:
        """T₀ and the hard rows as in eq. 4's fast path; each level's rows in y."""
        self._zero, self._torques = self._hard.assemble(*self._level_zero(costs, rows))
        self._levels = []
        for level in self.plan.levels:
            tasks = []
            for k in level.costs:
                root = np.sqrt(costs[k].weights)
                tasks.append(in_y({costs[k].block: root[:, None] * costs[k].matrix},
                                  root * costs[k].target, self._torques, self.columns))
            softened = [in_y(rows[k].blocks, rows[k].bound, self._torques, self.columns)
                        for k in level.rows]
            self._levels.append(LevelRows(stack(tasks, self._n), stack(softened, self._n)))

    def _level_qp(self, level: LevelRows, kept_tasks: Rows, kept_softened: Rows) -> DenseQP:
        """Level k's QP in z = [y; v_k]: its objective, level 0 and the levels above kept."""
        n, n_slack = self._n, level.softened.bound.size
        zero = self._zero
        hessian = np.zeros((n + n_slack, n + n_slack))
        hessian[:n, :n] = zero.hessian + level.tasks.matrix.T @ level.tasks.matrix
        hessian[n:, n:] = np.eye(n_slack)
        gradient = np.concatenate([zero.gradient - level.tasks.matrix.T @ level.tasks.bound,
                                   np.zeros(n_slack)])
        slack_columns = np.vstack([np.zeros((zero.upper.size + kept_tasks.bound.size
                                             + kept_softened.bound.size, n_slack)),
                                   -np.eye(n_slack)])
        matrix = np.hstack([np.vstack([zero.eq_matrix, kept_tasks.matrix, zero.ineq_matrix,
                                       kept_softened.matrix, level.softened.matrix]),
                            slack_columns])
        n_eq = zero.n_eq + kept_tasks.bound.size
        upper = np.concatenate([zero.eq_bound, kept_tasks.bound, zero.ineq_bound,
                                kept_softened.bound, level.softened.bound])
        lower = np.concatenate([upper[:n_eq], np.full(upper.size - n_eq, MINUS_INFINITY)])
        return DenseQP(hessian, gradient, matrix, lower, upper, n_eq)

    def solve(self) -> CascadeResult:
        """Solve the levels assembled by :meth:`assemble` in order, each keeping the optima of
        those above (never raises); a level left no room as in
        :meth:`~vmwbc.wbc.cascade.CascadeQP.solve`."""
        kept_tasks, kept_softened = stack([], self._n), stack([], self._n)
        results, solver_time, y = [], 0.0, np.zeros(self._n)
        for index, (plan, level) in enumerate(zip(self.plan.levels, self._levels, strict=True)):
            solver = DenseSolver()  # a cold start: see the module's docstring
            z, status, seconds = solver.solve(self._level_qp(level, kept_tasks, kept_softened))
            solver_time += seconds
            if z is None and index > 0 and solver.exitflag == INFEASIBLE:
                results += [LevelResult(below.name, self._error_at(rows, y), False)
                            for below, rows in zip(self.plan.levels[index:],
                                                   self._levels[index:], strict=True)]
                break
            if z is None:
                feasible = not (index == 0 and solver.exitflag == INFEASIBLE)
                status = ("infeasible: the hard constraints" if not feasible
                          else f"level {plan.name}: {status}")
                return CascadeResult(None, status, feasible, tuple(results), solver_time)
            y, slack = z[:self._n], z[self._n:]
            residual = level.tasks.matrix @ y - level.tasks.bound
            kept_tasks = stack([kept_tasks, Rows(level.tasks.matrix,
                                                 level.tasks.bound + residual)], self._n)
            kept_softened = stack([kept_softened, Rows(level.softened.matrix,
                                                       level.softened.bound + slack)], self._n)
            results.append(LevelResult(plan.name, level_error([residual, slack]), True))
        blocks = {"qdd": y[self.columns["qdd"]], "wrench": y[self.columns["wrench"]],
                  "tau": self._torques.torques(y)}
        return CascadeResult(blocks, "optimal", True, tuple(results), solver_time)

    @staticmethod
    def _error_at(level: LevelRows, y: np.ndarray) -> float:
        """A level's error at ``y``: its weighted residuals and its constraints' violations."""
        return level_error([level.tasks.matrix @ y - level.tasks.bound,
                            np.maximum(level.softened.matrix @ y - level.softened.bound, 0.0)])
