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
# # 03a — The floating base and the contacts: the constraints of the whole-body QP
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §II-A (eq. 4) and §III (the simulated 32-DoF iCub).*
#
# The weights of notebook 02 act through one optimisation problem, solved at every control step. §II-A writes it as
#
# $$\underset{\mathbb{X}}{\operatorname{argmin}}\ \frac12 \sum_{i=1}^{n_T} w_i T_i + w_0 T_0 \quad\text{subject to}\quad G\mathbb{X} \preceq \mathbf{h},\quad A\mathbb{X} = \mathbf{b} \qquad (4)$$
#
# over the dynamic variable $\mathbb{X} = [\ddot{\mathbf{q}}^T, \mathbf{w}_e^T, \boldsymbol\tau^T]^T$: joint-space accelerations, external (contact) wrenches (a wrench is a force and a moment together) and joint torques. The paper ties $A\mathbb{X} = \mathbf{b}$ to the equations of motion and leaves $G$, $\mathbf{h}$ to "considerations such as contacts, joint limits, and actuator limits". This lesson builds every one of those constraints for the iCub standing on its two soles and checks each against the library; lesson 03b adds the cost (the tasks $T_i$, their weights and $T_0$), and lesson 03c solves the problem.
#
# In this lesson you will:
#
# 1. meet the **free-flyer**: why the robot's configuration has one more number than its velocity, and lay out $\mathbb{X}$;
# 2. compute the rigid-body quantities of one state: $M(q)$, $h(q, \dot q)$, the frames' Jacobians;
# 3. write the **equalities** $A\mathbb{X} = \mathbf{b}$: the equations of motion and the rigid contacts of the soles;
# 4. write the **inequalities** $G\mathbb{X} \preceq \mathbf{h}$: friction cones, the centre of pressure (CoP) inside each sole, torque limits, joint limits.
#
# You need: a Jacobian, and the idea of a rigid-body model $M\ddot q + h = \text{forces}$. No simulation runs here: everything happens at a few states of the model, each built in its cell.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin
from IPython.display import Markdown, display

from vmwbc import (
    ControllerSettings,
    VariableLayout,
    WholeBodyQP,
    known_scenarios,
    load_posture,
    load_robot,
    load_scenario,
)
from vmwbc.frames import FREE_FLYER_NQ, FREE_FLYER_NV, GRAVITY
from vmwbc.model.support import (
    convex_hull,
    polygon_margin,
    sole_corners_in_world,
    support_polygon,
)
from vmwbc.views.verdicts import Reasons
from vmwbc.wbc import constraints
from vmwbc.wbc.layout import BLOCKS, joint_selection

np.set_printoptions(precision=4, suppress=True)


reasons = Reasons()     # each explanation, shown only if the numbers bear it out


def clean(x):
    # x rounded for printing, without the sign of a rounded-away -0
    return np.round(x, 4) + 0.0


# %% [markdown]
# ## 1. The robot, the free-flyer and the variable 𝕏
#
# The paper's iCub has 32 actuated DoF (§III). `load_robot()` builds its Pinocchio model from the official URDF (`icub-models`). `robot.standing_configuration(load_posture())` places it in the stored standing posture (the cell prints its angles: knees bent, arms forward), both soles flat on the ground $z = 0$, the world's x axis pointing forward, y to the left. The tasks and the contacts refer to a few **operational frames**, frames attached to the robot's bodies at the points that matter (the hands' palms, the soles, the waist, the chest); the cell lists them.
#
# ### Primer: the free-flyer
#
# A robot arm is bolted to a table; a humanoid is not. Its root body, the waist, can move and turn freely in space, like a rigid body thrown in the air: a **floating base**. Pinocchio models it as a *free-flyer* joint between the world and the waist, which adds 6 DoF to the 32 of the motors. How many numbers describe them depends on whether we speak of the pose or of its rate of change:
#
# - the **configuration** $q$ holds the base's position (3 numbers) and its orientation as a **unit quaternion** (4 numbers, x, y, z, w), then the 32 joint angles. A quaternion has one number more than the 3 rotational DoF, but, unlike three angles, it never hits a singularity; the price is a constraint, its norm is 1;
# - the **velocity** $\dot q$ holds the base's linear velocity (3) and its angular velocity (3, both in the base frame), then the 32 joint rates. An angular velocity is 3 free numbers: it is *not* the time derivative of the quaternion.
#
# So $n_q = 7 + 32$ and $n_v = 6 + 32$: $n_q \ne n_v$. The accelerations $\ddot q$ in 𝕏 have the size of $\dot q$, $n_v$. The two sizes are `FREE_FLYER_NQ` and `FREE_FLYER_NV` in `vmwbc.frames`; the joints follow them, `q[FREE_FLYER_NQ:]` and `v[FREE_FLYER_NV:]`.

# %%
robot = load_robot()
posture = load_posture()
q0 = robot.standing_configuration(posture)
v0 = np.zeros(robot.nv)

print(f"n_q = {robot.nq} = {FREE_FLYER_NQ} + {robot.na},"
      f" n_v = {robot.nv} = {FREE_FLYER_NV} + {robot.na}; mass {robot.total_mass:.2f} kg")
print("base position:", clean(q0[:3]), " base quaternion (x, y, z, w):",
      clean(q0[3:FREE_FLYER_NQ]), f" its norm {np.linalg.norm(q0[3:FREE_FLYER_NQ]):.6f}")
print("standing posture [°]:", ", ".join(f"{joint} {np.degrees(angle):.0f}"
                                       for joint, angle in posture.items()))
print("operational frames:", ", ".join(robot.frame_ids))
for sole in ("left_sole", "right_sole"):
    print(f"{sole} at", clean(robot.frame_position(q0, sole)))
assert (robot.nq, robot.nv) == (FREE_FLYER_NQ + robot.na, FREE_FLYER_NV + robot.na)
assert robot.na == 32
assert np.isclose(np.linalg.norm(q0[3:FREE_FLYER_NQ]), 1.0)
base = pin.Quaternion(np.array(q0[3:FREE_FLYER_NQ])).matrix()   # from (x, y, z, w)
turn = pin.AngleAxis(base)
in_front = {hand: robot.frame_position(q0, hand)[0] - q0[0] for hand in ("left_hand", "right_hand")}
reasons.say("half turn", f"The base quaternion is a turn of {np.degrees(turn.angle):.0f}° about "
            f"{clean(turn.axis)}: the iCub's waist frame has its own x axis pointing backwards, so "
            "the standing configuration turns the base half-way round, its x axis along "
            f"{clean(base[:, 0])} in the world, for the robot to face the world's +x. It does: "
            "the hands are "
            + " and ".join(f"{100 * dx:.0f} cm" for dx in in_front.values())
            + " ahead of the base, along the world's x.",
            holds=bool(np.isclose(turn.angle, np.pi) and np.isclose(abs(turn.axis[2]), 1.0)
                       and base[0, 0] < 0 and min(in_front.values()) > 0))

# %% [markdown]
# Since $q$ and $\dot q$ differ in size, a configuration cannot be moved along a velocity by adding them, $q + \dot q\,\delta t$. Pinocchio's `integrate(model, q, v δt)` does it properly (it turns the base's angular velocity into a rotation and composes it with the quaternion), and `difference(model, q_a, q_b)` gives back the velocity, times $\delta t$, that leads from $q_a$ to $q_b$. We turn the standing robot's base about its vertical axis at 1 rad/s for 0.5 s, the joints still:

# %%
v_turn = np.zeros(robot.nv)
v_turn[5] = 1.0                            # the base's angular velocity about its own z, rad/s
q_turned = pin.integrate(robot.model, q0, 0.5 * v_turn)
turn = pin.log3(robot.frame_placement(q0, "waist").rotation.T
                @ robot.frame_placement(q_turned, "waist").rotation)
print("quaternion after:", clean(q_turned[3:FREE_FLYER_NQ]),
      f" its norm {np.linalg.norm(q_turned[3:FREE_FLYER_NQ]):.6f}")
print("rotation of the waist, in its own axes (rad):", clean(turn))
np.testing.assert_allclose(turn, [0.0, 0.0, 0.5], atol=1e-12)
np.testing.assert_allclose(pin.difference(robot.model, q0, q_turned), 0.5 * v_turn, atol=1e-12)
np.testing.assert_array_equal(q_turned[FREE_FLYER_NQ:], q0[FREE_FLYER_NQ:])   # joints unmoved

# %% [markdown]
# Only the 32 joints have motors: **no motor torque acts on the base's 6 DoF**: they are moved by gravity, the motion of the rest of the body and the contact forces (section 3 shows it in the equations of motion).
#
# ### The variable 𝕏
#
# The iCub stands on two soles, each in rigid contact: each exerts a wrench $[f; m]$ (force then moment, 6 numbers, in the sole's own frame at its origin). So $\mathbf{w}_e$ has $2 \times 6 = 12$ entries and
#
# $$\mathbb{X} = [\ddot q\ (n_v),\ \mathbf{w}_e\ (12),\ \boldsymbol\tau\ (32)].$$
#
# `VariableLayout` says where each block sits.

# %%
layout = VariableLayout(nv=robot.nv, n_wrench=6 * 2, na=robot.na)
for block in BLOCKS:
    print(f"{block:6s} X[{layout.block(block).start:2d}:{layout.block(block).stop:2d}]"
          f"  ({layout.block_size(block)} entries)")
print("size of X:", layout.size)
assert layout.size == robot.nv + 12 + robot.na


# %% [markdown]
# ## 2. The model at one state
#
# The constraints do not depend on the tasks: `WholeBodyQP(robot, [], settings)` is eq. 4 with no task yet, enough to build all of them (lesson 03b gives it its tasks). Its `dynamics(q, v)` runs Pinocchio once and returns a `DynamicsState`: the mass matrix $M(q)$, the nonlinear effects $h(q, \dot q)$ (Coriolis, centrifugal and gravity terms), the centre of mass (CoM) and, for every frame it needs, its placement, Jacobian $J$ and drift $\dot J \dot q$ (the frame's acceleration when $\ddot q = 0$).
#
# Our state is the robot standing still: $q = q_0$, $\dot q = 0$.

# %%
settings = ControllerSettings()
qp = WholeBodyQP(robot, [], settings)
state = qp.dynamics(q0, v0)
print("M:", state.mass_matrix.shape, " h:", state.nonlinear_effects.shape,
      " frames:", ", ".join(state.frames))

# %% [markdown]
# Two checks on the model. $M$ is symmetric positive definite (kinetic energy $\tfrac12 \dot q^T M \dot q > 0$ for any motion). At rest the Coriolis and centrifugal terms vanish and $h$ is the gravity term alone; its base part is the robot's weight $m g$, expressed in the waist frame.

# %%
M, h = state.mass_matrix, state.nonlinear_effects
assert np.allclose(M, M.T) and np.linalg.eigvalsh(M).min() > 0.0
np.testing.assert_allclose(h, pin.computeGeneralizedGravity(robot.model, robot.data, q0), atol=1e-9)
print(f"smallest eigenvalue of M: {np.linalg.eigvalsh(M).min():.2e}")
print(f"|h_base force| = {np.linalg.norm(h[:3]):.2f} N,  m g = {robot.total_mass * GRAVITY:.2f} N")
np.testing.assert_allclose(np.linalg.norm(h[:3]), robot.total_mass * GRAVITY, rtol=1e-3)

# %% [markdown]
# ## 3. Equalities $A\mathbb{X} = \mathbf{b}$
#
# ### The equations of motion
#
# §II-A: "the dynamic variable allows the dynamic equations of motion to be represented as the equality constraint". They are
#
# $$M(q)\,\ddot q + h(q, \dot q) = S^T \boldsymbol\tau + J_c^T \mathbf{w}_e, \qquad S = [0_{32\times 6}\ \ I_{32}],$$
#
# with $J_c$ the soles' Jacobians stacked (in their own frames, to match their local wrenches) and $S$ the selection of the actuated joints. Moved to the form $A\mathbb{X} = \mathbf{b}$: $M\ddot q - J_c^T\mathbf{w}_e - S^T\boldsymbol\tau = -h$, one row per entry of $\dot q$. `constraints.equations_of_motion` returns them as a `ConstraintRows`: a name, one matrix per block of 𝕏, the bound, and whether it is an equality.

# %%
soles = qp.soles
dynamics_rows = constraints.equations_of_motion(state, soles, robot.na)
J_c = np.vstack([state.frames[s].jacobian_local for s in soles])        # (12, n_v)
S = joint_selection(robot.nv, robot.na)                                  # (32, n_v)

np.testing.assert_array_equal(dynamics_rows.blocks["qdd"], M)
np.testing.assert_array_equal(dynamics_rows.blocks["wrench"], -J_c.T)
np.testing.assert_array_equal(dynamics_rows.blocks["tau"], -S.T)
np.testing.assert_array_equal(dynamics_rows.bound, -h)
print(dynamics_rows.name, {b: m.shape for b, m in dynamics_rows.blocks.items()},
      "equality" if dynamics_rows.equality else "inequality")
print(f"torque columns in the {FREE_FLYER_NV} base rows:", np.abs(S.T[:FREE_FLYER_NV]).sum())
assert not S.T[:FREE_FLYER_NV].any()

# %% [markdown]
# The first 6 rows — the free-flyer's — have no torque at all: **the robot is under-actuated**. No motor can push the waist: of the forces on the robot, only gravity and the contact wrenches act on those rows. This is why balance is a matter of the wrenches, and why the CoP task of lesson 03b is written on $\mathbf{w}_e$.
#
# ### Rigid contacts
#
# A sole in contact does not move: its spatial acceleration is zero, $J_c \ddot q + \dot J_c \dot q = 0$. `vmwbc` adds a damping $-K_c J_c \dot q$ on the right-hand side, so that any small velocity the simulation's integration leaves at a sole is driven back to zero rather than left to accumulate into slip (a design choice; no run here tries leaving it out). At rest the right-hand side is zero.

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
# The ground can push but not pull, and friction holds only within a cone: with $f = [f_x, f_y, f_z]$ in the sole frame ($z$ the normal), $f_z \ge f_{min}$ and $\lVert f_{xy}\rVert \le \mu f_z$, with $\mu$ the friction coefficient and $f_{min}$ a least normal force. The cone is not linear; a QP takes linear rows only, so the library replaces it by a pyramid
#
# $$f_z \ge f_{min}, \qquad |f_x| \le \mu f_z, \qquad |f_y| \le \mu f_z,$$
#
# 5 rows per sole. This pyramid is **circumscribed** about the cone: its faces touch the cone along the x and y axes, so diagonally, at its corners, it lets through up to $\sqrt 2\,\mu f_z$, 41 % more than the cone (course exercise 04, `course/src/04_friction_cone.py`, draws both, and an inscribed pyramid beside them). We check the rows on three wrenches of the left sole, each carrying half the weight: straight down (inside), with a sideways push larger than $\mu f_z$ (outside), and with a diagonal push outside the cone but inside the pyramid.

# %%
friction_rows = constraints.friction_cones(len(soles), settings.friction, settings.min_normal_force)
G_f, h_f = friction_rows.blocks["wrench"], friction_rows.bound
mu = settings.friction
half_weight = robot.total_mass * GRAVITY / 2.0
standing = np.tile([0.0, 0.0, half_weight, 0.0, 0.0, 0.0], 2)            # [f; m] per sole
sliding = standing.copy()
sliding[0] = 1.2 * mu * half_weight                                        # |f_x| > μ f_z, left
diagonal = standing.copy()
diagonal[:2] = 0.9 * mu * half_weight                                      # f_x = f_y = 0.9 μ f_z

print(f"μ = {mu}, f_min = {settings.min_normal_force} N; rows per sole:\n", G_f[:5, :6])
assert np.all(G_f @ standing <= h_f) and not np.all(G_f @ sliding <= h_f)
tangential = np.hypot(*diagonal[:2]) / (mu * half_weight)
assert tangential > 1.0 and np.all(G_f @ diagonal <= h_f)
print("straight down: inside; sideways 1.2 μ f_z: outside;"
      f" diagonal, ‖f_xy‖ = {tangential:.2f} μ f_z: outside the cone, inside the pyramid")

# %% [markdown]
# ### Primer: the centre of pressure (CoP) and the ZMP
#
# The ground pushes on a foot at many points at once. However they are spread, the contact forces add up to one net wrench $[F; \tau_O]$ (force, and moment about the world's origin $O$). The **centre of pressure** is the point $p$ of the ground (here $z = 0$) about which these forces have no horizontal moment: moving the moment from $O$ to $p$, $\tau_p = \tau_O - p \times F$, and asking $\tau_{p,x} = \tau_{p,y} = 0$ gives
#
# $$p_x = -\frac{\tau_{O,y}}{F_z}, \qquad p_y = \frac{\tau_{O,x}}{F_z}.$$
#
# For vertical forces $f_k \ge 0$ at points $p_k$ this is $p = \sum_k f_k p_k / \sum_k f_k$, a weighted mean of the contact points: **the CoP always lies in the convex hull of the points in contact**, the *polygon of support* (for two flat feet, the hull of their soles). The **zero moment point** (ZMP) is the same point seen from the robot's side: the point of the ground about which gravity and the inertial forces of the moving body have no horizontal moment. When the feet stay flat, the two coincide (a standard result of the Newton–Euler equations, not computed here), which is why the paper's "ZMP balancing" (§III-C) is a task on the CoP.
#
# Why it must stay inside: if the motion the robot asks for needs a ZMP outside the polygon of support, no set of pushing forces under the feet can supply it; the feet cannot stay flat, and the robot starts to rotate about an edge of its support — it tips over (the standard argument, not simulated here). Below, the polygon of support of the standing robot, the ground projection of its CoM, and the CoP of 500 random sets of pushing forces at the 8 sole corners, computed from their net wrench by the formula above.

# %%
placements = {sole: state.frames[sole].placement for sole in soles}
polygon = support_polygon(robot.sole_corners, placements)                 # (K, 2), CCW
corners_world = sole_corners_in_world(robot.sole_corners, placements)     # (8, 3)
rng = np.random.default_rng(0)
pushes = np.zeros((500, 8, 3))
pushes[..., 2] = rng.exponential(size=(500, 8))                           # f_z >= 0 at each corner
moment = np.cross(corners_world, pushes).sum(axis=1)                      # τ_O of each set
cops = np.column_stack([-moment[:, 1], moment[:, 0]]) / pushes[..., 2].sum(axis=1)[:, None]
margins = np.array([polygon_margin(polygon, p) for p in cops])
com_margin = polygon_margin(polygon, state.com[:2])
assert margins.min() >= -1e-12 and com_margin > 0.0
# a margin: the distance from a point to the polygon's nearest edge, positive inside
print(f"smallest margin of the 500 CoPs inside the polygon: {margins.min() * 100:.2f} cm;"
      f" the CoM's ground projection: {com_margin * 100:.1f} cm inside")

fig, ax = plt.subplots(figsize=(6.5, 4))
ax.fill(*polygon.T, alpha=0.15, label="polygon of support")
for k in range(len(soles)):
    sole_outline = convex_hull(corners_world[4 * k:4 * k + 4])           # one sole's rectangle
    ax.plot(*np.vstack([sole_outline, sole_outline[:1]]).T, "k-", lw=1)
ax.plot(*cops.T, ".", ms=2, alpha=0.5, label="CoP of random pushing forces")
ax.plot(*state.com[:2], "r+", ms=12, mew=2, label="CoM, projected")
ax.set(xlabel="x (m, forward)", ylabel="y (m, left)", aspect="equal")
ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
plt.show()

# %% [markdown]
# ### Sole CoP limits
#
# The same condition, one foot at a time: each sole's CoP must stay under that sole. In the sole frame it is $(-m_y/f_z,\ m_x/f_z)$ (the formula above, with the sole's own wrench at its origin), and since $f_z > 0$ the limits of the contact face's rectangle $[x_-, x_+]\times[y_-, y_+]$ are linear in the wrench: $x_- f_z \le -m_y \le x_+ f_z$, $y_- f_z \le m_x \le y_+ f_z$ — 4 rows per sole. If a sole's CoP reaches an edge, that foot starts to tip over it. (The two feet's net CoP is the $f_z$-weighted mean of the soles' CoPs, so it then stays in the polygon of support too.)
#
# A scenario file says whether they are hard constraints (`cop_limits = true`, printed for each file below); in the balance-perturbation scenario they are off, because there balance is a *task* that a demanding hand can perturb ([Conventions](../docs/conventions.md#balance)).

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
cop_limits = {name: load_scenario(name).balance.cop_limits for name in known_scenarios()}
print("cop_limits:", ", ".join(f"{name} {on}" for name, on in cop_limits.items()))
assert not cop_limits["balance_perturbation"] and cop_limits["constrained_configuration"]

# %% [markdown]
# ### Torque limits
#
# $-\boldsymbol\tau_{max} \le \boldsymbol\tau \le \boldsymbol\tau_{max}$, with the URDF's effort limits: two rows per motor. Note what the official URDF holds: realistic limits on the legs, but a placeholder on the torso, arms and neck so large that for those joints the constraint is in effect absent.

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
# $$\frac{2(q_- - q - \dot q T)}{T^2} \le \ddot q_j \le \frac{2(q_+ - q - \dot q T)}{T^2}.$$
#
# Far from its limits a joint may accelerate freely; close to a limit and moving toward it, the bound forces it to brake. The interval is never empty (its width is $2(q_+ - q_-)/T^2$), so this bound alone never leaves the QP without a solution, even after an overshoot: the cell ends with a joint 1° past its limit. The joint angles are $q$ after the free-flyer's 7 numbers, `q[FREE_FLYER_NQ + j]`, their rates `v[FREE_FLYER_NV + j]`.

# %%
T = settings.limit_horizon
limit_rows = constraints.joint_limits(state, robot.position_lower, robot.position_upper, T)
j = robot.joint_names.index("l_elbow")
upper_bound, lower_bound = limit_rows.bound[j], -limit_rows.bound[robot.na + j]
np.testing.assert_allclose(upper_bound, 2 * (robot.position_upper[j] - q0[FREE_FLYER_NQ + j]) / T**2)
print(f"T = {T} s; l_elbow at {np.degrees(q0[FREE_FLYER_NQ + j]):.0f} deg, limits"
      f" [{np.degrees(robot.position_lower[j]):.0f},"
      f" {np.degrees(robot.position_upper[j]):.0f}] deg:"
      f" {lower_bound:.0f} <= q̈ <= {upper_bound:.0f} rad/s²")

q_near = q0.copy()
q_near[FREE_FLYER_NQ + j] = robot.position_upper[j] - np.radians(1.0)   # 1 deg from its limit
v_near = v0.copy()
v_near[FREE_FLYER_NV + j] = 1.0                                         # moving toward it, 1 rad/s
near = constraints.joint_limits(qp.dynamics(q_near, v_near), robot.position_lower,
                                robot.position_upper, T)
print(f"1 deg from the upper limit at 1 rad/s: q̈ <= {near.bound[j]:.0f} rad/s² (it must brake)")
assert near.bound[j] < 0.0

q_past = q0.copy()
q_past[FREE_FLYER_NQ + j] = robot.position_upper[j] + np.radians(1.0)   # 1 deg past its limit
past = constraints.joint_limits(qp.dynamics(q_past, v0), robot.position_lower,
                                robot.position_upper, T)
past_upper, past_lower = past.bound[j], -past.bound[robot.na + j]
print(f"1 deg past the upper limit, at rest: {past_lower:.0f} <= q̈ <= {past_upper:.0f} rad/s²"
      " (not empty; it must come back)")
assert past_lower < past_upper < 0.0

# %% [markdown]
# ## All the constraints together
#
# This is the list the controller assembles at every step, `qp.terms(state, t)`, and the same rows we just built one by one (with no task, the only cost terms it returns are the regularisation's, lesson 03b: one per block of 𝕏, each weight tiny, printed first):

# %%
costs, rows = qp.terms(state, 0.0)
for c in costs:
    print(f"cost term on {c.block}: weight {c.weights.max():.0e}, {c.matrix.shape[0]} rows")
assert [c.block for c in costs] == list(BLOCKS)
for row in rows:
    print(f"{row.name:15s} {row.bound.size:3d} {'equality' if row.equality else 'inequality'}"
          f" rows on {', '.join(row.blocks)}")
mine = [dynamics_rows, contact_rows, limit_rows, friction_rows, torque_rows, cop_rows]
for built, used in zip(mine, rows, strict=True):
    assert built.name == used.name
    np.testing.assert_array_equal(built.bound, used.bound)
n_equality = sum(row.bound.size for row in rows if row.equality)
n_inequality = sum(row.bound.size for row in rows if not row.equality)
print(f"{n_equality} equality and {n_inequality} inequality rows over the {layout.size} entries of X")

# %% [markdown]
# ## Summary

# %%
display(Markdown(f"""
- The iCub's model has a **free-flyer** base: $n_q = {robot.nq}$ (position, a unit quaternion, {robot.na} joints) but $n_v = {robot.nv}$ (linear and angular velocity, {robot.na} joint rates); configurations move along velocities with `pin.integrate`, not `+`.
- The variable is $\\mathbb{{X}} = [\\ddot q, \\mathbf{{w}}_e, \\boldsymbol\\tau] \\in \\mathbb{{R}}^{{{layout.size}}}$: {layout.block_size("qdd")} accelerations ({FREE_FLYER_NV} for the base), {layout.block_size("wrench")} wrench entries, {layout.block_size("tau")} torques.
- **Equalities** ({n_equality} rows): the equations of motion $M\\ddot q + h = S^T\\tau + J_c^T w_e$, whose {FREE_FLYER_NV} base rows have no torque (the robot is under-actuated), and the rigid contacts of the soles.
- **Inequalities** ({n_inequality} rows): friction pyramids circumscribed about the cones ($\\mu = {mu}$), the CoP inside each sole (optional), torque limits (placeholders of {max(limit[n] for n in upper):.0f} N·m on the upper body in the URDF), joint limits turned into acceleration bounds over a {T * 1000:.0f} ms horizon.
- The CoP of pushing forces lies in the polygon of support; a motion that would need it outside cannot be made with the feet flat.
"""))

# %% [markdown]
# **Next:** `03b_tasks_weights_and_the_qp` — the cost of eq. 4 (the task terms of eqs. 2–3, the weights $W_i$ entering once, the regularisation $T_0$); then `03c_solving_the_qp` — one solve, and one task traded against another.
