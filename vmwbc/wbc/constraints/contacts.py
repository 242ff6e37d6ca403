r"""The soles' contact with the ground: rigid (equalities), unilateral and within friction.

A sole's wrench :math:`w = [f; m]` is expressed in the sole frame at its origin (z is the normal).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.constraints.rows import ConstraintRows


def rigid_contacts(state: DynamicsState, soles: tuple[str, ...], damping: float) -> ConstraintRows:
    r"""Each sole in contact does not move: :math:`J_c\ddot q + \dot J_c\dot q = -K_c J_c \dot q`.

    The right-hand side is 0 for a sole at rest; :math:`K_c` (1/s) damps the small velocity that
    integration leaves, so that errors do not accumulate into slip.
    """
    jacobian = np.vstack([state.frames[s].jacobian_local for s in soles])
    drift = np.concatenate([state.frames[s].drift_local for s in soles])
    return ConstraintRows("rigid_contacts", {"qdd": jacobian},
                          -drift - damping * (jacobian @ state.v), equality=True)


def friction_cones(n_soles: int, friction: float, min_normal_force: float = 0.0) -> ConstraintRows:
    r"""Unilateral contact and a linearised friction cone (a pyramid), per sole.

    .. math::  f_z \ge f_{min},\qquad |f_x| \le \mu f_z,\qquad |f_y| \le \mu f_z

    The pyramid's four faces touch the cone :math:`\lVert f_{xy} \rVert \le \mu f_z` along the x
    and y axes, so it lets through slightly more than the cone, diagonally.
    """
    mu = friction
    rows = np.array([
        [0.0, 0.0, -1.0, 0, 0, 0],  # -f_z <= -f_min
        [1.0, 0.0, -mu, 0, 0, 0],  # f_x <= mu f_z
        [-1.0, 0.0, -mu, 0, 0, 0],
        [0.0, 1.0, -mu, 0, 0, 0],  # f_y <= mu f_z
        [0.0, -1.0, -mu, 0, 0, 0],
    ])
    bound = np.array([-min_normal_force, 0.0, 0.0, 0.0, 0.0])
    return ConstraintRows("friction", {"wrench": np.kron(np.eye(n_soles), rows)},
                          np.tile(bound, n_soles), equality=False)


@dataclass(frozen=True)
class RigidContacts:
    """:func:`rigid_contacts`: the soles in contact stay still, damped by ``damping`` (1/s)."""

    soles: tuple[str, ...]
    damping: float
    name: str = "rigid_contacts"

    def rows(self, state: DynamicsState) -> ConstraintRows:
        """The rows at ``state`` (the soles' Jacobians and drifts are the state's)."""
        return rigid_contacts(state, self.soles, self.damping)


@dataclass(frozen=True)
class FrictionCones:
    """:func:`friction_cones` for ``n_soles`` soles; the rows are the same at every state."""

    n_soles: int
    friction: float
    min_normal_force: float = 0.0
    name: str = "friction"
    _rows: ConstraintRows = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_rows", friction_cones(self.n_soles, self.friction,
                                                          self.min_normal_force))

    def rows(self, state: DynamicsState) -> ConstraintRows:
        """The rows (they do not depend on ``state``)."""
        return self._rows
