"""The posture task: the joints stay near a reference posture, with a small weight."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmwbc.errors import as_finite_array
from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.layout import joint_selection
from vmwbc.wbc.tasks.term import TaskTerm, check_static_pd


@dataclass
class PostureTask:
    r"""The joints stay near a reference posture.

    .. math::  \ddot q_j^* = K_p (q_{ref} - q_j) - K_d \dot q_j

    A small weight (1e-4 in the authors' code): it only decides what the other tasks leave free.
    """

    reference: np.ndarray
    kp: float = 10.0
    kd: float = 2.0 * np.sqrt(10.0)
    weight: float = 1e-4
    name: str = "posture"

    def __post_init__(self) -> None:
        self.reference = as_finite_array("reference", self.reference, ndim=1)
        self.kp, self.kd, self.weight = check_static_pd(self.kp, self.kd, self.weight)

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """PD on the joint positions, one row per joint on the joint part of q̈."""
        n_joints = self.reference.size
        q_joints, v_joints = state.q[-n_joints:], state.v[-n_joints:]
        target = self.kp * (self.reference - q_joints) - self.kd * v_joints
        return TaskTerm("qdd", joint_selection(state.v.size, n_joints), target,
                        np.full(n_joints, self.weight))
