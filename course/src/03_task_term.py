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
# # Exercise 3 — The cost term of one hand task
#
# *§II-A, eqs. 2–3. Lesson: `notebooks/03b_tasks_weights_and_the_qp` §2 and §4.*
#
# Every task of the whole-body QP adds one weighted least-squares term to its cost:
#
# $$T_i = (A_i \ddot q - b_i)^T\, W_i\, (A_i \ddot q - b_i).$$
#
# $q$ is the robot's configuration and $\ddot q$ its acceleration, the QP's unknown; $\dot q$ has
# $n_v$ entries (the number of velocity DoF: 6 for the floating base, one per joint). For a hand
# that follows a trajectory $r_{des}(t)$, eq. 2 with the reference acceleration $\xi^*$ of eq. 3:
#
# $$A_i = J_p(q), \qquad b_i = \xi^* - \dot J_p \dot q, \qquad
# \xi^* = \ddot r_{des} + K_p\,\epsilon + K_d\,\dot\epsilon,\qquad
# \epsilon = r_{des} - p(q),\quad \dot\epsilon = \dot r_{des} - J_p \dot q.$$
#
# $p(q)$ is the hand's position and $J_p$ its position Jacobian, so the hand's acceleration is
# $J_p \ddot q + \dot J_p \dot q$. The second part, $\dot J_p \dot q$, is the **drift**: the
# acceleration the hand has from the motion alone, at $\ddot q = 0$; $b_i$ subtracts it.
#
# $W_i$ is the diagonal of per-DoF weights from the trajectory's variance (Exercise 2), entering
# **once**.
#
# Everything is taken at the control instant $t$ itself: the reference $r_{des}(t)$, its
# derivatives and the weights at $t$. The **feedforward** is the part of $\xi^*$ that needs no
# error, the desired acceleration $\ddot r_{des}$; the paper's eq. 3 writes it as
# $\xi_{des}(t + \delta t)$ ($\xi_{des}$: the desired acceleration), a step ahead. Evaluating it at
# $t$ is the package's choice, and the grader checks it: a term taken a step ahead or behind is
# refused with that named, and the ✔ message says the instant it checked.
#
# The paper's eq. 2 writes $J\dot q$ where it means $J\ddot q$: a motion task constrains the
# acceleration ([the conventions](../../docs/conventions.md#weights-once)).
#
# You write the term; the grader compares it with the library's `HandPositionTask.term` on
# made-up states of three tasks with different β and gains. It refuses that method itself, but a
# function of yours that only calls it would pass: it would teach you nothing.

# %%
import numpy as np

from vmwbc.course import grade_task_term
from vmwbc.course.task_term import example_state, example_task

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## What you are given
#
# `task` is a `vmwbc.wbc.tasks.HandPositionTask`. You need from it:
#
# - `task.frame`, the name of the hand's frame; `task.kp`, `task.kd`, the gains of eq. 3;
# - `task.reference(t)`: the desired `.position`, `.velocity` and `.acceleration` at `t` (each (3,));
# - `task.weights(t)`: the diagonal of $W_i$ at `t`, (3,).
#
# `state` is a `vmwbc.model.dynamics.DynamicsState`; `frame = state.frames[task.frame]` gives:
#
# - `frame.placement.translation`, the hand's position $p(q)$ in world axes (the axes fixed to
#   the ground: on the iCub, +x forward, +y to the robot's left, +z up);
# - `frame.velocity_world`, its spatial velocity $[v; \omega] = J \dot q$, (6,): the linear
#   velocity of the frame's origin, then the angular one, both in world axes;
# - `frame.jacobian_world`, its Jacobian $J$ (6, n_v), linear rows first; `frame.drift_world`,
#   the drift $\dot J \dot q$ (6,), the same order and axes.
#
# Here is one of the grader's made-up states, of a "robot" with $n_v = 9$:

# %%
task, state, t = example_task(), example_state(0), 0.6
frame = state.frames[task.frame]
print("hand at", np.round(frame.placement.translation, 4), " desired",
      np.round(task.reference(t).position, 4))
print("J:", frame.jacobian_world.shape, " weights at t = 0.6 s:", np.round(task.weights(t), 4))


# %% [markdown]
# ## Your function
#
# Write `term(task, state, t)` that returns `A, b, w`: the (3, n_v) matrix, the (3,) target and
# the (3,) weights.

# %% tags=["solution"]
def term(task, state, t):
    frame = state.frames[task.frame]
    desired = task.reference(t)
    error = desired.position - frame.placement.translation           # ε
    error_rate = desired.velocity - frame.velocity_world[:3]         # ε̇
    xi_star = desired.acceleration + task.kp * error + task.kd * error_rate   # eq. 3
    jacobian = frame.jacobian_world[:3]                              # A = J_p: the linear rows
    target = xi_star - frame.drift_world[:3]                         # b = ξ* − J̇q̇ (eq. 2)
    diagonal = task.weights(t)                                       # the diagonal of W, once
    return jacobian, target, diagonal



answer = term


# %% tags=["exercise"]
def term(task, state, t):
    # return A (3, n_v), b (3,), w (3,) of the hand task's term at time t
    ...


answer = None  # when your function is ready: answer = term

# %%
term_feedback = grade_task_term(answer)
term_feedback

# %% [markdown]
# ## On the iCub
#
# Once your term passes, the cell below evaluates it on the real iCub model standing still, for a
# left-hand trajectory 10 cm forward in 2 s (through a middle waypoint 5 cm forward and 2 cm to
# the left), at $t = 0.5$ s, and compares it with the library's. It then splits $b$ into its four
# parts, the feedforward $\ddot r_{des}$, $K_p\epsilon$, $K_d\dot\epsilon$ and the drift, and
# prints the scaled variance $\bar V$ of eq. 5 beside the weights $w = 1 - \bar V$ (β = 1).
# $\bar V$ is computed as eq. 5 does, with the task's `weighting.normalizer`: the largest
# variance $\max(V_\Upsilon)$ that eq. 5 divides by, kept by the task's `VarianceWeights`.

# %%
from vmwbc import (
    HandPositionTask,
    VarianceWeights,
    WaypointTrajectory,
    compute_dynamics,
    load_posture,
    load_robot,
)

if term_feedback.passed:
    robot = load_robot()
    q0 = robot.standing_configuration(load_posture())
    icub = compute_dynamics(robot.model, robot.data, q0, np.zeros(robot.nv), robot.frame_ids,
                            ["left_hand"])
    start = robot.frame_position(q0, "left_hand")
    offsets = np.array([[0.0, 0.0, 0.0], [0.05, 0.02, 0.0], [0.10, 0.0, 0.0]])
    reach = WaypointTrajectory(start + offsets, np.array([0.0, 1.0, 2.0]))
    left = HandPositionTask("left_hand", "left_hand", reach, VarianceWeights(reach))
    a, b, w = answer(left, icub, 0.5)
    reference = left.term(icub, 0.5)
    print(f"n_v = {robot.nv}; A:", a.shape, " b:", np.round(b, 4) + 0.0, " w:",
          np.round(w, 4) + 0.0)
    print("the same as HandPositionTask.term:",
          np.allclose(a, reference.matrix) and np.allclose(b, reference.target)
          and np.allclose(w, reference.weights))
    desired, hand = left.reference(0.5), icub.frames["left_hand"]
    parts = {"feedforward": desired.acceleration,
             "K_p ε": left.kp * (desired.position - hand.placement.translation),
             "K_d ε̇": left.kd * (desired.velocity - hand.velocity_world[:3]),
             "− drift": -hand.drift_world[:3]}
    for name, part in parts.items():
        print(f"  {name:12s} {np.round(part, 4) + 0.0}")
    print("b is the PD alone (feedforward and drift zero):",
          np.allclose(parts["feedforward"], 0.0) and np.allclose(parts["− drift"], 0.0))
    scaled = np.minimum(reach.variance(0.5) / left.weighting.normalizer, 0.99)
    print("scaled variance V̄ at t = 0.5 s (x, y, z):", np.round(scaled, 4) + 0.0)
else:
    print("Solve the exercise above to try your term on the iCub.")

# %% [markdown]
# **Reading the split.** The robot stands still ($\dot q = 0$, the `np.zeros(robot.nv)` above), so
# the drift $\dot J_p \dot q$ is zero and $\dot\epsilon$ is the reference's velocity itself. At
# $t = 0.5$ s, the middle of the first 1-s segment, a minimum-jerk segment's acceleration passes
# through zero (a **minimum-jerk** segment is the polynomial path between two waypoints that
# starts and stops at rest with the least squared jerk, the third derivative of position): the
# feedforward printed is zero, and the last line checks that $b$ is then the PD alone (the
# proportional-derivative part $K_p\epsilon + K_d\dot\epsilon$). The weights are
# $w = (1 - \bar V)/\beta$ with $\beta = 1$: the DoF whose $\bar V$ sits at the clamp 0.99 gets
# the floor 0.01 (the smallest weight eq. 6 allows, $(1 - 0.99)/\beta$), and z, whose offsets
# are all 0, never varies ($\bar V = 0$, $w = 1$).
