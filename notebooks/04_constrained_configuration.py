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
# # 04 — Constrained configuration: static against variable weights
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §III-A (the scenario), §IV-A (its results) and Fig. 3.*
#
# Two hand tasks, each following a trajectory through a middle waypoint to a goal (6.4 s and
# 6.1 s, as in §III-A), stand beside the waist-height task of §III-A (static weight 1), the
# balancing task that keeps the CoP (centre of pressure: the point of the soles through which
# the ground pushes back) inside the feet, a posture task, and a task that keeps the torso
# upright. The two goals each need the torso turned its own way, and it can turn only one way at
# a time: a **constrained configuration** ([Conventions](../docs/conventions.md#designs), design
# (a)). §IV-A tells what happens: with static weights $W = I/\beta$ (β *divides* the weight, so a
# larger β makes a task less important: [Conventions](../docs/conventions.md#beta-divides)) the
# arms run to their limits and a hand misses (which one is your prediction below); with variable
# weights (eq. 6) the right hand's weight rises first, the robot gives its DoF to it, the left
# arm's joints are pulled away from their limits, and both hands reach. This notebook checks each
# of those sentences on the simulated iCub; section 6 looks at the left arm's joints during the
# runs.
#
# In this notebook you will:
#
# 1. load the scenario and its waypoints;
# 2. run it in full with static and with variable weights, each recorded for Rerun;
# 3. draw the figure of Fig. 3(c): weights, errors, distances to goal, left-arm joints;
# 4. watch both runs in the embedded Rerun viewer;
# 5. go through §IV-A sentence by sentence, each checked against the data, its verdict written
#    under the cell from the numbers it printed;
# 6. see why the left-arm joints stay at their limits under both weightings, in these runs and
#    over the goals moved by up to 4 cm.

# %%
# %matplotlib inline
import json
from dataclasses import replace
from importlib.resources import files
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
from vmwbc.frames import FREE_FLYER_NQ, LEFT_ARM_JOINTS
from vmwbc.runs.claims import AT_LIMIT_DEG, balanced, joints_at_limit, joints_move_away, reached
from vmwbc.runs.runner import hand_tasks
from vmwbc.studies.summaries import goal_grid_axes, zone_shares
from vmwbc.views.claim_maps import claim_map_figure
from vmwbc.views.joint_limits import limit_distances, limit_figure, limit_table, weight_rises
from vmwbc.views.verdicts import Reasons, Verdicts, degrees

np.set_printoptions(precision=3, suppress=True)
OUT = Path("results")  # beside this notebook (git-ignored), wherever it is run
OUT.mkdir(parents=True, exist_ok=True)
robot = load_robot()
verdicts = Verdicts()   # each sentence's verdict, said under its cell from the runs
reasons = Reasons()     # each explanation, shown only if the runs bear it out

# %% [markdown]
# ## 1. The scenario
#
# §III-A: "the left and right hand tasks last 6.4 s and 6.1 s respectively, and are executed with
# β = 1.0", through waypoints "at the beginning, middle and end of the movements". The paper does
# not publish the waypoints; `data/scenarios/constrained_configuration.toml` holds ours. The first
# waypoint is the hand's position when the run starts, so the file lists the middle waypoint and
# the goal.

# %%
scenario = load_scenario("constrained_configuration")
print(scenario.describe())

# %% [markdown]
# The file's comments are design notes (how these waypoints were chosen, and the designs tried
# before them); this lesson does not rely on them, and reads everything it says from the runs.
# What the lesson needs from the file is its data, printed above, and where the two goals lie
# across the body's midline (y = 0, positive to the robot's left):

# %%
for spec in scenario.hands:
    side = "left" if spec.goal[1] > 0 else "right"
    print(f"{spec.name}: goal {abs(spec.goal[1]) * 100:.0f} cm to the robot's {side} of the"
          f" midline, at height z = {spec.goal[2]:.2f} m")

# %% [markdown]
# **Predict, then run.** Both hands weigh $1/\beta$ all along under static weights, and each
# goal lies across the body from its hand. Before running the next cells, write your answer: under
# static weights, which hands will miss their goals (stay farther than the goal margin)?

# %%
prediction = None   # "left", "right", "both" or "neither"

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
margin = scenario.goal_margin
missed = {name.split("_")[0]: task["min_goal_distance_m"] - margin
          for name, task in static["tasks"].items() if not task["goal_reached"]}
closest = ", ".join(f"{name.split('_')[0]} {task['min_goal_distance_m'] * 100:.1f} cm"
                    for name, task in static["tasks"].items())
by = "".join(f" The {name} hand misses by {miss * 1000:.0f} mm, {miss / margin:.0%} of the margin."
             for name, miss in missed.items())
grade_prediction(
    prediction,
    {"left": "the left hand misses", "right": "the right hand misses",
     "both": "both hands miss", "neither": "both hands reach"},
    outcome=next(iter(missed)) if len(missed) == 1 else {0: "neither", 2: "both"}[len(missed)],
    why=(f"closest approaches under static weights: {closest}, against the {margin * 100:.1f} cm "
         f"margin.{by} Section 5 (A2) shows which hand the torso serves, and section 6 how the "
         "outcome changes when the goals are moved by 1 cm."))

# %% [markdown]
# ## 3. The figure of Fig. 3(c)
#
# `scenario_figure` draws both runs side by side (static left, variable right), one row per
# quantity of Fig. 3(c): the hand tasks' weights per direction x, y, z of the hand task (eq. 6,
# one diagonal entry of $W$ each), their errors $\varepsilon$ per direction, their distances to
# goal against the 3 cm margin, and the left arm's joints against their limits (dotted). Left hand solid, right hand dashed.

# %%
fig = scenario_figure(scenario.title, {w: r.samples for w, r in runs.items()},
                      scenario.goal_margin, robot=robot)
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
# ## 5. §IV-A, sentence by sentence
#
# ### Static weights

# %% [markdown]
# **A1**, §IV:
#
# > When the two hand tasks are combined with static weights, [...] the left hand task achieves its goal location, contrary to the right hand task.
#
# Which hand comes within the goal margin of its goal under static weights?

# %%
for name, task in static["tasks"].items():
    print(f"static, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm,"
          f" {'reached' if task['goal_reached'] else 'missed'}")
print(f"static run: {static['status']}")
holds = (static["tasks"]["left_hand"]["goal_reached"]
         and not static["tasks"]["right_hand"]["goal_reached"])
verdicts.say("A1", holds,
             instead=('which hand reaches and which misses (the results table only claims that at least '
                      'one misses, checked in the summary), and whether the run completed.'))

# %% [markdown]
# **Each hand alone.** To see what each hand task asks of the torso by itself, each is run alone
# (the same scenario without the other hand, static weights, in full), and the torso yaw is read
# from the samples; then where the torso's three joints go with both hands, in both runs.

# %%
k = FREE_FLYER_NQ + robot.joint_names.index("torso_yaw")


def largest_yaw(run):
    """The torso yaw farthest from its start during a run, as a change from the start, °."""
    yaw = np.degrees([sample.q[k] for sample in run.samples])
    return float(yaw[np.argmax(np.abs(yaw - yaw[0]))] - yaw[0])


alone = {spec.name: run_scenario(replace(scenario, hands=(spec,)), "static")
         for spec in scenario.hands}
yaw = {name: largest_yaw(run) for name, run in alone.items()}
yaw["both hands"] = largest_yaw(runs["static"])
for name, change in yaw.items():
    print(f"static, {name}: the torso yaw turns by up to {change:+.1f}°")
for name in ("torso_pitch", "torso_roll", "torso_yaw"):
    i = robot.joint_names.index(name)
    low, high = np.degrees([robot.position_lower[i], robot.position_upper[i]])
    for weights, run in runs.items():
        angle = np.degrees([sample.q[FREE_FLYER_NQ + i] for sample in run.samples])
        print(f"{weights}, both hands: {name} from {angle.min():+.1f}° to {angle.max():+.1f}°,"
              f" {angle[-1]:+.1f}° at the end (limits {low:+.0f}°, {high:+.0f}°)")

# %% [markdown]
# **A2**, §IV:
#
# > This occurs because individually, the hand tasks require the torso to rotate left and right; therefore, when they are combined this DoF is constrained between the two.
#
# Alone, the two hands turn the torso yaw in opposite directions; together, the yaw stays strictly between the two. *Where* between is not the paper's sentence but what decides the outcome: the cell prints the share of the way from the right hand's yaw alone to the left's, and which hand the torso serves.

# %%
opposite = np.sign(yaw["left_hand"]) == -np.sign(yaw["right_hand"]) != 0
low, high = sorted([yaw["left_hand"], yaw["right_hand"]])
between = low < yaw["both hands"] < high
# 0 at the right hand's yaw alone, 1 at the left hand's
share = (yaw["both hands"] - yaw["right_hand"]) / (yaw["left_hand"] - yaw["right_hand"])
print(f"opposite directions alone: {bool(opposite)}, strictly between the two together:"
      f" {bool(between)}; together the yaw goes {share:.0%} of the way from the right hand's"
      " yaw alone to the left hand's")
if not opposite:
    print("so: the hands alone do not turn the torso opposite ways")
if not between:
    print(f"so: together the yaw ends at {yaw['both hands']:.1f}°, outside [{low:.1f}°, "
          f"{high:.1f}°], beyond what either hand asks for alone")
holds = bool(opposite and between)
verdicts.say("A2", holds,
             instead=("the lines starting with 'so:' say which part of the sentence fails, and the "
                      'torso joints printed above say where the torso ends, against its limits.'))
served, other = ("left_hand", "right_hand") if share > 0.5 else ("right_hand", "left_hand")
reasons.say("torso", f"The torso is not shared: with both hands its yaw turns by "
            f"{yaw['both hands']:+.1f}°, {share:.0%} of the way from the right hand's yaw alone "
            f"({yaw['right_hand']:+.1f}°) to the left hand's ({yaw['left_hand']:+.1f}°). It serves "
            f"the {served.replace('_', ' ')}, which reaches under static weights, while the "
            f"{other.replace('_', ' ')} misses (A1).",
            holds=reached(static, served) and not reached(static, other))

# %% [markdown]
# **A3**, §IV:
#
# > The arm DoF attempt to compensate for this reduction in redundancy by moving to their limits, and forcing the robot into a constrained configuration. This is shown in the left arm DoF plots in Fig. 3(c).
#
# `vmwbc.runs.claims.joints_at_limit` lists the left-arm joints of Fig. 3(c) (`monitor.LEFT_ARM_JOINTS`) that end the static run within `AT_LIMIT_DEG` (a tolerance, printed by the cell) of `robot.position_lower` or `robot.position_upper`. The sentence says the arm goes to its limits *to compensate* for the torso being shared: the cell also lists the joints at their limits when the left hand runs alone (the run of A2), and the verdict holds only if some joint is at its limit with both hands and not with the left hand alone.

# %%
for name, joint in static["joints"].items():
    print(f"static, {name}: {degrees(joint['final_limit_distance_deg'])}° from its nearer limit"
          f" at the end")
pinned = joints_at_limit(static)
pinned_alone = joints_at_limit(alone["left_hand"].metrics)
print(f"within {AT_LIMIT_DEG:g}° of a limit at the end: {pinned} with both hands,"
      f" {pinned_alone} with the left hand alone")
holds = bool(set(pinned) - set(pinned_alone))
verdicts.say("A3", holds,
             instead=("no left-arm joint ends at its limit with both hands, or the same joints end "
                      "at their limits with the left hand alone: the limits are then the left "
                      "hand's own reach, not a compensation for the shared torso."))

# %% [markdown]
# **A4**, §IV:
#
# > Consequently, the right hand task is no longer feasible and incurs high task errors at both the middle and goal waypoints due to its combination with the left hand task.
#
# The right hand's error $\|\varepsilon\|$ at its middle waypoint's time, and its distance to goal at the end of the static run, are both judged high if above the goal margin.

# %%
run, spec = runs["static"], {s.name: s for s in scenario.hands}["right_hand"]
t_middle = spec.times[-2]
if t_middle <= run.times()[-1]:
    middle = float(np.linalg.norm(run.hand_series("right_hand", "error")[run.index_at(t_middle)]))
else:
    middle = float("nan")
goal = static["tasks"]["right_hand"]["final_goal_distance_m"]
print(f"static, right hand: error {middle * 100:.1f} cm at its middle waypoint"
      f" (t = {t_middle:g} s), {goal * 100:.1f} cm from its goal at the end"
      f" (t = {run.times()[-1]:.2f} s)")
holds = bool(middle > scenario.goal_margin and goal > scenario.goal_margin)
verdicts.say("A4", holds,
             instead='the right hand is close to its middle waypoint, or to its goal, or both.')

# %% [markdown]
# ### Variable weights

# %% [markdown]
# **A5**, §IV:
#
# > The waypoints along the trajectory are indicated by the peaks in the task weight curves in Fig. 3(c).
#
# Under variable weights each hand's weights return to $1/\beta$ at each of its waypoint times (zero variance there, eqs. 8 and 6) and are lower in between.

# %%
run = runs["variable"]
holds = True
for spec in scenario.hands:
    w = run.hand_series(spec.name, "weights")
    reached_times = [float(tw) for tw in spec.times if tw <= run.times()[-1]]
    peaks = [float(w[run.index_at(tw)].min()) for tw in reached_times]
    print(f"variable, {spec.name}: weights at the waypoint times {reached_times}:"
          f" {np.round(peaks, 3)}, lowest {w.min():.3f}")
    holds &= bool(np.allclose(peaks, 1.0 / spec.beta, atol=1e-3) and w.min() < 1.0 / spec.beta)
verdicts.say("A5", holds,
             instead='the weights do not peak at the waypoints.')
lowest = {spec.name: float(run.hand_series(spec.name, "weights").min()) for spec in scenario.hands}
largest = {task.name: task.trajectory.max_variance   # each path's largest variance, m²
           for task in hand_tasks(scenario, robot, robot.standing_configuration(load_posture()),
                                  "variable")}
beta = scenario.hands[0].beta   # both hands have the same β (printed in section 1)
expected = (1 - largest["right_hand"] / largest["left_hand"]) / beta   # eq. 6 at its lowest
reasons.say("normaliser", f"The right hand's weight falls less low ({lowest['right_hand']:.3f} "
            f"against {lowest['left_hand']:.3f}) because eq. 5 divides a trajectory's variance by "
            "its maximum and vmwbc, as the authors' code did, takes one maximum for both hands "
            "([one normaliser](../docs/conventions.md#one-normaliser)): the left hand's path "
            f"sets it, largest variance {largest['left_hand']:.2e} m² against the right's "
            f"{largest['right_hand']:.2e} m², so the right hand's scaled variance never exceeds "
            f"their ratio and its weight never falls below (1 − ratio)/β = {expected:.3f}.",
            holds=scenario.shared_normalizer and largest["left_hand"] > largest["right_hand"]
            and abs(lowest["right_hand"] - expected) < 0.01)   # the run samples at 200 Hz

# %% [markdown]
# **B1**, §IV:
#
# > In Fig. 3(b) the robot has successfully accomplished its tasks through the use of variable weights.
#
# Both hands come within the goal margin and the robot keeps its balance (`claims.reached`, `claims.balanced`).

# %%
for name, task in variable["tasks"].items():
    print(f"variable, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm,"
          f" {'reached' if task['goal_reached'] else 'missed'}")
print(f"variable run: {variable['status']}, balance kept: {balanced(variable)}")
holds = (reached(variable, "left_hand") and reached(variable, "right_hand")
         and balanced(variable))
verdicts.say("B1", holds,
             instead="at least one hand misses, or balance is lost (see the run's status).")

# %% [markdown]
# **B2**, §IV:
#
# > By looking at the left arm DoF plots in Fig. 3(c) we can see that the right hand task weight increases approximately 0.25s prior to the left hand weight.
#
# A **rise** here is an instant at which a hand's weight *increases* back through half of $1/\beta$ (`weight_rises`, on the direction x, y or z whose weight falls lowest), read from the variable run's samples. (Its peaks at $1/\beta$ come at the waypoint times by construction, A5, so the gap between peaks is only the file's timing, printed too.) Take the right hand's last rise before it reaches its goal (or before the run ends): a rise after the right hand has reached cannot be why it reached. The left hand's weight should rise next only after it, and *approximately 0.25 s* later: we count a lead within a factor of two of the paper's, from 0.125 s to 0.5 s. The cell also prints the lead of every pair of rises, and how far apart the middle waypoints are, which the lead is not.

# %%
run, t = runs["variable"], runs["variable"].times()
rises = {spec.name: weight_rises(run.samples, spec.name) for spec in scenario.hands}
for spec in scenario.hands:
    print(f"variable, {spec.name}: weight rises back through half of 1/β at"
          f" {np.round(rises[spec.name], 2)} s; middle waypoint (a peak at 1/β) at"
          f" {spec.times[-2]:g} s")
right = variable["tasks"]["right_hand"]
t_ref = right["reached_at_s"] if right["goal_reached"] else float(t[-1])
before = [r for r in rises["right_hand"] if r <= t_ref]
holds = bool(before)
if before:
    after = [r for r in rises["left_hand"] if r > before[-1]]
    lead = (after[0] if after else float(t[-1])) - before[-1]
    print(f"right hand: last rise before {t_ref:.2f} s at {before[-1]:.2f} s; the left hand's"
          f" weight rises next {lead:.2f} s later" + ("" if after else " or later (the run ends)")
          + " (the paper: ≈ 0.25 s)")
    holds = 0.125 <= lead <= 0.5
nexts = {r: min((a for a in rises["left_hand"] if a > r), default=None) for r in rises["right_hand"]}
pairs = [f"{r:.2f} s → {a:.2f} s ({a - r:.2f} s)" for r, a in nexts.items() if a is not None]
middles = {spec.name: float(spec.times[-2]) for spec in scenario.hands}
print(f"every right-hand rise and the left hand's next: {'; '.join(pairs)}; the middle waypoints"
      f" are {middles['left_hand'] - middles['right_hand']:.2f} s apart")
verdicts.say("B2", holds,
             instead=("the right hand's weight does not rise about 0.25 s before the left's: the "
                      'printed lead says by how much it does.'))

# %% [markdown]
# **B3**, §IV:
#
# > [...] forcing the robot to dedicate more DoF to its execution and causing the left arm elbow pitch, shoulder pitch and shoulder roll to deviate. These deviations pull the left arm DoF away from their limit values, freeing these articulations for the left hand movement when its weight increases.
#
# How far the left-arm joints of the variable run deviate from the static run's (over the time both runs last), and `claims.joints_move_away`: some joints end at their limits under static weights, none of those under variable weights.

# %%
n = min(len(runs["static"].samples), len(runs["variable"].samples))
deviation = {}   # the largest difference between the runs, per left-arm joint, °
for name in LEFT_ARM_JOINTS:
    k = FREE_FLYER_NQ + robot.joint_names.index(name)
    q_s = np.array([sample.q[k] for sample in runs["static"].samples[:n]])
    q_v = np.array([sample.q[k] for sample in runs["variable"].samples[:n]])
    deviation[name] = float(np.degrees(np.abs(q_v - q_s).max()))
    print(f"{name}: deviates up to {deviation[name]:.1f}°;"
          f" {degrees(static['joints'][name]['final_limit_distance_deg'])}° (static),"
          f" {degrees(variable['joints'][name]['final_limit_distance_deg'])}° (variable)"
          f" from its limit at the end")
print(f"at a limit at the end: static {joints_at_limit(static)},"
      f" variable {joints_at_limit(variable)}")
holds = joints_move_away(static, variable)
verdicts.say("B3", holds,
             instead=('the joints pinned under static weights are pinned under variable weights too, or '
                      'none were pinned.'))

# %% [markdown]
# ## 6. Why the left-arm joints stay at their limits
#
# B3 reads the joints at the end of the runs, as the results table does. The paper's sentence is
# about the run itself: the deviations free the left arm "for the left hand movement when its
# weight increases". `vmwbc.views.joint_limits` reads that too: for each left-arm joint and each of
# its limits, the share of each run spent within `AT_LIMIT_DEG` of it (and when), and its distance
# to that limit at the instants the left hand's weight rises back through half of $1/\beta$
# (`weight_rises`, from the variable run).

# %%
distances = {weights: limit_distances(run.samples, robot) for weights, run in runs.items()}
left_rises = rises["left_hand"]   # as in B2
print(f"variable: the left hand's weight rises back at {np.round(left_rises, 2)} s,"
      f" the right hand's at {np.round(rises['right_hand'], 2)} s")
display(Markdown(limit_table(distances, left_rises)))
fig = limit_figure(distances, left_rises)
plt.show()

# %% [markdown]
# The cell below reads the same runs at those instants: which joints are at a limit in the static
# run, whether any of them is away from it in the variable run, and what the torso's yaw does
# meanwhile. Its conclusion is written from these numbers.

# %%
yaw_index = FREE_FLYER_NQ + robot.joint_names.index("torso_yaw")
freed, rows, shifts = [], [], []
for t_rise in left_rises:
    at = {weights: run.at([t_rise]) for weights, run in distances.items()}
    pinned = [(k, limit) for limit in ("lower", "upper") for k in range(len(LEFT_ARM_JOINTS))
              if at["static"][limit][0, k] <= AT_LIMIT_DEG]
    freed += [(t_rise, LEFT_ARM_JOINTS[k]) for k, limit in pinned
              if at["variable"][limit][0, k] > AT_LIMIT_DEG]
    yaw_at = {weights: np.degrees(run.samples[run.index_at(t_rise)].q[yaw_index])
              for weights, run in runs.items()}
    # how much further the variable run's torso is turned the right hand's way (A2's sign)
    shifts.append(np.sign(yaw["right_hand"]) * (yaw_at["variable"] - yaw_at["static"]))
    rows.append(f"at {t_rise:.2f} s: at a limit under static weights "
                f"{[f'{LEFT_ARM_JOINTS[k]} ({limit})' for k, limit in pinned]}; torso yaw "
                f"{yaw_at['static']:+.1f}° static, {yaw_at['variable']:+.1f}° variable")
print("\n".join(rows))
display(Markdown(
    "**During the run, too, no joint at its limit under static weights is away from it under "
    "variable weights** at the instants the left hand's weight rises back." if not freed else
    f"**During the run, some joints at their limits under static weights are away from them "
    f"under variable weights**: {freed}."))
if not freed:
    held = joints_at_limit(static)   # as in B3
    moved = max((name for name in LEFT_ARM_JOINTS if name not in held), key=deviation.get)
    reasons.say("arm", f"The variable weights do move the left arm, but not the joints held at "
                f"their limits: {', '.join(held)} differ between the runs by at most "
                f"{max(deviation[name] for name in held):.1f}° (B3), while {moved} deviates by up "
                f"to {deviation[moved]:.1f}°. What they change most is the *torso*: at the left "
                f"hand's rises the variable run's torso yaw is turned up to {max(shifts):.1f}° "
                "further the right hand's way than the static run's, with the same joints at "
                "their limits.",
                holds=bool(held) and max(deviation[name] for name in held) < AT_LIMIT_DEG
                < deviation[moved] < max(shifts))

# %% [markdown]
# **Over goals moved by up to 4 cm.** One design could be unlucky, and the static miss above is
# narrow. The [claim maps](../docs/studies.md#claim-maps)
# (`data/claim_maps/map_constrained_configuration_*.json`, made by `vmwbc study`) run this scenario
# with both goals moved on a 9 × 9 grid, 1 cm apart, in x–y and in x–z: in how many cells each
# claim of §IV-A holds, near the design (±2 cm) and over the whole map (±4 cm); where the design
# itself sits (the centre cell, goals not moved) among the 8 cells 1 cm around it; and the map of
# the joint claim.

# %%
for plane in ("xy", "xz"):
    name = f"map_constrained_configuration_{plane}"
    claim_map = json.loads(files("vmwbc.data").joinpath(f"claim_maps/{name}.json").read_text())
    print(claim_map["title"])
    for claim, by_zone in zone_shares(claim_map["variants"]).items():
        print("   " + "   ".join(f"±{100 * zone:g} cm: {held:2d}/{total}"
                                 for zone, (held, total) in by_zone.items()) + f"   {claim}")
    around = {}   # the static claim and the right hand's closest approach, by goal offset
    for cell in claim_map["variants"]:
        offset = np.asarray(cell["variant"]["goal_offset"])
        if np.abs(offset).max() <= 0.01 + 1e-9:
            (run,) = [run for run in cell["runs"] if run["weights"] == "static"]
            around[tuple(offset)] = (cell["claims"][0]["holds"],
                                     run["tasks"]["right_hand"]["min_goal_distance_m"])
    assert claim_map["variants"][0]["claims"][0]["claim"].startswith("static")
    centre = around.pop((0.0, 0.0, 0.0))
    closest_around = [distance for _, distance in around.values()]
    print(f"   the design: static right hand closest {centre[1] * 100:.1f} cm"
          f" (margin {margin * 100:.1f} cm); in the {len(around)} cells 1 cm around it, closest"
          f" {min(closest_around) * 100:.1f} to {max(closest_around) * 100:.1f} cm, the static"
          f" claim holds in {sum(holds for holds, _ in around.values())}/{len(around)}")
    if plane == "xy":
        results = claim_map["variants"]
        display(claim_map_figure(claim_map["title"], results, goal_grid_axes(results)))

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
