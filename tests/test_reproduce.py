"""`vmwbc reproduce`: the six runs of §IV (and the hard-CoP-limit variant), a strict run of each
scenario beside them, their recordings, figures and tables; each claim of §IV is asserted, the
strict runs' table is what their metrics say, and the README shows the tables."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from vmwbc.runs.claims import CLAIMS, balanced, reached
from vmwbc.runs.scenario import load_scenario
from vmwbc.runs.stack import ALL_WEIGHTINGS
from vmwbc.studies.reproduce import REPRODUCED, reproduce

README = Path(__file__).resolve().parent.parent / "README.md"
RERUN = Path(sys.executable).parent / "rerun"
KEYS = {"scenario", "weights", "status", "sim_time_s", "wall_time_s", "tasks", "balance", "qp"}
TASK_KEYS = {"goal_reached", "min_goal_distance_m", "final_goal_distance_m", "reached_at_s",
             "deactivated_at_s"}
BALANCE_KEYS = {"lost", "max_foot_tilt_deg", "waist_drop_m", "cop_outside_support"}
#: Claims of §IV that do not hold on this robot, and why (docs/results.md): asserted not to hold,
#: so that a change that makes one hold is noticed and this list (and that page) updated.
NOT_HOLDING: dict[tuple[str, str], str] = {
    ("constrained_configuration",
     "the left-arm joints at their limits under static weights move away under variable"):
        "the conflict bends the torso forward 60-70°, which holds the left shoulder pitch at "
        "its limit whatever the weights",
    ("balance_perturbation_cop_limits",
     "static: balance is lost or the CoP leaves the polygon of support, the hand misses"):
        "with hard sole CoP limits the QP never asks a sole for a CoP outside it: the static run "
        "keeps its balance and reaches the goal",
}


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("results")
    return out, reproduce(out, jobs=2, progress=lambda line: None)


def test_every_run_writes_its_metrics_with_the_issue_keys(reproduction):
    out, report = reproduction
    assert len(report["runs"]) == len(ALL_WEIGHTINGS) * len(REPRODUCED)
    assert {(run["scenario"], run["weights"]) for run in report["runs"]} == {
        (scenario, weights) for scenario in REPRODUCED for weights in ALL_WEIGHTINGS}
    for run in report["runs"]:
        saved = json.loads((out / f"{run['scenario']}_{run['weights']}.json").read_text())
        assert saved == run and KEYS <= set(run)
        assert run["status"] in ("completed", "fell")
        assert {"left_hand", "right_hand"} >= set(run["tasks"])
        for task in run["tasks"].values():
            assert set(task) == TASK_KEYS
            assert task["goal_reached"] == (task["min_goal_distance_m"] <= 0.03)
        assert BALANCE_KEYS <= set(run["balance"])
        assert run["balance"]["lost"] == (run["status"] == "fell")
        assert run["qp"]["steps"] == round(run["sim_time_s"] * load_scenario(
            run["scenario"]).control_rate)


def test_a_completed_run_lasts_the_longest_trajectory_plus_one_second(reproduction):
    _, report = reproduction
    for run in report["runs"]:
        if run["status"] == "completed":
            assert run["sim_time_s"] == pytest.approx(load_scenario(run["scenario"]).duration)


def test_every_recording_verifies_and_is_under_40_mb(reproduction):
    out, report = reproduction
    recordings = [out / f"{run['scenario']}_{run['weights']}.rrd" for run in report["runs"]]
    for path in recordings:
        assert path.stat().st_size <= 40e6
    done = subprocess.run([str(RERUN), "rrd", "verify", *map(str, recordings)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert not list(out.glob("*.partial")) and not list(out.glob(".*tmp*"))


def test_the_figures_and_the_table_are_written(reproduction):
    out, report = reproduction
    for name in ("fig1_variance_and_weights", *REPRODUCED):
        assert (out / f"{name}.png").stat().st_size > 10_000
    assert (out / "results.md").read_text() == report["table"]


def test_the_strict_table_says_what_each_strict_run_measured(reproduction):
    _, report = reproduction
    rows = {line.split(" | ")[0].strip("| "): line.split(" | ")
            for line in report["table"].split("| Scenario (strict) |")[1].splitlines()[2:]}
    strict = [run for run in report["runs"] if run["weights"] == "strict"]
    assert sorted(rows) == sorted(REPRODUCED) == sorted(run["scenario"] for run in strict)
    for run in strict:
        _, status, hands, balance, errors, unsolved, infeasible = rows[run["scenario"]]
        assert status.startswith(run["status"])
        assert hands.split(", ") == ([hand.split("_")[0] for hand in run["tasks"]
                                      if reached(run, hand)] or ["none"])
        assert balance == ("yes" if balanced(run) else "no")
        levels = run["hierarchy"]["levels"]
        assert [part.split(" (")[0].rsplit(" ", 1)[0] for part in errors.split("), ")] == list(
            levels)
        assert unsolved == ", ".join(str(level["unsolved_steps"]) for level in levels.values())
        assert infeasible.strip(" |") == str(run["hierarchy"]["infeasible_steps"])
    assert not any("strict" in claim["claim"] for claim in report["claims"])


def test_the_readme_shows_the_table_that_reproduce_writes(reproduction):
    _, report = reproduction
    text = README.read_text()
    start, end = "<!-- results:start -->\n", "<!-- results:end -->"
    assert start in text and end in text
    assert text.split(start)[1].split(end)[0].strip() == report["table"].strip()


CASES = [(scenario, claim.text) for scenario in REPRODUCED
         for claim in CLAIMS if claim.scenario == load_scenario(scenario).claims]


@pytest.mark.parametrize(("scenario", "claim"), CASES)
def test_each_claim_of_section_iv(reproduction, scenario, claim):
    _, report = reproduction
    (holds,) = [c["holds"] for c in report["claims"]
                if c["scenario"] == scenario and c["claim"] == claim]
    if (scenario, claim) in NOT_HOLDING:
        assert not holds, f"now holds: update NOT_HOLDING and docs/results.md ({claim})"
    else:
        assert holds, claim
