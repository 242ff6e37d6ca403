"""The hand task: a frame follows a waypoint trajectory, weighted by its variance (eqs. 2–6)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from vmwbc.method.trajectory import TrajectorySample, WaypointTrajectory
from vmwbc.method.weights import VarianceWeights, instant_key
from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.tasks.term import TaskTerm, check_gains

#: A hand task's term computed elsewhere: ``(task, state, t) -> (A, b, w)``.
TermFunction = Callable[["HandPositionTask", DynamicsState, float], tuple[object, object, object]]


@dataclass
class HandPositionTask:
    r"""A hand task frame follows a waypoint trajectory (§II-B, translation only).

    .. math::  J_i = J_{p}(q) \in \mathbb{R}^{3 \times n_v},\quad
               \epsilon_i = r_{des}(t) - p(q),\quad \dot\epsilon_i = \dot r_{des}(t) - J_p \dot q

    all in world axes. Weights per DoF from :class:`VarianceWeights`.

    ``term_of``, if given, computes the term instead of :meth:`term`'s own code:
    ``term_of(task, state, t)`` returns ``(A, b, w)`` (a student's, in the course).
    """

    name: str
    frame: str
    trajectory: WaypointTrajectory
    weighting: VarianceWeights
    kp: float = 40.0
    kd: float = 12.6
    active: bool = True
    term_of: TermFunction | None = None
    _plan: dict[int, TrajectorySample] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        self.kp, self.kd = check_gains(self.kp, self.kd)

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
        if self.term_of is not None:
            matrix, target, weights = self.term_of(self, state, t)
            return TaskTerm("qdd", np.asarray(matrix, dtype=float),
                            np.asarray(target, dtype=float), np.asarray(weights, dtype=float))
        frame = state.frames[self.frame]
        desired = self.reference(t)
        error = desired.position - frame.placement.translation
        error_rate = desired.velocity - frame.velocity_world[:3]
        xi_star = desired.acceleration + self.kp * error + self.kd * error_rate  # eq. 3
        return TaskTerm("qdd", frame.jacobian_world[:3], xi_star - frame.drift_world[:3],
                        self.weights(t))
