"""Exercise 2: from variance to weights (eqs. 5–6).

The student writes ``weights(variance, beta, max_scaled_variance)``. The grader calls it on
several variance profiles, with several β *and* several clamps, and compares every value with
:func:`vmwbc.method.weights.variance_to_weights`. When the answer is wrong it names the slip that
explains every case (β multiplying, the weights squared, a normalisation per DoF or per instant,
the clamp ignored or missing, the floor not divided by β…), else the first value that differs.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from vmwbc.course.feedback import (
    CLOSE,
    Failed,
    Feedback,
    as_array,
    call_on_copies,
    fmt,
    grade,
    named_slip,
    versus,
)
from vmwbc.course.gp import variance_cases
from vmwbc.method.variance import waypoint_variance
from vmwbc.method.weights import variance_to_weights

EXERCISE = "Exercise 2"


class WeightCase(NamedTuple):
    """One call of the student's function: a variance profile, β and the clamp."""

    name: str
    variance: np.ndarray
    beta: float
    clamp: float


def weight_cases() -> list[WeightCase]:
    """The cases on which the weights are checked: every argument takes several values."""
    (_, fig1, fig1_samples), (_, uneven, uneven_samples) = variance_cases()
    fig1_variance = waypoint_variance(fig1, fig1_samples)
    uneven_variance = waypoint_variance(uneven, uneven_samples)
    return [
        WeightCase("the Fig. 1-like variance, β = 1, clamp 0.99", fig1_variance, 1.0, 0.99),
        WeightCase("the Fig. 1-like variance, β = 10, clamp 0.99", fig1_variance, 10.0, 0.99),
        WeightCase("a 2-D variance with uneven segments, β = 0.5, clamp 0.8", uneven_variance,
                   0.5, 0.8),
        WeightCase("the Fig. 1-like variance, β = 2, clamp 0.5", fig1_variance, 2.0, 0.5),
        WeightCase("a variance that is zero everywhere, β = 2, clamp 0.99", np.zeros((5, 3)),
                   2.0, 0.99),
    ]


def _scaled(variance: np.ndarray, normalizer: Any, clamp: float | None) -> np.ndarray:
    """V / normalizer, clamped at ``clamp`` (none if None); zero where the normalizer is 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        scaled = np.where(np.asarray(normalizer) > 0, variance / normalizer, 0.0)
    return scaled if clamp is None else np.minimum(scaled, clamp)


#: The usual slips, each as the weights it gives on a case.
SLIPS = {
    "β must divide (eq. 6: W = (1 − V̄)/β), not multiply":
        lambda c: (1.0 - _scaled(c.variance, c.variance.max(), c.clamp)) * c.beta,
    "the weights are (1 − V̄)/β itself: do not square it":
        lambda c: (1.0 - _scaled(c.variance, c.variance.max(), c.clamp)) ** 2 / c.beta,
    "the weights are (1 − V̄)/β itself: do not take its square root":
        lambda c: np.sqrt(1.0 - _scaled(c.variance, c.variance.max(), c.clamp)) / c.beta,
    "the weight is 1 − V̄ over β: it must fall as the variance grows, not V̄/β":
        lambda c: _scaled(c.variance, c.variance.max(), c.clamp) / c.beta,
    "each DoF seems normalised by its own maximum — eq. 5 divides by one scalar, the largest "
    "variance over all DoF and all times":
        lambda c: (1.0 - _scaled(c.variance, c.variance.max(axis=0), c.clamp)) / c.beta,
    "each instant seems normalised by its own maximum — eq. 5 divides by one scalar, the "
    "largest variance over all DoF and all times, not per instant":
        lambda c: (1.0 - _scaled(c.variance, c.variance.max(axis=1, keepdims=True), c.clamp))
        / c.beta,
    "use the beta argument: the weights are (1 − V̄)/β with the β given":
        lambda c: variance_to_weights(c.variance, 1.0, c.clamp),
    "the clamp is the max_scaled_variance argument, not a fixed 0.99":
        lambda c: (1.0 - _scaled(c.variance, c.variance.max(), 0.99)) / c.beta,
    "clamp the scaled variance V̄ at max_scaled_variance so that no weight vanishes":
        lambda c: (1.0 - _scaled(c.variance, c.variance.max(), None)) / c.beta,
    "clamp V̄ before dividing by β: the smallest weight is (1 − clamp)/β, not 1 − clamp":
        lambda c: np.maximum((1.0 - _scaled(c.variance, c.variance.max(), None)) / c.beta,
                             1.0 - c.clamp),
    "clamp V̄ from above, np.minimum(V̄, max_scaled_variance): np.maximum lifts every scaled "
    "variance up to the clamp (and np.minimum(1 − V̄, 1 − clamp), the same formula, caps every "
    "weight at (1 − clamp)/β: the floor is np.maximum(1 − V̄, 1 − clamp))":
        lambda c: (1.0 - np.maximum(_scaled(c.variance, c.variance.max(), None), c.clamp))
        / c.beta,
    "the clamp is max_scaled_variance itself: V̄ is clamped at it, min(V̄, max_scaled_variance), "
    "not at 1 − max_scaled_variance":
        lambda c: (1.0 - _scaled(c.variance, c.variance.max(), 1.0 - c.clamp)) / c.beta,
    "the clamp floors the weights, it does not cap them: np.minimum(..., 1 − clamp) keeps every "
    "weight at or below 1 − clamp — W = (1 − min(V̄, clamp))/β never falls below (1 − clamp)/β":
        lambda c: np.minimum((1.0 - _scaled(c.variance, c.variance.max(), None)) / c.beta,
                             1.0 - c.clamp),
    "eq. 5 divides by the largest variance, max(V), not by the sum of the variances":
        lambda c: (1.0 - _scaled(c.variance, c.variance.sum(), c.clamp)) / c.beta,
    "normalise the variance by its largest value first (eq. 5), then clamp":
        lambda c: (1.0 - np.minimum(c.variance, c.clamp)) / c.beta,
    "a variance that is zero everywhere leaves nothing uncertain: V̄ = 0, so every weight is "
    "1/β, not the clamp's (1 − clamp)/β":
        lambda c: variance_to_weights(c.variance, c.beta, c.clamp) if c.variance.max() > 0
        else np.full(c.variance.shape, (1.0 - c.clamp) / c.beta),
    "each weight goes with the variance at its own index: yours are one sample late (shifted "
    "forward, as np.roll(..., 1) does)":
        lambda c: np.roll(variance_to_weights(c.variance, c.beta, c.clamp), 1, axis=0),
    "each weight goes with the variance at its own index: yours are one sample early (shifted "
    "back, as np.roll(..., -1) does)":
        lambda c: np.roll(variance_to_weights(c.variance, c.beta, c.clamp), -1, axis=0),
}


def _weights_of(weights: Any, case: WeightCase) -> np.ndarray:
    """The student's weights on one case, checked for shape and finiteness."""
    what = f"weights(variance, beta={case.beta:g}, max_scaled_variance={case.clamp:g}) on " \
           f"{case.name}"
    raw, changed = call_on_copies(weights, what, {"variance": case.variance, "beta": case.beta,
                                                  "max_scaled_variance": case.clamp})
    if changed:
        raise Failed(f"on {case.name} your function changed the variance it was given: it must "
                     "leave its input as it is — `variance /= ...` or `np.minimum(v, c, out=v)` "
                     "on `v = np.asarray(variance)` writes into the caller's array; compute a new "
                     "one instead, `scaled = variance / variance.max()`")
    if case.variance.max() == 0 and not np.all(np.isfinite(np.asarray(raw, dtype=float))):
        raise Failed(f"on {case.name} the weights contain NaN or inf: a trajectory that never "
                     "varies has max(V) = 0, do not divide by it — every weight is 1/β")
    return as_array(raw, f"the result on {case.name}", case.variance.shape,
                    "one weight per sample and DoF, the shape of the variance")


#: Why an answer right on (samples, DoF) profiles fails on another shape.
SHAPE_HINT = (" — right on (samples, DoF) profiles, so some step assumes two dimensions: the "
              "handout asks for a variance of any shape, and eq. 5's maximum is over every entry")


def shape_cases() -> list[WeightCase]:
    """Variances of other shapes than (samples, DoF), which the handout promises too: one
    instant's (3,), mid-segment (at a waypoint the variance is round-off, whose scaling means
    nothing), and a stack of two profiles (2, N, 3)."""
    fig1_variance = weight_cases()[0].variance
    return [
        WeightCase("one instant's variance, shape (3,), β = 2, clamp 0.9",
                   fig1_variance[len(fig1_variance) // 4], 2.0, 0.9),
        WeightCase("two profiles stacked, shape (2, N, 3), β = 1, clamp 0.99",
                   np.stack([fig1_variance, 0.5 * fig1_variance]), 1.0, 0.99),
    ]


#: The ε hint: a whole profile within :data:`CLOSE` of eq. 6's reads as an ε added somewhere.
EPSILON_HINT = (" — close but not equal everywhere (the grader allows 1e-6): did you add a small "
                "ε, to max(V) say? For max(V) = 0 test it (`if`), do not add an ε")


def _compare(got: list[np.ndarray], cases: list[WeightCase], hint: str = "") -> None:
    """Raises :class:`Failed` at the first weight of ``got`` that differs from eq. 6's, naming
    the slip that explains every case, else the ε of a near miss, else ``hint``."""
    for case, value in zip(cases, got, strict=True):
        expected = variance_to_weights(case.variance, case.beta, case.clamp)
        wrong = ~np.isclose(value, expected, rtol=1e-6, atol=1e-9)
        if wrong.any():
            index = tuple(int(i) for i in np.argwhere(wrong)[0])
            where = (f"at sample {index[0]} DoF {index[1]} (variance "
                     f"{fmt(case.variance[index])})" if len(index) == 2 else f"at index {index}")
            near = np.all(np.abs(value - expected) < CLOSE * np.abs(expected))
            raise Failed(f"on {case.name}, {where} the weight is "
                         f"{versus(float(value[index]), float(expected[index]))}"
                         + (named_slip(got, cases, SLIPS) or (EPSILON_HINT if near else hint)))


def _check_weights(weights: Any) -> str:
    cases = weight_cases()
    # the varying profiles first, so that a missing max(V) = 0 guard does not hide other slips
    varying = [case for case in cases if case.variance.max() > 0]
    constant = [case for case in cases if case.variance.max() == 0]
    got = [_weights_of(weights, case) for case in varying]
    _compare(got, varying)
    _compare(got + [_weights_of(weights, case) for case in constant], varying + constant,
             " — a variance that is zero everywhere leaves nothing uncertain: every weight is "
             "then 1/β, in the same shape as the variance")
    for case in shape_cases():   # the formula is right: does it hold for any shape?
        try:
            value = _weights_of(weights, case)
        except Failed as failure:
            raise Failed(f"{failure}{SHAPE_HINT}") from None
        _compare([value], [case], SHAPE_HINT)
    profiles = {case.variance.tobytes() for case in cases}
    return (f"W = (1 − min(V / max V, clamp)) / β on {len(cases)} cases ({len(profiles)} variance "
            f"profiles, {len({case.beta for case in cases})} values of β, "
            f"{len({case.clamp for case in cases})} clamps): 1/β at the waypoints, falling with "
            "the variance, never below (1 − clamp)/β; and on variances of shape (3,) and "
            "(2, N, 3)")


def grade_weights(answer: Any) -> Feedback:
    """Exercise 2: ``answer(variance, beta, max_scaled_variance)`` gives the weights of
    eqs. 5–6, the shape of ``variance``."""
    return grade(EXERCISE, answer, "a function weights(variance, beta, max_scaled_variance)",
                 _check_weights, library=(variance_to_weights,))
