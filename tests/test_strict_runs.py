"""Strict runs: ``weights="strict"`` on the scenarios, from the library and the command line, a
scenario's own ``[[hierarchy]]`` and its one-line errors."""

import json
from pathlib import Path

import pytest

from vmwbc.cli import EXIT_BAD_INPUT, main
from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import ScenarioError, load_scenario, scenario_path

#: A hierarchy that puts the hand above balance: the reverse of the default's first two levels.
HANDS_FIRST = '''
[[hierarchy]]
name = "reach"
tasks = ["right_hand"]

[[hierarchy]]
name = "stand"
tasks = ["cop", "waist_height", "posture"]
'''


def scenario_file(tmp_path: Path, extra: str, name: str = "balance_perturbation") -> Path:
    """A copy of a shipped scenario's file with ``extra`` TOML: appended, or, a top-level key
    (no table), put first."""
    path = tmp_path / f"{name}_custom.toml"
    text = Path(str(scenario_path(name))).read_text()
    path.write_text(text + extra if extra.lstrip().startswith("[") else extra + text)
    return path


def fails_with_one_line(argv, capsys, *expected):
    assert main(argv) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("vmwbc: error: ")
    for text in expected:
        assert text in err
    return err


def test_strict_weights_on_the_command_line(capsys, tmp_path):
    target = tmp_path / "run.json"
    assert main(["run", "balance_perturbation", "--weights", "strict", "--duration", "0.2",
                 "--json", str(target)]) == 0
    metrics = json.loads(target.read_text())
    assert metrics["weights"] == "strict" and metrics["status"] == "completed"
    assert list(metrics["hierarchy"]["levels"]) == ["balance", "hands",
                                                    "posture and regularisation"]
    assert metrics["hierarchy"]["levels"]["hands"]["tasks"] == ["right_hand"]


def test_a_misspelt_weighting_is_one_line_and_exit_2(capsys):
    fails_with_one_line(["run", "balance_perturbation", "--weights", "strct"], capsys,
                        "--weights: got 'strct'", "static, variable, strict")


def test_a_scenario_gives_its_own_hierarchy(tmp_path):
    scenario = load_scenario(str(scenario_file(tmp_path, HANDS_FIRST)))
    assert scenario.hierarchy == (("reach", ("right_hand",)),
                                  ("stand", ("cop", "waist_height", "posture")))
    run = run_scenario(scenario, "strict", duration=0.2)
    levels = run.metrics["hierarchy"]["levels"]
    assert list(levels) == ["reach", "stand"]
    assert [level.name for level in run.samples[0].levels] == ["reach", "stand"]
    # The hand alone in the first level is met (its 3 rows against 32 joints' worth of room).
    assert levels["reach"]["max_error"] <= 1e-6


def test_soft_runs_of_a_scenario_with_a_hierarchy_are_as_without_it(tmp_path):
    custom = load_scenario(str(scenario_file(tmp_path, HANDS_FIRST)))
    plain = load_scenario("balance_perturbation")
    with_table = run_scenario(custom, "static", duration=0.2).metrics
    without = run_scenario(plain, "static", duration=0.2).metrics
    for metrics in (with_table, without):
        metrics.pop("wall_time_s"), metrics["qp"].pop("median_solve_ms")
    assert "hierarchy" not in with_table and with_table == without


@pytest.mark.parametrize(("extra", "expected"), [
    ('hierarchy = "balance"\n', "hierarchy: got 'balance', expected [[hierarchy]] tables"),
    ('[[hierarchy]]\nname = 3\ntasks = ["cop"]\n', "hierarchy[0].name: got 3, expected a string"),
    ('[[hierarchy]]\nname = "a"\ntasks = []\n', "hierarchy[0].tasks: got [], expected a non-empty"),
    ('[[hierarchy]]\nname = "a"\ntasks = "cop"\n', "hierarchy[0].tasks: got 'cop'"),
    ('[[hierarchy]]\nname = "a"\ntask = ["cop"]\n', "hierarchy[0].tasks: missing"),
    ('[[hierarchy]]\nname = "a"\ntasks = ["cop"]\nweight = 2\n', "hierarchy[0].weight: got an "
     "unknown key"),
])
def test_a_badly_formed_hierarchy_is_one_line_at_load(tmp_path, extra, expected):
    with pytest.raises(ScenarioError) as error:
        load_scenario(str(scenario_file(tmp_path, extra)))
    assert expected in str(error.value) and "\n" not in str(error.value)


@pytest.mark.parametrize(("levels", "expected"), [
    ('["elbow", "cop", "waist_height", "posture", "right_hand"]', "got 'elbow', expected a task"),
    ('["cop", "waist_height", "posture"]', "task 'right_hand' is in no level"),
    ('["cop", "cop", "waist_height", "posture", "right_hand"]', "task 'cop' is in two levels"),
])
def test_a_hierarchy_that_does_not_fit_the_tasks_is_one_line_before_a_run(capsys, tmp_path,
                                                                           levels, expected):
    path = scenario_file(tmp_path, f'[[hierarchy]]\nname = "all"\ntasks = {levels}\n')
    rrd = tmp_path / "run.rrd"
    err = fails_with_one_line(["run", str(path), "--weights", "strict", "--rrd", str(rrd)],
                              capsys, str(path), expected)
    if "elbow" in levels:  # the constraints a level may hold are listed, those it has only
        assert "joint_limits" in err
        assert ("sole_cop" in err) == load_scenario(str(path)).balance.cop_limits
    assert not rrd.exists() and not list(tmp_path.glob("*.rrd*"))
