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
# One right hand task sweeps wide to the right and back in front of the chest, with no middle
# waypoint, beside **CoP (ZMP) balancing** at weight 1: a task that keeps the centre of pressure
# (CoP, the point of the soles through which the ground pushes back; the paper's ZMP) where it
# is. The hand has $\beta = 10$ (β divides the weight,
# [Conventions](../docs/conventions.md#beta-divides)): with static weights $W = I/10$, balancing
# is ten times as important. The sweep's apex is placed out of the arm's reach (the scenario's
# design): on its way there the reference leaves the arm's reach and the hand's error grows, and
# with it the task's PD term, the reference acceleration the controller asks of the hand
# (proportional to the error and to its rate). Whether balancing still wins under static weights
# is the prediction below; §IV-C answers, and section 5 checks it. With variable weights the
# apex is where the variance is highest, the weight drops to its floor $(1 - 0.99)/\beta$ (eq. 6
# with the normalised variance clamped at 0.99,
# [Conventions](../docs/conventions.md#one-normaliser)), and the hand should lag instead of
# dragging the body, then reach its goal once the variance returns to zero.
#
# Balancing is a *task* here ([Conventions](../docs/conventions.md#balance)) (weight 1), not a constraint:
# hard sole CoP limits would
# let no soft task tip the robot in the model. Both are reported here: the scenario as designed,
# then `balance_perturbation_cop_limits` with the hard limits.
#
# In this notebook you will:
#
# 1. load the scenario and find, from its trajectory, when the sweep reaches its apex;
# 2. run it in full with static and with variable weights, each recorded for Rerun;
# 3. draw the figure of Fig. 5(c): weights, errors, distance to goal, CoP against the polygon of
#    support;
# 4. watch both runs in the embedded Rerun viewer;
# 5. go through §IV-C sentence by sentence, each checked against the data, its verdict written
#    under the cell from the numbers it printed;
# 6. run the same sweep with hard CoP limits and compare.

# %%
# %matplotlib inline
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from vmwbc import (
    check_claims,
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
from vmwbc.runs.runner import hand_tasks
from vmwbc.views.recording import sole_contact_arrows
from vmwbc.views.verdicts import Reasons, Verdicts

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
# sweep is bent by a control point (`via` in the file: a point that pulls the path towards it,
# which the path does not pass), so the variance of the Gaussian process (GP) of eqs. 7–13
# (notebook 01), zero at the two waypoints, peaks between them.

# %%
scenario = load_scenario("balance_perturbation")
print(scenario.describe())

# %% [markdown]
# The file's comments are design notes (how the sweep was tuned, with approximate figures from
# runs made while tuning it; their apex "at t = 4.3 s" is the sweep's middle, not where the
# reference is rightmost). This lesson does not rely on them. Where the reference is rightmost,
# the **apex**, is computed here from the trajectory, before any run, at the control instants of
# the runs:

# %%
(sweep,) = hand_tasks(scenario, robot, robot.standing_configuration(load_posture()), "variable")
instants = np.arange(round(scenario.duration * scenario.control_rate)) / scenario.control_rate
reference_y = sweep.trajectory.sample(instants).position[:, 1]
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
# `run_scenario(scenario, weights)` runs the scenario in full on the simulated iCub (PyBullet,
# 1 kHz physics), its whole-body QP (eq. 4) solved at the scenario's control rate. The two runs
# differ only in the hand tasks' weights: **static** is eq. 6 with the variance forced to zero,
# $W = I/\beta$; **variable** is eq. 6 with the trajectory's variance (eqs. 5–13). A run stops
# early if the robot falls (a foot tilted more than 5° or the waist dropped more than 5 cm).
#
# `recorded_runs(scenario, OUT)` makes both runs, each recorded by a `Recorder` into a Rerun file
# (`results/NAME_WEIGHTS.rrd` beside the notebook, git-ignored): for each weighting it calls
# `run_scenario(scenario, weights, observers=[Recorder(file_recording(path))])`, as notebook 00
# does step by step. Both runs take a while: the whole scenario is simulated, step by step.

# %%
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
demand = ("a small weight does not make a small demand: as the reference runs away from the "
          "hand, the hand's error grows, its PD reference acceleration with it, and weight times "
          "squared error is what the QP weighs against balancing (eq. 4). Under static weights "
          f"the hand's error reached {largest_error * 100:.1f} cm and a foot tilted by up to "
          f"{static['balance']['max_foot_tilt_deg']:.1f}° (a fall is a tilt over 5°) at "
          f"{t_static_end:.2f} s, before the sweep's apex at {t_apex:.2f} s.")
demand_holds = bool(static["balance"]["lost"] and largest_error > scenario.goal_margin
                    and t_static_end < t_apex)
grade_prediction(
    prediction,
    {"yes": "the robot keeps its balance under static weights",
     "no": "the robot loses its balance under static weights"},
    outcome="no" if static["balance"]["lost"] else "yes",
    why=reasons.check("demand", demand, demand_holds))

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
# Under the viewers, a picture of the same recordings, drawn from the files: it stays when the
# notebook is saved, where a live viewer does not.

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
# Under static weights the run ends in a fall (a foot tilted more than 5° or the waist dropped more than 5 cm) and the hand misses its goal.

# %%
task = static["tasks"]["right_hand"]
print(f"static: {static['status']} after {static['sim_time_s']:.2f} s, largest foot tilt"
      f" {static['balance']['max_foot_tilt_deg']:.1f}°, hand closest"
      f" {task['min_goal_distance_m'] * 100:.1f} cm to its goal")
holds = static["balance"]["lost"] and not task["goal_reached"]
verdicts.say("D1", holds,
             instead='the robot keeps its balance, or the hand reaches.')
reasons.say("demand", demand[0].upper() + demand[1:], demand_holds)   # the prediction's answer

# %% [markdown]
# **D2**, §IV:
#
# > We can confirm this loss of balance by observing that the CoP moves outside of the Polygon of Support, or PoS, in Fig. 5(c).
#
# The CoP judged against the polygon of support is the one the QP commands, the CoP of its contact wrenches (`vmwbc.runs.monitor`: the measured CoP, a mean of contact points, can never leave their hull). The metrics' `min_cop_margin_m` is its smallest signed distance to the polygon's edges, negative outside.

# %%
balance = static["balance"]
print(f"static: commanded CoP at least {balance['min_cop_margin_m'] * 100:.1f} cm inside the"
      f" polygon of support; left it: {balance['cop_outside_support']}")
holds = balance["cop_outside_support"]
verdicts.say("D2", holds,
             instead=('the net CoP stays inside the polygon, while a foot rolls (D1). The cell after '
                      'this one shows where the balance is lost instead: at one sole.'))


# %% [markdown]
# **Where the balance is lost.** The net CoP averages the two feet. Balancing is a task on that
# net CoP, with no per-sole limit, so the QP may ask one sole for a CoP on or beyond its own edge
# — which the ground cannot supply: that foot rolls. The observer below (a `RunObserver`, as the
# `Recorder` is) computes each sole's commanded CoP with `recording.sole_contact_arrows` and its
# distance to that sole's edges; the static run is run once more to collect them.

# %%
class SoleCoPs:
    """A run observer: each sole's commanded CoP and its signed distance to the sole's edges."""

    def __init__(self):
        self.margins = []

    def start(self, setup):
        self.corners = setup.robot.sole_corners

    def step(self, sample, step):
        origins, _ = sole_contact_arrows(step)   # each sole's CoP, from the QP's wrenches
        row = []
        for k, sole in enumerate(SOLES):
            placement = step.state.frames[sole].placement
            corners = (placement.rotation @ self.corners[sole].T).T + placement.translation
            row.append(polygon_margin(corners[:, :2], origins[k, :2]))
        self.margins.append(row)

    def event(self, event):
        pass

    def finish(self, metrics):
        pass


# %%
soles = SoleCoPs()
again = run_scenario(scenario, "static", observers=[soles])
margins = np.array(soles.margins)
assert again.metrics["status"] == static["status"]   # the same run again
for k, sole in enumerate(SOLES):
    closest = margins[:, k].min()
    where = (f"{closest * 1000:.1f} mm inside its edges" if closest >= 0
             else f"{-closest * 1000:.1f} mm OUTSIDE the sole")
    print(f"static, {sole}: its commanded CoP comes at worst {where}")
net = np.array([sample.cop_margin_m for sample in again.samples])
print(f"static, both feet: the net CoP at least {net.min() * 100:.1f} cm inside the polygon")
assert margins.min() < 0.002 < net.min()   # a sole's CoP reaches its edge, the net CoP does not

# %% [markdown]
# **D3**, §IV:
#
# > Despite the ZMP balancing being 10x more important than the right hand task, it still fails because the accumulated error at the apex of the sweeping movement generates large enough accelerations in the y direction to perturb the ZMP balancing.
#
# The static hand weights are $1/\beta$ against the balancing's 1; when the static run ends (its fall) the hand's error is above the goal margin with y its largest component; and, as the sentence says, the error that tips the robot is the one *at the apex*: the run lasts until the apex (`t_apex`, computed in section 1).

# %%
(spec,) = scenario.hands
print(f"static hand weight 1/β = {1 / spec.beta:.1f}, CoP balancing weight"
      f" {scenario.balance.cop_weight:.1f}")
e = runs["static"].hand_series("right_hand", "error")[-1]
print(f"static, at {runs['static'].times()[-1]:.2f} s: hand error (x, y, z) ="
      f" {np.round(e * 100, 1)} cm")
print(f"static: the run ends at {t_static_end:.2f} s, the apex is at {t_apex:.2f} s")
holds = bool(scenario.balance.cop_weight / (1 / spec.beta) == 10
             and np.argmax(np.abs(e)) == 1 and np.linalg.norm(e) > scenario.goal_margin
             and t_static_end >= t_apex)
verdicts.say("D3", holds,
             instead=("the error is small or not mainly along y when the robot falls, or the robot "
                      "falls before the apex (the explanation below says which error tips it)."))
reference = runs["static"].hand_series("right_hand", "reference")[:, 1]
reasons.say("before the apex", f"On this robot the error that tips the static run is not the "
            f"one at the apex: the run stops at its fall, {t_static_end:.2f} s, "
            f"{t_apex - t_static_end:.2f} s before the apex ({t_apex:.2f} s), its reference then "
            f"{100 * (reference[0] - reference[-1]):.0f} cm right of the start; the error "
            f"accumulated on the way there, {np.linalg.norm(e) * 100:.1f} cm at the fall, is enough.",
            holds=static["balance"]["lost"] and t_static_end < t_apex
            and np.linalg.norm(e) > scenario.goal_margin)

# %% [markdown]
# ### Variable weights

# %% [markdown]
# **D4**, §IV:
#
# > In the variable weight case, we can see in Fig. 5(b) that the robot successfully attains the goal position of the hand task while remaining balanced.
#
# The hand comes within the goal margin, no fall, the commanded CoP never leaves the polygon of support.

# %%
task = variable["tasks"]["right_hand"]
print(f"variable: {variable['status']}, hand closest {task['min_goal_distance_m'] * 100:.2f} cm"
      + (f", reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else ", missed"))
holds = reached(variable, "right_hand") and balanced(variable)
verdicts.say("D4", holds,
             instead='the hand misses or the balance is lost.')

# %% [markdown]
# **D5**, §IV:
#
# > The task error plot shows that, the right hand task incurs a large amount of error as in the static case [...]
#
# The largest hand error $\|\varepsilon\|$ of the variable run is at least as large as the static run's (which ends at its fall).

# %%
largest = {w: float(np.linalg.norm(r.hand_series("right_hand", "error"), axis=1).max())
           for w, r in runs.items()}
print("largest hand error: " + ", ".join(f"{w} {e * 100:.1f} cm" for w, e in largest.items()))
holds = largest["variable"] >= largest["static"]
verdicts.say("D5", holds,
             instead="the variable run's error stays smaller than the static run's.")

# %% [markdown]
# **D6**, §IV:
#
# > [...] but because this occurs during a period of high variance, this error only partially perturbs the ZMP balancing.
#
# The sweep's apex (the rightmost point of its reference) is where its variance is highest: there the y weight should be at its floor, $(1 - 0.99)/\beta$ (eq. 6 with the 0.99 clamp), and it is still low when the error is largest.

# %%
run, t = runs["variable"], runs["variable"].times()
(spec,) = scenario.hands
floor = (1.0 - scenario.max_scaled_variance) / spec.beta
apex = run.index_at(t_apex)
worst = int(np.argmax(np.linalg.norm(run.hand_series("right_hand", "error"), axis=1)))
w = run.hand_series("right_hand", "weights")
print(f"apex at {t[apex]:.2f} s: weights (x, y, z) {w[apex]}, floor (1 − 0.99)/β = {floor:.3f}")
print(f"largest error at {t[worst]:.2f} s, y weight then {w[worst, 1]:.4f}"
      f" (static: 1/β = {1 / spec.beta:.1f})")
holds = bool(np.isclose(w[apex, 1], floor, rtol=0.05) and w[worst, 1] < 0.1 / spec.beta)
verdicts.say("D6", holds,
             instead=('the y weight is not at its floor at the apex, or not low when the error is '
                      'largest.'))

# %% [markdown]
# **D7**, §IV:
#
# > The CoP is deviated somewhat from its goal location in order to compensate for some of the right hand error but it remains safely within the PoS as shown in Fig. 5(c).
#
# The commanded CoP moves from its initial position (by more than 1 mm), less than under static weights, and stays inside the polygon of support.

# %%
moved = {}
for w, r in runs.items():
    cop = np.array([sample.commanded_cop for sample in r.samples])
    moved[w] = float(np.nanmax(np.linalg.norm(cop - cop[0], axis=1)))
print("largest CoP displacement: " + ", ".join(f"{w} {m * 100:.2f} cm" for w, m in moved.items()))
print(f"variable: commanded CoP at least {variable['balance']['min_cop_margin_m'] * 100:.1f} cm"
      f" inside the polygon of support")
holds = bool(0.001 < moved["variable"] < moved["static"]
             and not variable["balance"]["cop_outside_support"])
verdicts.say("D7", holds,
             instead=('the CoP does not move, moves more than under static weights, or leaves the '
                      'polygon.'))

# %% [markdown]
# ## 6. With hard sole CoP limits
#
# `balance_perturbation_cop_limits` is the same sweep with each sole's CoP held inside the sole by
# the QP (a hard constraint, `cop_limits = true`). It is judged by the same claims. Both runs again,
# in full (not recorded):

# %%
variant = load_scenario("balance_perturbation_cop_limits")
limits = {w: run_scenario(variant, w).metrics for w in ("static", "variable")}

# %% [markdown]
# **E1**, §IV:
#
# > [with hard sole CoP limits] Using static weights for the right hand task results in a loss of balance and ultimately a failure for both tasks [...]
#
# The claim of the results table for §IV-C's static run: balance lost or the CoP out of the polygon, and the hand misses.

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
                      'balance (and see whether its hand reaches): the failure of §IV-C needs balance '
                      'to be a task.'))
same = {key: {w: m["tasks"]["right_hand"][key] for w, m in limits.items()}
        for key in ("goal_reached", "reached_at_s")}
if balanced(limits["static"]) and len(set(same["goal_reached"].values())) == 1:
    display(Markdown(
        "**What this variant shows.** With hard sole CoP limits the static run "
        + ("reaches its goal too, at "
           f"{same['reached_at_s']['static']:.2f} s against the variable run's "
           f"{same['reached_at_s']['variable']:.2f} s" if same["goal_reached"]["static"]
           else "misses its goal, as the variable run does")
        + ": with this safeguard the two weightings end alike, so this variant cannot show what "
        "the variable weights add. The scenario of §IV-C, where they differ, is the one with "
        "balance a task (sections 2–5)."))

# %% [markdown]
# **E2**, §IV:
#
# > [with hard sole CoP limits] In the variable weight case [...] the robot successfully attains the goal position of the hand task while remaining balanced.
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
# The claims of the README's results table (one claim per line of §IV that `vmwbc reproduce`
# checks, `vmwbc.runs.claims`)
# for these runs, and for the variant with hard CoP limits, then every sentence checked above.

# %%
for claim in check_claims([static, variable, *limits.values()]):
    print(f"{claim['scenario']}: {claim['claim']}:"
          f" {'holds' if claim['holds'] else 'does NOT hold'}")
print()
print(verdicts.summary())
print(reasons.summary())
