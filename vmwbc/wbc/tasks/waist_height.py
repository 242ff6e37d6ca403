"""The standing task of §III-A: the waist stays at a constant height, with a static weight."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmwbc.frames import WAIST
from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.tasks.term import StaticPDTask, TaskTerm


@dataclass(kw_only=True)
class WaistHeightTask(StaticPDTask):
    """The centre of the waist stays at a constant height (§III-A), with a static weight.

    One row: the z component of the waist frame's position, PD towards ``height``.
    """

    height: float
    frame: str = WAIST
    name: str = "waist_height"

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """ξ* = Kp (z_ref − z) − Kd ż on the z row of the waist's Jacobian."""
        frame = state.frames[self.frame]
        error = self.height - frame.placement.translation[2]
        xi_star = self.kp * error - self.kd * frame.velocity_world[2]
        target = np.array([xi_star - frame.drift_world[2]])
        return TaskTerm("qdd", frame.jacobian_world[2:3], target, np.array([self.weight]))
