"""What every task gives the QP: a weighted least-squares term (eq. 2), and the gains check."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from vmwbc.errors import GAIN_REASON, MAX_KD, MAX_KP, VmwbcInputError, check_non_negative
from vmwbc.model.dynamics import DynamicsState


class TaskTerm(NamedTuple):
    r"""One weighted least-squares term :math:`(A\,x - b)^T \mathrm{diag}(w) (A\,x - b)`.

    ``x`` is the block ``block`` of 𝕏 ('qdd', 'wrench' or 'tau'): a task touches one block only.
    """

    block: str
    matrix: np.ndarray
    target: np.ndarray
    weights: np.ndarray


class Task(Protocol):
    """What the controller needs of a task: a name, and its term at a state and time.

    The term's number of rows must stay the same for the whole run: the QP is built once.
    """

    name: str

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """The task's term at ``state``, time ``t``."""


def check_gains(kp: float, kd: float) -> tuple[float, float]:
    """Proportional and derivative gains: finite, not negative, below
    :data:`~vmwbc.errors.MAX_KP` and :data:`~vmwbc.errors.MAX_KD`."""
    gains = float(check_non_negative("kp", kp)), float(check_non_negative("kd", kd))
    for name, gain, largest in zip(("kp", "kd"), gains, (MAX_KP, MAX_KD), strict=True):
        if gain >= largest:
            raise VmwbcInputError(
                f"{name}: got {gain:g}, expected a gain < {largest:g} ({GAIN_REASON})")
    return gains


def check_static_pd(kp: float, kd: float, weight: float) -> tuple[float, float, float]:
    """The gains and the static weight of a PD task (:func:`check_gains`, a weight ≥ 0)."""
    return (*check_gains(kp, kd), float(check_non_negative("weight", weight)))


@dataclass(kw_only=True)
class StaticPDTask:
    """A PD task on one operational frame with a static weight: the fields such tasks share.

    ``kp`` and ``kd`` are the gains of eq. 3, ``weight`` the task's static weight; a task states
    its ``frame`` and ``name`` and adds what it regulates.
    """

    frame: str
    kp: float = 40.0
    kd: float = 12.6
    weight: float = 1.0
    name: str

    def __post_init__(self) -> None:
        self.kp, self.kd, self.weight = check_static_pd(self.kp, self.kd, self.weight)
