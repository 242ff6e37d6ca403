"""Variance from demonstrations (§II-B): the file, its checks, and the scenario that uses it."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from vmwbc.cli import EXIT_BAD_INPUT, main
from vmwbc.method import demonstrations as demonstrations_module
from vmwbc.method.demonstrations import Demonstrations, read_demonstrations
from vmwbc.method.trajectory import make_trajectory
from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import ScenarioError, load_scenario, scenario_path
from vmwbc.runs.stack import hand_tasks
from vmwbc.studies.study import load_study

NAME = "constrained_configuration_demonstrated"
SHIPPED = Path(str(scenario_path(NAME))).parent
SCRIPT = SHIPPED / "make_demonstrations.py"
CSV = {hand: SHIPPED / f"{NAME}_{hand}.csv" for hand in ("left_hand", "right_hand")}
#: The rounding of the file's positions, m (written to the micrometre).
POSITION_ROUNDING_M = 1e-6


def tasks_of(name, start, weights="variable"):
    robot, q0 = start
    return {task.name: task for task in hand_tasks(load_scenario(name), robot, q0, weights)}


def test_the_shipped_files_are_what_their_script_writes(tmp_path):
    spec = importlib.util.spec_from_file_location("make_demonstrations", SCRIPT)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    script.FOLDER = tmp_path
    script.main()
    for hand, shipped in CSV.items():
        assert (tmp_path / shipped.name).read_bytes() == shipped.read_bytes(), hand


def test_the_demonstrations_mean_is_the_trajectory_and_they_agree_at_the_waypoints(start):
    """As the script makes them: offsets that sum to zero over the demonstrations and vanish at
    the waypoints. The file's positions are rounded to 1 µm, so the mean is the path to half
    of that."""
    hands = {hand.name: hand for hand in load_scenario(NAME).hands}
    for task in tasks_of(NAME, start).values():
        trajectory, demonstrations = task.trajectory, hands[task.name].demonstrations
        np.testing.assert_allclose(demonstrations.mean, trajectory.path, rtol=0,
                                   atol=POSITION_ROUNDING_M / 2)
        assert np.all(trajectory.variance_profile[trajectory.waypoint_samples] == 0.0)
        assert np.all(trajectory.variance_profile.max(axis=0) > 0.0)


def test_the_weights_equal_the_gp_weights_where_the_demonstrations_agree(start):
    demonstrated, gp = tasks_of(NAME, start), tasks_of("constrained_configuration", start)
    scenario = load_scenario(NAME)
    lowest = []
    for name, task in demonstrated.items():
        beta = task.weighting.beta
        # Demonstrations that agree may differ in the file by its rounding, 1 µm: a variance
        # below (1e-6 m)² = 1e-12 m², which eq. 5's normaliser scales to a weight change below
        # 1e-12 / normaliser / β.
        tolerance = POSITION_ROUNDING_M**2 / task.weighting.normalizer / beta
        at_waypoints = task.trajectory.times
        np.testing.assert_allclose(task.weighting(at_waypoints), gp[name].weighting(at_waypoints),
                                   rtol=0, atol=tolerance)
        np.testing.assert_allclose(task.weighting(at_waypoints), 1.0 / beta, rtol=0,
                                   atol=tolerance)
        # Between the waypoints the two routes give other weights: the file is what decides.
        instants = np.arange(round(scenario.duration * scenario.control_rate)) / (
            scenario.control_rate)
        weights = task.weighting(instants)
        assert not np.allclose(weights, gp[name].weighting(instants), rtol=0, atol=tolerance)
        # Eq. 6 with the 0.99 clamp: the weights lie in [(1 − 0.99)/β, 1/β].
        low = (1.0 - scenario.max_scaled_variance) / beta
        assert np.all(weights >= low) and np.all(weights <= 1.0 / beta)
        lowest.append(weights.min() / low)
    # The largest variance is on a row, and every row is a control instant (0.05 s apart, at
    # 200 Hz): there the hand that holds it reaches the lower bound.
    assert min(lowest) == 1.0
    # One normaliser over both hands (shared_normalizer): the largest variance of either.
    assert {float(task.weighting.normalizer) for task in demonstrated.values()} == {
        max(task.trajectory.max_variance for task in demonstrated.values())}


@pytest.mark.parametrize("weights", ["static", "variable"])
def test_a_run_of_the_scenario_completes_with_the_demonstrations_weights(weights, start):
    scenario = load_scenario(NAME)
    run = run_scenario(scenario, weights, duration=1.0)
    assert run.metrics["status"] == "completed" and run.metrics["sim_time_s"] == 1.0
    expected = tasks_of(NAME, start, weights)
    for name, task in expected.items():
        # The run's instants are sums of control periods, these a division: the same instants
        # to rounding, so the same weights to rounding.
        np.testing.assert_allclose(run.hand_series(name, "weights"),
                                   task.weighting(run.times()), rtol=0, atol=1e-12)
    if weights == "static":
        assert np.all(run.hand_series("left_hand", "weights") == 1.0)


def test_the_scenario_says_where_its_variance_comes_from():
    lines = load_scenario(NAME).describe().splitlines()
    assert all(line.endswith(", variance from 5 demonstrations") for line in lines[1:])
    assert "demonstrations" not in load_scenario("constrained_configuration").describe()


def test_the_command_line_runs_the_scenario(capsys):
    assert main(["run", NAME, "--weights", "variable", "--duration", "0.05"]) == 0
    assert '"status": "completed"' in capsys.readouterr().out


def test_a_copy_of_the_scenario_finds_its_files_beside_it_or_else_the_shipped_ones(tmp_path):
    copy = tmp_path / "mine.toml"
    copy.write_text(Path(str(scenario_path(NAME))).read_text())
    shipped = load_scenario(NAME)
    alone = load_scenario(str(copy))
    for ours, theirs in zip(alone.hands, shipped.hands, strict=True):
        np.testing.assert_array_equal(ours.demonstrations.paths, theirs.demonstrations.paths)
    beside = tmp_path / CSV["left_hand"].name
    beside.write_text(CSV["left_hand"].read_text().replace("0.273147", "0.273148", 1))
    assert load_scenario(str(copy)).hands[0].demonstrations.paths[0, 0, 0] == 0.273148


def test_a_time_scaled_scenario_scales_its_demonstrations_too():
    scenario = load_scenario(NAME).with_time_scale(1.5)
    for hand in scenario.hands:
        assert hand.demonstrations.times[-1] == pytest.approx(hand.times[-1])
        trajectory = make_trajectory(np.vstack([hand.demonstrations.mean[0], hand.waypoints]),
                                     hand.times, hand.profile, demonstrations=hand.demonstrations)
        np.testing.assert_array_equal(trajectory.variance_profile, hand.demonstrations.variance)


def test_a_study_of_the_scenario_is_keyed_by_its_demonstrations_too(tmp_path):
    copy = tmp_path / "mine.toml"
    copy.write_text(Path(str(scenario_path(NAME))).read_text())
    study = tmp_path / "study.toml"
    study.write_text('name = "s"\ntitle = "s"\nscenarios = ["mine.toml"]\n[axes]\nbeta = [1.0]\n')
    before = load_study(str(study)).variants[0].key
    (tmp_path / CSV["left_hand"].name).write_text(
        CSV["left_hand"].read_text().replace("0.273147", "0.273148", 1))
    assert load_study(str(study)).variants[0].key != before


def rows_of(hand="left_hand"):
    return [line for line in CSV[hand].read_text().splitlines() if not line.startswith("#")]


def without(rows, time):
    return [row for row in rows if not row.startswith(f"{time}, ")]


ROWS = rows_of()
#: Each bad file (its rows), and what its one-line message says (one or more parts of it).
BAD_FILES = [
    ([row.rsplit(",", 2)[0] for row in ROWS], "of 14 columns, expected comma-separated rows"),
    ([", ".join(row.split(", ")[:4]) for row in ROWS], "got 1 demonstration (4 columns), "
     "expected at least 2 (7 columns or more)"),
    ([ROWS[0], ROWS[1].rsplit(",", 1)[0], *ROWS[2:]], "the number of columns changed from 16 "
     "to 15 at row 2, expected"),
    ([ROWS[0], ROWS[1].replace("0.05,", "0.05x,"), *ROWS[2:]], "could not convert string "
     "'0.05x'"),
    ([*ROWS[:5], ROWS[5].replace(", 0.", ", nan, 0.", 1).rsplit(",", 1)[0], *ROWS[6:]],
     "row 6, column 2: got nan, expected finite numbers"),
    ([*ROWS[:5], ROWS[5].replace(", 0.", ", inf, 0.", 1).rsplit(",", 1)[0], *ROWS[6:]],
     "row 6, column 2: got inf"),
    (ROWS[:-1], "demo.csv: times: got 128 rows from 0 s to 6.35 s, expected rows from "
     "the first waypoint time to the last with one at every waypoint time [0.0, 3.2, 6.4] s"),
    (without(ROWS, "3.20"), "with one at every waypoint time [0.0, 3.2, 6.4] s"),
    (ROWS[1:], "got 128 rows from 0.05 s to 6.4 s"),
    ([ROWS[0], ROWS[2], ROWS[1], *ROWS[3:]], "times: got [0. 0.1 ... 6.35 6.4 ], expected "
     "strictly increasing values (entry 2 is not greater than entry 1)"),
    ([], "got 0 rows of 1 columns"),
    ([f"{row.split(', ')[0]}, " + ", ".join(f"{float(v) + 0.05:.6f}" for v in row.split(", ")[1:])
      for row in ROWS], ("demonstrations: got 'demo.csv', whose mean passes 0.087 m from the "
     "waypoint", "expected demonstrations of this task, their mean within 3 cm of each waypoint "
     "at its time")),
]


def scenario_with(tmp_path, rows=None, key='"demo.csv"'):
    """The shipped scenario with its left hand's demonstrations key set to ``key`` and, if
    given, ``rows`` written to demo.csv beside it."""
    text = Path(str(scenario_path(NAME))).read_text().replace(
        f'"{CSV["left_hand"].name}"', key)
    path = tmp_path / "scenario.toml"
    path.write_text(text)
    if rows is not None:
        (tmp_path / "demo.csv").write_text("# a comment\n" + "\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize(("rows", "expected"), BAD_FILES)
def test_a_bad_demonstrations_file_is_refused_in_one_line_naming_it(tmp_path, rows, expected):
    path = scenario_with(tmp_path, rows)
    with pytest.raises(ScenarioError) as error:
        load_scenario(str(path))
    message = str(error.value)
    assert message.startswith(f"{path}: tasks.left_hand.demonstrations: ")
    for part in (expected,) if isinstance(expected, str) else expected:
        assert part in message, message
    assert "\n" not in message
    assert "demo.csv" in message


def test_a_missing_file_or_a_key_that_is_not_a_name_is_refused(tmp_path):
    path = scenario_with(tmp_path, key='"nope.csv"')
    with pytest.raises(ScenarioError, match=rf"^{path}: tasks.left_hand.demonstrations: got "
                       rf"'nope.csv', expected a demonstrations file beside {path} or shipped"):
        load_scenario(str(path))
    path = scenario_with(tmp_path, key="3")
    with pytest.raises(ScenarioError, match=r"tasks.left_hand.demonstrations: got 3, expected a "
                       "string"):
        load_scenario(str(path))


def test_a_huge_file_is_refused_before_it_is_parsed(tmp_path, monkeypatch):
    monkeypatch.setattr(demonstrations_module, "MAX_DEMONSTRATIONS_BYTES", 1000)
    path = scenario_with(tmp_path, ROWS)
    with pytest.raises(ScenarioError, match="got a file of more than 1000 bytes"):
        load_scenario(str(path))


def test_a_bad_file_on_the_command_line_is_one_line_and_exit_2(tmp_path, capsys):
    path = scenario_with(tmp_path, ROWS[:-1])
    assert main(["run", str(path), "--weights", "variable"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("vmwbc: error: ") and "times: got" in err


@pytest.mark.parametrize(("times", "paths", "expected"), [
    ([0.0, 1.0], np.zeros((1, 2, 3)), "expected (n_demos, 2, 3) with n_demos ≥ 2"),
    ([0.0, 1.0], np.zeros((2, 2, 2)), "got an array of shape (2, 2, 2)"),
    ([0.0], np.zeros((2, 1, 3)), "times: got 1 instant(s), expected at least 2 rows"),
    ([0.0, np.nan], np.zeros((2, 2, 3)), "times: got [ 0. nan], expected finite numbers"),
])
def test_demonstrations_refuse_arrays_that_are_not_time_aligned_paths(times, paths, expected):
    with pytest.raises(ValueError) as error:
        Demonstrations(np.array(times), paths)
    assert expected in str(error.value)


def test_a_file_without_its_path_is_named(tmp_path):
    with pytest.raises(ValueError, match=rf"{tmp_path / 'none.csv'}: cannot read the file"):
        read_demonstrations(tmp_path / "none.csv")
