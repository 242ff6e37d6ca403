"""Exercise 1: the squared-exponential kernel (eq. 7) and the GP variance (eqs. 8–13).

The graders compare the student's functions with
:func:`vmwbc.method.variance.squared_exponential` and
:func:`vmwbc.method.variance.waypoint_variance` on several inputs, and name the first check that
fails.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from vmwbc.course.feedback import Failed, Feedback, as_array, call, fmt, grade
from vmwbc.method.trajectory import WaypointTrajectory
from vmwbc.method.variance import squared_exponential, waypoint_variance

KERNEL = "Exercise 1a"
VARIANCE = "Exercise 1b"

#: (m, centers, sigma2, length) on which the kernel is checked: not square, so that a
#: transposed answer shows.
KERNEL_CASES = (
    (np.linspace(1.0, 4.0, 7), np.arange(1.0, 5.0), 0.5, 0.4),
    (np.array([0.0, 0.3, 1.0, 2.5, 5.0]), np.array([1.0, 2.0, 3.0]), 2.0, 1.3),
)


def _kernel_diagnosis(got: np.ndarray, m: np.ndarray, centers: np.ndarray, sigma2: float,
                      length: float) -> str:
    """A guess at what went wrong, from the usual slips; '' if none fits."""
    d2 = (m[:, None] - centers[None, :]) ** 2
    slips = {
        "the exponent's denominator must be 2 l_k², not l_k²": sigma2 * np.exp(-d2 / length**2),
        "the exponent's denominator must be 2 l_k² (l_k squared), not 2 l_k":
            sigma2 * np.exp(-d2 / (2.0 * length)),
        "the kernel must be multiplied by σ_k² (its height: k_i(c_i) = σ_k²)":
            np.exp(-d2 / (2.0 * length**2)),
        "the kernel's height is σ_k² itself, not σ_k (do not take a square root)":
            np.sqrt(sigma2) * np.exp(-d2 / (2.0 * length**2)),
        "the exponent must be negative: the kernel falls as m moves away from c_i":
            sigma2 * np.exp(d2 / (2.0 * length**2)),
        "the distance must be squared: (m − c_i)², not |m − c_i|":
            sigma2 * np.exp(-np.sqrt(d2) / (2.0 * length**2)),
    }
    for hint, value in slips.items():
        if value.shape == got.shape and np.allclose(got, value, rtol=1e-6, atol=1e-12):
            return f" — {hint}"
    return ""


def _check_kernel(kernel: Any) -> str:
    for m, centers, sigma2, length in KERNEL_CASES:
        what = f"kernel(m, centers, {sigma2:g}, {length:g}) with {m.size} inputs and " \
               f"{centers.size} centres"
        got = as_array(call(kernel, what, m.copy(), centers.copy(), sigma2, length),
                       f"the result of {what}", (m.size, centers.size),
                       "one row per input m, one column per centre")
        expected = squared_exponential(m, centers, sigma2, length)
        wrong = ~np.isclose(got, expected, rtol=1e-6, atol=1e-12)
        if wrong.any():
            i, j = np.argwhere(wrong)[0]
            raise Failed(
                f"with σ_k² = {sigma2:g}, l_k = {length:g}: at m = {fmt(m[i])} the kernel of "
                f"centre c = {fmt(centers[j])} is {fmt(got[i, j])}, expected "
                f"{fmt(expected[i, j])}" + _kernel_diagnosis(got, m, centers, sigma2, length))
    return ("k_i(m) = σ_k² exp(−(m − c_i)² / (2 l_k²)) for every input against every centre, "
            "checked on 2 sets of inputs")


def grade_kernel(answer: Any) -> Feedback:
    """Exercise 1a: ``answer(m, centers, sigma2, length)`` is the (N, N_k) kernel of eq. 7."""
    return grade(KERNEL, answer, "a function kernel(m, centers, sigma2, length)", _check_kernel)


def variance_cases() -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(name, path, waypoint_samples) on which the variance is checked.

    The Fig. 1 trajectory (4 waypoints, equal segments), and a 2-D one through 3 waypoints
    with segments of 1 s and 3 s, so that the map from samples to waypoint indices is not
    uniform.
    """
    fig1 = WaypointTrajectory(
        np.array([[0.0, 0.0, 0.0], [0.1, 0.25, 0.1], [0.3, 0.15, 0.25], [0.45, 0.35, 0.05]]),
        np.array([0.0, 2.0, 4.0, 6.0]), sample_period=0.05)
    uneven = WaypointTrajectory(np.array([[0.0, 0.0], [0.2, 0.1], [0.3, -0.2]]),
                                np.array([0.0, 1.0, 4.0]), sample_period=0.05)
    return [("the Fig. 1 trajectory", fig1.path, fig1.waypoint_samples),
            ("a 2-D trajectory with uneven segments", uneven.path, uneven.waypoint_samples)]


def _variance_diagnosis(got: np.ndarray, path: np.ndarray, samples: np.ndarray) -> str:
    sigma2 = np.var(path, axis=0, ddof=1)
    reference = waypoint_variance(path, samples)
    unit = reference / sigma2
    slips = {
        "σ_k² must use the N_r − 1 denominator (eq. 12: np.var(..., ddof=1))":
            unit * np.var(path, axis=0),
        "multiply the unit-kernel variance by σ_k² of each DoF (eq. 11: K** = σ_k²)": unit,
        "l_k = N_λ / α_l (eq. 13), not α_l / N_λ":
            waypoint_variance(path, samples, alpha_l=samples.size**2 / 10.0),
    }
    for hint, value in slips.items():
        if np.allclose(got, value, rtol=1e-5, atol=1e-9 * sigma2.max()):
            return f" — {hint}"
    return ""


def _check_variance(variance: Any) -> str:
    for name, path, samples in variance_cases():
        what = f"variance(path, waypoint_samples) on {name}"
        got = as_array(call(variance, what, path.copy(), samples.copy()),
                       f"the result on {name}", path.shape, "the shape of path: (N_r, D)")
        sigma2 = np.var(path, axis=0, ddof=1)
        tol = 1e-7 * sigma2.max()
        if got.min() < -tol:
            i, k = np.unravel_index(np.argmin(got), got.shape)
            raise Failed(f"on {name}, at sample {i} DoF {k} the variance is {fmt(got[i, k])}: "
                         "a variance is never negative")
        for j, sample in enumerate(samples, start=1):
            if np.abs(got[sample]).max() > tol:
                k = int(np.argmax(np.abs(got[sample])))
                raise Failed(
                    f"on {name}, at waypoint {j} (sample {sample}) the variance of DoF {k} is "
                    f"{fmt(got[sample, k], 3)}, expected 0 — the posterior variance must vanish "
                    "where the trajectory is certain (the kernel centres c_j = j sit on the "
                    "waypoints, and sample waypoint_samples[j − 1] maps to m = j)")
        expected = waypoint_variance(path, samples)
        wrong = ~np.isclose(got, expected, rtol=1e-5, atol=tol)
        if wrong.any():
            i, k = np.argwhere(wrong)[0]
            raise Failed(f"on {name}, at sample {i} DoF {k} the variance is {fmt(got[i, k])}, "
                         f"expected {fmt(expected[i, k])}"
                         + _variance_diagnosis(got, path, samples))
    return ("the GP variance is zero at every waypoint, rises between them and matches "
            "vmwbc.method.variance.waypoint_variance on 2 trajectories")


def grade_variance(answer: Any) -> Feedback:
    """Exercise 1b: ``answer(path, waypoint_samples)`` is the (N_r, D) variance of eqs. 8–13."""
    return grade(VARIANCE, answer, "a function variance(path, waypoint_samples)",
                 _check_variance)
