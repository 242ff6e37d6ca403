"""Exercise 2: from variance to weights (eqs. 5–6).

The grader compares the student's function with :func:`vmwbc.method.weights.variance_to_weights` and
checks, in this order, the shape, the weight 1/β where the variance is zero, that the weights
fall as the variance grows, the clamp at 0.99, the one-scalar normalisation, then every value.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from vmwbc.course.feedback import Failed, Feedback, as_array, call, fmt, grade
from vmwbc.course.gp import variance_cases
from vmwbc.method.variance import waypoint_variance
from vmwbc.method.weights import variance_to_weights

EXERCISE = "Exercise 2"


def weight_cases() -> list[tuple[str, np.ndarray, float]]:
    """(name, variance, β) on which the weights are checked."""
    (_, fig1, fig1_samples), (_, uneven, uneven_samples) = variance_cases()
    fig1_variance = waypoint_variance(fig1, fig1_samples)
    return [
        ("the Fig. 1 variance, β = 1", fig1_variance, 1.0),
        ("the Fig. 1 variance, β = 10", fig1_variance, 10.0),
        ("a 2-D variance with uneven segments, β = 0.5",
         waypoint_variance(uneven, uneven_samples), 0.5),
        ("a variance that is zero everywhere, β = 2", np.zeros((5, 3)), 2.0),
    ]


def _check_weights(weights: Any) -> str:
    for name, variance, beta in weight_cases():
        what = f"weights(variance, beta={beta:g}) on {name}"
        raw = call(weights, what, variance.copy(), beta)
        if isinstance(raw, np.ndarray) and not np.all(np.isfinite(raw)) and variance.max() == 0:
            raise Failed(f"on {name} the weights contain NaN or inf: a trajectory that never "
                         "varies has max(V) = 0, do not divide by it — every weight is 1/β")
        got = as_array(raw, f"the result on {name}", variance.shape,
                       "one weight per sample and DoF, the shape of the variance")
        at_zero = variance == 0.0
        if at_zero.any():
            i, k = np.argwhere(at_zero)[0]
            if not np.isclose(got[i, k], 1.0 / beta):
                hint = (" — β must divide (eq. 6: W = (1 − V̄)/β), not multiply"
                        if np.isclose(got[i, k], beta) else "")
                raise Failed(f"on {name}, where the variance is zero (sample {i}, DoF {k}) the "
                             f"weight is {fmt(got[i, k])}, expected 1/β = {fmt(1.0 / beta)}"
                             + hint)
        expected = variance_to_weights(variance, beta)
        per_dof = (1.0 - np.minimum(variance / np.maximum(variance.max(axis=0), 1e-300),
                                    0.99)) / beta
        if variance.max() > 0 and not np.allclose(per_dof, expected) and np.allclose(got, per_dof):
            raise Failed(f"on {name} each DoF seems normalised by its own maximum — eq. 5 divides "
                         "by one scalar, the largest variance over all DoF and all times")
        order = np.argsort(variance, axis=None, kind="stable")
        v, w = variance.ravel()[order], got.ravel()[order]
        rising = np.flatnonzero((np.diff(v) > 0) & (np.diff(w) > 1e-12))
        if rising.size:
            a, b = rising[0], rising[0] + 1
            raise Failed(f"on {name} the weights are not decreasing with variance: variance "
                         f"{fmt(v[a])} gives weight {fmt(w[a], 6)} but a larger variance "
                         f"{fmt(v[b])} gives a larger weight {fmt(w[b], 6)} — a task whose "
                         "trajectory may vary must weigh less")
        floor = (1.0 - 0.99) / beta
        if got.min() < floor - 1e-9:
            raise Failed(f"on {name} the smallest weight is {fmt(got.min())}, expected "
                         f"(1 − 0.99)/β = {fmt(floor)} — clamp the scaled variance V̄ at 0.99 so "
                         "that no weight vanishes")
        wrong = ~np.isclose(got, expected, rtol=1e-6, atol=1e-9)
        if wrong.any():
            i, k = np.argwhere(wrong)[0]
            raise Failed(f"on {name}, at sample {i} DoF {k} (variance {fmt(variance[i, k])}) the "
                         f"weight is {fmt(got[i, k])}, expected {fmt(expected[i, k])}")
    return ("W = (1 − min(V / max V, 0.99)) / β on 4 variance profiles: 1/β at the waypoints, "
            "falling with the variance, never below (1 − 0.99)/β")


def grade_weights(answer: Any) -> Feedback:
    """Exercise 2: ``answer(variance, beta)`` gives the weights of eqs. 5–6, same shape."""
    return grade(EXERCISE, answer, "a function weights(variance, beta)", _check_weights)
