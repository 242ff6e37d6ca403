r"""The constraints of the whole-body QP (eq. 4): each gives its rows over the blocks of 𝕏.

Equalities :math:`A\mathbb{X} = b`: the equations of motion and the rigid contact of each sole.
Inequalities :math:`G\mathbb{X} \preceq h`: unilateral contact, a linearised friction cone, the
CoP inside each sole (optional), torque limits, and joint position limits as acceleration bounds.
A sole's wrench :math:`w = [f; m]` is expressed in the sole frame at its origin (z is the normal).
"""

from __future__ import annotations

from functools import cache
from typing import NamedTuple

import numpy as np

from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.layout import joint_selection


class ConstraintRows(NamedTuple):
    r"""Rows :math:`\sum_b C_b \mathbb{X}_b = d` (``equality``) or :math:`\preceq d`, blocks b."""

    name: str
    blocks: dict[str, np.ndarray]
    bound: np.ndarray
    equality: bool


def equations_of_motion(
    state: DynamicsState, soles: tuple[str, ...], n_joints: int
) -> ConstraintRows:
    r"""The equations of motion :math:`M\ddot q + h = S^T\tau + J_c^T w_e`.

    As rows: :math:`M\ddot q - J_c^T w_e - S^T\tau = -h`.
    :math:`J_c` stacks the soles' Jacobians in their own frames, matching their local wrenches;
    :math:`S = [0_{n_a \times 6}\; I]` selects the actuated joints.
    """
    contact_jacobian = np.vstack([state.frames[s].jacobian_local for s in soles])
    selection = joint_selection(state.v.size, n_joints)
    return ConstraintRows(
        "dynamics",
        {"qdd": state.mass_matrix, "wrench": -contact_jacobian.T, "tau": -selection.T},
        -state.nonlinear_effects,
        equality=True,
    )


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


def sole_cop_limits(sole_corners: list[np.ndarray]) -> ConstraintRows:
    r"""The CoP of each sole stays inside the sole's rectangle :math:`[x_-, x_+] \times [y_-, y_+]`.

    In the sole frame the CoP is :math:`(-m_y/f_z,\ m_x/f_z)`; with :math:`f_z > 0` the limits are
    linear: :math:`x_- f_z \le -m_y \le x_+ f_z` and :math:`y_- f_z \le m_x \le y_+ f_z`.
    """
    blocks = []
    for corners in sole_corners:
        (x_lo, y_lo), (x_hi, y_hi) = corners[:, :2].min(axis=0), corners[:, :2].max(axis=0)
        blocks.append(np.array([
            [0, 0, -x_hi, 0, -1.0, 0],  # -m_y <= x_+ f_z
            [0, 0, x_lo, 0, 1.0, 0],  # x_- f_z <= -m_y
            [0, 0, -y_hi, 1.0, 0, 0],  # m_x <= y_+ f_z
            [0, 0, y_lo, -1.0, 0, 0],  # y_- f_z <= m_x
        ]))
    n = 4 * len(blocks)
    wrench = np.zeros((n, 6 * len(blocks)))
    for i, block in enumerate(blocks):
        wrench[4 * i: 4 * i + 4, 6 * i: 6 * i + 6] = block
    return ConstraintRows("sole_cop", {"wrench": wrench}, np.zeros(n), equality=False)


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
