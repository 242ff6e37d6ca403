# ---
# jupyter:
#   jupytext:
#     formats: py:percent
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
# # Exercise 5 — Design a scenario where static weights fail and variable weights succeed
#
# *§III–IV. Lesson: `notebooks/03a_floating_base_and_contacts` and `03b_tasks_weights_and_the_qp`, and the scenarios of `data/scenarios/`.*
#
# The paper's point is a comparison. With **static** weights ($W = I/\beta$ all along) a task that
# cannot be met drags the rest of the body with it; with **variable** weights it gives way where
# its trajectory's variance is high, and takes its accuracy back at its waypoints. Your job:
# write a scenario where this makes the difference — static weights fail (a goal missed, or
# balance lost), variable weights succeed (every goal reached, balance kept).
#
# A scenario is a TOML file, the format of `data/scenarios/*.toml`. The template below is a plain
# reach: the right hand goes to a point in front of the chest in 2 s, beside a CoP balancing task
# ten times more important ($\beta = 10$). The CoP, centre of pressure, is the point of the ground
# where the feet's net normal force acts; the template's comment calls it the ZMP (zero-moment
# point), which on flat ground is the same point. Grade the template as it is first, to see what
# both runs do.
#
# Positions are in **world axes**, fixed to the ground, in metres: +x forward, +y to the robot's
# left (so −y is its right), +z up. The cell below prints where the right hand starts.

# %%
import numpy as np

from vmwbc import load_posture, load_robot
from vmwbc.course import grade_scenario
from vmwbc.course.scenario_design import MAX_DURATION, MIN_REACH, TEMPLATE
from vmwbc.runs.monitor import MAX_FOOT_TILT_DEG, MAX_WAIST_DROP_M

print(TEMPLATE)
robot = load_robot()
start = robot.frame_position(robot.standing_configuration(load_posture()), "right_hand")
print("the right hand starts at (x, y, z) =", start.round(3), "m")
print(f"the grader runs scenarios of at most {MAX_DURATION:g} s, with each goal at least "
      f"{100 * MIN_REACH:.0f} cm from where its hand starts")
print(f"a run stops as a fall when a foot tilts more than {MAX_FOOT_TILT_DEG:g}° or the waist "
      f"drops more than {100 * MAX_WAIST_DROP_M:.0f} cm")
print(f"2√40 = {2 * np.sqrt(40.0):.2f}")

# %% [markdown]
# **The keys.** A hand's trajectory starts where the hand is, at time 0: `times` lists the
# waypoints' times, 0 first, and `waypoints` the positions after the start, the last one the goal.
# A **segment** is the stretch between two consecutive waypoints. Each hand task has its β of
# eq. 6 and its gains `kp`, `kd` of eq. 3. The paper gives no gains; where the package's come
# from is in [the conventions](../../docs/conventions.md#authors-numbers). 12.6 is close to
# $2\sqrt{40}$ (printed above), the critical damping for $K_p = 40$: the error returns to zero
# without overshoot. Optional per hand: `alpha_l`, the α_l of eq. 13 (10 by default); `profile`,
# how the path goes through middle waypoints, `"stop"` (it pauses at each, the default) or
# `"through"`; `via`, see the hints.
#
# The other keys: `deactivate_at_goal` sets a hand's weight to 0 once it is within the goal
# margin; `shared_normalizer` makes eq. 5 divide every hand by one largest variance, over all the
# hands (with one hand it changes nothing). In `[balance]`: `waist_height_weight` and
# `cop_weight` are the weights of the tasks that hold the waist's height and the CoP (the centre
# of pressure of the feet on the ground); `cop_limits = true` would make the CoP's staying inside
# the soles a hard constraint of the QP; `posture_kp` is the gain of a weak task that pulls the
# joints back toward the standing posture. Where these differ from the paper, see
# [the conventions](../../docs/conventions.md#balance).
#
# **Hints.**
#
# - The variance is zero at the waypoints and high between them: the conflict must happen
#   *between* waypoints, and the waypoints themselves (the goal above all) must stay easy.
# - A segment can be bent into a sweep by a control point, `via = [[x, y, z]]`, one per segment:
#   the segment becomes a quadratic Bézier curve (`vmwbc.method.trajectory.WaypointTrajectory`),
#   which bulges toward the control point without passing through it; its apex is not a
#   waypoint.
# - With `cop_limits = false` the robot can really topple.
# - Keep each goal at least 10 cm from where its hand starts, or the grader refuses it: the reach
#   must be one. (A goal within the 3 cm goal margin of the start would count as reached at once.)
# - Keep the run short: the grader refuses a scenario longer than 8 s (its longest `times` plus
#   `extra_time`).

# %% [markdown]
# ## Your scenario
#
# Set `answer` to the text of your scenario: edit a copy of `TEMPLATE` (for instance with
# `TEMPLATE.replace(...)`) or write your own. The grader reads it with
# `vmwbc.runs.scenario.load_scenario`, which names any bad key or value, then runs it twice, with
# static and with variable weights, and says what both runs did.

# %% tags=["solution"]
answer = '''
name = "short_sweep"
title = "A short unreachable sweep beside CoP balancing"
control_rate = 200.0
goal_margin = 0.03
max_scaled_variance = 0.99
deactivate_at_goal = false
shared_normalizer = false
extra_time = 0.5

[balance]
waist_height_weight = 1.0
cop_weight = 1.0
cop_limits = false
posture_kp = 10.0

[tasks.right_hand]
times = [0.0, 4.0]                  # one segment, 4 s, no waypoint in the middle
waypoints = [[0.30, -0.02, 0.65]]   # the goal: reachable, in front of the chest
via = [[0.30, -1.20, 0.65]]         # the sweep's control point, far to the robot's right
beta = 10.0
kp = 40.0
kd = 12.6
'''

# %% tags=["exercise"]
# answer = TEMPLATE.replace("...", "...")   or your own TOML text between ''' '''
answer = None

# %%
scenario_feedback = grade_scenario(answer)
scenario_feedback

# %% [markdown]
# **After each try**, the grader's verdict is followed by one line per run, static then variable,
# whatever the verdict: for each hand, whether it reached its goal and when, its closest approach
# to the goal and when it came, and its peak task error $\lVert\varepsilon\rVert$ (the reference
# minus the hand's position) and when; then the balance: kept, or lost because the robot fell
# (and when) or because the commanded CoP left the polygon of support, with the largest foot tilt
# and the smallest CoP margin. The **polygon of support** is the outline, on the ground, of the
# soles in contact (with two feet down, the convex hull of both); the **CoP margin** is how far
# inside it the commanded CoP lies, negative outside. The goal margin is the 3 cm within which a
# goal counts as reached. Below the lines, a figure draws the two runs on shared time axes,
# static solid and variable dashed: each hand's distance to its goal against the goal margin,
# its task error, the CoP margin against the polygon's edge, and the foot tilt against the tilt
# at which balance is lost. A design that works has static weights lose a goal or the balance
# *between* the waypoints, where variable weights let the hand give way, while the goal itself
# stays within the variable run's reach: compare when the static run goes wrong with when the
# task error is at its peak.

# %% [markdown] tags=["solution"]
# **Why it works** (the solution's design). The sweep's control point is at y = −1.20 m, 1.18 m
# to the robot's right of the goal (y = −0.02 m). It pulls the path's apex, half-way through,
# far out to the robot's right, while the goal stays in front of the chest: the last cell prints
# where the apex is and how far each run's hand is from it. With static weights the hand keeps
# its weight $1/\beta = 0.1$ all along and its PD term keeps pulling toward the apex: the
# grader's line for the static run gives its peak task error and says whether and when the robot
# fell. With variable weights the y variance is high between the start and the goal, and the y
# weight falls to its floor $(1 - 0.99)/\beta$ (the cell below prints each weight's smallest
# value and when), so the hand lags the apex instead of dragging the body; as the variance
# returns to zero at the goal the weight recovers and the hand gets there.
#
# The CoP margin in the figure is that of the one CoP the QP commands for both feet together
# (docs/conventions.md, [metrics](../../docs/conventions.md#reached)); it says nothing of one sole
# alone, and this notebook does not show each sole's CoP: a foot can tilt while that margin stays
# positive.

# %% [markdown] tags=["exercise"]
# **Once your design passes**, ask why it works: where in the run does the static one go wrong,
# and what do the variable weights do there? The cell below prints, for your design's variable
# run, each weight's smallest value and when it comes; compare with the grader's lines above.

# %%
import tempfile
from pathlib import Path

import numpy as np

from vmwbc import hand_tasks, load_posture, load_robot
from vmwbc.runs.scenario import load_scenario

if scenario_feedback.passed:
    with tempfile.TemporaryDirectory() as folder:
        (Path(folder) / "design.toml").write_text(answer)
        design = load_scenario(str(Path(folder) / "design.toml"))
    icub = load_robot()
    for hand in hand_tasks(design, icub, icub.standing_configuration(load_posture()), "variable"):
        times = np.arange(0.0, design.duration, 0.01)
        w = np.array([hand.weights(t) for t in times])
        for k, name in enumerate("xyz"):
            print(f"{hand.name}, variable weights, {name}: smallest {w[:, k].min():.4f} at "
                  f"t = {times[w[:, k].argmin()]:.2f} s")
else:
    print("Make your design pass the grader above to see its weights here.")

# %% tags=["solution"]
# The apex: the point of the sweep farthest from the straight line between start and goal, where
# the reference is half-way through the segment (a quadratic Bézier bulges most at its middle).
sweep = hand_tasks(design, icub, icub.standing_configuration(load_posture()), "variable")[0]
apex_time = sweep.trajectory.end_time / 2
apex = sweep.reference(apex_time).position
start, goal = sweep.reference(0.0).position, sweep.trajectory.goal
print(f"the apex at t = {apex_time:g} s: (x, y, z) = {apex.round(2)} m, "
      f"{100 * (start[1] - apex[1]):.0f} cm to the right of the start, "
      f"{100 * np.linalg.norm(apex - goal):.0f} cm from the goal")
for weights, run in scenario_feedback.runs.items():
    series = run.series
    if series.t[-1] < apex_time:
        print(f"{weights} weights: the robot fell at {run.metrics['sim_time_s']:.1f} s, before "
              "the reference reached the apex")
    else:
        at = int(np.argmin(np.abs(series.t - apex_time)))
        print(f"{weights} weights: the hand is {100 * series.task_error[sweep.name][at]:.0f} cm "
              f"from the apex as the reference passes it (its task error at {series.t[at]:.1f} s)")
