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
# # 08 — Strict or soft: a hierarchy of levels against eq. 4's weights
#
# *Lober, Padois, Sigaud (2015), abstract and §I (strict and soft hierarchies), §II-A (eq. 4 and its footnote 1), the scenarios of §III.*
#
# §I names the two ways a whole-body controller can rank its tasks:
#
# > Typically, priorities are used to ensure that safety-critical tasks, such as balancing, remain unperturbed by incompatibilities with uncritical tasks like reaching. These priorities may be strict [4] or soft [3] hierarchies.
#
# The paper's method is a soft one: eq. 4 weighs every task's error, and the variance sets the hands' weights (lessons 01–06). Its abstract says what it holds against the strict kind:
#
# > Prioritization techniques can prevent tasks from perturbing one another but often to the detriment of the lower precedence tasks.
#
# The paper runs no strict hierarchy. vmwbc has one beside the two weightings, `run_scenario(scenario, "strict")` (`vmwbc run NAME --weights strict` on the command line), and this lesson runs the three scenarios of §III with all three, to see on this robot what each kind of priority keeps and what it gives up.
#
# In this notebook you will:
#
# 1. see what a strict hierarchy is, and print the package's default levels;
# 2. run the three scenarios with static weights, variable weights and strict priorities, and
#    read hands, balance and each level's error in one table;
# 3. check the two sentences above against that table;
# 4. draw the workspace violation's three runs and watch them side by side;
# 5. predict, then measure, what a hierarchy with one hand strictly above the other does;
# 6. read, from stored runs, where each kind of priority wins over many goals.

# %%
# %matplotlib inline
import json
from dataclasses import replace
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from vmwbc import (
    Recorder,
    build_stack,
    file_recording,
    load_posture,
    load_robot,
    load_scenario,
    run_scenario,
    scenario_figure,
    show_recordings,
)
from vmwbc.course import grade_prediction
from vmwbc.package_data import data_file
from vmwbc.runs.claims import balanced, reached
from vmwbc.runs.level_errors import LevelErrors
from vmwbc.runs.monitor import MAX_FOOT_TILT_DEG, MAX_WAIST_DROP_M
from vmwbc.runs.stack import ALL_WEIGHTINGS, task_names
from vmwbc.studies.strict_layer import COMPARED, category_shares, compare, layer_figure
from vmwbc.studies.summaries import ZONES_M, share
from vmwbc.views.verdicts import Reasons, Verdicts
from vmwbc.wbc.cascade import StrictWholeBodyQP
from vmwbc.wbc.hierarchy import DEFAULT_LEVELS, SOFTENABLE, Hierarchy
from vmwbc.wbc.tasks.posture import PostureTask

np.set_printoptions(precision=3, suppress=True)
OUT = Path("results")  # beside this notebook (git-ignored), wherever it is run
OUT.mkdir(parents=True, exist_ok=True)
verdicts = Verdicts()   # each sentence's verdict, said under its cell from the runs
reasons = Reasons()     # each explanation, shown only if the runs bear it out

# %% [markdown]
# ## 1. What a strict hierarchy is
#
# **Soft.** Eq. 4 minimises one sum, $\frac{1}{2}\sum_i w_i T_i + w_0 T_0$ ($T_0$: the small regularisation term that makes the solution unique, lesson 03b; it is in every level's cost too), under the hard constraints (the equations of motion, the contacts, the limits: lesson [03a](03a_floating_base_and_contacts.ipynb)). A weight is a price: the QP accepts more error on one task if that buys a larger weighted decrease on another. When a hand and balance conflict, however large the balance task's weight, the minimiser of a weighted sum still gives up a little of balance to bring the hand's error down (a property of any finite weights, not a measurement).
#
# **Strict.** The tasks are put in **levels**, highest first, and solved one level after the other. Level 1 minimises its own tasks' weighted error under the hard constraints. Level 2 minimises its own under the same constraints *and* with the residual vector of each of level 1's tasks kept at the optimum level 1 reached, as more constraints; level 3 keeps both; and so on. No level can buy anything from a level above: no weight would be large enough to price that trade. Inside a level the tasks are weighted as in eq. 4, so a hierarchy of one level holding every task *is* eq. 4: the same cost under the same constraints, by construction (a cell below checks it at one state).
#
# The paper's footnote 1 (§II-A) describes the classic way: "It is also common to resolve this optimization hierarchically in order of task priority, projecting the lower priority tasks into the null space of the higher priority tasks. [4]." vmwbc solves one QP per level instead (a cascade; the paper's ref. [4] is titled "Hierarchical quadratic programming"), so the hard constraints are kept at every level; lesson [07](07_beyond_the_paper.ipynb) compares the projection and the weighting on a small least-squares example. The details: [Conventions](../docs/conventions.md#strict-priorities).
#
# The package's default levels, printed from `vmwbc/wbc/hierarchy.py` (level 0 is always the hard constraints). **CoP** is the centre of pressure, the point of the soles through which the ground pushes back:

# %%
print("level 0: the hard constraints (equations of motion, contacts, friction, torque and joint"
      " limits, the sole CoP limits where a scenario has them)")
for k, (name, kinds) in enumerate(DEFAULT_LEVELS, start=1):
    print(f"level {k}, {name!r}: the tasks of type " + ", ".join(kind.__name__ for kind in kinds))
softened = [kind for _, kinds in DEFAULT_LEVELS for kind in kinds if isinstance(kind, str)]
print(f"constraints a level may hold instead of level 0: {', '.join(SOFTENABLE)}; held by a"
      f" default level: {', '.join(softened) or 'none'}")
print(f"the posture task's weight: {PostureTask.weight:g}")

# %% [markdown]
# A level may also take one of the printed inequality constraints out of level 0: its rows' violation is then minimised in that level instead of forbidden. None of the default levels does (printed). **Sole CoP limits**, where a scenario has them, are hard rows keeping each sole's CoP inside that sole (lesson 03a); the polygon of support, below, is the hull of both soles.
#
# "One level holding every task is eq. 4": the cell below builds the workspace violation's tasks as a run does (`build_stack`, static weights), solves eq. 4 and a strict hierarchy of one level holding every task at the robot's standing state, and compares the torques.

# %%
robot = load_robot()
q0 = robot.standing_configuration(load_posture())
stack = build_stack(load_scenario("workspace_violation"), "static", robot, q0)
soft_qp = stack.controller()
one_level = StrictWholeBodyQP(robot, stack.tasks, stack.settings, hierarchy=Hierarchy.of(
    [("every task", [task.name for task in stack.tasks])]))
standing = soft_qp.dynamics(q0, np.zeros(robot.nv))
tau_soft, tau_one = (qp.solve(standing, 1.0).tau for qp in (soft_qp, one_level))
gap = np.linalg.norm(tau_one - tau_soft) / np.linalg.norm(tau_soft)
print(f"‖τ(one level) − τ(eq. 4)‖ / ‖τ(eq. 4)‖ = {gap:.1e}")
assert gap < 1e-6

# %% [markdown]
# Two of these choices are the package's, not the paper's (which runs no hierarchy):
#
# - **The posture shares the hands' level.** The posture task (a weak pull of every joint towards the standing posture, weight printed above) is, as we read it, what bounds the hands' least-squares optimum along the joints that barely move a hand, such as the wrists when an arm is stretched out of reach (a reading, not shown here). In a level of its own below the hands it could not do that: in the package's measurements, not repeated here, the strict runs with the posture in a level of its own did not end well ([Conventions](../docs/conventions.md#strict-priorities) says how). Section 5 runs a case of the same kind: a hand's level without the posture, above the posture's.
# - **The hands keep their static weights**, $W = I/\beta$, inside their level: a strict run is eq. 4's static run with balance lifted strictly above the rest.
#
# ## 2. Three scenarios, three kinds of priority
#
# Each of the three scenarios of §III (lessons 04, 05, 06) is run with static weights, variable weights (eq. 6) and strict priorities, the default levels above. The balance level holds the package's balance tasks: the paper's waist height, a balancing task on the CoP and, where a scenario asks for it, tasks keeping the chest and the waist **upright** (their axis vertical); some scenarios also have hard sole CoP limits in level 0. Those are the package's choices ([Conventions](../docs/conventions.md#balance)); the cell prints which scenario has which, and the balance tasks' weights.
#
# Every run gets a `LevelErrors` **observer** (an object the run calls after every control step, 5 ms at 200 Hz): at some control steps (how often is printed), it measures each default level's error at the solution the run applied, the norm of the level's tasks' weighted residuals $\lVert W_i^{1/2}(A_i\mathbb{X} - b_i)\rVert$, stacked, where $A_i$, $b_i$ and $W_i$ are task $i$'s matrix, target and weights in its term of eq. 2 (not the $A\mathbb{X} = \mathbf{b}$ of the equations of motion). A strict run reports that same number for each of its levels; a weighted run has no levels, and the observer measures the same quantity on it. Each residual is weighted by the run's own weights: the hands by eq. 6 under variable weights (0 for a hand **deactivated** once it reached its goal, §III-B, as in lesson 05), by $I/\beta$ otherwise, while the balance tasks' weights are the scenario's, whatever the weighting (printed once per scenario). So the balance column compares the three runs like for like; the hands-and-posture column of a variable run is on its own scale. The tasks' errors are accelerations (eq. 2), so a level's error is a weighted acceleration error, 0 only when the level's tasks are met exactly. A strict level is met as well as the levels above it allow, so its error can stay above 0 (the tables below print it).
#
# The workspace violation's three runs are also recorded for the Rerun viewer (section 4; lesson 00 introduced it). The nine runs are full simulations and take a while.

# %%
SCENARIOS = ("constrained_configuration", "workspace_violation", "balance_perturbation")
RECORDED = "workspace_violation"
scenarios = {name: load_scenario(name) for name in SCENARIOS}
for name, scenario in scenarios.items():
    spec = scenario.balance
    print(f"{name}: sole CoP limits in level 0 {spec.cop_limits}; upright tasks "
          f"{spec.torso_weight > 0}; weights: waist height {spec.waist_height_weight:g}, CoP "
          f"{spec.cop_weight:g}" + (f", upright {spec.torso_weight:g}" if spec.torso_weight else ""))
print(f"level errors measured every {LevelErrors().every}th control step; control rate"
      f" {scenarios[RECORDED].control_rate:g} Hz; a fall: a foot tilted more than"
      f" {MAX_FOOT_TILT_DEG:g}° or the waist dropped more than {MAX_WAIST_DROP_M * 100:g} cm")
runs, levels = {}, {}   # by (scenario, weights)
for name, scenario in scenarios.items():
    for weights in ALL_WEIGHTINGS:
        observers = [LevelErrors()]
        if name == RECORDED:
            observers.append(Recorder(file_recording(OUT / f"{name}_{weights}.rrd",
                                                     recording_name=f"{name}_{weights}")))
        runs[name, weights] = run_scenario(scenario, weights, observers=observers)
        levels[name, weights] = observers[0]
strict = runs[RECORDED, "strict"].metrics["hierarchy"]["levels"]
print(f"{RECORDED}'s tasks, {task_names(scenarios[RECORDED])}, in the strict run's levels:")
for name, level in strict.items():
    print(f"  {name!r}: {level['tasks']}")

# %% [markdown]
# The table: how each run ended, each hand's closest approach to its goal (**reached**: within the **goal margin**, 3.0 cm, at some instant, then the time), whether balance was kept, and each level's error, mean (largest) over the measured steps. Under variable weights a hand that reaches is deactivated, as said above.
#
# Balance kept is `claims.balanced`: no fall (a fall is a foot tilted more than 5° or the waist dropped more than 5 cm), and the CoP that the QP commands never left the **polygon of support** (the convex hull of the soles' corners). A run that fell stopped there, so its means are over a shorter run. The cell also checks, on each strict run, that at every step it measured the observer finds the errors the run's levels reported, and prints whether the largest difference is below 1e-12.

# %%
def hands_column(metrics):
    # each hand: closest approach, cm, and when it was reached
    return "; ".join(f"{hand.split('_')[0]} {task['min_goal_distance_m'] * 100:.1f}"
                     + (f" @{task['reached_at_s']:.2f} s" if task["goal_reached"] else "")
                     for hand, task in metrics["tasks"].items())


LEVEL_NAMES = [name for name, _ in DEFAULT_LEVELS]
print(f"{'scenario':26s} {'weights':9s} {'status':10s} {'closest to goal, cm':36s} balanced  "
      + "  ".join(f"{name + ' error':>24s}" for name in LEVEL_NAMES))
for (name, weights), run in runs.items():
    summary = levels[name, weights].summary()
    print(f"{name:26s} {weights:9s} {run.metrics['status']:10s} {hands_column(run.metrics):36s}"
          f" {balanced(run.metrics)!s:9s} " + "  ".join(
              f"{summary[level]['mean_error']:11.2e} ({summary[level]['max_error']:9.2e})"
              for level in LEVEL_NAMES))
gaps = []
for name in SCENARIOS:   # on a strict run the observer measures what each level reported
    reported = {sample.t: [level.error for level in sample.levels]
                for sample in runs[name, "strict"].samples}
    measured = levels[name, "strict"]
    np.testing.assert_allclose(measured.errors, [reported[t] for t in measured.times],
                               rtol=1e-9, atol=1e-12)
    gaps.append(np.abs(np.subtract(measured.errors, [reported[t] for t in measured.times])).max())
# the difference is rounding, its last digits differ from one execution to the next: a bound
print(f"strict runs: the observer against the levels' own errors, largest difference "
      f"{'below' if max(gaps) < 1e-12 else 'NOT below'} 1e-12")

# %% [markdown]
# ## 3. The two sentences, checked
#
# **S1**, §I: "Typically, priorities are used to ensure that safety-critical tasks, such as balancing, remain unperturbed by incompatibilities with uncritical tasks like reaching."
#
# Read on the strict runs: in every scenario the strict run keeps its balance, and its balance level's mean error is below the static run's (the same balance weights, the hands' static weights, only the strictness differs). Where the static run fell, both means are taken over the static run's time only.

# %%
balance_error = {}   # by scenario: (static, strict) mean balance error over the common time
for name in SCENARIOS:
    common = min(runs[name, w].metrics["sim_time_s"] for w in ("static", "strict"))
    balance_error[name] = tuple(levels[name, w].summary(until=common)["balance"]["mean_error"]
                                for w in ("static", "strict"))
    print(f"{name}: over the first {common:.2f} s, mean balance error static"
          f" {balance_error[name][0]:.2e}, strict {balance_error[name][1]:.2e};"
          f" strict run balanced: {balanced(runs[name, 'strict'].metrics)}, variable run"
          f" balanced: {balanced(runs[name, 'variable'].metrics)}")
assert all(balanced(runs[name, "variable"].metrics) for name in SCENARIOS)   # the text below
holds = all(balanced(runs[name, "strict"].metrics) and strict_e < static_e
            for name, (static_e, strict_e) in balance_error.items())
verdicts.say("S1", holds, instead="a strict run loses its balance, or its balance level's error "
             "is not below the static run's.")

# %% [markdown]
# The variable runs keep their balance in these three scenarios too (the table above): here strictness is not what keeps the robot up against variable weights; section 6 counts the cells where one of the two keeps its balance (no fall, commanded CoP inside the support) and the other does not. In the balance perturbation the static run falls and the strict run does not. What the balance level's error did before the fall, in both:

# %%
name = "balance_perturbation"
fall = runs[name, "static"].metrics["sim_time_s"]
peaks = {w: float(levels[name, w].until(fall)[:, 0].max()) for w in ("static", "strict")}
print(f"{name}: static run {runs[name, 'static'].metrics['status']} at {fall:.2f} s; largest"
      f" balance error until then: static {peaks['static']:.2e}, strict {peaks['strict']:.2e}")
reasons.say("stands", "Under static weights the balance level gives way to the right hand's "
            f"wide sweep (lesson 06): its error rises to {peaks['static']:.2e} before the fall "
            f"at {fall:.2f} s (the hand's own error is not shown here). Strictly, the hand's level must keep the balance level at its own "
            f"optimum, and over the same time that error peaks at {peaks['strict']:.2e}. That "
            "this difference, and not something else of the two runs, is what keeps the strict "
            "robot up is not separated here.",
            holds=runs[name, "static"].metrics["status"] == "fell"
            and balanced(runs[name, "strict"].metrics) and peaks["static"] > peaks["strict"])

# %% [markdown]
# **S2**, abstract: "Prioritization techniques can prevent tasks from perturbing one another but often to the detriment of the lower precedence tasks."
#
# The first half is S1. The second is read against the paper's own method: a scenario shows the detriment if the strict run reaches fewer goals than the variable run; "often" is read as in at least two of the three scenarios. The cell also counts against static weights, the comparison S1 used: the detriment S2 names is measured against the paper's variable weights, and the two counts need not agree.

# %%
goals = {}   # by scenario: goals reached, (variable, strict)
for name in SCENARIOS:
    goals[name] = tuple(sum(reached(runs[name, w].metrics, hand)
                            for hand in runs[name, w].metrics["tasks"])
                        for w in ("variable", "strict"))
    print(f"{name}: goals reached, variable {goals[name][0]}, strict {goals[name][1]}, of"
          f" {len(runs[name, 'strict'].metrics['tasks'])}")
fewer = [name for name, (soft, hard) in goals.items() if hard < soft]
verdicts.say("S2", len(fewer) >= 2, instead="the strict runs reach as many goals as the variable "
             "ones in at least two of the three scenarios.")
static_goals = {name: sum(reached(runs[name, "static"].metrics, hand)
                          for hand in runs[name, "static"].metrics["tasks"]) for name in SCENARIOS}
fewer_than_static = [name for name in SCENARIOS if goals[name][1] < static_goals[name]]
print(f"against static weights instead: the strict run reaches fewer goals in "
      f"{len(fewer_than_static)} of {len(SCENARIOS)} scenarios ("
      + ", ".join(f"{name} static {static_goals[name]}, strict {goals[name][1]}"
                  for name in SCENARIOS) + ")")
more_than_static = [name for name in SCENARIOS if goals[name][1] > static_goals[name]]
display(Markdown(
    f"Against variable weights the strict runs reach fewer goals in {len(fewer)} of "
    f"{len(SCENARIOS)} scenarios, against static weights in {len(fewer_than_static)}"
    + (f"; in {', '.join(more_than_static)} the strict run reaches more goals than the static "
       "one" if more_than_static else "")
    + "." + (" The count depends on the weights the strict runs are measured against."
             if len(fewer) != len(fewer_than_static) else "")))

# %% [markdown]
# Where the strict runs miss: how close their hands come, against the balance level's error.

# %%
for name in fewer:
    metrics = runs[name, "strict"].metrics
    summary = levels[name, "strict"].summary()
    worst = max(task["min_goal_distance_m"] for task in metrics["tasks"].values())
    reasons.say(f"detriment in the {name.replace('_', ' ')}",
                f"Strictly, the hands come within {hands_column(metrics)} cm of their goals at "
                f"the closest, {worst * 100:.1f} cm for the farther, more than the "
                f"{scenarios[name].goal_margin * 100:.1f} cm goal margin, while the balance "
                f"level above is met to a mean error of {summary['balance']['mean_error']:.2e}. "
                "Whether the balance level, and which of its demands, holds the hands back is "
                "not separated here.", holds=worst > scenarios[name].goal_margin)

# %% [markdown]
# **The workspace violation, strictly and statically.** Its two hands sit in one level with the same static weight, as in eq. 4's static run, but below balance. Compare the closest approaches:

# %%
name = RECORDED
for weights in ("static", "variable", "strict"):
    print(f"{name}, {weights}: {hands_column(runs[name, weights].metrics)}")
weights_alike = len({spec.beta for spec in scenarios[name].hands}) == 1
both_miss = all(not reached(runs[name, w].metrics, hand)
                for w in ("static", "strict") for hand in runs[name, w].metrics["tasks"])
reasons.say("one level", "In the workspace violation the strict hierarchy, like the static "
            "weights, brings neither hand to its goal. Its two hands share one level with the "
            f"same static weight (β = {scenarios[name].hands[0].beta:g}), as under static "
            "weights, so neither hand's task is raised above the other's; whether that, or the "
            "balance level above, is why they miss is not separated here (section 5 raises one "
            "hand above the other). How close each comes differs between the two runs (printed). Under variable weights, which change "
            "each hand's weight over the run (lesson 05 reads which hand they favour when), "
            "both reach.",
            holds=weights_alike and both_miss and goals[name][0] == 2)

# %% [markdown]
# ## 4. The workspace violation's three runs
#
# The figure of lesson 05 (Fig. 4(c) of the paper), now with a third column: the hand tasks' weights per direction x, y, z (eq. 6), their errors, their distances to goal against the goal margin (a circle where a hand is deactivated). Left hand solid, right hand dashed.

# %%
fig = scenario_figure(scenarios[RECORDED].title,
                      {w: runs[RECORDED, w].samples for w in ALL_WEIGHTINGS},
                      scenarios[RECORDED].goal_margin)
plt.show()

# %% [markdown]
# The three recordings side by side, static, variable and strict, each in a live Rerun viewer (a viewer of recorded runs: the robot in 3D above, the time series below, pick one in the tabs; drag the time cursor to replay). In the viewer, a strict recording also has a "Level errors" view (not in the picture below). Under the viewers, a picture of the same recordings that stays when the notebook is saved.

# %%
# NBVAL_IGNORE_OUTPUT
show_recordings({w: OUT / f"{RECORDED}_{w}.rrd" for w in ALL_WEIGHTINGS})

# %% [markdown]
# ## 5. One hand strictly above the other
#
# A strict hierarchy needs its order decided before the run. Here is one for the workspace violation: the left hand strictly above the right, both below balance. The posture shares the upper hand's level, the first below balance: section 1's reason for putting it beside the hands applies to that level, and the last cell of this section moves it to the lower hand's level instead. Built from the scenario with the hierarchy API:

# %%
violation = scenarios[RECORDED]
left_first = Hierarchy.of([("balance", ["cop", "waist_height"]),
                           ("left hand", ["left_hand", "posture"]),
                           ("right hand", ["right_hand"])])
ordered = replace(violation, hierarchy=tuple((level.name, level.tasks)
                                             for level in left_first.levels))
for k, level in enumerate(left_first.levels, start=1):
    print(f"level {k}, {level.name!r}: {list(level.tasks)}")

# %% [markdown]
# **Predict, then run.** With the left hand strictly above the right in the workspace violation, what happens? Choose one: the left hand reaches its goal and the right does not (`"left"`), both reach (`"both"`), neither reaches (`"neither"`), the right reaches and the left does not (`"right"`). Write your answer before running the next cells.

# %%
prediction = None   # "left", "both", "neither" or "right"

# %% [markdown]
# The run. The cell prints only how the run ended.

# %%
ordered_run = run_scenario(ordered, "strict")
print(f"left hand above the right: {ordered_run.metrics['status']} after"
      f" {ordered_run.metrics['sim_time_s']:.2f} s")

# %%
outcome = {(True, True): "both", (True, False): "left", (False, True): "right",
           (False, False): "neither"}[reached(ordered_run.metrics, "left_hand"),
                                      reached(ordered_run.metrics, "right_hand")]
grade_prediction(
    prediction,
    {"left": "the left hand reaches, the right does not", "both": "both hands reach",
     "neither": "neither hand reaches", "right": "the right hand reaches, the left does not"},
    outcome=outcome,
    why=f"the hands come within {hands_column(ordered_run.metrics)} cm of their goals at the "
        "closest. The cells below compare that with the other runs.")

# %% [markdown]
# What the order did, beside the other runs of the workspace violation, and each level's error from the run's own metrics:

# %%
for weights in ALL_WEIGHTINGS:
    print(f"{weights:27s}: {hands_column(runs[RECORDED, weights].metrics)}")
print(f"{'strict, left above right':27s}: {hands_column(ordered_run.metrics)}")
for name, level in ordered_run.metrics["hierarchy"]["levels"].items():
    print(f"  level {name!r} {level['tasks']}: mean error {level['mean_error']:.2e},"
          f" largest {level['max_error']:.0e}")
left, right = (ordered_run.metrics["tasks"][hand] for hand in ("left_hand", "right_hand"))
shared = runs[RECORDED, "strict"].metrics["tasks"]
verdicts.say("the upper hand wins outright", reached(ordered_run.metrics, "left_hand")
             and not reached(ordered_run.metrics, "right_hand"),
             instead=(f"the left hand, with nothing of the right hand's task above or beside it, "
                      f"comes no closer than {left['min_goal_distance_m'] * 100:.1f} cm (with the "
                      f"hands in one level: {shared['left_hand']['min_goal_distance_m'] * 100:.1f}"
                      f" cm), the right hand {right['min_goal_distance_m'] * 100:.1f} cm."))
if not reached(ordered_run.metrics, "left_hand"):
    display(Markdown("By construction the right hand's level cannot raise the left hand's error; "
                     "that does not bring the upper hand to its goal here. What else holds the left hand "
                     "back (the balance level above it, the posture beside it, the hard "
                     "constraints) is not separated here."))
start = float(ordered_run.hand_series("right_hand", "distance_to_goal")[0])
print(f"the right hand starts {start * 100:.1f} cm from its goal, comes within"
      f" {right['min_goal_distance_m'] * 100:.1f} cm and ends {right['final_goal_distance_m'] * 100:.1f} cm"
      " from it")

# %% [markdown]
# **The posture with the lower hand instead.** The same order, the posture moved to the right hand's level: the left hand's level then holds the left hand alone. This cell shows whether the robot stands, and the left hand's level's largest error (a weighted acceleration error, as in section 2) in both orders. One pair of runs, and the posture changes two levels at once (it leaves the left hand's and joins the right hand's): what the verdict says is only what this pair shows.

# %%
posture_below = Hierarchy.of([("balance", ["cop", "waist_height"]),
                              ("left hand", ["left_hand"]),
                              ("right hand", ["right_hand", "posture"])])
below_run = run_scenario(replace(violation, hierarchy=tuple(
    (level.name, level.tasks) for level in posture_below.levels)), "strict")
print(f"posture with the right hand: {below_run.metrics['status']} after"
      f" {below_run.metrics['sim_time_s']:.2f} s; {hands_column(below_run.metrics)} cm at the"
      " closest")
upper = {label: run.metrics["hierarchy"]["levels"]["left hand"]["max_error"]
         for label, run in (("posture beside it", ordered_run), ("alone", below_run))}
print("the left hand's level, largest error: " + ", ".join(
    f"{label} {error:.0e}" for label, error in upper.items()))
verdicts.say("the posture moved from the upper hand's level to the lower's, the robot falls",
             below_run.metrics["status"] == "fell"
             and ordered_run.metrics["status"] == "completed",
             instead="both orders run to the end, or the one with the posture beside the left "
                     "hand falls.")

# %% [markdown]
# ## 6. Over many goals: the claim maps' strict layer
#
# Three runs per scenario could be lucky. Lesson 07 reads the **claim maps**: 9 × 9 grids of goals, each moved by up to ±4 cm in a plane (x–y: forward and sideways; x–z: forward and up), every cell run with static and with variable weights (`data/claim_maps/map_NAME.json`; this section reads the variable runs). Their **strict layer** runs the same cells with strict priorities, the default levels (`map_NAME_strict.json`, 81 stored runs per map: far too many to run here). Each cell falls in one of four categories by which of its strict and variable runs met the **scenario's goal**: every hand reaches its goal and balance is kept (`vmwbc.studies.strict_layer`). The maps whose strict layer is stored are printed first; [Studies](../docs/studies.md#strict-priorities-on-the-claim-maps) has their tables. Balance alone is counted beside: a run may keep its balance and miss a goal.

# %%
layers = {}   # by claim map: each cell's strict and variable runs, and its category
for entry in sorted(data_file("claim_maps").iterdir(), key=lambda entry: entry.name):
    if entry.name.endswith("_strict.json"):
        name = entry.name.removesuffix("_strict.json")
        soft = json.loads(data_file("claim_maps", f"{name}.json").read_text())["variants"]
        layers[name] = compare(json.loads(entry.read_text())["variants"], soft)
print("strict layers stored:", ", ".join(layers))
kept_only = {weights: 0 for weights in COMPARED}   # cells whose balance only that run kept
for name, cells in layers.items():
    print(f"\n{name}, {len(cells)} cells:")
    for category, by_zone in category_shares(cells).items():
        print(f"  {category:14s} " + ", ".join(f"goals moved ≤ {zone * 100:g} cm on each axis {share(*by_zone[zone])}"
                                             for zone in ZONES_M))
    for weights, other in (COMPARED, COMPARED[::-1]):
        only = sum(balanced(cell["runs"][weights]) and not balanced(cell["runs"][other])
                   for cell in cells)
        kept_only[weights] += only
        print(f"  balance kept by the {weights} run only: {only}")
    (centre,) = [cell for cell in cells if not any(cell["variant"]["goal_offset"])]
    scenario_name = centre["variant"]["scenario"]
    print(f"  the centre (goals not moved), strict: {hands_column(centre['runs']['strict'])}"
          f" (section 2: {hands_column(runs[scenario_name, 'strict'].metrics)})")

# %%
for name, cells in layers.items():
    axes = {"xy": (0, 1), "xz": (0, 2)}[name.rsplit("_", 1)[1]]
    display(layer_figure(f"{name}: strict layer", cells, axes))

# %% [markdown]
# Where each kind of priority wins, over the maps stored (counted from the cells above):

# %%
met_only = {weights: sum(cell["category"] == f"only {weights}" for cells in layers.values()
                         for cell in cells) for weights in COMPARED}
cells_read = sum(len(cells) for cells in layers.values())
distinct = len({(cell["variant"]["scenario"], tuple(cell["variant"]["goal_offset"]))
                for cells in layers.values() for cell in cells})
print(f"{cells_read} cells, {distinct} distinct goals: a goal moved along x alone is a cell of"
      " both its scenario's x-y and x-z maps, and is counted in both")
print(f"{cells_read} cells: the scenario's goal met by the strict run only in {met_only['strict']},"
      f" by the variable run only in {met_only['variable']}; balance kept by the strict run only"
      f" in {kept_only['strict']}, by the variable run only in {kept_only['variable']}")
display(Markdown(
    f"Over these {cells_read} cells, "
    + ("variable weights meet the scenario's goal in more cells where strict priorities do not "
       "than the reverse" if met_only["variable"] > met_only["strict"] else
       "strict priorities meet the scenario's goal in at least as many cells where variable "
       "weights do not as the reverse")
    + ", and "
    + ("strict priorities keep the balance in more cells where variable weights lose it than "
       "the reverse" if kept_only["strict"] > kept_only["variable"] else
       "variable weights keep the balance in at least as many cells where strict priorities "
       "lose it as the reverse")
    + " (the counts printed)."
    + (" These are S2's two halves, over many goals." if met_only["variable"] > met_only["strict"]
       and kept_only["strict"] > kept_only["variable"] else "")
    + "".join(f" In {name}, both meet the scenario's goal in every cell." for name, cells
              in layers.items() if all(cell["category"] == "both meet it" for cell in cells))))

# %% [markdown]
# ## Summary
#
# - A strict hierarchy solves its levels one after the other, each keeping the levels above at their optimum; a weighting (eq. 4) trades every task against every other by price. One level holding every task is eq. 4.
# - The verdicts and explanations above, each computed from the runs of this notebook:

# %%
print(verdicts.summary())
print(reasons.summary())
