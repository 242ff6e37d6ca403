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
# §III-B "combines the same three primary tasks as in Sec. III-A": a standing task that keeps the
# waist at a constant height, and two hand tasks. Each hand follows a trajectory through three
# waypoints: its start, a middle waypoint, and its goal (section 1 prints them). Here the middle
# waypoint *is* the goal, so each hand goes to its goal by the middle waypoint's time and is asked
# to hold it there to the end of its trajectory.
#
# As in lesson 04, vmwbc adds a CoP balancing task (CoP, centre of pressure: the point of the
# soles through which the ground pushes back) and a posture task, a weak pull of every joint
# towards the standing posture, the package's choices
# ([Conventions](../docs/conventions.md#balance)); eq. 4's "regularization task, $T_0$" is neither,
# but tiny weights on the accelerations, wrenches and torques (lesson 03b). The scenario also sets
# hard limits that keep each sole's CoP under that sole (`cop_limits`, lesson 03a): balance is not
# only a task here. The upright task of lesson 04 is off in this scenario (weight 0). Section 1
# prints the weights of the tasks beside the hands, the hands' β (their static weight is
# $1/\beta$), whether both hands share one normaliser, and the limits.
#
# The paper places the goals "further apart than the maximum workspace of the robot (in this
# standing configuration)". The paper does not publish its waypoints; the scenario's file holds
# ours, 103 cm apart sideways (section 1) ([Conventions](../docs/conventions.md#designs): the
# three scenarios' designs are (a) to (c), this is (b)). This lesson does not measure how far the
# arms can span; the static run below shows whether the hands get there.
#
# A hand within the **goal margin** of its goal (3.0 cm, §III) is **deactivated**: its weight is
# set to 0 ("the object has been picked", §III-B). You will first predict the variable run's
# outcome, then check §IV-B's results sentence by sentence (its sentence on the figure's circular
# markers is about the figure: section 3). **Rerun** is a viewer of recorded runs (a 3D scene and
# time series); each run here is saved as a Rerun file.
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
from dataclasses import replace
from itertools import pairwise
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
from vmwbc.runs.claims import balanced, one_then_the_other, reached
from vmwbc.runs.monitor import MAX_FOOT_TILT_DEG, MAX_WAIST_DROP_M
from vmwbc.sim.world import TIME_STEP
from vmwbc.views.conflict import conflict_reason, read_conflict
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
# §III-B: "the left and right hand tasks last 6.3 s and 6.2 s respectively, and are executed with
# β = 1.0", through waypoints at the beginning, middle and end; `deactivate_at_goal = true` turns
# on the deactivation. The waypoints are ours (`data/scenarios/workspace_violation.toml`), the
# first being the hand's position at the start.
#
# β, the paper's "maximum weight factor", scales a hand task's weight: eq. 6 *divides* by it, so a
# larger β makes the task less important. A later sentence of the same paragraph reads "assuming
# all tasks have a baseline weight of 1, $\beta < 1$ means the variable weight task is less
# important than the other tasks", which the formula contradicts;
# vmwbc implements the formula ([Conventions](../docs/conventions.md#beta-divides)). Here both
# hands have β = 1, so the two readings agree.
#
# A run lasts a little longer than the longer trajectory, so that what happens after both have
# ended is seen too.

# %%
scenario = load_scenario("workspace_violation")
print(scenario.describe())
margin = scenario.goal_margin
print(f"goal margin {margin * 100:.1f} cm; the run goes on {scenario.extra_time:g} s after the"
      " longer trajectory ends")
print(f"static weights: waist height {scenario.balance.waist_height_weight:g}, CoP balancing"
      f" {scenario.balance.cop_weight:g}, posture {PostureTask.weight:g}; chest and waist upright"
      f" {scenario.balance.torso_weight:g} (0: no such task); hard sole CoP limits:"
      f" {scenario.balance.cop_limits}; one normaliser for both hands: {scenario.shared_normalizer}")
q0 = robot.standing_configuration(load_posture())   # the standing robot, where every run starts
for spec in scenario.hands:
    start = robot.frame_position(q0, spec.name)
    print(f"{spec.name}: start {np.round(start, 3)} m at {spec.times[0]:g} s, then "
          + ", ".join(f"{np.round(w, 3)} m at {tw:g} s" for tw, w in
                      zip(spec.times[1:], spec.waypoints, strict=True)))

# %% [markdown]
# The file's comments are design notes (how these goals were chosen, from searches and runs not
# shown here; they also tell the outcome, so read them after section 5); this lesson does not rely on them. What it uses of the file it prints from the
# loaded scenario: the waypoints above, and below how far apart the goals lie sideways (along y,
# positive to the robot's left) and how far each hand goes sideways from its start. The goals are
# not placed symmetrically about the midline; this lesson does not say why the file places them
# so, and section 5 shows what the difference changes.

# %%
left_goal, right_goal = ({s.name: s for s in scenario.hands}[name].goal
                         for name in ("left_hand", "right_hand"))
print(f"the goals are {(left_goal[1] - right_goal[1]) * 100:.0f} cm apart along y"
      f" (left hand y = {left_goal[1]:+.2f} m, right hand y = {right_goal[1]:+.2f} m)")
for spec in scenario.hands:
    start_y = robot.frame_position(q0, spec.name)[1]
    print(f"{spec.name}: from y = {start_y:+.3f} m to {spec.goal[1]:+.3f} m, a sideways move of"
          f" {abs(spec.goal[1] - start_y):.2f} m")

# %% [markdown]
# **Predict, then run.** Both hands have β = 1 and the same waypoint times up to the goal (3 s);
# they differ in how far each goes sideways (printed above) and in when each trajectory ends
# (6.3 s and 6.2 s). Under variable weights a hand's weight is low where its trajectory's variance
# is high (eq. 6, lessons 01 and 02), and a hand is deactivated once within the goal margin.
# Before running the next cells, write your answer: with variable weights, which hand will reach
# its goal first?

# %%
prediction = None   # "left", "right" or "neither"

# %% [markdown]
# ## 2. The static and the variable run
#
# `run_scenario(scenario, weights)` runs the scenario in full on the simulated iCub, in PyBullet
# (the paper used the XDE simulator: [Conventions](../docs/conventions.md#simulation)). At each
# control step the whole-body QP (quadratic program) of eq. 4 finds the joint accelerations,
# torques and contact forces that minimise the sum of every task's error, each weighted by its
# $W$ (lesson [03b](03b_tasks_weights_and_the_qp.ipynb)).
#
# The two runs differ only in the hand tasks' weights. **Static** is eq. 6 with the variance
# forced to zero, $W = I/\beta$. **Variable** is eq. 6 with the variance of the hand's trajectory,
# which the paper calls $\Upsilon$.
#
# That variance, $V_\Upsilon$, comes from a Gaussian process over the waypoints: at each instant a
# variance per direction x, y, z, zero at the waypoints and largest between them (eqs. 7–13,
# lesson [01](01_gaussian_process_variance.ipynb)).
#
# Eq. 5 scales it by a maximum, $\bar V_\Upsilon = V_\Upsilon / \max(V_\Upsilon)$ (lesson
# [02](02_variance_to_weights.ipynb)), and the paper bounds the result: "the maximum
# $\bar{V}_\Upsilon$ can be bounded at a value just less than 1.0 (e.g., 0.99 is used in this
# study)". So a weight lies between $(1 - 0.99)/\beta$ and $1/\beta$ (until its hand is deactivated,
# when it drops to 0), and is small where the variance is large. Which maximum divides is the package's choice, shown in section 5.
#
# A run stops early if the robot falls. The simulator's rates and the fall thresholds:

# %%
print(f"physics {1 / TIME_STEP:.0f} Hz, QP {scenario.control_rate:.0f} Hz; a fall: a foot"
      f" tilted more than {MAX_FOOT_TILT_DEG:g}° or the waist dropped more than"
      f" {MAX_WAIST_DROP_M * 100:g} cm")

# %% [markdown]
# `recorded_runs(scenario, OUT)` makes both runs, and records each into a Rerun file
# (`results/NAME_WEIGHTS.rrd` beside the notebook, git-ignored).
#
# For each weighting it calls `run_scenario(scenario, weights, observers=[Recorder(file_recording(path))])`:
# a `Recorder` is an observer that writes every control step into the file, as notebook 00 does
# step by step. The whole scenario is simulated, step by step, so both runs take a while. The
# cell prints only whether each run completed; what the hands did comes after your prediction.

# %%
runs = recorded_runs(scenario, OUT)
for run in runs.values():
    print(run.describe().splitlines()[0])
static, variable = runs["static"].metrics, runs["variable"].metrics

# %%
reached_at = {name.split("_")[0]: task["reached_at_s"] for name, task in variable["tasks"].items()
              if task["goal_reached"]}
off_at = ", ".join(f"the {name.replace('_', ' ')} at {task['deactivated_at_s']:.2f} s"
                   for name, task in variable["tasks"].items() if task["goal_reached"])
grade_prediction(
    prediction,
    {"left": "the left hand reaches first", "right": "the right hand reaches first",
     "neither": "neither hand reaches"},
    outcome=min(reached_at, key=reached_at.get) if reached_at else "neither",
    why=(f"under variable weights the hands are deactivated at their goals: {off_at}. "
         if reached_at else "no hand comes within the goal margin under variable weights. ")
        + "Section 5 reads why from the hands' weights.")

# %%
for run in runs.values():
    print(run.describe())

# %% [markdown]
# ## 3. The figure of Fig. 4(c)
#
# Both runs side by side (static left, variable right): the hand tasks' weights per direction
# x, y, z of the hand task (eq. 6), their errors, their distances to goal against the goal margin.
# Left hand solid, right hand dashed. §IV-B: "The instants that the hand tasks are deactivated
# can be seen in the task error and distance to goal plots, and are indicated by circular
# markers." Here an orange circle marks that instant on the distance-to-goal row only; after it
# the task's weight is 0.
#
# A hand's **error** $\varepsilon$ is its reference (the point of its trajectory for that instant)
# minus its position. From the middle waypoint's time on, the reference is the goal, so the error
# is then the vector from the hand to its goal.

# %%
fig = scenario_figure(scenario.title, {w: r.samples for w, r in runs.items()},
                      scenario.goal_margin)
plt.show()

# %% [markdown]
# **Weights while the hand holds still.** From its middle waypoint's time to its end, each hand is
# asked to hold its goal. The cell reads, from the hand tasks the run used (eqs. 5–13 are fixed
# before the run), how far each reference moves in that hold and how low its y weight falls.
# These are the *planned* weights: a hand deactivated during the run weighs 0 from then on, so the
# run never uses its planned weights after that instant (the cell says which). It also prints,
# for each segment, the largest variance along y relative to $\sigma_k^2$, the variance of the
# path's positions along that DoF (eq. 12, lesson 01).

# %%
hands = {task.name: task for task in hand_tasks(scenario, robot, q0, "variable")}
floor = (1 - scenario.max_scaled_variance) / scenario.hands[0].beta   # both hands: β = 1
print(f"the bound on the scaled variance {scenario.max_scaled_variance:g}: no weight below"
      f" (1 − {scenario.max_scaled_variance:g})/β = {floor:.3f}")
held_still, lowest_y = {}, {}
for spec in scenario.hands:
    task = hands[spec.name]
    hold = np.arange(spec.times[-2], spec.times[-1], 1 / scenario.control_rate)
    held_still[spec.name] = float(np.ptp(task.trajectory.sample(hold).position, axis=0).max())
    w_y = np.array([task.weighting(t_hold)[1] for t_hold in hold])
    lowest_y[spec.name] = (float(w_y.min()), float(hold[np.argmin(w_y)]))
    at_floor = hold[np.isclose(w_y, floor)]
    t_off = variable["tasks"][spec.name]["deactivated_at_s"]
    print(f"{spec.name}: from {spec.times[-2]:g} s to {spec.times[-1]:g} s the reference moves"
          f" {held_still[spec.name] * 1000:.1f} mm; its planned y weight falls to"
          f" {lowest_y[spec.name][0]:.3f} at {lowest_y[spec.name][1]:.2f} s"
          + (f" and stays at that floor until {at_floor[-1]:.2f} s" if len(at_floor) > 1 else "")
          + ("" if t_off is None or t_off > lowest_y[spec.name][1] else
             f" (planned only: the hand is deactivated at {t_off:.2f} s)"))
peaks = {}
for spec in scenario.hands:
    trajectory = hands[spec.name].trajectory
    unit = trajectory.variance_profile[:, 1] / np.var(trajectory.path[:, 1], ddof=1)  # var / σ_k²
    ends = trajectory.waypoint_samples
    peaks[spec.name] = [float(unit[first:last + 1].max()) for first, last in pairwise(ends)]
    print(f"{spec.name}: largest var/σ_k² (y) from the start to the middle waypoint"
          f" {peaks[spec.name][0]:.3f}, from the middle waypoint to the goal {peaks[spec.name][1]:.3f}")
reasons.say("hold", "The weights fall although the reference stands still because the variance "
            "of eqs. 8–13 is a function of the waypoints' *indices*, not of their positions. "
            "Between the middle waypoint and the goal (the same point) it rises and falls as "
            "between any two waypoints (the cell prints the same peak, relative to σ_k², in both "
            "segments of each hand), scaled by the spread of the whole path (eq. 12: "
            "[Conventions](../docs/conventions.md#gp-variance)).",
            holds=max(held_still.values()) < 1e-6
            and max(w for w, _ in lowest_y.values()) < 0.5 / scenario.hands[0].beta
            and all(np.isclose(first, second, rtol=1e-3) for first, second in peaks.values()))

# %% [markdown]
# **After a deactivation.** A goal counts as reached if the hand came within the goal margin at
# some time during the run. That reading is the package's
# ([Conventions](../docs/conventions.md#reached)): §III gives the 3.0 cm margin, and §III-B
# deactivates a hand at the instant it is within it. A deactivated hand weighs 0, so no task holds
# it at its goal any more. How far each hand ends from its goal, and from where it started:

# %%
back = {}   # per deactivated hand: (from where it started, from its goal) at the end, m
for name, task in variable["tasks"].items():
    if task["deactivated_at_s"] is not None:
        position = runs["variable"].hand_series(name, "position")
        back[name] = (float(np.linalg.norm(position[-1] - position[0])),
                      task["final_goal_distance_m"])
        print(f"variable, {name}: deactivated at {task['deactivated_at_s']:.2f} s, then"
              f" {back[name][1] * 100:.1f} cm from its goal at the end,"
              f" {back[name][0] * 100:.1f} cm from where it started")
nearer_start = [name.replace("_", " ") for name, (start, goal) in back.items() if start < goal]
display(Markdown(
    ("Each deactivated hand ends nearer to where it started than to its goal."
     if back and len(nearer_start) == len(back) else
     f"Of the deactivated hands, only these end nearer to where they started: {nearer_start}.")
    + " Which task brings a hand back is not shown here: the lesson makes no run without the "
    "posture task."))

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
# notebook is saved, where a live viewer does not. The picture shows the goals, the paths and the
# weights; the variance tubes are drawn only in the live viewer.

# %%
# NBVAL_IGNORE_OUTPUT
show_recordings({weights: OUT / f"{scenario.name}_{weights}.rrd" for weights in runs})

# %% [markdown]
# ## 5. §IV-B, sentence by sentence
#
# ### Static weights

# %% [markdown]
# **C1**, §IV-B:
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
# **C2**, §IV-B:
#
# > As a result, they rest in a local minimum between their two objectives.
#
# A **local minimum** here is a posture the QP does not leave: every small move would raise the weighted sum of the task errors that it minimises. The cell cannot test that directly; it tests the signs of one. At the end of the static run the hands are at rest (over the last 0.5 s they are displaced by less than 5 mm, a threshold far below the 3.0 cm margin), outside the goal margin, and short of their goals sideways: each hand's error along y points **outwards**, away from the midline (y = 0) towards its own goal, so its task pulls it outwards, and it stays where it is.
#
# "Between their two objectives" would say more: that each hand is held back by the other's task. Any hand stopped short of an outward goal has an outward error, so the cell does not show that. What holds the hands (the other hand, the waist height or the balancing task) is not shown here: the lesson makes no run with one hand alone.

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
             instead=('a hand still moves at the end, has reached, or is not short of its goal '
                      'sideways.'))

# %% [markdown]
# ### Variable weights

# %% [markdown]
# **C3**, §IV-B:
#
# > When variable weights are applied to the simultaneous execution of the two hand tasks, the robot achieves its right hand goal first, thereby deactivating the right hand task [...]
#
# When each hand is deactivated: the run's metrics note the instant a hand comes within the goal margin (`deactivated_at_s`). The cell also checks that the recorded samples agree, with the hand task inactive from the next control step on.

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
# **C4**, §IV-B:
#
# > [...] and then proceeds to finish the left hand task; this is shown in Fig. 4(b).
#
# `claims.one_then_the_other`: both hands reach, the first deactivated before the second reaches. The cell also checks the right hand is the first, and prints whether balance is kept (`claims.balanced`: no fall, and the CoP the QP commands never leaves the polygon of support, the hull of the soles' corners). The scenario's hard sole CoP limits bound each sole's CoP as the QP sees it, yet the check on the run can still find it a hair outside the support: lesson 04's claim maps have such cells.

# %%
for name, task in variable["tasks"].items():
    when = f"reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else "missed"
    print(f"variable, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm, {when}")
print(f"variable run: {variable['status']}, balance kept: {balanced(variable)}")
right_first = (variable["tasks"]["right_hand"]["deactivated_at_s"] or np.inf) < (
    variable["tasks"]["left_hand"]["reached_at_s"] or np.inf)
holds = one_then_the_other(variable) and balanced(variable) and right_first
verdicts.say("C4", holds,
             instead='the second hand does not reach its goal after the first is deactivated.')

# %% [markdown]
# ### Why the right hand wins

# %% [markdown]
# **C5**, §IV-B:
#
# > In both the right and left hand movements, the y directional component develops large errors near the goal locations. The errors are roughly equivalent (see Fig. 4(c) static task error plot) [...]
#
# At the end of the static run, for each hand, y is the largest component of the error and exceeds the goal margin. "Roughly equivalent" is read as: the smaller y error is at least 0.75 of the larger (the ratio printed).
#
# The paper reads the errors from the *static* run, and so does this verdict; but the next sentence (C6) is about the *variable* run. So the cell also prints the variable run's y errors over the **conflict**: from the goals' time (the middle waypoints' time, when both hands are asked to be at their goals) to the first deactivation.

# %%
e_end = {spec.name: runs["static"].hand_series(spec.name, "error")[-1] for spec in scenario.hands}
for name, e in e_end.items():
    print(f"static, {name}: error at the end (x, y, z) = {np.round(e * 100, 1)} cm")
e_y = np.abs([e[1] for e in e_end.values()])
largest = all(np.argmax(np.abs(e)) == 1 for e in e_end.values())
holds = bool(largest and e_y.min() > scenario.goal_margin and e_y.min() >= 0.75 * e_y.max())
print(f"ratio of the smaller to the larger y error: {e_y.min() / e_y.max():.2f}")
verdicts.say("C5", holds,
             instead=('the y errors are not the largest components, are small, or the smaller is '
                      'less than 0.75 of the larger.'))
conflict = read_conflict(scenario, robot, q0, variable["tasks"])
if conflict is not None:
    run, t = runs["variable"], runs["variable"].times()
    in_conflict = (t > conflict.start) & (t <= conflict.stop)
    mean_e_y = {spec.name: float(run.hand_series(spec.name, "error")[in_conflict, 1].mean())
                for spec in scenario.hands}
    ratio = min(map(abs, mean_e_y.values())) / max(map(abs, mean_e_y.values()))
    print(f"variable, over the conflict ({conflict.start:g} s, {conflict.stop:.2f} s]: mean y"
          " error " + ", ".join(f"{name} {e * 100:+.1f} cm" for name, e in mean_e_y.items())
          + f", ratio {ratio:.2f}")
    display(Markdown(
        "In the variable run, over the conflict, the smaller mean y error is "
        + (f"at least 0.75 of the larger too ({ratio:.2f})." if ratio >= 0.75 else
           f"*less* than 0.75 of the larger ({ratio:.2f}): the paper's premise comes from the "
           "static run, and C6's reading of the weights does not rest on equal errors in the "
           "variable run.")))

# %% [markdown]
# **C6**, §IV-B:
#
# > [...] and therefore whichever task has the largest $w_{y_i}$ dominates in the WB controller output - the right hand task in this case (see Fig. 4(c) hand task weight plots).
#
# Under variable weights, the mean $w_y$ of each hand over the second before the first deactivation (or before the last trajectory's end, if none): the right hand's should be the larger, and the right hand the first deactivated.
#
# Whether this rests on the package's choice of normaliser is read below, under *Why (shared)*.
#
# The window is the last second before the first deactivation, because "dominates" is about the moments that decide which hand gets there. The next cell asks another question, why the right hand's weight is the larger, and so reads the whole conflict, from the goals' time to the first deactivation. The two windows are printed; they give two pairs of mean weights.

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
# **Why the right hand's $w_y$ is the larger.** The cell reads the weights over the whole
# conflict, computed from the hand tasks (eqs. 5–13, known before the run) and checked against the
# run's own samples. It prints them beside the trajectories' end times and two quantities of each
# path.
#
# $\sigma_y^2$ is eq. 12's sample variance of the path's y positions
# ([Conventions](../docs/conventions.md#gp-variance)). Eq. 12 scales the GP variance by it, so a
# path that sweeps farther in y has the larger variance. The *largest variance* is the largest
# value of the GP variance $V_\Upsilon$ over the path's times and directions: what eq. 5 divides by.
# The first is the scale; the second is what the GP makes of it between the waypoints.
#
# One more ingredient is the package's, not the paper's. Eq. 5 as written divides *a*
# trajectory's variance by *its own* maximum, $V_\Upsilon/\max(V_\Upsilon)$. vmwbc divides both
# hands' variances by one maximum, the larger of the two (`shared_normalizer = true` in the file:
# [one normaliser](../docs/conventions.md#one-normaliser)).
#
# So the cell also computes the weights with eq. 5 as written, each hand by its own maximum, and
# makes one more variable run with them: does the right hand still win? (This run takes a while.)

# %%
run, t = runs["variable"], runs["variable"].times()
sweep = {}   # how far each path goes along y, m
for spec in scenario.hands:
    path = hands[spec.name].trajectory.path
    sweep[spec.name] = float(abs(path[-1, 1] - path[0, 1]))
    print(f"{spec.name}: its path sweeps {sweep[spec.name]:.2f} m in y"
          f" (from y = {path[0, 1]:+.3f} m to {path[-1, 1]:+.3f} m); σ_y² of eq. 12"
          f" {np.var(path[:, 1], ddof=1):.2e} m²")
if conflict is not None:
    in_conflict = (t > conflict.start) & (t <= conflict.stop)
    for name, mean in conflict.mean_y.items():
        sampled = float(run.hand_series(name, "weights")[in_conflict, 1].mean())
        print(f"{name}: mean w_y {mean:.3f} over ({conflict.start:g} s, {conflict.stop:.2f} s],"
              f" {sampled:.3f} in the run's samples; largest variance"
              f" {conflict.largest_variance[name]:.3e} m²; trajectory ends at"
              f" {conflict.ends[name]:g} s")
        assert abs(sampled - mean) < 1e-3   # the run weighed its hands as computed
    ratio = round(conflict.largest_variance["right_hand"] / conflict.largest_variance["left_hand"], 3)
    print(f"ratio of the largest variances, right to left: {ratio:.3f}; with one maximum the right"
          f" hand's scaled variance stays below it, so its weight above (1 − ratio)/β ="
          f" {(1 - ratio) / scenario.hands[0].beta:.3f}")
_, bears_out = conflict_reason(conflict, scenario.shared_normalizer)
paper = replace(scenario, shared_normalizer=False)   # eq. 5 as written: each hand its own maximum
paper_conflict = read_conflict(paper, robot, q0, variable["tasks"])   # over the same conflict
paper_run = run_scenario(paper, "variable")
paper_off = {name: task["deactivated_at_s"] for name, task in paper_run.metrics["tasks"].items()}
if paper_conflict is not None:
    print(f"eq. 5 as written: mean w_y over ({paper_conflict.start:g} s,"
          f" {paper_conflict.stop:.2f} s] " + ", ".join(
              f"{name} {mean:.3f}" for name, mean in paper_conflict.mean_y.items()))
print("the run with eq. 5 as written: " + ", ".join(
    f"{name} closest {task['min_goal_distance_m'] * 100:.1f} cm, "
    + (f"deactivated at {task['deactivated_at_s']:.2f} s" if task["deactivated_at_s"] is not None
       else "never deactivated")
    for name, task in paper_run.metrics["tasks"].items()) + f"; {paper_run.metrics['status']}")
if conflict is not None:
    first, other = conflict.first.replace("_", " "), conflict.other.replace("_", " ")
    reasons.say("wins", f"The {first} does not win by ending its trajectory first: it is "
                f"deactivated at {conflict.stop:.2f} s, "
                f"{conflict.ends[conflict.first] - conflict.stop:.2f} s before its own end "
                f"({conflict.ends[conflict.first]:g} s). Whether the earlier end "
                f"({conflict.ends[conflict.first]:g} s against {conflict.ends[conflict.other]:g} s) "
                "shapes the weights is not separated here.",
                holds=bears_out)
    reasons.say("sweep", f"The {other}'s path sweeps farther in y "
                f"({sweep[conflict.other]:.2f} m against {sweep[conflict.first]:.2f} m), so its "
                f"largest variance is the larger ({conflict.largest_variance[conflict.other]:.3e} "
                f"m² against {conflict.largest_variance[conflict.first]:.3e} m²).",
                holds=bears_out and sweep[conflict.other] > sweep[conflict.first])
    reasons.say("shared", f"With one maximum for both hands, the {other}'s larger variance sets "
                f"it, so the {first}'s variance is divided by more than its own maximum and its "
                f"weight is the higher: over the conflict the mean y weights are {first} "
                f"{conflict.mean_y[conflict.first]:.3f} against {other} "
                f"{conflict.mean_y[conflict.other]:.3f} (with each hand its own maximum: {first} "
                f"{paper_conflict.mean_y[conflict.first]:.3f}, {other} "
                f"{paper_conflict.mean_y[conflict.other]:.3f}). The {first} dominates along y, reaches "
                f"its goal and is deactivated; the {other} is then the only hand task left.",
                holds=bears_out and conflict.mean_y[conflict.first]
                > paper_conflict.mean_y[conflict.first])
    paper_order = sorted((t_off, name) for name, t_off in paper_off.items() if t_off is not None)
    paper_first = paper_order[0][1] if paper_order else None
    paper_larger = max(paper_conflict.mean_y, key=paper_conflict.mean_y.get)
    verdicts.say("C6 with eq. 5 as written", paper_first == "right_hand"
                 and paper_larger == "right_hand",
                 instead=("with each hand divided by its own maximum, the larger mean w_y is the "
                          f"{paper_larger.replace('_', ' ')}'s, and "
                          + ("neither hand reaches its goal: on this robot the variable run's "
                             "success rests on the package's shared normaliser."
                             if paper_first is None else
                             "the left hand is deactivated first: on this robot the right hand's "
                             "win rests on the package's shared normaliser."
                             if paper_first == "left_hand" else
                             "the right hand still wins, without the larger mean w_y.")))

# %% [markdown]
# **C7**, §IV-B:
#
# > Once the right hand task is deactivated, all conflicts are removed and the left hand task is able to recuperate its accumulated error and be deactivated as well.
#
# At the right hand's deactivation, the left hand is still outside the goal margin (it has accumulated error), and it is deactivated later. The verdict judges that second half of the sentence; its first half, "all conflicts are removed", is not tested (the cell below shows the left hand first drifting farther from its goal).
#
# The cell also follows the left hand in between: how far it gets from its goal, how low its y weight falls, and when that weight is back above half of $1/\beta$. Half of $1/\beta$ is the middle of the weight's range (up to $1/\beta$); the paper names no such mark, it is the lesson's way to say "back up".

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
if holds:
    t = run.times()
    between = (t >= t_right) & (t < t_left)
    distance = run.hand_series("left_hand", "distance_to_goal")
    w_y = run.hand_series("left_hand", "weights")[:, 1]
    far, low = np.argmax(np.where(between, distance, -1)), np.argmin(np.where(between, w_y, 2))
    half = 0.5 / {s.name: s for s in scenario.hands}["left_hand"].beta
    back_up = t[between & (t > t[low]) & (w_y >= half)]
    print(f"variable, left hand between {t_right:.2f} s and {t_left:.2f} s: farthest from its"
          f" goal {distance[far] * 100:.1f} cm at {t[far]:.2f} s; y weight lowest"
          f" {w_y[low]:.3f} at {t[low]:.2f} s"
          + (f", back above half of 1/β at {back_up[0]:.2f} s" if len(back_up) else
             ", not back above half of 1/β before the deactivation"))
    reasons.say("delay", f"The left hand does not recover at once, and its own y weight is "
                f"still low (that the low weight is the cause is not separated here): it falls to {w_y[low]:.3f} at {t[low]:.2f} s, and meanwhile the "
                f"hand drifts to {distance[far] * 100:.1f} cm from its goal. It closes in as the "
                "weight climbs back, "
                + (f"which is above half of 1/β from {back_up[0]:.2f} s, "
                   if len(back_up) else "")
                + f"and is deactivated at {t_left:.2f} s.",
                holds=bool(w_y[low] < half and distance[far] > left_then))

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
