"""The dense fast path (vmwbc.wbc.dense_qp): τ eliminated without changing the problem, and DAQP's
answer the minimiser.

The assembled QP in y = [q̈; w_e] must be eq. 4 written in fewer unknowns: with τ = T y + t₀, its
cost differs from the sum of the task terms and T₀ by a constant only, its rows are the
constraint rows, and the torque map solves the actuated rows of the equations of motion. The
solver is checked on problems whose minimiser is known another way (cvxpy with Clarabel). The
states and problems are fixed by their seeds.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np
import pinocchio as pin
import pytest

from vmwbc.model.robot import load_posture, load_robot
from vmwbc.runs.stack import balance_tasks
from vmwbc.wbc import dense_qp
from vmwbc.wbc.controller import WholeBodyQP


@pytest.fixture(scope="module")
def problem():
    robot = load_robot()
    rng = np.random.default_rng(0)
    q0 = robot.standing_configuration(load_posture())
    qp = WholeBodyQP(robot, balance_tasks(robot, q0))
    state = qp.dynamics(pin.integrate(robot.model, q0, 0.1 * rng.standard_normal(robot.nv)),
                        0.3 * rng.standard_normal(robot.nv))
    costs, rows = qp.terms(state, 0.5)
    dense, torques = dense_qp.assemble(qp.layout, costs, rows)
    return qp, costs, rows, dense, torques


def blocks(qp, y, torques):
    layout = qp.layout
    return {"qdd": y[layout.block("qdd")], "wrench": y[layout.block("wrench")],
            "tau": torques.torques(y)}


def task_cost(costs, x):
    """½ Σ (A x_b − b)ᵀ W (A x_b − b) over the task terms and T₀."""
    return sum(0.5 * term.weights @ (term.matrix @ x[term.block] - term.target) ** 2
               for term in costs)


def test_the_cost_in_y_is_eq_4_s_cost_up_to_a_constant(problem):
    qp, costs, _, dense, torques = problem
    rng = np.random.default_rng(1)
    ys = rng.standard_normal((4, dense.gradient.size))
    dense_cost = [0.5 * y @ dense.hessian @ y + dense.gradient @ y for y in ys]
    original = [task_cost(costs, blocks(qp, y, torques)) for y in ys]
    constant = np.array(original) - np.array(dense_cost)
    np.testing.assert_allclose(constant, constant[0], rtol=1e-9, atol=1e-9 * max(original))


def test_the_torque_map_solves_the_actuated_equations_of_motion(problem):
    qp, _, rows, dense, torques = problem
    (dynamics,) = [row for row in rows if row.name == "dynamics"]
    y = np.random.default_rng(2).standard_normal(dense.gradient.size)
    x = blocks(qp, y, torques)
    residual = sum(matrix @ x[block] for block, matrix in dynamics.blocks.items()) - dynamics.bound
    actuated = slice(qp.layout.nv - qp.layout.na, qp.layout.nv)
    np.testing.assert_allclose(residual[actuated], 0.0, atol=1e-9 * np.abs(dynamics.bound).max())


def test_the_rows_in_y_are_the_constraint_rows(problem):
    """Every row of C y against its bound is a row of eq. 4 at x = (q̈, w_e, T y + t₀)."""
    qp, _, rows, dense, torques = problem
    y = np.random.default_rng(3).standard_normal(dense.gradient.size)
    x = blocks(qp, y, torques)
    residuals = {row.name: sum(m @ x[b] for b, m in row.blocks.items()) - row.bound
                 for row in rows}
    base = slice(0, qp.layout.nv - qp.layout.na)
    expected_eq = np.concatenate([residuals["dynamics"][base] if row.name == "dynamics"
                                  else residuals[row.name] for row in rows if row.equality])
    expected_ineq = np.concatenate([residuals[row.name] for row in rows if not row.equality])
    dense_residual = dense.constraint_matrix @ y - dense.upper
    scale = max(1.0, np.abs(dense.upper).max())
    np.testing.assert_allclose(np.sort(dense_residual[:dense.n_eq]), np.sort(expected_eq),
                               atol=1e-9 * scale)
    np.testing.assert_allclose(np.sort(dense_residual[dense.n_eq:]), np.sort(expected_ineq),
                               atol=1e-9 * scale)


def random_qp(seed, n=6, n_eq=2, n_ineq=8):
    """A strictly convex QP with equalities and inequalities, feasible by construction."""
    rng = np.random.default_rng(seed)
    root = rng.standard_normal((n, n))
    matrix = rng.standard_normal((n_eq + n_ineq, n))
    feasible = rng.standard_normal(n)                     # a point that meets every row
    upper = matrix @ feasible + np.r_[np.zeros(n_eq), rng.uniform(0.0, 0.5, n_ineq)]
    lower = np.r_[upper[:n_eq], np.full(n_ineq, dense_qp.MINUS_INFINITY)]
    return dense_qp.DenseQP(root @ root.T + np.eye(n), rng.standard_normal(n) * 3, matrix,
                            lower, upper, n_eq)


@pytest.mark.parametrize("seed", range(5))
def test_daqp_finds_the_minimiser_cvxpy_finds(seed):
    problem = random_qp(seed)
    y = cp.Variable(problem.gradient.size)
    cp.Problem(cp.Minimize(0.5 * cp.quad_form(y, problem.hessian) + problem.gradient @ y),
               [problem.eq_matrix @ y == problem.eq_bound,
                problem.ineq_matrix @ y <= problem.ineq_bound]).solve(solver=cp.CLARABEL)
    solver = dense_qp.DenseSolver()
    first, status, _ = solver.solve(problem)
    assert status == "optimal"
    np.testing.assert_allclose(first, y.value, atol=1e-6)
    assert np.any(problem.ineq_matrix @ first > problem.ineq_bound - 1e-9)   # some row active
    again, _, _ = solver.solve(problem)                   # warm-started from its active set
    np.testing.assert_allclose(again, first, atol=1e-9)


def test_an_infeasible_problem_is_reported_not_solved():
    problem = random_qp(0)
    problem.constraint_matrix[-1] = -problem.constraint_matrix[-2]  # −g y ≤ h₂ and g y ≤ h₁ ...
    problem.upper[-1] = -problem.upper[-2] - 1.0                  # ... with h₁ + h₂ < 0
    solution, status, _ = dense_qp.DenseSolver().solve(problem)
    assert solution is None and status.startswith("daqp exit flag")
