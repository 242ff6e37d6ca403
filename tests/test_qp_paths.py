"""The fast path and the cvxpy reference solve the same QP, also where constraints are active.

States are taken from scenario runs where a joint sits at its limit, where a sole's CoP is at the
sole's edge, and where a task has been deactivated; at each the two paths must give the same τ
to 1e-6 of ‖τ‖. Nothing here is timed.
"""

from dataclasses import replace

import numpy as np
import pytest

from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import load_scenario
from vmwbc.wbc import dense_qp
from vmwbc.wbc.controller import WholeBodyQP


class Compare:
    """A run observer that, at some instants, solves the step's state with the cvxpy path too.

    It compares during the run, because the tasks change as it goes (a deactivated task stays
    deactivated): after the run, a state from before a deactivation is a different QP.
    """

    def __init__(self, times):
        self.times, self.checked = times, []

    def start(self, setup):
        self.controller = setup.controller
        self.reference = WholeBodyQP(setup.robot, setup.controller.tasks,
                                     replace(setup.controller.settings, qp="cvxpy"))

    def step(self, sample, step):
        if any(abs(step.t - t) < 1e-9 for t in self.times):
            deactivated = any(not getattr(task, "active", True)
                              for task in self.controller.tasks)
            self.checked.append((step, self.reference.solve(step.state, step.t),
                                 active_groups(self.controller, step), deactivated))

    def event(self, event):
        pass

    def finish(self, metrics):
        pass


def active_groups(controller, step, tolerance=1e-7):
    """The names of the constraint groups with an active inequality row at the fast solution."""
    costs, rows = controller.terms(step.state, step.t)
    problem, _ = dense_qp.assemble(controller.layout, costs, rows)
    y = np.concatenate([step.solution.qdd, step.solution.wrench])
    slack = problem.ineq_bound - problem.ineq_matrix @ y
    groups, start = set(), 0
    for row in (row for row in rows if not row.equality):
        if (slack[start:start + row.bound.size] < tolerance).any():
            groups.add(row.name)
        start += row.bound.size
    return groups


CASES = {  # scenario, weighting, instants, the constraint group active there (or None)
    "a joint at its limit": ("constrained_configuration", "static", (3.0, 5.0), "joint_limits"),
    "a sole CoP at its edge": ("balance_perturbation_cop_limits", "static", (3.5, 4.5),
                               "sole_cop"),
    "a task deactivated": ("workspace_violation", "variable", (5.0, 7.0), None),
}


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request):
    name, weights, times, group = CASES[request.param]
    compare = Compare(times)
    run_scenario(load_scenario(name), weights, observers=[compare])
    assert len(compare.checked) == len(times)
    return compare.checked, group


def test_the_states_have_what_they_are_chosen_for(case):
    checked, group = case
    for _, _, groups, deactivated in checked:
        assert deactivated if group is None else group in groups


def test_the_two_paths_give_the_same_torques(case):
    checked, _ = case
    for step, expected, _, _ in checked:
        assert expected.success and step.solution.success
        difference = np.linalg.norm(step.solution.tau - expected.tau)
        assert difference <= 1e-6 * np.linalg.norm(expected.tau)


# ---- where only T₀ fixes the solution -----------------------------------------------------------

#: Two states of the workspace violation, a joint of the arm at its limit, where the two paths'
#: τ part by 2–4 % of ‖τ‖ (the largest found on every 5th step of the run).
INTERNAL_FORCE_TIMES = (2.27, 2.52)


def cost(problem: dense_qp.DenseQP, y: np.ndarray) -> float:
    """½ yᵀHy + fᵀy: eq. 4's cost in the fast path's unknowns."""
    return float(0.5 * y @ problem.hessian @ y + problem.gradient @ y)


@pytest.fixture(scope="module")
def internal_force_states():
    class Both(Compare):
        def step(self, sample, step):
            if any(abs(step.t - t) < 1e-9 for t in self.times):
                costs, rows = self.controller.terms(step.state, step.t)
                n_tasks = len(self.controller.tasks)  # then T₀'s terms, one per block
                layout = self.controller.layout
                (dynamics,) = [row for row in rows if row.name == "dynamics"]
                self.checked.append((step.solution, self.reference.solve(step.state, step.t),
                                     dense_qp.assemble(layout, costs, rows)[0],
                                     dense_qp.assemble(layout, costs[:n_tasks], rows)[0],
                                     dynamics.blocks["wrench"][:layout.nv - layout.na]))

    both = Both(INTERNAL_FORCE_TIMES)
    run_scenario(load_scenario("workspace_violation"), "variable", observers=[both],
                 duration=max(INTERNAL_FORCE_TIMES) + 0.05)
    assert len(both.checked) == len(INTERNAL_FORCE_TIMES)
    return both.checked


def test_where_only_the_regularisation_prices_a_direction_the_paths_part_along_it(
        internal_force_states):
    """With both feet down, the feet can squeeze against each other: a change of the contact
    wrenches that moves nothing, yet changes the legs' τ. The tasks barely see it, only T₀ prices
    it (contact wrenches at 1e-9, τ at 1e-8), so the solvers may stop apart along it: the τ
    differ by percents while the costs differ by 1e-8 (docs/conventions.md#internal-force)."""
    for fast, reference, problem, tasks_only, on_base in internal_force_states:
        assert fast.success and reference.success
        tau_part = np.linalg.norm(fast.tau - reference.tau) / np.linalg.norm(reference.tau)
        assert tau_part > 1e-2  # the state shows what it is chosen for
        # the wrenches differ by an internal force: the floating base's rows of the equations
        # of motion (Jcᵀ w on the base) do not see it (measured: under 1e-4 of its size)
        dw = reference.wrench - fast.wrench
        assert (np.linalg.norm(on_base @ dw)
                <= 1e-3 * np.linalg.norm(on_base, 2) * np.linalg.norm(dw))
        y_fast = np.concatenate([fast.qdd, fast.wrench])
        dy = np.concatenate([reference.qdd, reference.wrench]) - y_fast
        by_tasks = dy @ tasks_only.hessian @ dy
        by_everything = dy @ problem.hessian @ dy
        # the tasks charge the difference less than a hundredth of what T₀ does (measured: a
        # thousandth): it lies where only the regularisation prices the solution
        assert by_tasks <= 1e-2 * (by_everything - by_tasks)
        # the fast path's point is the optimum: the reference costs more by exactly the
        # quadratic ½ ΔyᵀHΔy, with no first-order term (to 1 %, for the solvers' own tolerance)
        excess = cost(problem, y_fast + dy) - cost(problem, y_fast)
        assert excess == pytest.approx(0.5 * by_everything, rel=1e-2)
