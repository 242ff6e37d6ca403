"""The claims of §IV, judged on made-up metrics where the answer is known."""

import copy

import pytest

from vmwbc.runs.claims import CLAIMS, check_claims, results_table


def task(reached_at=None, deactivated_at=None, distance=0.05):
    return {"goal_reached": reached_at is not None, "min_goal_distance_m": distance,
            "final_goal_distance_m": distance, "reached_at_s": reached_at,
            "deactivated_at_s": deactivated_at}


def run(scenario, weights, tasks, lost=False, outside=False, joints=None):
    return {"scenario": scenario, "weights": weights, "status": "fell" if lost else "completed",
            "tasks": tasks,
            "balance": {"lost": lost, "max_foot_tilt_deg": 6.0 if lost else 0.1,
                        "waist_drop_m": 0.0, "cop_outside_support": outside},
            "joints": joints or {}, "qp": {"steps": 10, "failures": 0, "median_solve_ms": 1.0}}


def holds(runs):
    return {c["claim"]: c["holds"] for c in check_claims(runs)}


def test_workspace_violation_one_then_the_other():
    static = run("workspace_violation", "static",
                 {"left_hand": task(), "right_hand": task()})
    variable = run("workspace_violation", "variable",
                   {"left_hand": task(6.0, 6.0), "right_hand": task(5.0, 5.0)})
    assert all(holds([static, variable]).values())
    # both reached at once, no deactivation before the second: not "one then the other"
    together = copy.deepcopy(variable)
    together["tasks"]["right_hand"] = task(6.0, 6.0)
    assert not holds([static, together])[
        "variable: one hand reaches and is deactivated, then the other reaches too"]
    # the static run reaching one goal breaks the static claim
    lucky = copy.deepcopy(static)
    lucky["tasks"]["left_hand"] = task(4.0)
    assert not holds([lucky, variable])["static: neither hand reaches its goal"]


def joints(final_left_arm_deg):
    return {name: {"min_limit_distance_deg": value, "final_limit_distance_deg": value}
            for name, value in final_left_arm_deg.items()}


def test_constrained_configuration_joints_move_away():
    name = "the left-arm joints at their limits under static weights move away under variable"
    static = run("constrained_configuration", "static",
                 {"left_hand": task(3.0), "right_hand": task()},
                 joints=joints({"l_elbow": 0.2, "l_shoulder_roll": 30.0}))
    freed = run("constrained_configuration", "variable",
                {"left_hand": task(3.0), "right_hand": task(4.0)},
                joints=joints({"l_elbow": 12.0, "l_shoulder_roll": 30.0}))
    stuck = copy.deepcopy(freed)
    stuck["joints"] = joints({"l_elbow": 0.5, "l_shoulder_roll": 30.0})
    assert all(holds([static, freed]).values())
    assert not holds([static, stuck])[name]
    nothing_at_limit = copy.deepcopy(static)
    nothing_at_limit["joints"] = joints({"l_elbow": 5.0, "l_shoulder_roll": 30.0})
    assert not holds([nothing_at_limit, freed])[name]


@pytest.mark.parametrize(("lost", "outside"), [(True, False), (False, True), (True, True)])
def test_balance_perturbation_static_fails_by_fall_or_cop(lost, outside):
    static = run("balance_perturbation", "static", {"right_hand": task()}, lost, outside)
    variable = run("balance_perturbation", "variable", {"right_hand": task(7.0)})
    assert all(holds([static, variable]).values())
    fell_too = run("balance_perturbation", "variable", {"right_hand": task(7.0)}, lost=True)
    assert not holds([static, fell_too])["variable: the hand reaches its goal and balance is kept"]


def test_claims_need_both_runs_and_the_table_marks_each():
    static = run("balance_perturbation", "static", {"right_hand": task()}, lost=True)
    assert check_claims([static]) == []
    variable = run("balance_perturbation", "variable", {"right_hand": task()})
    claims = check_claims([static, variable])
    assert [c["holds"] for c in claims] == [True, False]
    table = results_table([static, variable], claims)
    assert "| yes |" in table and "| **no** |" in table
    assert {c.scenario for c in CLAIMS} == {
        "constrained_configuration", "workspace_violation", "balance_perturbation"}
