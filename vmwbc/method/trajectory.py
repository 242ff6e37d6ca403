r"""Smooth trajectories through timed waypoints, with the variance and weights of §II (eqs. 5–13).

A task trajectory Υ has a path (positions :math:`\mathbf{r}_i`) and a temporal evolution
(§II-B). Here the path is made of minimum-jerk segments between consecutive waypoints, and the
trajectory carries its variance profile (the Gaussian process's, or demonstrations'), so that a
task can ask it for its reference *and* its weights at any instant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline, make_interp_spline

from vmwbc.errors import VmwbcInputError, as_finite_array, check_positive, check_strictly_increasing
from vmwbc.method.demonstrations import Demonstrations
from vmwbc.method.variance import waypoint_variance
from vmwbc.method.weights import VarianceWeights


@dataclass(frozen=True)
class TrajectorySample:
    """Position, velocity and acceleration of a trajectory at some instants, each (..., D)."""

    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


def _clamp(x: np.ndarray, low: float, high: float) -> np.ndarray:
    """``x`` limited to [low, high] (np.clip, without its overhead on the scalars of a step)."""
    return np.minimum(np.maximum(x, low), high)


def _minimum_jerk(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The minimum-jerk profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1] and its two derivatives."""
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    ds = 30.0 * tau**2 * (1.0 - tau) ** 2
    dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return s, ds, dds


class WaypointTrajectory:
    r"""A C² trajectory through timed waypoints, with its variance profile (eqs. 7–13).

    Between consecutive waypoints :math:`\lambda_j` and :math:`\lambda_{j+1}` (times
    :math:`t_j`, :math:`t_{j+1}`, :math:`T = t_{j+1} - t_j`) the path is the minimum-jerk segment

    .. math::  \mathbf{r}(t) = \lambda_j + (\lambda_{j+1} - \lambda_j)\, s(\tau),\quad
               s(\tau) = 10\tau^3 - 15\tau^4 + 6\tau^5,\quad \tau = (t - t_j)/T.

    Velocity and acceleration are zero at both ends of every segment, so the trajectory passes
    exactly through each waypoint at its time, is continuous up to its acceleration (C²), and is
    at rest at its start and end; it pauses at intermediate waypoints, where its variance (and
    so its freedom to deviate) is zero. Before the first and after the last waypoint it stays
    at that waypoint, at rest.

    A curved *sweep* is obtained by giving each segment a control point :math:`\mathbf{c}_j`
    (``via``): the segment becomes the quadratic Bézier curve

    .. math::  \mathbf{r}(s) = (1 - s)^2 \lambda_j + 2 s (1 - s)\, \mathbf{c}_j
               + s^2 \lambda_{j+1},

    with the same minimum-jerk time scaling :math:`s(\tau)`, so that
    :math:`\dot{\mathbf{r}} = \frac{d\mathbf{r}}{ds}\dot{s}` and
    :math:`\ddot{\mathbf{r}} = \frac{d^2\mathbf{r}}{ds^2}\dot{s}^2
    + \frac{d\mathbf{r}}{ds}\ddot{s}`. The path still passes exactly through every waypoint
    and is at rest there, and it bulges toward :math:`\mathbf{c}_j` (its midpoint is
    :math:`(\lambda_j + 2\mathbf{c}_j + \lambda_{j+1})/4`). The control point is *not* a
    waypoint: the variance stays zero only at the waypoints, and is high near the apex.

    The variance profile is :func:`~vmwbc.method.variance.waypoint_variance` of the path sampled
    every ``sample_period`` seconds, with each waypoint on a sample; the variance at any instant
    is interpolated linearly between samples.

    Given ``demonstrations`` (§II-B), the variance profile is theirs instead
    (:attr:`Demonstrations.variance <vmwbc.method.demonstrations.Demonstrations.variance>`), at
    their instants, which must include every waypoint time; the path is still the waypoints'.
    The hand follows the trajectory its scenario designs, and the demonstrations say only how
    freely it may deviate from it when tasks conflict (docs/conventions.md: demonstrations).

    Args:
        waypoints: (N_λ, D) positions, N_λ ≥ 2.
        times: (N_λ,) strictly increasing times in seconds.
        alpha_l: the length-scale coefficient α_l of eq. 13.
        sample_period: the time between samples of the path for the variance profile.
        via: optional (N_λ − 1, D) control points :math:`\mathbf{c}_j`, one per segment, that
            curve each segment into a quadratic Bézier sweep; ``None`` gives straight segments.
        demonstrations: optional time-aligned demonstrations whose variance replaces the GP's.
    """

    def __init__(
        self,
        waypoints: np.ndarray,
        times: np.ndarray,
        alpha_l: float = 10.0,
        sample_period: float = 0.01,
        via: np.ndarray | None = None,
        demonstrations: Demonstrations | None = None,
    ) -> None:
        self.waypoints = as_finite_array("waypoints", waypoints, ndim=2)
        self.times = as_finite_array("times", times, ndim=1)
        if self.waypoints.shape[0] < 2:
            raise VmwbcInputError(
                f"waypoints: got {self.waypoints.shape[0]} waypoint(s), expected at least 2 rows"
            )
        if self.times.shape[0] != self.waypoints.shape[0]:
            raise VmwbcInputError(
                f"times: got {self.times.shape[0]} times for {self.waypoints.shape[0]} waypoints, "
                "expected one time per waypoint"
            )
        check_strictly_increasing("times", self.times)
        self.via = None if via is None else as_finite_array("via", via, ndim=2)
        expected_shape = (self.waypoints.shape[0] - 1, self.waypoints.shape[1])
        if self.via is not None and self.via.shape != expected_shape:
            raise VmwbcInputError(
                f"via: got an array of shape {self.via.shape}, expected shape {expected_shape} "
                "(one control point per segment)"
            )
        self.alpha_l = check_positive("alpha_l", alpha_l)
        self.sample_period = check_positive("sample_period", sample_period)

        if demonstrations is None:
            self.sample_times, self.waypoint_samples = self._sample_times()
        else:
            self.sample_times = demonstrations.times
            self.waypoint_samples = demonstrations.waypoint_rows(self.times)
        self.path = self.sample(self.sample_times).position
        self.variance_profile = (
            waypoint_variance(self.path, self.waypoint_samples, self.alpha_l)
            if demonstrations is None else demonstrations.variance)
        self.max_variance = float(self.variance_profile.max())

    @property
    def start_time(self) -> float:
        """The time of the first waypoint."""
        return float(self.times[0])

    @property
    def end_time(self) -> float:
        """The time of the last waypoint (the goal)."""
        return float(self.times[-1])

    @property
    def goal(self) -> np.ndarray:
        """The last waypoint."""
        return self.waypoints[-1]

    def _sample_times(self) -> tuple[np.ndarray, np.ndarray]:
        """Sample instants about ``sample_period`` apart with every waypoint time among them."""
        pieces, waypoint_samples = [self.times[:1]], [0]
        for t_a, t_b in zip(self.times[:-1], self.times[1:], strict=True):
            n = max(1, round((t_b - t_a) / self.sample_period))
            pieces.append(np.linspace(t_a, t_b, n + 1)[1:])
            waypoint_samples.append(waypoint_samples[-1] + n)
        return np.concatenate(pieces), np.array(waypoint_samples)

    def sample(self, t: float | np.ndarray) -> TrajectorySample:
        """Position, velocity and acceleration at time(s) ``t`` (scalar or 1-D array)."""
        t = as_finite_array("t", t)
        t_clamped = _clamp(t, self.times[0], self.times[-1])
        segment = _clamp(np.searchsorted(self.times, t_clamped, side="right") - 1, 0,
                         len(self.times) - 2)
        t_a, t_b = self.times[segment], self.times[segment + 1]
        duration = (t_b - t_a)[..., None]
        tau = ((t_clamped - t_a) / (t_b - t_a))[..., None]
        s, ds, dds = _minimum_jerk(tau)
        outside = ((t < self.times[0]) | (t > self.times[-1]))[..., None]
        start, end = self.waypoints[segment], self.waypoints[segment + 1]
        # A straight segment is the Bézier curve whose control point is the chord's midpoint.
        control = (start + end) / 2.0 if self.via is None else self.via[segment]
        # Quadratic Bézier r(s) and its derivatives dr/ds, d²r/ds²; chain rule through s(τ(t)).
        position = (1.0 - s) ** 2 * start + 2.0 * s * (1.0 - s) * control + s**2 * end
        dr_ds = 2.0 * (1.0 - s) * (control - start) + 2.0 * s * (end - control)
        d2r_ds2 = 2.0 * (start - 2.0 * control + end)
        s_dot, s_ddot = ds / duration, dds / duration**2
        return TrajectorySample(
            position=position,
            velocity=np.where(outside, 0.0, dr_ds * s_dot),
            acceleration=np.where(outside, 0.0, d2r_ds2 * s_dot**2 + dr_ds * s_ddot),
        )

    def variance(self, t: float | np.ndarray) -> np.ndarray:
        """The variance per DoF at time(s) ``t``, interpolated from the sampled profile."""
        t = _clamp(as_finite_array("t", t), self.sample_times[0], self.sample_times[-1])
        after = _clamp(np.searchsorted(self.sample_times, t), 1, len(self.sample_times) - 1)
        t_a, t_b = self.sample_times[after - 1], self.sample_times[after]
        fraction = ((t - t_a) / (t_b - t_a))[..., None]
        return (1.0 - fraction) * self.variance_profile[after - 1] + (
            fraction * self.variance_profile[after])

    def weights(
        self,
        t: float | np.ndarray,
        beta: float = 1.0,
        max_scaled_variance: float = 0.99,
        normalizer: float | None = None,
    ) -> np.ndarray:
        """The per-DoF weights of eq. 6 at time(s) ``t``.

        The variance is normalised by this trajectory's largest variance, or by ``normalizer``
        when several tasks are normalised together (eq. 5).
        """
        return VarianceWeights(self, beta, max_scaled_variance, normalizer)(t)


#: The time profiles a hand task's trajectory may follow (the scenario key ``profile``).
PROFILES = ("stop", "through")


class ThroughWaypointTrajectory(WaypointTrajectory):
    r"""A trajectory that passes through its middle waypoints without stopping (like Fig. 1).

    Per DoF, the path is the quintic spline through the waypoints at their times, at rest at both
    ends (:math:`\dot{\mathbf{r}} = \ddot{\mathbf{r}} = 0` at :math:`t_1` and :math:`t_{N_\lambda}`)
    and continuous up to its fourth derivative at the middle waypoints. Of all the C² paths
    through the waypoints at those times with those end conditions it is the one of least jerk,

    .. math::  \min_{\mathbf{r}} \int_{t_1}^{t_{N_\lambda}} \lVert \dddot{\mathbf{r}}(t) \rVert^2
               dt,

    the minimum-jerk trajectory through via points at fixed times (the quintic natural spline
    of degree 2·3 − 1). With two waypoints it is the minimum-jerk segment of
    :class:`WaypointTrajectory`. It does not pause at the middle waypoints: the hand keeps moving
    through them, while its variance there is still zero (the waypoints are the kernel centres
    of eqs. 8–13, whatever the timing). Before the first and after the last waypoint it stays at
    that waypoint, at rest. Variance, weights and the other attributes are those of
    :class:`WaypointTrajectory`; sweeps (``via``) are not available with this profile.
    """

    _spline: BSpline | None = None  # built from the checked waypoints at the first sample

    def _build_spline(self) -> BSpline:
        if self.via is not None:
            raise VmwbcInputError("via: got control points, expected none with profile 'through' "
                                  "(a sweep's control points shape 'stop' segments)")
        at_rest = [(1, np.zeros(self.waypoints.shape[1])), (2, np.zeros(self.waypoints.shape[1]))]
        return make_interp_spline(self.times, self.waypoints, k=5, bc_type=(at_rest, at_rest),
                                  axis=0)

    def sample(self, t: float | np.ndarray) -> TrajectorySample:
        """Position, velocity and acceleration at time(s) ``t`` (scalar or 1-D array)."""
        if self._spline is None:
            self._spline = self._build_spline()
        t = as_finite_array("t", t)
        t_clamped = _clamp(t, self.times[0], self.times[-1])
        outside = ((t < self.times[0]) | (t > self.times[-1]))[..., None]
        position = self._spline(t_clamped)
        # The spline's ends are exact waypoints: put them there to the last bit.
        position = np.where((t_clamped <= self.times[0])[..., None], self.waypoints[0], position)
        position = np.where((t_clamped >= self.times[-1])[..., None], self.waypoints[-1],
                            position)
        return TrajectorySample(
            position=position,
            velocity=np.where(outside, 0.0, self._spline(t_clamped, 1)),
            acceleration=np.where(outside, 0.0, self._spline(t_clamped, 2)),
        )


def make_trajectory(
    waypoints: np.ndarray,
    times: np.ndarray,
    profile: str = "stop",
    alpha_l: float = 10.0,
    via: np.ndarray | None = None,
    demonstrations: Demonstrations | None = None,
) -> WaypointTrajectory:
    """The trajectory of a hand task: ``profile`` 'stop' (minimum-jerk segments that pause at
    every waypoint, :class:`WaypointTrajectory`) or 'through' (one minimum-jerk path through the
    middle waypoints, :class:`ThroughWaypointTrajectory`); its variance from ``demonstrations``
    if given, else from its waypoints (eqs. 7–13)."""
    if profile not in PROFILES:
        raise VmwbcInputError(f"profile: got {profile!r}, expected one of {', '.join(PROFILES)}")
    kind = WaypointTrajectory if profile == "stop" else ThroughWaypointTrajectory
    return kind(waypoints, times, alpha_l=alpha_l, via=via, demonstrations=demonstrations)
