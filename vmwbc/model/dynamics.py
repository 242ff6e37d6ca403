"""The rigid-body quantities of one state (q, v) that tasks and constraints are built from."""

from __future__ import annotations

from collections.abc import Iterable
from functools import cache
from typing import NamedTuple

import numpy as np
import pinocchio as pin

LOCAL = pin.ReferenceFrame.LOCAL
WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class FrameKinematics(NamedTuple):
    """One frame at the current state.

    The Jacobian and the drift are of the frame's spatial velocity ``[linear; angular]``: the
    linear part in world axes at the frame origin for ``world_aligned`` (the hand and waist
    tasks), everything in the frame's own axes for ``local`` (the soles in contact).

    Attributes:
        placement: the frame's pose in the world.
        velocity_world: [v; ω] of the frame origin, in world axes.
        jacobian_world, drift_world: J and J̇q̇ (the classical acceleration at q̈ = 0), world axes.
        jacobian_local, drift_local: J and J̇q̇ (spatial acceleration at q̈ = 0), frame axes.
    """

    placement: pin.SE3
    velocity_world: np.ndarray
    jacobian_world: np.ndarray
    drift_world: np.ndarray
    jacobian_local: np.ndarray
    drift_local: np.ndarray


class DynamicsState(NamedTuple):
    r"""The equations of motion :math:`M(q)\ddot q + h(q, \dot q) = S^T\tau + J_c^T w_e` at (q, v).

    Attributes:
        q, v: the configuration (free-flyer pose then joints) and velocity, Pinocchio convention.
        mass_matrix: M(q), (nv, nv), symmetric.
        nonlinear_effects: h(q, v), Coriolis, centrifugal and gravity terms, (nv,).
        frames: the kinematics of each named frame.
        com: the centre of mass in the world.
        com_velocity: its velocity, world axes.
    """

    q: np.ndarray
    v: np.ndarray
    mass_matrix: np.ndarray
    nonlinear_effects: np.ndarray
    frames: dict[str, FrameKinematics]
    com: np.ndarray
    com_velocity: np.ndarray


@cache
def _upper_triangle(n: int) -> np.ndarray:
    """The (n, n) mask of the upper triangle, diagonal included (built once per size)."""
    mask = np.triu(np.ones((n, n), dtype=bool))
    mask.flags.writeable = False
    return mask


def compute_dynamics(
    model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray, frame_ids: dict[str, int],
    frames: Iterable[str],
) -> DynamicsState:
    """Run Pinocchio once at (q, v) and gather M, h, the CoM and each frame in ``frames``.

    ``computeAllTerms`` runs the kinematics at (q, v, q̈ = 0) on its way to M and h, so the
    accelerations it leaves are the drifts J̇q̇ that the tasks and contacts need.
    """
    pin.computeAllTerms(model, data, q, v)
    # Pinocchio fills the upper triangle of M only: mirror it.
    mass_matrix = np.where(_upper_triangle(model.nv), data.M, data.M.T)
    kinematics = {}
    for name in frames:
        fid = frame_ids[name]
        pin.updateFramePlacement(model, data, fid)  # only the frames asked for
        velocity = pin.getFrameVelocity(model, data, fid, WORLD_ALIGNED)
        kinematics[name] = FrameKinematics(
            placement=data.oMf[fid].copy(),
            velocity_world=velocity.vector.copy(),
            jacobian_world=pin.getFrameJacobian(model, data, fid, WORLD_ALIGNED),
            drift_world=pin.getFrameClassicalAcceleration(model, data, fid, WORLD_ALIGNED).vector,
            jacobian_local=pin.getFrameJacobian(model, data, fid, LOCAL),
            drift_local=pin.getFrameAcceleration(model, data, fid, LOCAL).vector,
        )
    return DynamicsState(
        q=q.copy(), v=v.copy(), mass_matrix=mass_matrix,
        nonlinear_effects=data.nle.copy(), frames=kinematics, com=data.com[0].copy(),
        com_velocity=data.Jcom @ v,
    )
