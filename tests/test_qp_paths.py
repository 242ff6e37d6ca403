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
