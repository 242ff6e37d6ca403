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
# # 06 — Balance perturbation: static against variable weights
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §III-C (the scenario), §IV-C (its results) and Fig. 5.*
#
# One right hand task sweeps wide out to the robot's right, then in to a goal in front of the
# chest, with no middle waypoint. Its **apex** is the sweep's rightmost point, computed in section 1 from the
# trajectory.
#
# Beside the hand, a balancing task of weight 1. The paper calls it "Zero Moment Point (ZMP)
# balancing" and states its objective: "to maintain the Center of Pressure, or CoP, (x, y)
# coordinates at $(0, 0)$, its initial position." The **centre of pressure (CoP)** is the point of
# the ground through which the ground's push on the soles acts; the **ZMP** is the ground point
# about which the contact forces have no horizontal moment. On flat ground they are the same
# point. Section 1 shows how the package builds this task. The package also keeps the waist at
# its height and adds its weak posture task (lessons 03b, 04); section 1 prints their weights.
#
# The **polygon of support** is the convex hull of the soles' corners on the ground: the region
# the CoP of both feet together can lie in.
#
# The hand has $\beta = 10$, and β divides the hand's weight
# ([Conventions](../docs/conventions.md#beta-divides)): with static weights the hand weighs
# $1/\beta = 0.1$ in each direction against balancing's 1. Whether balancing keeps the robot up
# under static weights is the prediction below; §IV-C answers, and section 5 checks it.
#
# In this notebook you will:
#
# 1. load the scenario and find, from its trajectory, when the sweep reaches its apex;
# 2. run it in full with static and with variable weights, each recorded for Rerun (a viewer of
#    recorded robot data: a 3D scene and time series, section 4);
# 3. draw the figure of Fig. 5(c): weights, errors, distance to goal, CoP against the polygon of
#    support;
# 4. watch both runs in the embedded Rerun viewer;
# 5. go through §IV-C sentence by sentence, each checked against the data, its verdict written
#    under the cell from the numbers it printed;
# 6. run the same sweep with hard sole CoP limits and compare.

# %%
# %matplotlib inline
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from vmwbc import (
    balance_tasks,
    check_claims,
    hand_tasks,
    load_posture,
    load_robot,
    load_scenario,
    recorded_runs,
    run_scenario,
    scenario_figure,
    show_recordings,
)
from vmwbc.course import grade_prediction
from vmwbc.frames import SOLES
from vmwbc.model.support import polygon_margin
from vmwbc.runs.claims import balanced, reached
from vmwbc.runs.monitor import MAX_FOOT_TILT_DEG, MAX_WAIST_DROP_M, foot_tilt_deg
from vmwbc.sim.world import TIME_STEP
from vmwbc.views.recorder import sole_contact_arrows
from vmwbc.views.verdicts import Reasons, Verdicts
from vmwbc.wbc.tasks.posture import PostureTask

np.set_printoptions(precision=3, suppress=True)
OUT = Path("results")  # beside this notebook (git-ignored), wherever it is run
OUT.mkdir(parents=True, exist_ok=True)
robot = load_robot()
verdicts = Verdicts()   # each sentence's verdict, said under its cell from the runs
reasons = Reasons()     # each explanation, shown only if the runs bear it out

# %% [markdown]
# ## 1. The scenario
#
# §III-C: "the right hand follows a sweeping trajectory from the hand's starting waypoint to its
# end waypoint - no intermediary waypoints are considered [...] The right hand task lasts 8.6 s and
# is executed with β = 10.0." A single segment between two waypoints would be a straight line; the
# sweep is bent by a control point (`via`, printed below: a point that pulls the path towards it,
# which the path does not pass). The trajectory's variance is that of a **Gaussian process**
# (GP, eqs. 7–13, notebook 01): a probabilistic interpolation through the waypoints, exact at
# them and uncertain between them. So the variance is zero at the two waypoints and peaks
# between them.
#
# The hand follows its reference by eq. 3's PD law, with the gains $K_p$, $K_d$ printed below
# (the paper gives none: [Conventions](../docs/conventions.md#authors-numbers)).
#
# The **goal margin** (printed below) is how close a hand must come to its goal: a goal is
# **reached** when the hand comes within it at some instant of the run
# ([Conventions](../docs/conventions.md#reached)).

# %%
scenario = load_scenario("balance_perturbation")
print(scenario.describe())
(spec,) = scenario.hands
print(f"the sweep's control point (via): {spec.via[0]} m")
print(f"static weights: waist height {scenario.balance.waist_height_weight:g}, CoP balancing"
      f" {scenario.balance.cop_weight:g}, posture {PostureTask.weight:g}")
(sweep,) = hand_tasks(scenario, robot, robot.standing_configuration(load_posture()), "variable")
print(f"the hand starts at {sweep.trajectory.path[0]} m; the run goes on"
      f" {scenario.duration - sweep.trajectory.end_time:.1f} s after the trajectory's end, the"
      " reference then held at the goal")
print(f"the hand's gains (eq. 3): Kp = {spec.kp:g} 1/s², Kd = {spec.kd:g} 1/s")
print(f"physics step {TIME_STEP * 1000:g} ms ({1 / TIME_STEP:g} Hz), the QP (the quadratic program"
      " of eq. 4, solved once per control step) at"
      f" {scenario.control_rate:g} Hz")

# %% [markdown]
# **The balancing task.** Balancing is a weighted *task* here (weight 1), not a constraint, as in
# the paper ("the ZMP balancing being 10x more important than the right hand task"). Two choices
# of the package, not in the paper ([Conventions](../docs/conventions.md#balance)):
#
# - its error is expressed as the acceleration of the centre of mass (CoM) that a CoP offset
#   $\delta p$ causes in the linear inverted pendulum, $\omega^2\,\delta p$ with
#   $\omega^2 = g/z_{CoM}$: in m/s², the hand task's units, so the weights 1 and 0.1 compare like
#   for like;
# - its reference is not held at the initial CoP: it moves with the **capture point**
#   $c + \dot c/\omega$ ($c$ the CoM), the point where a CoP would bring the CoM to rest
#   (Conventions says why). At rest the reference is the initial CoP.
#
# The paper's $(0, 0)$ is the initial CoP taken as the origin; the package keeps the robot's own
# frame, where the initial CoP is the standing CoM's ground projection (lesson 03b), so its
# coordinates are not zero. The values, from the task the runs build:

# %%
cop_task = balance_tasks(robot, robot.standing_configuration(load_posture())).cop
print(f"CoP balancing: initial CoP (x, y) = {np.round(cop_task.reference, 3) + 0.0} m, ω² = g/z_CoM ="
      f" {cop_task.omega ** 2:.1f} 1/s², so a CoP offset of 1 cm weighs as a"
      f" {cop_task.omega ** 2 * 0.01:.2f} m/s² error")

# %% [markdown]
# The **apex**, where the reference is rightmost (smallest y), is computed here from the
# trajectory, before any run, at the control instants of the runs:

# %%
instants = np.arange(round(scenario.duration * scenario.control_rate)) / scenario.control_rate
reference = sweep.trajectory.sample(instants).position
reference_y = reference[:, 1]
t_apex = float(instants[np.argmin(reference_y)])
print(f"the apex, the reference's rightmost point: t = {t_apex:.2f} s,"
      f" {100 * (reference_y[0] - reference_y.min()):.0f} cm right of the start; the middle of"
      f" the sweep: {sweep.trajectory.end_time / 2:g} s")

# %% [markdown]
# **Predict, then run.** Under static weights the hand weighs $1/\beta = 0.1$ against the CoP
# balancing's 1: balancing is ten times as important. Before running the next cells, write your
# answer: with static weights, will the robot keep its balance through the sweep?

# %%
prediction = None   # "yes" or "no"

# %% [markdown]
# ## 2. The static and the variable run
#
# `run_scenario(scenario, weights)` runs the scenario in full on a simulated iCub, in PyBullet at
# the physics rate printed in section 1 (the paper used the XDE simulator:
# [Conventions](../docs/conventions.md#simulation)). Its whole-body QP (eq. 4) is solved at the
# scenario's control rate.
#
# The two runs differ only in the hand task's weights: **static** is eq. 6 with the variance
# forced to zero, $W = I/\beta$; **variable** is eq. 6 with the trajectory's variance
# (eqs. 5–13). A run stops early if the robot falls (a foot tilted or the waist dropped more than
# the thresholds the cell prints first).
#
# `recorded_runs(scenario, OUT)` makes both runs and records each for section 4. Both take a
# while: the whole scenario is simulated, step by step.

# %%
print(f"a fall: a foot tilted more than {MAX_FOOT_TILT_DEG:g}° or the waist dropped more than"
      f" {MAX_WAIST_DROP_M * 100:g} cm")
runs = recorded_runs(scenario, OUT)
for run in runs.values():
    print(run.describe())
static, variable = runs["static"].metrics, runs["variable"].metrics

# %%
largest_error = float(np.linalg.norm(runs["static"].hand_series("right_hand", "error"),
                                     axis=1).max())
assert np.allclose(runs["variable"].hand_series("right_hand", "reference")[:, 1],   # the run's
                   sweep.trajectory.sample(runs["variable"].times()).position[:, 1])  # reference
t_static_end = float(static["sim_time_s"])   # where the run stopped: at its fall, if it fell
if static["balance"]["lost"]:   # what the answer below says, shown once you predict
    assert t_static_end < t_apex
    fall = (f"under static weights a foot tilted by {static['balance']['max_foot_tilt_deg']:.1f}°"
            f" (a fall is a tilt over {MAX_FOOT_TILT_DEG:g}°) at {t_static_end:.2f} s, before the sweep's apex at"
            f" {t_apex:.2f} s, its largest hand error {largest_error * 100:.1f} cm. Section 5 looks"
            " at which foot rolled, and what the hand asked for.")
else:
    fall = (f"under static weights the largest foot tilt is"
            f" {static['balance']['max_foot_tilt_deg']:.1f}°, below the {MAX_FOOT_TILT_DEG:g}° of a fall.")
grade_prediction(
    prediction,
    {"yes": "the robot keeps its balance under static weights",
     "no": "the robot loses its balance under static weights"},
    outcome="no" if static["balance"]["lost"] else "yes",
    why=fall)
# %% [markdown]
# ## 3. The figure of Fig. 5(c)
#
# Both runs side by side (static left, variable right): the hand task's weights per direction
# x, y, z of the hand task (eq. 6), its errors, its distance to goal, and in the last row the
# commanded CoP (red, the CoP of the QP's contact wrenches) and the measured CoP (blue) against the polygon of support (grey).

# %%
fig = scenario_figure(scenario.title, {w: r.samples for w, r in runs.items()},
                      scenario.goal_margin, cop=True)
plt.show()

# %% [markdown]
# ## 4. Watch the runs
#
# `show_recordings` shows the two recordings side by side, static on the left and variable on the
# right, each in a live Rerun viewer embedded in the notebook: the robot in 3D with its goals,
# paths and variance tubes (ellipsoids of one standard deviation of the trajectory's variance
# per direction, along the path) above, the time series below (pick one in the tabs). Drag a
# viewer's time cursor to replay its run. The viewer is installed with `rerun-notebook` and served from this
# machine: nothing comes from the network.
#
# Each run was recorded by a `Recorder` into a Rerun file (`results/NAME_WEIGHTS.rrd` beside the
# notebook, git-ignored): `recorded_runs` calls
# `run_scenario(scenario, weights, observers=[Recorder(file_recording(path))])` for each
# weighting, as notebook 00 does step by step.
#
# Under the viewers, a picture of the same recordings, drawn from the files: it stays when the
# notebook is saved, where a live viewer does not. The picture shows the goal, the path and the
# weights; the variance tubes are drawn only in the live viewer.

# %%
# NBVAL_IGNORE_OUTPUT
show_recordings({weights: OUT / f"{scenario.name}_{weights}.rrd" for weights in runs})

# %% [markdown]
# ## 5. §IV-C, sentence by sentence
#
# ### Static weights

# %% [markdown]
# **D1**, §IV:
#
# > Using static weights for the right hand task results in a loss of balance and ultimately a failure for both tasks; this can be seen in Fig. 5(a).
#
# Under static weights the run ends in a fall (a foot tilted or the waist dropped beyond the thresholds printed in section 2) and the hand misses its goal. The cell also prints how far from its goal the hand starts: if the hand never came nearer, "the hand misses" says only that the run stopped first.

# %%
task = static["tasks"]["right_hand"]
start_distance = float(np.linalg.norm(sweep.trajectory.path[0] - sweep.trajectory.goal))
print(f"static: {static['status']} after {static['sim_time_s']:.2f} s, largest foot tilt"
      f" {static['balance']['max_foot_tilt_deg']:.1f}°, hand closest"
      f" {task['min_goal_distance_m'] * 100:.1f} cm to its goal; it started"
      f" {start_distance * 100:.1f} cm from it")
if task["min_goal_distance_m"] > start_distance - 0.001:
    print("static: the hand never came nearer its goal than its start before the run stopped")
holds = static["balance"]["lost"] and not task["goal_reached"]
verdicts.say("D1", holds,
             instead='the robot keeps its balance, or the hand reaches.')

# %% [markdown]
# **D2**, §IV:
#
# > We can confirm this loss of balance by observing that the CoP moves outside of the Polygon of Support, or PoS, in Fig. 5(c).
#
# The CoP judged against the polygon of support is the **net CoP**, that of both feet's contact wrenches together, as the QP commands it: the CoP of its contact wrenches (`vmwbc.runs.monitor`: the measured CoP, a mean of contact points, can never leave their hull). The metrics' `min_cop_margin_m` is its smallest signed distance to the polygon's edges, negative outside.

# %%
balance = static["balance"]
print(f"static: commanded CoP at least {balance['min_cop_margin_m'] * 100:.1f} cm inside the"
      f" polygon of support; left it: {balance['cop_outside_support']}")
holds = balance["cop_outside_support"]
verdicts.say("D2", holds,
             instead=('the net CoP stays inside the polygon, while a foot tilts past '
                      f'{MAX_FOOT_TILT_DEG:g}° (D1). The cells after this one look at each sole '
                      'on its own.'))


# %% [markdown]
# **Where the balance is lost.** The net CoP averages the two feet; each sole has a CoP of its
# own, that of its own contact wrench. Without hard sole CoP limits nothing in the QP keeps a
# sole's CoP inside that sole, so the QP may command, for one sole, a CoP on or beyond its edge,
# which the ground cannot supply.
#
# The observer below follows the static run once more. At each step it keeps each sole's
# commanded CoP (in the sole's own frame, and its distance to the sole's edges) and each sole's
# tilt. It also keeps what the hand task asks for, its reference acceleration of eq. 3,
# $\xi^* = \ddot r_{des} + K_p\,\varepsilon + K_d\,\dot\varepsilon$, with $\varepsilon$ the
# hand's position error and $\ddot r_{des}$ the reference's own acceleration.

# %%
class StaticRunDetails:
    """A run observer (a `RunObserver`, as the `Recorder` is): per step, each sole's CoP, its
    margin and tilt, and the hand's ξ* (eq. 3)."""

    def __init__(self):
        self.margins, self.tilts, self.local_cop, self.xi_star, self.desired = [], [], [], [], []

    def start(self, setup):
        self.corners = setup.robot.sole_corners
        (self.hand,) = setup.hand_tasks

    def step(self, sample, step):
        origins, _ = sole_contact_arrows(step)   # each sole's CoP, from the QP's wrenches
        margins, tilts, local = [], [], []
        for k, sole in enumerate(SOLES):
            placement = step.state.frames[sole].placement
            corners = (placement.rotation @ self.corners[sole].T).T + placement.translation
            margins.append(polygon_margin(corners[:, :2], origins[k, :2]))
            tilts.append(foot_tilt_deg(placement.rotation))
            local.append(placement.rotation.T @ (origins[k] - placement.translation))
        self.margins.append(margins)
        self.tilts.append(tilts)
        self.local_cop.append(local)
        term = self.hand.term(step.state, step.t)   # its target is ξ* minus the drift J̇q̇
        self.xi_star.append(term.target + step.state.frames[self.hand.frame].drift_world[:3])
        self.desired.append(self.hand.reference(step.t).acceleration)

    def event(self, event):
        pass

    def finish(self, metrics):
        pass


# %%
details = StaticRunDetails()
again = run_scenario(scenario, "static", observers=[details])
assert again.metrics["status"] == static["status"]   # the same run again
margins, tilts = np.array(details.margins), np.array(details.tilts)
for k, sole in enumerate(SOLES):
    closest = margins[:, k].min()
    where = (f"{closest * 1000:.1f} mm inside its edges" if closest >= 0
             else f"{-closest * 1000:.1f} mm OUTSIDE the sole")
    print(f"static, {sole}: its commanded CoP comes at worst {where}; largest tilt"
          f" {tilts[:, k].max():.1f}°")
net = np.array([sample.cop_margin_m for sample in again.samples])
print(f"static, both feet: the net CoP at least {net.min() * 100:.1f} cm inside the polygon")
rolled, outside = int(np.argmax(tilts.max(axis=0))), int(np.argmin(margins.min(axis=0)))
worst_step = int(np.argmin(margins[:, outside]))   # where that sole's CoP is furthest out
cop_in_sole = np.array(details.local_cop)[worst_step, outside, :2]
sole_xy = details.corners[SOLES[outside]][:, :2]   # the sole's corners, in its frame
sole_min, sole_max = sole_xy.min(axis=0), sole_xy.max(axis=0)
beyond = cop_in_sole - np.clip(cop_in_sole, sole_min, sole_max)   # how far past each edge
axis = int(np.argmax(np.abs(beyond)))
inner = "right" if SOLES[outside] == "left_sole" else "left"   # the side facing the other foot
edge = {(0, 1): "front (toe)", (0, -1): "back (heel)", (1, 1): "left", (1, -1): "right"}[
    (axis, int(np.sign(beyond[axis])))]
edge += " (inner: towards the other foot)" if edge == inner else ""

print(f"static, {SOLES[outside]} at {again.samples[worst_step].t:.2f} s: its commanded CoP at"
      f" (x, y) = {np.round(cop_in_sole * 1000, 1)} mm in its own frame"
      " (aligned with the world's when standing: x forward, y to the robot's left),"
      f" the sole spanning x {np.round([sole_min[0] * 1000, sole_max[0] * 1000], 1)} mm,"
      f" y {np.round([sole_min[1] * 1000, sole_max[1] * 1000], 1)} mm: past its {edge} edge")
reasons.say("which foot", f"The foot that tilts past {MAX_FOOT_TILT_DEG:g}° is the one of {SOLES[rolled]} "
            f"({tilts[:, rolled].max():.1f}°, the other {tilts[:, 1 - rolled].max():.1f}°), and "
            f"{SOLES[rolled]} is the sole whose commanded CoP left its edges, past its {edge} "
            f"edge by {-margins[:, outside].min() * 1000:.1f} mm, while the net CoP stayed "
            f"{net.min() * 100:.1f} cm inside the polygon. Why the QP asks this of the "
            f"{SOLES[rolled]}, and not of the other sole, is not shown here.",
            holds=bool(rolled == outside and margins[:, outside].min() < 0 < net.min()
                       and tilts[:, rolled].max() > 5 > tilts[:, 1 - rolled].max()))

# %% [markdown]
# **What the hand asks for.** Eq. 2's error for the hand task is the squared difference between
# the hand's acceleration and its reference acceleration $\xi^*$ of eq. 3. As the hand falls
# behind its reference, $\xi^*$ grows with $\varepsilon$. Eq. 4 multiplies that error by the
# hand's weight, 0.1 under static weights, and balancing's by 1. The observer's $\xi^*$, at the
# run's first and last step:

# %%
xi_star, desired = np.array(details.xi_star), np.array(details.desired)
for label, k in (("first", 0), ("last", -1)):
    print(f"static, {label} step: ξ* (x, y, z) = {xi_star[k]} m/s², |ξ*| ="
          f" {np.linalg.norm(xi_star[k]):.2f} m/s²; the reference's own acceleration"
          f" {np.linalg.norm(desired[k]):.2f} m/s²")
reasons.say("demand", "A small weight does not make a small demand: under static weights the "
            f"hand's reference acceleration grew from {np.linalg.norm(xi_star[0]):.2f} to "
            f"{np.linalg.norm(xi_star[-1]):.2f} m/s² by the fall, almost all of it the PD term "
            f"(the reference's own acceleration is {np.linalg.norm(desired[-1]):.2f} m/s²), "
            f"as its error grew to {largest_error * 100:.1f} cm. This lesson does not separate "
            "how much of the tilt that demand causes.",
            holds=bool(np.linalg.norm(xi_star[-1]) > 5 * max(np.linalg.norm(xi_star[0]),
                                                             np.linalg.norm(desired[-1]))))

# %% [markdown]
# **D3**, §IV:
#
# > Despite the ZMP balancing being 10x more important than the right hand task, it still fails because the accumulated error at the apex of the sweeping movement generates large enough accelerations in the y direction to perturb the ZMP balancing.
#
# Its parts, each checked: the static hand weights are $1/\beta$ against the balancing's 1; when the static run ends (its fall) the hand's error is above the goal margin with y its largest component, and so is the y component of $\xi^*$; and the error it blames is the one *at the apex*, so the run must last until the apex (`t_apex`, computed in section 1). The sentence's "because" is not tested: the cell checks its parts, not that one causes the other.

# %%
e = runs["static"].hand_series("right_hand", "error")[-1]
print(f"static hand weight 1/β = {1 / spec.beta:.1f}, CoP balancing weight"
      f" {scenario.balance.cop_weight:.1f}")
print(f"static, at its last step recorded, {runs['static'].times()[-1]:.2f} s: hand error"
      f" (x, y, z) = {np.round(e * 100, 1)} cm, ξ* = {xi_star[-1]} m/s²")
print(f"static: the run stops (its fall) at {t_static_end:.2f} s, the apex is at {t_apex:.2f} s")
parts = {"balancing weighs 10 times the hand": scenario.balance.cop_weight * spec.beta == 10,
         "the error is above the goal margin": np.linalg.norm(e) > scenario.goal_margin,
         "the error is mainly along y": np.argmax(np.abs(e)) == 1,
         "ξ* is mainly along y": np.argmax(np.abs(xi_star[-1])) == 1,
         "the run lasts until the apex": t_static_end >= t_apex}
print("\n".join(f"   {part}: {bool(ok)}" for part, ok in parts.items()))
verdicts.say("D3", all(parts.values()),
             instead=("of the sentence's parts, this one fails: "
                      + "; ".join(part for part, ok in parts.items() if not ok)
                      + " (the explanation below says when the run stops)."))
reasons.say("before the apex", f"The error at the apex that §IV-C blames never occurs in this "
            f"run: the robot falls at {t_static_end:.2f} s, {t_apex - t_static_end:.2f} s before "
            f"the apex ({t_apex:.2f} s), with a hand error of {np.linalg.norm(e) * 100:.1f} cm at "
            "its last step. Which part of the run tips the robot is not shown here.",
            holds=static["balance"]["lost"] and t_static_end < t_apex)

# %% [markdown]
# ### Variable weights

# %% [markdown]
# **D4**, §IV:
#
# > In the variable weight case, we can see in Fig. 5(b) that the robot successfully attains the goal position of the hand task while remaining balanced.
#
# The hand comes within the goal margin, no fall, the commanded CoP never leaves the polygon of support: `reached(metrics, "right_hand")` and `balanced(metrics)` of `vmwbc.runs.claims`, the two tests the package's claims use. The cell also prints when the reference itself comes within the goal margin, and the y weight when the hand reaches.

# %%
task = variable["tasks"]["right_hand"]
print(f"variable: {variable['status']}, hand closest {task['min_goal_distance_m'] * 100:.2f} cm"
      + (f", reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else ", missed"))
near = np.linalg.norm(reference - sweep.trajectory.goal, axis=1) <= scenario.goal_margin
t_reference_in = float(instants[np.argmax(near & (instants > t_apex))])
print(f"the reference comes within {scenario.goal_margin * 100:g} cm of the goal at"
      f" {t_reference_in:.2f} s; its variance at the trajectory's end,"
      f" {sweep.trajectory.end_time:g} s: {sweep.trajectory.variance(sweep.trajectory.end_time)} m²")
if task["goal_reached"]:
    w_reached = runs["variable"].hand_series("right_hand", "weights")[
        runs["variable"].index_at(task["reached_at_s"]), 1]
    print(f"the y weight when the hand reaches: {w_reached:.3f} (1/β = {1 / spec.beta:.1f})")
holds = reached(variable, "right_hand") and balanced(variable)
verdicts.say("D4", holds,
             instead='the hand misses or the balance is lost.')

# %% [markdown]
# **D5**, §IV:
#
# > The task error plot shows that, the right hand task incurs a large amount of error as in the static case [...]
#
# The largest hand error $\|\varepsilon\|$ of the variable run is at least as large as the static run's. The static run stops at its fall, so the comparison is made twice: over the whole runs, and over the same time, up to the static fall.

# %%
largest = {w: float(np.linalg.norm(r.hand_series("right_hand", "error"), axis=1).max())
           for w, r in runs.items()}
print("largest hand error: " + ", ".join(f"{w} {e * 100:.1f} cm" for w, e in largest.items()))
until_fall = runs["variable"].times() <= t_static_end
variable_errors = np.linalg.norm(runs["variable"].hand_series("right_hand", "error"), axis=1)
largest_until_fall = float(variable_errors[until_fall].max())
print(f"variable, up to {t_static_end:.2f} s (the static fall): {100 * largest_until_fall:.1f} cm")
holds = largest["variable"] >= largest["static"] and largest_until_fall >= largest["static"]
verdicts.say("D5", holds,
             instead="the variable run's error stays smaller than the static run's, over the "
                     "whole runs or up to the static fall.")

# %% [markdown]
# **D6**, §IV:
#
# > [...] but because this occurs during a period of high variance, this error only partially perturbs the ZMP balancing.
#
# The **scaled variance** is the trajectory's variance divided by its largest value (eq. 5), between 0 and 1; the paper bounds it at 0.99 (§II-C: "0.99 is used in this study"). The period of high variance is then where the y weight sits at its floor, $(1 - 0.99)/\beta$ (eq. 6).
#
# The cell checks two parts of the sentence: the largest error falls in that period, and the balancing is only partly perturbed (no fall, the commanded CoP inside the polygon of support; D7 compares how far it moves). The sentence's "because" is not tested. The cell prints the period, and the weights and the variance per direction at the apex.

# %%
run, t = runs["variable"], runs["variable"].times()
floor = (1.0 - scenario.max_scaled_variance) / spec.beta
apex = run.index_at(t_apex)
worst = int(np.argmax(np.linalg.norm(run.hand_series("right_hand", "error"), axis=1)))
w = run.hand_series("right_hand", "weights")
low = t[np.isclose(w[:, 1], floor, rtol=0.05)]
print(f"the y weight at its floor (1 − 0.99)/β = {floor:.3f}: from {low.min():.2f} s to"
      f" {low.max():.2f} s")
print(f"apex at {t[apex]:.2f} s: weights (x, y, z) {w[apex]}, variance"
      f" {sweep.trajectory.variance(t_apex)} m²")
print(f"the path's extent along (x, y, z): {np.ptp(sweep.trajectory.path, axis=0)} m")
print(f"largest error at {t[worst]:.2f} s, y weight then {w[worst, 1]:.4f}"
      f" (static: 1/β = {1 / spec.beta:.1f})")
print(f"variable: balanced (no fall, commanded CoP inside the polygon) {balanced(variable)}")
holds = bool(low.min() <= t[worst] <= low.max()) and balanced(variable)
verdicts.say("D6", holds,
             instead=('the largest error falls outside the period where the y weight is at its '
                      'floor, or the balance is lost.'))

# %% [markdown]
# At the apex the y weight is at its floor while the x and z weights stay near 1/β (printed: z
# dips a little). Eq. 5 divides the variance of all three directions by one scalar, the largest
# over all of them: "Equation (5) also ensures that the DoF variances are scaled relative to one
# another" ([Conventions](../docs/conventions.md#one-normaliser)). The GP variance of a
# direction scales with how far the path spreads along it (eq. 12), and the printed extents and
# variances show the sweep spreads mostly along y.

# %% [markdown]
# **D7**, §IV:
#
# > The CoP is deviated somewhat from its goal location in order to compensate for some of the right hand error but it remains safely within the PoS as shown in Fig. 5(c).
#
# The cell checks the sentence's parts: the commanded CoP moves from its initial position (by more than 1 mm), less than under static weights, and stays inside the polygon of support. The static run stops at its fall, so the displacements are compared over the same time, up to that fall, as well as over the whole runs. Its "in order to compensate for some of the right hand error" is not tested: the cell measures how far the CoP moves, not why.

# %%
moved, moved_until_fall = {}, {}
for w, r in runs.items():
    cop = np.array([sample.commanded_cop for sample in r.samples])
    displacement = np.linalg.norm(cop - cop[0], axis=1)
    moved[w] = float(np.nanmax(displacement))
    moved_until_fall[w] = float(np.nanmax(displacement[r.times() <= t_static_end]))
print("largest CoP displacement: " + ", ".join(f"{w} {m * 100:.2f} cm" for w, m in moved.items()))
print(f"up to {t_static_end:.2f} s (the static fall): "
      + ", ".join(f"{w} {m * 100:.2f} cm" for w, m in moved_until_fall.items()))
print(f"variable: commanded CoP at least {variable['balance']['min_cop_margin_m'] * 100:.1f}"
      " cm inside the polygon of support")
holds = bool(0.001 < moved["variable"] < moved["static"]
             and moved_until_fall["variable"] < moved_until_fall["static"]
             and not variable["balance"]["cop_outside_support"])
verdicts.say("D7", holds,
             instead=('the CoP does not move, moves more than under static weights (over the '
                      'whole runs or up to the static fall), or leaves the polygon.'))

# %% [markdown]
# ## 6. With hard sole CoP limits (the package's variant)
#
# `balance_perturbation_cop_limits` is the same sweep with each sole's CoP held inside the sole by
# the QP (a hard constraint, `cop_limits = true`). The paper has no such variant: the package adds
# it ([Conventions](../docs/conventions.md#balance)) to see what §IV-C's sentences become when
# balance is not only a task. Both runs again, in full (not recorded):

# %%
variant = load_scenario("balance_perturbation_cop_limits")
limits = {w: run_scenario(variant, w).metrics for w in ("static", "variable")}

# %% [markdown]
# **E1**, D1's sentence of §IV-C asked of the package's variant:
#
# > Using static weights for the right hand task results in a loss of balance and ultimately a failure for both tasks [...]
#
# The paper says this of its own scenario, checked as D1. Here it is a question about the variant: is the balance lost (or the CoP out of the polygon) and the hand's goal missed, with hard sole CoP limits? A "does not hold" here says nothing against the paper.

# %%
for w, m in limits.items():
    task = m["tasks"]["right_hand"]
    print(f"hard CoP limits, {w}: {m['status']}, largest foot tilt"
          f" {m['balance']['max_foot_tilt_deg']:.2f}°, hand closest"
          f" {task['min_goal_distance_m'] * 100:.2f} cm"
          + (f", reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else ""))
holds = not balanced(limits["static"]) and not reached(limits["static"], "right_hand")
verdicts.say("E1", holds,
             instead=('with the sole CoP held inside each sole by the QP, the static run keeps its '
                      'balance or its hand reaches (the lines above say which).'))
reach_times = {"variable, balance a task": variable["tasks"]["right_hand"]["reached_at_s"]} | {
    f"{w}, hard limits": m["tasks"]["right_hand"]["reached_at_s"] for w, m in limits.items()}
reasons.say("alike", "With hard sole CoP limits the static run reaches its goal too. The three "
            "runs that reach do so at " + ", ".join(f"{t_in:.2f} s ({run})"
                                                   for run, t_in in reach_times.items())
            + f", while the reference itself comes within the goal margin at "
            f"{t_reference_in:.2f} s (D4): the instant is set by the trajectory's timing, not by "
            "the weights. In when they reach and whether they keep their balance, the two "
            "weightings end alike with this safeguard.",
            holds=balanced(limits["static"]) and all(
                t_in is not None and abs(t_in - t_reference_in) < 0.1
                for t_in in reach_times.values()))

# %% [markdown]
# **E2**, D4's sentence of §IV-C asked of the package's variant:
#
# > In the variable weight case [...] the robot successfully attains the goal position of the hand task while remaining balanced.
#
# As D4, with the hard limits.

# %%
holds = reached(limits["variable"], "right_hand") and balanced(limits["variable"])
print(f"hard CoP limits, variable: reached {reached(limits['variable'], 'right_hand')},"
      f" balanced {balanced(limits['variable'])}")
verdicts.say("E2", holds,
             instead='the hand misses or the balance is lost with the hard limits.')

# %% [markdown]
# ## Summary
#
# The claims that `vmwbc reproduce` checks for §IV-C (`vmwbc.runs.claims`, one per weighting),
# for these runs and for the variant with hard CoP limits; then every sentence checked above.

# %%
for claim in check_claims([static, variable, *limits.values()]):
    print(f"{claim['scenario']}: {claim['claim']}:"
          f" {'holds' if claim['holds'] else 'does NOT hold'}")
print()
print(verdicts.summary())
print(reasons.summary())
