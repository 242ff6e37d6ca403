"""vmwbc.views.conflict: why a hand wins the workspace violation, written from its weights, and
refused when the quantities it rests on flip."""

from __future__ import annotations

import pytest

from vmwbc import load_posture, load_robot, load_scenario
from vmwbc.views.conflict import conflict_reason, read_conflict
from vmwbc.views.verdicts import Reasons, UnfoundedReasonError

#: The variable run's deactivations as recorded on this robot (lesson 05, the claim maps' centre).
DEACTIVATED = {"left_hand": {"deactivated_at_s": 5.605}, "right_hand": {"deactivated_at_s": 4.44}}


@pytest.fixture(scope="module")
def setting():
    robot = load_robot()
    return load_scenario("workspace_violation"), robot, robot.standing_configuration(load_posture())


def test_the_right_hand_wins_by_the_shared_normaliser_not_by_ending_first(setting) -> None:
    scenario, robot, q0 = setting
    conflict = read_conflict(scenario, robot, q0, DEACTIVATED)
    sentence, holds = conflict_reason(conflict, scenario.shared_normalizer)
    assert holds and conflict.first == "right_hand"
    assert (conflict.start, conflict.stop) == (3.0, 4.44)
    assert conflict.mean_y["right_hand"] > conflict.mean_y["left_hand"]
    assert conflict.largest_variance["left_hand"] > conflict.largest_variance["right_hand"]
    assert conflict.rises == {"left_hand": None, "right_hand": None}   # both fall from 3.0 s on
    assert "1.76 s before its own end" in sentence and "neither hand's y weight rises" in sentence
    assert f"right hand {conflict.mean_y['right_hand']:.3f}" in sentence


def test_a_flipped_quantity_makes_the_reason_fail(setting) -> None:
    scenario, robot, q0 = setting
    # the left hand first: its mean weight is the smaller, the cell must refuse the sentence
    left_first = {"left_hand": {"deactivated_at_s": 4.0}, "right_hand": {"deactivated_at_s": None}}
    sentence, holds = conflict_reason(read_conflict(scenario, robot, q0, left_first), True)
    assert not holds
    with pytest.raises(UnfoundedReasonError, match="wins"):
        Reasons().check("wins", sentence, holds)
    # each normalised by its own maximum, the shared normaliser is not the cause
    assert not conflict_reason(read_conflict(scenario, robot, q0, DEACTIVATED), False)[1]
    # no deactivation, no winner
    nobody = {name: {"deactivated_at_s": None} for name in DEACTIVATED}
    assert read_conflict(scenario, robot, q0, nobody) is None
    assert not conflict_reason(None, True)[1]


def test_a_deactivation_after_the_trajectory_ends_is_not_this_reason(setting) -> None:
    scenario, robot, q0 = setting
    late = {"left_hand": {"deactivated_at_s": None}, "right_hand": {"deactivated_at_s": 6.5}}
    conflict = read_conflict(scenario, robot, q0, late)
    assert conflict.stop > conflict.ends["right_hand"]
    assert not conflict_reason(conflict, True)[1]
