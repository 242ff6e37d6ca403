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
# # 03 — The whole-body QP on the iCub, one term at a time
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §II-A (eqs. 2–4), §II-C (the weights $W_i$ of eq. 6) and §III (the simulated 32-DoF iCub).*
#
# The weights of notebook 02 act through one optimisation problem, solved at every control step. §II-A writes it as
#
# $$\underset{\mathbb{X}}{\operatorname{argmin}}\ \frac12 \sum_{i=1}^{n_T} w_i T_i + w_0 T_0 \quad\text{subject to}\quad G\mathbb{X} \preceq \mathbf{h},\quad A\mathbb{X} = \mathbf{b} \qquad (4)$$
#
# over the dynamic variable $\mathbb{X} = [\ddot{\mathbf{q}}^T, \mathbf{w}_e^T, \boldsymbol\tau^T]^T$: joint-space accelerations, external (contact) wrenches and joint torques. The paper leaves $G$, $\mathbf{h}$, $A$, $\mathbf{b}$ to "considerations such as contacts, joint limits, and actuator limits"; this notebook builds every piece `vmwbc` uses, checks each against the library, then solves the problem once and reads its solution.
#
# In this notebook you will:
#
# 1. lay out the variable $\mathbb{X}$ and load the iCub model in its standing posture;
# 2. compute the rigid-body quantities of one state: $M(q)$, $h(q, \dot q)$, the frames' Jacobians;
# 3. write the **equalities** $A\mathbb{X} = \mathbf{b}$: the equations of motion and the rigid contacts of the soles;
# 4. write the **inequalities** $G\mathbb{X} \preceq \mathbf{h}$: friction cones, sole CoP limits, torque limits, joint limits;
# 5. write the **task terms** (eq. 2 with $\xi^*$ of eq. 3, the weights $W_i$ entering once) and the regularisation $T_0$;
# 6. solve once and inspect the solution: the dynamics residual, the active inequality rows, and what changing one hand's weight changes;
# 7. compare the cvxpy formulation, the readable specification over all 82 unknowns, with the fast dense path, which solves the same problem in 50 unknowns after eliminating τ.
#
# No simulation runs here: everything happens at one (or two) states of the model.

# %%
from pathlib import Path

import numpy as np
import pinocchio as pin

from vmwbc import (
    ControllerSettings,
    Scenario,
    VariableLayout,
    WholeBodyQP,
    load_posture,
    load_robot,
)
from vmwbc.runs.runner import balance_tasks, hand_tasks
from vmwbc.runs.scenario import BalanceSpec, HandTaskSpec
from vmwbc.wbc import constraints, dense_qp
from vmwbc.wbc.layout import BLOCKS, joint_selection
from vmwbc.wbc.tasks import sole_wrench_to_world

np.set_printoptions(precision=4, suppress=True)


def clean(x):
    # x rounded for printing, without the sign of a rounded-away -0
    return np.round(x, 4) + 0.0


# %% [markdown]
# ## 1. The robot and the variable 𝕏
#
# The paper's iCub has 32 actuated DoF (§III). `load_robot()` builds its Pinocchio model from the official URDF (`icub-models`) with a **free-flyer** base: the waist floats, so the configuration is $q = [p, \text{quat}, \theta]$ ($n_q = 7 + 32 = 39$) and the velocity $\dot q = [v_b, \omega_b, \dot\theta]$ ($n_v = 6 + 32 = 38$). Only the 32 joints have motors; the base's 6 DoF are moved by the contact forces alone.
#
# `robot.standing_configuration(load_posture())` places the robot with knees slightly bent, arms a little forward, both soles flat on the ground $z = 0$, the world's x axis pointing forward, y to the left.

# %%
robot = load_robot()
q0 = robot.standing_configuration(load_posture())
v0 = np.zeros(robot.nv)

print(f"n_q = {robot.nq}, n_v = {robot.nv}, n_a = {robot.na} actuated joints,"
      f" mass {robot.total_mass:.2f} kg")
print("operational frames:", ", ".join(robot.frame_ids))
for sole in ("left_sole", "right_sole"):
    print(f"{sole} at", clean(robot.frame_position(q0, sole)))
assert (robot.nq, robot.nv, robot.na) == (39, 38, 32)

# %% [markdown]
# The iCub stands on two soles, each in rigid contact: each exerts a wrench $[f; m]$ (force then moment, 6 numbers, in the sole's own frame at its origin). So $\mathbf{w}_e$ has $2 \times 6 = 12$ entries and
#
# $$\mathbb{X} = [\ddot q\ (38),\ \mathbf{w}_e\ (12),\ \boldsymbol\tau\ (32)] \in \mathbb{R}^{82}.$$
#
# `VariableLayout` says where each block sits.

# %%
layout = VariableLayout(nv=robot.nv, n_wrench=6 * 2, na=robot.na)
for block in BLOCKS:
    print(f"{block:6s} X[{layout.block(block).start:2d}:{layout.block(block).stop:2d}]"
          f"  ({layout.block_size(block)} entries)")
print("size of X:", layout.size)
assert layout.size == 82


# %% [markdown]
# ## 2. The tasks, and the model at one state
#
# We take a two-hand reaching task in the spirit of the **constrained configuration** scenario (§III-A), written down here rather than read from `data/scenarios/` so that this notebook's numbers do not move when the scenario files are tuned. It is a `Scenario` like the ones the files hold, and its tasks are built exactly as `vmwbc.runs.runner` builds them:
#
# - `hand_tasks`: the left and right hand tasks, each following its waypoint trajectory (one intermediate waypoint, then the goal) with variable weights (eq. 6, β = 1, one shared normaliser — notebook 02);
# - `balance_tasks`: the waist height task of §III-A (static weight 1), CoP balancing (weight 1) and a posture task (weight $10^{-4}$) that only decides what the others leave free.
#
# `WholeBodyQP(robot, tasks)` builds eq. 4 for them. Its `dynamics(q, v)` runs Pinocchio once and returns a `DynamicsState`: the mass matrix $M(q)$, the nonlinear effects $h(q, \dot q)$ (Coriolis, centrifugal and gravity terms), the centre of mass and, for every frame, its placement, Jacobian $J$ and drift $\dot J \dot q$.
#
# Our state is the robot standing still: $q = q_0$, $\dot q = 0$.

# %%
def reach(name, side):
    # a hand task: an intermediate waypoint at 3.0 s, the goal far forward at 6.0 s (β = 1)
    return HandTaskSpec(name, times=np.array([0.0, 3.0, 6.0]),
                        waypoints=np.array([[0.40, side * 0.25, 0.75], [0.55, side * 0.20, 0.78]]),
                        via=None, beta=1.0, kp=40.0, kd=12.6)

scenario = Scenario(
    name="notebook_reach", title="two-hand reach (notebook 03)", claims="constrained_configuration",
    path=Path("notebooks/03_whole_body_qp.ipynb"),
    hands=(reach("left_hand", +1.0), reach("right_hand", -1.0)),
    balance=BalanceSpec(waist_height_weight=1.0, cop_weight=1.0, cop_limits=True, posture_kp=10.0),
    control_rate=200.0, goal_margin=0.03, max_scaled_variance=0.99, deactivate_at_goal=False,
    shared_normalizer=True, extra_time=1.0)
hands = hand_tasks(scenario, robot, q0, "variable")
balance = balance_tasks(robot, q0, scenario.balance.waist_height_weight,
                        scenario.balance.cop_weight, scenario.balance.posture_kp)
tasks = [*hands, *balance]
settings = ControllerSettings(cop_limits=scenario.balance.cop_limits)   # as run_scenario does
qp = WholeBodyQP(robot, tasks, settings)
state = qp.dynamics(q0, v0)

print("tasks:", ", ".join(task.name for task in tasks))
print("M:", state.mass_matrix.shape, " h:", state.nonlinear_effects.shape,
      " frames:", ", ".join(state.frames))

# %% [markdown]
# Two checks on the model. $M$ is symmetric positive definite (kinetic energy $\tfrac12 \dot q^T M \dot q > 0$ for any motion). At rest the Coriolis and centrifugal terms vanish and $h$ is the gravity term alone; its base part is the robot's weight $m g$, expressed in the waist frame.

# %%
M, h = state.mass_matrix, state.nonlinear_effects
assert np.allclose(M, M.T) and np.linalg.eigvalsh(M).min() > 0.0
np.testing.assert_allclose(h, pin.computeGeneralizedGravity(robot.model, robot.data, q0), atol=1e-9)
print(f"smallest eigenvalue of M: {np.linalg.eigvalsh(M).min():.2e}")
print(f"|h_base force| = {np.linalg.norm(h[:3]):.2f} N,  m g = {robot.total_mass * 9.81:.2f} N")
np.testing.assert_allclose(np.linalg.norm(h[:3]), robot.total_mass * 9.81, rtol=1e-3)

# %% [markdown]
# ## 3. Equalities $A\mathbb{X} = \mathbf{b}$
#
# ### The equations of motion
#
# §II-A: "the dynamic variable allows the dynamic equations of motion to be represented as the equality constraint". They are
#
# $$M(q)\,\ddot q + h(q, \dot q) = S^T \boldsymbol\tau + J_c^T \mathbf{w}_e, \qquad S = [0_{32\times 6}\ \ I_{32}],$$
#
# with $J_c$ the soles' Jacobians stacked (in their own frames, to match their local wrenches). Moved to the form $A\mathbb{X} = \mathbf{b}$: $M\ddot q - J_c^T\mathbf{w}_e - S^T\boldsymbol\tau = -h$, 38 rows. `constraints.equations_of_motion` returns them as a `ConstraintRows`: a name, one matrix per block of 𝕏, the bound, and whether it is an equality.

# %%
soles = qp.soles
dynamics_rows = constraints.equations_of_motion(state, soles, robot.na)
J_c = np.vstack([state.frames[s].jacobian_local for s in soles])        # (12, 38)
S = joint_selection(robot.nv, robot.na)                                  # (32, 38)

np.testing.assert_array_equal(dynamics_rows.blocks["qdd"], M)
np.testing.assert_array_equal(dynamics_rows.blocks["wrench"], -J_c.T)
np.testing.assert_array_equal(dynamics_rows.blocks["tau"], -S.T)
np.testing.assert_array_equal(dynamics_rows.bound, -h)
print(dynamics_rows.name, {b: m.shape for b, m in dynamics_rows.blocks.items()},
      "equality" if dynamics_rows.equality else "inequality")
print("torque columns in the 6 base rows:", np.abs(S.T[:6]).sum())

# %% [markdown]
# The first 6 rows — the floating base — have no torque at all: **the robot is under-actuated**. No motor can push the waist; only the contact wrenches can. This is why balance is a matter of the wrenches, and why the CoP task of §III-C is written on $\mathbf{w}_e$.
#
# ### Rigid contacts
#
# A sole in contact does not move: its spatial acceleration is zero, $J_c \ddot q + \dot J_c \dot q = 0$. `vmwbc` adds a damping $-K_c J_c \dot q$ ($K_c = 10$ s⁻¹) on the right-hand side, so that the small velocity integration leaves behind is brought back to zero instead of accumulating into slip. At rest the right-hand side is zero.

# %%
contact_rows = constraints.rigid_contacts(state, soles, settings.contact_damping)
drift = np.concatenate([state.frames[s].drift_local for s in soles])
np.testing.assert_array_equal(contact_rows.blocks["qdd"], J_c)
np.testing.assert_allclose(contact_rows.bound, -drift - settings.contact_damping * J_c @ v0)
assert np.abs(contact_rows.bound).max() == 0.0          # at rest: J_c q̈ = 0
print(contact_rows.name, {b: m.shape for b, m in contact_rows.blocks.items()},
      f"K_c = {settings.contact_damping} 1/s")
print("equality rows in all:", dynamics_rows.bound.size + contact_rows.bound.size)

# %% [markdown]
# ## 4. Inequalities $G\mathbb{X} \preceq \mathbf{h}$
#
# ### Friction cones
#
# The ground can push but not pull, and friction holds only within a cone: with $f = [f_x, f_y, f_z]$ in the sole frame ($z$ the normal),
#
# $$f_z \ge f_{min}, \qquad |f_x| \le \mu f_z, \qquad |f_y| \le \mu f_z,$$
#
# a pyramid *circumscribed* about the cone $\lVert f_{xy}\rVert \le \mu f_z$ (its faces touch the cone along the x and y axes, so diagonally it lets through up to $\sqrt 2\,\mu f_z$, a little more than the cone): 5 linear rows per sole, $\mu = 0.7$, $f_{min} = 1$ N. We check them on two wrenches: each sole carrying half the weight straight down (inside), and the same with a sideways push larger than $\mu f_z$ (outside).

# %%
friction_rows = constraints.friction_cones(len(soles), settings.friction, settings.min_normal_force)
G_f, h_f = friction_rows.blocks["wrench"], friction_rows.bound
half_weight = robot.total_mass * 9.81 / 2.0
standing = np.tile([0.0, 0.0, half_weight, 0.0, 0.0, 0.0], 2)            # [f; m] per sole
sliding = standing.copy()
sliding[0] = 1.2 * settings.friction * half_weight                          # |f_x| > μ f_z, left

print("rows per sole:\n", G_f[:5, :6])
assert np.all(G_f @ standing <= h_f) and not np.all(G_f @ sliding <= h_f)
print(f"μ = {settings.friction}: the standing wrench is inside, the sliding one is not")

# %% [markdown]
# ### Sole CoP limits
#
# Each sole's centre of pressure must stay under the sole: in the sole frame it is $(-m_y/f_z,\ m_x/f_z)$, and since $f_z > 0$ the limits of the contact face's rectangle $[x_-, x_+]\times[y_-, y_+]$ are linear in the wrench: $x_- f_z \le -m_y \le x_+ f_z$, $y_- f_z \le m_x \le y_+ f_z$ — 4 rows per sole. If the CoP reaches an edge, the foot starts to tip over it.
#
# In the constrained-configuration scenario, and in our notebook scenario, these are hard constraints (`cop_limits = true`); in the balance-perturbation scenario they are off, because there balance is a *task* that a demanding hand can perturb ([Conventions](../README.md#balance)).

# %%
corners = robot.sole_corners["left_sole"]                                 # (4, 3), sole frame
print(f"left sole contact face: x in [{corners[:, 0].min():.4f}, {corners[:, 0].max():.4f}] m,"
      f" y in [{corners[:, 1].min():.4f}, {corners[:, 1].max():.4f}] m")
cop_rows = constraints.sole_cop_limits([robot.sole_corners[s] for s in soles])
G_c, h_c = cop_rows.blocks["wrench"], cop_rows.bound

def wrench_with_cop(x, y, fz=half_weight):
    # a sole wrench [f; m] whose CoP, in the sole frame, is at (x, y): m_x = y f_z, m_y = -x f_z
    return np.array([0.0, 0.0, fz, y * fz, -x * fz, 0.0])

centred = np.concatenate([wrench_with_cop(0.02, 0.0), wrench_with_cop(0.02, 0.0)])
beyond_toe = np.concatenate([wrench_with_cop(0.12, 0.0), wrench_with_cop(0.02, 0.0)])
assert np.all(G_c @ centred <= h_c) and not np.all(G_c @ beyond_toe <= h_c)
print("CoP at 2 cm: inside; CoP at 12 cm (beyond the toe, left sole): violates",
      int(np.sum(G_c @ beyond_toe > h_c)), "row")

# %% [markdown]
# ### Torque limits
#
# $-\boldsymbol\tau_{max} \le \boldsymbol\tau \le \boldsymbol\tau_{max}$, with the URDF's effort limits: 64 rows. Note what the official URDF holds: realistic limits on the legs, but a placeholder of 50 000 N·m on the torso, arms and neck — for those joints the constraint is in effect absent.

# %%
torque_rows = constraints.torque_limits(robot.effort_limit)
legs = [n for n in robot.joint_names if n[2:].startswith(("hip", "knee", "ankle"))]
upper = [n for n in robot.joint_names if n not in legs]
limit = dict(zip(robot.joint_names, robot.effort_limit, strict=True))
print("leg limits [N·m]:       ", sorted({float(limit[n]) for n in legs}))
print("upper-body limits [N·m]:", sorted({float(limit[n]) for n in upper}))
assert torque_rows.bound.size == 2 * robot.na and len(legs) == 12

# %% [markdown]
# ### Joint limits, as acceleration bounds
#
# 𝕏 holds accelerations, not positions, so a joint limit $q_- \le q \le q_+$ must be turned into a bound on $\ddot q$. If joint $j$ keeps a constant acceleration over a horizon $T$, it ends at $q + \dot q T + \ddot q T^2/2$; keeping that within the limits gives
#
# $$\frac{2(q_- - q - \dot q T)}{T^2} \le \ddot q_j \le \frac{2(q_+ - q - \dot q T)}{T^2}, \qquad T = 0.05\ \text{s}.$$
#
# Far from its limits a joint may accelerate freely; close to a limit and moving toward it, the bound forces it to brake. The interval is never empty (its width is $2(q_+ - q_-)/T^2$), so the QP stays feasible even after an overshoot.

# %%
T = settings.limit_horizon
limit_rows = constraints.joint_limits(state, robot.position_lower, robot.position_upper, T)
j = robot.joint_names.index("l_elbow")
upper_bound, lower_bound = limit_rows.bound[j], -limit_rows.bound[robot.na + j]
np.testing.assert_allclose(upper_bound, 2 * (robot.position_upper[j] - q0[7 + j]) / T**2)
print(f"l_elbow at {np.degrees(q0[7 + j]):.0f} deg, limits"
      f" [{np.degrees(robot.position_lower[j]):.0f},"
      f" {np.degrees(robot.position_upper[j]):.0f}] deg:"
      f" {lower_bound:.0f} <= q̈ <= {upper_bound:.0f} rad/s²")

q_near = q0.copy()
q_near[7 + j] = robot.position_upper[j] - np.radians(1.0)      # 1 deg from its upper limit
v_near = v0.copy()
v_near[6 + j] = 1.0                                             # moving toward it at 1 rad/s
near = constraints.joint_limits(qp.dynamics(q_near, v_near), robot.position_lower,
                                robot.position_upper, T)
print(f"1 deg from the upper limit at 1 rad/s: q̈ <= {near.bound[j]:.0f} rad/s² (it must brake)")
assert near.bound[j] < 0.0

# %% [markdown]
# All the constraints together — this is the list the controller assembles at every step, `qp.terms(state, t)`, and the same rows we just built one by one:

# %%
t = 1.5
costs, rows = qp.terms(state, t)
for row in rows:
    print(f"{row.name:15s} {row.bound.size:3d} {'equality' if row.equality else 'inequality'}"
          f" rows on {', '.join(row.blocks)}")
mine = [dynamics_rows, contact_rows, limit_rows, friction_rows, torque_rows, cop_rows]
for built, used in zip(mine, rows, strict=True):
    assert built.name == used.name
    np.testing.assert_array_equal(built.bound, used.bound)

# %% [markdown]
# ## 5. The cost: task terms and $T_0$
#
# ### A task's term (eqs. 2–3)
#
# A motion task asks the acceleration of a frame to equal a reference $\xi_i^*$ (eq. 2):
#
# $$T_i = \left\lVert J_i \ddot q + \dot J_i \dot q - \xi_i^* \right\rVert^2_{W_i}, \qquad \xi_i^* = \xi_{des_i} + K_p \epsilon_i + K_d \dot\epsilon_i \qquad (3)$$
#
# (the first term is the Jacobian times the *acceleration*, $J_i\ddot q$: $T_i$ is "an acceleration task error", §II-A). $\xi_{des}$ is the trajectory's acceleration, $\epsilon = r_{des}(t) - p(q)$ the position error, $\dot\epsilon$ its rate. Each task returns it as a `TaskTerm`: the block of 𝕏 it acts on, a matrix $A_i$, a target $b_i$ and the diagonal of $W_i$, meaning
#
# $$T_i = (A_i \mathbb{X}_{block} - b_i)^T W_i (A_i \mathbb{X}_{block} - b_i), \qquad A_i = J_i,\ \ b_i = \xi_i^* - \dot J_i \dot q.$$
#
# We rebuild the left hand's term by hand at $t = 1.5$ s. At our state the robot is still at rest while the references have already moved on for 1.5 s: the hands lag their trajectories, as they do in the paper's experiments where errors accumulate.

# %%
left = hands[0]
frame = state.frames[left.frame]
desired = left.reference(t)                                   # r_des, ṙ_des, r̈_des = ξ_des
epsilon = desired.position - frame.placement.translation
epsilon_rate = desired.velocity - frame.velocity_world[:3]
xi_star = desired.acceleration + left.kp * epsilon + left.kd * epsilon_rate   # eq. 3

term = left.term(state, t)
assert term.block == "qdd"
np.testing.assert_array_equal(term.matrix, frame.jacobian_world[:3])
np.testing.assert_allclose(term.target, xi_star - frame.drift_world[:3])
np.testing.assert_allclose(term.weights, left.weighting(t))   # the diagonal of W_i, eq. 6
print(f"K_p = {left.kp}, K_d = {left.kd};  A: {term.matrix.shape}, b: {term.target.shape}")

# %% [markdown]
# The other tasks, in the same form. The CoP task acts on the **wrench** block: the CoP of the net contact wrench is a ratio, but the error $F_z(p - p_{ref})$ is linear in $\mathbf{w}_e$ (see its docstring, `vmwbc.wbc.tasks.CoPTask`). The posture task has one row per joint and a tiny weight. The last three terms are the regularisation $T_0$, one per block.

# %%
for task, c in zip([*tasks, *["T0"] * 3], costs, strict=True):
    name = task if isinstance(task, str) else task.name
    print(f"{name:13s} block {c.block:6s} {c.matrix.shape[0]:2d} rows,"
          f" weights in [{c.weights.min():.2g}, {c.weights.max():.2g}]")

# %% [markdown]
# ### The weights enter once
#
# Eq. 4 sums $w_i T_i$; with per-DoF weights $W_i$ the term is $(A\mathbb{X} - b)^T W_i (A\mathbb{X} - b)$: **$W_i$ appears once, not squared** ([Conventions](../README.md#weights-once)). Written as a least-squares residual, it is $\lVert W_i^{1/2} (A\mathbb{X} - b)\rVert^2$: the cvxpy formulation folds $\sqrt{W_i}$ into its parameters for exactly this reason. Expanded, the term adds $A^T W_i A$ to the QP's Hessian and $-A^T W_i b$ to its gradient. A weight twice as large doubles the term's pull — not quadruples it.
#
# ### The fast path eliminates τ
#
# `dense_qp.assemble` builds these dense $H$ and $f$ for the fast path, with one change of unknowns. The 32 **actuated** rows of the equations of motion, $M_a\ddot q - J_{c,a}^T\mathbf{w}_e - \boldsymbol\tau = -h_a$ (the rows of $M$, $J_c^T$, $h$ below the 6 base rows), give the torques as an affine function of the other two blocks:
#
# $$\boldsymbol\tau = T\mathbf{y} + \mathbf{t}_0, \qquad \mathbf{y} = [\ddot q;\ \mathbf{w}_e] \in \mathbb{R}^{50},\quad T = [M_a,\ -J_{c,a}^T],\quad \mathbf{t}_0 = h_a.$$
#
# Substituting it wherever τ appears leaves a QP in $\mathbf{y}$ alone: 50 unknowns instead of 82, the same minimiser. A term on $\mathbb{X}_{q̈}$ or $\mathbb{X}_{w}$ is unchanged; a term $(A\boldsymbol\tau - b)^T W (A\boldsymbol\tau - b)$ on τ (only $T_0$ has one) becomes a term in $\mathbf{y}$ with $AT$ for $A$ and $b - A\mathbf{t}_0$ for $b$. `assemble` returns the `DenseQP` in $\mathbf{y}$ and the `TorqueMap` $(T, \mathbf{t}_0)$; we rebuild both by hand.

# %%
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
print("T:", torque_map.matrix.shape, " H:", problem.hessian.shape, " A:", problem.eq_matrix.shape,
      " G:", problem.ineq_matrix.shape)

# %% [markdown]
# ### The regularisation $T_0$
#
# Tasks constrain few directions of 𝕏 (a hand task has 3 rows for 82 unknowns), so the task terms alone leave the cost flat along many directions: infinitely many minimisers. §II-A adds "a regularization task, $T_0$, … to ensure a unique optimization solution with $w_0 \ll w_i$". `vmwbc` uses the authors' values ([Conventions](../README.md#authors-numbers)):
#
# $$w_0 T_0 = 10^{-7}\lVert\ddot q\rVert^2 + 10^{-9}\lVert\mathbf{w}_e\rVert^2 + 10^{-8}\lVert\boldsymbol\tau\rVert^2.$$
#
# Over 𝕏, without $T_0$ the Hessian is singular (τ, for one, appears in no task at all); with it, positive definite, and the QP is strictly convex. The same holds in $\mathbf{y}$: the task terms alone leave directions of $\mathbf{y}$ flat, and the fast path's Hessian, which holds $T_0$ with its τ part turned into $10^{-8}\,T^T T$, is positive definite, as DAQP requires.

# %%
n_task_terms = len(tasks)
H_tasks = np.zeros((layout.size, layout.size))                            # over all of X (82)
for c in costs[:n_task_terms]:
    block = layout.block(c.block)
    H_tasks[block, block] += c.matrix.T @ np.diag(c.weights) @ c.matrix
rank = np.linalg.matrix_rank(H_tasks)
rank_y = np.linalg.matrix_rank(H_tasks[:n_y, :n_y])                        # no task is on τ
smallest = np.linalg.eigvalsh(problem.hessian).min()
print(f"tasks only: rank {rank} of {layout.size} over X, {rank_y} of {n_y} over y")
print(f"fast path's H (in y, with T0): smallest eigenvalue {smallest:.1e}")
assert rank < layout.size and rank_y < n_y and smallest > 0.0

# %% [markdown]
# ## 6. One solve
#
# `qp.solve(state, t)` assembles all of the above and solves it (here with the dense fast path and the DAQP solver: it solves for $\mathbf{y}$, then $\boldsymbol\tau = T\mathbf{y} + \mathbf{t}_0$). It returns a `QPSolution` with the three blocks of 𝕏 and a status.
#
# **The dynamics residual.** The solution must satisfy the equations of motion to machine precision: $M\ddot q + h - S^T\boldsymbol\tau - J_c^T\mathbf{w}_e \approx 0$.

# %%
solution = qp.solve(state, t)
assert solution.success
residual = M @ solution.qdd + h - S.T @ solution.tau - J_c.T @ solution.wrench
print("status:", solution.status)
print(f"max |M q̈ + h − Sᵀτ − J_cᵀ w_e| below 1e-6: {np.abs(residual).max() < 1e-6}")
assert np.abs(residual).max() < 1e-6
assert np.abs(J_c @ solution.qdd + drift).max() < 1e-6        # the soles do not accelerate

# %% [markdown]
# The soles carry the robot: their normal forces add up to its weight (plus the small vertical acceleration of its CoM).

# %%
forces = solution.wrench.reshape(2, 6)
for sole, w in zip(soles, forces, strict=True):
    print(f"{sole}: f_z = {w[2]:6.1f} N")
print(f"sum {forces[:, 2].sum():.1f} N, weight {robot.total_mass * 9.81:.1f} N")
np.testing.assert_allclose(forces[:, 2].sum(), robot.total_mass * 9.81, rtol=0.05)


# %% [markdown]
# **Which inequalities are active?** A row of $G\mathbb{X} \preceq \mathbf{h}$ is *active* when it holds with equality: the solution is pressed against it, and without it the solution would be different. `dense_qp.assemble` writes the inequality rows on $\mathbf{y}$, in the order of `rows` (joint limits, friction, torque limits, sole CoP), so each row of `ineq_matrix` can be named after its `ConstraintRows` group and its place in it. The torque limits $\pm\boldsymbol\tau \le \boldsymbol\tau_{max}$ are among them as rows of $T$: $\pm(T\mathbf{y} + \mathbf{t}_0) \le \boldsymbol\tau_{max}$.

# %%
def row_names(rows):
    # one name per inequality row, in the order of DenseQP.ineq_matrix
    names = []
    for row in rows:
        if row.equality:
            continue
        for k in range(row.bound.size):
            if row.name in ("joint_limits", "torque_limits"):
                side = "upper" if k < robot.na else "lower"
                names.append(f"{row.name}: {robot.joint_names[k % robot.na]} {side}")
            elif row.name == "friction":
                face = ("f_z >= f_min", "f_x <= mu f_z", "-f_x <= mu f_z",
                        "f_y <= mu f_z", "-f_y <= mu f_z")[k % 5]
                names.append(f"friction: {soles[k // 5]} {face}")
            else:  # sole_cop
                edge = ("CoP x <= x+ (toe)", "CoP x >= x- (heel)",
                        "CoP y <= y+", "CoP y >= y-")[k % 4]
                names.append(f"sole_cop: {soles[k // 4]} {edge}")
    return names

def active_rows(qp, state, t, solution, tol=1e-7):
    costs, rows = qp.terms(state, t)
    problem, torque_map = dense_qp.assemble(qp.layout, costs, rows)
    y = np.concatenate([solution.qdd, solution.wrench])         # the fast path's unknowns
    np.testing.assert_allclose(torque_map.torques(y), solution.tau, atol=1e-9)
    slack = problem.ineq_bound - problem.ineq_matrix @ y
    assert slack.min() > -1e-6                      # every inequality holds
    names = row_names(rows)
    assert len(names) == problem.ineq_bound.size
    return [names[k] for k in np.flatnonzero(slack < tol)]

print("inequality rows:", problem.ineq_bound.size, "; active at this state:",
      active_rows(qp, state, t, solution) or "none")

# %% [markdown]
# None: standing still, with the hands only a little behind their references, the robot is far from every limit, and the solution is decided by the tasks alone. To see constraints at work, take a second state: the same posture, but the body **swaying forward** at 0.3 m/s, feet still on the ground — the velocity $\dot q$ of least norm with $J_c \dot q = 0$ (soles at rest) and a CoM velocity of 0.3 m/s along x. The CoP task then asks for a CoP ahead of the toes, to catch the capture point $c + \dot c/\omega$ (see `CoPTask`); the hard sole CoP limits stop it at the edge of the feet.

# %%
J_com = pin.jacobianCenterOfMass(robot.model, robot.data, q0)
v_sway = np.linalg.lstsq(np.vstack([J_c, J_com]),
                         np.concatenate([np.zeros(12), [0.3, 0.0, 0.0]]), rcond=None)[0]
sway = qp.dynamics(q0, v_sway)
cop_task = balance[1]
assert np.abs(J_c @ v_sway).max() < 1e-12
print("CoM velocity:", clean(sway.com_velocity), " CoP the task asks for (x, y):",
      clean(cop_task.cop_reference(sway)))

sway_solution = qp.solve(sway, t)
assert sway_solution.success
active = active_rows(qp, sway, t, sway_solution)
print("active rows:")
for name in active:
    print("   ", name)
cop = cop_task.cop(sole_wrench_to_world(sway, soles) @ sway_solution.wrench)
print("CoP of the solution (x, y):", clean(cop), f" toe at x = {corners[:, 0].max():.4f}")
assert any(name.startswith("sole_cop") for name in active)

# %% [markdown]
# The solution presses both soles' CoPs against their front edge (the toe rows), into a corner of it: the CoP task wants more than the feet can give, and the constraint wins — a hard constraint always beats a task. Without these rows (`cop_limits=False`, the balance-perturbation setting) the same QP would place the CoP beyond the toes, which the real feet cannot do: the robot would start to tip over. We check it:

# %%
free = WholeBodyQP(robot, tasks, ControllerSettings(cop_limits=False))
free_solution = free.solve(sway, t)
assert free_solution.success
free_cop = cop_task.cop(sole_wrench_to_world(sway, soles) @ free_solution.wrench)
print("without the sole CoP rows, CoP (x, y):", clean(free_cop))
print("beyond the toes:", bool(free_cop[0] > corners[:, 0].max()))
assert free_cop[0] > corners[:, 0].max()


# %% [markdown]
# ### Trading one task against another
#
# Task weights decide the compromise when tasks cannot all be met. Back at the standing state, we scale the **left hand's** weight by changing its β (eq. 6: weights $\propto 1/\beta$) and look at each task's remaining error $\lVert A_i\mathbb{X} - b_i\rVert$ (m/s² for the motion tasks). The hands share the torso and compete with balance and posture for the same joints.

# %%
def task_errors(qp, state, t, solution):
    errors = {}
    for task in qp.tasks:
        c = task.term(state, t)
        x = solution.qdd if c.block == "qdd" else solution.wrench
        errors[task.name] = float(np.linalg.norm(c.matrix @ x - c.target))
    return errors

def weighted_cost(c, solution):
    # ½ (A x − b)ᵀ W (A x − b) of one term
    x = {"qdd": solution.qdd, "wrench": solution.wrench, "tau": solution.tau}[c.block]
    r = c.matrix @ x - c.target
    return 0.5 * float(r @ (c.weights * r))

betas = (10.0, 1.0, 0.1)                 # left-hand weight ×0.1, ×1, ×10
table, others = [], []
for beta in betas:
    left.weighting.beta = beta
    sol = qp.solve(state, t)
    table.append(task_errors(qp, state, t, sol))
    others.append(sum(weighted_cost(c, sol) for c in qp.terms(state, t)[0][1:]))  # all but left
left.weighting.beta = 1.0                # back to the scenario's β

print("left weight ×" + "".join(f"{name:>13s}" for name in table[0]) + "   others' cost")
for beta, errors, other in zip(betas, table, others, strict=True):
    cells = "".join(f"{e:13.4f}" for e in errors.values())
    print(f"{1 / beta:8.1f}    " + cells + f"{other:13.4f}")

left_errors = [row["left_hand"] for row in table]
right_errors = [row["right_hand"] for row in table]
assert left_errors[0] > left_errors[1] > left_errors[2]       # its error falls
assert right_errors[0] < right_errors[1] < right_errors[2]    # the other hand's rises
assert others[0] < others[1] < others[2]                      # and so does every other term's cost

# %% [markdown]
# Raising the left hand's weight brings its error down sharply, and the others pay: the right hand ends further from its reference, and the weighted cost of all the other terms together rises. (That last part is a general property of a weighted sum: raising one weight can only lower that term's error and raise the rest of the cost. Which of the other tasks pays most depends on the state.) This is the lever the paper pulls: with variable weights, a hand whose trajectory has high variance at that moment (small $W$) gives way to the other tasks, and takes its accuracy back at its waypoints.
#
# ## 7. The cvxpy formulation, and the fast path
#
# `vmwbc` solves eq. 4 in two ways from the *same* terms and rows:
#
# - `qp="cvxpy"` formulates the problem once in cvxpy over all **82** unknowns of 𝕏, with a `cp.Parameter` for every matrix so that each step only assigns values (cvxpy's DPP rules). It is the **readable specification**: `controller.problem` is eq. 4 as written, $\tfrac12\sum\lVert\sqrt{W_i}(A_i x - b_i)\rVert^2$ subject to the rows above, the 38 rows of the equations of motion among its 50 equalities.
# - `qp="dense"` (the default) solves the **same problem in 50 unknowns**: τ eliminated through the 32 actuated rows of the dynamics (section 5), it assembles $H, f$ and the rows $A, b, G, h$ on $\mathbf{y}$ as dense matrices and hands them to DAQP directly, about ten times faster. What remains of $A\mathbb{X} = \mathbf{b}$ is the 6 base rows of the dynamics and the 12 contact rows; the inequalities keep their number, the torque limits written through $T$.
#
# They must agree. On both states, we compare the torques.

# %%
reference = WholeBodyQP(robot, tasks, ControllerSettings(cop_limits=scenario.balance.cop_limits,
                                                         qp="cvxpy"))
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
assert problem.hessian.shape[0] == layout.size - robot.na               # 82 − 32 torques = 50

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
x = {"qdd": ref.qdd, "wrench": ref.wrench, "tau": ref.tau}
cost = sum(0.5 * (c.matrix @ x[c.block] - c.target) @ np.diag(c.weights)
           @ (c.matrix @ x[c.block] - c.target) for c in costs)
np.testing.assert_allclose(reference.problem.value, cost, rtol=1e-9)
print("cvxpy's objective = ½ Σ (A x − b)ᵀ W (A x − b):",
      bool(np.isclose(reference.problem.value, cost)))

# %% [markdown]
# ## Summary
#
# - The variable is $\mathbb{X} = [\ddot q, \mathbf{w}_e, \boldsymbol\tau] \in \mathbb{R}^{82}$ for the 32-DoF iCub on two soles: 38 accelerations (6 for the floating base), 12 wrench entries, 32 torques.
# - **Equalities** (50 rows over 𝕏): the equations of motion $M\ddot q + h = S^T\tau + J_c^T w_e$, whose 6 base rows have no torque (the robot is under-actuated), and the rigid contacts of the soles.
# - **Inequalities** (146 rows): friction pyramids, the CoP inside each sole (optional), torque limits (placeholders of 50 000 N·m on the upper body in the URDF), joint limits turned into acceleration bounds over a 50 ms horizon.
# - **Cost**: each task's $(A\mathbb{X} - b)^T W (A\mathbb{X} - b)$, with $b = \xi^* - \dot J\dot q$ and $\xi^*$ the PD of eq. 3 — $W$ once, not squared — plus the regularisation $T_0$ that makes the minimiser unique.
# - At one state the solution satisfies the dynamics to machine precision; standing still no inequality is active, swaying forward the sole CoP limits are. Raising one hand's weight lowers its error and raises the other hand's, and the weighted cost of all the other terms together (the cell that prints the table asserts these three); not every task's error rises with it, as the table shows: the weights set the compromise.
# - The cvxpy specification keeps all 82 unknowns of 𝕏; the fast path solves the same problem in 50, $\mathbf{y} = [\ddot q; \mathbf{w}_e]$, after eliminating τ through the actuated rows of the dynamics ($\boldsymbol\tau = T\mathbf{y} + \mathbf{t}_0$), and DAQP solves it. Both give the same τ to $10^{-6}$.
#
# **Next:** the scenarios of §III, where this QP runs at 200 Hz on the simulated iCub with static and with variable weights.
