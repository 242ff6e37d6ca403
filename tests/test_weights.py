"""Variance to weights (eqs. 5–6): bounds, monotonicity, the role of β."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from vmwbc import VmwbcInputError
from vmwbc.method.weights import variance_to_weights

variances = arrays(float, st.tuples(st.integers(1, 50), st.just(3)),
                   elements=st.floats(0.0, 10.0, allow_subnormal=False))
betas = st.floats(0.01, 100.0)
clamps = st.floats(0.01, 0.99)


@settings(max_examples=200, deadline=None)
@given(variances, betas, clamps)
def test_weights_lie_between_the_clamp_and_one_over_beta(variance, beta, clamp):
    weights = variance_to_weights(variance, beta=beta, max_scaled_variance=clamp)
    assert weights.shape == variance.shape
    assert np.all(weights >= (1 - clamp) / beta * (1 - 1e-12))
    assert np.all(weights <= 1 / beta * (1 + 1e-12))


@settings(max_examples=100, deadline=None)
@given(variances, betas)
def test_weights_decrease_as_variance_grows(variance, beta):
    flat = np.sort(variance.ravel())
    weights = variance_to_weights(flat, beta=beta)
    assert np.all(np.diff(weights) <= 1e-15)


@settings(max_examples=100, deadline=None)
@given(variances, betas)
def test_weights_scale_as_one_over_beta(variance, beta):
    np.testing.assert_allclose(variance_to_weights(variance, beta=beta),
                               variance_to_weights(variance, beta=1.0) / beta, rtol=1e-12)


def test_zero_variance_gives_full_weight():
    variance = np.array([[0.0, 0.0, 0.0], [0.2, 0.1, 0.0], [0.0, 0.0, 0.0]])
    weights = variance_to_weights(variance, beta=10.0)
    np.testing.assert_allclose(weights[[0, 2]], 0.1)  # at the waypoints: 1/β
    np.testing.assert_allclose(variance_to_weights(np.zeros((4, 3)), beta=4.0), 0.25)


def test_one_normalizer_for_all_dofs():
    """Eq. 5 scales by the single largest variance, so the DoF keep their relative sizes."""
    weights = variance_to_weights(np.array([1.0, 0.5, 0.25]))
    np.testing.assert_allclose(weights, [0.01, 0.5, 0.75])


def test_shared_normalizer():
    weights = variance_to_weights(np.array([0.5]), normalizer=2.0)
    np.testing.assert_allclose(weights, [0.75])


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"variance": [0.1, -0.2]}, "variance"),
        ({"variance": [np.nan]}, "variance"),
        ({"variance": [0.1], "beta": 0.0}, "beta"),
        ({"variance": [0.1], "beta": -1.0}, "beta"),
        ({"variance": [0.1], "max_scaled_variance": 1.0}, "max_scaled_variance"),
        ({"variance": [0.1], "max_scaled_variance": 0.0}, "max_scaled_variance"),
        ({"variance": [0.1], "normalizer": -1.0}, "normalizer"),
    ],
)
def test_bad_input_names_the_argument(kwargs, name):
    with pytest.raises(VmwbcInputError, match=f"^{name}: got .* expected"):
        variance_to_weights(**kwargs)


def test_a_task_weighting_gives_the_same_weights_one_instant_at_a_time_or_as_a_profile():
    from vmwbc.method.trajectory import WaypointTrajectory
    from vmwbc.method.weights import VarianceWeights

    trajectory = WaypointTrajectory(np.array([[0, 0, 0], [0.1, 0.2, 0.3], [0.3, 0.1, 0.2]]),
                                    np.array([0.0, 1.0, 2.0]))
    weighting = VarianceWeights(trajectory, beta=2.0)
    times = np.linspace(0.0, 2.0, 21)
    profile = weighting(times)
    assert profile.shape == (21, 3)
    np.testing.assert_array_equal(profile, [weighting(t) for t in times])
    before = weighting(0.5)
    weighting.beta = 4.0  # a notebook changes β: the weights of the same instant follow
    np.testing.assert_allclose(weighting(0.5), before / 2.0)
    static = VarianceWeights(trajectory, beta=2.0, variable=False)
    assert static(times).shape == (21, 3) and np.all(static(times) == 0.5)
