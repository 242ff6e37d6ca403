"""The left-arm joints against their limits (§IV-A): intervals, instants, the weights' rises."""

import numpy as np
import pytest

from vmwbc.frames import FREE_FLYER_NQ, LEFT_ARM_JOINTS
from vmwbc.model.robot import load_robot
from vmwbc.runs.monitor import HandSample, StepSample
from vmwbc.views.joint_limits import (
    intervals,
    limit_distances,
    limit_figure,
    limit_table,
    weight_rises,
)

RATE = 100.0  # samples per second
ROLL = "l_shoulder_roll"


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def samples(robot, roll_deg, weight_y=None):
    """Steps of a run whose left shoulder roll follows ``roll_deg`` (the other joints at the
    middle of their range) and whose left hand's y weight follows ``weight_y`` (1 by default)."""
    middle = (robot.position_lower + robot.position_upper) / 2.0
    roll = robot.joint_names.index(ROLL)
    weight_y = np.ones(len(roll_deg)) if weight_y is None else weight_y
    steps = []
    for i, (angle, w) in enumerate(zip(roll_deg, weight_y, strict=True)):
        q = np.zeros(FREE_FLYER_NQ + robot.na)
        q[FREE_FLYER_NQ:] = middle
        q[FREE_FLYER_NQ + roll] = np.radians(angle)
        hand = HandSample(position=np.zeros(3), reference=np.zeros(3),
                          weights=np.array([1.0, w, 0.9]), error=np.zeros(3),
                          distance_to_goal=1.0, active=True)
        steps.append(StepSample(
            index=i, t=i / RATE, q=q, hands={"left_hand": hand}, commanded_cop=np.zeros(2),
            measured_cop=np.zeros(2), support_polygon=np.zeros((4, 2)), cop_margin_m=0.1,
            max_foot_tilt_deg=0.0, waist_drop_m=0.0, solve_time_s=0.0, qp_success=True))
    return steps


def roll_limits_deg(robot):
    roll = robot.joint_names.index(ROLL)
    return np.degrees(robot.position_lower[roll]), np.degrees(robot.position_upper[roll])


def test_the_distances_are_the_angles_to_each_limit(robot):
    lower, upper = roll_limits_deg(robot)
    angles = np.linspace(lower, upper, 7)
    run = limit_distances(samples(robot, angles), robot)
    k = run.joints.index(ROLL)
    assert run.joints == LEFT_ARM_JOINTS
    assert run.distance["lower"][:, k] == pytest.approx(angles - lower)
    assert run.distance["upper"][:, k] == pytest.approx(upper - angles)
    assert run.nearer()[:, k] == pytest.approx(np.minimum(angles - lower, upper - angles))
    assert run.at([0.0, 0.06])["lower"][:, k] == pytest.approx([0.0, upper - lower])


def test_intervals_are_the_runs_of_consecutive_samples():
    t = np.arange(10) / RATE
    inside = np.array([1, 1, 0, 0, 1, 0, 1, 1, 1, 1], dtype=bool)
    assert np.allclose(intervals(t, inside), [(0.0, 0.01), (0.04, 0.04), (0.06, 0.09)])
    assert intervals(t, np.zeros(10, dtype=bool)) == []


def test_the_table_names_the_limit_its_intervals_and_the_distances_at_the_instants(robot):
    lower, _ = roll_limits_deg(robot)
    held = np.full(100, lower + 20.0)
    held[30:60] = lower + 0.5  # within 1° of the lower limit from 0.30 to 0.59 s
    runs = {"static": limit_distances(samples(robot, held), robot),
            "variable": limit_distances(samples(robot, np.full(100, lower + 20.0)), robot)}
    table = limit_table(runs, instants=[0.4])
    rows = [line for line in table.splitlines() if line.startswith(f"| {ROLL}")]
    assert rows == [f"| {ROLL} | lower | 30% (0.30–0.59 s) | 0% (never) | 0.5 | 20.0 |"]
    assert ROLL not in limit_table(runs, within_deg=0.4)  # 0.5° off is not within 0.4°


def test_a_weight_rises_where_it_comes_back_through_half_its_maximum(robot):
    t = np.arange(200) / RATE
    weight_y = 0.55 + 0.45 * np.cos(2 * np.pi * t)  # 1 at 0 and 1 s, 0.1 at 0.5 and 1.5 s
    steps = samples(robot, np.full(200, 20.0), weight_y)
    rises = weight_rises(steps, "left_hand")
    expected = [0.5 + np.arccos(1 / 9) / (2 * np.pi), 1.5 + np.arccos(1 / 9) / (2 * np.pi)]
    assert rises == pytest.approx(expected, abs=1 / RATE)
    assert weight_rises(samples(robot, np.full(200, 20.0)), "left_hand").size == 0


def test_the_figure_has_one_row_per_joint_and_one_line_per_run(robot):
    runs = {weights: limit_distances(samples(robot, np.full(20, 30.0)), robot)
            for weights in ("static", "variable")}
    figure = limit_figure(runs, instants=[0.1])
    assert len(figure.axes) == len(LEFT_ARM_JOINTS)
    assert all(len(ax.get_lines()) == len(runs) + 1 for ax in figure.axes)  # and the instant
