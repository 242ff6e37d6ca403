"""The data notebook 07 loads: re-run a sample of sensitivity.json and pushes.json and check
that it matches (robustness.json is re-run whole by test_robustness.py).

Each file is written by a documented command (see the notebook's table and data/README.md).
Timing fields measure the machine, not the run, and are left out.
"""

import json
from pathlib import Path

import pytest

from vmwbc.studies.push_sweep import FORCE_STEP, MAX_FORCE, survives
from vmwbc.studies.sensitivity import run_conflict_case, run_sensitivity_case

DATA = Path(__file__).resolve().parents[1] / "data"
TIMING = ("wall_time_s", "median_solve_ms")


def stored(name):
    return json.loads((DATA / name).read_text())


def flat(value, prefix=""):
    """Nested dicts and lists as one {"a.b.0": leaf} dict, without the timing fields."""
    if isinstance(value, dict):
        items = [(k, v) for k, v in value.items() if k not in TIMING]
    elif isinstance(value, list):
        items = list(enumerate(value))
    else:
        return {prefix: value}
    return {key: leaf for k, v in items for key, leaf in flat(v, f"{prefix}.{k}").items()}


def same(rerun, saved):
    rerun, saved = flat(rerun), flat(saved)
    assert rerun.keys() == saved.keys()
    for key, value in saved.items():
        assert rerun[key] == (value if isinstance(value, bool | str | None)
                              else pytest.approx(value, rel=1e-6, abs=1e-9)), key


def entry(runs, **case):
    (run,) = [run for run in runs if all(run[k] == v for k, v in case.items())]
    return run


def test_a_sensitivity_run_with_another_alpha_l_matches_the_stored_one():
    saved = entry(stored("sensitivity.json")["sensitivity"], weights="variable", alpha_l=30.0)
    case = {k: saved[k] for k in ("weights", "beta", "alpha_l")}
    same(run_sensitivity_case(case), saved)


def test_a_conflict_run_matches_the_stored_one():
    saved = entry(stored("sensitivity.json")["conflict"], timing="together", weights="variable")
    case = {k: saved[k] for k in ("timing", "stagger_s", "weights")}
    same(run_conflict_case(case), saved)


def test_a_largest_push_is_survived_and_the_next_one_is_not():
    row = stored("pushes.json")[0]
    sign = 1.0 if row["direction"] == "+y" else -1.0
    force = row["largest_push_survived_n"]
    if force is not None:
        assert survives(row["scenario"], row["weights"], sign * force)
    stronger = FORCE_STEP if force is None else force + FORCE_STEP
    if stronger <= MAX_FORCE:
        assert not survives(row["scenario"], row["weights"], sign * stronger)
