"""Input errors: one exception type, the small checks that raise it and the bounds they enforce.

Every check names the argument, the value it received and what was expected, in one line,
so that a student who passes a bad value reads what to fix instead of a traceback from deep
inside numpy. The bounds are what the method and the machine can take, each with its reason.
"""

from __future__ import annotations

import numpy as np


class VmwbcInputError(ValueError):
    """A value given to vmwbc is not what the function expects (the message says which)."""


def _show(value: object) -> str:
    """A short, one-line rendering of a received value for an error message."""
    text = np.array2string(np.asarray(value), threshold=6, edgeitems=2, precision=4)
    text = " ".join(text.split())
    return text if len(text) <= 80 else text[:77] + "..."


def as_finite_array(name: str, value: object, ndim: int | None = None) -> np.ndarray:
    """``value`` as a float array, checked to be finite and, if given, of ``ndim`` dimensions."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise VmwbcInputError(f"{name}: got {_show(value)!s}, expected numbers") from None
    if ndim is not None and array.ndim != ndim:
        raise VmwbcInputError(
            f"{name}: got an array of shape {array.shape}, expected {ndim} dimension(s)"
        )
    if not np.isfinite(array).all():
        raise VmwbcInputError(
            f"{name}: got {_show(array)}, expected finite numbers (no NaN or inf)"
        )
    return array


def check_positive(name: str, value: float) -> float:
    """``value`` as a float, checked to be finite and strictly positive."""
    number = float(as_finite_array(name, value, ndim=0))
    if number <= 0.0:
        raise VmwbcInputError(f"{name}: got {number:g}, expected a number > 0")
    return number


#: The longest run, in simulated seconds (about 5 minutes of wall time here): a longer one is
#: a typo, and its per-instant plan would not fit in memory.
MAX_DURATION_S = 600.0


#: The most waypoints of one trajectory, N_λ, its initial position included. With l_k = N_λ/α_l
#: (eq. 13) the kernels widen as waypoints are added, and the variance between waypoints
#: collapses: its largest value over σ_k² is 0.88 with 3 waypoints, 0.60 with 4, 0.014 with 10,
#: 4e-4 with 15 and 3e-10 with 50 (α_l = 10); beyond about 15 the weights are static whatever the
#: variance. 50 leaves room for a designer's paths while the kernel matrix (N_λ × N_λ) and K_*
#: (path samples × N_λ: 24 MB for a 600 s path) stay small; 20 000 waypoints needed gigabytes.
MAX_WAYPOINTS = 50
WAYPOINTS_REASON = (f"at most {MAX_WAYPOINTS} in all: beyond about 15 the GP variance between "
                    "waypoints is ~0 (eqs. 8-13) and its kernel matrix grows as N_λ²")

#: The largest gains of eq. 3, kp (1/s²) and kd (1/s). The loop ε̈ + kd ε̇ + kp ε = 0 has the
#: natural frequency √kp and the damping kd / (2√kp); a loop faster than the 1 kHz physics steps
#: cannot be followed, so kp ≤ 1e7 (√kp ≈ 500 Hz) and kd ≤ 1e4 hold every meaningful gain (the
#: scenarios use 40 and 12.6). They also keep the QP's numbers finite: with errors of at most
#: ~35 m, ξ* = r̈ + kp ε + kd ε̇ stays below ~1e9 and its square, weighted by 1/β ≤ 1/MIN_BETA,
#: below ~1e24, where float64 ends at 1.8e308 (kp = 1e300 overflowed and failed every QP).
MAX_KP = 1e7
MAX_KD = 1e4
GAIN_REASON = ("a loop faster than the 1 kHz physics cannot be followed, and larger gains "
               "overflow the QP's squared terms")
#: The smallest β of eq. 6 and the largest weight of a balance task: weights up to 1e6, a task a
#: million times more important than another, already leaves the other to rounding in the QP's
#: sums; beyond, the weighted squares head for float64's overflow (with the gains above, 1e24).
MIN_BETA = 1e-6
MAX_WEIGHT = 1e6
WEIGHT_REASON = ("weights beyond 1e6 leave the other tasks to rounding and overflow the QP's "
                 "squared terms")


#: The most variants a study may have. Each variant is two runs (static and variable weights) of
#: about 3 s of CPU each on these machines: 10 000 variants are about 8 hours on 2 cores, enough
#: for a 100 × 100 map; more is a typo in a range (a step too small), whose list of variants
#: alone would fill the memory before the first run.
MAX_VARIANTS = 10_000
VARIANTS_REASON = (f"at most {MAX_VARIANTS} variants (each is two runs, about 8 hours for "
                   f"{MAX_VARIANTS} on 2 cores): is a range's step too small?")

def check_duration(name: str, value: float) -> float:
    """``value`` as a float: a run's length, > 0 and at most :data:`MAX_DURATION_S`."""
    number = check_positive(name, value)
    if number > MAX_DURATION_S:
        raise VmwbcInputError(
            f"{name}: got {number:g} s, expected at most {MAX_DURATION_S:g} s of simulated time")
    return number


def check_non_negative(name: str, value: object) -> np.ndarray:
    """``value`` as a float array, checked to be finite and nowhere negative."""
    array = as_finite_array(name, value)
    if np.any(array < 0.0):
        raise VmwbcInputError(f"{name}: got {_show(array)}, expected values >= 0")
    return array


def check_open_unit_interval(name: str, value: float) -> float:
    """``value`` as a float, checked to lie strictly between 0 and 1."""
    number = float(as_finite_array(name, value, ndim=0))
    if not 0.0 < number < 1.0:
        raise VmwbcInputError(
            f"{name}: got {number:g}, expected a number in the open interval (0, 1)"
        )
    return number


def check_strictly_increasing(name: str, values: np.ndarray) -> None:
    """Raise unless the 1-D ``values`` strictly increase."""
    steps = np.diff(values)
    if np.any(steps <= 0):
        bad = int(np.argmax(steps <= 0))
        raise VmwbcInputError(
            f"{name}: got {_show(values)}, expected strictly increasing values "
            f"(entry {bad + 1} is not greater than entry {bad})"
        )
