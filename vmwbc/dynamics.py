"""The rigid-body quantities of one state (q, v) that tasks and constraints are built from."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

LOCAL = pin.ReferenceFrame.LOCAL
WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class FrameKinematics:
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


@dataclass(frozen=True)
class DynamicsState:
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


def compute_dynamics(
    model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray, frame_ids: dict[str, int],
    frames: Iterable[str],
) -> DynamicsState:
    """Run Pinocchio once at (q, v) and gather M, h, the CoM and each frame in ``frames``."""
    pin.computeAllTerms(model, data, q, v)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))  # accelerations at q̈ = 0
    pin.updateFramePlacements(model, data)
    mass_matrix = np.triu(data.M) + np.triu(data.M, 1).T  # Pinocchio fills the upper triangle
    kinematics = {}
    for name in frames:
        fid = frame_ids[name]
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
