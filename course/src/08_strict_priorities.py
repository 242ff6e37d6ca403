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
# *The paper's §II-A, footnote 1, which cites its ref. [4] for strict hierarchies (Escande,
# Mansard, Wieber, "Hierarchical quadratic programming", IJRR 2014). Read first: the lesson
# `notebooks/07_beyond_the_paper` §4; the package's strict priorities are described in
# `docs/conventions.md` ("Strict priorities") and written in `vmwbc/wbc/cascade.py`.*
#
# The paper's eq. 4 *weights* its tasks: it solves one quadratic program (QP: a least-squares
# cost under linear equalities and inequalities) whose cost is the sum of every task's error
# times the task's weight $w_i$. A task with a larger weight can buy some of another task's
# error off; 8b shows how much of the balance a hand buys on a toy.
#
# A **strict hierarchy** solves the tasks level by level instead: the first level (balance) does
# the best it can, and every level below (the hands) does its best *among the solutions that keep
# the first level at its optimum*, so no weight below can move the level above. Such an order is
# called **lexicographic**, as in a dictionary: the first level decides, and a later level only
# breaks the ties left by the ones above. The package's
# strict controller (`vmwbc run SCENARIO --weights strict`, not run here: lesson 08
# `notebooks/08_strict_or_soft` runs it) solves such a cascade, one QP per level. Here you write
# a cascade of two levels on a toy with two degrees of freedom (DoF).

# %%
# %matplotlib inline
import cvxpy as cp
import matplotlib.pyplot as plt
import numpy as np

from vmwbc.course import grade_cascade, grade_posture_prediction
from vmwbc.course.priorities import RAISED_W2, TOY

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## The toy
#
# A body stands on one foot. Its two DoF are $x = (s, a)$: $s$ the torso's forward shift and
# $a$ the arm's extension, both in metres. The arm carries some of the mass, so the centre of
# mass (CoM) is at $c = s + 0.3\,a$; the hand is at $h = s + a$. The problem has three parts:
#
# - **the hard constraint**, the arm's joint limit $C x \le d$: not a level that is solved, a
#   condition that every solve below must meet (the package calls it level 0, the level above
#   every task);
# - **level 1, balance:** the CoM over the centre of the foot, $A_1 x = b_1$;
# - **level 2, the hand and the posture:** the hand at its goal and the arm at home ($a = 0$),
#   $A_2 x = b_2$, each row with its weight $w_2$ (the posture's is the smaller). Putting the
#   posture in the hand's level is this toy's choice; the package's strict runs do the same
#   (`docs/conventions.md`, "Strict priorities"; not shown here).
#
# The cell below prints the toy's matrices and draws it at $x = 0$.

# %%
for name in ("A1", "b1", "A2", "b2", "w2", "C", "d"):
    print(f"{name} = {getattr(TOY, name).tolist()}")
FOOT = 0.1   # the foot's half-length (m): a CoM farther than this from its centre tips the body


def draw(ax, x, title):
    """The toy at x = (s, a): the foot, the body, the arm, the CoM, the hand and its goal."""
    s, a = x
    ax.plot([-FOOT, FOOT], [0.0, 0.0], "k", lw=6, label="the foot")
    ax.plot([0.0, s, s], [0.0, 0.8, 1.4], "C0", lw=4)                      # leg and torso
    ax.plot([s, s + a], [1.2, 1.2], "C1", lw=3)                            # the arm
    ax.plot(TOY.b2[0], 1.2, "g*", ms=18, mfc="none", mew=1.5, label="the hand's goal")
    ax.plot(s + a, 1.2, "C1o", ms=7, zorder=3, label="the hand")
    ax.plot(TOY.A1[0] @ x, 0.9, "kX", ms=10, label="CoM")
    ax.axvline(0.0, color="0.7", lw=0.8)
    limit = TOY.d[0] / TOY.C[0, 1]                                         # C x ≤ d is a ≤ 0.4
    ax.plot([s + limit] * 2, [1.1, 1.3], "r--", lw=1.5, label="the arm's joint limit")
    ax.set(title=title, xlim=(-0.5, 0.8), ylim=(-0.1, 1.6), aspect="equal", xlabel="m")


def legend_below(fig):
    """One legend under the axes, where it hides nothing."""
    fig.legend(*fig.axes[0].get_legend_handles_labels(), loc="lower center", ncol=4,
               fontsize=8, frameon=False)
    fig.subplots_adjust(bottom=0.2)


fig, ax = plt.subplots(figsize=(4, 4.4))
draw(ax, np.zeros(2), "x = 0")
legend_below(fig)
plt.show()

# %% [markdown]
# ## 8a. The cascade
#
# Write `cascade(A1, b1, A2, b2, w2, C, d)` that returns $x^*$ (shape `(2,)`), in two solves:
#
# 1. **Level 1:** $x_1 = \arg\min_x \lVert A_1 x - b_1\rVert^2$ subject to $C x \le d$. What
#    level 2 must keep is its residual at that minimiser, $r_1^* = A_1 x_1 - b_1$ (zero when
#    balance can be met).
# 2. **Level 2:** $x^* = \arg\min_x (A_2 x - b_2)^T W_2 (A_2 x - b_2)$, $W_2 =
#    \mathrm{diag}(w_2)$, subject to $C x \le d$ **and** $A_1 x - b_1 = r_1^*$: level 1 kept at
#    its optimum as an *equality*.
#
# The inequality is a hard constraint: it holds at both levels. The weights enter once, as in
# exercise 6b (`course/exercises/06_effect_of_beta`): as least squares, level 2's rows are
# scaled by $\sqrt{w_2}$.
#
# **With cvxpy:** two problems (`cp.Variable(2)`, `cp.Minimize(cp.sum_squares(...))`, the
# constraints in a list). $A_1 x - b_1 = r_1^*$ is the same equation as $A_1 x = A_1 x_1$; either
# form works. $x = x_1$ meets it, and meets $C x \le d$ because level 1 was solved under it, so
# level 2 has a solution: if your solver reports it infeasible, check the kept equation *and*
# that level 1 was solved under $C x \le d$.
#
# **With numpy**, without the inequality, the way of `notebooks/07_beyond_the_paper` §4: level 2
# moves $x_1$ only along the **null space** of $A_1$ (the directions $z$ with $A_1 z = 0$, which
# leave level 1's error unchanged). With $A_1^+$ the pseudo-inverse (`np.linalg.pinv`: the
# least-squares inverse of any matrix), $x_1 = A_1^+ b_1$ and $N_1 = I - A_1^+ A_1$ projects onto
# that null space.
#
# **First trap:** $A_1$ may be **rank-deficient**: rows that are multiples of each other, fewer
# independent equations than rows, so $(A_1^T A_1)^{-1}$ does not exist (`pinv`, not `inv`).
#
# **Second trap:** the null space may be empty (level 1 fixes $x$). Then $N_1$, and so $A_2 N_1$,
# hold only rounding errors. `pinv` inverts a matrix's singular values (the SVD, *singular value
# decomposition*, writes any matrix as $U \Sigma V^T$, $U$ and $V$ orthogonal, $\Sigma$ a
# diagonal of singular values ≥ 0) and treats those below a **cut-off** as zero; for
# `pinv(A2 @ N1)` the cut-off is relative to that matrix's own largest singular value, itself a
# rounding error, so it inverts the rounding errors and can move $x$ off level 1's optimum.
#
# An orthonormal basis $Z$ of the null space has neither trap: `scipy.linalg.null_space(A1)`,
# from $A_1$'s SVD, with a cut-off relative to $A_1$'s singular values, and zero columns when the
# null space is empty. Move $x = x_1 + Z y$, with $y$ the least-squares solution of
# $\sqrt{W_2} A_2 Z\, y = \sqrt{W_2}(b_2 - A_2 x_1)$.
#
# **The inequality** needs one more step (C has one row in every problem the grader checks,
# `vmwbc.course.priorities.CASES`; not shown here): if $x$ breaks it, the answer lies on its
# boundary, so solve both levels again on $C x = d$. On that equality a level is solved as
# above, starting from $x_0 = C^+ d$ and moving along $Z_C$, a basis of the null space of $C$:
# level 1's least squares $A_1 Z_C\, y_1 = b_1 - A_1 x_0$ gives $x_1 = x_0 + Z_C y_1$, and level
# 2 then moves $x_1$ along the null space of $A_1 Z_C$, mapped back by $Z_C$.
#
# The library has a reference, `vmwbc.course.priorities.reference_cascade`: the grader refuses
# that function itself, but a function of yours that only calls it would pass and would teach
# you nothing, so write the two solves out.

# %% tags=["solution"]
def cascade(A1, b1, A2, b2, w2, C, d):
    x = cp.Variable(2)
    hard = [C @ x <= d]                                   # the hard constraint: at every level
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
# (weight 1) plus the hand's and the posture's, the hand's weight growing: where is the CoM? It
# also finds, by bisection, the smallest hand weight at which eq. 4 puts the CoM past the foot's
# end, $\pm$`FOOT` = 0.1 m, which tips the body.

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


def tipping_weight(low=0.0, high=100.0, steps=30):
    """The smallest hand weight at which eq. 4's CoM passes the foot's end (bisection)."""
    for _ in range(steps):
        middle = (low + high) / 2
        low, high = (low, middle) if abs(com(weighted_sum(middle))) > FOOT else (middle, high)
    return high


if cascade_feedback.passed:
    x_star = toy_cascade(TOY.w2)
    print(f"cascade: x = {x_star}, CoM {com(x_star):+.4f} m, hand {x_star.sum():.4f} m: "
          f"{TOY.b2[0] - x_star.sum():.4f} m short of its goal {TOY.b2[0]} m")
    coms = {}
    for hand_weight in (0.1, 1.0, 10.0, 100.0):
        strict, weighted = toy_cascade([hand_weight, TOY.w2[1]]), weighted_sum(hand_weight)
        coms[hand_weight] = com(strict)
        print(f"hand weight {hand_weight:5g}: CoM {com(strict):+.4f} m under the "
              f"cascade, {com(weighted):+.4f} m under eq. 4 (the foot ends at ±{FOOT} m)")
    tipping = tipping_weight()
    print(f"under the cascade the CoM moves by {np.ptp(list(coms.values())):.4f} m over these "
          f"hand weights; under eq. 4 it passes the foot's end from hand weight {tipping:.3f} on")
    assert np.ptp(list(coms.values())) < 1e-6 and tipping < 100.0   # what the text below says
    fig, axes = plt.subplots(1, 2, figsize=(8, 4.4))
    draw(axes[0], x_star, "the cascade")
    draw(axes[1], weighted_sum(100.0), "eq. 4, hand weight 100")
    legend_below(fig)
    plt.show()
else:
    print("Solve 8a above to see the toy solved.")

# %% [markdown]
# Under the cascade the hand's weight does not move the CoM (the printed spread): level 1 is
# solved first and kept. Under eq. 4 the hand buys balance off, and from the printed weight on
# it tips the body.
#
# ## 8c. Predict, then check
#
# Raise the posture's weight tenfold: $w_2 = (1, 0.1)$ instead of $(1, 0.01)$. Under the cascade,
# where does the hand end? Write your prediction, `"closer"` (to its goal), `"farther"` or
# `"same"`, in the cell below, then run the grader's cell under it: it solves the toy with your
# cascade at both weights and explains the outcome.

# %%
print(f"w2 = {TOY.w2.tolist()} → {RAISED_W2.tolist()}")

# %% tags=["solution"]
prediction = "same"   # the teacher's copy: the prediction graded below

# %% tags=["exercise"]
prediction = None   # "closer", "farther" or "same"

# %%
(grade_posture_prediction(prediction, answer) if cascade_feedback.passed
 else cascade_feedback)

# %% [markdown]
# **To think about.** How does the hand's end depend on the posture's weight, from 0.001 to 10?
# Try a few with `toy_cascade([1.0, w])`. And on this toy, what would a third level holding the
# posture alone, below the hand, do to the arm?

# %% [markdown] tags=["solution"]
# **To think about, answered from the run.** The cell below solves the toy with the cascade for
# posture weights from 0.001 to 10, then with a third level that holds the posture alone, below
# the hand (`vmwbc.course.priorities.lexicographic`, the grader's reference, with three levels).

# %% tags=["solution"]
from scipy.linalg import null_space

from vmwbc.course.priorities import TOY, lexicographic

ends = {weight: np.asarray(answer(TOY.A1, TOY.b1, TOY.A2, TOY.b2, np.array([1.0, weight]),
                                  TOY.C, TOY.d)) for weight in (0.001, 0.01, 0.1, 1.0, 10.0)}
held = [weight for weight, x in ends.items() if abs(x[1] - TOY.d[0]) < 1e-6]
for weight, x in ends.items():
    where = "at its limit" if weight in held else "inside its limit"
    print(f"posture weight {weight:6g}: hand {x.sum():.4f} m, arm {x[1]:.4f} m ({where})")
freed = [ends[weight].sum() for weight in ends if weight not in held]
assert held and np.ptp([ends[weight].sum() for weight in held]) < 1e-6 and all(
    hand < ends[held[-1]].sum() - 1e-6 for hand in freed)   # what the line below says
print(f"up to posture weight {held[-1]:g} the arm is held at its limit and the hand ends at "
      f"{ends[held[-1]].sum():.4f} m whatever the weight; from weight "
      f"{min(set(ends) - set(held)):g} the posture pulls the arm inside its limit and the "
      "hand ends farther from its goal")
three = lexicographic([(TOY.A1, TOY.b1), (TOY.A2[:1], TOY.b2[:1]), (TOY.A2[1:], TOY.b2[1:])],
                      TOY.C, TOY.d)
room = null_space(np.vstack([TOY.A1, TOY.A2[:1]])).shape[1]
print(f"three levels (balance, hand, posture): x = {three}; balance and the hand leave the "
      f"posture {room} direction(s) to move in, so the third level "
      + ("changes nothing: the arm stays at its limit, the hand at "
         f"{three.sum():.4f} m" if room == 0 else "moves x"))
