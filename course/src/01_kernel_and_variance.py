# ---
# jupyter:
#   jupytext:
#     formats: py:percent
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
# # Exercise 1 — The squared-exponential kernel and the GP variance
#
# *Lober, Padois, Sigaud (2015), §II-D, eqs. 7–13. Lesson: `notebooks/01_gaussian_process_variance`.*
#
# The paper gives each hand task a weight that follows the **variance** of its trajectory. That
# variance comes from a Gaussian process with one kernel on each waypoint: zero at the waypoints,
# high between them. In this exercise you write both pieces yourself:
#
# - **1a** the squared-exponential kernel of eq. 7;
# - **1b** the posterior variance of every path sample (eqs. 8–13).
#
# In a Gaussian process the **prior** variance is what is uncertain before anything is known:
# here the kernel's height $\sigma_k^2$, the same everywhere. The **posterior** variance is what
# is left once the waypoints are known (eq. 8): it is what the weights follow.
#
# Each answer cell ends with `answer = None`. Write your function, set `answer = your_function`,
# and run the grader cell below it: it says what is right, or the first thing that is wrong.
#
# The grader compares your results with the library's `vmwbc.method.variance`. It refuses the
# library's functions themselves, but a function of yours that only calls them would pass: it
# would teach you nothing, so write the formulas out.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

from vmwbc.course import grade_kernel, grade_variance
from vmwbc.method.trajectory import WaypointTrajectory

np.set_printoptions(precision=4, suppress=True)


# %% [markdown]
# ## 1a. The kernel (eq. 7)
#
# $$k_i(m) = \sigma_k^2 \exp\left(-\frac{(m - c_i)^2}{2 l_k^2}\right)$$
#
# One kernel sits on each centre $c_i$, $i = 1 \dots N_k$ ($N_k$ is the number of kernels).
# $\sigma_k^2$ is the kernel's height (its value at its centre) and $l_k$ its length scale (how
# far from the centre it falls off); the subscript $k$ is the paper's, for *kernel*. In 1b both
# come from the trajectory.
#
# Write `kernel(m, centers, sigma2, length)` that evaluates **every** input against **every**
# centre: for `m` of shape `(N,)` and `centers` of shape `(N_k,)` it returns the `(N, N_k)` array
# whose row `n` holds $k_1(m_n), \dots, k_{N_k}(m_n)$. One line with numpy broadcasting
# (`m[:, None] - centers[None, :]`) is enough.

# %% tags=["solution"]
def kernel(m, centers, sigma2, length):
    m = np.atleast_1d(np.asarray(m, dtype=float))
    centers = np.atleast_1d(np.asarray(centers, dtype=float))
    return sigma2 * np.exp(-((m[:, None] - centers[None, :]) ** 2) / (2.0 * length**2))


answer = kernel


# %% tags=["exercise"]
def kernel(m, centers, sigma2, length):
    # return the (N, N_k) array of k_i(m_n): one row per input, one column per centre
    ...


answer = None  # when your function is ready: answer = kernel

# %%
kernel_feedback = grade_kernel(answer)
kernel_feedback


# %% [markdown]
# ## 1b. The posterior variance (eqs. 8–13)
#
# The path is `path`, an `(N_r, D)` array: $N_r$ samples in time of $D$ DoF (degrees of freedom:
# here the hand's x, y, z). It goes through $N_\lambda$ waypoints, numbered $j = 1 \dots
# N_\lambda$ as in the paper; Python counts from 0, so `waypoint_samples[j - 1]` is the sample
# index of waypoint $j$ (on the trajectory drawn below, whose `waypoint_samples` are printed,
# the first is 0 and the last $N_r - 1$). One kernel sits on each waypoint
# ($N_k = N_\lambda$). For each DoF $d$:
#
# 1. the kernel centres are the waypoint numbers, $c_j = j$: `centers = np.arange(1, N_λ + 1)`;
# 2. each sample $i$ gets an input $m_i \in [1, N_\lambda]$, **piecewise linearly** so that the
#    sample of waypoint $j$ maps to $m = j$: `np.interp(np.arange(N_r), waypoint_samples, centers)`;
# 3. $\sigma_k^2$ is the sample variance of the path's positions of DoF $d$, with the $N_r - 1$
#    denominator (eq. 12), and $l_k = N_\lambda / \alpha_l$ with $\alpha_l = 10$ (eq. 13):
#    $\alpha_l$ is the paper's length-scale factor, the larger it is the narrower each kernel.
#    $l_k$ is counted in waypoint numbers, so it grows with $N_\lambda$ (the last cell shows
#    what that does);
# 4. $\mathrm{var}(m^*) = K_{**} - K_* K^{-1} K_*^T$ (eq. 8), with $K_{ij} = k_j(c_i)$ (eq. 9),
#    $K_* = [k_1(m^*) \dots k_{N_\lambda}(m^*)]$ (eq. 10) and $K_{**} = \sigma_k^2$ (eq. 11).
#
# Write `variance(path, waypoint_samples, alpha_l=10.0)` that returns the `(N_r, D)` variance (the
# grader also calls it with other α_l). Use your `kernel`. Two hints: all DoF share $c_j$ and
# $l_k$, so you can compute the variance of a *unit* kernel ($\sigma_k^2 = 1$) once and multiply by
# each DoF's $\sigma_k^2$; and never form $K^{-1}$: `np.linalg.solve(K, K_star.T)` gives
# $K^{-1} K_*^T$.

# %% tags=["solution"]
def variance(path, waypoint_samples, alpha_l=10.0):
    path = np.asarray(path, dtype=float)
    n_r = path.shape[0]
    n_lambda = len(waypoint_samples)
    centers = np.arange(1.0, n_lambda + 1.0)                    # c_j = j
    m = np.interp(np.arange(n_r), waypoint_samples, centers)     # each sample's input m*
    length = n_lambda / alpha_l                                  # eq. 13
    sigma2 = np.var(path, axis=0, ddof=1)                        # eq. 12, one per DoF
    gram = kernel(centers, centers, 1.0, length)                 # K of eq. 9, unit height
    k_star = kernel(m, centers, 1.0, length)                     # K_* of eq. 10, row per sample
    explained = np.sum(k_star * np.linalg.solve(gram, k_star.T).T, axis=1)
    unit = np.maximum(1.0 - explained, 0.0)                      # eq. 8 with K** = 1
    return unit[:, None] * sigma2[None, :]                       # times σ_k² (eq. 11)


answer = variance


# %% tags=["exercise"]
def variance(path, waypoint_samples, alpha_l=10.0):
    # return the (N_r, D) posterior variance of every sample and DoF
    ...


answer = None  # when your function is ready: answer = variance

# %%
variance_feedback = grade_variance(answer)
variance_feedback

# %% [markdown]
# ## What it looks like
#
# Once 1b passes, the cell below draws your variance along a trajectory shaped like the one of
# the paper's Fig. 1: four waypoints, 2 s apart (Fig. 1 gives no numbers: these waypoints are
# made up, and printed). Under the figure it prints, for each segment between two waypoints, the
# largest variance as a share of $\sigma_k^2$ and when it comes.

# %%
trajectory = WaypointTrajectory(
    np.array([[0.0, 0.0, 0.0], [0.1, 0.25, 0.1], [0.3, 0.15, 0.25], [0.45, 0.35, 0.05]]),
    np.array([0.0, 2.0, 4.0, 6.0]))
print("waypoints (x, y, z in m):", trajectory.waypoints.tolist(), "at t =",
      trajectory.times.tolist(), "s")
print("waypoint_samples:", trajectory.waypoint_samples.tolist(), "of N_r =",
      len(trajectory.path), "samples")
if variance_feedback.passed:
    V = answer(trajectory.path, trajectory.waypoint_samples)
    fig, ax = plt.subplots(figsize=(7, 3))
    for k, name in enumerate("xyz"):
        ax.plot(trajectory.sample_times, V[:, k], label=name)
    ax.plot(trajectory.times, np.zeros(4), "ko", label="waypoints")
    ax.set(xlabel="t [s]", ylabel="variance [m²]", title="Your GP variance")
    ax.legend()
    plt.show()
    share = V / np.var(trajectory.path, axis=0, ddof=1)    # the variance as a share of σ_k²
    print("at the waypoints, largest share:", np.abs(share[trajectory.waypoint_samples]).max())
    for start, end in zip(trajectory.waypoint_samples[:-1], trajectory.waypoint_samples[1:],
                          strict=True):
        peak = start + int(np.argmax(share[start:end, 0]))
        print(f"between t = {trajectory.sample_times[start]:.0f} s and "
              f"{trajectory.sample_times[end]:.0f} s: largest share {share[peak].round(3)} "
              f"(x, y, z) at t = {trajectory.sample_times[peak]:.2f} s")
else:
    print("Solve 1b above to see your variance here.")

# %% [markdown] tags=["exercise"]
# **To think about.** Your variance is zero at every waypoint. Why? Start from eq. 8 at a waypoint,
# where the input $m^*$ is a kernel centre $c_j$: what is $K_*$ then, compared with $K$? The
# solution notebook works it out, with a check on your kernel.

# %% [markdown] tags=["solution"]
# **Why zero at the waypoints.** At a waypoint the input is a centre, $m^* = c_j$, so $K_*$ is
# row $j$ of $K$ and $K_* K^{-1} K_*^T = K_{jj} = \sigma_k^2 = K_{**}$: eq. 8 subtracts the whole
# prior. The cell below checks both steps with your kernel of 1a at waypoint 2 (unit height).

# %% tags=["solution"]
if kernel_feedback.passed:
    centers = np.arange(1.0, 5.0)
    length = len(centers) / 10.0
    gram = kernel(centers, centers, 1.0, length)
    k_star = kernel(np.array([2.0]), centers, 1.0, length)
    print("K_* at m* = c_2 is row 2 of K:", np.allclose(k_star[0], gram[1]))
    print(f"K_* K⁻¹ K_*ᵀ = {(k_star @ np.linalg.solve(gram, k_star.T)).item():.6f} = K** = 1")
else:
    print("Solve 1a above to see why.")

# %% [markdown]
# **To think about.** $l_k = N_\lambda / \alpha_l$ grows with the number of waypoints, while the
# centres stay 1 apart. What happens to the variance between waypoints when there are many? The
# cell below counts more waypoints, evenly spread along the same path, and prints $l_k$ and the
# largest share of $\sigma_k^2$ your variance reaches.

# %%
if variance_feedback.passed:
    for n_lambda in (4, 6, 10, 20):
        samples = np.linspace(0, len(trajectory.path) - 1, n_lambda).round().astype(int)
        V_many = answer(trajectory.path, samples)
        largest = (V_many / np.var(trajectory.path, axis=0, ddof=1)).max()
        print(f"{n_lambda:2d} waypoints: l_k = {n_lambda / 10:.1f}, largest share {largest:.3g}")
else:
    print("Solve 1b above to see it.")
