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
# ten times more important ($\beta = 10$). It is too easy: both weightings succeed.
#
# **Hints.** The variance is zero at the waypoints and high between them, so the conflict must
# happen *between* waypoints, and the waypoints themselves (the goal above all) must stay easy. A
# hand segment can be bent into a sweep by a control point, `via = [[x, y, z]]`, one per segment:
# the path bulges toward it without passing through it, and its apex is not a waypoint. With
# `cop_limits = false` the robot can really topple. Keep each goal at least 10 cm from where its
# hand starts: a goal nearer is reached before the hand has moved, and the grader refuses it. Keep
# the run short: the grader refuses a scenario longer than 8 s (its longest `times` plus
# `extra_time`), and each run costs about as much wall time as it simulates.

# %%
from vmwbc.course import grade_scenario
from vmwbc.course.scenario_design import MAX_DURATION, TEMPLATE

print(TEMPLATE)
print(f"the grader runs scenarios of at most {MAX_DURATION:g} s")

# %% [markdown]
# ## Your scenario
#
# Set `answer` to the text of your scenario: edit a copy of `TEMPLATE` (for instance with
# `TEMPLATE.replace(...)`) or write your own. The grader reads it with
# `vmwbc.runs.scenario.load_scenario`, which names any bad key or value, then runs it twice, with
# static and with variable weights (a few seconds each), and says what both runs did.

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
via = [[0.30, -1.20, 0.65]]         # the sweep's control point: the apex is out of reach
beta = 10.0
kp = 40.0
kd = 12.6
'''

# %% tags=["exercise"]
# answer = TEMPLATE.replace("...", "...")   or your own TOML text between ''' '''
answer = None

# %%
grade_scenario(answer)

# %% [markdown] tags=["solution"]
# **Why it works** (the solution's design). The sweep's control point is 1.2 m to the right: the
# path's apex, half-way through, is out of the right arm's reach while its end is not. With
# static weights the hand keeps its weight $1/\beta = 0.1$ all along, its error grows as the
# reference leaves the workspace, and its PD term asks for lateral accelerations only the whole
# body can give: the body leans, a sole rolls onto its edge, and the robot falls. With variable
# weights the y variance peaks at the apex, the y weight falls to $(1 - 0.99)/\beta = 0.001$, and
# the hand lags the unreachable apex instead of dragging the body; as the variance returns to zero
# at the goal the weight recovers and the hand gets there.

# %% [markdown] tags=["exercise"]
# **After each try**, the grader's verdict is followed by one line per run, static then variable,
# whatever the verdict: for each hand, whether it reached its goal and when, its closest approach
# to the goal and when it came, and its peak task error $\lVert\varepsilon\rVert$ (the reference
# minus the hand's position) and when; then the balance: kept, or lost because the robot fell
# (and when) or because the commanded CoP left the polygon of support, with the largest foot tilt
# and the smallest CoP margin. Below it, a figure draws the two runs on shared time axes, static
# solid and variable dashed: each hand's distance to its goal against the goal margin, its task
# error, the CoP margin against the edge of the support, and the foot tilt against the tilt at
# which balance is lost. A design that works has static weights lose a goal or the balance
# *between* the waypoints, where variable weights let the hand give way, while both weightings
# can still reach the goal itself: compare when the static run goes wrong with when the task
# error is at its peak.
