"""The data notebook 07 and the studies page load: re-run a sample of each stored study and check
that it matches (robustness.json in test_robustness.py), and that the tables derived from it are
those of the studies page (docs/studies.md).

Each file is written by a documented command (see the notebook's table and data/README.md).
Timing fields measure the machine, not the run, and are left out.
"""

from pathlib import Path

import pytest
from stored_studies import rerun, stored

from vmwbc.studies.summaries import largest_pushes, push_table, zone_shares, zone_table

STUDIES = (Path(__file__).resolve().parents[1] / "docs" / "studies.md").read_text()
MAPS = ("map_constrained_configuration_xy", "map_constrained_configuration_xz",
        "map_workspace_violation_xy", "map_workspace_violation_xz", "map_balance_perturbation_xy")


def index(name, **values):
    """The index of the stored variant of study ``name`` with these axis values."""
    (found,) = [r["index"] for r in stored(name)["variants"]
                if all(r["variant"].get(k) == v for k, v in values.items())]
    return found


def test_a_sensitivity_run_with_another_alpha_l_matches_the_stored_one(tmp_path):
    rerun("sensitivity_alpha_l", [index("sensitivity_alpha_l", alpha_l=30.0)], tmp_path)


def test_a_conflict_run_matches_the_stored_one(tmp_path):
    rerun("conflict", [index("conflict", scenario="conflict_together")], tmp_path)


def test_the_largest_push_is_survived_and_the_next_one_is_not(tmp_path):
    results = stored("pushes")["variants"]
    row = largest_pushes(results)[0]  # balance_perturbation, static, +y
    forces = [row["largest_push_survived_n"], row["largest_push_survived_n"] + 10.0]
    rerun("pushes", [r["index"] for r in results if r["variant"]["scenario"] == row["scenario"]
                     and r["variant"]["push"]["force"] in forces], tmp_path)
    assert push_table(largest_pushes(results), results[0]["variant"]["push"]).strip() in STUDIES


@pytest.mark.parametrize("name", MAPS)
def test_the_studies_page_shows_each_claim_map_s_shares(name):
    results = stored(name)["variants"]
    assert len(results) == 81
    assert zone_table(results[0]["variant"]["scenario"], zone_shares(results)).strip() in STUDIES
    assert (Path(__file__).resolve().parents[1] / "data" / "images" / f"{name}.png").exists()


def test_a_claim_map_cell_matches_the_stored_one(tmp_path):
    name = "map_constrained_configuration_xy"
    rerun(name, [index(name, goal_offset=[0.01, -0.03, 0.0])], tmp_path)
