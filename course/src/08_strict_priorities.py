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
# # Exercise 8 — Strict priorities: the two-level cascade
#
# *§II-A, footnote 1 (strict hierarchies, ref. [4]: Escande, Mansard, Wieber, "Hierarchical
# quadratic programming", IJRR 2014). Lesson: `notebooks/07_beyond_the_paper` §4; the package's
# strict priorities in `docs/conventions.md` ("Strict priorities") and `vmwbc/wbc/cascade.py`.*
#
# Eq. 4 *weights* its tasks: a hand with a large enough weight can always buy a little of the
# balance off. A **strict hierarchy** solves the tasks level by level instead: the first level
# (balance) does the best it can, and every level below (the hands) does its best *among the
# solutions that keep the first level at its optimum*. No weight below can move the level above.
# The package's strict controller (`vmwbc run SCENARIO --weights strict`) is such a cascade, one
# QP per level, with balance above the hands. Here you write a cascade of two levels on a toy
# with two degrees of freedom.

# %%
# %matplotlib inline
import cvxpy as cp
import matplotlib.pyplot as plt
import numpy as np

from vmwbc.course import grade_cascade, grade_prediction
from vmwbc.course.priorities import TOY

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## The toy
#
# A body stands on one foot. Its two DoF are $x = (s, a)$: $s$ the torso's forward shift and
# $a$ the arm's extension, both in metres. The arm carries some of the mass, so the centre of
# mass (CoM) is at $c = s + 0.3\,a$; the hand is at $h = s + a$. In the package's words:
#
# - **level 0, the hard constraints:** the arm's joint limit, $C x \le d$;
# - **level 1, balance:** the CoM over the centre of the foot, $A_1 x = b_1$;
# - **level 2, the hand and the posture:** the hand at its goal and the arm at home ($a = 0$),
#   $A_2 x = b_2$, each row with its weight $w_2$ (the posture's is small, as in eq. 4, and
#   shares the hand's level as in the package's default hierarchy).
#
# The cell below prints the toy's matrices and draws it at $x = 0$.

# %%
for name in ("A1", "b1", "A2", "b2", "w2", "C", "d"):
    print(f"{name} = {getattr(TOY, name).tolist()}")
FOOT = 0.1   # the foot's half-length (m): a CoM farther than this from its centre tips the body


def draw(ax, x, title):
    """The toy at x = (s, a): the foot, the body, the arm, the CoM and the hand's goal."""
    s, a = x
    ax.plot([-FOOT, FOOT], [0.0, 0.0], "k", lw=6)                          # the foot
    ax.plot([0.0, s, s], [0.0, 0.8, 1.4], "C0", lw=4)                      # leg and torso
    ax.plot([s, s + a], [1.2, 1.2], "C1", lw=3, marker="o", markevery=[1])  # the arm, the hand
    ax.plot(TOY.A1[0] @ x, 0.9, "kX", ms=10, label="CoM")
    ax.plot(TOY.b2[0], 1.2, "g*", ms=14, label="the hand's goal")
    ax.axvline(0.0, color="0.7", lw=0.8)
    ax.set(title=title, xlim=(-0.5, 0.8), ylim=(-0.1, 1.6), aspect="equal", xlabel="m")


fig, ax = plt.subplots(figsize=(4, 4))
draw(ax, np.zeros(2), "x = 0")
ax.legend(loc="lower right", fontsize=8)
plt.show()

# %% [markdown]
# ## 8a. The cascade
#
# Write `cascade(A1, b1, A2, b2, w2, C, d)` that returns $x^*$ (shape `(2,)`), in two solves:
#
# 1. **Level 1:** $x_1 = \arg\min_x \lVert A_1 x - b_1\rVert^2$ subject to $C x \le d$. Its
#    optimum is its residual $r_1^* = A_1 x_1 - b_1$ (zero when balance can be met).
# 2. **Level 2:** $x^* = \arg\min_x (A_2 x - b_2)^T W_2 (A_2 x - b_2)$, $W_2 =
#    \mathrm{diag}(w_2)$, subject to $C x \le d$ **and** $A_1 x - b_1 = r_1^*$: level 1 kept at
#    its optimum as an *equality*.
#
# The inequality is a hard constraint: it holds at both levels. The weights enter once, as in
# exercise 6b: as least squares, level 2's rows are scaled by $\sqrt{w_2}$.
#
# Two ways: two cvxpy problems (`cp.Variable(2)`, `cp.Minimize(cp.sum_squares(...))`, the
# constraints in a list), or numpy. Without the inequality the numpy way is the null-space
# projection of lesson 07: $x_1 = A_1^+ b_1$, $N_1 = I - A_1^+ A_1$, then level 2 moves $x_1$
# only along $N_1$. Hint for cvxpy: $A_1 x - b_1 = r_1^*$ is the same as $A_1 x = A_1 x_1$, and
# that form stays consistent when $A_1$ is rank-deficient and $x_1$ is a solver's answer, exact
# only to the solver's tolerance.
#
# The library has a reference, `vmwbc.course.priorities.reference_cascade`: the grader refuses
# that function itself, but a function of yours that only calls it would pass and would teach
# you nothing, so write the two solves out.

# %% tags=["solution"]
def cascade(A1, b1, A2, b2, w2, C, d):
    x = cp.Variable(2)
    hard = [C @ x <= d]                                   # level 0: at every level
    cp.Problem(cp.Minimize(cp.sum_squares(A1 @ x - b1)), hard).solve()
    kept = A1 @ x == A1 @ x.value                         # level 1's optimum: A1 x − b1 = r1*
    root = np.sqrt(w2)                                    # W2 = diag(w2), entering once
    cp.Problem(cp.Minimize(cp.sum_squares(cp.multiply(root, A2 @ x - b2))), [*hard, kept]).solve()
    return x.value


answer = cascade


# %% tags=["exercise"]
def cascade(A1, b1, A2, b2, w2, C, d):
    # level 1 under C x <= d, then level 2 under C x <= d with level 1's optimum kept
    ...


answer = None  # when your function is ready: answer = cascade

# %%
cascade_feedback = grade_cascade(answer)
cascade_feedback

# %% [markdown]
# ## 8b. Balance above the hand
#
# Once 8a passes, the cell below solves the toy with your cascade and draws it. It then compares
# the cascade with eq. 4's weighting of the same tasks, one QP whose cost is the balance error
# (weight 1) plus the hand's and the posture's, the hand's weight growing: where is the CoM?

# %%
def weighted_sum(hand_weight):
    """Eq. 4 on the toy: one QP, balance (weight 1) + hand (hand_weight) + posture."""
    x = cp.Variable(2)
    weights = np.array([hand_weight, TOY.w2[1]])
    cost = cp.sum_squares(TOY.A1 @ x - TOY.b1) + cp.sum_squares(
        cp.multiply(np.sqrt(weights), TOY.A2 @ x - TOY.b2))
    cp.Problem(cp.Minimize(cost), [TOY.C @ x <= TOY.d]).solve()
    return x.value


def com(x):
    """The CoM's offset from the foot's centre (m), rounded so that −1e-17 prints as 0."""
    return np.round(TOY.A1[0] @ x, 6) + 0.0


def toy_cascade(w2):
    return np.asarray(answer(TOY.A1, TOY.b1, TOY.A2, TOY.b2, np.asarray(w2, dtype=float), TOY.C,
                             TOY.d), dtype=float)


if cascade_feedback.passed:
    x_star = toy_cascade(TOY.w2)
    print(f"cascade: x = {x_star}, CoM {com(x_star):+.4f} m, hand {x_star.sum():.4f} m "
          f"(goal {TOY.b2[0]} m), arm {x_star[1]:.4f} m (limit {TOY.d[0]} m)")
    for hand_weight in (1.0, 10.0, 100.0):
        strict, weighted = toy_cascade([hand_weight, TOY.w2[1]]), weighted_sum(hand_weight)
        print(f"hand weight {hand_weight:5.0f}: CoM {com(strict):+.4f} m under the "
              f"cascade, {com(weighted):+.4f} m under eq. 4 (the foot ends at ±{FOOT} m)")
    fig, axes = plt.subplots(1, 2, figsize=(8, 4))
    draw(axes[0], x_star, "the cascade")
    draw(axes[1], weighted_sum(100.0), "eq. 4, hand weight 100")
    axes[1].legend(loc="lower right", fontsize=8)
    plt.show()
else:
    print("Solve 8a above to see the toy solved.")

# %% [markdown]
# Under the cascade the CoM stays over the centre of the foot whatever the hand's weight: the
# weight only trades the hand against the posture, *inside* level 2. Under eq. 4 the hand buys
# balance off, and with a large enough weight it tips the body (the CoM past the foot's end).
# The hand does not reach its goal under the cascade: the arm is at its limit, and the only other
# way forward, the torso, would move the CoM.
#
# ## 8c. Predict, then check
#
# Raise the posture's weight tenfold: $w_2 = (1, 0.1)$ instead of $(1, 0.01)$. Under the cascade,
# where does the hand end? Write your prediction, `"closer"` (to its goal), `"farther"` or
# `"same"`, before you run the cells below.

# %%
RAISED = np.array([TOY.w2[0], 10 * TOY.w2[1]])
print(f"w2 = {TOY.w2.tolist()} → {RAISED.tolist()}")
prediction = None   # "closer", "farther" or "same"

# %%
CHOICES = {"closer": "the hand ends closer to its goal", "farther": "the hand ends farther "
           "from its goal", "same": "the hand ends at the same place"}
if cascade_feedback.passed:
    weights = (TOY.w2, RAISED)
    hands = [toy_cascade(w2).sum() for w2 in weights]
    free = [answer(TOY.A1, TOY.b1, TOY.A2, TOY.b2, w2, TOY.C, np.array([10.0]))[1]
            for w2 in weights]                                  # the arm without its limit
    change = abs(hands[1] - TOY.b2[0]) - abs(hands[0] - TOY.b2[0])
    outcome = "same" if abs(change) < 1e-6 else ("closer" if change < 0 else "farther")
    why = (f"the hand ends at {hands[0]:.4f} m with the posture's weight {TOY.w2[1]:g} and at "
           f"{hands[1]:.4f} m with {RAISED[1]:g}. Without the joint limit level 2 would extend "
           f"the arm to {free[0]:.4f} m and {free[1]:.4f} m: both beyond the limit {TOY.d[0]} m, "
           "so in both the arm ends at its limit, and the torso cannot help without moving the "
           "CoM, which level 1 forbids. A weight moves the solution only within the room the "
           "levels above and the hard constraints leave.")

# %%
(grade_prediction(prediction, CHOICES, outcome, why) if cascade_feedback.passed
 else cascade_feedback)

# %% [markdown]
# **To think about.** Which posture weight would first bring the arm off its limit? Try a few
# with `toy_cascade([1.0, w])`. And in the package's strict runs the posture shares the hands'
# level instead of a level of its own below them (`docs/conventions.md`, "Strict priorities"):
# on this toy, what would a third level holding the posture alone do to the arm?
