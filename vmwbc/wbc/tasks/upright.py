"""An upright stance: an axis of a body's frame (the chest, the waist) stays vertical."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vmwbc.errors import VmwbcInputError, as_finite_array
from vmwbc.frames import CHEST
from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.tasks.term import StaticPDTask, TaskTerm


@dataclass(kw_only=True)
class UprightTask(StaticPDTask):
    r"""A body stays upright (the chest, the waist): an axis of its frame stays vertical.

    Beyond the tasks of §III-A (waist height and the two hands): a stance that keeps the torso
    from bending over the hands, so that a conflict between the hands lands on the torso's yaw
    and the arms. Only the chest's tilt is held; its turn about the vertical stays free.

    With :math:`\mathbf{a}(q) = R(q)\,\mathbf{a}_c` the frame's axis :math:`\mathbf{a}_c`
    (its own axes; the one that is vertical when the robot stands) in the world and
    :math:`\mathbf{e}_z` the vertical, the tilt error is the rotation vector that would bring one
    onto the other, :math:`\epsilon = \mathbf{a} \times \mathbf{e}_z` (of norm the sine of the
    tilt; its z component is zero). Its two horizontal components are asked of the frame's angular
    acceleration, in world axes:

    .. math::  \dot\omega_{xy}^* = K_p\,\epsilon_{xy} - K_d\,\omega_{xy},\qquad
               J_{\omega,xy}\,\ddot q = \dot\omega_{xy}^* - (\dot J_\omega \dot q)_{xy}

    with a static weight. Holding the chest alone lets the hips tilt the pelvis forward while the
    torso pitches back; holding the waist (the pelvis) as well leaves the torso's yaw, the arms
    and the legs' height to the hands.
    """

    axis: np.ndarray
    frame: str = CHEST
    name: str = "upright_chest"

    def __post_init__(self) -> None:
        super().__post_init__()
        self.axis = as_finite_array("axis", self.axis, ndim=1)
        if self.axis.shape != (3,) or not np.linalg.norm(self.axis) > 0.0:
            raise VmwbcInputError(f"axis: got {self.axis.tolist()}, expected a non-zero (x, y, z)")
        self.axis = self.axis / np.linalg.norm(self.axis)

    def tilt(self, state: DynamicsState) -> float:
        """The angle between the frame's axis and the vertical, rad."""
        vertical = float((state.frames[self.frame].placement.rotation @ self.axis)[2])
        return math.acos(max(-1.0, min(1.0, vertical)))

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """A PD on the tilt, on the horizontal rows of the frame's angular Jacobian."""
        frame = state.frames[self.frame]
        axis = frame.placement.rotation @ self.axis
        error = np.array([axis[1], -axis[0]])  # (a × e_z)_xy
        xi_star = self.kp * error - self.kd * frame.velocity_world[3:5]
        return TaskTerm("qdd", frame.jacobian_world[3:5], xi_star - frame.drift_world[3:5],
                        np.full(2, self.weight))
