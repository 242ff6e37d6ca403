"""Scenario files: the numbers of §III are in them, and every bad value is refused by name."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from vmwbc.runs.scenario import ScenarioError, known_scenarios, load_scenario

PAPER = {"constrained_configuration", "workspace_violation", "balance_perturbation"}


def test_the_three_scenarios_of_section_iii_are_shipped():
    assert PAPER <= set(known_scenarios())


def test_constrained_configuration_has_the_numbers_of_iii_a():
    scenario = load_scenario("constrained_configuration")
    hands = {hand.name: hand for hand in scenario.hands}
    assert hands["left_hand"].times[-1] == 6.4 and hands["right_hand"].times[-1] == 6.1
    assert all(hand.beta == 1.0 and len(hand.waypoints) == 2 for hand in hands.values())
    assert not scenario.deactivate_at_goal
    assert scenario.balance.waist_height_weight == 1.0


def test_workspace_violation_has_the_numbers_of_iii_b():
    scenario = load_scenario("workspace_violation")
    hands = {hand.name: hand for hand in scenario.hands}
    assert hands["left_hand"].times[-1] == 6.3 and hands["right_hand"].times[-1] == 6.2
    assert all(hand.beta == 1.0 and len(hand.waypoints) == 2 for hand in hands.values())
    assert scenario.deactivate_at_goal


def test_balance_perturbation_has_the_numbers_of_iii_c():
    scenario = load_scenario("balance_perturbation")
    (hand,) = scenario.hands
    assert hand.name == "right_hand" and hand.times.tolist() == [0.0, 8.6]
    assert hand.beta == 10.0 and len(hand.waypoints) == 1  # no intermediary waypoint
    assert scenario.balance.cop_weight == 1.0 and not scenario.balance.cop_limits


@pytest.mark.parametrize("name", sorted(PAPER))
def test_every_scenario_uses_the_paper_margin_and_clamp(name):
    scenario = load_scenario(name)
    assert scenario.goal_margin == 0.03 and scenario.max_scaled_variance == 0.99
    assert scenario.duration == pytest.approx(max(h.times[-1] for h in scenario.hands) + 1.0)


def test_a_goal_offset_moves_only_the_goals():
    scenario = load_scenario("workspace_violation")
    moved = scenario.with_goal_offset(np.array([0.02, 0.0, 0.0]))
    for before, after in zip(scenario.hands, moved.hands, strict=True):
        np.testing.assert_array_equal(after.waypoints[:-1], before.waypoints[:-1])
        np.testing.assert_allclose(after.goal - before.goal, [0.02, 0.0, 0.0])


def test_an_unknown_name_lists_the_known_ones():
    with pytest.raises(ScenarioError, match=r"unknown 'nope'.*balance_perturbation"):
        load_scenario("nope")


def test_a_missing_file_is_named():
    with pytest.raises(ScenarioError, match="no file"):
        load_scenario("/no/such/scenario.toml")


def write(tmp_path: Path, text: str) -> str:
    path = tmp_path / "scenario.toml"
    path.write_text(text)
    return str(path)


def shipped(name="workspace_violation"):
    return load_scenario(name).path.read_text()


def test_a_toml_syntax_error_names_the_file_and_line(tmp_path):
    path = write(tmp_path, shipped() + "\nbroken = = 1\n")
    with pytest.raises(ScenarioError, match=rf"{re.escape(path)}: not valid TOML: .*line \d+"):
        load_scenario(path)


BAD = [
    # (what to replace in the shipped file, by what, the key the message names, what it expects)
    ("goal_margin = 0.03", "goal_margin = nan", "goal_margin", "finite"),
    ("goal_margin = 0.03", "goal_margin = inf", "goal_margin", "finite"),
    ("goal_margin = 0.03", "", "goal_margin", "missing"),
    ("goal_margin = 0.03", "goal_margin = 0.03\ngoal_margn = 0.03", "goal_margn", "unknown key"),
    ("goal_margin = 0.03", 'goal_margin = "3 cm"', "goal_margin", "a finite number"),
    ("max_scaled_variance = 0.99", "max_scaled_variance = 1.5", "max_scaled_variance", "< 1"),
    ("times = [0.0, 3.0, 6.3]", "times = [0.0, 3.0, 2.0]", "tasks.left_hand.times",
     "strictly increasing"),
    ("times = [0.0, 3.0, 6.3]", "times = [0.0, -3.0, 6.3]", "tasks.left_hand.times",
     "strictly increasing"),
    ("times = [0.0, 3.0, 6.3]", "times = [0.0, 6.3]", "tasks.left_hand.times", "3 times"),
    ("times = [0.0, 3.0, 6.3]", "times = [0.0, 3.0, 1e308]", "tasks.left_hand.times",
     "times up to 600 s"),
    ("extra_time = 1.0", "extra_time = 599.0", "extra_time", "at most 600 s"),
    ("waypoints = [[0.10, 0.55, 0.62]", "waypoints = [[1e308, 0.55, 0.62]",
     "tasks.left_hand.waypoints", "within 10 m of the origin"),
    ("beta = 1.0", "beta = 0.0", "tasks.left_hand.beta", "≥ 1e-06"),
    ("beta = 1.0", "beta = -2", "tasks.left_hand.beta", "≥ 1e-06"),
    ("kp = 40.0", "kp = -40.0", "tasks.left_hand.kp", "≥ 0"),
    ("kd = 12.6", "kd = 1e300", "tasks.left_hand.kd", "< 10000 (a loop faster than"),
    ("beta = 1.0", "beta = 1e-300", "tasks.left_hand.beta", "≥ 1e-06 (weights beyond 1e6"),
    ("waist_height_weight = 1.0", "waist_height_weight = 1e300", "balance.waist_height_weight",
     "< 1e+06"),
    ("posture_kp = 10.0", "posture_kp = 1e300", "balance.posture_kp", "< 1e+07"),
    ("times = [0.0, 3.0, 6.3]", "times = [0.0, 3.0, 3.0001]", "tasks.left_hand.times",
     "at least 1 ms apart"),
    ("control_rate = 200.0", "control_rate = 0", "control_rate", "> 0"),
    ("cop_limits = true", "cop_limits = 1", "balance.cop_limits", "true or false"),
    ("[tasks.left_hand]", "[tasks.left_foot]", "tasks.left_foot", "one of left_hand"),
]


@pytest.mark.parametrize(("old", "new", "key", "expected"), BAD)
def test_a_bad_value_is_refused_naming_file_and_key(tmp_path, old, new, key, expected):
    text = shipped()
    assert old in text
    path = write(tmp_path, text.replace(old, new, 1))
    with pytest.raises(ScenarioError) as error:
        load_scenario(path)
    message = str(error.value)
    assert message.startswith(f"{path}: {key}:") and expected in message
    assert "\n" not in message


def test_fewer_than_two_waypoints_is_refused(tmp_path):
    text = shipped("balance_perturbation")
    old = re.search(r"waypoints = .*\n", text).group(0)
    path = write(tmp_path, text.replace(old, "waypoints = []\n").replace(
        "times = [0.0, 8.6]", "times = [0.0]"))
    with pytest.raises(ScenarioError, match=r"tasks.right_hand.waypoints: got .*expected"):
        load_scenario(path)


def test_a_waypoint_that_is_not_a_point_is_refused(tmp_path):
    text = shipped("balance_perturbation")
    old = re.search(r"waypoints = .*\n", text).group(0)
    path = write(tmp_path, text.replace(old, "waypoints = [[0.1, 0.2]]\n"))
    with pytest.raises(ScenarioError, match=r"waypoints: got .*expected a list of \[x, y, z\]"):
        load_scenario(path)


def test_numbers_read_are_finite_floats():
    for name in PAPER:
        for hand in load_scenario(name).hands:
            assert all(math.isfinite(v) for v in (hand.beta, hand.kp, hand.kd))
            assert np.all(np.isfinite(hand.waypoints))


def test_profile_and_torso_weight_are_optional_with_the_old_defaults():
    scenario = load_scenario("workspace_violation")
    assert all(hand.profile == "stop" for hand in scenario.hands)
    assert scenario.balance.torso_weight == 0.0


def test_profile_through_and_torso_weight_are_read(tmp_path):
    text = shipped().replace("beta = 1.0", 'profile = "through"\nbeta = 1.0')
    text = text.replace("posture_kp = 10.0", "posture_kp = 10.0\ntorso_weight = 0.3")
    scenario = load_scenario(write(tmp_path, text))
    assert all(hand.profile == "through" for hand in scenario.hands)
    assert scenario.balance.torso_weight == 0.3


@pytest.mark.parametrize(("old", "new", "key", "expected"), [
    ("beta = 1.0", 'profile = "smooth"\nbeta = 1.0', "tasks.left_hand.profile",
     "one of 'stop', 'through'"),
    ("beta = 1.0", "profile = 1\nbeta = 1.0", "tasks.left_hand.profile", "a string"),
    ("beta = 1.0", 'profile = "through"\nvia = [[0.1, 0.3, 0.6], [0.1, 0.5, 0.6]]\nbeta = 1.0',
     "tasks.left_hand.via", "none with profile 'through'"),
    ("posture_kp = 10.0", "posture_kp = 10.0\ntorso_weight = -1.0", "balance.torso_weight",
     "≥ 0"),
    ("posture_kp = 10.0", 'posture_kp = 10.0\ntorso_weight = "high"', "balance.torso_weight",
     "a finite number"),
])
def test_a_bad_profile_or_torso_weight_is_refused_in_one_line(tmp_path, old, new, key, expected):
    path = write(tmp_path, shipped().replace(old, new, 1))
    with pytest.raises(ScenarioError) as error:
        load_scenario(path)
    message = str(error.value)
    assert message.startswith(f"{path}: {key}:") and expected in message
    assert "\n" not in message


def test_a_scenario_describes_its_hands_and_gives_its_files_comments():
    scenario = load_scenario("constrained_configuration")
    lines = scenario.describe().splitlines()
    assert lines[0].startswith(f"{scenario.title}: {scenario.duration:g} s at 200 Hz")
    assert [line.split(":")[0] for line in lines[1:]] == [hand.name for hand in scenario.hands]
    comments = scenario.comments().splitlines()
    first = scenario.path.read_text(encoding="utf-8").splitlines()[0]
    assert comments[0] == first.removeprefix("# ") and "Why the incompatibility occurs" in (
        " ".join(comments))
    assert not any(line.startswith(("#", "name =")) for line in comments)
