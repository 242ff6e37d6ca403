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
# # Exercise 6 — The effect of β
#
# *§II-C, eq. 6; §III-C (the balance perturbation, β = 10.0) and §IV-C ("the ZMP balancing being
# 10x more important than the right hand task"). Lesson: `notebooks/02_variance_to_weights`.*
#
# (The ZMP, zero-moment point, is the point of the ground about which the contact forces have no
# tipping moment; on flat ground it is the CoP, the centre of pressure: where the soles' net
# normal force acts. Balancing keeps it inside the soles' outline.)
#
# β, the *maximum weight factor*, enters a task's whole weight profile through eq. 6, which you
# wrote in Exercise 2 from the scaled variance $\bar V$ of eq. 5. Here you find what it does,
# first to the weights, then to the compromise between two tasks that disagree.
#
# The graders check your functions against the library's own formulas. They refuse those
# functions themselves, but a function of yours that only calls them would pass and teach you
# nothing.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

from vmwbc.course import grade_trade_off, grade_weight_bounds
from vmwbc.method.weights import variance_to_weights
from vmwbc.runs.scenario import load_scenario

np.set_printoptions(precision=4, suppress=True)


# %% [markdown]
# ## 6a. The range of the weights
#
# The scaled variance $\bar V$ lies in $[0, c]$, with the clamp $c = 0.99$ of §II-C. Write
# `weight_bounds(beta, max_scaled_variance=0.99)` that returns `(smallest, largest)`: the range of
# a task's weight for that β.

# %% tags=["solution"]
def weight_bounds(beta, max_scaled_variance=0.99):
    return (1.0 - max_scaled_variance) / beta, 1.0 / beta


answer = weight_bounds


# %% tags=["exercise"]
def weight_bounds(beta, max_scaled_variance=0.99):
    # return (smallest weight, largest weight) of eq. 6
    ...


answer = None  # when your function is ready: answer = weight_bounds

# %%
grade_weight_bounds(answer)


# %% [markdown]
# ## 6b. A conflict in one DoF
#
# Reduce the whole-body QP to one unknown $x$ (say, the hand's lateral position) and two tasks
# that disagree: the hand wants $x = a$, with weight $1/\beta$ (a waypoint: zero variance), and
# balance wants $x = b$, with weight $w_b$. The QP's answer is the weighted least-squares
# compromise
#
# $$x^* = \arg\min_x\ \tfrac{1}{\beta}(x - a)^2 + w_b\,(x - b)^2 .$$
#
# Write `trade_off(beta, hand_target, balance_target, balance_weight=1.0)` that returns $x^*$.
# Solve it as the QP does, as a least-squares problem: stack the two tasks' rows $A x = t$ with
# $A = [1; 1]$, $t = [a; b]$, scale each row by the **square root** of its weight (so that the
# squared residuals are weighted by $w$ once), and solve it, for example with `np.linalg.lstsq`
# (a closed form is fine too).
#
# The grader also speaks of the hand's **share** of the conflict: how far $x^*$ gets from
# balance's target toward the hand's, $s = (x^* - b)/(a - b)$ (0: balance wins, 1: the hand wins).

# %% tags=["solution"]
def trade_off(beta, hand_target, balance_target, balance_weight=1.0):
    w = np.array([1.0 / beta, balance_weight])       # the hand's weight: 1/β
    rows = np.array([[1.0], [1.0]])                  # A: both tasks act on x
    targets = np.array([hand_target, balance_target])
    root = np.sqrt(w)                                # rows scaled by √w: residuals weighted by w
    x, *_ = np.linalg.lstsq(root[:, None] * rows, root * targets, rcond=None)
    return float(x[0])


answer = trade_off


# %% tags=["exercise"]
def trade_off(beta, hand_target, balance_target, balance_weight=1.0):
    # return the compromise x* of the two tasks
    ...


answer = None  # when your function is ready: answer = trade_off

# %%
trade_off_feedback = grade_trade_off(answer)
trade_off_feedback

# %% [markdown]
# ## 6c. Analysis
#
# Once 6b passes, the cell below tabulates the hand's share with the numbers of the
# paper's balance perturbation (§III-C, the scenario `data/scenarios/balance_perturbation.toml`):
# the hand's β varies, balance's weight $w_b$ is the weight the package gives its CoP
# balancing task in that scenario, printed first (the paper gives none, see
# [the conventions](../../docs/conventions.md#balance)). It also tabulates the share when the
# hand's variance is at its highest, its weight at the floor you found in 6a, and draws the
# share at a waypoint against β.

# %%
betas = np.array([0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 100.0])
cop_weight = load_scenario("balance_perturbation").balance.cop_weight
print(f"w_b, the CoP balancing weight of balance_perturbation.toml: {cop_weight:g}")


def hand_share(beta):
    """The hand's share s for a = 1, b = 0 (there x* is s), as a plain number: `.item()` also
    unwraps a 1-element array such as `np.linalg.lstsq(...)[0]`."""
    return np.asarray(answer(beta, 1.0, 0.0, cop_weight), dtype=float).item()


def peak_weight(beta):
    """The hand's weight where its variance peaks, from the library's eq. 6 (of the variances
    [1, 0] the first is the largest)."""
    return float(variance_to_weights(np.array([1.0, 0.0]), beta)[0])


if trade_off_feedback.passed:
    shares = np.array([hand_share(b) for b in betas])
    # a hand weight w is the weight 1/β' of β' = 1/w
    floor_shares = np.array([hand_share(1.0 / peak_weight(b)) for b in betas])
    print("     β   at a waypoint: weight  share   at the variance's peak: weight  share")
    for beta, share, floor_share in zip(betas, shares, floor_shares, strict=True):
        print(f"{beta:6.1f}   {1 / beta:22.3f}  {share:.3f}   {peak_weight(beta):31.5f}  "
              f"{floor_share:.4f}")
    fig, ax = plt.subplots(figsize=(6, 3))
    grid = np.geomspace(0.05, 200.0, 100)
    ax.semilogx(grid, [hand_share(b) for b in grid])
    ax.semilogx(betas, shares, "ko")
    ax.set(xlabel="β", ylabel="hand's share of the conflict", ylim=(0, 1))
    plt.show()
else:
    print("Solve 6b above to see the analysis.")

# %% [markdown] tags=["solution"]
# **What it says.** The share is $1/(1 + \beta w_b)$: at β = 1 the two tasks split the conflict
# evenly (0.500); at β = 10, the balance perturbation's value, balance's weight is ten times the
# hand's (1 against 0.100) and the hand gets only 1/11 of the conflict (0.091). β *divides*: the
# larger it is, the less the task matters. Variable weights then act on top of this: where the
# variance peaks the hand's weight falls a further factor of 100 (the clamp 0.99), to
# $0.01/\beta$. Its share falls less, to $1/(1 + 100\,\beta w_b)$: by a factor of 10 at
# β = 0.1 (0.909 to 0.0909), about 50 at β = 1 (0.500 to 0.0099), and nearer 100 the larger
# $\beta w_b$ (at β = 10, 0.091 to 0.0010; the table's last column).

# %% [markdown]
# **To think about.** The sentence after eq. 6 says "β < 1 means the variable weight task is less
# important"; Exercise 2 told you the package follows the formula instead. Which rows of your
# table show which reading is right, and by how much does the hand's share change between them?
