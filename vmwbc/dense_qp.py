r"""The QP of eq. 4 as dense matrices, solved by a dual active-set solver (DAQP): the fast path.

The cvxpy problem of :mod:`vmwbc.controller` is the readable specification; this module computes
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
"""

from __future__ import annotations

from typing import NamedTuple

import daqp
import numpy as np

from vmwbc.constraints import ConstraintRows
from vmwbc.layout import VariableLayout
from vmwbc.tasks import TaskTerm

#: DAQP's constraint senses: an inequality, an inequality active at the start, an equality.
INEQUALITY, ACTIVE, EQUALITY = 0, 1, 5
#: DAQP's exit flags that mean solved.
SOLVED = (1, 2)


class DenseQP(NamedTuple):
    """min ½ yᵀHy + fᵀy s.t. A y = b, G y ≤ h, all dense, in y = [q̈; w_e]."""

    hessian: np.ndarray
    gradient: np.ndarray
    eq_matrix: np.ndarray
    eq_bound: np.ndarray
    ineq_matrix: np.ndarray
    ineq_bound: np.ndarray


class TorqueMap(NamedTuple):
    """τ = T y + t₀: the torques as a function of y = [q̈; w_e]."""

    matrix: np.ndarray
    offset: np.ndarray

    def torques(self, y: np.ndarray) -> np.ndarray:
        """τ at ``y``."""
        return self.matrix @ y + self.offset


def torque_map(layout: VariableLayout, dynamics: ConstraintRows) -> TorqueMap:
    """τ = T y + t₀ from the actuated rows of the dynamics, ``M q̈ − J_cᵀ w − Sᵀτ = −h``."""
    actuated = slice(layout.nv - layout.na, layout.nv)
    matrix = np.hstack([dynamics.blocks["qdd"][actuated], dynamics.blocks["wrench"][actuated]])
    return TorqueMap(matrix, -dynamics.bound[actuated])


def assemble(
    layout: VariableLayout, costs: list[TaskTerm], rows: list[ConstraintRows]
) -> tuple[DenseQP, TorqueMap]:
    """Stack the task terms into (H, f) and the constraint rows into (A, b) and (G, h), in y."""
    (dynamics,) = [row for row in rows if row.name == "dynamics"]
    torques = torque_map(layout, dynamics)
    n = layout.nv + layout.n_wrench
    hessian, gradient = np.zeros((n, n)), np.zeros(n)
    for term in costs:
        if term.block == "tau":
            matrix = term.matrix @ torques.matrix
            weighted = term.weights[:, None] * matrix
            hessian += matrix.T @ weighted
            gradient -= weighted.T @ (term.target - term.matrix @ torques.offset)
        else:
            block = layout.block(term.block)
            weighted = term.weights[:, None] * term.matrix
            hessian[block, block] += term.matrix.T @ weighted
            gradient[block] -= weighted.T @ term.target
    base = slice(0, layout.nv - layout.na)  # the rows of the dynamics that τ does not enter
    rows = [ConstraintRows(dynamics.name, {b: m[base] for b, m in dynamics.blocks.items()},
                           dynamics.bound[base], True) if row is dynamics else row
            for row in rows]

    def stacked(equality: bool) -> tuple[np.ndarray, np.ndarray]:
        chosen = [row for row in rows if row.equality == equality]
        matrix = np.zeros((sum(row.bound.size for row in chosen), n))
        bound = np.concatenate([row.bound for row in chosen])
        start = 0
        for row in chosen:
            lines = slice(start, start + row.bound.size)
            for name, block_matrix in row.blocks.items():
                if name == "tau":
                    matrix[lines] += block_matrix @ torques.matrix
                    bound[lines] -= block_matrix @ torques.offset
                else:
                    matrix[lines, layout.block(name)] = block_matrix
            start += row.bound.size
        return matrix, bound

    return DenseQP(hessian, gradient, *stacked(True), *stacked(False)), torques


class DenseSolver:
    """DAQP on a :class:`DenseQP`, warm-started from the active set of the previous solve."""

    def __init__(self) -> None:
        self._sense: np.ndarray | None = None

    def solve(self, problem: DenseQP) -> tuple[np.ndarray | None, str]:
        """The minimiser (or None) and a status: 'optimal' or DAQP's exit flag."""
        n_eq, n_ineq = problem.eq_bound.size, problem.ineq_bound.size
        matrix = np.vstack([problem.eq_matrix, problem.ineq_matrix])
        upper = np.concatenate([problem.eq_bound, problem.ineq_bound])
        lower = np.concatenate([problem.eq_bound, np.full(n_ineq, -1e30)])
        sense = np.concatenate([np.full(n_eq, EQUALITY), np.full(n_ineq, INEQUALITY)])
        if self._sense is not None and self._sense.size == sense.size:
            sense[n_eq:] = self._sense[n_eq:] & ACTIVE
        x, _, exitflag, info = daqp.solve(problem.hessian, problem.gradient, matrix, upper, lower,
                                          sense.astype(np.int32))
        if exitflag not in SOLVED:
            self._sense = None
            return None, f"daqp exit flag {exitflag}"
        self._sense = np.concatenate([np.full(n_eq, EQUALITY),
                                      (np.asarray(info["lam"])[n_eq:] != 0).astype(int)])
        return np.asarray(x), "optimal"
