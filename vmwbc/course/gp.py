"""Exercise 1: the squared-exponential kernel (eq. 7) and the GP variance (eqs. 8–13).

The graders compare the student's functions with
:func:`vmwbc.method.variance.squared_exponential` and
:func:`vmwbc.method.variance.waypoint_variance` on several inputs, and name the first check that
fails.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from vmwbc.course.feedback import (
    Failed,
    Feedback,
    as_array,
    call_on_copies,
    fmt,
    grade,
    named_slip,
)
from vmwbc.method.trajectory import WaypointTrajectory
from vmwbc.method.variance import squared_exponential, waypoint_variance

KERNEL = "Exercise 1a"
VARIANCE = "Exercise 1b"

class KernelCase(NamedTuple):
    """One call of the student's kernel."""

    m: np.ndarray
    centers: np.ndarray
    sigma2: float
    length: float


#: The kernel's cases: never square (a transposed answer shows), every argument varied.
KERNEL_CASES = (
    KernelCase(np.linspace(1.0, 4.0, 7), np.arange(1.0, 5.0), 0.5, 0.4),
    KernelCase(np.array([0.0, 0.3, 1.0, 2.5, 5.0]), np.array([1.0, 2.0, 3.0]), 2.0, 1.3),
    KernelCase(np.linspace(0.5, 6.5, 9), np.arange(1.0, 7.0), 1.0, 2.5),
)


def _squared_distance(case: KernelCase) -> np.ndarray:
    return (case.m[:, None] - case.centers[None, :]) ** 2


#: The usual slips, each as the kernel it gives on a case.
KERNEL_SLIPS = {
    "operator precedence: `/ 2 * l**2` divides by 2 and then multiplies by l_k²; the "
    "denominator 2 l_k² needs parentheses, `/ (2 * l**2)`":
        lambda c: c.sigma2 * np.exp(-_squared_distance(c) / 2.0 * c.length**2),
    "the exponent's denominator must be 2 l_k², not l_k²":
        lambda c: c.sigma2 * np.exp(-_squared_distance(c) / c.length**2),
    "the exponent's denominator must be 2 l_k² (l_k squared), not 2 l_k":
        lambda c: c.sigma2 * np.exp(-_squared_distance(c) / (2.0 * c.length)),
    "the exponent's denominator must be 2 l_k², not l_k":
        lambda c: c.sigma2 * np.exp(-_squared_distance(c) / c.length),
    "the exponent's denominator is 2 l_k², not (2 l_k)²":
        lambda c: c.sigma2 * np.exp(-_squared_distance(c) / (2.0 * c.length) ** 2),
    "the kernel must be multiplied by σ_k² (its height: k_i(c_i) = σ_k²)":
        lambda c: np.exp(-_squared_distance(c) / (2.0 * c.length**2)),
    "the kernel's height is σ_k² itself, not σ_k (do not take a square root)":
        lambda c: np.sqrt(c.sigma2) * np.exp(-_squared_distance(c) / (2.0 * c.length**2)),
    "the kernel's height is σ_k² itself, the sigma2 argument: do not square it again":
        lambda c: c.sigma2**2 * np.exp(-_squared_distance(c) / (2.0 * c.length**2)),
    "the exponent must be negative: the kernel falls as m moves away from c_i":
        lambda c: c.sigma2 * np.exp(_squared_distance(c) / (2.0 * c.length**2)),
    "the distance must be squared: (m − c_i)², not |m − c_i|":
        lambda c: c.sigma2 * np.exp(-np.sqrt(_squared_distance(c)) / (2.0 * c.length**2)),
    "use the sigma2 argument: your kernel's height stays the same whatever σ_k² it is given":
        lambda c: KERNEL_CASES[0].sigma2 * np.exp(-_squared_distance(c) / (2.0 * c.length**2)),
    "use the length argument: your kernel's width stays the same whatever l_k it is given":
        lambda c: c.sigma2 * np.exp(-_squared_distance(c) / (2.0 * KERNEL_CASES[0].length**2)),
    "the exponent is divided by 2 l_k²: your kernel leaves l_k out (as if l_k = 1)":
        lambda c: c.sigma2 * np.exp(-_squared_distance(c) / 2.0),
    "the length argument is l_k itself: the denominator is 2 l_k², not 2 l_k⁴ (do not square "
    "it twice)": lambda c: c.sigma2 * np.exp(-_squared_distance(c) / (2.0 * c.length**4)),
    "measure m from the centres as given, m − c_i: your centres are shifted by +1":
        lambda c: squared_exponential(c.m, c.centers + 1.0, c.sigma2, c.length),
    "measure m from the centres as given, m − c_i: your centres are shifted by −1":
        lambda c: squared_exponential(c.m, c.centers - 1.0, c.sigma2, c.length),
}


def _check_kernel(kernel: Any) -> str:
    got = []
    for case in KERNEL_CASES:
        what = f"kernel(m, centers, {case.sigma2:g}, {case.length:g}) with {case.m.size} " \
               f"inputs and {case.centers.size} centres"
        raw, changed = call_on_copies(kernel, what, {"m": case.m, "centers": case.centers,
                                                     "sigma2": case.sigma2, "length": case.length})
        if changed:
            first = changed[0]
            raise Failed(f"{what}: your kernel changed the {' and '.join(changed)} it was given "
                         f"(`{first} /= length` on `{first} = np.asarray({first})` writes into "
                         "the caller's array): "
                         "exercise 1b calls kernel(centers, centers, …) and would find its centres "
                         "moved — compute new arrays instead, `(m - c) / length`")
        got.append(as_array(raw, f"the result of {what}", (case.m.size, case.centers.size),
                            "one row per input m, one column per centre"))
    for case, value in zip(KERNEL_CASES, got, strict=True):
        expected = squared_exponential(case.m, case.centers, case.sigma2, case.length)
        wrong = ~np.isclose(value, expected, rtol=1e-6, atol=1e-12)
        if wrong.any():
            i, j = np.argwhere(wrong)[0]
            raise Failed(
                f"with σ_k² = {case.sigma2:g}, l_k = {case.length:g}: at m = {fmt(case.m[i])} "
                f"the kernel of centre c = {fmt(case.centers[j])} is {fmt(value[i, j])}, "
                f"expected {fmt(expected[i, j])}"
                + named_slip(got, KERNEL_CASES, KERNEL_SLIPS, atol=1e-12))
    return ("k_i(m) = σ_k² exp(−(m − c_i)² / (2 l_k²)) for every input against every centre, "
            f"checked on {len(KERNEL_CASES)} sets of inputs, σ_k² and l_k")


def grade_kernel(answer: Any) -> Feedback:
    """Exercise 1a: ``answer(m, centers, sigma2, length)`` is the (N, N_k) kernel of eq. 7."""
    return grade(KERNEL, answer, "a function kernel(m, centers, sigma2, length)", _check_kernel,
                 library=(squared_exponential,))


def variance_cases() -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(name, path, waypoint_samples) on which the variance is checked.

    A trajectory like Fig. 1's (4 made-up waypoints, equal segments), and a 2-D one through 3
    waypoints with segments of 1 s and 3 s, so that the map from samples to waypoint indices is
    not uniform.
    """
    fig1 = WaypointTrajectory(
        np.array([[0.0, 0.0, 0.0], [0.1, 0.25, 0.1], [0.3, 0.15, 0.25], [0.45, 0.35, 0.05]]),
        np.array([0.0, 2.0, 4.0, 6.0]), sample_period=0.05)
    uneven = WaypointTrajectory(np.array([[0.0, 0.0], [0.2, 0.1], [0.3, -0.2]]),
                                np.array([0.0, 1.0, 4.0]), sample_period=0.05)
    return [("the grader's Fig. 1-like trajectory (a shorter copy of the notebook's, sampled "
             "every 0.05 s instead of 0.01 s)", fig1.path, fig1.waypoint_samples),
            ("a 2-D trajectory with uneven segments", uneven.path, uneven.waypoint_samples)]


class VarianceCase(NamedTuple):
    """One call of the student's variance: a sampled path, its waypoints' samples and α_l."""

    name: str
    path: np.ndarray
    samples: np.ndarray
    alpha_l: float


def _variance_cases() -> list[VarianceCase]:
    """Both trajectories at the paper's α_l = 10 and at another α_l each."""
    (fig1_name, fig1, fig1_samples), (uneven_name, uneven, uneven_samples) = variance_cases()
    return [VarianceCase(fig1_name, fig1, fig1_samples, 10.0),
            VarianceCase(uneven_name, uneven, uneven_samples, 10.0),
            VarianceCase(f"{fig1_name} with α_l = 4", fig1, fig1_samples, 4.0),
            VarianceCase(f"{uneven_name} with α_l = 25", uneven, uneven_samples, 25.0)]


def _unit_variance(case: VarianceCase, alpha_l: float | None = None) -> np.ndarray:
    """The variance of eqs. 8–13 divided by σ_k² of each DoF (the unit-kernel variance)."""
    alpha = case.alpha_l if alpha_l is None else alpha_l
    return (waypoint_variance(case.path, case.samples, alpha)
            / np.var(case.path, axis=0, ddof=1))


#: The usual slips, each as the variance it gives on a case.
VARIANCE_SLIPS = {
    "σ_k² must use the N_r − 1 denominator (eq. 12: np.var(..., ddof=1))":
        lambda c: _unit_variance(c) * np.var(c.path, axis=0),
    "multiply the unit-kernel variance by σ_k² of each DoF (eq. 11: K** = σ_k²)":
        _unit_variance,
    "l_k = N_λ / α_l (eq. 13), not α_l / N_λ":
        lambda c: waypoint_variance(c.path, c.samples, alpha_l=c.samples.size**2 / c.alpha_l),
    "use the alpha_l argument: l_k = N_λ / α_l with the α_l given, not a fixed 10":
        lambda c: waypoint_variance(c.path, c.samples, alpha_l=10.0),
    "l_k = N_λ / α_l (eq. 13) with N_λ the number of waypoints, len(waypoint_samples), not "
    "N_λ − 1": lambda c: waypoint_variance(
        c.path, c.samples, alpha_l=c.alpha_l * c.samples.size / (c.samples.size - 1)),
    "l_k = N_λ / α_l (eq. 13) with N_λ the number of waypoints, len(waypoint_samples), not "
    "N_r the number of path samples": lambda c: waypoint_variance(
        c.path, c.samples, alpha_l=c.alpha_l * c.samples.size / len(c.path)),
    "l_k = N_λ / α_l (eq. 13) with N_λ the number of waypoints of the trajectory given, "
    "len(waypoint_samples), not a fixed 4 (the notebook's trajectory)": lambda c:
        waypoint_variance(c.path, c.samples, alpha_l=c.alpha_l * c.samples.size / 4),
    "each DoF has its own σ_k², the variance of its own column of the path (eq. 12: "
    "np.var(path, axis=0, ddof=1)), not one σ² over every DoF":
        lambda c: _unit_variance(c) * np.var(c.path, ddof=1),
    "the kernel inside the variance is eq. 7's, exp(−(m − c_i)² / (2 l_k²)): the ½ is missing":
        lambda c: waypoint_variance(c.path, c.samples, alpha_l=c.alpha_l * np.sqrt(2.0)),
    "take no square root: the variance is the unit-kernel variance of eq. 8 itself, times σ_k²":
        lambda c: np.sqrt(_unit_variance(c)) * np.var(c.path, axis=0, ddof=1),
}

#: The slips that make a variance negative, each as the variance it gives on a case.
NEGATIVE_SLIPS = {
    "K** is missing: eq. 8 is K** − k*ᵀ K⁻¹ k*, with K** = k(m, m) = σ_k² (eq. 11), the prior "
    "variance the waypoints reduce":
        lambda c: waypoint_variance(c.path, c.samples, c.alpha_l)
        - np.var(c.path, axis=0, ddof=1),
    "K** = σ_k² is right, but the explained part K_* K⁻¹ K_*ᵀ is a unit kernel's: it must be "
    "scaled by σ_k² too (kernels of height σ_k², eq. 7), so that var = σ_k² (1 − K_* K⁻¹ K_*ᵀ) "
    "with unit kernels":
        lambda c: np.var(c.path, axis=0, ddof=1) - (1.0 - _unit_variance(c)),
}


def _waypoint_hint(case: VarianceCase, value: np.ndarray, prior: np.ndarray) -> str:
    """Why a variance does not vanish at the waypoints: eq. 8's sign flipped, or the map from
    samples to m shifted by fewer samples than a segment has (it vanishes that far from every
    waypoint but an end one, which the shift may push off the path), else ""."""
    tol = 1e-7 * prior.max()
    if np.allclose(value, 2.0 * prior - waypoint_variance(case.path, case.samples, case.alpha_l),
                   rtol=1e-5, atol=tol):
        return (" — check the sign in eq. 8: the waypoints' kernels reduce the prior variance "
                "K**, they do not add to it")
    offset = value - waypoint_variance(case.path, case.samples, case.alpha_l)
    if np.allclose(offset, offset[0], rtol=1e-5, atol=tol):   # the same at every sample
        k = int(np.argmax(np.abs(offset[0])))
        return (f" — your variance is off by the same {fmt(offset[0, k], 3)} at every sample of "
                f"DoF {k}, as if K** were {fmt(prior[k] + offset[0, k], 3)}: K** = k(m, m) = "
                f"σ_k² (eq. 11), the prior variance of the DoF itself, here {fmt(prior[k], 3)}")
    n_r, shortest = len(value), int(np.diff(case.samples).min())
    for shift in sorted(range(1 - shortest, shortest), key=abs)[1:]:   # within a segment
        shifted = case.samples + shift
        shifted = shifted[(shifted >= 0) & (shifted < n_r)]   # an end waypoint may fall off
        if len(shifted) >= max(2, len(case.samples) - 1) and np.abs(value[shifted]).max() <= tol:
            samples = "1 sample" if abs(shift) == 1 else f"{abs(shift)} samples"
            return (f" — your variance vanishes {samples} "
                    f"{'after' if shift > 0 else 'before'} each waypoint: the sample "
                    "waypoint_samples[j − 1] itself must map to m = j")
    return ""


#: Below this share of σ_k², a variance left at a waypoint is a jitter's (K + εI), unless it
#: vanishes a few samples off every waypoint instead (a map from samples to centres shifted by
#: one sample leaves a small share at the waypoints too, checked first).
JITTER_SHARE = 1e-2


#: Why an argument of the variance must stay as it was given, and how to leave it so.
CHANGED_IN_PLACE = {
    "path": "it is the trajectory itself (trajectory.path), which the robot then follows — "
            "`path -= path.mean(axis=0)` on `path = np.asarray(path)` writes into the caller's "
            "array; compute a new one instead, `centred = path - path.mean(axis=0)`",
    "waypoint_samples": "they are the trajectory's own (trajectory.waypoint_samples), which the "
                        "weights are read against — `ws -= ws[0]` on `ws = np.asarray(ws)` "
                        "writes into the caller's array; compute a new one instead, "
                        "`shifted = ws - ws[0]`",
}


def _check_variance(variance: Any) -> str:
    cases = _variance_cases()
    got = []
    for case in cases:
        what = f"variance(path, waypoint_samples, alpha_l={case.alpha_l:g}) on {case.name}"
        raw, changed = call_on_copies(variance, what, {"path": case.path,
                                                       "waypoint_samples": case.samples,
                                                       "alpha_l": case.alpha_l})
        if changed:
            raise Failed(f"on {case.name} your function changed the {changed[0]} it was given: "
                         + CHANGED_IN_PLACE[changed[0]])
        got.append(as_array(raw, f"the result on {case.name}", case.path.shape,
                            "the shape of path: (N_r, D)"))
    for case, value in zip(cases, got, strict=True):
        prior = np.var(case.path, axis=0, ddof=1)
        tol = 1e-7 * prior.max()
        expected = waypoint_variance(case.path, case.samples, case.alpha_l)
        if value.min() < -tol:
            i, k = np.unravel_index(np.argmin(value), value.shape)
            raise Failed(f"on {case.name}, at sample {i} DoF {k} the variance is "
                         f"{fmt(value[i, k])}: a variance is never negative"
                         + named_slip([value], [case], NEGATIVE_SLIPS, rtol=1e-5, atol=tol))
        if (np.allclose(value**2, expected, rtol=1e-5, atol=tol)
                and not np.allclose(value, expected, rtol=1e-5, atol=tol)):
            raise Failed(f"on {case.name} your result, squared, is the variance: it looks like "
                         "the standard deviation σ — return the posterior variance of eq. 8, "
                         "σ² itself, without a square root")
        for j, sample in enumerate(case.samples, start=1):
            if np.abs(value[sample]).max() > tol:
                k = int(np.argmax(np.abs(value[sample])))
                share = abs(value[sample, k]) / prior[k]
                hint = _waypoint_hint(case, value, prior)
                if share < JITTER_SHARE and not hint:
                    raise Failed(
                        f"on {case.name}, at waypoint {j} (sample {sample}) the variance of DoF "
                        f"{k} is {fmt(value[sample, k], 3)}, {share:.2g} of its prior σ_k², "
                        f"where the exact variance is 0 (to {1e-7:g} σ_k²): small but not zero, "
                        "as a jitter added to K leaves it (K + εI) — eq. 8 inverts K itself, "
                        "whose centres are distinct, no jitter is needed")
                raise Failed(
                    f"on {case.name}, at waypoint {j} (sample {sample}) the variance of DoF {k} "
                    f"is {fmt(value[sample, k], 3)}, expected 0"
                    + (hint or
                       " — the posterior variance must vanish where the trajectory is certain "
                       "(the kernel centres c_j = j sit on the waypoints, and sample "
                       "waypoint_samples[j − 1] maps to m = j)"))
        wrong = ~np.isclose(value, expected, rtol=1e-5, atol=tol)
        if wrong.any():
            i, k = np.argwhere(wrong)[0]
            raise Failed(f"on {case.name}, at sample {i} DoF {k} the variance is "
                         f"{fmt(value[i, k])}, expected {fmt(expected[i, k])}"
                         + named_slip(got, cases, VARIANCE_SLIPS, rtol=1e-5, atol=tol))
    return ("the GP variance is zero at every waypoint, rises between them and matches "
            "vmwbc.method.variance.waypoint_variance on 2 trajectories and 3 values of α_l")


def grade_variance(answer: Any) -> Feedback:
    """Exercise 1b: ``answer(path, waypoint_samples, alpha_l)`` is the (N_r, D) variance of
    eqs. 8–13."""
    return grade(VARIANCE, answer, "a function variance(path, waypoint_samples, alpha_l)",
                 _check_variance, library=(waypoint_variance,))
