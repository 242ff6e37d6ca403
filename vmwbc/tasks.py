r"""The tasks of the whole-body QP: each gives its least-squares term of eq. 2 at the current state.

A task :math:`i` asks some linear function of the decision variable
:math:`\mathbb{X} = [\ddot q, w_e, \tau]` to equal a reference. Its term of the cost of eq. 4 is

.. math::  T_i = (A_i \mathbb{X} - b_i)^T W_i (A_i \mathbb{X} - b_i)

For a motion task (eq. 2), :math:`A_i \mathbb{X} = J_i \ddot q` and
:math:`b_i = \xi_i^* - \dot J_i \dot q`, with the reference acceleration of eq. 3

.. math::  \xi_i^* = \xi_{des_i} + K_p \epsilon_i + K_d \dot\epsilon_i

(feedforward acceleration of the trajectory plus a PD on the error). :math:`W_i` is diagonal: per
DoF weights from the trajectory's variance (eqs. 5–6), or static ones. The weights enter once
(:math:`W_i`, not :math:`W_i^2`). A task that is deactivated has :math:`W_i = 0` from then on.
Every task returns its term; the controller only assembles them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

import numpy as np

from vmwbc.dynamics import DynamicsState
from vmwbc.errors import (
    VmwbcInputError,
    as_finite_array,
    check_non_negative,
    check_open_unit_interval,
    check_positive,
)
from vmwbc.layout import joint_selection
from vmwbc.trajectory import TrajectorySample, WaypointTrajectory
from vmwbc.weights import checked_variance_to_weights

GRAVITY = 9.81


class TaskTerm(NamedTuple):
    r"""One weighted least-squares term :math:`(A\,x - b)^T \mathrm{diag}(w) (A\,x - b)`.

    ``x`` is the block ``block`` of 𝕏 ('qdd', 'wrench' or 'tau'): a task touches one block only.
    """

    block: str
    matrix: np.ndarray
    target: np.ndarray
    weights: np.ndarray


class Task(Protocol):
    """What the controller needs of a task: a name, and its term at a state and time.

    The term's number of rows must stay the same for the whole run: the QP is built once.
    """

    name: str

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """The task's term at ``state``, time ``t``."""


def _check_gains(kp: float, kd: float) -> tuple[float, float]:
    """Proportional and derivative gains, finite and not negative."""
    return float(check_non_negative("kp", kp)), float(check_non_negative("kd", kd))


def instant_key(t: float) -> int:
    """An instant as whole nanoseconds: the same key for the same control instant, however its
    float was accumulated."""
    return round(float(t) * 1e9)


class VarianceWeights:
    """Per-DoF task weights from a trajectory's variance (eqs. 5–6), or static ones.

    ``variable=False`` gives the *static* weights of the paper's comparison: the same mapping with
    the variance forced to zero, so :math:`W = I/\\beta` (DESIGN.md §3).
    """

    def __init__(
        self,
        trajectory: WaypointTrajectory,
        beta: float = 1.0,
        max_scaled_variance: float = 0.99,
        normalizer: float | None = None,
        variable: bool = True,
    ) -> None:
        self.trajectory = trajectory
        self.beta = check_positive("beta", beta)
        self.max_scaled_variance = check_open_unit_interval("max_scaled_variance",
                                                            max_scaled_variance)
        normalizer = trajectory.max_variance if normalizer is None else normalizer
        self.normalizer = check_non_negative("normalizer", normalizer)
        self.variable = variable
        self._plan: tuple[tuple[float, ...], dict[int, np.ndarray]] = ((), {})

    def _parameters(self) -> tuple[float, ...]:
        # A notebook may change them between two calls: a plan holds for the ones it was made with.
        return (self.beta, self.max_scaled_variance, self.normalizer, self.variable)

    def plan(self, instants: np.ndarray) -> None:
        """Compute the weights at every one of ``instants`` at once (a run's control instants).

        The trajectory is known before the run, so its weights are too: one vectorised call
        here replaces one small computation per control step.
        """
        instants = np.asarray(instants, dtype=float)
        self._plan = (self._parameters(), dict(zip(map(instant_key, instants), self(instants),
                                                  strict=True)))

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """The diagonal of W at time ``t`` (a scalar, or an array of instants for a profile)."""
        if not self.variable:
            return np.full((*np.shape(t), self.trajectory.waypoints.shape[1]), 1.0 / self.beta)
        if np.ndim(t) != 0:
            return self._weights(t)
        parameters, planned = self._plan
        weights = planned.get(instant_key(t)) if parameters == self._parameters() else None
        return self._weights(t) if weights is None else weights.copy()

    def _weights(self, t: float | np.ndarray) -> np.ndarray:
        return checked_variance_to_weights(self.trajectory.variance(t), self.beta,
                                           self.max_scaled_variance, self.normalizer)


@dataclass
class HandPositionTask:
    r"""A hand task frame follows a waypoint trajectory (§II-B, translation only).

    .. math::  J_i = J_{p}(q) \in \mathbb{R}^{3 \times n_v},\quad
               \epsilon_i = r_{des}(t) - p(q),\quad \dot\epsilon_i = \dot r_{des}(t) - J_p \dot q

    all in world axes. Weights per DoF from :class:`VarianceWeights`.
    """

    name: str
    frame: str
    trajectory: WaypointTrajectory
    weighting: VarianceWeights
    kp: float = 40.0
    kd: float = 12.6
    active: bool = True
    _plan: dict[int, TrajectorySample] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        self.kp, self.kd = _check_gains(self.kp, self.kd)

    def deactivate(self) -> None:
        """Stop the task: its weight is 0 from now on (scenario III-B, the object is picked)."""
        self.active = False

    def weights(self, t: float) -> np.ndarray:
        """The diagonal of :math:`W_i` at time ``t``: zero once deactivated."""
        return self.weighting(t) if self.active else np.zeros(3)

    def position(self, state: DynamicsState) -> np.ndarray:
        """The task frame's position in the world."""
        return state.frames[self.frame].placement.translation

    def plan(self, instants: np.ndarray) -> None:
        """Sample the reference and the weights at every one of ``instants`` (a run's control
        instants) at once; :meth:`reference` and :meth:`weights` then look them up."""
        instants = np.asarray(instants, dtype=float)
        samples = self.trajectory.sample(instants)
        self._plan = {instant_key(t): TrajectorySample(position, velocity, acceleration)
                      for t, position, velocity, acceleration in zip(
                          instants, samples.position, samples.velocity, samples.acceleration,
                          strict=True)}
        self.weighting.plan(instants)

    def reference(self, t: float) -> TrajectorySample:
        """The desired position, velocity and acceleration at ``t``."""
        planned = self._plan.get(instant_key(t))
        return self.trajectory.sample(t) if planned is None else planned

    def error(self, state: DynamicsState, t: float) -> np.ndarray:
        """The position error ε_i = r_des(t) − p(q)."""
        return self.reference(t).position - self.position(state)

    def distance_to_goal(self, state: DynamicsState) -> float:
        """The distance from the task frame to the last waypoint."""
        return math.hypot(*(self.trajectory.goal - self.position(state)))

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """Eq. 2 with ξ* of eq. 3."""
        frame = state.frames[self.frame]
        desired = self.reference(t)
        error = desired.position - frame.placement.translation
        error_rate = desired.velocity - frame.velocity_world[:3]
        xi_star = desired.acceleration + self.kp * error + self.kd * error_rate  # eq. 3
        return TaskTerm("qdd", frame.jacobian_world[:3], xi_star - frame.drift_world[:3],
                        self.weights(t))


@dataclass
class WaistHeightTask:
    """The centre of the waist stays at a constant height (§III-A), with a static weight.

    One row: the z component of the waist frame's position, PD towards ``height``.
    """

    height: float
    frame: str = "waist"
    kp: float = 40.0
    kd: float = 12.6
    weight: float = 1.0
    name: str = "waist_height"

    def __post_init__(self) -> None:
        self.kp, self.kd = _check_gains(self.kp, self.kd)
        self.weight = float(check_non_negative("weight", self.weight))

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """ξ* = Kp (z_ref − z) − Kd ż on the z row of the waist's Jacobian."""
        frame = state.frames[self.frame]
        error = self.height - frame.placement.translation[2]
        xi_star = self.kp * error - self.kd * frame.velocity_world[2]
        target = np.array([xi_star - frame.drift_world[2]])
        return TaskTerm("qdd", frame.jacobian_world[2:3], target, np.array([self.weight]))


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
    soles: tuple[str, ...] = ("left_sole", "right_sole")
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
        self.kp, self.kd = _check_gains(self.kp, self.kd)
        self.weight = float(check_non_negative("weight", self.weight))

    def term(self, state: DynamicsState, t: float) -> TaskTerm:
        """PD on the joint positions, one row per joint on the joint part of q̈."""
        n_joints = self.reference.size
        q_joints, v_joints = state.q[-n_joints:], state.v[-n_joints:]
        target = self.kp * (self.reference - q_joints) - self.kd * v_joints
        return TaskTerm("qdd", joint_selection(state.v.size, n_joints), target,
                        np.full(n_joints, self.weight))


@dataclass
class Regularization:
    r"""The regularisation task :math:`T_0` of eq. 4: small penalties on q̈, w_e and τ.

    .. math::  w_0 T_0 = \epsilon_{\ddot q}\lVert\ddot q\rVert^2 + \epsilon_w\lVert w_e\rVert^2
               + \epsilon_\tau\lVert\tau\rVert^2

    The other tasks constrain only some directions of 𝕏 (a hand task has 3 rows for 82
    unknowns), so their cost alone is flat along many directions and the QP has infinitely many
    minimisers. With every ε > 0 the cost's Hessian is positive definite: the problem is strictly
    convex and its minimiser unique. Each ε is orders of magnitude below the task weights
    (w_0 ≪ w_i), so it picks among the task-optimal solutions without changing them visibly.
    """

    qdd: float = 1e-7
    wrench: float = 1e-9
    tau: float = 1e-8
    name: str = "regularization"

    def terms(self, sizes: dict[str, int]) -> list[TaskTerm]:
        """One identity term per block of 𝕏."""
        weights = {"qdd": self.qdd, "wrench": self.wrench, "tau": self.tau}
        return [TaskTerm(block, np.eye(n), np.zeros(n), np.full(n, weights[block]))
                for block, n in sizes.items()]
