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
# # 03b — Tasks, weights and the QP: the cost of eq. 4
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §II-A (eqs. 2–4), §II-C (the weights $W_i$ of eq. 6) and §III (the simulated 32-DoF iCub).*
#
# Lesson 03a built the constraints of eq. 4,
#
# $$\underset{\mathbb{X}}{\operatorname{argmin}}\ \frac12 \sum_{i=1}^{n_T} w_i T_i + w_0 T_0 \quad\text{subject to}\quad G\mathbb{X} \preceq \mathbf{h},\quad A\mathbb{X} = \mathbf{b}, \qquad (4)$$
#
# over $\mathbb{X} = [\ddot q, \mathbf{w}_e, \boldsymbol\tau]$: the equations of motion and the rigid contacts, friction cones, the CoP inside each sole, torque and joint limits. This lesson writes its **cost**; lesson [03c](03c_solving_the_qp.ipynb) solves it.
#
# In this lesson you will:
#
# 1. set up the tasks of a two-hand reach and the model at one state;
# 2. write a hand task's **term** (eq. 2 with $\xi^*$ of eq. 3), and see the slip in the paper's eq. 2;
# 3. write the balance tasks' terms, after two short primers: the linear inverted pendulum and the capture point;
# 4. see the weights $W_i$ **enter once**, and why the regularisation $T_0$ is needed.
#
# No simulation runs here: everything happens at one state of the model.

# %%
# %matplotlib inline
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display
from scipy.linalg import null_space

from vmwbc import Scenario, build_stack, load_posture, load_robot
from vmwbc.frames import GRAVITY
from vmwbc.runs.scenario import BalanceSpec, HandTaskSpec
from vmwbc.views.verdicts import Reasons
from vmwbc.wbc.layout import BLOCKS
from vmwbc.wbc.tasks import sole_wrench_to_world

np.set_printoptions(precision=4, suppress=True)


reasons = Reasons()     # each explanation, shown only if the numbers bear it out


def clean(x):
    # x rounded for printing, without the sign of a rounded-away -0
    return np.round(x, 4) + 0.0


# %% [markdown]
# ## 1. The tasks, and the model at one state
#
# We take a two-hand reaching task in the spirit of the **constrained configuration** scenario (§III-A), written down here rather than read from `data/scenarios/` so that this lesson's numbers do not move when the scenario files are tuned. It is a `Scenario` like the ones the files hold, and `build_stack(scenario, "variable", robot, q0)` builds its tasks and the QP's settings, the one function every run calls (`run_scenario` too):
#
# - `stack.hands` (made by `hand_tasks`): the left and right hand tasks, each following its waypoint trajectory (one intermediate waypoint, then the goal) with variable weights (eq. 6, β = 1, one shared normaliser — notebook 02);
# - `stack.balance` (made by `balance_tasks`): the waist height task of §III-A (static weight 1), the CoP balancing task (weight 1, section 3) and a **posture task** (weight $10^{-4}$, the lowest): its target is the standing posture itself, each joint's angle in $q_0$, held by a PD whose one gain the scenario gives, `posture_kp`, is $K_p = 10$; `balance_tasks` sets $K_d = 2\sqrt{K_p}$ (printed in section 2).
#
# The gains and the posture task's weight are the authors' later controller code's, not the paper's ([Conventions](../docs/conventions.md#authors-numbers)): the hands' $K_p = 40$, $K_d = 12.6$, a damping ratio $K_d / (2\sqrt{K_p})$ just under 1 (printed in section 2).
#
# Of the `Scenario`'s other fields, one matters at one state: `max_scaled_variance` = 0.99, the clamp of §II-C on the scaled variance, which keeps every weight at least $1 - 0.99 = 0.01$ (for β = 1; section 2 prints which axes sit at it). The others (the control rate, the goal margin, what happens at a goal…) only matter in a run, and lesson 04 meets them. `via=None` makes each segment a straight line (a `via` point, an extra point a segment must pass through, would bend it).
#
# `stack.controller()` builds eq. 4 for them, `WholeBodyQP(robot, stack.tasks, stack.settings)`, with the constraints of lesson 03a (here with the hard sole CoP limits, which this scenario's `BalanceSpec` asks for). Our state is the robot standing still, $q = q_0$, $\dot q = 0$; `qp.dynamics` computes the model there, as in lesson 03a.

# %%
def reach(name, side):
    # a hand task: an intermediate waypoint at 3.0 s, the goal far forward at 6.0 s (β = 1)
    return HandTaskSpec(name, times=np.array([0.0, 3.0, 6.0]),
                        waypoints=np.array([[0.40, side * 0.25, 0.75], [0.55, side * 0.20, 0.78]]),
                        via=None, beta=1.0, kp=40.0, kd=12.6)   # 12.6 ≈ 2√40: critically damped

scenario = Scenario(
    name="notebook_reach", title="two-hand reach (lesson 03b)", claims="constrained_configuration",
    path=Path("notebooks/03b_tasks_weights_and_the_qp.ipynb"),
    hands=(reach("left_hand", +1.0), reach("right_hand", -1.0)),
    balance=BalanceSpec(waist_height_weight=1.0, cop_weight=1.0, cop_limits=True, posture_kp=10.0),
    control_rate=200.0, goal_margin=0.03, max_scaled_variance=0.99, deactivate_at_goal=False,
    shared_normalizer=True, extra_time=1.0)
robot = load_robot()
q0 = robot.standing_configuration(load_posture())
v0 = np.zeros(robot.nv)
stack = build_stack(scenario, "variable", robot, q0)
hands, balance, tasks, settings = stack.hands, stack.balance, stack.tasks, stack.settings
qp = stack.controller()
layout, soles = qp.layout, qp.soles
state = qp.dynamics(q0, v0)
print("tasks:", ", ".join(task.name for task in tasks))
print("frames computed:", ", ".join(state.frames), f"; X has {layout.size} entries")

# %% [markdown]
# ## 2. A task's term (eqs. 2–3)
#
# A motion task asks the acceleration of a frame to follow a reference acceleration $\xi_i^*$, given by a feedforward PD controller (eq. 3):
#
# $$\xi_i^*(t + \delta t) = \xi_{des_i}(t + \delta t) + K_p \epsilon_i(t) + K_d \dot\epsilon_i(t), \qquad (3)$$
#
# with $r_{des}(t)$ the task's trajectory, $\xi_{des} = \ddot r_{des}$ its acceleration, $\epsilon = r_{des}(t) - p_i(q)$ the error of the frame's position $p_i(q)$, $\dot\epsilon$ its rate, and $K_p$, $K_d$ the PD gains. `vmwbc` evaluates all of it at the time $t$ of the solve (one step of $\delta t$ = 5 ms at 200 Hz).
#
# **A slip in the paper's eq. 2.** The paper prints the task error as
#
# $$T_i(\mathbf{q}, \dot{\mathbf{q}}, \xi_i^*, \mathbb{X}) = \left\| \left(J_i(\mathbf{q})\dot{\mathbf{q}} + \dot{J}_i(\mathbf{q}, \dot{\mathbf{q}})\dot{\mathbf{q}} - \xi_i^* \right) \right\|^2, \qquad (2,\ \text{as printed})$$
#
# whose first term, $J_i\dot q$, is the frame's *velocity*. That cannot be meant: the next sentence calls $T_i$ "an acceleration task error", $\xi_i^*$ is "the reference task-space acceleration", and $J_i \dot q$ does not contain the unknown $\mathbb{X}$ at all, so the QP could not change it. Differentiating the frame's velocity $J_i\dot q$ gives its acceleration $J_i\ddot q + \dot J_i\dot q$, and that is what `vmwbc` uses ([Conventions](../docs/conventions.md#weights-once)):
#
# $$T_i = \left\lVert J_i \ddot q + \dot J_i \dot q - \xi_i^* \right\rVert^2_{W_i},$$
#
# weighted per DoF by the diagonal $W_i$ of eq. 6 (the $w_i$ of eq. 4, one per DoF). Each task returns it as a `TaskTerm`: the block of 𝕏 it acts on, a matrix $A_i$, a target $b_i$ and the diagonal of $W_i$, meaning
#
# $$T_i = (A_i \mathbb{X}_{block} - b_i)^T W_i (A_i \mathbb{X}_{block} - b_i), \qquad A_i = J_i,\ \ b_i = \xi_i^* - \dot J_i \dot q.$$
#
# We rebuild the left hand's term by hand at $t = 1.5$ s. At our state the robot is still at rest while the references have already moved on for 1.5 s, so the hand lags its trajectory: the cell prints its error $\epsilon$.
#
# The cell also prints the diagonal of $W_i$, one weight per axis x, y, z. Where the scaled variance of an axis reaches the clamp 0.99, its weight sits at the floor $(1 - 0.99)/\beta$; the cell says which axes do.

# %%
t = 1.5
left, right = hands
frame = state.frames[left.frame]
desired = left.reference(t)                                   # r_des, ṙ_des, r̈_des = ξ_des
epsilon = desired.position - frame.placement.translation
epsilon_rate = desired.velocity - frame.velocity_world[:3]
xi_star = desired.acceleration + left.kp * epsilon + left.kd * epsilon_rate   # eq. 3

term = left.term(state, t)
assert term.block == "qdd"                                    # J q̈: the term acts on q̈
np.testing.assert_array_equal(term.matrix, frame.jacobian_world[:3])
np.testing.assert_allclose(term.target, xi_star - frame.drift_world[:3])
np.testing.assert_allclose(term.weights, left.weighting(t))   # the diagonal of W_i, eq. 6
print(f"K_p = {left.kp}, K_d = {left.kd} (damping ratio {left.kd / (2 * np.sqrt(left.kp)):.3f});"
      f" posture: K_p = {balance.posture.kp}, K_d = {balance.posture.kd:.3f} = 2√K_p")
print(f"ε = {clean(epsilon)} m (|ε| = {np.linalg.norm(epsilon):.4f} m);"
      f"  A: {term.matrix.shape}, b: {term.target.shape}, W: {clean(term.weights)}")
floor = (1 - scenario.max_scaled_variance) / left.weighting.beta
at_floor = [axis for axis, w in zip("xyz", term.weights, strict=True) if np.isclose(w, floor)]
assert np.linalg.norm(epsilon) > 0 and term.weights.min() >= floor - 1e-12
print(f"the floor (1 − {scenario.max_scaled_variance})/β = {floor:.2f}; axes at it:",
      ", ".join(at_floor) or "none")

# %% [markdown]
# ## 3. The balance tasks
#
# The waist height task is a motion task like the hands' (one row: the waist's vertical acceleration), and the posture task has one row per joint. The CoP balancing task is the paper's "Zero Moment Point (ZMP) balancing" of §III-C (with the feet flat the ZMP and the CoP, the point of the ground through which the contact forces act, coincide: lesson 03a): "The objective of the ZMP balancing task is to maintain the Center of Pressure, or CoP, (x, y) coordinates at $(0, 0)$, its initial position." §III-A lists only the waist height and the hands; the package gives this scenario the CoP task too ([Conventions](../docs/conventions.md#balance)).
#
# The task acts on the contact wrenches, and `vmwbc` writes it with two choices of its own, not the paper's: its error scaled by $\omega^2/(mg)$, and a reference that follows the capture point ([Conventions](../docs/conventions.md#balance)). Two short primers explain both.
#
# ### Primer: the linear inverted pendulum (LIP)
#
# Lump the whole robot into its centre of mass $c$, kept at a constant height $z_c$, carried from the CoP $p$ on the ground (lesson 03a) by a massless leg. The ground's force on it points from $p$ to $c$; its vertical part holds the weight, $F_z = m g$ ($m$ the robot's mass, $g$ = 9.81 m/s²), so its horizontal part is $m g\,(c - p)/z_c$, and the horizontal motion of the CoM is
#
# $$\ddot c = \omega^2 (c - p), \qquad \omega = \sqrt{g / z_c}$$
#
# (horizontal $c$ and $p$, in the ground plane). It is linear, and unstable: the CoM accelerates *away* from the CoP, the more the further it is. $\omega$ (1/s) sets how fast; for the iCub $z_c$ is the height of its CoM standing.
#
# ### Primer: the capture point
#
# With the CoP held still, the LIP's solution is $c(t) - p = (c_0 - p)\cosh\omega t + (\dot c_0/\omega)\sinh\omega t$. Its diverging part has a name: the **capture point**
#
# $$\xi = c + \dot c/\omega,$$
#
# whose motion follows from the LIP: $\dot\xi = \dot c + \ddot c/\omega = \omega(\xi - p)$, while the CoM follows it stably, $\dot c = -\omega(c - \xi)$. So the capture point runs away from the CoP, and the CoM chases the capture point. If the CoP is put *on* the capture point, $\xi$ stays where it is and the CoM comes to rest above it: it is the point where the robot must press to stop. If it lies outside the polygon of support, no CoP can reach it, and the robot cannot stop without stepping. (This $\xi$ is not the $\xi_i^*$ of eq. 3, a reference acceleration; the two names come from two literatures.)
#
# The robot swaying forward at 0.3 m/s, its CoM starting above the CoP: the CoP kept under the CoM's starting point lets it run away; the CoP on the capture point stops it.

# %%
cop_task = balance.cop
z_c = robot.center_of_mass(q0)[2]
omega = np.sqrt(GRAVITY / z_c)
assert np.isclose(cop_task.omega, omega)                      # the task's ω is the LIP's

def lip_com(c0, c0_rate, p, t):
    # the LIP's CoM (one horizontal axis) under a CoP held at p
    return p + (c0 - p) * np.cosh(omega * t) + c0_rate / omega * np.sinh(omega * t)

c0, c0_rate = 0.0, 0.3                                        # m, m/s
xi0 = c0 + c0_rate / omega                                    # the capture point
times = np.linspace(0.0, 1.5, 151)
fig, ax = plt.subplots(figsize=(6, 3))
for p, label in ((c0, "CoP at the CoM's start"), (xi0, "CoP on the capture point")):
    ax.plot(times, lip_com(c0, c0_rate, p, times) * 100, label=label)
ax.axhline(xi0 * 100, color="k", lw=0.8, ls=":", label="capture point ξ")
ax.set(xlabel="t (s)", ylabel="CoM x (cm)", ylim=(-2, 3 * xi0 * 100))
ax.legend(fontsize=8)
plt.show()

runaway = lip_com(c0, c0_rate, c0, 0.5) - c0
settled = lip_com(c0, c0_rate, xi0, 1.5) - xi0
np.testing.assert_allclose(lip_com(c0, c0_rate, xi0, times) - xi0,
                           (c0 - xi0) * np.exp(-omega * times), atol=1e-12)   # ċ = −ω(c − ξ)
display(Markdown(
    f"The iCub's CoM stands at $z_c$ = {z_c:.3f} m, so $\\omega$ = {omega:.2f} s⁻¹"
    f" (a time constant $1/\\omega$ of {1000 / omega:.0f} ms). At {c0_rate} m/s the capture point"
    f" lies {xi0 * 100:.1f} cm ahead of the CoM. With the CoP at the CoM's start the CoM has gone"
    f" {runaway * 100:.0f} cm after 0.5 s, and keeps accelerating; with the CoP on the capture point"
    f" it is {abs(settled) * 1000:.2f} mm from it after 1.5 s, and closing in."))

# %% [markdown]
# ### The CoP task's term
#
# The CoP task keeps the CoP of the net contact wrench at a reference $p_{ref}$.
#
# **Linear in the wrenches.** The CoP is a ratio (lesson 03a: $p_x = -\tau_{O,y}/F_z$), but the error $F_z(p - p_{ref})$ is linear in $\mathbf{w}_e$, so it can be a term of the QP.
#
# **In the hand tasks' units** (the package's choice). Divided by the robot's weight $mg$ ($\approx F_z$) the error is in metres; multiplied by $\omega^2$ it becomes $\omega^2\,\delta p$, the CoM acceleration a CoP offset $\delta p$ causes in the LIP, in m/s² like the hand tasks' errors.
#
# **A reference that follows the capture point** (the package's choice). The paper's target is the initial CoP, $p_0$. A CoP pinned there cannot stop the CoM from running away (the primer), so `vmwbc` moves $p_{ref}$ with the capture point:
#
# $$p_{ref} = p_0 + (1 + k_\xi/\omega)(\xi - p_0).$$
#
# Put into the primer's $\dot\xi = \omega(\xi - p)$ with the CoP at $p_{ref}$, it gives $\dot\xi = -k_\xi(\xi - p_0)$: the capture point, and the CoM and the CoP with it, is brought back to $p_0$ at the rate $k_\xi$ (1/s, `capture_point_gain`). At rest over $p_0$, $p_{ref} = p_0$, the paper's target.
#
# **Where $p_0$ is.** The paper takes the initial CoP as its origin (0, 0); `vmwbc` takes the standing CoM's ground projection, printed below. We check the term on our state, and the rows of every term:

# %%
cop_term = cop_task.term(state, t)
to_world = sole_wrench_to_world(state, soles)                          # local wrenches → [F; τ_O]
x_ref, y_ref = cop_task.cop_reference(state)
by_hand = np.array([-to_world[4] - x_ref * to_world[2], to_world[3] - y_ref * to_world[2]])
np.testing.assert_allclose(cop_term.matrix, omega**2 / (robot.total_mass * GRAVITY) * by_hand)
np.testing.assert_allclose(cop_task.capture_point(state), state.com[:2] + state.com_velocity[:2] / omega)
p_0, k_xi = cop_task.reference, cop_task.capture_point_gain
np.testing.assert_allclose(cop_task.cop_reference(state),
                           p_0 + (1 + k_xi / omega) * (cop_task.capture_point(state) - p_0))
assert cop_term.block == "wrench"
standing_com = robot.center_of_mass(q0)[:2]
np.testing.assert_allclose(p_0, standing_com, atol=1e-9)             # p_0 is where the CoM stands
print(f"p_0 = {clean(p_0)} m, the standing CoM's (x, y) {clean(standing_com)} m; k_ξ = {k_xi} 1/s")

costs, rows = qp.terms(state, t)
for task, c in zip([*tasks, *["T0"] * 3], costs, strict=True):
    name = task if isinstance(task, str) else task.name
    print(f"{name:13s} block {c.block:6s} {c.matrix.shape[0]:2d} rows,"
          f" weights in [{c.weights.min():.2g}, {c.weights.max():.2g}]")

# %% [markdown]
# The last three terms are the regularisation $T_0$, one per block of 𝕏 (section 4).
#
# ## 4. The weights enter once, and $T_0$
#
# ### The weights enter once
#
# Eq. 4 sums $w_i T_i$; with per-DoF weights $W_i$ the term is $(A\mathbb{X} - b)^T W_i (A\mathbb{X} - b)$: **$W_i$ appears once, not squared** ([Conventions](../docs/conventions.md#weights-once)). Written as a least-squares residual, it is $\lVert W_i^{1/2} (A\mathbb{X} - b)\rVert^2$, with the square root of $W_i$. That is how `vmwbc`'s cvxpy formulation writes it (cvxpy: a Python library that states a convex optimisation problem as written and hands it to a solver); lesson 03c's appendix checks that its cost is the one with $W_i$ once.
#
# Expanded, the term adds $A^T W_i A$ to the QP's Hessian and $-A^T W_i b$ to its gradient: both are linear in $W_i$.
#
# ### The regularisation $T_0$
#
# Tasks constrain few directions of 𝕏 (a hand task has 3 rows), so the task terms alone leave the cost flat along many directions: infinitely many minimisers. §II-A adds "a regularization task, $T_0$, … to ensure a unique optimization solution with $w_0 \ll w_i$". `vmwbc` uses the values of the authors' later controller code (listed in [Conventions](../docs/conventions.md#authors-numbers); the paper gives none), the weights printed above:
#
# $$T_0 = 10^{-7}\lVert\ddot q\rVert^2 + 10^{-9}\lVert\mathbf{w}_e\rVert^2 + 10^{-8}\lVert\boldsymbol\tau\rVert^2,$$
#
# each a weight on one block. Eq. 4 as printed puts $w_0 T_0$ outside its ½; the package puts $T_0$ inside, like every task (lesson 03c's appendix), so these weights are the entries $T_0$ adds to the Hessian.
#
# We add up $A^T W A$ over the task terms, then over every term: without $T_0$ the Hessian over 𝕏 is singular; with it, it is positive definite, and the QP is strictly convex: one minimiser — though along some directions the cost is barely curved (its smallest eigenvalue is printed), which lesson 03c meets. Singular over all of 𝕏 is not yet the point: the equality rows of lesson 03a fix τ once q̈ and the wrenches are known (the equations of motion) and hold the feet still (conditions on q̈), so only the directions they leave free matter (the cell counts them). The cell then asks which directions the equality rows leave free *and* the tasks leave flat: those are what $T_0$ really settles.

# %%
def hessian(terms):
    # Σ A^T W A of the terms, over all of X
    H = np.zeros((layout.size, layout.size))
    for c in terms:
        block = layout.block(c.block)
        H[block, block] += c.matrix.T @ np.diag(c.weights) @ c.matrix    # W once
    return H

H_tasks, H_all = hessian(costs[:len(tasks)]), hessian(costs)
rank = np.linalg.matrix_rank(H_tasks)
smallest = np.linalg.eigvalsh(H_all).min()
print(f"tasks only: rank {rank} of {layout.size};"
      f" with T0: smallest eigenvalue {smallest:.1e}")
assert rank < layout.size and smallest > 0.0
ranks = {task.name: np.linalg.matrix_rank(hessian([c]))
         for task, c in zip(tasks, costs[:len(tasks)], strict=True)}
print("X:", " + ".join(f"{layout.block_size(b)} {b}" for b in ("qdd", "wrench", "tau")),
      f"= {layout.size}; rank of each task's term:",
      ", ".join(f"{name} {r}" for name, r in ranks.items()),
      f"(sum {sum(ranks.values())}: terms can share directions, so the sum may exceed the rank)")
assert sum(ranks.values()) >= rank

def equality_matrix(constraint_rows):
    # the equality rows over all of X, blocks in X's order
    return np.vstack([np.hstack([r.blocks.get(b, np.zeros((len(r.bound), layout.block_size(b))))
                                 for b in BLOCKS])
                      for r in constraint_rows if r.equality])

free = null_space(equality_matrix(rows))             # directions the equality rows leave free
# ... and the tasks leave flat (a curvature below 1e-9 of the largest counts as none)
flat = free @ null_space(free.T @ H_tasks @ free, rcond=1e-9)
qdd_part = np.linalg.norm(flat[layout.block("qdd")], axis=0).max()
wrench_part = np.linalg.norm(flat[layout.block("wrench")], axis=0).min()
print(f"directions the equality rows leave free: {free.shape[1]}; of them flat for the tasks:"
      f" {flat.shape[1]}; in each of these unit directions, the q̈ part below 1e-8:"
      f" {qdd_part < 1e-8}, the wrench part above 0.1: {wrench_part > 0.1}")
reasons.say("flat", f"Where the equality rows leave 𝕏 free, the tasks alone leave {flat.shape[1]} "
            "directions flat, and along none of them does the motion q̈ change: only the soles' "
            "wrenches change, with the torques that go with them. The feet can push against each "
            "other more or less without anything moving (the internal forces, [Conventions]"
            "(../docs/conventions.md#internal-force)); those directions are what $T_0$ settles.",
            holds=flat.shape[1] > 0 and qdd_part < 1e-8 and wrench_part > 0.1)

# %% [markdown]
# ## Summary

# %%
display(Markdown(f"""
- **Cost**: each task's $(A\\mathbb{{X}} - b)^T W (A\\mathbb{{X}} - b)$, with $A = J$, $b = \\xi^* - \\dot J\\dot q$ and $\\xi^*$ the PD of eq. 3 — the acceleration $J\\ddot q + \\dot J\\dot q$, where the paper's eq. 2 prints $J\\dot q$ — and $W$ once, not squared.
- **Balance**: the CoP task's error is the CoM acceleration a CoP offset causes in the linear inverted pendulum, $\\omega^2\\delta p$ with $\\omega = \\sqrt{{g/z_c}}$ = {omega:.2f} s⁻¹ here; its reference follows the capture point $\\xi = c + \\dot c/\\omega$, the point where the CoP must be for the CoM to stop. The task, keeping the CoP at its initial position, is the paper's ZMP balancing; the $\\omega^2$ scaling and the capture point are the package's choices ([Conventions](../docs/conventions.md#balance)).
- **$T_0$** makes the minimiser unique: the task terms alone leave the Hessian of rank {rank} of {layout.size}; with $T_0$ its smallest eigenvalue is {smallest:.1e}.
"""))

# %% [markdown]
# **Next:** [`03c_solving_the_qp`](03c_solving_the_qp.ipynb) — one solve of this QP taken apart (the dynamics residual, the contact forces, the active constraints), and one task traded against another by its weight.
