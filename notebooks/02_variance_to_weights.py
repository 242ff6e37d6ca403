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
# # 02 — From variance to task weights
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §II-C (eqs. 5–6), §III (the 0.99 bound) and §III-A to §III-C (β, two hands).*
#
# Notebook 01 computed the **variance** of a trajectory through waypoints. This notebook turns that variance into the **weights** the whole-body controller uses, one per DoF and per instant. The recipe of §II-C has only two lines — a normalisation (eq. 5) and a linear map (eq. 6) — but each hides a choice that changes what the robot does:
#
# In this notebook you will:
#
# 1. normalise a variance profile by **one scalar** (eq. 5) and see why not one per DoF, nor one per instant;
# 2. see the role of the **0.99 clamp**: weights stay in $[(1 - 0.99)/\beta,\ 1/\beta]$, and why a weight of exactly 0 would make the task vanish;
# 3. meet the **maximum weight factor β** of eq. 6, and the contradiction between the formula and the sentence that follows it — **β divides**;
# 4. build the **static weights** of the paper's comparison, $W = I/\beta$;
# 5. compute the weights of **two hands with offset timings**, as in the scenarios of §III, normalised together.
#
# Every computed result is checked with an `assert` against `vmwbc`; what the authors' code did
# is not checked here but cited from [Conventions](../docs/conventions.md#authors-numbers).

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from vmwbc import (
    VarianceWeights,
    WaypointTrajectory,
    hand_tasks,
    load_posture,
    load_robot,
    load_scenario,
    variance_to_weights,
)
from vmwbc.studies.reproduce import FIG1_TIMES, FIG1_WAYPOINTS
from vmwbc.views.figures import DOF_COLORS, DOF_NAMES
from vmwbc.wbc.tasks import Regularization

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## 1. A variance profile
#
# We start from the trajectory of Fig. 1 (four waypoints, 2 s apart) used in notebook 01. `trajectory.variance_profile` is $V_\Upsilon$: one row per path sample (every 10 ms), one column per DoF, $\boldsymbol\sigma^2_\Upsilon(t) = [\sigma^2_{\Upsilon_x}(t), \sigma^2_{\Upsilon_y}(t), \sigma^2_{\Upsilon_z}(t)]$ in m². It is zero at the waypoints (eq. 8 with a kernel centred on each), up to round-off: below $10^{-12}$ of its maximum, as the cell below checks.

# %%
trajectory = WaypointTrajectory(FIG1_WAYPOINTS, FIG1_TIMES)
V = trajectory.variance_profile                 # V_Υ, (N_r, 3), m²
t = trajectory.sample_times
ws = trajectory.waypoint_samples                # sample index of each waypoint

assert np.all(V >= 0.0) and np.all(V[ws] <= 1e-12 * V.max())  # zero up to round-off
print("V_Υ:", V.shape, "(samples, DoF)")
print("largest variance per DoF [m²]:", V.max(axis=0))
print("variance at the waypoints below 1e-12 max(V_Υ):", bool(np.all(V[ws] <= 1e-12 * V.max())))

# %% [markdown]
# ## 2. Eq. 5: normalise by one scalar
#
# The weights should evolve in $[0, 1]$ (§II-C), so the variance is first rescaled into $[0, 1]$:
#
# $$\bar V_\Upsilon = \frac{V_\Upsilon}{\max(V_\Upsilon)}. \qquad (5)$$
#
# $\max(V_\Upsilon)$ is **one scalar**: the largest variance over all DoF and all times of the task (as the authors' code did, according to [Conventions](../docs/conventions.md#one-normaliser)). The paper adds that eq. 5 "also ensures that the DoF variances are scaled relative to one another": the DoF that varies most reaches 1, the others stay below in proportion.
#
# Dividing each DoF by *its own* maximum would lose exactly that: every DoF would reach 1 somewhere, and a DoF along which the hand hardly moves would become as free to deviate as the main direction of motion.

# %%
V_bar = V / V.max()                          # eq. 5: one scalar
V_bar_per_dof = V / V.max(axis=0)            # NOT eq. 5: one maximum per DoF

print("max(V_Υ) =", round(float(V.max()), 6), "m²")
print("largest V̄ per DoF, one scalar:       ", V_bar.max(axis=0))
print("largest V̄ per DoF, one max per DoF:  ", V_bar_per_dof.max(axis=0))
assert V_bar.max() == 1.0 and np.all(V_bar.max(axis=0)[1:] < 1.0)

# %% [markdown]
# **One scalar per task, not per instant.** A controller asks for the weights one instant at a time, so the variance it passes has 3 entries, $\boldsymbol\sigma^2_\Upsilon(t)$. `variance_to_weights(variance, normalizer=None)` divides by the maximum of *what it is given*: at a single instant that is the largest of the three DoF, which would then always get the smallest weight, whatever the instant (the cell prints four instants between the waypoints). The task's maximum must be passed as `normalizer`; `trajectory.weights(t)` does it (`normalizer=trajectory.max_variance`).

# %%
t_between = 0.5                                   # a quarter of the way to the second waypoint
sigma2_t = trajectory.variance(t_between)         # σ²_Υ(t), shape (3,)

right = variance_to_weights(sigma2_t, normalizer=trajectory.max_variance)
wrong = variance_to_weights(sigma2_t)         # normalised by this instant's own maximum
np.testing.assert_allclose(right, trajectory.weights(t_between))
print(f"σ²_Υ(t = {t_between} s) [m²]:", sigma2_t)
print("weights with the task's max (eq. 5):  ", right)
print("weights with this instant's max:      ", wrong)
assert trajectory.max_variance == V.max()
# normalised by the instant's own maximum, one DoF always hits the clamp
assert np.isclose(wrong.min(), 0.01) and right.min() > 0.4
for t_k in (1.0, 2.5, 3.0, 5.5):
    own = variance_to_weights(trajectory.variance(t_k))
    print(f"t = {t_k} s: with this instant's max {own}, with the task's max"
          f" {trajectory.weights(t_k)}")
    assert np.isclose(own.min(), 0.01) and np.argmin(own) == np.argmin(wrong)

# %% [markdown]
# ## 3. Eq. 6 and the 0.99 clamp
#
# Each DoF gets its own diagonal entry of the task weight matrix $W_i$, with the maximum weight factor $\beta$:
#
# $$W_i\big(\boldsymbol\sigma^2_\Upsilon(t)\big) = \mathrm{diag}\left(\frac{1 - \bar\sigma^2_{\Upsilon_x}(t)}{\beta},\ \frac{1 - \bar\sigma^2_{\Upsilon_y}(t)}{\beta},\ \frac{1 - \bar\sigma^2_{\Upsilon_z}(t)}{\beta}\right). \qquad (6)$$
#
# Where the scaled variance reaches 1, the weight would be 0. §II-C: "if the variance is too close to 1.0, the weight of the task becomes infinitesimal and the controller no longer executes it", so $\bar V_\Upsilon$ is bounded at 0.99 (§III: "a maximum allowable scaled variance of 0.99"). With the clamp,
#
# $$\frac{1 - 0.99}{\beta} \le W_{i,kk} \le \frac{1}{\beta}:$$
#
# $1/\beta$ at the waypoints (zero variance), $0.01/\beta$ where the variance is largest. Let us write eq. 6 by hand and compare with the library.

# %%
beta, clamp = 1.0, 0.99
W = (1.0 - np.minimum(V / V.max(), clamp)) / beta     # eqs. 5–6, the diagonal of W_i per sample

np.testing.assert_allclose(W, variance_to_weights(V, beta=beta, max_scaled_variance=clamp))
assert np.all(W >= (1.0 - clamp) / beta - 1e-15) and np.all(W <= 1.0 / beta)   # the bounds
np.testing.assert_allclose(W[ws], 1.0 / beta, rtol=0, atol=1e-12)             # 1/β at waypoints
print(f"weights in [{W.min():.4f}, {W.max():.4f}]")
print("weights at the waypoints:\n", W[ws])

# %% [markdown]
# The map is **monotonic**: more variance never gives more weight. On a grid of variances from 0 to $\max(V_\Upsilon)$, the weight decreases linearly until the scaled variance reaches the clamp, and then stays flat at $(1 - 0.99)/\beta$. The authors' later code used a clamp of 0.8 in its balance sequence ([Conventions](../docs/conventions.md#authors-numbers)); it is a parameter, `max_scaled_variance`.

# %%
grid = np.linspace(0.0, 1.0, 201) * V.max()           # variances from 0 to max(V_Υ)
fig, ax = plt.subplots(figsize=(6, 3))
for c in (0.99, 0.8):
    w = variance_to_weights(grid, normalizer=V.max(), max_scaled_variance=c)
    assert np.all(np.diff(w) <= 0.0)                  # monotonic decrease
    assert w[0] == 1.0 and np.isclose(w[-1], 1.0 - c)
    ax.plot(grid / V.max(), w, label=f"clamp {c}: $w \\in$ [{1 - c:.2f}, 1]")
ax.set(xlabel="scaled variance $V_\\Upsilon / \\max(V_\\Upsilon)$", ylabel="weight ($\\beta$ = 1)",
       title="Eq. 6 with the clamp: weights never reach 0")
ax.legend()
plt.show()

# %% [markdown]
# **Why a weight of exactly 0 would make the task vanish.** The controller (eq. 4, lesson 03b) picks its joint accelerations $\ddot q$ by minimising a weighted sum of task errors, $\sum_i w_i T_i + w_0 T_0$, where $T_0$ is a *regularisation* task with a tiny weight that asks for small unknowns (here $\ddot q$) so that the minimiser is unique. Take a one-dimensional toy version: a task asks $x = a$ with weight $w$, and $T_0$ asks $x = 0$ with $w_0 = 10^{-7}$ (the controller's weight on $\lVert\ddot q\rVert^2$). The minimiser of $\tfrac12 w (x - a)^2 + \tfrac12 w_0 x^2$ is
#
# $$x^* = \frac{w}{w + w_0}\, a.$$
#
# With $w = 0.01$ the task is still executed to within $10^{-5}$: alone in its direction, even a small weight wins against $T_0$. With $w = 0$, $x^* = 0$ whatever $a$: the task has disappeared from the problem, its error costs nothing however large it grows. Against a competing task of weight 1 asking $x = b$, the weight decides the compromise, $x^* = (w a + b)/(w + 1 + w_0)$: the small weight gives way, but it still pulls.

# %%
a, b = 1.0, 0.0
w0 = Regularization().qdd   # the controller's weight on ‖q̈‖², read from the package
print(f"w_0 = {w0:g}")
print("  w      alone: x*     against a task of weight 1: x*")
for w in (1.0, 0.01, 0.0):
    alone = w * a / (w + w0)
    against = (w * a + 1.0 * b) / (w + 1.0 + w0)
    print(f"{w:5.2f}   {alone:12.6f}   {against:12.6f}")
assert abs(0.01 * a / (0.01 + w0) - a) < 1e-5     # w = 0.01: still executed
assert 0.0 * a / (0.0 + w0) == 0.0                # w = 0: the task vanished

# %% [markdown]
# ## 4. The maximum weight factor β — β divides
#
# §II-C: "the factor β allows us to scale the overall importance of the task relative to the other tasks". Eq. 6 **divides** by β, so a larger β means a *smaller* weight: weights in $[0.01/\beta,\ 1/\beta]$.
#
# The sentence right after eq. 6 says the opposite: "assuming all tasks have a baseline weight of 1, $\beta < 1$ means the variable weight task is less important than the other tasks, while $\beta > 1$ the inverse." With the formula, $\beta = 0.5$ gives weights up to 2: *more* important than a baseline task of weight 1 — and outside the $[0, 1]$ range §II-C wanted.
#
# The balance scenario settles it. §III-C runs the right hand with $\beta = 10$, and §IV-C speaks of "the ZMP balancing being 10x more important than the right hand task" (the centre of pressure, CoP, is the point of the ground through which the contact forces act; the ZMP, zero moment point, is the paper's name for it; lesson 03a defines both): with the balance task at weight 1, that is the formula, $1/\beta = 0.1$. The authors' controller code also divided by β ([Conventions](../docs/conventions.md#beta-divides)). **`vmwbc` implements the formula**, and the sentence is read as a slip.

# %%
balance_weight = 1.0                     # the baseline weight of the other tasks (§II-C)
print("  β    weights (formula, eq. 6)   balance / hand at a waypoint")
for b_ in (0.5, 1.0, 10.0):
    w = variance_to_weights(V, beta=b_)
    print(f"{b_:4.1f}   [{w.min():.4f}, {w.max():.4f}]          {balance_weight / w.max():5.1f}")

w_half = variance_to_weights(np.zeros(3), beta=0.5)
assert np.all(w_half == 2.0) and np.all(w_half > balance_weight)   # β < 1: MORE important (formula)
w_ten = variance_to_weights(np.zeros(3), beta=10.0)
np.testing.assert_allclose(balance_weight / w_ten, 10.0)           # β = 10: balance 10× (§IV-C)

# %% [markdown]
# What this means for a conflict. Back to the toy problem: the hand asks $x = 1$ with weight $w_h$, balance asks $x = 0$ with weight 1. The compromise is $x^* = w_h/(w_h + 1)$, the fraction of its way the hand gets. With the formula, $w_h = 1/\beta$; if β multiplied instead (the sentence's reading), $w_h = \beta$:

# %%
print("  β    hand's share, formula w = 1/β    sentence's reading w = β")
for b_ in (0.5, 1.0, 10.0):
    w_formula, w_sentence = 1.0 / b_, b_
    share_formula, share_sentence = w_formula / (w_formula + 1), w_sentence / (w_sentence + 1)
    print(f"{b_:4.1f}   {share_formula:14.3f}   {share_sentence:24.3f}")
assert np.isclose((1 / 10) / (1 / 10 + 1), 1 / 11)   # β = 10: the hand gets 1/11 of its way

# %% [markdown]
# With $\beta = 10$ the formula lets balancing win ten to one, as §IV-C's sentence says. The sentence's reading would let the hand win ten to one — the opposite of the experiment.
#
# ## 5. Static weights: $W = I/\beta$
#
# The paper compares every scenario run "with both static and variable task weights" (§III). The static weights are the *same* task with its variance forced to zero ([Conventions](../docs/conventions.md#static-weights)): $\bar V_\Upsilon = 0$ in eq. 6, so $W = I/\beta$ at every instant — the weight the variable task has only at its waypoints (and after its last one). `VarianceWeights(trajectory, beta, variable=False)` gives them.

# %%
variable = VarianceWeights(trajectory, beta=1.0)
static = VarianceWeights(trajectory, beta=1.0, variable=False)
t_check = np.linspace(0.0, 6.0, 13)
W_var = np.array([variable(tc) for tc in t_check])
W_sta = np.array([static(tc) for tc in t_check])

np.testing.assert_array_equal(W_sta, 1.0)                                   # I/β with β = 1
np.testing.assert_array_equal(VarianceWeights(trajectory, 10.0, variable=False)(1.0), 0.1)
np.testing.assert_allclose(W_var, trajectory.weights(t_check))
assert np.all(W_var <= W_sta)             # variable weights are never above the static ones
print("t [s]:      ", t_check)
print("variable, x:", W_var[:, 0])
print("static, x:  ", W_sta[:, 0])

# %% [markdown]
# Variable weights are never above the static ones: variance modulation only ever *lowers* a task's priority, between its waypoints, and gives it back in full at them.
#
# ## 6. Two hands, normalised together
#
# In the scenarios of §III-A and §III-B two hand tasks run together. Eq. 5's scalar is then taken over **both hands** ([Conventions](../docs/conventions.md#one-normaliser): the authors' code used one maximum across the two), so that the hands' weights are scaled relative to one another just as the DoF of one hand are. `hand_tasks` (in `vmwbc.runs.stack`, where every run builds its tasks) does this when the scenario says `shared_normalizer = true`.
#
# First a clean example of why it matters. Two hands leave at the same time through a middle waypoint, one travelling 10 cm, the other 30 cm. Variance scales with the square of the distance (σ_k², eq. 12), so the short movement has a ninth of the long one's variance.

# %%
times = np.array([0.0, 3.0, 6.0])
short = WaypointTrajectory(np.array([[0, 0, 0], [0.05, 0, 0], [0.10, 0, 0]]), times)
long_ = WaypointTrajectory(np.array([[0, 0, 0], [0.15, 0, 0], [0.30, 0, 0]]), times)
shared = max(short.max_variance, long_.max_variance)

own_short = short.weights(short.sample_times)                       # normalised by its own max
shared_short = short.weights(short.sample_times, normalizer=shared)  # one scalar for both
print(f"max variance: short {short.max_variance:.3e} m², long {long_.max_variance:.3e} m²,"
      f" ratio {long_.max_variance / short.max_variance:.2f}")
print("smallest x weight of the short hand, own maximum:   ", round(own_short[:, 0].min(), 4))
print("smallest x weight of the short hand, shared maximum:", round(shared_short[:, 0].min(), 4))
np.testing.assert_allclose(long_.max_variance / short.max_variance, 9.0)
assert np.isclose(own_short[:, 0].min(), 0.01) and shared_short[:, 0].min() > 0.85

# %% [markdown]
# Normalised alone, the 10 cm movement would become as free to deviate as the 30 cm one (weight down to 0.01). Normalised together, it keeps most of its weight: it has less room to vary, so it gives way less.
#
# ### The scenarios
#
# Now the scenarios' own hand tasks. A scenario's hand trajectory starts at the hand's position in the standing posture and passes through the waypoints of its file (`data/scenarios/*.toml`). The cell prints each trajectory's waypoints (the files say why they were chosen) and their times; the checks that follow hold whatever the positions are. In the workspace violation each hand's middle waypoint *is* its goal, so its second segment is a hold, yet its weights dip there too (printed last): eq. 8 never uses the positions, only the waypoints' indices (lesson 01, section 4), and lesson 05 looks at what this does in a run.

# %%
robot = load_robot()
q0 = robot.standing_configuration(load_posture())
scenarios = {name: load_scenario(name) for name in
             ("constrained_configuration", "workspace_violation", "balance_perturbation")}
tasks = {name: hand_tasks(sc, robot, q0, "variable") for name, sc in scenarios.items()}

for name, sc in scenarios.items():
    print(f"{sc.title}: shared normaliser {sc.shared_normalizer}, clamp {sc.max_scaled_variance}")
    for task in tasks[name]:
        tr = task.trajectory
        print(f"    {task.name:10s} β = {task.weighting.beta:4.1f}, waypoint times {tr.times} s,"
              f" waypoints (x, y, z) [m]: {np.round(tr.waypoints, 2).tolist()}")
for task in tasks["workspace_violation"]:
    tr = task.trajectory
    hold = tr.sample_times >= tr.times[1]
    print(f"workspace violation, {task.name}: from its middle waypoint on the reference moves"
          f" {np.ptp(tr.path[hold], axis=0).max() * 1000:.1f} mm, and its y weight falls to"
          f" {task.weights(tr.sample_times[hold])[:, 1].min():.3f}")

# %% [markdown]
# In both two-hand scenarios the two `VarianceWeights` share one normaliser, the larger of the two hands' maxima. The hand with the larger maximum reaches the clamp somewhere; the other is scaled against it, and reaches the clamp 0.99 only if its own maximum is at least 0.99 times the first's, within 1 % of it (as for two mirror-image movements):

# %%
for name in ("constrained_configuration", "workspace_violation"):
    left, right = tasks[name]
    maximum = max(left.trajectory.max_variance, right.trajectory.max_variance)
    assert left.weighting.normalizer == right.weighting.normalizer == maximum
    smallest = [task.weights(task.trajectory.sample_times).min() for task in (left, right)]
    assert np.isclose(min(smallest), 0.01) and max(smallest) >= 0.01
    ratio = min(left.trajectory.max_variance, right.trajectory.max_variance) / maximum
    print(f"{name}: one normaliser for both hands: max over both hands' variances;"
          f" smaller maximum / larger = {ratio:.3f}; smallest weight: left {smallest[0]:.3f},"
          f" right {smallest[1]:.3f}")

# %% [markdown]
# **Offset timings.** In §III-A the left hand lasts 6.4 s and the right 6.1 s, "through waypoints at the beginning, middle and end of the movements". §IV-A credits the offset with solving the constrained configuration: "the right hand task weight increases approximately 0.25 s prior to the left hand weight, forcing the robot to dedicate more DoF to its execution". The paper does not publish its waypoints: ours are in `data/scenarios/constrained_configuration.toml`, whose comments give the reasons for each choice ([Conventions](../docs/conventions.md#designs)), and the cell after the plot reads the waypoint times from it and says when each hand's weight returns to $1/\beta$. The plot shows the three DoF of both hands (left hand solid, right hand dashed); the grey dotted lines mark the left hand's waypoint times, the dash-dotted the right hand's.

# %%
name = "constrained_configuration"
left, right = tasks[name]
t_plot = np.linspace(0.0, scenarios[name].duration, 741)
fig, axes = plt.subplots(1, 3, figsize=(12, 3), sharey=True, layout="constrained")
for k, ax in enumerate(axes):
    for task, style in ((left, "-"), (right, "--")):
        ax.plot(t_plot, task.weights(t_plot)[:, k], style, color=DOF_COLORS[k], label=task.name)
        for tw in task.trajectory.times:
            ax.axvline(tw, color="0.6", lw=0.8, ls=":" if style == "-" else "-.")
    ax.set(title=f"{DOF_NAMES[k]} weight", xlabel="time [s]")
    ax.legend(fontsize=8, loc="lower right")
axes[0].set_ylabel("weight (β = 1)")
fig.suptitle(scenarios[name].title + ": variable weights of the two hands")
plt.show()

# %% [markdown]
# What the plot shows, and the cell below checks:
#
# - both hands' weights are $1/\beta = 1$ at each of their own waypoints; in between, each DoF dips as far as its variance goes, so a DoF in which the hand's positions hardly spread stays near 1 (the cell below prints each DoF's smallest weight);
# - the right hand's trajectory ends first (§III-A: 6.1 s against 6.4 s), so at its goal its weight is back to 1 while the left hand is still in its last segment, with a weight below 1 (the cell below prints both hands' waypoint times, and the left hand's weight at the right's goal);
# - after its last waypoint each trajectory is at rest, its variance zero again, and the weights stay at $1/\beta$ ([Conventions](../docs/conventions.md#reached): the static equilibrium comes back).

# %%
for task in (left, right):
    np.testing.assert_allclose(task.weights(task.trajectory.times), 1.0 / task.weighting.beta,
                               rtol=0, atol=1e-12)
    w = task.weights(t_plot)
    beta_ = task.weighting.beta
    assert np.all(w >= 0.01 / beta_ - 1e-15) and np.all(w <= 1.0 / beta_)
t_right_goal = right.trajectory.end_time
assert t_right_goal < left.trajectory.end_time
assert np.allclose(right.weights(t_right_goal), 1.0, rtol=0, atol=1e-12)
assert np.any(left.weights(t_right_goal) < 1.0 - 1e-6)
np.testing.assert_allclose(left.weights(left.trajectory.end_time + 0.5), 1.0, rtol=0, atol=1e-12)
lead = left.trajectory.end_time - t_right_goal
middle = right.trajectory.times[1] - left.trajectory.times[1]
for task in (left, right):
    print(f"{task.name}: smallest weight per DoF (x, y, z)", task.weights(t_plot).min(axis=0))
print(f"left_hand's weight per DoF at the right hand's goal, {t_right_goal:g} s:",
      np.round(left.weights(t_right_goal), 4))
paper_lead = 0.25                        # §IV-A: "approximately 0.25 s prior"
assert (left.trajectory.end_time, t_right_goal) == (6.4, 6.1)   # the durations of §III-A
wv_left, wv_right = tasks["workspace_violation"]   # §III-B, the text under this cell
assert wv_left.trajectory.times[1] == wv_right.trajectory.times[1]
assert np.isclose(abs(wv_left.trajectory.end_time - wv_right.trajectory.end_time), 0.1)
offsets = sorted((lead, abs(middle)))
display(Markdown(
    f"The left hand passes its waypoints at {left.trajectory.times.tolist()} s, the right at "
    f"{right.trajectory.times.tolist()} s. The right hand's weight returns to 1/β at its goal "
    f"{lead:.2f} s before the left's, at {t_right_goal:g} s; its middle waypoint comes "
    f"{abs(middle):.2f} s {'after' if middle > 0 else 'before'} the left's. The paper's "
    f"\"approximately {paper_lead} s\" is "
    + (f"between these two offsets of ours ({offsets[0]:.2f} and {offsets[1]:.2f} s): the paper "
       "publishes neither its waypoint times nor the instant its lead refers to; our file keeps "
       f"its durations, {left.trajectory.end_time:g} s and {t_right_goal:g} s, which fix the "
       "lead at the goals."
       if offsets[0] < paper_lead < offsets[1] else
       f"not one of our offsets ({offsets[0]:.2f} and {offsets[1]:.2f} s).")))

# %% [markdown]
# In §III-B (workspace violation) the offset is smaller, and only at the ends: the middle waypoints, which are the goals, coincide in time, and the holds at the goals end 0.1 s apart (the waypoint times printed in "The scenarios" above). There a hand that reaches within 3 cm of its goal is deactivated, its weight set to 0 (§III-B) — the one place where a weight *is* 0, on purpose, because the task is over (`HandPositionTask.deactivate`).
#
# ### β = 10 in the balance scenario
#
# §III-C runs one right hand task with $\beta = 10$ beside balancing: a task that keeps the centre of pressure (CoP) of the contact forces where it started, which the paper calls ZMP balancing (lesson 03a defines both). The paper gives no value for balancing's weight; the package gives it 1, printed below ([Conventions](../docs/conventions.md#balance)). The hand's variable weights lie in $[0.001, 0.1]$, its static ones are $0.1$: balancing is at least ten times as important at every instant.

# %%
sc = scenarios["balance_perturbation"]
(hand,) = tasks["balance_perturbation"]
static_hand = hand_tasks(sc, robot, q0, "static")[0]
w = hand.weights(t_plot[t_plot <= sc.duration])
assert hand.weighting.beta == 10.0 and not sc.shared_normalizer
assert np.all(w >= 0.001 - 1e-15) and np.all(w <= 0.1) and np.isclose(w.min(), 0.001)
np.testing.assert_allclose(static_hand.weights(4.3), 0.1)
print(f"hand weights in [{w.min():.4f}, {w.max():.4f}], static {static_hand.weights(4.3)[0]:.1f};"
      f" CoP balancing weight {sc.balance.cop_weight:.1f}")

# %% [markdown]
# ## Explore: the weights under sliders
#
# The same Fig. 1 as lesson 01, now to watch the weights: $\beta$ scales them all ($1/\beta$ at the waypoints), the clamp sets their floor $(1 - \text{clamp})/\beta$, and with many waypoints at $\alpha_l = 10$ the variance between waypoints collapses: the weights then dip to the clamp only in the first and last segments, whose variance is the trajectory's largest, the one eq. 5 divides by; in the segments inside the variance stays far below it, and the weights dip much less (lesson 01, section 7). Nothing is simulated; the time of a redraw is printed under the cell. The sliders need a live kernel; a saved notebook shows only this text and the time of the one redraw that drew them.

# %%
# NBVAL_IGNORE_OUTPUT
from vmwbc import fig1_sliders

sliders = fig1_sliders()
print(f"one redraw: {sliders.redraw_seconds:.1f} s wall")
sliders

# %% [markdown]
# ## Summary
#
# - **Eq. 5 divides by one scalar**: the largest variance over all DoF and all times of the task — and across both hands in a two-hand scenario — so DoF and hands stay scaled relative to one another. At a single instant, pass the task's maximum as `normalizer`.
# - **Eq. 6** gives one weight per DoF, $(1 - \bar\sigma^2)/\beta$; the weight decreases monotonically with the variance and equals $1/\beta$ at the waypoints.
# - **The 0.99 clamp** keeps the weights in $[(1 - 0.99)/\beta,\ 1/\beta]$. A weight of 0 would remove the task from the QP; a small weight still executes it when nothing opposes it, and lets it give way when something does.
# - **β divides**: the formula (and §IV-C's "balance 10× more important", said of §III-C's β = 10) contradicts the sentence after eq. 6; `vmwbc` implements the formula.
# - **Static weights** are the same map with zero variance, $W = I/\beta$; variable weights are never above them.
# - **Two hands with offset timings** peak at different instants: the right hand's weight returns to full slightly before the left's.
#
# **Next:** `03a_floating_base_and_contacts`, the constraints of the whole-body QP of eq. 4, then `03b_tasks_weights_and_the_qp`, where these weights enter its cost, once, as $W$ (not $W^2$).
