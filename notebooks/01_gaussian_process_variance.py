# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 01 — The variance of a trajectory through waypoints
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §II-C and §II-D, Fig. 1.*
#
# In a weighted whole-body controller every task has a weight. The paper makes the weight of an end-effector task follow the **variance** of its trajectory: where the trajectory may vary, the task weighs little and gives way to the others; where it must be followed, it weighs fully.
#
# The idea of §II-D in two sentences: **the waypoints are certain** — the hand must pass through them — **and between them the trajectory may vary**. A Gaussian process with one kernel on each waypoint turns this into numbers: its posterior variance, the variance left once the waypoints are known, is exactly zero at the waypoints and grows between them.
#
# In this notebook you will:
#
# 1. build the 4-waypoint trajectory of Fig. 1;
# 2. meet the squared-exponential kernel (eq. 7) and its two parameters $\sigma_k^2$ and $l_k$ (eqs. 12–13);
# 3. assemble $K$, $K_*$, $K_{**}$ (eqs. 9–11) and compute the posterior variance (eq. 8) by hand, then check it against `vmwbc`;
# 4. turn variance into per-DoF weights (eqs. 5–6);
# 5. redraw Fig. 1, see how the method behaves with more waypoints, and compare with variance from demonstrations (§II-B).
#
# No prior knowledge of Gaussian processes is needed: every formula is explained where the code computes it (the kernel plot of section 2 borrows $\sigma_k^2$ and $l_k$ from section 3, which explains them). A **DoF** (degree of freedom) is here one coordinate, x, y or z, of the hand's position: each gets its own variance and its own weight.

# %%
# %matplotlib inline
from itertools import pairwise

import matplotlib.pyplot as plt
import numpy as np
from scipy.linalg import solve_triangular

from vmwbc import WaypointTrajectory, fig1_variance_and_weights, variance_to_weights
from vmwbc.method.variance import (
    JITTER,
    demonstration_variance,
    squared_exponential,
    waypoint_variance,
)
from vmwbc.studies.reproduce import FIG1_TIMES, FIG1_WAYPOINTS
from vmwbc.views.explore import explorer_trajectory
from vmwbc.views.figures import DOF_COLORS, DOF_NAMES
from vmwbc.views.verdicts import Reasons

reasons = Reasons()     # each explanation, shown only if the numbers bear it out

np.set_printoptions(precision=6, suppress=True)

# %% [markdown]
# ## 1. The trajectory
#
# A trajectory $\Upsilon$ (§II-B) has a **path**, the positions $\mathbf{r}_i = [x, y, z]$ for $i = 1 \dots N_r$, and a **temporal evolution** $\mathbf{t}$. It passes through $N_\lambda$ waypoints $\lambda_j$, $j = 1 \dots N_\lambda$, in that order.
#
# The paper does not say how its trajectories are generated. `vmwbc` joins consecutive waypoints $\lambda_j, \lambda_{j+1}$ (times $t_j, t_{j+1}$, $T = t_{j+1} - t_j$) with a **minimum-jerk** segment:
#
# $$\mathbf{r}(t) = \lambda_j + (\lambda_{j+1} - \lambda_j)\, s(\tau), \qquad s(\tau) = 10\tau^3 - 15\tau^4 + 6\tau^5, \qquad \tau = \frac{t - t_j}{T}.$$
#
# $s$ goes from 0 to 1 with zero velocity and acceleration at both ends, so the hand passes exactly through each waypoint, at rest there for an instant, and the motion is smooth (C²). This is the library's default, `profile = "stop"`, used throughout this lesson; a trajectory with `profile = "through"` passes the middle waypoints without stopping instead ([Conventions](../docs/conventions.md#trajectories)). In space each segment is a straight line: minimum jerk shapes only the timing along it.
#
# We use the same four waypoints, 2 s apart, that `vmwbc reproduce` draws. The path is sampled every 10 ms, with every waypoint on a sample: `trajectory.path` is the $(N_r, 3)$ array of the $\mathbf{r}_i$ and `trajectory.waypoint_samples` the (0-based) sample index of each waypoint.

# %%
trajectory = WaypointTrajectory(FIG1_WAYPOINTS, FIG1_TIMES)
path = trajectory.path
N_r, n_dof = path.shape
N_lambda = len(trajectory.waypoints)

print("waypoints λ_j [m]:")
print(trajectory.waypoints)
print("times t_j [s]:", trajectory.times)
print(f"N_r = {N_r} path samples, N_λ = {N_lambda} waypoints")
print("sample index of each waypoint:", trajectory.waypoint_samples)

# %%
fig = plt.figure(figsize=(5.5, 4.5))
ax = fig.add_subplot(projection="3d")
ax.plot(*path.T, color="0.3", lw=1.5, label="path $\\mathbf{r}_i$")
ax.scatter(*trajectory.waypoints.T, color="k", s=40, label="waypoints $\\lambda_j$")
for j, wp in enumerate(trajectory.waypoints, start=1):
    ax.text(*wp, f"  $\\lambda_{j}$")
ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", title="The Fig. 1 trajectory")
ax.legend(loc="upper left")
plt.show()

# %% [markdown]
# ## 2. The squared-exponential kernel (eq. 7)
#
# A **Gaussian process** is a probability distribution over functions: any finite set of function values $f(m_1), \dots, f(m_n)$ is jointly Gaussian, and a **kernel** (covariance function) says how strongly two values co-vary. The paper uses the Gaussian, or squared-exponential, kernel centred on $c_i$:
#
# $$k_i(m) = \sigma_k^2 \exp\left(-\frac{(m - c_i)^2}{2 l_k^2}\right). \qquad (7)$$
#
# - $\sigma_k^2$ is the **maximum allowable covariance**: the kernel's height, and the variance far from every centre.
# - $l_k$ is the **length parameter**: how far apart two inputs can be and still influence each other. Two inputs a distance $l_k$ apart have covariance $\sigma_k^2 e^{-1/2} \approx 0.61\,\sigma_k^2$; at $3 l_k$ it has dropped to $e^{-9/2}\,\sigma_k^2$ (both printed under the plot).
#
# The input $m$ is not time and not position but a real **waypoint index**: the kernel centres sit on the waypoint indices, $c_j = j$ for $j = 1 \dots N_\lambda$, and $m$ runs over $[1, N_\lambda]$. The plot below shows the four kernels of the x DoF with the values of $\sigma_k^2$ and $l_k$ computed in the next section.

# %%
centers = np.arange(1.0, N_lambda + 1.0)  # c_j = j
sigma2_x = np.var(path[:, 0], ddof=1)     # eq. 12, explained in the next section
l_k = N_lambda / 10.0                     # eq. 13 with α_l = 10
m_grid = np.linspace(1.0, N_lambda, 301)

k = squared_exponential(m_grid, centers, sigma2_x, l_k)  # (301, N_λ): column j is k_j(m)
fig, ax = plt.subplots(figsize=(7, 3))
for j in range(N_lambda):
    ax.plot(m_grid, k[:, j], label=f"$k_{j + 1}(m)$, $c_{j + 1} = {j + 1}$")
ax.axhline(sigma2_x, color="0.5", ls=":", label="$\\sigma_k^2$ (x)")
ax.set(xlabel="$m$ (waypoint index)", ylabel="kernel value [m²]",
       title=f"Eq. 7 for the x DoF: $\\sigma_k^2$ = {sigma2_x:.4f} m², $l_k$ = {l_k:.1f}")
ax.set_ylim(top=1.45 * sigma2_x)
ax.legend(fontsize=8, loc="upper center", ncols=3)
plt.show()
print(f"covariance / σ_k² at a distance l_k: {np.exp(-1 / 2):.2f}, at 3 l_k: {np.exp(-9 / 2):.1%}")

# %% [markdown]
# The kernels are narrow: $l_k = 0.4$ while neighbouring centres are 1 apart, so each kernel has almost vanished at its neighbours' centres ($e^{-1/(2 \cdot 0.4^2)} \approx 0.04$). Keep this in mind: it is why the variance will rise high between the waypoints, and why it collapses when there are many waypoints (section 7).
#
# ## 3. The kernel parameters (eqs. 12–13)
#
# Each DoF $k \in \{x, y, z\}$ gets its own kernel height: the **sample variance of the path's positions** in that DoF,
#
# $$\sigma_k^2 = \frac{\sum_{i=1}^{N_r} (\mathbf{r}_i - \bar M_\Upsilon)^2}{N_r - 1}, \qquad (12)$$
#
# where $\bar M_\Upsilon$ is the mean position of the path in that DoF. A DoF whose positions are widely spread about their mean gets a large $\sigma_k^2$, so it will be allowed to vary more. It is the spread of the positions, not the distance travelled: the cell below prints, for each DoF, the distance the path travels along it and the range of its positions beside its $\sigma_k^2$, and which DoF comes first by each.
#
# The length parameter is the same for every DoF:
#
# $$l_k = \frac{N_\lambda}{\alpha_l}, \qquad (13)$$
#
# with $\alpha_l = 10$ in the paper. Both are one line of numpy:

# %%
alpha_l = 10.0
M_bar = path.mean(axis=0)                                   # mean of each DoF
sigma2_k = np.sum((path - M_bar) ** 2, axis=0) / (N_r - 1)  # eq. 12
l_k = N_lambda / alpha_l                                    # eq. 13

np.testing.assert_allclose(sigma2_k, np.var(path, axis=0, ddof=1))  # the same, with numpy's var
for name, s2 in zip(DOF_NAMES, sigma2_k, strict=True):
    print(f"σ_k² ({name}) = {s2:.6f} m²   (σ_k = {np.sqrt(s2):.4f} m)")
travelled = np.abs(np.diff(path, axis=0)).sum(axis=0)
print("distance travelled along each DoF [m]:", np.round(travelled, 3))
print("range of the positions (max − min) per DoF [m]:", np.round(np.ptp(path, axis=0), 3))
print(f"farthest travelled: {DOF_NAMES[np.argmax(travelled)]}; widest range:"
      f" {DOF_NAMES[np.argmax(np.ptp(path, axis=0))]}; largest σ_k²: {DOF_NAMES[np.argmax(sigma2_k)]}")
print(f"l_k = N_λ / α_l = {N_lambda} / {alpha_l:.0f} = {l_k:.2f}")

# %% [markdown]
# ## 4. The posterior variance (eqs. 8–11)
#
# Suppose we have observed the function — here one DoF of the path, its value at each waypoint — at the kernel centres $c_1, \dots, c_{N_\lambda}$: the waypoints, known exactly. What variance remains at a new input $m^*$? Gaussian-process regression answers
#
# $$\mathrm{var}(m^*) = K_{**} - K_* K^{-1} K_*^T \qquad (8)$$
#
# with
#
# $$K = \begin{bmatrix} k_1(c_1) & \cdots & k_{N_k}(c_1) \\ \vdots & \ddots & \vdots \\ k_1(c_{N_\lambda}) & \cdots & k_{N_k}(c_{N_\lambda}) \end{bmatrix} \ (9), \qquad K_* = [k_1(m^*) \ \cdots \ k_{N_k}(m^*)] \ (10), \qquad K_{**} = k_{m^*}(m^*) = \sigma_k^2 \ (11).$$
#
# Here $N_k = N_\lambda$: one kernel per waypoint. Read eq. 8 as *prior variance minus what the observations explain*. $K_{**} = \sigma_k^2$ is the variance before observing anything; $K_* K^{-1} K_*^T$ is the part of it removed by knowing the function at the centres. At a centre, $K_*$ is a row of $K$, so $K_* K^{-1} K_*^T = K_{**}$ and the variance is **exactly zero** in exact arithmetic (in floating point, zero up to round-off: section 8 prints how small). Far from all centres $K_* \to 0$ and the variance returns to $\sigma_k^2$. Note that eq. 8 never uses the observed *values*, only *where* they are: the path itself enters only through $\sigma_k^2$.
#
# **The evaluation domain.** Each path sample $\mathbf{r}_i$ needs its input $m^*$. `vmwbc` maps sample indices to $m \in [1, N_\lambda]$ piecewise linearly, so that the sample of waypoint $j$ maps to $m = j$ and the samples between two waypoints are spread evenly between their indices:

# %%
m = np.interp(np.arange(N_r), trajectory.waypoint_samples, np.arange(1, N_lambda + 1))
print("m at the waypoint samples:", m[trajectory.waypoint_samples])
print("m at samples 0, 50, 100, 150, 200:", m[[0, 50, 100, 150, 200]])

# %% [markdown]
# Now eq. 8 by hand for the x DoF. $K$ is $N_\lambda \times N_\lambda$ and $K_*$ has one row per path sample, so we evaluate all $N_r$ samples at once: the diagonal of $K_* K^{-1} K_*^T$ is what we need. We never form $K^{-1}$: `np.linalg.solve` computes $K^{-1} K_*^T$ directly, which is cheaper and more accurate.

# %%
dof = 0  # x
s2 = sigma2_k[dof]
K = squared_exponential(centers, centers, s2, l_k)   # eq. 9, (N_λ, N_λ)
K_star = squared_exponential(m, centers, s2, l_k)    # eq. 10, one row per sample: (N_r, N_λ)
K_starstar = s2                                      # eq. 11: k_{m*}(m*) = σ_k²

var_x = K_starstar - np.sum(K_star * np.linalg.solve(K, K_star.T).T, axis=1)  # eq. 8

print("K / σ_k² (the unit kernel matrix):")
print(np.round(K / s2, 6))
print(f"condition number of K: {np.linalg.cond(K):.3f}")

# %% [markdown]
# **Check against the library.** `waypoint_variance` does the same through a Cholesky factorisation $K + \delta I = L L^T$, computing $K_* K^{-1} K_*^T$ as $\lVert L^{-1} K_*^T \rVert^2$. Because $K$ becomes ill-conditioned with many waypoints (section 7) it adds a jitter $\delta = 10^{-10}\sigma_k^2$ to the diagonal, then subtracts $\delta$ and clips at zero. So the two results may differ by a few $\delta$: we compare with an absolute tolerance of $10^{-9}\sigma_k^2$.

# %%
lib_variance = waypoint_variance(path, trajectory.waypoint_samples, alpha_l=alpha_l)  # (N_r, 3)
np.testing.assert_allclose(var_x, lib_variance[:, dof], rtol=0, atol=1e-9 * s2)

# The same by Cholesky, as the library does it (with the jitter δ = 1e-10 σ_k²).
L = np.linalg.cholesky(K + JITTER * s2 * np.eye(N_lambda))
v = solve_triangular(L, K_star.T, lower=True)
var_x_chol = K_starstar - np.sum(v * v, axis=0)
np.testing.assert_allclose(var_x_chol, lib_variance[:, dof], rtol=0, atol=1e-9 * s2)
print("by hand (solve), by hand (Cholesky) and waypoint_variance agree to 1e-9 σ_k²")

ws = trajectory.waypoint_samples
print("var(m*) / σ_k² at the waypoints, by hand:  ", np.round(var_x[ws] / s2, 9) + 0.0)
print("var(m*) / σ_k² at the waypoints, library:  ", np.round(lib_variance[ws, dof] / s2, 9) + 0.0)
print(f"largest var(m*) / σ_k² between waypoints: {var_x.max() / s2:.4f}")

# %%
fig, ax = plt.subplots(figsize=(7, 3))
ax.plot(m, var_x / s2, color=DOF_COLORS[0], label="var$(m^*)$ / $\\sigma_k^2$, x")
ax.plot(centers, np.zeros(N_lambda), "ko", label="kernel centres $c_j$ (waypoints)")
ax.axhline(1.0, color="0.5", ls=":", label="$K_{**} = \\sigma_k^2$")
ax.set(xlabel="$m$ (waypoint index)", ylabel="variance / $\\sigma_k^2$", ylim=(-0.05, 1.05),
       title="Eq. 8: zero at the waypoints, high between them")
ax.legend(fontsize=8, loc="upper right")
plt.show()

# %% [markdown]
# All three DoF share the centres $c_j$ and the length $l_k$; they differ only by the factor $\sigma_k^2$. So var$(m^*)/\sigma_k^2$ is the same curve for x, y and z, and the library factorises one unit kernel matrix for all of them. The largest value is reached half-way between every pair of waypoints, almost equally in the three segments (the cell below prints each segment's largest value and where it lies): with $l_k = 0.4$ the kernels barely overlap, so each segment only feels its two end waypoints.

# %%
ratio = lib_variance / sigma2_k
np.testing.assert_allclose(ratio[:, 0], ratio[:, 1], atol=1e-12)
np.testing.assert_allclose(ratio[:, 0], ratio[:, 2], atol=1e-12)
np.testing.assert_allclose(lib_variance, trajectory.variance_profile)  # what the trajectory stores
print("largest variance per DoF [m²]:", np.round(lib_variance.max(axis=0), 6))
per_segment = np.array([ratio[a:b + 1, 0].max() for a, b in pairwise(ws)])
print("largest var/σ_k² in each segment:", np.round(per_segment, 3))
peak_at = [m[a + np.argmax(ratio[a:b + 1, 0])] for a, b in pairwise(ws)]
print("where it lies, m =", np.round(peak_at, 2), "(half-way: 1.5, 2.5, 3.5)")
assert np.allclose(peak_at, np.arange(1.5, N_lambda), atol=0.05)
assert np.ptp(per_segment) < 0.05 * per_segment.max()   # "almost equally": within 5 %

# %% [markdown]
# ## 5. From variance to weights (eqs. 5–6)
#
# The concatenated variances $V_\Upsilon$ of the trajectory are first scaled into $[0, 1]$:
#
# $$\bar V_\Upsilon = \frac{V_\Upsilon}{\max(V_\Upsilon)}. \qquad (5)$$
#
# $\max(V_\Upsilon)$ is **one scalar**, the largest variance over all DoF and all times ([Conventions](../docs/conventions.md#one-normaliser)), so the DoF stay scaled relative to one another: the x DoF, which varies most, reaches 1 (before the clamp below, which turns it into the 0.99 printed); y and z stay lower. A scaled variance of 1 would give a zero weight and the controller would drop the task, so §II-C bounds $\bar V_\Upsilon$ at $0.99$.
#
# Each DoF then gets its diagonal entry of the weight matrix, with a **maximum weight factor** $\beta$:
#
# $$W_i\big(\boldsymbol\sigma^2_\Upsilon(t)\big) = \mathrm{diag}\left(\frac{1 - \bar\sigma^2_{\Upsilon_x}(t)}{\beta},\ \frac{1 - \bar\sigma^2_{\Upsilon_y}(t)}{\beta},\ \frac{1 - \bar\sigma^2_{\Upsilon_z}(t)}{\beta}\right). \qquad (6)$$
#
# The weights therefore lie in $[(1 - 0.99)/\beta,\ 1/\beta]$: $1/\beta$ at the waypoints, $0.01/\beta$ where the variance is largest.

# %%
beta = 1.0
V = trajectory.variance_profile                 # V_Υ, (N_r, 3)
V_bar = np.minimum(V / V.max(), 0.99)           # eq. 5, one scalar max, clamped at 0.99
W = (1.0 - V_bar) / beta                        # eq. 6, the diagonal of W_i at every sample

np.testing.assert_allclose(W, variance_to_weights(V, beta=beta))
np.testing.assert_allclose(W, trajectory.weights(trajectory.sample_times, beta=beta))
print(f"max(V_Υ) = {V.max():.6f} m² (reached by DoF {DOF_NAMES[int(np.argmax(V.max(axis=0)))]})")
print("largest V̄ per DoF:  ", np.round(V_bar.max(axis=0), 4))
print("smallest weight per DoF:", np.round(W.min(axis=0), 4))
print("weights at the waypoints:")
print(np.round(W[trajectory.waypoint_samples], 4))

# %% [markdown]
# **β divides.** Eq. 6 divides by $\beta$, so $\beta > 1$ makes a task *less* important, yet the sentence after eq. 6 says the opposite ("$\beta < 1$ means the variable weight task is less important"). The formula agrees with the balance scenario ($\beta = 10$ makes balancing ten times more important than the hand) and with the authors' code, so `vmwbc` implements the formula ([Conventions](../docs/conventions.md#beta-divides)). The next notebook, `02_variance_to_weights`, treats this and the other choices of eqs. 5–6 in depth.

# %%
for b in (0.5, 1.0, 10.0):
    w = variance_to_weights(V, beta=b)
    print(f"β = {b:4.1f}: weights in [{w.min():.4f}, {w.max():.4f}]")

# %% [markdown]
# ## 6. Fig. 1
#
# `fig1_variance_and_weights` draws everything at once. **Left:** the path coloured by its total scaled variance $\sum_k \bar\sigma^2_{\Upsilon_k}$, with a grey cross of $\pm\sigma$ per DoF every few samples — a tube that pinches to nothing at each waypoint. **Right:** for x, y and z against time, the scaled variance $\bar V$ (dashed) and the weight $(1 - \bar V)/\beta$ (solid); the grey lines mark the waypoint times.

# %%
fig1_variance_and_weights(trajectory)
plt.show()
t, w = trajectory.sample_times, trajectory.weights(trajectory.sample_times)
print("smallest weight per DoF (x, y, z):", np.round(w.min(axis=0), 2))
for start, end in zip(trajectory.times[:-1], trajectory.times[1:], strict=True):
    inside = (t > start) & (t < end)
    # the clamp of eq. 5 flattens the lowest weights into a plateau: where does it lie?
    plateau = t[inside][w[inside, 0] <= w[inside, 0].min() + 1e-12]
    print(f"between the waypoints at {start:g} s and {end:g} s the x weight is at its lowest,"
          f" {w[inside, 0].min():.2f}, from {plateau[0]:.2f} s to {plateau[-1]:.2f} s"
          f" (the clamp's plateau), centred on {plateau.mean():.2f} s")


# %% [markdown]
# What to see:
#
# - Every weight **peaks at $1/\beta = 1$ at each waypoint** (0, 2, 4 and 6 s), where the variance is zero: there the task must be followed.
# - **Between waypoints the weights dip**, deepest near half-way between them (the cell above prints where): there the task may give way to others. The three dips are alike because each segment only feels its two end waypoints.
# - **x, the DoF that varies most**, has the largest $\sigma_k^2$, so its scaled variance reaches the clamp $0.99$ and its weight dips to $0.01$. y and z are scaled by the same maximum and dip less (the cell above prints how far).

# %% [markdown]
# ## 7. What if there are more waypoints?
#
# Because all DoF share the same curve var$(m^*)/\sigma_k^2$, the question "how high does the variance rise between waypoints" depends only on $N_\lambda$ and $\alpha_l$. With $l_k = N_\lambda/\alpha_l$ measured in waypoint indices, whose spacing is 1, adding waypoints **widens** every kernel: with 3 waypoints $l_k = 0.3$, with 15 it is $1.5$, wider than the gap between two centres. Wide kernels overlap, neighbouring waypoints "explain" the space between them, and the variance collapses.
#
# We compute the largest var$(m^*)/\sigma_k^2$ for $N_\lambda = 3, 4, 10, 15$ with $\alpha_l = 10$, on a grid of 100 inputs per unit of $m$ (half as fine as the 10 ms sampling of Fig. 1's 2 s segments, which gives 200), and check one value with the library on a trajectory through random waypoints.

# %%
def unit_posterior_variance(n_waypoints, alpha_l=10.0, per_unit=100):
    # var(m*)/σ_k² of eq. 8 on a grid over m ∈ [1, N_λ], by Cholesky with the library's jitter
    c = np.arange(1.0, n_waypoints + 1.0)
    m_star = np.linspace(1.0, n_waypoints, per_unit * (n_waypoints - 1) + 1)
    length = n_waypoints / alpha_l
    chol = np.linalg.cholesky(squared_exponential(c, c, 1.0, length) + JITTER * np.eye(n_waypoints))
    v = solve_triangular(chol, squared_exponential(m_star, c, 1.0, length).T, lower=True)
    return m_star, np.maximum(1.0 - np.sum(v * v, axis=0) - JITTER, 0.0)

print(" N_λ   l_k   neighbour corr.   max var/σ_k²")
curves = {}
for n in (3, 4, 10, 15):
    m_star, var_unit = unit_posterior_variance(n)
    curves[n] = (m_star, var_unit)
    corr = np.exp(-1.0 / (2.0 * (n / 10.0) ** 2))  # k_j(c_{j+1}) / σ_k²
    print(f"{n:4d}  {n / 10.0:4.1f}   {corr:15.3f}   {var_unit.max():12.2e}")

# The library gives the same on a 10-waypoint trajectory through random points (1 s apart).
rng = np.random.default_rng(1)
traj10 = WaypointTrajectory(rng.uniform(-0.3, 0.3, size=(10, 3)), np.arange(10.0))
lib_max = (traj10.variance_profile / np.var(traj10.path, axis=0, ddof=1)).max()
np.testing.assert_allclose(lib_max, curves[10][1].max(), rtol=1e-6)
print(f"library, 10 random waypoints: max var/σ_k² = {lib_max:.2e}")

# %%
fig, ax = plt.subplots(figsize=(7, 3))
for n, (m_star, var_unit) in curves.items():
    ax.plot((m_star - 1.0) / (n - 1.0), var_unit, label=f"$N_\\lambda$ = {n}, $l_k$ = {n / 10:.1f}")
ax.set(xlabel="$(m - 1)/(N_\\lambda - 1)$: position along the trajectory",
       ylabel="var / $\\sigma_k^2$", ylim=(-0.03, 1.0),
       title="The variance between waypoints collapses as $N_\\lambda$ grows ($\\alpha_l$ = 10)")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# The numbers match the [Conventions](../docs/conventions.md#few-waypoints): $0.88$ with 3 waypoints, $0.60$ with 4, $0.014$ with 10 and practically zero with 15. Eq. 5 rescales by the maximum, so a tiny variance still yields weights that dip — but that maximum is then about $4 \times 10^{-4}\sigma_k^2$ (printed above for 15 waypoints), and as $N_\lambda$ grows $K$ becomes singular in double precision: the cell below prints its condition number against $1/\varepsilon$ of double precision, its numerical rank (numpy counts a singular value as zero below $N_\lambda\,\varepsilon$ times the largest, so the rank drops once the condition number passes about $1/(N_\lambda\varepsilon)$, before it reaches $1/\varepsilon$), and where the weights of a 15-waypoint trajectory still dip.

# %%
print(" N_λ   cond(K)    numerical rank of K")
for n in (10, 20, 25, 30):
    centres = np.arange(1.0, n + 1.0)
    K_n = squared_exponential(centres, centres, 1.0, n / 10.0)   # unit kernel matrix, α_l = 10
    print(f"{n:4d}  {np.linalg.cond(K_n):9.1e}  {np.linalg.matrix_rank(K_n):4d} of {n}")
print(f"1/ε of double precision: {1 / np.finfo(float).eps:.1e}")

# the trajectory the sliders at the end of this lesson draw: waypoints 2 s apart on one smooth
# 3-D curve (`explorer_trajectory` in vmwbc/views/explore.py)
many = explorer_trajectory(15, 10.0)          # with N_λ = 15 and α_l = 10
t_many, w_many = many.sample_times, many.weights(many.sample_times)
segments = list(zip(many.times[:-1], many.times[1:], strict=True))
lowest = [w_many[(t_many > a) & (t_many < b)].min() for a, b in segments]
largest = [many.variance_profile[(t_many > a) & (t_many < b)].max() for a, b in segments]
relative = many.max_variance / np.var(many.path, axis=0, ddof=1).max()
print(f"N_λ = 15: largest variance {relative:.1e} of σ_k²; lowest weight per segment:",
      np.round(lowest, 2))
ends_first = np.all(np.diff(largest[: len(largest) // 2]) < 0)   # falls from the ends inwards
reasons.say(
    "dips", f"With {len(many.times)} waypoints the variance between them is at most "
    f"{relative:.1e} of σ_k², yet eq. 5 divides by that maximum, so the weights still dip to the "
    f"clamp, {min(lowest):.2f}, where it sits: in the first and last segments, whose variance is "
    f"{largest[0] / largest[len(largest) // 2]:.0f}× the middle segment's. An end waypoint has a "
    "neighbour on one side only, so the kernels pin the path least there; inside, the weights "
    f"stay at {min(lowest[1:-1]):.2f} or above.",
    holds=bool(lowest[0] == lowest[-1] == min(lowest) and min(lowest[1:-1]) > min(lowest)
               and ends_first))

# %% [markdown]
# **The method as published suits trajectories with few waypoints**, like the paper's: its Fig. 1 has four, its scenarios two or three (lesson 02 prints their waypoint times). For many waypoints one could keep $l_k$ from growing with $N_\lambda$ (e.g. a fixed $l_k$ below the waypoint spacing): a remedy this lesson does not run; the paper does not discuss it, and `vmwbc` keeps eq. 13 as written.
#
# ## 8. Variance from demonstrations (§II-B)
#
# When several demonstrations of the same movement exist, the variance needs no kernel: at each time step it is the sample variance across the demonstrations, $\sigma^2_{\Upsilon_k}(t) = \frac{1}{N_d - 1}\sum_{d=1}^{N_d} (r_{d,k}(t) - \bar r_k(t))^2$ (`demonstration_variance`). To compare, we make 8 demonstrations that pass through the same waypoints but bulge randomly between them: each segment of each DoF gets a bump $b\,\sin(\pi\tau)$ with $b \sim \mathcal N(0, (0.05\ \mathrm{m})^2)$, plus a little sensor noise (1 mm).

# %%
rng = np.random.default_rng(0)
n_demos = 8
segment = np.clip(np.searchsorted(ws, np.arange(N_r), side="right") - 1, 0, N_lambda - 2)
tau = (np.arange(N_r) - ws[segment]) / (ws[segment + 1] - ws[segment])
bumps = rng.normal(0.0, 0.05, size=(n_demos, N_lambda - 1, n_dof))   # b per demo, segment, DoF
demos = path + bumps[:, segment, :] * np.sin(np.pi * tau)[None, :, None]
demos = demos + rng.normal(0.0, 0.001, size=demos.shape)
V_demo = demonstration_variance(demos)                                 # (N_r, 3)
print("demos:", demos.shape, " largest demonstration variance per DoF [m²]:",
      np.round(V_demo.max(axis=0), 5))

# %%
t = trajectory.sample_times
fig, axes = plt.subplots(1, 2, figsize=(11, 3.5), layout="constrained")
for d in range(n_demos):
    axes[0].plot(t, demos[d, :, 0], color=DOF_COLORS[0], lw=0.7, alpha=0.5)
axes[0].plot(t, path[:, 0], color="k", lw=1.5, label="the GP's path (the bumps added to it)")
axes[0].plot(trajectory.times, trajectory.waypoints[:, 0], "ko")
axes[0].set(xlabel="time [s]", ylabel="x [m]", title=f"{n_demos} demonstrations, x DoF")
axes[0].legend(fontsize=8)
for k, name in enumerate(DOF_NAMES):
    axes[1].plot(t, V[:, k], color=DOF_COLORS[k], label=f"GP (eq. 8), {name}")
    axes[1].plot(t, V_demo[:, k], color=DOF_COLORS[k], ls="--", label=f"demos, {name}")
for tw in trajectory.times:
    axes[1].axvline(tw, color="0.8", lw=0.8, zorder=0)
axes[1].set(xlabel="time [s]", ylabel="variance [m²]",
            title="GP variance vs demonstration variance")
axes[1].legend(fontsize=7, ncols=2)
plt.show()
gp_share = V.max(axis=0) / sigma2_k                       # the same for x, y and z
assert np.allclose(gp_share, gp_share[0])                 # as the text below says
print("largest GP variance / σ_k² per DoF:", np.round(gp_share, 3),
      " largest demonstration variance per DoF [m²]:", np.round(V_demo.max(axis=0), 4))
peaks = np.array([V_demo[ws[j]:ws[j + 1]].max(axis=0) for j in range(N_lambda - 1)])
print("largest demonstration variance per segment (rows) and DoF (x, y, z) [m²], against the"
      f" bumps' variance 0.05² = {0.05**2:.4f}:")
print(np.round(peaks, 4))
assert peaks.min() < 0.05**2 < peaks.max()               # scattered on both sides of it
print("largest variance at the waypoints [m²]: GP", f"{V[ws].max():.1e},",
      f"demonstrations {V_demo[ws].max():.1e}")
assert V_demo[ws].max() < 0.01 * peaks.max()             # "nearly zero": below 1 % of a peak

# %% [markdown]
# Both are zero or nearly at the waypoints (printed above) and high between them, but they measure different things: the demonstration variance reflects how the movement *actually* varied — here the spread we gave the bumps, the same $0.05^2$ m² for every DoF and segment; the peaks printed above estimate it from 8 demonstrations, and scatter on both sides of it — while the GP variance is a prior built from a single path, scaled in each DoF by the spread of its positions ($\sigma_k^2$): the printed ratio to $\sigma_k^2$ is the same for x, y and z. **Use demonstrations when several recordings of the task exist; use the GP of eqs. 7–13 when there is only one trajectory, e.g. from a trajectory generator** — the case the paper targets.

# %% [markdown]
# A scenario file can take this route too: a hand's table may name a file of time-aligned demonstrations (`demonstrations = "FILE.csv"`, [Conventions](../docs/conventions.md#demonstrations)), and that hand's weights then come from their variance instead of the GP's; the hand still follows its waypoints. One shipped scenario does so; the cell lists, for each of its hands, the demonstrations its file holds.

# %%
from vmwbc import known_scenarios, load_scenario

for name in known_scenarios():
    for hand in load_scenario(name).hands:
        if hand.demonstrations is not None:
            n_demos, n_rows, _ = hand.demonstrations.paths.shape
            print(f"{name}: {hand.name}, {n_demos} demonstrations of {n_rows} instants each, "
                  f"{hand.demonstrations.times[0]:g} to {hand.demonstrations.times[-1]:g} s")

# %% [markdown]
# ## Explore: Fig. 1 under sliders
#
# Move the sliders: the number of waypoints $N_\lambda$ along one curve (2 s apart), $\alpha_l$ of eq. 13, $\beta$ and the clamp of eqs. 5–6. Each move rebuilds the trajectory, its variance and its weights and redraws Fig. 1 (nothing simulated: the time is matplotlib drawing the picture, printed under the cell). Watch the variance between waypoints collapse as $N_\lambda$ grows at $\alpha_l = 10$, and come back when $\alpha_l$ grows with it: $l_k = N_\lambda/\alpha_l$. The sliders need a live kernel; a saved notebook shows only this text and the time of the one redraw that drew them.

# %%
# NBVAL_IGNORE_OUTPUT
from vmwbc import fig1_sliders

sliders = fig1_sliders()
print(f"one redraw: {sliders.redraw_seconds:.1f} s wall")
sliders

# %% [markdown]
# ## Summary
#
# - The waypoints are the kernel centres $c_j = j$; each path sample is mapped to a real index $m^* \in [1, N_\lambda]$.
# - Per DoF, $\sigma_k^2$ is the sample variance of the path (eq. 12) and $l_k = N_\lambda/\alpha_l$ (eq. 13).
# - The posterior variance $K_{**} - K_* K^{-1} K_*^T$ (eq. 8) is zero at the waypoints (exactly in exact arithmetic, up to round-off in floating point) and rises between them; compute it by `solve` or Cholesky, never with an explicit inverse.
# - Eq. 5 scales by one maximum over all DoF and times, clamped at 0.99; eq. 6 gives weights $(1 - \bar V)/\beta$, from $0.01/\beta$ to $1/\beta$ — β divides.
# - With $\alpha_l = 10$, the variance between waypoints collapses beyond ten or so waypoints: the method as published suits few waypoints.
#
# **Next:** `02_variance_to_weights` — the mapping of eqs. 5–6 in depth: the role of $\beta$, the clamp, and normalising several tasks together.
