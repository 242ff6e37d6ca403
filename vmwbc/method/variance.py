"""The variance of a task trajectory: from one path through waypoints (eqs. 7–13), or from demos.

Lober et al. (§II-D) place one squared-exponential kernel on each waypoint of a trajectory and
read the variance of every other path sample from the Gaussian-process posterior. Waypoints are
the kernel centres, so the variance is exactly zero there and grows between them: the trajectory
is certain where it must pass and free where it only travels.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_triangular

from vmwbc.errors import (
    MAX_WAYPOINTS,
    WAYPOINTS_REASON,
    VmwbcInputError,
    as_finite_array,
    check_positive,
    check_strictly_increasing,
)

#: The jitter δ added to the diagonal of the unit kernel matrix K, and the variance resolution.
JITTER = 1e-10


def squared_exponential(
    m: np.ndarray, centers: np.ndarray, sigma2: float, length: float
) -> np.ndarray:
    r"""The squared-exponential (Gaussian) kernel of eq. 7, for every input against every centre.

    .. math::  k_i(m) = \sigma_k^2 \exp\left(-\frac{(m - c_i)^2}{2 l_k^2}\right)

    Args:
        m: inputs :math:`m`, shape (N,) (or a scalar).
        centers: kernel centres :math:`c_i`, shape (N_k,).
        sigma2: the maximum allowable covariance :math:`\sigma_k^2`.
        length: the length parameter :math:`l_k`.

    Returns:
        The (N, N_k) matrix of :math:`k_i(m)`: row n holds every kernel evaluated at ``m[n]``.
    """
    m = np.atleast_1d(as_finite_array("m", m))
    centers = np.atleast_1d(as_finite_array("centers", centers))
    length = check_positive("length", length)
    return sigma2 * np.exp(-((m[:, None] - centers[None, :]) ** 2) / (2.0 * length**2))


def _check_waypoint_samples(waypoint_samples: object, n_samples: int) -> np.ndarray:
    """The waypoint sample indices as ints: 2 to :data:`~vmwbc.errors.MAX_WAYPOINTS` of them,
    increasing, first 0, last N_r − 1."""
    samples = as_finite_array("waypoint_samples", waypoint_samples, ndim=1)
    expected = f"at least 2 increasing sample indices from 0 to N_r - 1 = {n_samples - 1}"
    if samples.size < 2 or np.any(samples != np.round(samples)):
        raise VmwbcInputError(f"waypoint_samples: got {samples.tolist()}, expected {expected}")
    if samples.size > MAX_WAYPOINTS:
        raise VmwbcInputError(
            f"waypoint_samples: got {samples.size} waypoints, expected {WAYPOINTS_REASON}")
    check_strictly_increasing("waypoint_samples", samples)
    if samples[0] != 0 or samples[-1] != n_samples - 1:
        raise VmwbcInputError(f"waypoint_samples: got {samples.tolist()}, expected {expected}")
    return samples.astype(int)


def waypoint_variance(
    path: np.ndarray, waypoint_samples: np.ndarray, alpha_l: float = 10.0
) -> np.ndarray:
    r"""The Gaussian-process variance of every sample of a path through waypoints (eqs. 8–13).

    The :math:`N_\lambda` waypoints are indexed :math:`j = 1 \dots N_\lambda` and carry the kernel
    centres :math:`c_j = j`. Each path sample :math:`\mathbf{r}_i` is mapped to a real index
    :math:`m \in [1, N_\lambda]`, piecewise linearly so that the sample of waypoint :math:`j` maps
    to :math:`m = j`. For each DoF :math:`k` (x, y, z, ...):

    - :math:`\sigma_k^2` is the sample variance of the path's positions of that DoF (eq. 12, with
      the :math:`N_r - 1` denominator);
    - :math:`l_k = N_\lambda / \alpha_l` (eq. 13);
    - the variance at :math:`m^*` is the posterior variance (eqs. 8–11)

    .. math::  \mathrm{var}(m^*) = K_{**} - K_* K^{-1} K_*^T

    with :math:`K_{ij} = k_j(c_i)`, :math:`K_* = [k_1(m^*) \dots k_{N_\lambda}(m^*)]` and
    :math:`K_{**} = \sigma_k^2`. The quadratic form is computed through the Cholesky factor
    :math:`K + \delta I = L L^T` as :math:`\lVert L^{-1} K_*^T \rVert^2`, never with an explicit
    inverse. :math:`K` is ill-conditioned, and beyond about 30 waypoints singular in double
    precision, so a jitter :math:`\delta = 10^{-10}\sigma_k^2` (standard GP practice) keeps the
    factorisation possible. It leaves at most :math:`\delta` of variance at the waypoints, so
    :math:`\delta` is subtracted and what falls below zero is set to zero: the variance is zero at
    every waypoint, and anything smaller than :math:`\delta` counts as no variance at all.

    With few waypoints :math:`l_k` is shorter than their spacing (which is 1), so the variance
    between them rises close to :math:`\sigma_k^2`; with many (15 or more) it collapses to ~0.

    Args:
        path: the sampled path, shape (N_r, D): row i is :math:`\mathbf{r}_i`.
        waypoint_samples: the increasing sample index of each waypoint in ``path``, shape
            (N_λ,); the first is 0 and the last N_r − 1.
        alpha_l: the length-scale coefficient :math:`\alpha_l` of eq. 13 (the paper uses 10).

    Returns:
        The variance, shape (N_r, D), zero at every waypoint.
    """
    path = as_finite_array("path", path, ndim=2)
    if path.shape[0] < 2:
        raise VmwbcInputError(f"path: got {path.shape[0]} sample(s), expected at least 2 rows")
    samples = _check_waypoint_samples(waypoint_samples, path.shape[0])
    alpha_l = check_positive("alpha_l", alpha_l)

    n_waypoints = samples.size
    centers = np.arange(1.0, n_waypoints + 1.0)
    m = np.interp(np.arange(path.shape[0]), samples, centers)
    length = n_waypoints / alpha_l  # eq. 13
    sigma2 = np.var(path, axis=0, ddof=1)  # eq. 12, one per DoF

    # The kernels of all DoF share c_j and l_k and differ only by the factor σ_k², so the
    # posterior variance is σ_k² times that of a unit kernel: one Cholesky serves every DoF.
    kernel_matrix = squared_exponential(centers, centers, 1.0, length)  # eq. 9
    cholesky = np.linalg.cholesky(kernel_matrix + JITTER * np.eye(n_waypoints))
    k_star = squared_exponential(m, centers, 1.0, length)  # eq. 10, one row per sample
    v = solve_triangular(cholesky, k_star.T, lower=True)
    unit_variance = 1.0 - np.sum(v * v, axis=0)  # eq. 8 with K** = 1 (eq. 11)
    unit_variance = np.maximum(unit_variance - JITTER, 0.0)
    return unit_variance[:, None] * sigma2[None, :]


def demonstration_variance(demos: np.ndarray) -> np.ndarray:
    """The per-sample variance across time-aligned demonstrations of one movement (§II-B).

    When several demonstrations of the same movement exist, the variance of the task at sample n
    is the sample variance (``n_demos − 1`` denominator) of the demonstrations' positions there.

    Args:
        demos: shape (n_demos, N, D), at least 2 demonstrations sampled at the same instants.

    Returns:
        The variance, shape (N, D).
    """
    demos = as_finite_array("demos", demos, ndim=3)
    if demos.shape[0] < 2:
        raise VmwbcInputError(
            f"demos: got {demos.shape[0]} demonstration(s), expected at least 2 along axis 0"
        )
    return np.var(demos, axis=0, ddof=1)
