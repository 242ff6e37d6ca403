"""The claim maps' strict layer: strict priorities against variable weights on the same goals.

The categories and the reasons are checked on a hand-made collated input that reaches each of
them; the stored strict maps (data/claim_maps/map_*_strict.json) give the tables of the studies
page and the README's figures, and one stored cell re-run gives the stored result; bad input to
``--compare-with`` is one line and exit code 2, before any run.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_hex
from stored_studies import rerun, stored

from vmwbc.cli import main
from vmwbc.errors import VmwbcInputError
from vmwbc.studies.strict_layer import (
    CATEGORIES,
    CATEGORY_COLOURS,
    category_shares,
    compare,
    failures,
    layer_figure,
    layer_summary,
)
from vmwbc.studies.study import load_study

ROOT = Path(__file__).resolve().parents[1]
STUDIES = (ROOT / "docs" / "studies.md").read_text()
MAPS = ("map_constrained_configuration_xy", "map_constrained_configuration_xz",
        "map_workspace_violation_xy", "map_workspace_violation_xz", "map_balance_perturbation_xy")


def run(weights, missed=(), lost=False, cop_outside=False):
    """A run's metrics as far as the layer reads them: two hands, ``missed`` 4 cm short."""
    tasks = {hand: {"goal_reached": hand not in missed,
                    "min_goal_distance_m": 0.04 if hand in missed else 0.01}
             for hand in ("left_hand", "right_hand")}
    return {"weights": weights, "tasks": tasks,
            "balance": {"lost": lost, "cop_outside_support": cop_outside}}


def result(offset, *runs):
    return {"variant": {"scenario": "s", "goal_offset": list(offset)}, "runs": list(runs),
            "claims": []}


#: One cell per category, and one more outside ±2 cm: (offset, strict run, variable run).
TINY = [((0.0, 0.0, 0.0), run("strict"), run("variable")),
        ((0.01, 0.0, 0.0), run("strict"), run("variable", lost=True)),
        ((0.0, 0.02, 0.0), run("strict", missed=("right_hand",)), run("variable")),
        ((0.03, 0.0, 0.0), run("strict", cop_outside=True), run("variable", missed=(
            "left_hand", "right_hand")))]


def tiny_cells():
    strict = [result(offset, s) for offset, s, _ in TINY]
    soft = [result(offset, run("static"), v) for offset, _, v in TINY]
    return compare(strict, soft)


def test_each_category_is_reached_and_each_failure_told_with_its_distance():
    cells = tiny_cells()
    assert [cell["category"] for cell in cells] == list(CATEGORIES)
    shares = category_shares(cells)
    assert shares == {"both meet it": {0.02: (1, 3), 0.04: (1, 4)},
                      "only strict": {0.02: (1, 3), 0.04: (1, 4)},
                      "only variable": {0.02: (1, 3), 0.04: (1, 4)},
                      "neither": {0.02: (0, 3), 0.04: (1, 4)}}
    rows = {(row["weights"], row["outcome"]): (row["cells"], row["closest_m"])
            for row in failures(cells)}
    assert rows == {
        ("strict", "balanced, missed right"): ({0.02: 1, 0.04: 1}, {"right_hand": (0.04, 0.04)}),
        ("strict", "CoP left support, reached"): ({0.02: 0, 0.04: 1}, {}),
        ("variable", "fell"): ({0.02: 1, 0.04: 1}, {}),
        ("variable", "balanced, missed all"): ({0.02: 0, 0.04: 1}, {
            "left_hand": (0.04, 0.04), "right_hand": (0.04, 0.04)})}
    tables = layer_summary(cells)
    assert "| s | only strict | 1/3 (33 %) | 1/4 (25 %) |" in tables
    assert "| variable | balanced, missed all | 0 | 1 | left 4.0, right 4.0 |" in tables
    assert "| strict | CoP left support, reached | 0 | 1 | — |" in tables
    assert layer_summary(cells[:1]).endswith("\nBoth weightings meet the goal in every cell.\n")


def test_a_cell_without_its_variable_counterpart_is_refused():
    strict = [result(offset, s) for offset, s, _ in TINY]
    soft = [result(offset, run("static"), v) for offset, _, v in TINY[:-1]]
    with pytest.raises(VmwbcInputError, match="got no cell"):
        compare(strict, soft)
    with pytest.raises(VmwbcInputError, match="without a variable run"):
        compare(strict, [result(offset, run("static")) for offset, _, _ in TINY])


@pytest.mark.parametrize("name", MAPS)
def test_the_studies_page_shows_each_strict_layer(name):
    strict, soft = stored(f"{name}_strict")["variants"], stored(name)["variants"]
    assert len(strict) == 81 and all([r["weights"] for r in c["runs"]] == ["strict"]
                                     for c in strict)
    assert [c["variant"] for c in strict] == [c["variant"] for c in soft]
    assert layer_summary(compare(strict, soft)).strip() in STUDIES
    assert (ROOT / "data" / "images" / f"{name}_strict.png").exists()


def test_the_readme_gives_the_five_layers_totals():
    cells = [cell for name in MAPS for cell in compare(stored(f"{name}_strict")["variants"],
                                                       stored(name)["variants"])]
    counts = ", ".join(f"{name} {sum(c['category'] == name for c in cells)}"
                       for name in CATEGORIES)
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert f"of their {len(cells)} cells: {counts}." in readme


@pytest.mark.parametrize(("name", "offset"), [
    ("map_constrained_configuration_xy_strict", [0.0, 0.0, 0.0]),  # only variable meets it
    ("map_balance_perturbation_xy_strict", [0.04, 0.04, 0.0]),  # a corner of the map
])
def test_a_strict_map_cell_re_run_gives_the_stored_result(tmp_path, name, offset):
    (index,) = [r["index"] for r in stored(name)["variants"]
                if r["variant"]["goal_offset"] == offset]
    rerun(name, [index], tmp_path)


SMALL_STRICT = """\
name = "small_strict"
title = "One strict cell of the balance perturbation's claim map, 0.2 s"
scenarios = ["balance_perturbation"]
duration = 0.2
weightings = ["strict"]

[axes.goal_offset]
points = [[0.0, 0.0, 0.0]]
"""


def test_a_strict_study_compared_with_a_claim_map_prints_and_draws_its_layer(tmp_path, capsys):
    study = tmp_path / "small.toml"
    study.write_text(SMALL_STRICT)
    assert main(["study", str(study), "--out", str(tmp_path / "out"), "--compare-with",
                 str(ROOT / "data" / "claim_maps" / "map_balance_perturbation_xy.json")]) == 0
    printed = capsys.readouterr().out
    # 0.2 s is too short for the hand to reach: strict misses, the stored variable run does not.
    assert "| balance_perturbation | only variable | 1/1 (100 %) | 1/1 (100 %) |" in printed
    assert "| strict | balanced, missed right | 1 | 1 |" in printed


def test_the_layer_s_figure_colours_each_cell_by_its_category_from_the_fixed_table():
    cells = tiny_cells()[1:]  # no cell where both meet the goal: its colour stays the same
    (ax,) = layer_figure("tiny", cells, [0, 1]).axes
    (image,) = ax.get_images()
    shown = image.get_array()
    columns, rows = np.unique([0.0, 1.0, 3.0]), np.unique([0.0, 2.0])  # cm, the cells' x and y
    for cell in cells:
        x, y, _ = np.array(cell["variant"]["goal_offset"]) * 100.0
        kind = int(shown[np.searchsorted(rows, y), np.searchsorted(columns, x)])
        assert CATEGORIES[kind] == cell["category"]
        assert to_hex(image.cmap(kind)) == CATEGORY_COLOURS[cell["category"]]
    assert [text.get_text() for text in ax.figure.legends[0].get_texts()] == list(CATEGORIES)


@pytest.mark.parametrize(("study", "compare_with", "expected"), [
    ("small", "nowhere.json", "--compare-with: nowhere.json: got no study results"),
    ("small", "bad.json", "--compare-with: bad.json: got no study results (JSONDecodeError"),
    ("small", "list.json", "--compare-with: list.json: got variants that are not study results"),
    ("small", "other.json", "--compare-with: other.json: got no cell"),
    ("robustness", "map.json", "--compare-with: got 'map.json' for a study without strict runs"),
])
def test_bad_input_to_compare_with_is_one_line_and_exit_2_before_any_run(
        tmp_path, capsys, monkeypatch, study, compare_with, expected):
    monkeypatch.chdir(tmp_path)
    Path("small.toml").write_text(SMALL_STRICT)
    Path("bad.json").write_text("{")
    Path("list.json").write_text(json.dumps({"variants": [1, 2]}))
    other = stored("map_balance_perturbation_xy")
    other["variants"] = [r for r in other["variants"] if any(r["variant"]["goal_offset"])]
    Path("other.json").write_text(json.dumps(other))
    Path("map.json").write_text("{}")
    name = "small.toml" if study == "small" else study
    assert main(["study", name, "--out", "out", "--compare-with", compare_with]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and expected in error
    assert not Path("out").exists()


def test_a_figure_of_a_strict_study_without_compare_with_is_refused(tmp_path, capsys):
    study = tmp_path / "small.toml"
    study.write_text(SMALL_STRICT.replace("[[0.0, 0.0, 0.0]]", "[[0.0, 0.0, 0.0], [0.01, 0.0, "
                                          "0.0], [0.0, 0.01, 0.0], [0.01, 0.01, 0.0]]"))
    assert load_study(str(study)).weightings == ("strict",)
    assert main(["study", str(study), "--out", str(tmp_path / "out"), "--figure",
                 str(tmp_path / "map.png")]) == 2
    assert "expected --compare-with a claim map" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
