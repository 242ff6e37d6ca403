"""Strict priorities: the levels as data, the cascade's lexicographic optimum on a 2-DoF problem,
and its two paths (cvxpy, dense) giving the same torques on states from the scenarios' runs.

The 2-DoF problem: 𝕏 = [q̈ (2), w (1), τ (2)] with τ = q̈ (M = I, h = 0) and w pinned to 0, so
that a task on q̈ is a point task in the plane. Its regularisation weights are 1e-9: they move a
level's optimum by about that much relative to the task weights (1), so the exact lexicographic
optima are asserted to 1e-6.
"""

from dataclasses import replace

import numpy as np
import pytest

from vmwbc import VmwbcInputError
from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import load_scenario
from vmwbc.wbc.cascade import CascadeQP, StrictWholeBodyQP
from vmwbc.wbc.constraints import ConstraintRows
from vmwbc.wbc.dense_hierarchy import DenseCascade
from vmwbc.wbc.hierarchy import Hierarchy, Level, default_hierarchy, resolve
from vmwbc.wbc.layout import BLOCKS, VariableLayout
from vmwbc.wbc.tasks import Regularization, TaskTerm

LAYOUT = VariableLayout(nv=2, n_wrench=1, na=2)
TOLERANCE = 1e-6


def point(name_rows, target, weights=None):
    """A task on q̈: rows · q̈ = target."""
    rows = np.atleast_2d(np.asarray(name_rows, dtype=float))
    weights = np.ones(len(rows)) if weights is None else np.asarray(weights, dtype=float)
    return TaskTerm("qdd", rows, np.asarray(target, dtype=float), weights)


def limits(rows, bound):
    """Inequality rows · q̈ ≤ bound, named as the joint limits (a constraint a level may hold)."""
    return ConstraintRows("joint_limits", {"qdd": np.atleast_2d(np.asarray(rows, dtype=float))},
                          np.asarray(bound, dtype=float), equality=False)


def toy_rows(extra=()):
    """τ = q̈ (M = I, h = 0), w = 0, and ``extra`` rows."""
    dynamics = ConstraintRows("dynamics", {"qdd": np.eye(2), "wrench": np.zeros((2, 1)),
                                           "tau": -np.eye(2)}, np.zeros(2), equality=True)
    pinned = ConstraintRows("rigid_contacts", {"wrench": np.ones((1, 1))}, np.zeros(1),
                            equality=True)
    return [dynamics, pinned, *extra]


def solve_both(tasks, rows, levels):
    """Both paths on the toy problem: ``tasks`` by name, ``levels`` as (name, [names])."""
    regularization = Regularization(qdd=1e-9, wrench=1e-9, tau=1e-9).terms(
        {b: LAYOUT.block_size(b) for b in BLOCKS})
    costs = [*tasks.values(), *regularization]
    plan = resolve(Hierarchy.of(levels), list(tasks), [row.name for row in rows],
                   len(regularization))
    reference = CascadeQP(LAYOUT, costs, rows, plan)
    reference.assign(costs, rows)
    fast = DenseCascade(LAYOUT, costs, rows, plan)
    fast.assemble(costs, rows)
    return reference.solve(), fast.solve()


def assert_optimum(results, qdd, errors):
    for result in results:
        assert result.status == "optimal" and result.feasible
        np.testing.assert_allclose(result.blocks["qdd"], qdd, atol=TOLERANCE)
        np.testing.assert_allclose(result.blocks["tau"], qdd, atol=TOLERANCE)  # τ = q̈
        np.testing.assert_allclose([level.error for level in result.levels], errors,
                                   atol=TOLERANCE)


LINE = point([1.0, 1.0], [1.0])  # q̈₁ + q̈₂ = 1


def test_the_higher_task_is_met_and_the_lower_gets_its_least_squares_optimum_on_it():
    # (2, 2) projected on the line: (0.5, 0.5), 1.5·√2 away.
    results = solve_both({"line": LINE, "point": point(np.eye(2), [2.0, 2.0])}, toy_rows(),
                         [("high", ["line"]), ("low", ["point"])])
    assert_optimum(results, [0.5, 0.5], [0.0, 1.5 * np.sqrt(2)])


def test_swapping_the_levels_meets_the_other_task():
    results = solve_both({"line": LINE, "point": point(np.eye(2), [2.0, 2.0])}, toy_rows(),
                         [("high", ["point"]), ("low", ["line"])])
    assert_optimum(results, [2.0, 2.0], [0.0, 3.0])


def test_the_weights_inside_a_level_are_kept():
    # min (x₁ − 2)² + 4 x₂² on x₁ + x₂ = 1: x₁ = 1.2, x₂ = −0.2.
    results = solve_both({"line": LINE, "point": point(np.eye(2), [2.0, 0.0], [1.0, 4.0])},
                         toy_rows(), [("high", ["line"]), ("low", ["point"])])
    assert_optimum(results, [1.2, -0.2], [0.0, np.sqrt(0.8**2 + 4 * 0.2**2)])


def test_one_level_is_the_weighted_qp():
    # Both tasks in one level, weights 1: the least-squares compromise of the three rows.
    tasks = {"line": LINE, "point": point(np.eye(2), [2.0, 2.0])}
    results = solve_both(tasks, toy_rows(), [("all", ["line", "point"])])
    rows = np.vstack([LINE.matrix, np.eye(2)])
    expected = np.linalg.lstsq(rows, [1.0, 2.0, 2.0], rcond=None)[0]
    residual = np.linalg.norm(rows @ expected - [1.0, 2.0, 2.0])
    assert_optimum(results, expected, [residual])


def test_a_lower_level_that_cannot_be_met_leaves_its_least_squares_optimum():
    # A hard limit x₁ ≤ 0.5 and the line above a point at x₁ = 3: x₁ stops at the limit.
    results = solve_both({"line": LINE, "far": point([1.0, 0.0], [3.0])},
                         toy_rows([limits([1.0, 0.0], [0.5])]),
                         [("high", ["line"]), ("low", ["far"])])
    assert_optimum(results, [0.5, 0.5], [0.0, 2.5])


def test_a_softened_inequality_keeps_its_least_violation_below_it():
    # The line above x ≤ 0 (softened): violated by (0.5, 0.5) at least; the point x₁ = 1 below
    # them must keep that violation, so it stays at (0.5, 0.5).
    results = solve_both({"line": LINE, "far": point([1.0, 0.0], [1.0])},
                         toy_rows([limits(np.eye(2), [0.0, 0.0])]),
                         [("line", ["line"]), ("limits", ["joint_limits"]), ("far", ["far"])])
    assert_optimum(results, [0.5, 0.5], [0.0, np.sqrt(0.5), 0.5])


def test_a_softened_inequality_above_a_task_holds():
    results = solve_both({"line": LINE}, toy_rows([limits(np.eye(2), [0.0, 0.0])]),
                         [("limits", ["joint_limits"]), ("line", ["line"])])
    assert_optimum(results, [0.0, 0.0], [0.0, 1.0])


def test_a_level_left_no_room_keeps_the_solution_above():
    # x₁ ≤ 0.5, x₂ ≤ 0.5 and the line x₁ + x₂ = 1 meet in one point: the point task below has
    # no room (the degenerate case: three active rows in the plane), whatever the solver makes
    # of it.
    results = solve_both({"line": LINE, "far": point(np.eye(2), [0.0, 0.0])},
                         toy_rows([limits(np.eye(2), [0.5, 0.5])]),
                         [("line", ["line"]), ("far", ["far"])])
    assert_optimum(results, [0.5, 0.5], [0.0, np.sqrt(0.5)])


def test_infeasible_hard_constraints_are_reported_not_raised():
    # x₁ ≤ −1 and x₁ ≥ 1.
    results = solve_both({"line": LINE}, toy_rows([limits([[1.0, 0.0], [-1.0, 0.0]],
                                                          [-1.0, -1.0])]),
                         [("high", ["line"])])
    for result in results:
        assert result.blocks is None and not result.feasible
        assert result.status.startswith("infeasible")


@pytest.mark.parametrize(("levels", "message"), [
    ([], "got no levels"),
    ([("empty", [])], "level 'empty': got no tasks"),
    ([("a", ["line"]), ("b", ["line"])], "task 'line' is in two levels, 'a' and 'b'"),
    ([("a", "line")], "expected a list of task names"),
])
def test_a_bad_hierarchy_is_a_one_line_error(levels, message):
    with pytest.raises(VmwbcInputError, match=message) as error:
        Hierarchy.of(levels)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize(("levels", "message"), [
    ([("a", ["line", "elbow"])], "level 'a': got 'elbow', expected a task or a softenable"),
    ([("a", ["line", "friction"])], "got 'friction'"),
    ([("a", ["point"])], "task 'line' is in no level"),
])
def test_a_hierarchy_must_fit_the_tasks(levels, message):
    with pytest.raises(VmwbcInputError, match=message):
        resolve(Hierarchy.of(levels), ["line", "point"], ["dynamics", "friction"], 3)


def test_a_level_is_frozen():
    level = Level("hands", ("left_hand",))
    with pytest.raises(AttributeError):
        level.name = "feet"


class Quiet:
    """A run observer that does nothing; the ones below do one thing each."""

    def start(self, setup):
        pass

    def step(self, sample, step):
        pass

    def event(self, event):
        pass

    def finish(self, metrics):
        pass


class Compare(Quiet):
    """Solves every ``every``-th step's state with both strict paths."""

    def __init__(self, every, hierarchy=None):
        self.every, self.n, self.checked = every, 0, []
        self.hierarchy = hierarchy  # None: the default levels

    def start(self, setup):
        controller = setup.controller
        self.fast = StrictWholeBodyQP(setup.robot, controller.tasks, controller.settings,
                                      hierarchy=self.hierarchy)
        self.reference = StrictWholeBodyQP(setup.robot, controller.tasks,
                                           replace(controller.settings, qp="cvxpy"),
                                           hierarchy=self.hierarchy)

    def step(self, sample, step):
        self.n += 1
        if self.n % self.every == 0:
            self.checked.append((self.fast.solve(step.state, step.t),
                                 self.reference.solve(step.state, step.t)))


RUNS = {  # scenario, weighting: the three of the comparison
    "balance perturbation": ("balance_perturbation", "static"),
    "workspace violation": ("workspace_violation", "variable"),
    "constrained configuration": ("constrained_configuration", "static"),
}
#: Every 10th control step (20 Hz of states): a cvxpy cascade costs ~10× a control step. (At
#: every step, `vmwbc bench` finds a few where the paths part: the xfail test below.)
EVERY = 10


@pytest.fixture(scope="module", params=sorted(RUNS))
def run(request):
    name, weights = RUNS[request.param]
    compare = Compare(EVERY)
    run_scenario(load_scenario(name), weights, observers=[compare])
    return request.param, compare.checked


def test_the_two_strict_paths_give_the_same_torques(run):
    _, checked = run
    assert len(checked) > 50
    for fast, reference in checked:
        assert fast.success and reference.success, (fast.status, reference.status)
        difference = np.linalg.norm(fast.tau - reference.tau)
        assert difference <= 1e-6 * np.linalg.norm(reference.tau)
        # Each level's error to the same 1e-6: relative, or in its tasks' units (m/s², weighted)
        # for an error near 0.
        np.testing.assert_allclose([level.error for level in fast.levels],
                                   [level.error for level in reference.levels], rtol=1e-6,
                                   atol=1e-6)


class CompareBetween(Compare):
    """Solves every step's state between two instants with both strict paths."""

    def __init__(self, start, stop, hierarchy=None):
        super().__init__(1, hierarchy)
        self.window = (start, stop)

    def step(self, sample, step):
        if self.window[0] <= step.t <= self.window[1]:
            super().step(sample, step)


#: The constrained configuration's tasks with the posture in a level of its own, below the hands.
POSTURE_LAST = Hierarchy.of([
    ("balance", ["cop", "waist_height", "upright_chest", "upright_waist"]),
    ("hands", ["left_hand", "right_hand"]), ("posture", ["posture"])])


def paths_on_degenerate_states(hierarchy):
    """Both paths at every step of 5.78–5.85 s of the constrained configuration with variable
    weights, where `vmwbc bench`'s every-step comparison, with the posture below the hands, found
    them apart by up to 2 % of ‖τ‖."""
    compare = CompareBetween(5.78, 5.85, hierarchy)
    run_scenario(load_scenario("constrained_configuration"), "variable", observers=[compare],
                 duration=5.85)
    assert len(compare.checked) > 10
    return compare.checked


@pytest.mark.xfail(strict=True, reason="open: where the levels above leave a posture level of "
                   "its own almost no room (joints at their limits, hands out of reach), one DAQP "
                   "path or the other misses its optimum (Clarabel, a third opinion, sides with "
                   "each in turn); docs/conventions.md: strict priorities")
def test_the_two_strict_paths_agree_on_degenerate_levels():
    for fast, reference in paths_on_degenerate_states(POSTURE_LAST):
        assert np.linalg.norm(fast.tau - reference.tau) <= 1e-6 * np.linalg.norm(reference.tau)


def test_the_default_levels_leave_no_degenerate_posture_level():
    """The same states under the default levels, the posture beside the hands: no level is left
    almost no room, and the two paths agree."""
    for fast, reference in paths_on_degenerate_states(None):
        assert np.linalg.norm(fast.tau - reference.tau) <= 1e-6 * np.linalg.norm(reference.tau)


def test_a_level_is_left_unmet_in_the_runs(run):
    """The states are not all easy ones: somewhere in each run a level below balance is not
    met (the hands' conflict, the reach against the limits, the posture under the sweep)."""
    _, checked = run
    assert any(level.error > 1e-3 for fast, _ in checked for level in fast.levels[1:])


def test_every_task_in_one_level_is_eq_4():
    """With one level, the cascade is the weighted QP of eq. 4: the same torques."""
    result = {}

    class Once(Quiet):
        def start(self, setup):
            controller = setup.controller
            self.strict = StrictWholeBodyQP(
                setup.robot, controller.tasks, controller.settings,
                hierarchy=Hierarchy.of([("all", [t.name for t in controller.tasks])]))
            self.soft = controller

        def step(self, sample, step):
            if "strict" not in result and step.t >= 1.0:
                result["strict"] = self.strict.solve(step.state, step.t)
                result["soft"] = self.soft.solve(step.state, step.t)

    run_scenario(load_scenario("constrained_configuration"), "static", observers=[Once()],
                 duration=1.1)
    strict, soft = result["strict"], result["soft"]
    assert np.linalg.norm(strict.tau - soft.tau) <= 1e-6 * np.linalg.norm(soft.tau)


def test_the_default_hierarchy_places_each_task_by_its_kind():
    setup = {}

    class Keep(Quiet):
        def start(self, s):
            setup["tasks"] = s.controller.tasks

    run_scenario(load_scenario("constrained_configuration"), "static", observers=[Keep()],
                 duration=0.01)
    levels = default_hierarchy(setup["tasks"]).levels
    assert [level.name for level in levels] == ["balance", "hands and posture"]
    assert set(levels[0].tasks) == {"cop", "waist_height", "upright_chest", "upright_waist"}
    # The posture with the hands, not below them: docs/conventions.md, strict priorities.
    assert set(levels[1].tasks) == {"left_hand", "right_hand", "posture"}
