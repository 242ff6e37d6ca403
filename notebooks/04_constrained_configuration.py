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
# §III-A combines "three principle tasks": a standing task that keeps the waist at a constant
# height (static weight 1), and two hand tasks, each following a trajectory through a middle
# waypoint to a goal (6.4 s and 6.1 s). The two goals each need the torso turned its own way, and it
# can turn only one way at a time: a **constrained configuration**. It is the paper's first
# scenario; the paper does not publish its waypoints, so the scenario's file holds waypoints of
# our own, designed for this conflict ([Conventions](../docs/conventions.md#designs), design (a)).
#
# On this simulator vmwbc adds three tasks that §III-A does not list, the package's choice
# ([Conventions](../docs/conventions.md#balance)): a balancing task that holds the CoP (centre of
# pressure: the point of the soles through which the ground pushes back) near its starting point,
# a task that keeps the chest and the waist upright, and a **posture task**, a weak pull of every
# joint towards the standing posture. The scenario also sets hard limits that keep each sole's CoP
# under that sole (`cop_limits`, lesson 03a), printed in section 1. Eq. 4's "regularization task,
# $T_0$" with "$w_0 \ll w_i$" is none of these: tiny weights on the accelerations, the contact
# wrenches and the torques (lesson 03b). Section 1 prints the weights of the tasks beside the
# hands, and the hands' β (their static weight is $1/\beta$).
#
# A run keeps its **balance** when the robot does not fall (no foot tilts, nor the waist drops, beyond
# the thresholds printed in section 2) and the CoP the QP commands never leaves the
# polygon of support (the soles' hull, lesson 03a); the claims below and the claim maps use this.
#
# A **DoF** (degree of freedom) is one joint's angle, or one direction x, y or z of a hand task.
# A hand **reaches** its goal when it comes within the **goal margin** of it (3.0 cm, §III) at some
# time during the run ([Conventions](../docs/conventions.md#reached)).
#
# The hand tasks' weights are eq. 6, one per direction: $(1 - \bar V_\Upsilon)/\beta$, where
# $\Upsilon$ is the hand's trajectory, $\bar V_\Upsilon$ its variance scaled into [0, 1] by eq. 5,
# and β the paper's "maximum weight factor". *Static* weights force the variance to zero,
# $W = I/\beta$. In eq. 6 β *divides* the weight. A later sentence of the same paragraph reads
# "assuming all tasks have a baseline weight of 1, $\beta < 1$ means the variable weight task is
# less important than the other tasks", which the formula contradicts; vmwbc implements the formula
# ([Conventions](../docs/conventions.md#beta-divides)). Here both hands have β = 1 (section 1), so
# the two readings agree.
#
# You will first predict the static run's outcome, then check §IV-A sentence by sentence on the
# simulated iCub. **Rerun** is a viewer of recorded runs (a 3D scene and time series); each run
# here is saved as a Rerun file.
#
# In this notebook you will:
#
# 1. load the scenario and its waypoints;
# 2. run it in full with static and with variable weights, each recorded for Rerun;
# 3. draw the figure of Fig. 3(c): weights, errors, distances to goal, left-arm joints;
# 4. watch both runs in the embedded Rerun viewer;
# 5. go through §IV-A sentence by sentence, each checked against the data, its verdict written
#    under the cell from the numbers it printed;
# 6. follow the left-arm joints at their limits during the runs, and over goals moved by up to
#    4 cm.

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
from vmwbc.frames import FREE_FLYER_NQ, LEFT_ARM_JOINTS
from vmwbc.runs.claims import AT_LIMIT_DEG, balanced, joints_at_limit, joints_move_away, reached
from vmwbc.runs.monitor import MAX_FOOT_TILT_DEG, MAX_WAIST_DROP_M
from vmwbc.sim.world import TIME_STEP
from vmwbc.studies.summaries import goal_grid_axes, zone_shares
from vmwbc.views.claim_maps import claim_map_figure
from vmwbc.views.joint_limits import limit_distances, limit_figure, limit_table, weight_rises
from vmwbc.views.verdicts import Reasons, Verdicts, degrees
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
# §III-A: "the left and right hand tasks last 6.4 s and 6.1 s respectively, and are executed with
# β = 1.0", through waypoints "at the beginning, middle and end of the movements". The paper does
# not publish the waypoints; `data/scenarios/constrained_configuration.toml` holds ours: the middle
# waypoint and the goal of each hand. The first waypoint is added by `hand_tasks`: the hand's
# position in the standing posture, where the run starts. The cell prints all three.

# %%
scenario = load_scenario("constrained_configuration")
print(scenario.describe())
margin = scenario.goal_margin
print(f"goal margin {margin * 100:.1f} cm; static weights: waist height"
      f" {scenario.balance.waist_height_weight:g}, CoP balancing {scenario.balance.cop_weight:g},"
      f" chest and waist upright {scenario.balance.torso_weight:g},"
      f" posture {PostureTask.weight:g}; hard sole CoP limits: {scenario.balance.cop_limits}")
standing = robot.standing_configuration(load_posture())
tasks = {task.name: task for task in hand_tasks(scenario, robot, standing, "variable")}
for name, task in tasks.items():
    print(f"{name}: waypoints (x, y, z, m) {np.round(task.trajectory.waypoints, 3).tolist()},"
          f" the first the hand's position in the standing posture "
          f"{np.round(robot.frame_position(standing, name), 3).tolist()}")

# %% [markdown]
# The file's comments are design notes (how these waypoints were chosen, and the designs tried
# before them; they also tell the outcome, so read them after section 5); this lesson does not rely on them, and reads everything it says from the runs.
# What the lesson needs from the file is its data, printed above, and where the two goals lie
# across the body's midline (y = 0, positive to the robot's left):

# %%
for spec in scenario.hands:
    side = "left" if spec.goal[1] > 0 else "right"
    print(f"{spec.name}: goal {abs(spec.goal[1]) * 100:.0f} cm to the robot's {side} of the"
          f" midline, at height z = {spec.goal[2]:.2f} m")

# %% [markdown]
# **Predict, then run.** Under static weights both hands weigh $1/\beta$ all along, and each goal
# lies across the body from its hand, so neither hand has the torso to itself. What differs is
# printed above: how far across the midline each goal lies, its height, and when each trajectory
# ends (the right hand's 0.3 s earlier). Which of these do you expect to matter, and for which
# hand? Before running the next cells, write your answer: under static weights, which hands will
# miss their goals (stay farther than the goal margin)?

# %%
prediction = None   # "left", "right", "both" or "neither"

# %% [markdown]
# ## 2. The static and the variable run
#
# `run_scenario(scenario, weights)` runs the scenario in full on the simulated iCub (PyBullet).
# At each control step the whole-body QP (quadratic program) of eq. 4 finds the joint
# accelerations, torques and contact forces that minimise the sum of every task's error, each
# weighted by its $W$ (lesson [03b](03b_tasks_weights_and_the_qp.ipynb)), subject to constraints:
# the equations of motion, and inequalities that "can account for considerations such as
# contacts, joint limits, and actuator limits" (§II-A). Section 6 follows joints held at such a
# limit. The two runs
# differ only in the hand tasks' weights: **static** is eq. 6 with the variance forced to zero,
# $W = I/\beta$; **variable** is eq. 6 with the trajectory's variance. That variance is computed
# from the waypoints by a Gaussian process (eqs. 7–13, lesson [01](01_gaussian_process_variance.ipynb)) and scaled by eq. 5,
# $\bar V_\Upsilon = V_\Upsilon / \max(V_\Upsilon)$ (lesson [02](02_variance_to_weights.ipynb)).
# vmwbc takes one maximum for both hands, the package's choice
# ([one normaliser](../docs/conventions.md#one-normaliser)); lesson 05 runs each hand with its own
# maximum and shows what that changes there.
#
# A run stops early if the robot falls. The simulator's rates, the fall thresholds, and
# `AT_LIMIT_DEG`, the distance within which a joint counts as at its limit (sections 5 and 6):

# %%
print(f"physics {1 / TIME_STEP:.0f} Hz, QP {scenario.control_rate:.0f} Hz; a fall: a foot"
      f" tilted more than {MAX_FOOT_TILT_DEG:g}° or the waist dropped more than"
      f" {MAX_WAIST_DROP_M * 100:g} cm; a joint is at its limit within {AT_LIMIT_DEG:g}°")

# %% [markdown]

# `recorded_runs(scenario, OUT)` makes both runs, each recorded by a `Recorder` into a Rerun file
# (`results/NAME_WEIGHTS.rrd` beside the notebook, git-ignored): for each weighting it calls
# `run_scenario(scenario, weights, observers=[Recorder(file_recording(path))])`: a `Recorder` is an
# observer that writes every control step into the file, as notebook 00 does step by step. The
# whole scenario is simulated, step by step, so both runs take a while. The cell prints only
# whether each run completed; what the hands did comes after your prediction.

# %%
runs = recorded_runs(scenario, OUT)
for run in runs.values():
    print(run.describe().splitlines()[0])
static, variable = runs["static"].metrics, runs["variable"].metrics

# %%
missed = {name.split("_")[0]: task["min_goal_distance_m"] - margin
          for name, task in static["tasks"].items() if not task["goal_reached"]}
closest = ", ".join(f"{name.split('_')[0]} {task['min_goal_distance_m'] * 100:.2f} cm"
                    for name, task in static["tasks"].items())
by = "".join(f" The {name} hand misses by {miss * 1000:.1f} mm, {miss / margin:.0%} of the margin:"
             " a small miss." for name, miss in missed.items())
grade_prediction(
    prediction,
    {"left": "the left hand misses", "right": "the right hand misses",
     "both": "both hands miss", "neither": "both hands reach"},
    outcome=next(iter(missed)) if len(missed) == 1 else {0: "neither", 2: "both"}[len(missed)],
    why=(f"closest approaches under static weights: {closest}, against the {margin * 100:.1f} cm "
         f"margin.{by} Section 5 (A2) compares the torso's turn with each hand's alone, and section 6 how "
         "often the static run still misses a goal when the goals are moved by 1 cm or more."))

# %%
for run in runs.values():
    print(run.describe())

# %% [markdown]
# ## 3. The figure of Fig. 3(c)
#
# `scenario_figure` draws both runs side by side (static left, variable right), one row per
# quantity of Fig. 3(c): the hand tasks' weights per direction x, y, z of the hand task (eq. 6,
# one diagonal entry of $W$ each), their errors $\varepsilon$ per direction, their distances to
# goal against the goal margin, and the left arm's joints against their limits (dotted). Left
# hand solid, right hand dashed. A hand's **error** $\varepsilon$ is its reference (the point of
# its trajectory for that instant) minus its position: it is not the distance to the goal, which
# the row below shows.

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
# notebook is saved, where a live viewer does not. The picture shows the goals, the paths and the
# weights; the variance tubes are drawn only in the live viewer.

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
    miss = task["min_goal_distance_m"] - margin
    print(f"static, {name}: closest {task['min_goal_distance_m'] * 100:.2f} cm, "
          + (f"reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else
             f"missed by {miss * 1000:.1f} mm ({miss / margin:.0%} of the margin)"))
print(f"static run: {static['status']}")
holds = (static["tasks"]["left_hand"]["goal_reached"]
         and not static["tasks"]["right_hand"]["goal_reached"])
verdicts.say("A1", holds,
             instead="which hand reaches and which misses, and whether the run completed.")

# %% [markdown]
# **Each hand alone.** To see what each hand task asks of the torso by itself, each is run alone
# (the same scenario without the other hand, static weights, in full), and the torso yaw is read
# from the samples; then where the torso's three joints go with both hands, in both runs.

# %%
yaw_index = FREE_FLYER_NQ + robot.joint_names.index("torso_yaw")


def largest_yaw(run):
    """The torso yaw farthest from its start during a run, as a change from the start, °."""
    yaw = np.degrees([sample.q[yaw_index] for sample in run.samples])
    return float(yaw[np.argmax(np.abs(yaw - yaw[0]))] - yaw[0])


alone = {spec.name: run_scenario(replace(scenario, hands=(spec,)), "static")
         for spec in scenario.hands}
# rounded to the 0.1° printed, so that every difference below is the one a reader computes
yaw = {name: round(largest_yaw(run), 1) for name, run in alone.items()}
yaw["both hands"] = round(largest_yaw(runs["static"]), 1)
for name, change in yaw.items():
    print(f"static, {name}: the torso yaw turns by up to {change:+.1f}°")
print("(the sign is the joint's: the left hand alone turns the yaw"
      f" {'positive' if yaw['left_hand'] > 0 else 'negative'}, which below is 'the left hand's way')")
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
# Alone, the two hands turn the torso yaw in opposite directions; together, the yaw stays strictly between the two.
#
# *Where* between is not in the paper's sentence. The cell also prints it: the share of the way from the right hand's yaw alone to the left's, and how far the yaw with both hands stops short of the nearer of the two.

# %%
opposite = np.sign(yaw["left_hand"]) == -np.sign(yaw["right_hand"]) != 0
low, high = sorted([yaw["left_hand"], yaw["right_hand"]])
between = low < yaw["both hands"] < high
# 0 at the right hand's yaw alone, 1 at the left hand's
share = (yaw["both hands"] - yaw["right_hand"]) / (yaw["left_hand"] - yaw["right_hand"])
print(f"opposite directions alone: {bool(opposite)}, strictly between the two together:"
      f" {bool(between)}; together the yaw goes {share:.0%} of the way from the right hand's"
      " yaw alone to the left hand's,"
      f" {min(abs(yaw['both hands'] - low), abs(high - yaw['both hands'])):.1f}° short of the"
      " nearer one")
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
reasons.say("torso", f"\"Between the two\" holds, but barely: with both hands the yaw turns by "
            f"{yaw['both hands']:+.1f}°, {share:.0%} of the way from the right hand's "
            f"yaw alone ({yaw['right_hand']:+.1f}°) to the left hand's "
            f"({yaw['left_hand']:+.1f}°). The torso turns nearly as far as the "
            f"{served.replace('_', ' ')} alone would turn it, and that is the hand that reaches "
            f"under static weights, while the {other.replace('_', ' ')} misses (A1). That the yaw "
            "decides which hand reaches is not shown here, only that the two go together. A3 "
            "reads the torso earlier, during the run.",
            holds=reached(static, served) and not reached(static, other))

# %% [markdown]
# **A3**, §IV:
#
# > The arm DoF attempt to compensate for this reduction in redundancy by moving to their limits, and forcing the robot into a constrained configuration. This is shown in the left arm DoF plots in Fig. 3(c).
#
# `vmwbc.runs.claims.joints_at_limit` lists the left-arm joints of Fig. 3(c) (`vmwbc.frames.LEFT_ARM_JOINTS`) that end the static run within `AT_LIMIT_DEG` (printed in section 2) of `robot.position_lower` or `robot.position_upper`.
#
# The sentence says the arm goes to its limits *to compensate* for the torso being shared. So the cell also reads the run with the left hand alone (the run of A2): how close each of those joints comes to its limit at any time of that run. The verdict holds only if some joint ends at its limit with both hands and never comes within `AT_LIMIT_DEG` of it with the left hand alone.
#
# The torso is then read at the instant each such joint first comes to its limit with both hands: its yaw there, with both hands and with the left hand alone.

# %%
for name, joint in static["joints"].items():
    print(f"static, {name}: {degrees(joint['final_limit_distance_deg'])}° from its nearer limit"
          f" at the end")
pinned = joints_at_limit(static)
print(f"within {AT_LIMIT_DEG:g}° of a limit at the end of the run: {pinned} with both hands,"
      f" {joints_at_limit(alone['left_hand'].metrics)} with the left hand alone"
      " (below: the closest at any time)")
alone_limits = limit_distances(alone["left_hand"].samples, robot, pinned)
closest_alone = dict(zip(pinned, alone_limits.nearer().min(axis=0), strict=True))
for name, closest_deg in closest_alone.items():
    print(f"{name}, left hand alone: at any time of the run no closer than"
          f" {degrees(closest_deg, 1)}° to a limit")
compensating = [name for name in pinned if closest_alone[name] > AT_LIMIT_DEG]
both_limits = limit_distances(runs["static"].samples, robot, compensating)
lag = {}   # per joint: how much less the torso yaw is turned the left hand's way with both hands
for j, name in enumerate(compensating):
    t_limit = float(both_limits.t[np.argmax(both_limits.nearer()[:, j] <= AT_LIMIT_DEG)])
    yaw_then = {who: round(float(np.degrees(run.samples[run.index_at(t_limit)].q[yaw_index])), 1)
                for who, run in (("both hands", runs["static"]), ("left hand alone",
                                                                   alone["left_hand"]))}
    lag[name] = np.sign(yaw["left_hand"]) * (yaw_then["left hand alone"] - yaw_then["both hands"])
    print(f"{name} first within {AT_LIMIT_DEG:g}° of its limit at {t_limit:.2f} s (both hands);"
          f" torso yaw then {yaw_then['both hands']:+.1f}° with both hands,"
          f" {yaw_then['left hand alone']:+.1f}° with the left hand alone")
holds = bool(compensating)
verdicts.say("A3", holds,
             instead=("no left-arm joint ends at its limit with both hands, or each that does "
                      "comes to its limit with the left hand alone too: the limits are then the "
                      "left hand's own reach, not a compensation for the shared torso."))
if compensating:
    way = "positive" if yaw["left_hand"] > 0 else "negative"
    comes = "comes to its limit" if len(compensating) == 1 else "come to their limits"
    reasons.say("compensate", f"When {' and '.join(compensating)} {comes} with both "
                f"hands, the torso yaw is less {way} (less turned the left hand's way) than with "
                "the left hand alone, by "
                f"{' and '.join(f'{lag[name]:.1f}°' for name in compensating)}. The two runs "
                "differ only by the right hand's task, so it is that task that holds the torso "
                "back.",
                holds=min(lag.values()) > 0)

# %% [markdown]
# **A4**, §IV:
#
# > Consequently, the right hand task is no longer feasible and incurs high task errors at both the middle and goal waypoints due to its combination with the left hand task.
#
# The paper reads this off "the task error plot": the right hand's error $\|\varepsilon\|$ in the static run, at its middle waypoint's time and at its goal's (the end of its trajectory, from when the reference is the goal). The paper gives no number for "high"; the lesson's reading is *outside the goal margin*, the distance at which a hand would count as reached. A hand just outside it is not far off, so the cell prints the errors beside the margin.

# %%
run, spec = runs["static"], {s.name: s for s in scenario.hands}["right_hand"]
error_at = {}   # ‖ε‖ at the middle waypoint's and the goal's time, m
for where, t_waypoint in (("at its middle waypoint", spec.times[-2]), ("at its goal", spec.times[-1])):
    error_at[where] = (float(np.linalg.norm(run.hand_series("right_hand", "error")
                                            [run.index_at(t_waypoint)]))
                       if t_waypoint <= run.times()[-1] else float("nan"))
    print(f"static, right hand: error {error_at[where] * 100:.1f} cm {where} (t = {t_waypoint:g} s)")
print(f"the goal margin {margin * 100:.1f} cm")
high = {where: error > margin for where, error in error_at.items()}
holds = all(high.values())
verdicts.say("A4", holds,
             instead=("the right hand's error is within the goal margin "
                      + " and ".join(where for where, is_high in high.items() if not is_high)
                      + "."))

# %% [markdown]
# ### Variable weights

# %% [markdown]
# **A5**, §IV:
#
# > The waypoints along the trajectory are indicated by the peaks in the task weight curves in Fig. 3(c).
#
# Under variable weights each hand's weights return to $1/\beta$ at each of its waypoint times (zero variance there, eqs. 8 and 6) and dip in between, some directions much more than others (the figure above; the lowest direction is what the cells below use).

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

# %% [markdown]
# **Why the lowest weights are what they are.** Eq. 6 alone would let a weight fall to 0, where the
# QP no longer executes the task. The paper bounds the scaled variance: "the maximum
# $\bar{V}_\Upsilon$ can be bounded at a value just less than 1.0 (e.g., 0.99 is used in this
# study)". A weight then never falls below $(1 - 0.99)/\beta$. The cell prints that bound, and
# each path's largest variance.
#
# The right hand's weight stays far above that bound, for a reason of the package's own. Eq. 5 as
# written divides *a* trajectory's variance by *its own* maximum, $V_\Upsilon/\max(V_\Upsilon)$;
# vmwbc divides both hands' variances by one maximum, the larger of the two (the package's
# choice, not the paper's: [one normaliser](../docs/conventions.md#one-normaliser)).

# %%
clamp = scenario.max_scaled_variance
print(f"the bound on the scaled variance: {clamp:g}; the lowest weight it allows"
      f" (1 − {clamp:g})/β = {(1 - clamp) / scenario.hands[0].beta:.3f}")
lowest = {spec.name: float(run.hand_series(spec.name, "weights").min()) for spec in scenario.hands}
# each path's largest variance, m², from the trajectories of section 1
largest = {name: task.trajectory.max_variance for name, task in tasks.items()}
beta = scenario.hands[0].beta   # both hands have the same β (printed in section 1)
ratio = round(largest["right_hand"] / largest["left_hand"], 3)   # as printed
expected = (1 - ratio) / beta   # eq. 6 at its lowest
for name, value in largest.items():
    print(f"{name}: largest variance {value:.3e} m², lowest weight {lowest[name]:.3f}")
print(f"ratio of the two maxima {ratio:.3f}; (1 − ratio)/β = {expected:.3f}")
reasons.say("clamp", f"The left hand's weight falls to {lowest['left_hand']:.3f}, the bound: its "
            "path holds the larger of the two maxima, so its scaled variance reaches 1 and is "
            f"clamped at {clamp:g}.",
            holds=largest["left_hand"] > largest["right_hand"]
            and abs(lowest["left_hand"] - (1 - clamp) / beta) < 1e-3)
reasons.say("normaliser", f"The right hand's weight falls less low ({lowest['right_hand']:.3f}) "
            "because of the shared maximum. The left hand's path sets it "
            f"({largest['left_hand']:.3e} m² against the right's {largest['right_hand']:.3e} m²). "
            f"So the right hand's scaled variance never exceeds the ratio of the two, {ratio:.3f}, "
            f"and its weight never falls below (1 − ratio)/β = {expected:.3f}.",
            holds=scenario.shared_normalizer and largest["left_hand"] > largest["right_hand"]
            and abs(lowest["right_hand"] - expected) < 0.01)   # the run samples at 200 Hz

# %% [markdown]
# **B1**, §IV:
#
# > In Fig. 3(b) the robot has successfully accomplished its tasks through the use of variable weights.
#
# Fig. 3(b) is the paper's picture of the robot in the variable run; Fig. 3(a) is the static run's.
#
# The **results table** is the README's table of §IV's claims, one line per claim, that `vmwbc reproduce` checks. B1 is read as that table reads it: each hand reaches (comes within the goal margin at some time during the run) and the robot keeps its balance (`claims.reached`, `claims.balanced`).
#
# A reach can be brief, so the cell also prints when each hand is within the margin and where it ends. A stricter reading, "B1, both at once", asks for both hands within the margin at the same instant; it gets its own verdict, so that the summary keeps it.

# %%
run, t = runs["variable"], runs["variable"].times()
inside = {}   # per hand: at which samples it is within the goal margin
for name, task in variable["tasks"].items():
    inside[name] = run.hand_series(name, "distance_to_goal") <= margin
    when = (f"within the margin from {t[inside[name]][0]:.2f} s to {t[inside[name]][-1]:.2f} s"
            if inside[name].any() else "never within the margin")
    print(f"variable, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm, {when},"
          f" {task['final_goal_distance_m'] * 100:.1f} cm at the end")
together = bool((inside["left_hand"] & inside["right_hand"]).any())
print(f"both hands within the margin at the same instant: {together}")
print(f"variable run: {variable['status']}, balance kept: {balanced(variable)}")
holds = (reached(variable, "left_hand") and reached(variable, "right_hand")
         and balanced(variable))
verdicts.say("B1", holds,
             instead="at least one hand misses, or balance is lost (see the run's status).")
ends_out = [name.replace("_", " ") for name, task in variable["tasks"].items()
            if task["final_goal_distance_m"] > margin]
verdicts.say("B1, both at once", together,
             instead="the two hands are never within the margin at the same instant."
             + (f" At the end, the {' and the '.join(ends_out)} is outside the margin again."
                if ends_out else ""))

# %% [markdown]
# **B2**, §IV:
#
# > By looking at the left arm DoF plots in Fig. 3(c) we can see that the right hand task weight increases approximately 0.25s prior to the left hand weight.
#
# A **rise** here is an instant at which a hand's weight *increases* back through half of $1/\beta$ (`weight_rises`, on the direction x, y or z whose weight falls lowest). B2 is a claim about timing only. The pair judged is the rises on the way to the middle waypoints: the right hand's last rise before its middle waypoint, and the left hand's next. The lead counts if it is within a factor of two of the paper's, 0.125 s to 0.5 s: the paper reads it off a plot and gives it as "approximately 0.25s".
#
# The cell also prints the gap between the middle waypoints (the weights peak there by construction, A5), every pair of a right-hand rise and the left hand's next (the first is the one judged), and how long after the judged rise the right hand reaches. Whether that rise helps the reach is not shown here.

# %%
run, t = runs["variable"], runs["variable"].times()
rises = {spec.name: weight_rises(run.samples, spec.name) for spec in scenario.hands}
for spec in scenario.hands:
    print(f"variable, {spec.name}: weight rises back through half of 1/β at"
          f" {np.round(rises[spec.name], 2)} s; middle waypoint (a peak at 1/β) at"
          f" {spec.times[-2]:g} s")
middles = {spec.name: float(spec.times[-2]) for spec in scenario.hands}
before = [r for r in rises["right_hand"] if r <= middles["right_hand"]]
holds = bool(before)
if before:
    after = [r for r in rises["left_hand"] if r > before[-1]]
    lead = (after[0] if after else float(t[-1])) - before[-1]
    print(f"right hand: last rise before its middle waypoint at {before[-1]:.2f} s; the left"
          f" hand's weight rises next {lead:.2f} s later"
          + ("" if after else " or later (the run ends)") + " (the paper: ≈ 0.25 s)")
    holds = 0.125 <= lead <= 0.5
    right = variable["tasks"]["right_hand"]
    if right["goal_reached"]:
        print(f"the right hand reaches at {right['reached_at_s']:.2f} s,"
              f" {right['reached_at_s'] - before[-1]:.2f} s after that rise")
nexts = {r: min((a for a in rises["left_hand"] if a > r), default=None) for r in rises["right_hand"]}
pairs = [f"{r:.2f} s → {a:.2f} s ({a - r:.2f} s)" for r, a in nexts.items() if a is not None]
print(f"every right-hand rise and the left hand's next: {'; '.join(pairs)}; the middle waypoints"
      f" are {middles['left_hand'] - middles['right_hand']:.2f} s apart")
verdicts.say("B2", holds,
             instead=("the right hand's weight does not rise about 0.25 s before the left's: the "
                      'printed lead says by how much it does.'))
if before and after:
    early = {name: middles[name] - rise for name, rise in (("right_hand", before[-1]),
                                                           ("left_hand", after[0]))}
    reasons.say("lead", f"The lead is longer than the {middles['left_hand'] - middles['right_hand']:.2f} s "
                f"between the middle waypoints by {early['right_hand'] - early['left_hand']:.2f} s: "
                f"the right hand's weight rises through half of 1/β {early['right_hand']:.2f} s "
                f"before its middle waypoint, the left's {early['left_hand']:.2f} s before its own. "
                f"The right hand's dip is shallower (lowest {lowest['right_hand']:.3f} against "
                f"{lowest['left_hand']:.3f}, A5) and climbs back through half of 1/β sooner; that "
                "the shallower dip is why is not separated here.",
                holds=early["right_hand"] > early["left_hand"]
                and lowest["right_hand"] > lowest["left_hand"])

# %% [markdown]
# **After the right hand reaches.** The figure shows two things §IV-A does not mention: the left
# hand falls far behind its reference while the right hand is at its goal, and the right hand
# drifts back out of the goal margin. The cell reads both from the variable run.

# %%
error = np.linalg.norm(run.hand_series("left_hand", "error"), axis=1)
peak = int(np.argmax(error))
w_peak = {spec.name: run.hand_series(spec.name, "weights")[peak] for spec in scenario.hands}
right_in = t[inside["right_hand"]]
print(f"variable, left hand: largest error {error[peak] * 100:.1f} cm at {t[peak]:.2f} s; weights"
      f" (x, y, z) then: left {np.round(w_peak['left_hand'], 3)},"
      f" right {np.round(w_peak['right_hand'], 3)}")
print(f"variable, right hand: within the margin from {right_in[0]:.2f} s to {right_in[-1]:.2f} s;"
      f" the left hand's weight rises back at {np.round(rises['left_hand'], 2)} s")
ends = [float(spec.times[-1]) for spec in scenario.hands]
final_weights = [run.hand_series(spec.name, "weights")[t >= max(ends)] for spec in scenario.hands]
print(f"from {max(ends):g} s (the later trajectory's end) the weights are all 1/β:"
      f" {all(np.allclose(w, 1 / beta) for w in final_weights)}")
reasons.say("lag", f"The left hand lags its reference by up to {error[peak] * 100:.1f} cm at "
            f"{t[peak]:.2f} s, while its y weight is only {w_peak['left_hand'][1]:.3f}, against "
            f"the right hand's {w_peak['right_hand'][1]:.3f}, and the right hand is within the "
            "margin. That eq. 4 trades the one hand's y error for the other's is the reading; no "
            "run here changes the weights to separate it.",
            holds=bool(w_peak["left_hand"][1] < w_peak["right_hand"][1] / 2
                       and right_in[0] <= t[peak] <= right_in[-1]))
ends_at = {w: runs[w].metrics["tasks"]["right_hand"]["final_goal_distance_m"] for w in runs}
reasons.say("drift", f"From {max(ends):g} s the hand tasks weigh what they weigh under static "
            "weights (1/β), and the right hand ends about where the static run leaves it: "
            f"{ends_at['variable'] * 100:.1f} cm from its goal, against "
            f"{ends_at['static'] * 100:.1f} cm. Why it leaves the margin at {right_in[-1]:.2f} s, "
            "before that, is not shown here.",
            holds=all(np.allclose(w, 1 / beta) for w in final_weights)
            and abs(ends_at["variable"] - ends_at["static"]) < 0.005)   # "about": within 5 mm

# %% [markdown]
# **B3**, §IV:
#
# > [...] forcing the robot to dedicate more DoF to its execution and causing the left arm elbow pitch, shoulder pitch and shoulder roll to deviate. These deviations pull the left arm DoF away from their limit values, freeing these articulations for the left hand movement when its weight increases.
#
# The sentence makes two claims, checked apart.
#
# **B3** (the three joints deviate): how far each left-arm joint of the variable run deviates from the static run's, over the time both runs last. A named joint *deviates* if it differs by more than `AT_LIMIT_DEG`: a difference below the tolerance at which a joint counts as at its limit cannot pull it away from that limit. §IV-A's elbow pitch is `l_elbow` (the iCub's elbow has one joint), its shoulder pitch and roll `l_shoulder_pitch` and `l_shoulder_roll`.
#
# **B4** (away from their limits): `claims.joints_move_away`, some joints end at their limits under static weights, none of those under variable weights.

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
named = ("l_elbow", "l_shoulder_pitch", "l_shoulder_roll")
still = [name for name in named if deviation[name] <= AT_LIMIT_DEG]
verdicts.say("B3", not still,
             instead=f"{', '.join(still)} deviates by no more than {AT_LIMIT_DEG:g}°.")
held = joints_at_limit(static)
print(f"at a limit at the end: static {held}, variable {joints_at_limit(variable)}")
kept = [name for name in held if name in joints_at_limit(variable)]
verdicts.say("B4", joints_move_away(static, variable),
             instead=("no joint ends at its limit under static weights." if not held else
                      f"{', '.join(kept)} end at their limits under variable weights too."))

# %% [markdown]
# ## 6. The left-arm joints during the runs
#
# B4 reads the joints at the end of the runs, as the results table does. The paper's sentence is
# about the run itself: the deviations free the left arm "for the left hand movement when its
# weight increases". `vmwbc.views.joint_limits` reads that too. The table lists each left-arm
# joint and limit that some run comes within `AT_LIMIT_DEG` of (the others are left out): the
# share of each run spent there (and when), and the distance to that limit at the instants the
# left hand's weight rises back through half of $1/\beta$ (`weight_rises`, from the variable run).
# The figure below it shows all four left-arm joints, each as its distance to the *nearer* of its
# two limits; the table gives the distance to the limit it names, so where a joint is nearer its
# other limit the two differ.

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
freed, rows, shifts = [], [], []
for t_rise in left_rises:
    at = {weights: run.at([t_rise]) for weights, run in distances.items()}
    pinned = [(k, limit) for limit in ("lower", "upper") for k in range(len(LEFT_ARM_JOINTS))
              if at["static"][limit][0, k] <= AT_LIMIT_DEG]
    freed += [(t_rise, LEFT_ARM_JOINTS[k]) for k, limit in pinned
              if at["variable"][limit][0, k] > AT_LIMIT_DEG]
    yaw_at = {weights: round(float(np.degrees(run.samples[run.index_at(t_rise)].q[yaw_index])), 1)
              for weights, run in runs.items()}   # rounded as printed
    # how much further the variable run's torso is turned the right hand's way (the sign of the
    # right hand's yaw alone, printed in section 5)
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
if not freed and held:
    moved = max((name for name in LEFT_ARM_JOINTS if name not in held), key=deviation.get)
    assert max(deviation[name] for name in held) < AT_LIMIT_DEG < deviation[moved] < max(shifts)
    display(Markdown(
        f"What the variable weights change: not the joints held at their limits "
        f"({', '.join(held)} differ between the runs by at most "
        f"{max(deviation[name] for name in held):.1f}°, B3), but {moved} (up to "
        f"{deviation[moved]:.1f}°) and most of all the *torso*. At the left hand's rises the "
        f"variable run's torso yaw is turned up to {max(shifts):.1f}° further the right hand's way "
        "than the static run's, with the same joints at their limits. What holds those joints "
        "there under both weightings is not shown here: the lesson measures where the joints are, "
        "not the torques that keep them there."))

# %% [markdown]
# **Over goals moved by up to 4 cm.** One design could be unlucky: A1 printed by how much the
# right hand misses under static weights, as a share of the margin. The [claim maps](../docs/studies.md#claim-maps)
# (`data/claim_maps/map_constrained_configuration_*.json`, made by `vmwbc study`) run this scenario
# with both goals moved on a 9 × 9 grid, 1 cm apart, in x–y and in x–z. They check the three
# claims of the results table, not the sentences A1–B4 above:
#
# - "static: at least one hand misses its goal", weaker than A1 (which names the hand);
# - "variable: both hands reach their goals, balance kept", B1;
# - "the left-arm joints at their limits under static weights move away under variable", B4.
#
# The cell prints in how many cells each claim holds, near the design (±2 cm) and over the whole
# map (±4 cm); in how many cells each run falls; where the design itself sits (the centre cell,
# goals not moved) among the 8 cells 1 cm around it; and, for x–y, the map of the three claims.
# "Balance kept" fails in a cell that does not fall too, if the CoP the QP commands left the
# support: the hard sole CoP limits bound each sole's CoP as the QP sees it, yet the check on the
# run can find it a hair outside (the cell prints how many such cells and by how much; the
# figure labels them "CoP left support").

# %%
shares, falls = {}, {}   # per plane: the claims' shares by zone, the falls by weighting
fallen_static, contrast = {}, {}   # per plane: see the cell after this one


def static_fell(cell):
    """Whether the static run of a claim map's cell falls."""
    return any(run["weights"] == "static" and run["status"] == "fell" for run in cell["runs"])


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
    assert claim_map["variants"][0]["claims"][1]["claim"].startswith("variable")
    centre = around.pop((0.0, 0.0, 0.0))
    closest_around = [distance for _, distance in around.values()]
    print(f"   the design: static right hand closest {centre[1] * 100:.1f} cm"
          f" (margin {margin * 100:.1f} cm); in the {len(around)} cells 1 cm around it, closest"
          f" {min(closest_around) * 100:.1f} to {max(closest_around) * 100:.1f} cm, the static"
          f" claim holds in {sum(holds for holds, _ in around.values())}/{len(around)}")
    fell = {weights: sum(run["status"] == "fell" for cell in claim_map["variants"]
                         for run in cell["runs"] if run["weights"] == weights)
            for weights in ("static", "variable")}
    print(f"   the robot falls in {fell['static']}/{len(claim_map['variants'])} cells under static"
          f" weights, {fell['variable']}/{len(claim_map['variants'])} under variable")
    left_support = [run["balance"]["min_cop_margin_m"] for cell in claim_map["variants"]
                    for run in cell["runs"] if run["weights"] == "variable"
                    and run["status"] != "fell" and run["balance"]["cop_outside_support"]]
    if left_support:
        print(f"   variable runs that stand but whose commanded CoP left the support:"
              f" {len(left_support)}, by at most {-min(left_support) * 1000:.1f} mm")
    shares[plane] = zone_shares(claim_map["variants"])
    falls[plane] = fell
    # the static claim holding in a cell where the static run falls
    fallen_static[plane] = sum(cell["claims"][0]["holds"] and static_fell(cell)
                               for cell in claim_map["variants"])
    # §IV-A's contrast: the static run stands and misses a goal, the variable run reaches both
    contrast[plane] = sum(cell["claims"][0]["holds"] and cell["claims"][1]["holds"]
                          and not static_fell(cell) for cell in claim_map["variants"])
    print(f"   the static claim holds in {fallen_static[plane]} cells where the static run falls;"
          f" static standing and missing, variable reaching both: {contrast[plane]} cells")
    if plane == "xy":
        results = claim_map["variants"]
        display(claim_map_figure(claim_map["title"], results, goal_grid_axes(results)))

# %% [markdown]
# What the two maps say, written from the counts printed above:

# %%
static_claim, variable_claim, joint_claim = shares["xy"]   # the results table's order
for plane, by_claim in shares.items():
    whole = {claim: by_zone[max(by_zone)] for claim, by_zone in by_claim.items()}
    (held_s, total), (held_v, _) = whole[static_claim], whole[variable_claim]
    compared = "fewer" if held_v < held_s else "more" if held_v > held_s else "as many"
    display(Markdown(
        f"- **{plane[0]}–{plane[1]}**: over the whole map the variable claim holds in "
        f"{held_v}/{total} cells, {compared} than the static claim ({held_s}/{total}). The two "
        "count a fall differently: a fall fails the variable claim, while the static claim holds "
        "wherever a hand has not reached, fallen or not; "
        f"{fallen_static[plane]} of its {held_s} cells are falls of the static run. §IV-A's "
        "contrast (static weights: the robot stands and a hand misses; variable weights: both "
        f"hands reach, balance kept) holds in {contrast[plane]}/{total} cells. The claim about "
        f"the left-arm joints holds in {whole[joint_claim][0]}/{total} cells."))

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
