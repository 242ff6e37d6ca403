"""Input errors: one exception type and the small checks that raise it.

Every check names the argument, the value it received and what was expected, in one line,
so that a student who passes a bad value reads what to fix instead of a traceback from deep
inside numpy.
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
