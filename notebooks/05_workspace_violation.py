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
# # 05 — Workspace violation: static against variable weights
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §III-B (the scenario), §IV-B (its results) and Fig. 4.*
#
# Two hand tasks, each going to its goal by its middle waypoint and holding it there to the end of
# its trajectory (the times are printed below), with goals placed **further apart than the arms
# can span** while standing: the design of this scenario
# ([Conventions](../docs/conventions.md#designs), design (b)), which the static run below puts to
# the test. A hand within the goal margin of its goal is **deactivated**, its weight set to 0
# ("the object has been picked", §III-B). §IV-B tells what happens: with static weights the hands
# rest between their goals, neither within the margin; with variable weights one hand wins, is
# deactivated, and the other then reaches.
#
# In this notebook you will:
#
# 1. load the scenario and its waypoints;
# 2. run it in full with static and with variable weights, each recorded for Rerun;
# 3. draw the figure of Fig. 4(c): weights, errors, distances to goal (circles where a task is
#    deactivated);
# 4. watch both runs in the embedded Rerun viewer;
# 5. go through §IV-B sentence by sentence, each checked against the data, its verdict written
#    under the cell from the numbers it printed.

# %%
# %matplotlib inline
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from vmwbc import (
    check_claims,
    load_posture,
    load_robot,
    load_scenario,
    recorded_runs,
    scenario_figure,
    show_recordings,
)
from vmwbc.course import grade_prediction
from vmwbc.runs.claims import balanced, one_then_the_other, reached
from vmwbc.views.conflict import conflict_reason, read_conflict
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
# §III-B: "the left and right hand tasks last 6.3 s and 6.2 s respectively, and are executed with
# β = 1.0", through waypoints at the beginning, middle and end; `deactivate_at_goal = true` turns
# on the deactivation. The waypoints are ours (`data/scenarios/workspace_violation.toml`), the
# first being the hand's position at the start.

# %%
scenario = load_scenario("workspace_violation")
print(scenario.describe())

# %% [markdown]
# The file's comments are design notes (how these goals were chosen, from searches and runs not
# shown here); this lesson does not rely on them, and reads what it says from the runs. What it
# needs from the file is its data, printed above, and how far apart the goals lie sideways
# (along y, positive to the robot's left):

# %%
left_goal, right_goal = ({s.name: s for s in scenario.hands}[name].goal
                         for name in ("left_hand", "right_hand"))
print(f"the goals are {(left_goal[1] - right_goal[1]) * 100:.0f} cm apart along y"
      f" (left hand y = {left_goal[1]:+.2f} m, right hand y = {right_goal[1]:+.2f} m)")

# %% [markdown]
# **Predict, then run.** The goals are far apart sideways, both hands weigh alike at the start,
# and a hand is deactivated once within the goal margin. Before running the next cells, write your answer: with
# variable weights, which hand will reach its goal first?

# %%
prediction = None   # "left", "right" or "neither"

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
reached_at = {name.split("_")[0]: task["reached_at_s"] for name, task in variable["tasks"].items()
              if task["goal_reached"]}
conflict = read_conflict(scenario, robot, robot.standing_configuration(load_posture()),
                         variable["tasks"])
grade_prediction(
    prediction,
    {"left": "the left hand reaches first", "right": "the right hand reaches first",
     "neither": "neither hand reaches"},
    outcome=min(reached_at, key=reached_at.get) if reached_at else "neither",
    why=reasons.check("wins", *conflict_reason(conflict, scenario.shared_normalizer)))

# %% [markdown]
# ## 3. The figure of Fig. 4(c)
#
# Both runs side by side (static left, variable right): the hand tasks' weights per direction
# x, y, z of the hand task (eq. 6), their errors, their distances to goal against the 3 cm margin — an orange circle marks the instant a
# task is deactivated, after which its weight is 0. Left hand solid, right hand dashed.

# %%
fig = scenario_figure(scenario.title, {w: r.samples for w, r in runs.items()},
                      scenario.goal_margin)
plt.show()

# %% [markdown]
# After its deactivation a hand weighs 0: no task holds it at its goal any more, and the
# distance plot shows it moving away. A goal counts as reached if the hand came within the margin
# at some time during the run ([Conventions](../docs/conventions.md#reached)), as in §IV. How far
# each hand ends from its goal:

# %%
for name, task in variable["tasks"].items():
    if task["deactivated_at_s"] is not None:
        print(f"variable, {name}: deactivated at {task['deactivated_at_s']:.2f} s, then"
              f" {task['final_goal_distance_m'] * 100:.1f} cm from its goal at the end")

# %% [markdown]
# ## 4. Watch the runs
#
# `show_recordings` shows the two recordings side by side, static on the left and variable on the
# right, each in a live Rerun viewer embedded in the notebook: the robot in 3D with its goals,
# paths and variance tubes (ellipsoids of one standard deviation of the trajectory's
# variance per direction, along the path) above, the time series below (pick one in the tabs). Drag a viewer's
# time cursor to replay its run. The viewer is installed with `rerun-notebook` and served from this
# machine: nothing comes from the network.
#
# Under the viewers, a picture of the same recordings, drawn from the files: it stays when the
# notebook is saved, where a live viewer does not.

# %%
# NBVAL_IGNORE_OUTPUT
show_recordings({weights: OUT / f"{scenario.name}_{weights}.rrd" for weights in runs})

# %% [markdown]
# ## 5. §IV-B, sentence by sentence
#
# ### Static weights

# %% [markdown]
# **C1**, §IV:
#
# > Figure 4(a) shows the static execution of the two hand tasks and although the hands seem to reach their goal positions, close inspection of the distance to goal plot in 4(c) shows that they never attain the 3.0cm error threshold limit.
#
# Neither hand comes within the goal margin under static weights.

# %%
for name, task in static["tasks"].items():
    print(f"static, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm,"
          f" {'reached' if task['goal_reached'] else 'missed'}")
holds = not reached(static, "left_hand") and not reached(static, "right_hand")
verdicts.say("C1", holds,
             instead='at least one hand reaches its goal with static weights.')

# %% [markdown]
# **C2**, §IV:
#
# > As a result, they rest in a local minimum between their two objectives.
#
# At the end of the static run the hands are at rest (they move less than 5 mm over the last 0.5 s), outside the goal margin, and each is held back towards the other: its error along y points away from the other hand, outwards to its own goal.

# %%
run = runs["static"]
last = run.times() >= run.times()[-1] - 0.5
holds = True
for spec in scenario.hands:
    position = run.hand_series(spec.name, "position")[last]
    moved = float(np.linalg.norm(position[-1] - position[0]))
    e_y = float(run.hand_series(spec.name, "error")[-1, 1])
    outwards = bool(np.sign(e_y) == np.sign(spec.goal[1]))
    distance = static["tasks"][spec.name]["final_goal_distance_m"]
    print(f"static, {spec.name}: moved {moved * 1000:.1f} mm in the last 0.5 s,"
          f" {distance * 100:.1f} cm from its goal, y error {e_y * 100:.1f} cm"
          f" ({'outwards' if outwards else 'inwards'})")
    holds &= moved < 0.005 and distance > scenario.goal_margin and outwards
verdicts.say("C2", holds,
             instead=('a hand still moves at the end, has reached, or is not held back towards the '
                      'other.'))

# %% [markdown]
# ### Variable weights

# %% [markdown]
# **C3**, §IV:
#
# > When variable weights are applied to the simultaneous execution of the two hand tasks, the robot achieves its right hand goal first, thereby deactivating the right hand task [...]
#
# The metrics' `deactivated_at_s` (a hand within 3 cm of its goal is deactivated, its weight set to 0, §III-B); the samples' `hands[...].active` must agree with them.

# %%
run = runs["variable"]
off = {name: task["deactivated_at_s"] for name, task in variable["tasks"].items()}
for name, t_off in off.items():
    active = run.hand_series(name, "active")
    first_off = float(run.times()[np.argmin(active)]) if not active.all() else None
    # the samples agree: the task is inactive from the control step after its deactivation on
    assert (first_off is None and t_off is None) or np.isclose(
        first_off, t_off + 1 / scenario.control_rate)
    print(f"variable, {name}: " + (f"deactivated at {t_off:.2f} s" if t_off is not None
                                     else "never deactivated"))
order = sorted((t_off, name) for name, t_off in off.items() if t_off is not None)
holds = bool(order) and order[0][1] == "right_hand"
verdicts.say("C3", holds,
             instead='the right hand is not the first to be deactivated (or no hand is).')

# %% [markdown]
# **C4**, §IV:
#
# > [...] and then proceeds to finish the left hand task; this is shown in Fig. 4(b).
#
# `claims.one_then_the_other`: both hands reach, the first deactivated before the second reaches, balance kept — the right hand first.

# %%
for name, task in variable["tasks"].items():
    when = f"reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else "missed"
    print(f"variable, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm, {when}")
right_first = (variable["tasks"]["right_hand"]["deactivated_at_s"] or np.inf) < (
    variable["tasks"]["left_hand"]["reached_at_s"] or np.inf)
holds = one_then_the_other(variable) and balanced(variable) and right_first
verdicts.say("C4", holds,
             instead='the second hand does not reach its goal after the first is deactivated.')

# %% [markdown]
# ### Why the right hand wins

# %% [markdown]
# **C5**, §IV:
#
# > In both the right and left hand movements, the y directional component develops large errors near the goal locations. The errors are roughly equivalent (see Fig. 4(c) static task error plot) [...]
#
# At the end of the static run, for each hand, y is the largest component of the error and exceeds the goal margin; the two hands' y errors are within 25 % of each other.

# %%
e_end = {spec.name: runs["static"].hand_series(spec.name, "error")[-1] for spec in scenario.hands}
for name, e in e_end.items():
    print(f"static, {name}: error at the end (x, y, z) = {np.round(e * 100, 1)} cm")
e_y = np.abs([e[1] for e in e_end.values()])
largest = all(np.argmax(np.abs(e)) == 1 for e in e_end.values())
holds = bool(largest and e_y.min() > scenario.goal_margin and e_y.min() >= 0.75 * e_y.max())
print(f"ratio of the smaller to the larger y error: {e_y.min() / e_y.max():.2f}")
verdicts.say("C5", holds,
             instead=('the y errors are not the largest components, are small, or differ by more than '
                      '25 %.'))

# %% [markdown]
# **C6**, §IV:
#
# > [...] and therefore whichever task has the largest $w_{y_i}$ dominates in the WB controller output - the right hand task in this case (see Fig. 4(c) hand task weight plots).
#
# Under variable weights, the mean $w_y$ of each hand over the second before the first deactivation (or before the last trajectory's end, if none): the right hand's should be the larger, and the right hand the first deactivated.

# %%
run, t = runs["variable"], runs["variable"].times()
offs = [task["deactivated_at_s"] for task in variable["tasks"].values()
        if task["deactivated_at_s"] is not None]
t_end = min(offs) if offs else max(spec.times[-1] for spec in scenario.hands)
window = (t > t_end - 1.0) & (t <= t_end)
w_y = {spec.name: float(run.hand_series(spec.name, "weights")[window, 1].mean())
       for spec in scenario.hands}
print(f"mean w_y over ({t_end - 1:.2f} s, {t_end:.2f} s]: "
      + ", ".join(f"{name} {w:.3f}" for name, w in w_y.items()))
first = min(variable["tasks"].items(), key=lambda item: item[1]["deactivated_at_s"] or np.inf)
print(f"first deactivated: {first[0] if first[1]['deactivated_at_s'] is not None else 'none'}")
holds = (w_y["right_hand"] > w_y["left_hand"] and first[0] == "right_hand"
         and first[1]["deactivated_at_s"] is not None)
verdicts.say("C6", holds,
             instead=('the hand with the larger $w_y$ is not the right, or does not win (see which is '
                      'first deactivated).'))

# %% [markdown]
# Why the right hand's $w_y$ is the larger: the weights over the whole conflict, from the goals'
# time to the first deactivation, computed from the hand tasks (eqs. 5–13, known before the run)
# and checked against the run's own samples, beside the trajectories' end times.

# %%
if conflict is not None:
    in_conflict = (t > conflict.start) & (t <= conflict.stop)
    for name, mean in conflict.mean_y.items():
        sampled = float(run.hand_series(name, "weights")[in_conflict, 1].mean())
        print(f"{name}: mean w_y {mean:.3f} over ({conflict.start:g} s, {conflict.stop:.2f} s],"
              f" {sampled:.3f} in the run's samples; largest variance"
              f" {conflict.largest_variance[name]:.2e} m²; trajectory ends at"
              f" {conflict.ends[name]:g} s")
        assert abs(sampled - mean) < 1e-3   # the run weighed its hands as computed
reasons.say("wins", *conflict_reason(conflict, scenario.shared_normalizer))

# %% [markdown]
# **C7**, §IV:
#
# > Once the right hand task is deactivated, all conflicts are removed and the left hand task is able to recuperate its accumulated error and be deactivated as well.
#
# At the right hand's deactivation, the left hand is still outside the goal margin (it has accumulated error), and it is deactivated later.

# %%
run = runs["variable"]
t_right = variable["tasks"]["right_hand"]["deactivated_at_s"]
t_left = variable["tasks"]["left_hand"]["deactivated_at_s"]
if t_right is None:
    print("variable: the right hand is never deactivated")
    holds = False
else:
    left_then = float(run.hand_series("left_hand", "distance_to_goal")[run.index_at(t_right)])
    print(f"variable: at {t_right:.2f} s the left hand is {left_then * 100:.1f} cm from its goal;"
          + (f" it is deactivated at {t_left:.2f} s" if t_left is not None
             else " it is never deactivated"))
    holds = bool(left_then > scenario.goal_margin and t_left is not None and t_left > t_right)
verdicts.say("C7", holds,
             instead=('the right hand is never deactivated, or the left hand does not recover its error '
                      'afterwards.'))

# %% [markdown]
# ## Summary
#
# The claims of the README's results table (one claim per line of §IV that `vmwbc reproduce`
# checks, `vmwbc.runs.claims`) for these runs, then every sentence checked above.

# %%
for claim in check_claims([static, variable]):
    print(f"{claim['scenario']}: {claim['claim']}:"
          f" {'holds' if claim['holds'] else 'does NOT hold'}")
print()
print(verdicts.summary())
print(reasons.summary())
