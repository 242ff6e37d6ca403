"""Pushes, beyond the paper: an external force on the chest for a while during a run.

``vmwbc run … --push "t=3.0,force=40,axis=y,duration=0.1"`` pushes the chest with 40 N along +y
from t = 3.0 s for 0.1 s. A negative force pushes the other way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vmwbc.errors import VmwbcInputError
from vmwbc.frames import CHEST

AXES = {"x": 0, "y": 1, "z": 2}
KEYS = ("t", "force", "axis", "duration")


class PushError(VmwbcInputError):
    """A push that cannot be read."""


@dataclass(frozen=True)
class Push:
    """A force of ``force`` N along world ``axis`` on the chest, from ``t`` for ``duration`` s."""

    t: float
    force: float
    axis: str
    duration: float
    frame: str = CHEST

    def force_at(self, time: float) -> np.ndarray | None:
        """The push's force vector at ``time``, or None outside it."""
        if not self.t <= time < self.t + self.duration:
            return None
        vector = np.zeros(3)
        vector[AXES[self.axis]] = self.force
        return vector


def parse_push(text: str, name: str = "push") -> Push:
    """A :class:`Push` from ``"t=3.0,force=40,axis=y,duration=0.1"``; an error names the
    argument ``name``."""
    expected = 'expected "t=S,force=N,axis=x|y|z,duration=S"'
    fields: dict[str, str] = {}
    for item in text.split(","):
        key, sep, value = item.partition("=")
        if not sep or key.strip() not in KEYS or key.strip() in fields:
            raise PushError(f"{name}: got {text!r} (bad item {item!r}), {expected}")
        fields[key.strip()] = value.strip()
    if set(fields) != set(KEYS):
        missing = ", ".join(k for k in KEYS if k not in fields)
        raise PushError(f"{name}: got {text!r}, missing {missing}; {expected}")
    if fields["axis"] not in AXES:
        raise PushError(f"{name}: axis: got {fields['axis']!r}, expected x, y or z")
    numbers = {}
    for key in ("t", "force", "duration"):
        try:
            numbers[key] = float(fields[key])
        except ValueError:
            numbers[key] = math.nan
        if not math.isfinite(numbers[key]) or (key != "force" and numbers[key] < 0):
            what = "a finite number" if key == "force" else "a finite number ≥ 0"
            raise PushError(f"{name}: {key}: got {fields[key]!r}, expected {what}")
    return Push(numbers["t"], numbers["force"], fields["axis"], numbers["duration"])
