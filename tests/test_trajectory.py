"""Waypoint trajectories: through every waypoint, C², at rest at both ends; variance and weights."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vmwbc import VmwbcInputError
from vmwbc.method.trajectory import ThroughWaypointTrajectory, WaypointTrajectory, make_trajectory


@st.composite
def trajectories(draw, kind=WaypointTrajectory, most_waypoints=8, shortest_segment=0.3):
    n = draw(st.integers(2, most_waypoints))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    waypoints = rng.uniform(-0.5, 0.5, size=(n, 3))
    times = np.concatenate([[rng.uniform(0, 1)],
                            rng.uniform(shortest_segment, 3.0, size=n - 1)]).cumsum()
    return kind(waypoints, times)


@settings(max_examples=50, deadline=None)
@given(trajectories())
def test_passes_through_each_waypoint_at_its_time(trajectory):
    sample = trajectory.sample(trajectory.times)
    assert np.abs(sample.position - trajectory.waypoints).max() <= 1e-9
    np.testing.assert_array_equal(trajectory.path[trajectory.waypoint_samples],
                                  trajectory.waypoints)


@settings(max_examples=50, deadline=None)
@given(trajectories())
def test_starts_and_ends_at_rest_and_clamps_outside(trajectory):
    t = np.array([trajectory.start_time - 1.0, trajectory.start_time, trajectory.end_time,
                  trajectory.end_time + 2.0])
    sample = trajectory.sample(t)
    assert np.abs(sample.velocity).max() <= 1e-12
    assert np.abs(sample.acceleration).max() <= 1e-9
    np.testing.assert_allclose(sample.position[-1], trajectory.goal)
    np.testing.assert_allclose(sample.position[0], trajectory.waypoints[0])


@settings(max_examples=30, deadline=None)
@given(trajectories())
def test_velocity_and_acceleration_are_continuous(trajectory):
    """Across every waypoint, one-sided limits of v and a agree (C²)."""
    eps = 1e-7
    for t in trajectory.times:
        before, after = trajectory.sample(t - eps), trajectory.sample(t + eps)
        assert np.abs(before.velocity - after.velocity).max() <= 1e-5
        assert np.abs(before.acceleration - after.acceleration).max() <= 1e-3


@pytest.mark.parametrize("kind", [WaypointTrajectory, ThroughWaypointTrajectory])
def test_derivatives_are_consistent(kind):
    trajectory = kind([[0, 0, 0], [0.2, -0.1, 0.3], [0.1, 0.1, 0.1]], [0, 1.5, 4])
    t = np.linspace(0.05, 3.95, 400)
    h = 1e-6
    numeric_v = (trajectory.sample(t + h).position - trajectory.sample(t - h).position) / (2 * h)
    numeric_a = (trajectory.sample(t + h).velocity - trajectory.sample(t - h).velocity) / (2 * h)
    np.testing.assert_allclose(trajectory.sample(t).velocity, numeric_v, atol=1e-6)
    np.testing.assert_allclose(trajectory.sample(t).acceleration, numeric_a, atol=1e-5)


def test_variance_and_weights_at_any_time():
    trajectory = WaypointTrajectory([[0, 0, 0], [0.2, -0.1, 0.3], [0.4, 0.2, 0.1]], [0, 2, 4])
    at_waypoints = trajectory.weights(trajectory.times, beta=2.0)
    np.testing.assert_allclose(at_waypoints, 0.5)
    between = trajectory.weights(np.array([1.0, 3.0]), beta=2.0)
    assert np.all(between < 0.5) and np.all(between >= 0.01 / 2.0)
    assert trajectory.variance(1.0).shape == (3,)
    assert trajectory.variance(10.0) == pytest.approx(np.zeros(3))


@pytest.mark.parametrize(
    ("waypoints", "times", "name"),
    [
        ([[0, 0, 0]], [0], "waypoints"),
        ([[0, 0, 0], [1, 1, 1]], [1, 1], "times"),
        ([[0, 0, 0], [1, 1, 1]], [0, 1, 2], "times"),
        ([[0, 0, np.inf], [1, 1, 1]], [0, 1], "waypoints"),
        ([[0, 0, 0], [1, 1, 1]], [0, np.nan], "times"),
    ],
)
def test_bad_input_names_the_argument(waypoints, times, name):
    with pytest.raises(VmwbcInputError, match=f"^{name}: got .*expected"):
        WaypointTrajectory(waypoints, times)


SWEEP_WAYPOINTS = np.array([[0.0, 0.0, 0.0], [0.3, 0.0, 0.1], [0.3, 0.3, 0.0]])
SWEEP_TIMES = np.array([0.0, 2.0, 5.0])
SWEEP_VIA = np.array([[0.15, 0.25, 0.05], [0.5, 0.1, -0.1]])


def sweep():
    return WaypointTrajectory(SWEEP_WAYPOINTS, SWEEP_TIMES, via=SWEEP_VIA)


def test_sweep_passes_through_waypoints_at_rest():
    trajectory = sweep()
    sample = trajectory.sample(trajectory.times)
    np.testing.assert_array_equal(sample.position, SWEEP_WAYPOINTS)
    np.testing.assert_array_equal(trajectory.path[trajectory.waypoint_samples], SWEEP_WAYPOINTS)
    assert np.abs(sample.velocity).max() <= 1e-12
    assert np.abs(sample.acceleration).max() <= 1e-9


def test_sweep_bulges_toward_its_control_point():
    trajectory = sweep()
    # The minimum-jerk profile is at s = 1/2 at the middle of each segment.
    middles = (SWEEP_TIMES[:-1] + SWEEP_TIMES[1:]) / 2
    expected = (SWEEP_WAYPOINTS[:-1] + 2 * SWEEP_VIA + SWEEP_WAYPOINTS[1:]) / 4
    np.testing.assert_allclose(trajectory.sample(middles).position, expected, atol=1e-12)
    straight = WaypointTrajectory(SWEEP_WAYPOINTS, SWEEP_TIMES).sample(middles).position
    assert np.all(np.linalg.norm(expected - straight, axis=1) > 0.05)


def test_sweep_derivatives_are_consistent():
    trajectory = sweep()
    t = np.linspace(0.05, 4.95, 400)
    h = 1e-6
    numeric_v = (trajectory.sample(t + h).position - trajectory.sample(t - h).position) / (2 * h)
    numeric_a = (trajectory.sample(t + h).velocity - trajectory.sample(t - h).velocity) / (2 * h)
    np.testing.assert_allclose(trajectory.sample(t).velocity, numeric_v, atol=1e-6)
    np.testing.assert_allclose(trajectory.sample(t).acceleration, numeric_a, atol=1e-5)


def test_sweep_variance_is_zero_only_at_waypoints():
    trajectory = sweep()
    np.testing.assert_allclose(trajectory.variance(trajectory.times), 0.0, atol=1e-12)
    np.testing.assert_allclose(trajectory.weights(trajectory.times, beta=2.0), 0.5)
    apex = trajectory.variance((SWEEP_TIMES[:-1] + SWEEP_TIMES[1:]) / 2)
    assert np.all(apex.sum(axis=1) > 0.1 * trajectory.max_variance)


def test_no_via_is_unchanged():
    t = np.linspace(-1.0, 6.0, 300)
    plain = WaypointTrajectory(SWEEP_WAYPOINTS, SWEEP_TIMES).sample(t)
    explicit = WaypointTrajectory(SWEEP_WAYPOINTS, SWEEP_TIMES, via=None).sample(t)
    for a, b in zip((plain.position, plain.velocity, plain.acceleration),
                    (explicit.position, explicit.velocity, explicit.acceleration), strict=True):
        np.testing.assert_array_equal(a, b)
    # A control point at the chord's middle gives the same path (with a different speed law).
    middle = (SWEEP_WAYPOINTS[:-1] + SWEEP_WAYPOINTS[1:]) / 2
    on_chord = WaypointTrajectory(SWEEP_WAYPOINTS, SWEEP_TIMES, via=middle).sample(t)
    np.testing.assert_allclose(on_chord.position, plain.position, atol=1e-12)


@pytest.mark.parametrize(
    "via",
    [
        np.zeros((1, 3)),
        np.zeros((2, 2)),
        np.zeros(3),
        [[0, 0, 0], [0, np.nan, 0]],
        [[0, 0, 0], [np.inf, 0, 0]],
        "sideways",
    ],
)
def test_bad_via_is_rejected(via):
    with pytest.raises(VmwbcInputError, match=r"^via: got .*expected"):
        WaypointTrajectory(SWEEP_WAYPOINTS, SWEEP_TIMES, via=via)


# The 'through' profile: one minimum-jerk path through the middle waypoints, without stopping.


@settings(max_examples=40, deadline=None)
@given(trajectories(ThroughWaypointTrajectory, 6, 0.5))
def test_through_passes_exactly_through_each_waypoint_at_its_time(trajectory):
    sample = trajectory.sample(trajectory.times)
    assert np.abs(sample.position - trajectory.waypoints).max() <= 1e-9
    assert np.abs(trajectory.path[trajectory.waypoint_samples] - trajectory.waypoints).max() <= 1e-9


@settings(max_examples=40, deadline=None)
@given(trajectories(ThroughWaypointTrajectory, 6, 0.5))
def test_through_starts_and_ends_at_rest_and_clamps_outside(trajectory):
    t = np.array([trajectory.start_time - 1.0, trajectory.start_time, trajectory.end_time,
                  trajectory.end_time + 2.0])
    sample = trajectory.sample(t)
    assert np.abs(sample.velocity).max() <= 1e-9
    assert np.abs(sample.acceleration).max() <= 1e-7
    np.testing.assert_array_equal(sample.position[-2:], [trajectory.goal] * 2)
    np.testing.assert_array_equal(sample.position[:2], [trajectory.waypoints[0]] * 2)


@settings(max_examples=30, deadline=None)
@given(trajectories(ThroughWaypointTrajectory, 6, 0.5))
def test_through_is_c2_across_its_waypoints(trajectory):
    """One-sided limits of position, velocity and acceleration agree at every middle waypoint,
    and the jerk (the numerical derivative of the acceleration) stays bounded across it."""
    eps = 1e-7
    for t in trajectory.times[1:-1]:
        before, after = trajectory.sample(t - eps), trajectory.sample(t + eps)
        assert np.abs(before.position - after.position).max() <= 1e-6
        assert np.abs(before.velocity - after.velocity).max() <= 1e-5
        assert np.abs(before.acceleration - after.acceleration).max() <= 1e-3
        h = 1e-4
        jerk_before = (trajectory.sample(t - h).acceleration
                       - trajectory.sample(t - 2 * h).acceleration) / h
        jerk_after = (trajectory.sample(t + 2 * h).acceleration
                      - trajectory.sample(t + h).acceleration) / h
        assert np.abs(jerk_before - jerk_after).max() <= 1e-2 * max(1.0, np.abs(jerk_before).max())


def test_through_does_not_stop_at_a_middle_waypoint():
    trajectory = ThroughWaypointTrajectory([[0, 0, 0], [0.2, 0.1, 0.0], [0.4, 0.2, 0.0]],
                                           [0.0, 3.05, 6.1])
    stop = WaypointTrajectory(trajectory.waypoints, trajectory.times)
    assert np.linalg.norm(trajectory.sample(3.05).velocity) > 0.05
    assert np.linalg.norm(stop.sample(3.05).velocity) <= 1e-12


def test_through_with_two_waypoints_is_the_minimum_jerk_segment():
    waypoints, times = [[0, 0, 0], [0.3, -0.2, 0.1]], [0.5, 3.0]
    t = np.linspace(0.0, 3.5, 200)
    through = ThroughWaypointTrajectory(waypoints, times).sample(t)
    stop = WaypointTrajectory(waypoints, times).sample(t)
    np.testing.assert_allclose(through.position, stop.position, atol=1e-12)
    np.testing.assert_allclose(through.velocity, stop.velocity, atol=1e-10)
    np.testing.assert_allclose(through.acceleration, stop.acceleration, atol=1e-9)


def test_through_variance_is_zero_at_waypoints_and_high_between():
    trajectory = ThroughWaypointTrajectory([[0, 0, 0], [0.2, -0.1, 0.3], [0.4, 0.2, 0.1]],
                                           [0, 2, 4])
    np.testing.assert_allclose(trajectory.variance(trajectory.times), 0.0, atol=1e-12)
    np.testing.assert_allclose(trajectory.weights(trajectory.times, beta=2.0), 0.5)
    between = trajectory.weights(np.array([1.0, 3.0]), beta=2.0)
    assert np.all(between < 0.5) and np.all(between >= 0.01 / 2.0)
    assert np.all(trajectory.variance(np.array([1.0, 3.0])).sum(axis=1)
                  > 0.1 * trajectory.max_variance)


def test_make_trajectory_picks_the_profile():
    waypoints, times = [[0, 0, 0], [0.2, 0.1, 0.0], [0.4, 0.2, 0.0]], [0.0, 1.0, 2.0]
    assert type(make_trajectory(waypoints, times)) is WaypointTrajectory
    assert type(make_trajectory(waypoints, times, "through")) is ThroughWaypointTrajectory
    with pytest.raises(VmwbcInputError, match=r"^profile: got 'smooth', expected one of stop, "):
        make_trajectory(waypoints, times, "smooth")
    with pytest.raises(VmwbcInputError, match=r"^via: got .*expected none"):
        make_trajectory(waypoints, times, "through", via=np.zeros((2, 3)))


@pytest.mark.parametrize(
    ("waypoints", "times", "name"),
    [
        ([[0, 0, 0]], [0], "waypoints"),
        ([[0, 0, 0], [1, 1, 1]], [1, 1], "times"),
        ([[0, 0, np.inf], [1, 1, 1]], [0, 1], "waypoints"),
    ],
)
def test_through_bad_input_names_the_argument(waypoints, times, name):
    with pytest.raises(VmwbcInputError, match=f"^{name}: got .*expected"):
        ThroughWaypointTrajectory(waypoints, times)
