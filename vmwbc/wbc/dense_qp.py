r"""The QP of eq. 4 as dense matrices, solved by a dual active-set solver (DAQP): the fast path.

The cvxpy problem of :mod:`vmwbc.wbc.controller` is the readable specification; this module computes
the *same* solution from the *same* task terms and constraint rows, without cvxpy's
canonicalisation, and with the torques eliminated.

**Eliminating τ.** The actuated rows of the equations of motion,
:math:`M_a\ddot q - J_{c,a}^T w_e - \tau = -h_a`, give the torques as an affine function of
:math:`y = [\ddot q;\ w_e]`:

.. math::  \tau = T y + t_0,\qquad T = [M_a,\ -J_{c,a}^T],\quad t_0 = h_a.

Substituting it everywhere τ appears (its regularisation in :math:`T_0`, the torque limits) leaves
a QP in :math:`y` alone, 50 variables instead of 82, whose minimiser, with :math:`\tau = Ty+t_0`,
is the minimiser of eq. 4: the same problem, written in fewer unknowns. The base rows of the
equations of motion and the contact rows stay as equalities.

**Assembly.** A term :math:`\tfrac12 (A x_b - b)^T W (A x_b - b)` on the block :math:`x_b` adds
:math:`A^T W A` to the Hessian :math:`H` and :math:`-A^T W b` to the gradient :math:`f` (on τ,
with :math:`A T` for :math:`A` and :math:`b - A t_0` for :math:`b`), so the problem is

.. math::  \min_{y} \tfrac12 y^T H y + f^T y
           \quad\text{s.t.}\quad A y = b,\quad G y \preceq h.

The regularisation :math:`T_0` makes :math:`H` positive definite, as DAQP requires. The solver is
warm-started from the previous step's active set, which changes little from one step to the next.

**Speed.** The QP has the same shape at every step, so :class:`DenseAssembler` allocates its
matrices once and each step only writes the new numbers into them; the terms of one block are
stacked and multiplied once (:math:`H_{bb} = A_b^T W_b A_b` with every term's rows in
:math:`A_b`), rather than one product per term.
"""

from __future__ import annotations

from typing import NamedTuple

import daqp
import numpy as np

from vmwbc.wbc.constraints import ConstraintRows
from vmwbc.wbc.layout import BLOCKS, VariableLayout
from vmwbc.wbc.tasks import TaskTerm

#: DAQP's constraint senses: an inequality, an inequality active at the start, an equality.
INEQUALITY, ACTIVE, EQUALITY = 0, 1, 5
#: DAQP's exit flags that mean solved, and the one that means no point meets the constraints.
SOLVED = (1, 2)
INFEASIBLE = -1


class DenseQP(NamedTuple):
    """min ½ yᵀHy + fᵀy s.t. lower ≤ C y ≤ upper, in y = [q̈; w_e], all dense.

    The first ``n_eq`` rows of C are the equalities A y = b (there lower = upper = b), the rest the
    inequalities G y ≤ h (lower = −∞): the stacked form that DAQP takes.
    """

    hessian: np.ndarray
    gradient: np.ndarray
    constraint_matrix: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    n_eq: int

    @property
    def eq_matrix(self) -> np.ndarray:
        """A of A y = b."""
        return self.constraint_matrix[:self.n_eq]

    @property
    def eq_bound(self) -> np.ndarray:
        """b of A y = b."""
        return self.upper[:self.n_eq]

    @property
    def ineq_matrix(self) -> np.ndarray:
        """G of G y ≤ h."""
        return self.constraint_matrix[self.n_eq:]

    @property
    def ineq_bound(self) -> np.ndarray:
        """h of G y ≤ h."""
        return self.upper[self.n_eq:]


class TorqueMap(NamedTuple):
    """τ = T y + t₀: the torques as a function of y = [q̈; w_e]."""

    matrix: np.ndarray
    offset: np.ndarray

    def torques(self, y: np.ndarray) -> np.ndarray:
        """τ at ``y``."""
        return self.matrix @ y + self.offset


#: DAQP's −∞, the lower bound of an inequality row.
MINUS_INFINITY = -1e30


class DenseAssembler:
    """Writes each step's task terms and constraint rows into the dense QP, allocated once.

    The terms and rows must keep their sizes and order from step to step (they do: the QP of a
    run has a fixed shape). A :class:`DenseQP` returned by :meth:`assemble` is overwritten by the
    next call.

    Args:
        layout: the blocks of 𝕏.
        costs, rows: one step's terms and rows, for their shapes.
    """

    def __init__(
        self, layout: VariableLayout, costs: list[TaskTerm], rows: list[ConstraintRows]
    ) -> None:
        self.columns = {name: layout.block(name) for name in BLOCKS}
        n = layout.nv + layout.n_wrench
        self._actuated = slice(layout.nv - layout.na, layout.nv)
        # The base rows of the dynamics, which τ does not enter (Sᵀ is 0 there), are equalities;
        # its actuated rows become the torque map.
        self._base = slice(0, layout.nv - layout.na)
        (self._dynamics,) = [k for k, row in enumerate(rows) if row.name == "dynamics"]
        self._order = sorted(range(len(rows)), key=lambda k: not rows[k].equality)
        sizes = [self._base.stop if k == self._dynamics else rows[k].bound.size
                 for k in self._order]
        ends = np.cumsum(sizes)
        self._lines = [slice(end - size, end) for end, size in zip(ends, sizes, strict=True)]
        n_eq = sum(size for k, size in zip(self._order, sizes, strict=True) if rows[k].equality)
        self._terms_of = {block: [k for k, term in enumerate(costs) if term.block == block]
                          for block in BLOCKS}
        self._torques = TorqueMap(np.zeros((layout.na, n)), np.zeros(layout.na))
        self._problem = DenseQP(np.zeros((n, n)), np.zeros(n), np.zeros((int(ends[-1]), n)),
                                np.full(int(ends[-1]), MINUS_INFINITY),
                                np.zeros(int(ends[-1])), n_eq)

    def assemble(
        self, costs: list[TaskTerm], rows: list[ConstraintRows]
    ) -> tuple[DenseQP, TorqueMap]:
        """Stack the task terms into (H, f) and the constraint rows into C and its bounds, in y."""
        torques = self._torque_map(rows[self._dynamics])
        self._cost(costs, torques)
        problem = self._problem
        for k, lines in zip(self._order, self._lines, strict=True):
            row = rows[k]
            if k == self._dynamics:
                row = ConstraintRows(row.name, {name: row.blocks[name][self._base]
                                                for name in ("qdd", "wrench")},
                                     row.bound[self._base], True)
            self._write_row(row, lines, torques)
            if row.equality:
                problem.lower[lines] = problem.upper[lines]
        return problem, torques

    def _torque_map(self, dynamics: ConstraintRows) -> TorqueMap:
        """τ = T y + t₀ from the actuated rows of ``M q̈ − J_cᵀ w − Sᵀτ = −h``."""
        matrix, offset = self._torques
        matrix[:, self.columns["qdd"]] = dynamics.blocks["qdd"][self._actuated]
        matrix[:, self.columns["wrench"]] = dynamics.blocks["wrench"][self._actuated]
        offset[:] = -dynamics.bound[self._actuated]
        return self._torques

    def _cost(self, costs: list[TaskTerm], torques: TorqueMap) -> None:
        """H and f: per block b, the terms' rows stacked in A_b, H_bb += A_bᵀ W_b A_b."""
        hessian, gradient = self._problem.hessian, self._problem.gradient
        hessian[:] = 0.0
        gradient[:] = 0.0
        for block, indices in self._terms_of.items():
            if not indices:
                continue
            matrix = np.concatenate([costs[k].matrix for k in indices])
            target = np.concatenate([costs[k].target for k in indices])
            weights = np.concatenate([costs[k].weights for k in indices])
            columns = self.columns[block]
            if block == "tau":  # A τ − b = (A T) y − (b − A t₀)
                target = target - matrix @ torques.offset
                matrix = matrix @ torques.matrix
                columns = slice(None)
            weighted = weights[:, None] * matrix
            hessian[columns, columns] += matrix.T @ weighted
            gradient[columns] -= weighted.T @ target

    def _write_row(self, row: ConstraintRows, lines: slice, torques: TorqueMap) -> None:
        """Write one constraint's rows into C and its bound, τ replaced by T y + t₀."""
        matrix, bound = self._problem.constraint_matrix, self._problem.upper
        if "tau" in row.blocks:
            np.matmul(row.blocks["tau"], torques.matrix, out=matrix[lines])
            bound[lines] = row.bound - row.blocks["tau"] @ torques.offset
            for name, block_matrix in row.blocks.items():
                if name != "tau":
                    matrix[lines, self.columns[name]] += block_matrix
        else:
            for name, block_matrix in row.blocks.items():
                matrix[lines, self.columns[name]] = block_matrix
            bound[lines] = row.bound


def assemble(
    layout: VariableLayout, costs: list[TaskTerm], rows: list[ConstraintRows]
) -> tuple[DenseQP, TorqueMap]:
    """The dense QP of one step's terms and rows, in matrices of its own."""
    return DenseAssembler(layout, costs, rows).assemble(costs, rows)


class DenseSolver:
    """DAQP on a :class:`DenseQP`, warm-started from the active set of the previous solve."""

    def __init__(self) -> None:
        self._sense: np.ndarray | None = None
        #: DAQP's exit flag of the last solve (:data:`SOLVED`, or :data:`INFEASIBLE`…).
        self.exitflag: int | None = None

    def solve(self, problem: DenseQP) -> tuple[np.ndarray | None, str, float]:
        """The minimiser (or None), a status ('optimal' or DAQP's exit flag), and DAQP's own
        time for it (its setup and solve, as it reports them), s."""
        if self._sense is None or self._sense.size != problem.upper.size:
            self._sense = np.full(problem.upper.size, INEQUALITY, dtype=np.int32)
            self._sense[:problem.n_eq] = EQUALITY
        x, _, exitflag, info = daqp.solve(problem.hessian, problem.gradient,
                                          problem.constraint_matrix, problem.upper,
                                          problem.lower, self._sense)
        seconds = info["setup_time"] + info["solve_time"]
        self.exitflag = exitflag
        if exitflag not in SOLVED:
            self._sense = None
            return None, f"daqp exit flag {exitflag}", seconds
        # The next solve starts from this one's active inequalities (multiplier ≠ 0).
        multipliers = np.asarray(info["lam"])[problem.n_eq:]
        self._sense[problem.n_eq:] = np.where(multipliers != 0, ACTIVE, INEQUALITY)
        return np.asarray(x), "optimal", seconds
