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
# # Exercise 2 — From variance to weights
#
# *§II-C, eqs. 5–6. Lessons: `notebooks/01_gaussian_process_variance` §5,
# `notebooks/02_variance_to_weights`.*
#
# $\Upsilon$ is the paper's name for a task's trajectory; $V_\Upsilon$ is its variance (Exercise
# 1), one value per sample and DoF, and $\bar V_\Upsilon$ that variance scaled into $[0, 0.99]$
# by eq. 5 ($\bar\sigma^2_{\Upsilon_x}$ is its x entry). The scaled variance becomes the diagonal
# of the task's weight matrix:
#
# $$\bar V_\Upsilon = \min\left(\frac{V_\Upsilon}{\max(V_\Upsilon)},\ 0.99\right) \quad (5),
# \qquad W_i = \mathrm{diag}\left(\frac{1 - \bar\sigma^2_{\Upsilon_x}}{\beta},
# \frac{1 - \bar\sigma^2_{\Upsilon_y}}{\beta}, \frac{1 - \bar\sigma^2_{\Upsilon_z}}{\beta}\right)
# \quad (6)$$
#
# Three details decide whether your weights are right:
#
# - $\max(V_\Upsilon)$ is **one scalar**, the largest variance over all DoF and all times (not one
#   maximum per DoF);
# - the scaled variance is clamped at `max_scaled_variance` (0.99 in the paper), so no weight
#   reaches zero;
# - $\beta$ **divides** (the sentence after eq. 6 says the opposite; the formula and the balance
#   scenario agree on dividing, and the package follows them — see
#   [the conventions](../../docs/conventions.md#beta-divides)).
#
# And one trap: a trajectory that never varies has $\max(V_\Upsilon) = 0$. Nothing is uncertain
# then, so $\bar V = 0$: every weight is $1/\beta$, in the same shape as the variance (test for
# it, do not divide by zero).
#
# The grader compares your weights with the library's `vmwbc.method.weights.variance_to_weights`.
# It refuses that function itself, but a function of yours that only calls it would pass: it
# would teach you nothing, so write eqs. 5–6 out.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

from vmwbc.course import grade_weights
from vmwbc.method.trajectory import WaypointTrajectory

np.set_printoptions(precision=4, suppress=True)


# %% [markdown]
# ## Your function
#
# Write `weights(variance, beta, max_scaled_variance=0.99)`: it takes a variance of any shape
# (typically `(N_r, 3)`) and returns the weights, same shape. The grader calls it with several β
# and several clamps.

# %% tags=["solution"]
def weights(variance, beta, max_scaled_variance=0.99):
    variance = np.asarray(variance, dtype=float)
    largest = variance.max()                      # one scalar over all DoF and times (eq. 5)
    if largest == 0.0:                            # never varies: every weight at its maximum
        return np.full_like(variance, 1.0 / beta)
    scaled = np.minimum(variance / largest, max_scaled_variance)
    return (1.0 - scaled) / beta                  # eq. 6: β divides



answer = weights


# %% tags=["exercise"]
def weights(variance, beta, max_scaled_variance=0.99):
    # return the weights of eq. 6, the same shape as variance
    ...


answer = None  # when your function is ready: answer = weights

# %%
weights_feedback = grade_weights(answer)
weights_feedback

# %% [markdown]
# ## What it looks like
#
# On Exercise 1's trajectory (shaped like Fig. 1's, its waypoints made up), with β = 1. The
# variance given to your function is the library's, `trajectory.variance_profile`: the GP
# variance of eqs. 8–13 that Exercise 1 asks you to write. The cell prints each DoF's largest variance and smallest weight. Eq. 5
# scales every DoF by the one largest variance, so only the DoF that holds it reaches the clamp,
# a weight of $1 - 0.99 = 0.01$; the others, scaled by the same maximum, dip less.

# %%
trajectory = WaypointTrajectory(
    np.array([[0.0, 0.0, 0.0], [0.1, 0.25, 0.1], [0.3, 0.15, 0.25], [0.45, 0.35, 0.05]]),
    np.array([0.0, 2.0, 4.0, 6.0]))
if weights_feedback.passed:
    W = answer(trajectory.variance_profile, 1.0)
    fig, ax = plt.subplots(figsize=(7, 3))
    for k, name in enumerate("xyz"):
        ax.plot(trajectory.sample_times, W[:, k], label=name)
    ax.set(xlabel="t [s]", ylabel="weight", ylim=(0, 1.05), title="Your weights, β = 1")
    ax.legend()
    plt.show()
    print("largest variance per DoF (x, y, z):", trajectory.variance_profile.max(axis=0).round(5),
          "m²")
    print("smallest weight per DoF (x, y, z):", np.round(W.min(axis=0), 4))
else:
    print("Solve the exercise above to see your weights here.")
