"""Variance to task weights: the diagonal weight matrix of a task at each instant (eqs. 5–6).

A task whose trajectory may vary (high variance) gets a small weight, so the whole-body QP lets
it deviate when it conflicts with another task; at its waypoints (zero variance) it gets its full
weight 1/β.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np

from vmwbc.errors import (
    check_non_negative,
    check_open_unit_interval,
    check_positive,
)


def variance_to_weights(
    variance: np.ndarray,
    beta: float = 1.0,
    max_scaled_variance: float = 0.99,
    normalizer: float | None = None,
) -> np.ndarray:
    r"""Map a variance profile to the diagonal entries of the task weight matrix (eqs. 5–6).

    The variance is first scaled into [0, 1] by one scalar, the largest variance of the task
    over all its DoF and all times (eq. 5), then clamped at ``max_scaled_variance`` so that no
    weight becomes infinitesimal (§II-C uses 0.99):

    .. math::  \bar V_\Upsilon = \min\left(\frac{V_\Upsilon}{\max(V_\Upsilon)},\ 0.99\right)

    and each DoF's weight is (eq. 6)

    .. math::  W_i = \mathrm{diag}\left(\frac{1 - \bar\sigma^2_{\Upsilon_x}}{\beta},
               \frac{1 - \bar\sigma^2_{\Upsilon_y}}{\beta},
               \frac{1 - \bar\sigma^2_{\Upsilon_z}}{\beta}\right)

    so the weights lie in :math:`[(1 - 0.99)/\beta,\ 1/\beta]`. β *divides*: the sentence after
    eq. 6 says β < 1 makes a task less important, but the formula (and the balance scenario,
    where β = 10 makes balancing ten times more important than the hand) says the opposite. We
    implement the formula.

    Args:
        variance: the variance :math:`V_\Upsilon`, any shape (typically (N, 3) or (3,)).
        beta: the maximum weight factor β > 0.
        max_scaled_variance: the clamp on :math:`\bar V_\Upsilon`, in (0, 1).
        normalizer: the scalar that divides the variance; by default the maximum of
            ``variance``. Pass a shared one to normalise several tasks together, or the task's
            maximum when ``variance`` is only one instant of its profile.

    Returns:
        The diagonal weights, same shape as ``variance``. Zero variance everywhere gives 1/β.
    """
    variance = check_non_negative("variance", variance)
    beta = check_positive("beta", beta)
    clamp = check_open_unit_interval("max_scaled_variance", max_scaled_variance)
    if normalizer is None:
        normalizer = float(variance.max(initial=0.0))
    elif normalizer != 0.0:
        normalizer = check_positive("normalizer", normalizer)
    return _weights(variance, beta, clamp, normalizer)


def _weights(
    variance: np.ndarray, beta: float, max_scaled_variance: float, normalizer: float
) -> np.ndarray:
    """Eqs. 5–6 as :func:`variance_to_weights`, on arguments already checked (a task's weights
    are asked for at every control step; their parameters were checked once)."""
    if normalizer == 0.0:  # a trajectory that never varies: every weight at its maximum
        return np.full_like(variance, 1.0 / beta)
    scaled = np.minimum(variance / normalizer, max_scaled_variance)  # eq. 5 and the 0.99 bound
    return (1.0 - scaled) / beta  # eq. 6


#: A map from a variance profile to its weights, ``(variance, beta, max_scaled_variance)``.
WeightMap = Callable[[np.ndarray, float, float], np.ndarray]


class VarianceProfile(Protocol):
    """What :class:`VarianceWeights` needs of a trajectory: its variance over time (eqs. 7–13)."""

    waypoints: np.ndarray
    variance_profile: np.ndarray
    max_variance: float

    def variance(self, t: float | np.ndarray) -> np.ndarray:
        """The variance per DoF at time(s) ``t``."""


def instant_key(t: float) -> int:
    """An instant as whole nanoseconds: the same key for the same control instant, however its
    float was accumulated."""
    return round(float(t) * 1e9)


class VarianceWeights:
    """Per-DoF task weights from a trajectory's variance (eqs. 5–6), or static ones.

    ``variable=False`` gives the *static* weights of the paper's comparison: the same mapping with
    the variance forced to zero, so :math:`W = I/\\beta` (docs/conventions.md: static weights).

    ``weight_map`` replaces eqs. 5–6 by another ``weight_map(variance, beta, max_scaled_variance)``
    (a student's, in the course). Such a map normalises by the largest variance it is given, so
    it is given the trajectory's whole variance profile followed by the instants asked for: its
    largest variance is then the trajectory's, the normaliser of eq. 5.
    """

    def __init__(
        self,
        trajectory: VarianceProfile,
        beta: float = 1.0,
        max_scaled_variance: float = 0.99,
        normalizer: float | None = None,
        variable: bool = True,
        weight_map: WeightMap | None = None,
    ) -> None:
        self.trajectory = trajectory
        self.weight_map = weight_map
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
        if self.weight_map is not None:
            variance = self.trajectory.variance(t)
            profile = self.trajectory.variance_profile
            mapped = self.weight_map(np.vstack([profile, variance.reshape(-1, profile.shape[1])]),
                                     self.beta, self.max_scaled_variance)
            return np.asarray(mapped, dtype=float)[len(profile):].reshape(variance.shape)
        return _weights(self.trajectory.variance(t), self.beta,
                                           self.max_scaled_variance, self.normalizer)
