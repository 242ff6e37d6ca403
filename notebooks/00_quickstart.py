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
# # 00 — Quick start: run a scenario, open its recording, read the results
#
# *Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body Control", §III (the scenarios) and §IV (their results).*
#
# `vmwbc` simulates the iCub in PyBullet under a whole-body QP (eq. 4: a quadratic program, a
# weighted least-squares problem under constraints, solved at every control step for the joint
# accelerations, contact forces and torques; lesson 03b) whose hand tasks are weighted by the
# variance of their trajectories (eqs. 5–13): a hand's weight is **variable**, low where its
# trajectory may vary (between its waypoints), full at the waypoints. The paper's three scenarios
# are files in `data/scenarios/`; each runs with **static** weights ($W = I/\beta$, $\beta$ a
# task's maximum weight factor: its weight is at most $1/\beta$; lesson 02) and with variable
# weights (eq. 6), and §IV compares the two.
#
# In this notebook you will:
#
# 1. run one scenario — the workspace violation of §III-B, with variable weights — from Python;
# 2. read its metrics, the numbers §IV judges a run by;
# 3. find its Rerun recording, open it outside Jupyter, and watch it here;
# 4. read the results table, and see how `vmwbc reproduce` writes it for all the scenarios.
#
# The notebooks 04–06 then take each scenario in turn, static against variable.

# %%
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from vmwbc import (
    Recorder,
    check_claims,
    file_recording,
    known_scenarios,
    load_scenario,
    results_table,
    run_scenario,
    show_recordings,
)
from vmwbc.runs.monitor import MAX_FOOT_TILT_DEG, MAX_WAIST_DROP_M
from vmwbc.views.verdicts import Reasons

OUT = Path("results")  # beside this notebook (git-ignored), wherever it is run
reasons = Reasons()     # each explanation, shown only if the run bears it out
print("scenarios:", ", ".join(known_scenarios()))

# %% [markdown]
# Besides the three of §III (`constrained_configuration`, `workspace_violation`,
# `balance_perturbation`), the list has the balance perturbation with hard CoP limits (the CoP, centre of
# pressure, is the point of the ground through which the contact forces act) and the two
# `conflict_*` cases of lesson 07: a workspace conflict in which both hands get the same variable
# weights, so neither can give way to the other (the package's case, after §V's "our method will
# not work"), and the same conflict with the hands' timings staggered (lesson 07 shows what each
# does). Last, `constrained_configuration_demonstrated` is the constrained configuration with its
# weights taken from recorded demonstrations instead of the Gaussian process (lesson 01, section 8).

# %% [markdown]
# ## 1. Run a scenario
#
# `load_scenario(name)` reads and checks `data/scenarios/NAME.toml`: the hand tasks (waypoints,
# times, β, gains), the balance tasks, the goal margin of 3 cm, and whether a hand is deactivated
# at its goal (here it is: "the object has been picked", §III-B).
#
# `run_scenario(scenario, weights, observers=[...])` runs it in full and returns a `RunResult`:
# `.metrics` (a dict, the JSON of `vmwbc run --json`), `.samples` (one `StepSample` per control
# step: hand positions, weights, errors, CoP…) and `.events` (deactivations, falls, the end). An
# observer follows the run step by step: the `Recorder` writes everything into a Rerun recording.

# %%
scenario = load_scenario("workspace_violation")
path = OUT / "quickstart_workspace_violation_variable.rrd"
recorder = Recorder(file_recording(path, recording_name="workspace_violation_variable"))
result = run_scenario(scenario, "variable", observers=[recorder])
print(f"{scenario.title}, variable weights: {result.metrics['status']},"
      f" {len(result.samples)} control steps")
for event in result.events:
    print(f"  {event.t:.2f} s ({event.severity}): {event.text}")
assert path.is_file() and recorder.finished

# %% [markdown]
# ## 2. Its metrics
#
# Per hand task: whether it came within the goal margin (`goal_reached`, when: `reached_at_s`,
# and `deactivated_at_s`), its closest and final distances to goal; the balance (`lost` if a foot
# tilted or the waist dropped more than the thresholds printed below; whether the CoP commanded by the QP
# left the polygon of support, the region the soles cover, and the smallest CoP margin, how
# close that CoP came to the polygon's edge over the run; lesson 03a defines both); the left-arm
# joints' distances to their limits (Fig. 4(c)), the smallest over the run and the last; the QP's
# failures. The cell prints them in words (the JSON of `vmwbc run --json` holds the same keys, and
# timings, which depend on the machine). A joint's distance to its limit can be a hair below zero:
# the QP bounds the joints' accelerations so that they stop at their limits within a short horizon
# (lesson 03a), yet a joint driven hard against its limit can still overshoot it by a few
# hundredths of a degree during the run (a negative closest distance, printed below).

# %%
metrics = result.metrics
for name, task in metrics["tasks"].items():
    when = f"reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else "not reached"
    deactivated = task["deactivated_at_s"]
    print(f"{name}: {when}, closest {100 * task['min_goal_distance_m']:.1f} cm, final "
          f"{100 * task['final_goal_distance_m']:.1f} cm"
          + (f", deactivated at {deactivated:.2f} s" if deactivated is not None else ""))
balance = metrics["balance"]
print(f"a fall: a foot tilted more than {MAX_FOOT_TILT_DEG:g}° or the waist dropped more than"
      f" {MAX_WAIST_DROP_M * 100:g} cm")
print(f"balance: {'lost' if balance['lost'] else 'kept'}; commanded CoP left the support: "
      f"{balance['cop_outside_support']}; largest foot tilt {balance['max_foot_tilt_deg']:.2f}°; "
      f"smallest CoP margin {100 * balance['min_cop_margin_m']:.1f} cm")
for joint, distance in metrics["joints"].items():
    print(f"{joint}: closest to a limit {distance['min_limit_distance_deg']:.3f}°, at the end"
          f" {distance['final_limit_distance_deg']:.2f}°")
print(f"QP: {metrics['qp']['failures']} failures in {metrics['qp']['steps']} steps")
print("keys of the JSON:", ", ".join(metrics))
off = {name: task for name, task in metrics["tasks"].items() if task["deactivated_at_s"] is not None}
positions = {name: result.hand_series(name, "position") for name in off}
back = {name: float(np.linalg.norm(p[-1] - p[0])) for name, p in positions.items()}
reasons.say("drift", "A hand that reaches is then deactivated, its weight set to 0 (the object has "
            "been picked, §III-B; [lesson 05](05_workspace_violation.ipynb) shows why it "
            "matters): no task holds it at its goal any more, so its final distance says where "
            "it went afterwards, not whether it reached. Here each hand ends back near where it "
            "started: "
            + ", ".join(f"{name} {100 * off[name]['final_goal_distance_m']:.1f} cm from its goal,"
                        f" {100 * back[name]:.1f} cm from its start" for name in off)
            + ". The tasks left acting on the arm include the weak posture task, a pull of every "
            "joint towards the standing posture (lesson 03b); that it is what brings the arm back "
            "is not separated here.",
            holds=bool(off) and all(task["deactivated_at_s"] == task["reached_at_s"]
                                    and task["final_goal_distance_m"] > scenario.goal_margin
                                    and back[name] < task["final_goal_distance_m"] / 2
                                    for name, task in off.items()))
closest = {joint: d["min_limit_distance_deg"] for joint, d in metrics["joints"].items()}
at_limit = [joint for joint, d in closest.items() if d < 1.0]
kept_off = [joint for joint, d in closest.items() if d >= 1.0]
past = [joint for joint in at_limit if closest[joint] < 0]
reasons.say("limits", f"{len(at_limit)} of the {len(closest)} left-arm joints ("
            + ", ".join(f"`{joint}`" for joint in at_limit) + ") came to their limits"
            + (f", {len(past)} of them a hair past it, at most {-min(closest.values()):.3f}°"
               if past else "") + "; "
            + ", ".join(f"`{joint}` stayed at least {closest[joint]:.3f}° from its own"
                        for joint in kept_off) + " all along.",
            holds=bool(at_limit) and bool(kept_off) and min(closest.values()) > -0.1)

# %% [markdown]
# ## 3. Its recording
#
# The recording is a file, `results/quickstart_workspace_violation_variable.rrd` beside this
# notebook. Outside Jupyter, open it with the Rerun viewer installed with vmwbc, from a terminal
# in this notebook's folder (in a clone, `source .venv/bin/activate` first):
#
# ```bash
# rerun results/quickstart_workspace_violation_variable.rrd
# rerun --serve-web --bind 127.0.0.1 results/quickstart_workspace_violation_variable.rrd
# ```
#
# The first opens a window; the second serves the viewer on this machine, to open in a browser at
# the address it prints (useful on a machine without a display). The same run from the command
# line, recording included, is `vmwbc run workspace_violation --weights variable --rrd FILE`:

# %%
print("recording:", path)
help_text = subprocess.run([Path(sys.executable).parent / "vmwbc", "run", "--help"],
                           capture_output=True, text=True, check=True,
                           env={**os.environ, "COLUMNS": "100"}).stdout   # a fixed width
print(help_text)

# %% [markdown]
# In Jupyter, `show_recordings({"variable": path})` embeds the viewer (titled "variable"), with
# the recording sent through the notebook's connection; the viewer is installed with `rerun-notebook` and served from this
# machine, so nothing comes from the network. The live viewer (it runs only in a live session,
# not in this saved notebook) has the layout of Figs. 3(c)–5(c): the robot in 3D with its goals, paths
# and variance tubes (around each desired path, ellipsoids of radii one standard deviation per
# coordinate, lesson 01) beside the time series of the weights,
# errors, distances to goal, left-arm joints and CoP; drag the time cursor to replay the run. A
# saved notebook keeps no live viewer: what it keeps is the picture under it, drawn from the file,
# which shows less: the hands seen from in front of the robot (y to the robot's left, z up), with
# their desired paths, waypoints, goals and the paths they took, and below it each hand's task
# weights over the run, one line per coordinate x, y, z of the hand (why a coordinate along which
# the hand's path hardly spreads keeps a weight near 1 is lesson 02's).

# %%
# NBVAL_IGNORE_OUTPUT
show_recordings({"variable": path})

# %% [markdown]
# ## 4. The results table
#
# §IV compares a static and a variable run of each scenario. `vmwbc.runs.claims` holds its claims,
# each
# a sentence of §IV and a test of the two runs' metrics; `check_claims(runs)` says which hold and
# `results_table(runs, claims)` writes them as Markdown. With this single run there is no pair to
# judge yet: the claims table is printed with its header only, and the runs' table has only the
# run's line: closest distance to goal per hand (with when it was reached), the largest foot tilt,
# whether the commanded CoP left the support, QP failures.

# %%
claims = check_claims([result.metrics])
assert claims == []   # the claims compare a static and a variable run
print(results_table([result.metrics], claims))

# %% [markdown]
# `vmwbc reproduce` does the whole job: the four scenarios (the three of §III and the balance
# perturbation with hard CoP limits), each run static, variable and, beyond the paper, with
# strict priorities (the tasks in ranked levels, each level solved exactly before the next, in
# [lesson 08](08_strict_or_soft.ipynb); twelve runs), and writes into `results/` (git-ignored; `--out DIR` to
# change):
#
# - `SCENARIO_WEIGHTS.json` and `SCENARIO_WEIGHTS.rrd` (WEIGHTS static, variable or strict):
#   each run's metrics and recording;
# - `SCENARIO.png`: each scenario's figure in the layout of Figs. 3(c)–5(c);
# - `fig1_variance_and_weights.png`: Fig. 1;
# - `results.md`: the claims table, each claim marked yes or **no**, the runs' table, and
#   what the strict runs measured.
#
# ```bash
# vmwbc reproduce        # in a clone: python3 bootstrap.py reproduce
# ```
#
# The table it writes is the same call as above, on all twelve runs:
# `results_table(runs, check_claims(runs))`. Here it is for one scenario, built from a static run
# beside the variable one above:

# %%
static = run_scenario(scenario, "static").metrics
runs = [static, result.metrics]
table = results_table(runs, check_claims(runs))
(OUT / "quickstart_results.md").write_text(table)
print(table)
tilts = {run["weights"]: run["balance"]["max_foot_tilt_deg"] for run in runs}
print("largest foot tilt: " + ", ".join(f"{w} {tilt:.2f}°" for w, tilt in tilts.items())
      + f"; a fall is declared beyond {MAX_FOOT_TILT_DEG:.0f}°")
assert max(tilts.values()) < MAX_FOOT_TILT_DEG / 10

# %% [markdown]
# The variable run's feet tilt more than the static run's, but both stay below a tenth of the
# tilt that counts as a fall. Each line of the first table is a claim of §IV, marked **no** where it does not hold on this
# robot; notebook 05 goes through this scenario's claims sentence by sentence, 04 and 06 through
# the others'.
#
# **Next:** `01_gaussian_process_variance` for the method from its first equation, or
# `04_constrained_configuration` for the first scenario.
