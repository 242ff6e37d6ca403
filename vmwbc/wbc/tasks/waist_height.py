"""The standing task of §III-A: the waist stays at a constant height, with a static weight."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmwbc.errors import check_non_negative
from vmwbc.frames import WAIST
from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.tasks.term import TaskTerm, check_gains


@dataclass
class WaistHeightTask:
    """The centre of the waist stays at a constant height (§III-A), with a static weight.

    One row: the z component of the waist frame's position, PD towards ``height``.
    """

    height: float
    frame: str = WAIST
    kp: float = 40.0
    kd: float = 12.6
    weight: float = 1.0
    name: str = "waist_height"

    def __post_init__(self) -> None:
        self.kp, self.kd = check_gains(self.kp, self.kd)
        self.weight = float(check_non_negative("weight", self.weight))

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """ξ* = Kp (z_ref − z) − Kd ż on the z row of the waist's Jacobian."""
        frame = state.frames[self.frame]
        error = self.height - frame.placement.translation[2]
        xi_star = self.kp * error - self.kd * frame.velocity_world[2]
        target = np.array([xi_star - frame.drift_world[2]])
        return TaskTerm("qdd", frame.jacobian_world[2:3], target, np.array([self.weight]))
