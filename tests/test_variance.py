"""The GP variance of eqs. 7–13 has the properties the paper relies on."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vmwbc import VmwbcInputError
from vmwbc.errors import MAX_WAYPOINTS
from vmwbc.method.variance import demonstration_variance, squared_exponential, waypoint_variance


@st.composite
def paths_with_waypoints(draw):
    """A random 3D path of N_r samples through 2 to 25 waypoints, and the waypoints' samples
    (25: mirrored about its end, as a test below does, it still has at most MAX_WAYPOINTS)."""
    n_waypoints = draw(st.integers(2, (MAX_WAYPOINTS + 1) // 2))
    gaps = draw(st.lists(st.integers(1, 12), min_size=n_waypoints - 1, max_size=n_waypoints - 1))
    samples = np.concatenate([[0], np.cumsum(gaps)])
    seed = draw(st.integers(0, 2**32 - 1))
    path = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(samples[-1] + 1, 3))
    return path, samples


def test_kernel_is_eq7():
    k = squared_exponential(np.array([1.0, 2.5]), np.array([1.0, 2.0, 3.0]), 2.0, 0.5)
    assert k.shape == (2, 3)
    assert k[0, 0] == pytest.approx(2.0)
    assert k[1, 1] == pytest.approx(2.0 * np.exp(-(0.5**2) / (2 * 0.25)))


@settings(max_examples=200, deadline=None)
@given(paths_with_waypoints())
def test_variance_is_zero_at_waypoints_and_bounded_by_sigma_k(data):
    path, samples = data
    variance = waypoint_variance(path, samples)
    sigma2 = np.var(path, axis=0, ddof=1)  # eq. 12
    assert variance.shape == path.shape
    assert np.all(np.abs(variance[samples]) <= 1e-9 * sigma2)
    assert np.all(variance >= -1e-12)
    assert np.all(variance <= sigma2 * (1 + 1e-12))


@settings(max_examples=50, deadline=None)
@given(paths_with_waypoints())
def test_symmetric_path_gives_symmetric_variance(data):
    path, samples = data
    # Mirror the path and the waypoint layout about the middle: eq. 8 sees the same inputs.
    symmetric_path = np.concatenate([path, path[-2::-1]])
    symmetric_samples = np.concatenate([samples, 2 * samples[-1] - samples[-2::-1]])
    variance = waypoint_variance(symmetric_path, symmetric_samples)
    np.testing.assert_allclose(variance, variance[::-1], rtol=1e-9, atol=1e-12)


def test_two_waypoints_peak_in_the_middle():
    t = np.linspace(0.0, 1.0, 101)
    path = np.stack([t, t**2, np.sin(3 * t)], axis=1)
    variance = waypoint_variance(path, [0, 100])
    assert np.all(np.argmax(variance, axis=0) == 50)


def test_few_waypoints_vary_more_than_many():
    """With α_l = 10 the variance between waypoints collapses as N_λ grows (docs/conventions.md,
    *The method suits few waypoints*)."""
    path = np.random.default_rng(0).normal(size=(301, 3))
    peak = {n: (waypoint_variance(path, np.linspace(0, 300, n).astype(int)) /
                np.var(path, axis=0, ddof=1)).max() for n in (3, 4, 10)}
    assert peak[3] == pytest.approx(0.876, abs=0.01)
    assert peak[3] > peak[4] > peak[10]


def test_identical_demonstrations_have_zero_variance():
    demo = np.random.default_rng(1).normal(size=(50, 3))
    # Zero up to the rounding of the mean: 1e-33 m² where the positions are of order 1 m.
    assert np.abs(demonstration_variance(np.stack([demo, demo, demo]))).max() <= 1e-24


def test_demonstration_variance_uses_n_minus_1():
    demos = np.array([[[0.0]], [[2.0]]])
    assert demonstration_variance(demos)[0, 0] == pytest.approx(2.0)


@pytest.mark.parametrize(
    ("path", "samples", "alpha_l", "names"),
    [
        (np.full((5, 3), np.nan), [0, 4], 10.0, "path"),
        (np.zeros((5, 3)), [0], 10.0, "waypoint_samples"),
        (np.zeros((5, 3)), [0, 3, 2, 4], 10.0, "waypoint_samples"),
        (np.zeros((5, 3)), [1, 4], 10.0, "waypoint_samples"),
        (np.zeros((5, 3)), [0, 3], 10.0, "waypoint_samples"),
        (np.zeros((5, 3)), [0, 4], 0.0, "alpha_l"),
        (np.zeros((5,)), [0, 4], 10.0, "path"),
    ],
)
def test_bad_input_names_the_argument(path, samples, alpha_l, names):
    with pytest.raises(VmwbcInputError, match=f"^{names}: got") as error:
        waypoint_variance(path, samples, alpha_l)
    assert "\n" not in str(error.value) and "expected" in str(error.value)


def test_too_few_demonstrations():
    with pytest.raises(VmwbcInputError, match=r"^demos: got 1 demonstration"):
        demonstration_variance(np.zeros((1, 4, 3)))


def test_many_waypoints_still_factorise():
    """Beyond ~30 waypoints K is singular in double precision; the jitter keeps eq. 8 usable up
    to the most waypoints allowed."""
    path = np.random.default_rng(2).normal(size=(600, 3))
    samples = np.linspace(0, 599, MAX_WAYPOINTS).astype(int)
    variance = waypoint_variance(path, samples)
    assert np.all(variance[samples] == 0.0)
    assert variance.max() <= 1e-9 * np.var(path, axis=0, ddof=1).max()  # collapsed
