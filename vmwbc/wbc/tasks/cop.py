"""ZMP/CoP balancing (§III-C): the CoP of the contact wrenches stays at its reference."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmwbc.errors import VmwbcInputError, as_finite_array, check_non_negative, check_positive
from vmwbc.frames import GRAVITY, SOLES
from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.tasks.term import TaskTerm


def sole_wrench_to_world(state: DynamicsState, soles: tuple[str, ...]) -> np.ndarray:
    r"""The (6, 6·n_soles) map from the soles' local wrenches to the net wrench about the origin.

    A sole at :math:`p` with rotation :math:`R` that exerts :math:`(f, m)` (its own axes, at its
    origin) adds :math:`F = R f` and :math:`\tau_O = p \times R f + R m` to the net wrench
    :math:`[F; \tau_O]`, expressed in the world at its origin: the sole's block is the dual action
    matrix of its placement, :math:`\begin{bmatrix} R & 0 \\ \hat p R & R \end{bmatrix}`.
    """
    return np.hstack([state.frames[sole].placement.dualAction for sole in soles])


@dataclass
class CoPTask:
    r"""ZMP/CoP balancing (§III-C): the CoP of the contact wrenches stays at a reference (x, y).

    The CoP of the net contact wrench :math:`[F; \tau_O]` on the ground plane z = 0 is
    :math:`p_x = -\tau_{O,y}/F_z`, :math:`p_y = \tau_{O,x}/F_z`, so the error
    :math:`F_z (p - p_{ref})` is *linear* in :math:`w_e`:

    .. math::  F_z\,(p - p_{ref}) = \begin{bmatrix} -\tau_{O,y} - x_{ref} F_z \\
               \tau_{O,x} - y_{ref} F_z \end{bmatrix}

    It is divided by the robot's weight :math:`mg` (≈ :math:`F_z`, so the error is in metres) and
    multiplied by :math:`\omega^2 = g / z_{CoM}`: in the linear inverted pendulum a CoP offset
    :math:`\delta p` accelerates the CoM by :math:`\omega^2 \delta p`, so the term has the units
    of the hand tasks (m/s²) and the weights compare like for like.

    A CoP held at a fixed point cannot balance by itself: in the linear inverted pendulum the
    CoM runs away from the CoP, :math:`\ddot c = \omega^2 (c - p)`. So, as in ZMP-based balance
    control, :math:`p_{ref}` moves with the divergent component of motion (the capture point)
    :math:`\xi = c + \dot c/\omega`, whose dynamics are :math:`\dot\xi = \omega(\xi - p)`:

    .. math::  p_{ref} = p_0 + (1 + k_\xi/\omega)(\xi - p_0)
               \quad\Rightarrow\quad \dot\xi = -k_\xi(\xi - p_0)

    which brings the capture point, and with it the CoM and the CoP, back to the target
    :math:`p_0` (the paper's (0, 0): the initial CoP). At rest over :math:`p_0`,
    :math:`p_{ref} = p_0`.
    """

    reference: np.ndarray
    total_mass: float
    com_height: float
    soles: tuple[str, ...] = SOLES
    capture_point_gain: float = 2.0
    weight: float = 1.0
    name: str = "cop"

    def __post_init__(self) -> None:
        self.reference = as_finite_array("reference", self.reference, ndim=1)
        if self.reference.shape != (2,):
            raise VmwbcInputError(f"reference: got {self.reference.tolist()}, expected (x, y)")
        self.weight = float(check_non_negative("weight", self.weight))
        self.omega = np.sqrt(GRAVITY / check_positive("com_height", self.com_height))
        self.capture_point_gain = float(check_non_negative("capture_point_gain",
                                                           self.capture_point_gain))

    def cop(self, net_wrench: np.ndarray) -> np.ndarray:
        """The CoP (x, y) on the ground of a net contact wrench [F; τ_O]."""
        force, moment = net_wrench[:3], net_wrench[3:]
        return np.array([-moment[1], moment[0]]) / force[2]

    def capture_point(self, state: DynamicsState) -> np.ndarray:
        """ξ = c + ċ/ω, horizontal, in the world."""
        return state.com[:2] + state.com_velocity[:2] / self.omega

    def cop_reference(self, state: DynamicsState) -> np.ndarray:
        """p_ref, the CoP that drives the capture point back to the target p_0."""
        gain = 1.0 + self.capture_point_gain / self.omega
        return self.reference + gain * (self.capture_point(state) - self.reference)

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """The CoP error as the CoM acceleration it causes, linear in w_e."""
        to_world = sole_wrench_to_world(state, self.soles)
        x_ref, y_ref = self.cop_reference(state)
        rows = np.array([-to_world[4] - x_ref * to_world[2], to_world[3] - y_ref * to_world[2]])
        scale = self.omega**2 / (self.total_mass * GRAVITY)
        return TaskTerm("wrench", scale * rows, np.zeros(2), np.full(2, self.weight))
