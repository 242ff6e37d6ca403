r"""The QP of eq. 4 as dense matrices, solved by a dual active-set solver (DAQP): the fast path.

The cvxpy problem of :mod:`vmwbc.controller` is the readable specification; this module computes
the *same* solution from the *same* task terms and constraint rows, without cvxpy's
canonicalisation. A term :math:`\tfrac12 (A x_b - b)^T W (A x_b - b)` on the block :math:`x_b` of
:math:`\mathbb{X}` adds :math:`A^T W A` to the Hessian :math:`H` and :math:`-A^T W b` to the
gradient :math:`f` at the rows and columns of that block, so the problem is

.. math::  \min_{\mathbb{X}} \tfrac12 \mathbb{X}^T H \mathbb{X} + f^T\mathbb{X}
           \quad\text{s.t.}\quad A\mathbb{X} = b,\quad G\mathbb{X} \preceq h.

The regularisation :math:`T_0` makes :math:`H` positive definite, as DAQP requires. The solver is
warm-started from the previous step's active set, which changes little from one millisecond to
the next.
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
    """min ½ xᵀHx + fᵀx s.t. A x = b, G x ≤ h, all dense."""

    hessian: np.ndarray
    gradient: np.ndarray
    eq_matrix: np.ndarray
    eq_bound: np.ndarray
    ineq_matrix: np.ndarray
    ineq_bound: np.ndarray


def assemble(layout: VariableLayout, costs: list[TaskTerm], rows: list[ConstraintRows]) -> DenseQP:
    """Stack the task terms into (H, f) and the constraint rows into (A, b) and (G, h)."""
    hessian = np.zeros((layout.size, layout.size))
    gradient = np.zeros(layout.size)
    for term in costs:
        block = layout.block(term.block)
        weighted = term.weights[:, None] * term.matrix
        hessian[block, block] += term.matrix.T @ weighted
        gradient[block] -= weighted.T @ term.target

    def stacked(equality: bool) -> tuple[np.ndarray, np.ndarray]:
        chosen = [row for row in rows if row.equality == equality]
        matrix = np.zeros((sum(row.bound.size for row in chosen), layout.size))
        start = 0
        for row in chosen:
            for name, block_matrix in row.blocks.items():
                matrix[start:start + row.bound.size, layout.block(name)] = block_matrix
            start += row.bound.size
        return matrix, np.concatenate([row.bound for row in chosen])

    return DenseQP(hessian, gradient, *stacked(True), *stacked(False))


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
