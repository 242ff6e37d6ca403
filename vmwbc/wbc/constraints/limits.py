r"""The actuators' and the joints' limits: torque bounds, and position limits as acceleration
bounds."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

import numpy as np

from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.constraints.rows import ConstraintRows
from vmwbc.wbc.layout import joint_selection


def torque_limits(effort_limit: np.ndarray) -> ConstraintRows:
    """The actuators' limits: −τ_max ≤ τ ≤ τ_max (the URDF's effort limits)."""
    n = effort_limit.size
    return ConstraintRows("torque_limits", {"tau": np.vstack([np.eye(n), -np.eye(n)])},
                          np.concatenate([effort_limit, effort_limit]), equality=False)


def joint_limits(
    state: DynamicsState, lower: np.ndarray, upper: np.ndarray, horizon: float
) -> ConstraintRows:
    r"""Joint position limits as bounds on the joint accelerations.

    A joint at :math:`q` moving at :math:`\dot q` under a constant :math:`\ddot q` for a horizon
    :math:`T` ends at :math:`q + \dot q T + \ddot q T^2/2`; keeping that inside the limits gives

    .. math::  \frac{2(q_- - q - \dot q T)}{T^2} \le \ddot q \le \frac{2(q_+ - q - \dot q T)}{T^2}

    The interval is never empty (its width is :math:`2(q_+ - q_-)/T^2`), so the QP stays
    feasible even if a joint overshoots its limit; it then pulls the joint back.
    """
    n = lower.size
    q, v = state.q[-n:], state.v[-n:]
    upper_bound = 2.0 * (upper - q - v * horizon) / horizon**2
    lower_bound = 2.0 * (lower - q - v * horizon) / horizon**2
    return ConstraintRows("joint_limits", {"qdd": _upper_and_lower(state.v.size, n)},
                          np.concatenate([upper_bound, -lower_bound]), equality=False)


@cache
def _upper_and_lower(nv: int, n_joints: int) -> np.ndarray:
    """[S; −S]: the rows of the joint-limit bounds, built once per size and read-only."""
    selection = joint_selection(nv, n_joints)
    rows = np.vstack([selection, -selection])
    rows.flags.writeable = False
    return rows


@dataclass(frozen=True)
class TorqueLimits:
    """:func:`torque_limits`; the rows are the same at every state."""

    effort_limit: np.ndarray
    name: str = "torque_limits"
    _rows: ConstraintRows = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_rows", torque_limits(self.effort_limit))

    def rows(self, state: DynamicsState) -> ConstraintRows:
        """The rows (they do not depend on ``state``)."""
        return self._rows


@dataclass(frozen=True)
class JointLimits:
    """:func:`joint_limits` between ``lower`` and ``upper`` within ``horizon`` s."""

    lower: np.ndarray
    upper: np.ndarray
    horizon: float
    name: str = "joint_limits"

    def rows(self, state: DynamicsState) -> ConstraintRows:
        """The rows at ``state`` (its joint positions and velocities)."""
        return joint_limits(state, self.lower, self.upper, self.horizon)
