r"""Exercise 6: the effect of β, the maximum weight factor of eq. 6.

Two graders. :func:`grade_weight_bounds`: the range of a task's weight as a function of β,
:math:`[(1 - 0.99)/\beta,\ 1/\beta]`. :func:`grade_trade_off`: a one-DoF conflict between a hand
task :math:`x = a` of weight :math:`1/\beta` (its variance at zero) and a balance task
:math:`x = b` of weight :math:`w_b`; the weighted least-squares compromise

.. math::  x^* = \arg\min_x\ \tfrac{1}{\beta}(x - a)^2 + w_b (x - b)^2
           = \frac{a/\beta + w_b\, b}{1/\beta + w_b}

gives the hand the share :math:`(x^* - b)/(a - b) = 1 / (1 + \beta w_b)` of the conflict, which
falls as β grows: β divides.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from vmwbc.course.feedback import (
    CLOSE,
    Failed,
    Feedback,
    call,
    describe_type,
    fmt,
    grade,
    named_slip,
    versus,
)
from vmwbc.method.weights import variance_to_weights

BOUNDS = "Exercise 6a"
TRADE_OFF = "Exercise 6b"

BETAS = (0.1, 0.5, 1.0, 2.5, 10.0)


def reference_bounds(beta: float, max_scaled_variance: float = 0.99) -> tuple[float, float]:
    """(smallest, largest) weight of eq. 6, from the library's map."""
    low, high = variance_to_weights(np.array([1.0, 0.0]), beta, max_scaled_variance)
    return float(low), float(high)


def reference_trade_off(beta: float, hand_target: float, balance_target: float,
                        balance_weight: float = 1.0) -> float:
    """The 1-DoF weighted least-squares compromise x*."""
    hand_weight = 1.0 / beta
    return (hand_weight * hand_target + balance_weight * balance_target) / (
        hand_weight + balance_weight)


def _number(value: Any, what: str) -> float:
    if value is None:
        raise Failed(f"{what} is None: did you forget a `return`?")
    if isinstance(value, str | bytes):
        raise Failed(f"{what} is a string, expected a number")
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise Failed(f"{what} is {describe_type(value)}, expected a number") from None
    if array.size != 1:
        raise Failed(f"{what} has shape {array.shape}, expected one number")
    number = float(array.reshape(()))
    if not np.isfinite(number):
        raise Failed(f"{what} is {number}, expected a finite number")
    return number


#: (β, clamp) of the bounds' checks: every argument varied.
BOUND_CASES = tuple((beta, clamp) for clamp in (0.99, 0.8) for beta in BETAS)

#: The usual slips, each as the (smallest, largest) weight it gives for (β, clamp).
BOUND_SLIPS = {
    "the smallest weight comes first: return (smallest, largest)":
        lambda c: reference_bounds(*c)[::-1],
    "β divides in eq. 6, it does not multiply": lambda c: ((1.0 - c[1]) * c[0], c[0]),
    "the scaled variance is clamped at max_scaled_variance, so the weight never reaches 0":
        lambda c: (0.0, 1.0 / c[0]),
    "use the max_scaled_variance argument: your smallest weight stays the same whatever clamp "
    "it is given": lambda c: ((1.0 - 0.99) / c[0], 1.0 / c[0]),
    "use the beta argument: your weights stay the same whatever β they are given":
        lambda c: ((1.0 - c[1]) / 10.0, 1.0 / 10.0),
    "β divides the whole weight of eq. 6, the smallest one too":
        lambda c: (1.0 - c[1], 1.0 / c[0]),
    "the weight of eq. 6 is 1 minus the scaled variance, over β: it falls as the variance "
    "grows": lambda c: (c[1] / c[0], 1.0 / c[0]),
    "a weight is never negative: the scaled variance is at most the clamp, which is below 1":
        lambda c: ((c[1] - 1.0) / c[0], 1.0 / c[0]),
    "β divides the largest weight too (the weight where the variance is zero)":
        lambda c: ((1.0 - c[1]) / c[0], 1.0),
    "the clamp bounds the scaled variance, before β divides: subtract the clamp from 1 first, "
    "then divide that difference by β (your smallest weight divides the clamp alone by β)":
        lambda c: (1.0 - c[1] / c[0], 1.0 / c[0]),
    "the clamp bounds the scaled variance, before β divides: subtract the clamp from 1 first, "
    "then divide that difference by β (your smallest weight subtracts the clamp from the "
    "largest weight)": lambda c: (1.0 / c[0] - c[1], 1.0 / c[0]),
}


def _pair(result: Any, what: str) -> tuple[float, float]:
    """Two numbers from a student's (smallest, largest), or a :class:`Failed` saying why not."""
    if not isinstance(result, tuple | list | np.ndarray) or len(result) != 2:
        raise Failed(f"{what} returned {describe_type(result)}, expected two numbers: "
                     "(smallest weight, largest weight)")
    if np.ndim(result) != 1:
        raise Failed(f"{what} returned an array of shape {np.shape(result)}, expected two plain "
                     "numbers (smallest weight, largest weight), a pair of shape (2,)")
    low, high = (_number(x, f"the {name} weight from {what}")
                 for x, name in zip(result, ("smallest", "largest"), strict=True))
    return low, high


def _check_bounds(bounds: Any) -> str:
    got = [_pair(call(bounds, f"weight_bounds({beta:g}, {clamp:g})", beta, clamp),
                 f"weight_bounds({beta:g}, {clamp:g})") for beta, clamp in BOUND_CASES]
    for (beta, clamp), (low, high) in zip(BOUND_CASES, got, strict=True):
        exp_low, exp_high = reference_bounds(beta, clamp)
        if not (np.isclose(low, exp_low) and np.isclose(high, exp_high)):
            raise Failed(f"weight_bounds({beta:g}, {clamp:g}) returned ({fmt(low)}, "
                         f"{fmt(high)}), expected ({fmt(exp_low)}, {fmt(exp_high)})"
                         + named_slip(got, BOUND_CASES, BOUND_SLIPS))
    return "the weights lie in [(1 − clamp)/β, 1/β] for 5 values of β and 2 clamps"


#: (hand target a, balance target b, balance weight w_b) of the checks.
TRADE_CASES = tuple((beta, a, b, w_b) for a, b, w_b in
                    ((0.10, 0.0, 1.0), (-0.3, 0.2, 4.0), (1.0, 2.0, 0.25)) for beta in BETAS)

#: The usual slips, each as the x* it gives for (β, a, b, w_b).
TRADE_SLIPS = {
    "β must divide the hand's weight (w = 1/β), not multiply it":
        lambda c: reference_trade_off(1.0 / c[0], *c[1:]),
    "the weights enter once: scale each row of the least-squares problem by √w, not by w (that "
    "squares the weights)": lambda c: reference_trade_off(c[0] ** 2, c[1], c[2], c[3] ** 2),
    "the compromise depends on the weights: it is not the plain mean of the targets":
        lambda c: (c[1] + c[2]) / 2.0,
    "return the compromise x* itself, not the hand's share of the conflict":
        lambda c: 1.0 / (1.0 + c[0] * c[3]),
    "return the compromise x* itself, not its distance from the hand's target":
        lambda c: c[1] - reference_trade_off(*c),
    "return the compromise x* itself, not its distance from the balance target":
        lambda c: reference_trade_off(*c) - c[2],
    "use the balance_weight argument: the balance task's weight is w_b, not 1":
        lambda c: reference_trade_off(c[0], c[1], c[2], 1.0),
    "each target goes with its own task's weight: a with 1/β, b with w_b":
        lambda c: (c[3] * c[1] + c[2] / c[0]) / (1.0 / c[0] + c[3]),
    "check the signs: both tasks pull x toward their targets": lambda c: (
        c[1] / c[0] - c[3] * c[2]) / (1.0 / c[0] + c[3]),
    "x* is a weighted mean of the two targets: divide by the sum of both weights, the hand's "
    "1/β too": lambda c: (c[1] / c[0] + c[3] * c[2]) / c[3],
    "x* is a weighted mean of the two targets: divide by the sum of both weights, the "
    "balance's w_b too": lambda c: (c[1] / c[0] + c[3] * c[2]) * c[0],
    "x* is a weighted mean of the two targets: divide by the sum of both weights, where the "
    "hand's weight is 1/β, not 1": lambda c: (c[1] / c[0] + c[3] * c[2]) / (1.0 + c[3]),
}


def _share(x: float, a: float, b: float, expected: float) -> str:
    """" (the hand's share … is s, expected …)" of a wrong x*, and, if s is outside [0, 1],
    that a compromise lies between the targets."""
    share = (x - b) / (a - b)
    outside = "" if 0.0 <= share <= 1.0 else (
        ": x* is not between the two targets, where a weighted compromise lies")
    return (f" (the hand's share of the conflict, (x* − b)/(a − b), is {fmt(share, 3)}, expected "
            f"{fmt(expected, 3)}{outside})")


def _check_trade_off(trade_off: Any) -> str:
    got = []
    for beta, a, b, w_b in TRADE_CASES:
        what = f"trade_off(beta={beta:g}, hand_target={a:g}, balance_target={b:g}, " \
               f"balance_weight={w_b:g})"
        got.append(_number(call(trade_off, what, beta, a, b, w_b), f"the result of {what}"))
    for (beta, a, b, w_b), x in zip(TRADE_CASES, got, strict=True):
        expected = reference_trade_off(beta, a, b, w_b)
        if not np.isclose(x, expected, rtol=1e-6, atol=1e-9):
            # the named slip says what went wrong; else the share of the conflict may tell,
            # unless x* is a near miss, whose share reads as the expected one
            slip = named_slip(got, TRADE_CASES, TRADE_SLIPS)
            near = abs(x - expected) < CLOSE * abs(expected)
            share = "" if slip or near else _share(x, a, b, 1.0 / (1.0 + beta * w_b))
            raise Failed(f"trade_off(beta={beta:g}, hand_target={a:g}, balance_target={b:g}, "
                         f"balance_weight={w_b:g}) is {versus(x, expected)}{share}{slip}")
    return ("x* = (a/β + w_b b)/(1/β + w_b): the hand's share of the conflict, 1/(1 + β w_b), "
            "falls as β grows")


def grade_weight_bounds(answer: Any) -> Feedback:
    """Exercise 6a: ``answer(beta, max_scaled_variance)`` returns (smallest, largest) weight."""
    return grade(BOUNDS, answer, "a function weight_bounds(beta, max_scaled_variance)",
                 _check_bounds, library=(reference_bounds,))


def grade_trade_off(answer: Any) -> Feedback:
    """Exercise 6b: ``answer(beta, hand_target, balance_target, balance_weight)`` returns x*."""
    return grade(TRADE_OFF, answer,
                 "a function trade_off(beta, hand_target, balance_target, balance_weight)",
                 _check_trade_off, library=(reference_trade_off,))
