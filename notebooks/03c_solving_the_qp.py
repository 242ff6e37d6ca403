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
# # 03c — Solving the QP: one solve, its active constraints, and one task traded against another
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §II-A (eq. 4), §II-C (the weights $W_i$ of eq. 6) and §III (the simulated 32-DoF iCub).*
#
# *Assumed from lesson [03b](03b_tasks_weights_and_the_qp.ipynb): the terms $(A_i\mathbb{X} - b_i)^T W_i (A_i\mathbb{X} - b_i)$ of the tasks of a two-hand reach, the capture point behind the CoP task, and the regularisation $T_0$; lesson [03a](03a_floating_base_and_contacts.ipynb) built the rows of $G\mathbb{X} \preceq \mathbf{h}$ and $A\mathbb{X} = \mathbf{b}$.*
#
# Lessons 03a and 03b wrote eq. 4, its constraints and its cost,
#
# $$\underset{\mathbb{X}}{\operatorname{argmin}}\ \frac12 \sum_{i=1}^{n_T} w_i T_i + w_0 T_0 \quad\text{subject to}\quad G\mathbb{X} \preceq \mathbf{h},\quad A\mathbb{X} = \mathbf{b}, \qquad (4)$$
#
# over $\mathbb{X} = [\ddot q, \mathbf{w}_e, \boldsymbol\tau]$ (joint accelerations, contact wrenches, joint torques). This lesson solves it and reads the solution.
#
# In this lesson you will:
#
# 1. rebuild lesson 03b's QP at its state, from the package;
# 2. **solve once** and inspect the solution: the dynamics residual, the contact forces, the active inequality rows;
# 3. **trade one task against another** by changing one hand's weight.
#
# An optional appendix compares the two ways `vmwbc` solves the same problem: the readable cvxpy formulation, and the fast dense path. No simulation runs here: everything happens at one (or two) states of the model.
#
# A paragraph headed **Why (…)** under a cell is an explanation that the cell checks against the numbers it prints: it is shown only if they bear it out, and the cell fails otherwise.

# %%
# %matplotlib inline
import copy
from dataclasses import replace
from itertools import pairwise
from pathlib import Path

import numpy as np
import pinocchio as pin
from IPython.display import Markdown, display

from vmwbc import ControllerSettings, Scenario, build_stack, load_posture, load_robot
from vmwbc.frames import GRAVITY
from vmwbc.runs.scenario import BalanceSpec, HandTaskSpec
from vmwbc.views.verdicts import Reasons
from vmwbc.wbc import dense_qp
from vmwbc.wbc.layout import joint_selection
from vmwbc.wbc.tasks import sole_wrench_to_world

np.set_printoptions(precision=4, suppress=True)
reasons = Reasons()     # each explanation, shown only if the numbers bear it out


def clean(x):
    # x rounded for printing, and +0.0 so that a rounded-away -0 prints as 0
    return np.round(x, 4) + 0.0


def blocks_of(solution):
    # the three blocks of X of a solution, by their names in the layout
    return dict(qdd=solution.qdd, wrench=solution.wrench, tau=solution.tau)


# %% [markdown]
# ## 1. Lesson 03b's QP, rebuilt
#
# The same two-hand reach as lesson 03b §1, built with the same package functions, at the same state: standing still at $q_0$, at $t$ = 1.5 s. Its tasks:
#
# - the two hand tasks, each through one waypoint at 3 s to a goal far forward at 6 s, with variable weights (eq. 6, β = 1);
# - the waist height task (§III-A), which holds the waist at its standing height;
# - the CoP task, the paper's "Zero Moment Point (ZMP) balancing" of §III-C, which keeps the centre of pressure (CoP: the point of the ground through which the contact forces act, lesson 03a) at its initial position; §III-A lists only the waist height and the hands, and the package gives this scenario the CoP task too. Its error scaled by $\omega^2/(mg)$ and its reference following the capture point (lesson 03b §3) are the package's choices ([Conventions](../docs/conventions.md#balance));
# - the posture task, which holds each joint at its angle in $q_0$, with the lowest weight, $10^{-4}$ (its weight and gains from the authors' later controller code, [Conventions](../docs/conventions.md#authors-numbers)).
#
# The QP has the hard sole CoP limits (each sole's CoP kept inside that sole), the package's choice for this scenario, as `run_scenario` sets them ([Conventions](../docs/conventions.md#balance)). The cell prints each task's weight (the hands' vary along their trajectories) and the block of 𝕏 its term acts on, and the weights of the three $T_0$ terms, one per block (lesson 03b §4).

# %%
scenario = Scenario(
    name="notebook_reach", title="two-hand reach (lessons 03b and 03c)", claims="constrained_configuration",
    path=Path("notebooks/03c_solving_the_qp.ipynb"), control_rate=200.0, goal_margin=0.03,
    hands=tuple(HandTaskSpec(hand, times=np.array([0.0, 3.0, 6.0]), via=None, beta=1.0, kp=40.0,
                             kd=12.6, waypoints=np.array([[0.40, 0.25 * side, 0.75],
                                                          [0.55, 0.20 * side, 0.78]]))
                for hand, side in (("left_hand", 1.0), ("right_hand", -1.0))),
    balance=BalanceSpec(waist_height_weight=1.0, cop_weight=1.0, cop_limits=True, posture_kp=10.0),
    max_scaled_variance=0.99, deactivate_at_goal=False, shared_normalizer=True, extra_time=1.0)
robot = load_robot()
q0 = robot.standing_configuration(load_posture())
stack = build_stack(scenario, "variable", robot, q0)     # as every run builds its stack
tasks, settings, qp = stack.tasks, stack.settings, stack.controller()
left, right, waist_task, cop_task, posture_task = tasks
layout, soles, t = qp.layout, qp.soles, 1.5
state = qp.dynamics(q0, np.zeros(robot.nv))
M, h = state.mass_matrix, state.nonlinear_effects
J_c = np.vstack([state.frames[s].jacobian_local for s in soles])        # lesson 03a
S = joint_selection(robot.nv, robot.na)
costs, rows = qp.terms(state, t)
t0_weights = {c.block: c.weights.max() for c in costs[len(tasks):]}      # the T0 terms, last
assert [task.name for task in tasks] == ["left_hand", "right_hand", "waist_height", "cop", "posture"]
print("tasks (weight, block):",
      ", ".join(f"{task.name} ({getattr(task, 'weight', 'variable')}, {c.block})"
                for task, c in zip(tasks, costs[:len(tasks)], strict=True)),
      f"; X has {layout.size} entries")
print("T0's weights:", ", ".join(f"{block} {w:.0e}" for block, w in t0_weights.items()))

# %% [markdown]
# ## 2. One solve
#
# `qp.solve(state, t)` assembles the terms and rows of section 1 and solves it (how, the appendix says). It returns a `QPSolution` with the three blocks of 𝕏 and a status.
#
# ### The dynamics residual and the contact forces
#
# **The dynamics residual.** The solution must satisfy the equations of motion up to round-off (the cell checks it below $10^{-6}$ and prints the size of the terms it balances), $M\ddot q + h - S^T\boldsymbol\tau - J_c^T\mathbf{w}_e \approx 0$, and keep the soles still.

# %%
solution = qp.solve(state, t)
assert solution.success
residual = M @ solution.qdd + h - S.T @ solution.tau - J_c.T @ solution.wrench
drift = np.concatenate([state.frames[s].drift_local for s in soles])
print("status:", solution.status)
print(f"max |M q̈ + h − Sᵀτ − J_cᵀ w_e| below 1e-6: {np.abs(residual).max() < 1e-6},"
      f" where the largest term, max |h|, is {np.abs(h).max():.0f} (N or N·m)")
assert np.abs(residual).max() < 1e-6
sole_acceleration = np.abs(J_c @ solution.qdd + drift).max()
print(f"the soles' largest acceleration, J_c q̈ + J̇_c q̇, below 1e-6: {sole_acceleration < 1e-6}")
assert sole_acceleration < 1e-6                                  # the soles stay still

# %% [markdown]
# The soles carry the robot: their normal forces add up to its weight $mg$ plus $m\ddot c_z$, the force the vertical acceleration of its CoM asks for (Newton's law for the whole robot; at rest, $\ddot c = J_{com}\ddot q$).

# %%
forces = solution.wrench.reshape(2, 6)
for sole, w in zip(soles, forces, strict=True):
    print(f"{sole}: f_z = {w[2]:6.1f} N")
com_acceleration = pin.jacobianCenterOfMass(robot.model, robot.data, q0) @ solution.qdd
weight, lift = robot.total_mass * GRAVITY, robot.total_mass * com_acceleration[2]
print(f"sum {forces[:, 2].sum():.1f} N = weight {weight:.1f} N + m c̈_z {lift:.1f} N"
      f" (c̈_z = {com_acceleration[2]:.3f} m/s²)")
np.testing.assert_allclose(forces[:, 2].sum(), weight + lift, atol=1e-3)
J_com_z = pin.jacobianCenterOfMass(robot.model, robot.data, q0)[2]
joint_names = list(robot.model.names[2:])                 # after "universe" and the free-flyer
assert len(joint_names) == robot.na
by_part = {part: sum(J_com_z[6 + j] * solution.qdd[6 + j] for j, name in enumerate(joint_names)
                     if any(word in name for word in words))
           for part, words in (("arms", ("shoulder", "elbow", "wrist")), ("torso", ("torso",)))}
by_part["legs and base"] = com_acceleration[2] - by_part["arms"] - by_part["torso"]
waist_error = robot.frame_position(q0, "waist")[2] - waist_task.height
no_hands = stack.controller(tasks=tasks[2:]).solve(state, t)    # the same QP, hands removed
no_hands_lift = pin.jacobianCenterOfMass(robot.model, robot.data, q0)[2] @ no_hands.qdd
print("share of c̈_z:", ", ".join(f"{part} {value:+.3f}" for part, value in by_part.items()),
      f"m/s²; waist height error at q0: {waist_error:.1e} m")
print(f"without the two hand tasks: c̈_z = {no_hands_lift:.1e} m/s²")
reasons.say("lift", f"The CoM accelerates upwards although the robot is at rest and the waist is exactly at "
            f"its target height: the hand tasks ask for it (without them c̈_z is "
            f"{no_hands_lift:.1e} m/s²), and the arm joints give {by_part['arms']:.3f} of the "
            f"{com_acceleration[2]:.3f} m/s², the torso {by_part['torso']:+.3f}, the legs and the "
            f"floating base {by_part['legs and base']:+.3f}.",
            holds=bool(abs(waist_error) < 1e-9 and by_part["arms"] > com_acceleration[2] / 2
                       and abs(no_hands_lift) < 1e-3 * abs(com_acceleration[2])))


# %% [markdown]
# ### Which inequalities are active?
#
# A row of $G\mathbb{X} \preceq \mathbf{h}$ is *active* when it holds with equality: the solution is pressed against it. We evaluate every inequality group of `qp.terms` at the solution and name each row that has no slack left, after its group and its place in it.

# %%
def row_name(row, k):
    # the name of row k of the inequality group `row`
    if row.name in ("joint_limits", "torque_limits"):
        side = "upper" if k < robot.na else "lower"
        return f"{row.name}: {robot.joint_names[k % robot.na]} {side}"
    if row.name == "friction":
        face = ("f_z >= f_min", "f_x <= mu f_z", "-f_x <= mu f_z",
                "f_y <= mu f_z", "-f_y <= mu f_z")[k % 5]
        return f"friction: {soles[k // 5]} {face}"
    edge = ("CoP x <= x+ (toe)", "CoP x >= x- (heel)", "CoP y <= y+", "CoP y >= y-")[k % 4]
    return f"sole_cop: {soles[k // 4]} {edge}"

def active_rows(qp, state, t, solution, tol=1e-7):
    # the inequality rows that hold with equality at the solution, by name
    x = blocks_of(solution)
    active = []
    for row in qp.terms(state, t)[1]:
        if row.equality:
            continue
        slack = row.bound - sum(matrix @ x[block] for block, matrix in row.blocks.items())
        assert slack.min() > -1e-6                                # every inequality holds
        active += [row_name(row, k) for k in np.flatnonzero(slack < tol)]
    return active

n_inequality = sum(row.bound.size for row in rows if not row.equality)
print("inequality rows:", n_inequality, "; active at this state:",
      active_rows(qp, state, t, solution) or "none")

# %% [markdown]
# None: standing still, no inequality row is within $10^{-7}$ of its bound. The minimiser of a convex QP that meets its inequalities with slack to spare is also the minimiser without them, so here the inequalities play no part. To see constraints at work, take a second state: the same posture, but the body **swaying forward** at 0.3 m/s, feet still on the ground — the velocity $\dot q$ of least norm with $J_c \dot q = 0$ (soles at rest) and a CoM velocity of 0.3 m/s along x. The capture point $\xi = c + \dot c/\omega$ is then ahead of the CoM (lesson 03b's primer), and the CoP task asks for $p_{ref} = p_0 + (1 + k_\xi/\omega)(\xi - p_0)$, ahead of it (lesson 03b §3; the cell prints $\omega$, $k_\xi$ and $p_0$); the cell shows whether the hard sole CoP limits let it have it.

# %%
J_com = pin.jacobianCenterOfMass(robot.model, robot.data, q0)
v_sway = np.linalg.lstsq(np.vstack([J_c, J_com]),
                         np.concatenate([np.zeros(12), [0.3, 0.0, 0.0]]), rcond=None)[0]
sway = qp.dynamics(q0, v_sway)
assert np.abs(J_c @ v_sway).max() < 1e-12
toe = robot.sole_corners["left_sole"][:, 0].max()
print(f"lesson 03b's numbers: ω = {cop_task.omega:.2f} 1/s, k_ξ = {cop_task.capture_point_gain} 1/s,"
      f" p_0 = {clean(cop_task.reference)} m")
print("CoM (x, y):", clean(sway.com[:2]), " its velocity:", clean(sway.com_velocity),
      " capture point (x, y):",
      clean(cop_task.capture_point(sway)), " CoP the task asks for:",
      clean(cop_task.cop_reference(sway)))

sway_solution = qp.solve(sway, t)
assert sway_solution.success
active = active_rows(qp, sway, t, sway_solution)
print("active rows:")
for name in active:
    print("   ", name)
cop = cop_task.cop(sole_wrench_to_world(sway, soles) @ sway_solution.wrench)
print("CoP of the solution (x, y):", clean(cop), f" toe at x = {toe:.4f}")
assert any(name.startswith("sole_cop") for name in active)

# %% [markdown]
# ### Why these rows
#
# The x rows and the y rows have different causes. For the x rows, the cell below solves the same QP again without some of the tasks, and counts the toe rows still active. For the y rows, it reads each sole's share of the contact wrench: its normal force, and its CoP across the sole (in the sole's frame, $p_y = m_x / f_z$ for a wrench at the sole's origin).

# %%
def toe_rows_without(dropped):
    # the toe rows active at the swaying state when the tasks named in `dropped` are left out
    fewer = stack.controller(tasks=[task for task in tasks if task.name not in dropped])
    return [name for name in active_rows(fewer, sway, t, fewer.solve(sway, t)) if "(toe)" in name]

hands = ("left_hand", "right_hand")
toe_counts = {dropped: len(toe_rows_without(dropped)) for dropped in
              [(), ("cop",), hands, ("cop", "left_hand"), ("cop", "right_hand"), ("cop", *hands)]}
for dropped, count in toe_counts.items():
    print(f"without {', '.join(dropped) or 'nothing'}: {count} toe rows active")
x_asked = cop_task.cop_reference(sway)[0]
reasons.say("x edges", f"The x rows at the toes have more than one cause. The CoP task asks for "
            f"the CoP at x = {x_asked:.4f} m, {(x_asked - toe) * 1000:.1f} mm past the toe, and "
            "presses it there without the hands; either hand alone, reaching forward, presses it "
            "there without the CoP task; only without all three is no toe row active.",
            holds=bool(x_asked > toe and all(toe_counts[d] == 2 for d in list(toe_counts)[:5])
                       and toe_counts["cop", *hands] == 0))

load, across = {}, {}
for sole, wrench in zip(soles, sway_solution.wrench.reshape(2, 6), strict=True):
    fz, mx = wrench[2], wrench[3]                    # the sole's wrench is (f, m), in its frame
    load[sole], across[sole] = fz, mx / fz
    edge = robot.sole_corners[sole][:, 1].min()      # the sole's y− edge, in its frame
    print(f"{sole}: normal force {fz:.0f} N, CoP across the sole y = {mx / fz:+.4f} m"
          f" (its y− edge at {edge:+.4f} m)")
at_edges = all(np.isclose(across[sole], robot.sole_corners[sole][:, 1].min(), atol=1e-4)
               for sole in soles)
heavier, lighter = sorted(soles, key=load.get, reverse=True)
reasons.say(
    "y edges", f"The solution loads the feet unevenly, {load[heavier]:.0f} N on the "
    f"{heavier.replace('_', ' ')} against {load[lighter]:.0f} N on the "
    f"{lighter.replace('_', ' ')}, while the CoP task wants the net CoP at y = 0 (it is at "
    f"{cop[1]:.4f} m). With that split the net CoP reaches y = 0 only with the heavier sole's CoP "
    "as far towards the middle as it goes and the lighter's as far out: each at its y− edge, the "
    "inner one of the left sole and the outer one of the right.",
    holds=bool(at_edges and abs(cop[1]) < 1e-4 and load[heavier] > load[lighter]
               and heavier == "left_sole"))

# %% [markdown]
# **Why the uneven split, when the tasks are mirror images?** Many splits of the load give a net CoP at y = 0, each with the soles' CoPs placed across them to match (cell above), and, with both soles' CoPs at their toes, nearly the same x: the cost can hardly tell one split from another, so a tiny pull can move the solution far. The cell below looks for such a pull in the model itself: where each toe is at $q_0$, and what the QP does when the left sole's corners are moved back until the left toe lies as far behind the right toe as it now lies ahead. The cost does not depend on the sole corners (only the CoP rows do), so we can also measure how curved the cost is along the difference of the two solutions, per newton of load moved.

# %%
def toe_x(state, robot, sole):
    # the world x of a sole's toe edge
    frame = state.frames[sole].placement
    return (frame.rotation @ robot.sole_corners[sole].T)[0].max() + frame.translation[0]

def stacked(solution):
    # X = [q̈, w_e, τ] of a solution, as one vector in the layout's order
    x = np.zeros(layout.size)
    for name, value in blocks_of(solution).items():
        x[layout.block(name)] = value
    return x

ahead = toe_x(sway, robot, "left_sole") - toe_x(sway, robot, "right_sole")
behind = copy.deepcopy(robot)                           # the same robot, its left sole moved back
behind.sole_corners["left_sole"][:, 0] -= 2 * ahead
moved = stack.controller(robot=behind)
mirrored = moved.solve(moved.dynamics(q0, v_sway), t)
mirrored_load = mirrored.wrench.reshape(2, 6)[:, 2]
shift = stacked(sway_solution) - stacked(mirrored)
along = {name: shift[layout.block(name)] for name in ("qdd", "wrench", "tau")}
bend = sum(c.weights @ (c.matrix @ along[c.block])**2 for c in qp.terms(sway, t)[0])  # shiftᵀ H shift
curvature = bend / (load["left_sole"] - mirrored_load[0])**2
print(f"left toe ahead of the right toe by {ahead * 1000:.2f} mm;  normal forces (left, right):"
      f" as is {load['left_sole']:.0f}, {load['right_sole']:.0f} N; left toe {ahead * 1000:.2f} mm"
      f" behind instead {mirrored_load[0]:.0f}, {mirrored_load[1]:.0f} N")
print(f"curvature of the cost along the difference: {curvature:.1e} per N²")
reasons.say(
    "uneven split", f"The model is not exactly mirror-symmetric: at $q_0$ the left toe is "
    f"{ahead * 1000:.2f} mm ahead of the right. The cost is curved along the shift of load "
    f"between the two solutions by only {curvature:.1e} per N², the order of $T_0$'s weight on "
    f"the wrenches, {t0_weights['wrench']:.0e} per N² (lesson 03b §4), so a difference of the "
    f"model this small can move the load far: {load['left_sole']:.0f} N against "
    f"{load['right_sole']:.0f} N, until the y edges stop it. Put the left toe as far behind "
    f"instead and the split mirrors: {mirrored_load[0]:.0f} N on the left, "
    f"{mirrored_load[1]:.0f} N on the right. Through which term the toe's position pulls the "
    "load is not shown here. Mirror-image tasks are not enough for a mirror-image answer: the "
    "QP's one minimiser is that of this robot, its small asymmetries included.",
    holds=bool(ahead > 0 and curvature < 100 * t0_weights["wrench"]
               and np.allclose(mirrored_load[::-1], [load[s] for s in soles], atol=1.0)))

# %% [markdown]
# The solution presses the soles' CoPs against the edges the cell lists: along x the CoP task and the hands want more than the feet can give (the cells above), and the constraint wins — a hard constraint always beats a task. Without these rows (`cop_limits=False`) the same QP places the CoP beyond the toes, which real feet cannot produce: a CoP lies inside the polygon of support (the hull of the soles' corners, lesson 03a's primer). We check it, and then what pushes the free CoP past the task's own reference:

# %%
free = stack.controller(settings=ControllerSettings(cop_limits=False))
free_solution = free.solve(sway, t)
assert free_solution.success
free_cop = cop_task.cop(sole_wrench_to_world(sway, soles) @ free_solution.wrench)
print("without the sole CoP rows, CoP (x, y):", clean(free_cop))
print("beyond the toes:", bool(free_cop[0] > toe))
assert free_cop[0] > toe
cop_without = {}
for name in ("posture", "left_hand", "right_hand"):
    kept = [task for task in tasks if task.name != name]
    fewer = stack.controller(tasks=kept, settings=ControllerSettings(cop_limits=False)).solve(
        sway, t)
    cop_without[name] = cop_task.cop(sole_wrench_to_world(sway, soles) @ fewer.wrench)[0]
asks = {"at rest": posture_task.term(state, t).target, "swaying": posture_task.term(sway, t).target}
x_ask = cop_task.cop_reference(sway)[0]
print(f"CoP x the task asks for {x_ask:.4f}; without the posture task {cop_without['posture']:.4f},"
      f" without the left hand {cop_without['left_hand']:.4f},"
      f" without the right hand {cop_without['right_hand']:.4f}")
print("norm of the posture task's reference acceleration:",
      ", ".join(f"{when} {np.linalg.norm(ask):.2f} rad/s²" for when, ask in asks.items()))
reasons.say("overshoot", f"The free CoP lands past what its own task asks ({free_cop[0]:.4f} "
            f"against {x_ask:.4f}): the CoP task is one term of a weighted sum, and the other "
            "tasks reach the wrenches through the equations of motion. Removing any of the "
            "tasks listed brings the CoP back towards the reference, and without the posture "
            f"task it lands on it ({cop_without['posture']:.4f}): swaying, the posture task's "
            "PD, which sees the joints' velocities, asks for accelerations, where at rest it asks "
            "for none.",
            holds=bool(all(x_ask <= x < free_cop[0] for x in cop_without.values())
                       and abs(cop_without["posture"] - x_ask) < 1e-4
                       and np.linalg.norm(asks["at rest"]) < 1e-9
                       < np.linalg.norm(asks["swaying"])))


# %% [markdown]
# ## 3. Trading one task against another
#
# Task weights decide the compromise when tasks cannot all be met. Back at the standing state, we scale the **left hand's** weight by changing its β (eq. 6: weights $\propto 1/\beta$) and look at each task's remaining error $\lVert A_i\mathbb{X} - b_i\rVert$ (m/s² for the hands, the waist and the CoP, rad/s² for the posture), and at the weighted cost of all the other terms together.

# %%
def task_errors(qp, state, t, solution):
    # ‖A_i x − b_i‖ of each task at the solution
    x = blocks_of(solution)
    errors = {}
    for task in qp.tasks:
        c = task.term(state, t)
        errors[task.name] = float(np.linalg.norm(c.matrix @ x[c.block] - c.target))
    return errors

def weighted_cost(c, solution):
    # ½ (A x − b)ᵀ W (A x − b) of one term
    r = c.matrix @ blocks_of(solution)[c.block] - c.target
    return 0.5 * float(r @ (c.weights * r))

def trend(values):
    # how a sequence moves from one entry to the next: "rises", "falls", or both in turn
    moves = ["rises" if b > a else "falls" for a, b in pairwise(values)]
    return moves[0] if len(set(moves)) == 1 else ", then ".join(moves)

betas = (10.0, 1.0, 0.1)                 # left-hand weight ×0.1, ×1, ×10
table, others, solutions = [], [], []
for beta in betas:
    left.weighting.beta = beta
    sol = qp.solve(state, t)
    solutions.append(sol)
    table.append(task_errors(qp, state, t, sol))
    others.append(sum(weighted_cost(c, sol) for c in qp.terms(state, t)[0][1:]))  # all but left
left.weighting.beta = 1.0                # back to the scenario's β
own_term = left.term(state, t)           # its weights W_0 at β = 1
own = [weighted_cost(own_term, sol) for sol in solutions]   # ½ rᵀ W_0 r at each β

print("left weight ×" + "".join(f"{name:>13s}" for name in table[0]) + "   others' cost")
for beta, errors, other in zip(betas, table, others, strict=True):
    cells = "".join(f"{e:13.4f}" for e in errors.values())
    print(f"{1 / beta:8.1f}    " + cells + f"{other:13.4f}")

column = {name: [row[name] for row in table] for name in table[0]}
assert column["left_hand"][0] > column["left_hand"][1] > column["left_hand"][2]   # its error falls
assert others[0] < others[1] < others[2]                      # the rest of the cost rises
assert own[0] > own[1] > own[2]                                # its own weighted cost falls
print(f"W_0 = {clean(own_term.weights)};  left hand's ½ rᵀ W_0 r:",
      " → ".join(f"{value:.4f}" for value in own))
display(Markdown(
    f"Raising the left hand's weight from ×{1 / betas[0]:g} to ×{1 / betas[-1]:g} brings its error"
    f" from {column['left_hand'][0]:.2f} to {column['left_hand'][-1]:.2f} m/s², and the weighted"
    f" cost of all the other terms together {trend(others)}"
    f" ({others[0]:.4f} → {others[-1]:.4f}). Task by task: "
    + "; ".join(f"the error of `{name}` {trend(values)}"
                f" ({values[0]:.4f} → {values[-1]:.4f})"
                for name, values in column.items() if name != "left_hand") + "."))
joint_acceleration = np.linalg.norm(qp.solve(state, t).qdd[robot.nv - robot.na:])
no_hands_joints = np.linalg.norm(no_hands.qdd[robot.nv - robot.na:])
reasons.say("posture error", "The posture column is in rad/s², the others in m/s², so it does "
            "not compare with them. Its reference acceleration is zero here (the joints at their "
            "angles in $q_0$, at rest), so its error is the norm of the joints' accelerations, "
            f"{joint_acceleration:.2f} rad/s² at the scenario's β; the hand tasks ask for them "
            f"(in section 2's QP without the hands the norm is {no_hands_joints:.1e} rad/s²).",
            holds=bool(np.isclose(table[1]["posture"], joint_acceleration)
                       and no_hands_joints < 1e-3 * joint_acceleration))

# %% [markdown]
# Two things follow from the weighted sum alone: scaling one term's weight up never raises that term's own weighted cost, $\tfrac12 r^T W_0 r$ with $W_0$ its weights at β = 1, and never lowers the weighted cost of the rest (the cell asserts both, and prints the first). The table's $\lVert A_i\mathbb{X} - b_i\rVert$ is unweighted; with $W_0$ uneven across the axes (printed), the left hand's unweighted error need not fall, though here it does (asserted too). How the rest of the cost is shared among the other tasks depends on the state, and the line above says, from the table, which of them pay and which do not. This is the lever the paper pulls: with variable weights, a hand whose trajectory has high variance at that moment (small $W$) gives way to the other tasks, and takes its accuracy back at its waypoints (lessons 04–06 run it).
#
# ## Summary

# %%
display(Markdown(f"""
- **One solve** satisfies the dynamics up to round-off (below 10⁻⁶); standing still, {len(active_rows(qp, state, t, solution))} of the {n_inequality} inequality rows are active; swaying forward, {len(active)} are, all of them {" and ".join(sorted({name.split(":")[0] for name in active}))} rows.
- **Swaying**, the solution loads the feet unevenly ({load[heavier]:.0f} N against {load[lighter]:.0f} N) along a direction the cost barely curves ({curvature:.1e} per N²), and the split follows a {ahead * 1000:.2f} mm difference between the toes.
- **Without the sole CoP rows** the CoP lands beyond the toes, at x = {free_cop[0]:.4f} m, past the {x_ask:.4f} m its task asks; without the posture task it lands at {cop_without["posture"]:.4f} m: the posture task, lowest in weight, still trades against the CoP task.
- **Weights set the compromise**: raising the left hand's weight from ×{1 / betas[0]:g} to ×{1 / betas[-1]:g} lowers its error and raises the rest of the cost; the right hand's error {trend(column["right_hand"])}, the waist height's {trend(column["waist_height"])}.
"""))

# %% [markdown]
# **Next:** the scenarios of §III (notebooks [04](04_constrained_configuration.ipynb)–06), where this QP runs at 200 Hz on the simulated iCub with static and with variable weights.
#
# ## Appendix (optional): the cvxpy formulation, and the fast path
#
# *Engineering, not the paper: skip it on a first reading.* `vmwbc` solves eq. 4 in two ways from the *same* terms and rows:
#
# - `qp="cvxpy"` formulates the problem once in cvxpy over all the unknowns of 𝕏, with a `cp.Parameter` for every matrix so that each step only assigns values (cvxpy's DPP rules, *disciplined parametrized programming*, which let it compile the problem once). It is the **readable specification**: `controller.problem` is $\tfrac12\sum_i\lVert\sqrt{W_i}(A_i x - b_i)\rVert^2$ over every term, $T_0$ included, subject to the rows of lesson 03a. Eq. 4 as printed puts $w_0 T_0$ outside the ½; the package puts it inside, the same as eq. 4 with $w_0$ halved ($T_0$'s weights are not the paper's anyway: [Conventions](../docs/conventions.md#authors-numbers)).
# - `qp="dense"` (the default, printed below) solves the **same problem with τ eliminated**, as dense matrices handed directly to DAQP (`daqp`, a dual active-set solver for small dense QPs, Arnström, Bemporad and Axehill 2022).
#
# ### The fast path eliminates τ
#
# The 32 **actuated** rows of the equations of motion, $M_a\ddot q - J_{c,a}^T\mathbf{w}_e - \boldsymbol\tau = -h_a$ (the rows of $M$, $J_c^T$, $h$ below the 6 base rows), give the torques as an affine function of the other two blocks:
#
# $$\boldsymbol\tau = T\mathbf{y} + \mathbf{t}_0, \qquad \mathbf{y} = [\ddot q;\ \mathbf{w}_e],\quad T = [M_a,\ -J_{c,a}^T],\quad \mathbf{t}_0 = h_a.$$
#
# Substituting it wherever τ appears leaves a QP in $\mathbf{y}$ alone, with the same minimiser. A term on $\mathbb{X}_{q̈}$ or $\mathbb{X}_{w}$ is unchanged; a term $(A\boldsymbol\tau - b)^T W (A\boldsymbol\tau - b)$ on τ (only $T_0$ has one: section 1 lists each task's block) becomes a term in $\mathbf{y}$ with $AT$ for $A$ and $b - A\mathbf{t}_0$ for $b$. What remains of $A\mathbb{X} = \mathbf{b}$ is the 6 base rows of the dynamics and the contact rows; the inequalities keep their number, the torque limits written through $T$: $\pm(T\mathbf{y} + \mathbf{t}_0) \le \boldsymbol\tau_{max}$. `dense_qp.assemble` returns the `DenseQP` in $\mathbf{y}$ and the `TorqueMap` $(T, \mathbf{t}_0)$; we rebuild both by hand.

# %%
print("ControllerSettings' default qp:", ControllerSettings().qp)
assert ControllerSettings().qp == "dense" and [c.block for c in costs].count("tau") == 1
problem, torque_map = dense_qp.assemble(qp.layout, costs, rows)
n_y = layout.nv + layout.n_wrench                                         # y = [q̈; w_e]
actuated = slice(robot.nv - robot.na, robot.nv)
T_tau = np.hstack([M[actuated], -J_c.T[actuated]])                       # τ = T y + t0
np.testing.assert_allclose(torque_map.matrix, T_tau)
np.testing.assert_allclose(torque_map.offset, h[actuated])

H_by_hand, f_by_hand = np.zeros((n_y, n_y)), np.zeros(n_y)
for c in costs:
    W = np.diag(c.weights)
    if c.block == "tau":          # a term on τ, through τ = T y + t0
        A_y = c.matrix @ T_tau
        H_by_hand += A_y.T @ W @ A_y
        f_by_hand -= A_y.T @ W @ (c.target - c.matrix @ h[actuated])
    else:                         # q̈ and w_e are the two blocks of y, in the order of X
        block = layout.block(c.block)
        H_by_hand[block, block] += c.matrix.T @ W @ c.matrix              # A^T W A: W once
        f_by_hand[block] -= c.matrix.T @ W @ c.target
np.testing.assert_allclose(problem.hessian, H_by_hand, rtol=1e-12, atol=1e-12)
np.testing.assert_allclose(problem.gradient, f_by_hand, rtol=1e-12, atol=1e-12)
y = np.concatenate([solution.qdd, solution.wrench])                      # the fast path's unknowns
np.testing.assert_allclose(torque_map.torques(y), solution.tau, atol=1e-9)
print("T:", torque_map.matrix.shape, " H:", problem.hessian.shape, " A:", problem.eq_matrix.shape,
      " G:", problem.ineq_matrix.shape)
print(f"H in y (T0's τ part turned into 1e-8 TᵀT): smallest eigenvalue"
      f" {np.linalg.eigvalsh(problem.hessian).min():.1e}")
assert np.linalg.eigvalsh(problem.hessian).min() > 0.0                   # DAQP needs H > 0

# %% [markdown]
# ### The two paths agree
#
# The cvxpy problem has all of 𝕏 and all the equality rows; the fast path has 32 unknowns and 32 equality rows fewer, the same inequalities. On both states, we compare the torques. (How much faster the fast path is, `vmwbc bench` measures on your machine: this lesson does not time anything.)

# %%
reference = stack.controller(settings=replace(settings, qp="cvxpy"))
sizes = reference.problem.size_metrics
print("cvxpy problem:", sizes.num_scalar_variables, "variables,",
      sizes.num_scalar_eq_constr, "equality and", sizes.num_scalar_leq_constr,
      "inequality constraints")
print("constraints:", [f"{type(c).__name__} {c.shape[0]}" for c in reference.problem.constraints])
print("DPP (parameters only re-assigned each step):", reference.problem.is_dcp(dpp=True))
print("fast path:", problem.hessian.shape[0], "variables,", problem.eq_bound.size, "equality and",
      problem.ineq_bound.size, "inequality constraints")
assert (sizes.num_scalar_variables, sizes.num_scalar_eq_constr, sizes.num_scalar_leq_constr) == (
    layout.size, problem.eq_bound.size + robot.na, problem.ineq_bound.size)
assert problem.hessian.shape[0] == layout.size - robot.na

for label, s in (("standing", state), ("swaying", sway)):
    dense, ref = qp.solve(s, t), reference.solve(s, t)
    assert dense.success and ref.success
    gap = np.abs(dense.tau - ref.tau).max() / np.linalg.norm(ref.tau)
    print(f"{label}: max |τ_dense − τ_cvxpy| / ‖τ‖ <= 1e-6: {gap <= 1e-6}")
    assert gap <= 1e-6

# %% [markdown]
# And cvxpy's optimal value is the cost written with $W_i$ once: $\tfrac12\sum_i (A_i x - b_i)^T W_i (A_i x - b_i)$ over every term, $T_0$ included.

# %%
ref = reference.solve(state, t)
cost = sum(weighted_cost(c, ref) for c in costs)
np.testing.assert_allclose(reference.problem.value, cost, rtol=1e-9)
print("cvxpy's objective = ½ Σ (A x − b)ᵀ W (A x − b):",
      bool(np.isclose(reference.problem.value, cost)))
