"""Build the scenario notebooks (00, 04, 05, 06) from one source, and execute them.

The notebooks run the scenarios of §III in full and check §IV's explanation against the data,
sentence by sentence. Their text never quotes a number from the runs: every number is computed
and printed, so the notebooks stay right when a scenario's waypoints change. Run from the
repository's root::

    .venv/bin/python notebooks/build_scenario_notebooks.py              # all four
    .venv/bin/python notebooks/build_scenario_notebooks.py 04 06        # some of them
    .venv/bin/python notebooks/build_scenario_notebooks.py --no-execute

**Verdicts.** Each sentence of §IV is a :class:`Check`: code that computes ``holds`` from the runs
and prints what it looked at. Where the sentence holds on this robot, the cell asserts it and the
text says so; where it does not, the text says so plainly and the cell asserts ``not holds``, the
printed values showing what happens instead. Which way each sentence goes is only known after the
runs, so executing a notebook writes its verdicts to ``notebooks/results/NN_verdicts.json``
(git-ignored); if they differ from the ones its text was built with (:data:`LAST_VERDICTS`, or
that file from a previous build), the notebook is rebuilt with the new verdicts and executed
again. Paste the verdicts printed at the end into :data:`LAST_VERDICTS` to spare a fresh clone
that second execution.
"""

from __future__ import annotations

import argparse
import json
import os
from dataclasses import dataclass
from pathlib import Path

import nbformat
from nbclient import NotebookClient

HERE = Path(__file__).resolve().parent
VERDICTS_DIR = HERE / "results"
KERNELSPEC = {"display_name": "Python 3", "language": "python", "name": "python3"}
PAPER = '*Lober, Padois, Sigaud (2015), "Variance Modulated Task Prioritization in Whole-Body ' \
    'Control"'

#: The verdicts of the last build (used when ``notebooks/results/NN_verdicts.json`` is absent).
LAST_VERDICTS: dict[str, dict[str, bool]] = {
    "04": {"A1": True, "A2": False, "A3": True, "A4": True, "A5": True, "B1": True,
           "B2": False, "B3": False},
    "05": {"C1": True, "C2": True, "C3": True, "C4": True, "C5": True, "C6": True,
           "C7": True},
    "06": {"D1": True, "D2": False, "D3": True, "D4": True, "D5": True, "D6": True,
           "D7": True, "E1": False, "E2": True},
}


@dataclass(frozen=True)
class Cell:
    """A notebook cell."""

    kind: str
    source: str


@dataclass(frozen=True)
class Check:
    """A sentence of §IV checked against the runs.

    Attributes:
        key: a short id (``A1``…), the key of the verdicts file.
        quote: the paper's sentence (Markdown).
        how: what the cell looks at to judge it (Markdown).
        code: Python that prints what it looked at and sets ``holds``.
        instead: what the printed values show when the sentence does not hold (Markdown).
    """

    key: str
    quote: str
    how: str
    code: str
    instead: str


def md(source: str) -> Cell:
    """A Markdown cell."""
    return Cell("markdown", source.strip())


def code(source: str) -> Cell:
    """A code cell."""
    return Cell("code", source.strip())


def check_cells(check: Check, holds: bool) -> list[Cell]:
    """The text and the code cell of ``check``, written for the verdict ``holds``."""
    if holds:
        verdict = "**On this robot this holds**: the cell asserts it."
    else:
        verdict = ("**On this robot this does not hold.** The cell asserts that it does not, "
                   "and its printed values show what happens instead: " + check.instead.strip())
    text = f"> {check.quote.strip()}\n\n{check.how.strip()}\n\n{verdict}"
    assertion = (f'assert holds, "{check.key}: the paper\'s statement should hold"' if holds
                 else f'assert not holds, "{check.key}: the paper\'s statement now holds"')
    source = f'{check.code.strip()}\nverdict("{check.key}", holds)\n{assertion}'
    return [md(f"**{check.key}**, §IV:\n\n{text}"), code(source)]


# ---------------------------------------------------------------------------------------------
# Cells shared by 04–06
# ---------------------------------------------------------------------------------------------

BASE_IMPORTS = {
    "vmwbc": ["Recorder", "check_claims", "file_recording", "load_robot", "load_scenario",
              "run_scenario", "scenario_figure", "show_recordings"],
}


def setup(stdlib: tuple[str, ...] = (), **imports: str) -> Cell:
    """The first code cell: the imports (vmwbc's by module, e.g. ``runs__claims="reached"``
    for ``vmwbc.runs.claims``), the output folder, the robot."""
    modules = {module: list(names) for module, names in BASE_IMPORTS.items()}
    for module, names in imports.items():
        modules.setdefault(f"vmwbc.{module.replace('__', '.')}", []).extend(names.split())
    lines = ["%matplotlib inline", *sorted(["import json", "from pathlib import Path", *stdlib],
                                           key=lambda line: (
        not line.startswith("import "), line)), "",
             "import matplotlib.pyplot as plt", "import numpy as np", ""]
    for module in sorted(modules):
        names = ", ".join(sorted(set(modules[module]), key=lambda n: (n.upper() != n, n)))
        line = f"from {module} import {names}"
        if len(line) > 100:
            line = f"from {module} import (\n" + "".join(
                f"    {name},\n" for name in names.split(", ")) + ")"
        lines.append(line)
    lines += ["", "np.set_printoptions(precision=3, suppress=True)",
              'OUT = Path("results")  # beside this notebook (git-ignored), wherever it is run',
              "OUT.mkdir(parents=True, exist_ok=True)",
              "robot = load_robot()"]
    return code("\n".join(lines))


HELPERS = code('''
def times(run):
    """The time of every control step of a run, s."""
    return np.array([sample.t for sample in run.samples])


def series(run, name, field):
    """One hand task's `field` (weights, error, distance_to_goal, active…) at every step."""
    return np.array([getattr(sample.hands[name], field) for sample in run.samples])


def index_at(run, t):
    """The control step nearest the time t."""
    return int(np.argmin(np.abs(times(run) - t)))


verdicts = {}


def degrees(value):
    """An angle in degrees, 2 decimals; a joint a hair past its limit shows 0.00, not -0.00."""
    return f"{round(value, 2) + 0.0:.2f}"


def verdict(key, holds):
    """Note and print whether a sentence of §IV holds on this robot."""
    verdicts[key] = bool(holds)
    print(f"{key}: the paper's statement {'holds' if holds else 'does NOT hold'} on this robot")
''')


def load_cells(name: str) -> list[Cell]:
    """Load the scenario, print its tasks and the comments of its file."""
    return [
        code(f'''
scenario = load_scenario("{name}")
print(f"{{scenario.title}}: {{scenario.duration:g}} s at {{scenario.control_rate:g}} Hz,"
      f" goal margin {{scenario.goal_margin * 100:g}} cm")
for spec in scenario.hands:
    print(f"{{spec.name}}: β = {{spec.beta:g}}, waypoint times {{spec.times}} s,"
          f" goal {{spec.goal}} m")
'''),
        md("""
The file's own comments say why the incompatibility occurs with these waypoints (they are
printed from the file, so they follow it when its waypoints change):
"""),
        code('''
header = []
for line in scenario.path.read_text(encoding="utf-8").splitlines():
    if not line.startswith("#"):
        break
    header.append(line[2:])
print("\\n".join(header))
'''),
    ]


RUN = code('''
runs = {}
for weights in ("static", "variable"):
    path = OUT / f"{scenario.name}_{weights}.rrd"
    recorder = Recorder(file_recording(path, recording_name=f"{scenario.name}_{weights}"))
    runs[weights] = run_scenario(scenario, weights, observers=[recorder])
    metrics = runs[weights].metrics
    print(f"{weights}: {metrics['status']} after {metrics['sim_time_s']:.2f} s,"
          f" recording {path}")
    for name, task in metrics["tasks"].items():
        when = f"reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else "missed"
        print(f"  {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm, {when}")
static, variable = runs["static"].metrics, runs["variable"].metrics
''')

RUN_TEXT = """
## 2. The static and the variable run

`run_scenario(scenario, weights)` runs the scenario in full on the simulated iCub (PyBullet,
1 kHz physics), its whole-body QP (eq. 4) solved at the scenario's control rate. The two runs
differ only in the hand tasks' weights: **static** is eq. 6 with the variance forced to zero,
$W = I/\\beta$; **variable** is eq. 6 with the trajectory's variance (eqs. 5–13). A run stops
early if the robot falls (a foot tilted more than 5° or the waist dropped more than 5 cm).

Each run is recorded by a `Recorder` into a Rerun file (`.rrd`) in `results/` beside the
notebook (git-ignored). Both runs take a while: the whole scenario is simulated, step by step.
"""

VIEWER_TEXT = """
## 4. Watch the runs

`show_recordings` shows the two recordings side by side, static on the left and variable on the
right, each in a live Rerun viewer embedded in the notebook: the robot in 3D with its goals,
paths and variance tubes above, the time series below (pick one in the tabs). Drag a viewer's
time cursor to replay its run. The viewer is installed with `rerun-notebook` and served from this
machine: nothing comes from the network.

Under the viewers, a picture of the same recordings, drawn from the files: it stays when the
notebook is saved, where a live viewer does not.
"""

VIEWER = code('''
# NBVAL_IGNORE_OUTPUT
show_recordings({weights: OUT / f"{scenario.name}_{weights}.rrd" for weights in runs})
''')


def summary_cells(number: str, claim_runs: str = "[static, variable]", extra_runs: str = "",
                  ) -> list[Cell]:
    """The closing cells: the claims of the results table, the verdicts, the verdicts file."""
    return [
        md(f"""
## Summary

The claims of the README's results table (`vmwbc.runs.claims`, the same test as `vmwbc reproduce`)
for these runs{extra_runs}, then every sentence checked above. The verdicts are also written to
`results/{number}_verdicts.json` beside it, from which `notebooks/build_scenario_notebooks.py`
writes this notebook's text.
"""),
        code(f'''
(OUT / "{number}_verdicts.json").write_text(json.dumps(verdicts, indent=1) + "\\n")
for claim in check_claims({claim_runs}):
    print(f"{{claim['scenario']}}: {{claim['claim']}}:"
          f" {{'holds' if claim['holds'] else 'does NOT hold'}}")
print()
for key, holds in verdicts.items():
    print(f"{{key}}: {{'holds' if holds else 'does NOT hold'}}")
'''),
    ]


# ---------------------------------------------------------------------------------------------
# 04 — Constrained configuration (§III-A, §IV-A, Fig. 3)
# ---------------------------------------------------------------------------------------------

CC_STATIC = [
    Check("A1", "When the two hand tasks are combined with static weights, [...] the left hand "
          "task achieves its goal location, contrary to the right hand task.",
          "Which hand comes within the goal margin of its goal under static weights?",
          '''
for name, task in static["tasks"].items():
    print(f"static, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm,"
          f" {'reached' if task['goal_reached'] else 'missed'}")
print(f"static run: {static['status']}")
holds = (static["tasks"]["left_hand"]["goal_reached"]
         and not static["tasks"]["right_hand"]["goal_reached"])
''', "which hand reaches and which misses (the results table only claims that at least one "
          "misses, checked in the summary), and whether the run completed."),
    md("""
**Each hand alone.** To see what each hand task asks of the torso by itself, each is run alone
(the same scenario without the other hand, static weights, in full), and the torso yaw is read
from the samples.
"""),
    code('''
k = 7 + robot.joint_names.index("torso_yaw")


def largest_yaw(run):
    """The torso yaw farthest from its start during a run, as a change from the start, °."""
    yaw = np.degrees([sample.q[k] for sample in run.samples])
    return float(yaw[np.argmax(np.abs(yaw - yaw[0]))] - yaw[0])


yaw = {spec.name: largest_yaw(run_scenario(replace(scenario, hands=(spec,)), "static"))
       for spec in scenario.hands}
yaw["both hands"] = largest_yaw(runs["static"])
for name, change in yaw.items():
    print(f"static, {name}: the torso yaw turns by up to {change:+.1f}°")
q_end = runs["static"].samples[-1].q
for name in ("torso_pitch", "torso_roll", "torso_yaw"):
    i = robot.joint_names.index(name)
    low, high = np.degrees([robot.position_lower[i], robot.position_upper[i]])
    print(f"static, both hands, at the end: {name} {np.degrees(q_end[7 + i]):+.1f}°"
          f" (limits {low:+.0f}°, {high:+.0f}°)")
'''),
    Check("A2", "This occurs because individually, the hand tasks require the torso to rotate "
          "left and right; therefore, when they are combined this DoF is constrained between "
          "the two.",
          "Alone, the two hands turn the torso yaw in opposite directions; together, the yaw "
          "stays between the two (within 0.5°).",
          '''
opposite = np.sign(yaw["left_hand"]) == -np.sign(yaw["right_hand"]) != 0
low, high = sorted([yaw["left_hand"], yaw["right_hand"]])
between = low - 0.5 <= yaw["both hands"] <= high + 0.5
print(f"opposite directions alone: {bool(opposite)}, between the two together: {bool(between)}")
if not opposite:
    print("so: the hands alone do not turn the torso opposite ways")
if not between:
    print(f"so: together the yaw ends at {yaw['both hands']:.1f}°, outside [{low:.1f}°, "
          f"{high:.1f}°], beyond what either hand asks for alone")
holds = bool(opposite and between)
''', "the lines starting with 'so:' say which part of the sentence fails, and the torso "
          "joints printed above say where the torso ends, against its limits."),
    Check("A3", "The arm DoF attempt to compensate for this reduction in redundancy by moving to "
          "their limits, and forcing the robot into a constrained configuration. This is shown "
          "in the left arm DoF plots in Fig. 3(c).",
          "`vmwbc.runs.claims.joints_at_limit` lists the left-arm joints of Fig. 3(c) "
          "(`monitor.LEFT_ARM_JOINTS`) that end the static run within `AT_LIMIT_DEG` of "
          "`robot.position_lower` or `robot.position_upper`.",
          '''
for name, joint in static["joints"].items():
    print(f"static, {name}: {degrees(joint['final_limit_distance_deg'])}° from its nearer limit"
          f" at the end")
pinned = joints_at_limit(static)
print(f"within {AT_LIMIT_DEG:g}° of a limit at the end: {pinned}")
holds = bool(pinned)
''', "no left-arm joint ends at its limit."),
    Check("A4", "Consequently, the right hand task is no longer feasible and incurs high task "
          "errors at both the middle and goal waypoints due to its combination with the left "
          "hand task.",
          "The right hand's error $\\|\\varepsilon\\|$ at its middle waypoint's time, and its "
          "distance to goal at the end of the static run, are both judged high if above the "
          "goal margin.",
          '''
run, spec = runs["static"], {s.name: s for s in scenario.hands}["right_hand"]
t_middle = spec.times[-2]
if t_middle <= times(run)[-1]:
    middle = float(np.linalg.norm(series(run, "right_hand", "error")[index_at(run, t_middle)]))
else:
    middle = float("nan")
goal = static["tasks"]["right_hand"]["final_goal_distance_m"]
print(f"static, right hand: error {middle * 100:.1f} cm at its middle waypoint"
      f" (t = {t_middle:g} s), {goal * 100:.1f} cm from its goal at the end"
      f" (t = {times(run)[-1]:.2f} s)")
holds = bool(middle > scenario.goal_margin and goal > scenario.goal_margin)
''', "the right hand is close to its middle waypoint, or to its goal, or both."),
]

CC_VARIABLE = [
    Check("A5", "The waypoints along the trajectory are indicated by the peaks in the task "
          "weight curves in Fig. 3(c).",
          "Under variable weights each hand's weights return to $1/\\beta$ at each of its "
          "waypoint times (zero variance there, eqs. 8 and 6) and are lower in between.",
          '''
run = runs["variable"]
holds = True
for spec in scenario.hands:
    w = series(run, spec.name, "weights")
    reached_times = [float(tw) for tw in spec.times if tw <= times(run)[-1]]
    peaks = [float(w[index_at(run, tw)].min()) for tw in reached_times]
    print(f"variable, {spec.name}: weights at the waypoint times {reached_times}:"
          f" {np.round(peaks, 3)}, lowest {w.min():.3f}")
    holds &= bool(np.allclose(peaks, 1.0 / spec.beta, atol=1e-3) and w.min() < 1.0 / spec.beta)
''', "the weights do not peak at the waypoints."),
    Check("B1", "In Fig. 3(b) the robot has successfully accomplished its tasks through the use "
          "of variable weights.",
          "Both hands come within the goal margin and the robot keeps its balance "
          "(`claims.reached`, `claims.balanced`).",
          '''
for name, task in variable["tasks"].items():
    print(f"variable, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm,"
          f" {'reached' if task['goal_reached'] else 'missed'}")
print(f"variable run: {variable['status']}, balance kept: {balanced(variable)}")
holds = (reached(variable, "left_hand") and reached(variable, "right_hand")
         and balanced(variable))
''', "at least one hand misses, or balance is lost (see the run's status)."),
    Check("B2", "By looking at the left arm DoF plots in Fig. 3(c) we can see that the right hand "
          "task weight increases approximately 0.25s prior to the left hand weight.",
          "The peaks of each hand's weight curve (the instants its smallest weight over x, y, z "
          "is back at $1/\\beta$, after the start), read from the variable run's samples. Take "
          "the right hand's last peak before it reaches its goal (or before the run ends): the "
          "left hand's weight should peak again only after it, the right hand's weight having "
          "increased first, and *approximately 0.25 s* before: we count a lead within a factor "
          "of two of the paper's, from 0.125 s to 0.5 s.",
          '''
run, t = runs["variable"], times(runs["variable"])
peaks = {}
for spec in scenario.hands:
    full = series(run, spec.name, "weights").min(axis=1) >= 1.0 / spec.beta - 1e-3
    starts = np.flatnonzero(full & ~np.r_[True, full[:-1]])   # where a stretch at 1/β begins
    peaks[spec.name] = [float(t[i]) for i in starts]
    print(f"variable, {spec.name}: weight back at 1/β at {np.round(peaks[spec.name], 2)} s")
right = variable["tasks"]["right_hand"]
t_ref = right["reached_at_s"] if right["goal_reached"] else float(t[-1])
before = [p for p in peaks["right_hand"] if p <= t_ref]
holds = bool(before)
if before:
    after = [p for p in peaks["left_hand"] if p > before[-1]]
    lead = (after[0] if after else float(t[-1])) - before[-1]
    print(f"right hand: last peak before {t_ref:.2f} s at {before[-1]:.2f} s; the left hand's"
          f" weight peaks next {lead:.2f} s later" + ("" if after else " or later (the run ends)")
          + " (the paper: ≈ 0.25 s)")
    holds = 0.125 <= lead <= 0.5
''', "the right hand's weight does not rise about 0.25 s before the left's: the printed lead "
       "says by how much it does."),
    Check("B3", "[...] forcing the robot to dedicate more DoF to its execution and causing the "
          "left arm elbow pitch, shoulder pitch and shoulder roll to deviate. These deviations "
          "pull the left arm DoF away from their limit values, freeing these articulations for "
          "the left hand movement when its weight increases.",
          "How far the left-arm joints of the variable run deviate from the static run's (over "
          "the time both runs last), and `claims.joints_move_away`: some joints end at their "
          "limits under static weights, none of those under variable weights.",
          '''
n = min(len(runs["static"].samples), len(runs["variable"].samples))
for name in LEFT_ARM_JOINTS:
    k = 7 + robot.joint_names.index(name)
    q_s = np.array([sample.q[k] for sample in runs["static"].samples[:n]])
    q_v = np.array([sample.q[k] for sample in runs["variable"].samples[:n]])
    print(f"{name}: deviates up to {np.degrees(np.abs(q_v - q_s).max()):.1f}°;"
          f" {degrees(static['joints'][name]['final_limit_distance_deg'])}° (static),"
          f" {degrees(variable['joints'][name]['final_limit_distance_deg'])}° (variable)"
          f" from its limit at the end")
print(f"at a limit at the end: static {joints_at_limit(static)},"
      f" variable {joints_at_limit(variable)}")
holds = joints_move_away(static, variable)
''', "the joints pinned under static weights are pinned under variable weights too, or none "
          "were pinned."),
]

NB04 = [
    md(f"""
# 04 — Constrained configuration: static against variable weights

{PAPER}, §III-A (the scenario), §IV-A (its results) and Fig. 3.*

Two hand tasks, each following a trajectory through a middle waypoint to a goal, stand beside
the waist-height task of §III-A (static weight 1) and the CoP balancing and posture tasks. The
two goals each need the torso turned its own way, so the torso can serve neither, and the arms
run to their limits: a **constrained configuration**
([Conventions](../README.md#designs), design (a)). With static
weights $W = I/\\beta$ one hand misses (§IV-A); with variable weights (eq. 6) the right hand's
weight rises first, the robot gives its DoF to it, and both reach.

In this notebook you will:

1. load the scenario and read, from its file, why the incompatibility occurs;
2. run it in full with static and with variable weights, each recorded for Rerun;
3. draw the figure of Fig. 3(c): weights, errors, distances to goal, left-arm joints;
4. watch both runs in the embedded Rerun viewer;
5. go through §IV-A sentence by sentence, each checked against the data: an `assert` where it
   holds on this robot, and a plain statement of what happens where it does not.
"""),
    setup(("from dataclasses import replace",),
          runs__claims="AT_LIMIT_DEG balanced joints_at_limit joints_move_away reached",
          frames="LEFT_ARM_JOINTS"),
    HELPERS,
    md("""
## 1. The scenario

§III-A: "the left and right hand tasks last 6.4 s and 6.1 s respectively, and are executed with
β = 1.0", through waypoints "at the beginning, middle and end of the movements". The paper does
not publish the waypoints; `data/scenarios/constrained_configuration.toml` holds ours. The first
waypoint is the hand's position when the run starts, so the file lists the middle waypoint and
the goal.
"""),
    *load_cells("constrained_configuration"),
    md(RUN_TEXT),
    RUN,
    md("""
## 3. The figure of Fig. 3(c)

`scenario_figure` draws both runs side by side (static left, variable right), one row per
quantity of Fig. 3(c): the hand tasks' weights per DoF (eq. 6), their errors $\\varepsilon$ per
DoF, their distances to goal against the 3 cm margin, and the left arm's joints against their
limits (dotted). Left hand solid, right hand dashed.
"""),
    code('''
fig = scenario_figure(scenario.title, {w: r.samples for w, r in runs.items()},
                      scenario.goal_margin, robot=robot)
plt.show()
'''),
    md(VIEWER_TEXT),
    VIEWER,
    md("""
## 5. §IV-A, sentence by sentence

### Static weights
"""),
    *CC_STATIC,
    md("### Variable weights"),
    *CC_VARIABLE,
    *summary_cells("04"),
]

# ---------------------------------------------------------------------------------------------
# 05 — Workspace violation (§III-B, §IV-B, Fig. 4)
# ---------------------------------------------------------------------------------------------

WV_STATIC = [
    Check("C1", "Figure 4(a) shows the static execution of the two hand tasks and although the "
          "hands seem to reach their goal positions, close inspection of the distance to goal "
          "plot in 4(c) shows that they never attain the 3.0cm error threshold limit.",
          "Neither hand comes within the goal margin under static weights.",
          '''
for name, task in static["tasks"].items():
    print(f"static, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm,"
          f" {'reached' if task['goal_reached'] else 'missed'}")
holds = not reached(static, "left_hand") and not reached(static, "right_hand")
''', "at least one hand reaches its goal with static weights."),
    Check("C2", "As a result, they rest in a local minimum between their two objectives.",
          "At the end of the static run the hands are at rest (they move less than 5 mm over the "
          "last 0.5 s), outside the goal margin, and each is held back towards the other: its "
          "error along y points away from the other hand, outwards to its own goal.",
          '''
run = runs["static"]
last = times(run) >= times(run)[-1] - 0.5
holds = True
for spec in scenario.hands:
    position = series(run, spec.name, "position")[last]
    moved = float(np.linalg.norm(position[-1] - position[0]))
    e_y = float(series(run, spec.name, "error")[-1, 1])
    outwards = bool(np.sign(e_y) == np.sign(spec.goal[1]))
    distance = static["tasks"][spec.name]["final_goal_distance_m"]
    print(f"static, {spec.name}: moved {moved * 1000:.1f} mm in the last 0.5 s,"
          f" {distance * 100:.1f} cm from its goal, y error {e_y * 100:.1f} cm"
          f" ({'outwards' if outwards else 'inwards'})")
    holds &= moved < 0.005 and distance > scenario.goal_margin and outwards
''', "a hand still moves at the end, has reached, or is not held back towards the other."),
]

WV_VARIABLE = [
    Check("C3", "When variable weights are applied to the simultaneous execution of the two hand "
          "tasks, the robot achieves its right hand goal first, thereby deactivating the right "
          "hand task [...]",
          "The metrics' `deactivated_at_s` (a hand within 3 cm of its goal is deactivated, its "
          "weight set to 0, §III-B); the samples' `hands[...].active` must agree with them.",
          '''
run = runs["variable"]
off = {name: task["deactivated_at_s"] for name, task in variable["tasks"].items()}
for name, t_off in off.items():
    active = series(run, name, "active")
    first_off = float(times(run)[np.argmin(active)]) if not active.all() else None
    # the samples agree: the task is inactive from the control step after its deactivation on
    assert (first_off is None and t_off is None) or np.isclose(
        first_off, t_off + 1 / scenario.control_rate)
    print(f"variable, {name}: " + (f"deactivated at {t_off:.2f} s" if t_off is not None
                                     else "never deactivated"))
order = sorted((t_off, name) for name, t_off in off.items() if t_off is not None)
holds = bool(order) and order[0][1] == "right_hand"
''', "the right hand is not the first to be deactivated (or no hand is)."),
    Check("C4", "[...] and then proceeds to finish the left hand task; this is shown in Fig. "
          "4(b).",
          "`claims.one_then_the_other`: both hands reach, the first deactivated before the second "
          "reaches, balance kept — the right hand first.",
          '''
for name, task in variable["tasks"].items():
    when = f"reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else "missed"
    print(f"variable, {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm, {when}")
right_first = (variable["tasks"]["right_hand"]["deactivated_at_s"] or np.inf) < (
    variable["tasks"]["left_hand"]["reached_at_s"] or np.inf)
holds = one_then_the_other(variable) and balanced(variable) and right_first
''', "the second hand does not reach its goal after the first is deactivated."),
]

WV_WHY = [
    Check("C5", "In both the right and left hand movements, the y directional component develops "
          "large errors near the goal locations. The errors are roughly equivalent (see Fig. "
          "4(c) static task error plot) [...]",
          "At the end of the static run, for each hand, y is the largest component of the error "
          "and exceeds the goal margin; the two hands' y errors are within 25 % of each other.",
          '''
e_end = {spec.name: series(runs["static"], spec.name, "error")[-1] for spec in scenario.hands}
for name, e in e_end.items():
    print(f"static, {name}: error at the end (x, y, z) = {np.round(e * 100, 1)} cm")
e_y = np.abs([e[1] for e in e_end.values()])
largest = all(np.argmax(np.abs(e)) == 1 for e in e_end.values())
holds = bool(largest and e_y.min() > scenario.goal_margin and e_y.min() >= 0.75 * e_y.max())
print(f"ratio of the smaller to the larger y error: {e_y.min() / e_y.max():.2f}")
''', "the y errors are not the largest components, are small, or differ by more than 25 %."),
    Check("C6", "[...] and therefore whichever task has the largest $w_{y_i}$ dominates in the WB "
          "controller output - the right hand task in this case (see Fig. 4(c) hand task weight "
          "plots).",
          "Under variable weights, the mean $w_y$ of each hand over the second before the first "
          "deactivation (or before the last trajectory's end, if none): the right hand's should "
          "be the larger, and the right hand the first deactivated.",
          '''
run, t = runs["variable"], times(runs["variable"])
offs = [task["deactivated_at_s"] for task in variable["tasks"].values()
        if task["deactivated_at_s"] is not None]
t_end = min(offs) if offs else max(spec.times[-1] for spec in scenario.hands)
window = (t > t_end - 1.0) & (t <= t_end)
w_y = {spec.name: float(series(run, spec.name, "weights")[window, 1].mean())
       for spec in scenario.hands}
print(f"mean w_y over ({t_end - 1:.2f} s, {t_end:.2f} s]: "
      + ", ".join(f"{name} {w:.3f}" for name, w in w_y.items()))
first = min(variable["tasks"].items(), key=lambda item: item[1]["deactivated_at_s"] or np.inf)
print(f"first deactivated: {first[0] if first[1]['deactivated_at_s'] is not None else 'none'}")
holds = (w_y["right_hand"] > w_y["left_hand"] and first[0] == "right_hand"
         and first[1]["deactivated_at_s"] is not None)
''', "the hand with the larger $w_y$ is not the right, or does not win (see which is first "
          "deactivated)."),
    Check("C7", "Once the right hand task is deactivated, all conflicts are removed and the left "
          "hand task is able to recuperate its accumulated error and be deactivated as well.",
          "At the right hand's deactivation, the left hand is still outside the goal margin (it "
          "has accumulated error), and it is deactivated later.",
          '''
run = runs["variable"]
t_right = variable["tasks"]["right_hand"]["deactivated_at_s"]
t_left = variable["tasks"]["left_hand"]["deactivated_at_s"]
if t_right is None:
    print("variable: the right hand is never deactivated")
    holds = False
else:
    left_then = float(series(run, "left_hand", "distance_to_goal")[index_at(run, t_right)])
    print(f"variable: at {t_right:.2f} s the left hand is {left_then * 100:.1f} cm from its goal;"
          + (f" it is deactivated at {t_left:.2f} s" if t_left is not None
             else " it is never deactivated"))
    holds = bool(left_then > scenario.goal_margin and t_left is not None and t_left > t_right)
''', "the right hand is never deactivated, or the left hand does not recover its error "
          "afterwards."),
]

NB05 = [
    md(f"""
# 05 — Workspace violation: static against variable weights

{PAPER}, §III-B (the scenario), §IV-B (its results) and Fig. 4.*

Two hand tasks, each through a middle waypoint to a goal, with goals **further apart than the
arms can span** while standing ([Conventions](../README.md#designs), design (b)): both tasks
pull the torso between
them. A hand within 3.0 cm of its goal is **deactivated**, its weight set to 0 ("the object has
been picked", §III-B). With static weights the hands rest between their goals, neither within
3 cm; with variable weights one hand wins, is deactivated, and the other then reaches (§IV-B).

In this notebook you will:

1. load the scenario and read, from its file, why the incompatibility occurs;
2. run it in full with static and with variable weights, each recorded for Rerun;
3. draw the figure of Fig. 4(c): weights, errors, distances to goal (circles where a task is
   deactivated);
4. watch both runs in the embedded Rerun viewer;
5. go through §IV-B sentence by sentence, each checked against the data: an `assert` where it
   holds on this robot, and a plain statement of what happens where it does not.
"""),
    setup(runs__claims="balanced one_then_the_other reached"),
    HELPERS,
    md("""
## 1. The scenario

§III-B: "the left and right hand tasks last 6.3 s and 6.2 s respectively, and are executed with
β = 1.0", through waypoints at the beginning, middle and end; `deactivate_at_goal = true` turns
on the deactivation. The waypoints are ours (`data/scenarios/workspace_violation.toml`), the
first being the hand's position at the start.
"""),
    *load_cells("workspace_violation"),
    md(RUN_TEXT),
    RUN,
    md("""
## 3. The figure of Fig. 4(c)

Both runs side by side (static left, variable right): the hand tasks' weights per DoF, their
errors, their distances to goal against the 3 cm margin — an orange circle marks the instant a
task is deactivated, after which its weight is 0. Left hand solid, right hand dashed.
"""),
    code('''
fig = scenario_figure(scenario.title, {w: r.samples for w, r in runs.items()},
                      scenario.goal_margin)
plt.show()
'''),
    md(VIEWER_TEXT),
    VIEWER,
    md("""
## 5. §IV-B, sentence by sentence

### Static weights
"""),
    *WV_STATIC,
    md("### Variable weights"),
    *WV_VARIABLE,
    md("### Why the right hand wins"),
    *WV_WHY,
    *summary_cells("05"),
]

# ---------------------------------------------------------------------------------------------
# 06 — Balance perturbation (§III-C, §IV-C, Fig. 5)
# ---------------------------------------------------------------------------------------------

BP_STATIC = [
    Check("D1", "Using static weights for the right hand task results in a loss of balance and "
          "ultimately a failure for both tasks; this can be seen in Fig. 5(a).",
          "Under static weights the run ends in a fall (a foot tilted more than 5° or the waist "
          "dropped more than 5 cm) and the hand misses its goal.",
          '''
task = static["tasks"]["right_hand"]
print(f"static: {static['status']} after {static['sim_time_s']:.2f} s, largest foot tilt"
      f" {static['balance']['max_foot_tilt_deg']:.1f}°, hand closest"
      f" {task['min_goal_distance_m'] * 100:.1f} cm to its goal")
holds = static["balance"]["lost"] and not task["goal_reached"]
''', "the robot keeps its balance, or the hand reaches."),
    Check("D2", "We can confirm this loss of balance by observing that the CoP moves outside of "
          "the Polygon of Support, or PoS, in Fig. 5(c).",
          "The CoP judged against the polygon of support is the one the QP commands, the CoP of "
          "its contact wrenches (`vmwbc.runs.monitor`: the measured CoP, a mean of contact points, "
          "can "
          "never leave their hull). The metrics' `min_cop_margin_m` is its smallest signed "
          "distance to the polygon's edges, negative outside.",
          '''
balance = static["balance"]
print(f"static: commanded CoP at least {balance['min_cop_margin_m'] * 100:.1f} cm inside the"
      f" polygon of support; left it: {balance['cop_outside_support']}")
holds = balance["cop_outside_support"]
''', "the net CoP stays inside the polygon, while a foot rolls (D1). The cell after this one "
          "shows where the balance is lost instead: at one sole."),
]

BP_VARIABLE = [
    Check("D4", "In the variable weight case, we can see in Fig. 5(b) that the robot successfully "
          "attains the goal position of the hand task while remaining balanced.",
          "The hand comes within the goal margin, no fall, the commanded CoP never leaves the "
          "polygon of support.",
          '''
task = variable["tasks"]["right_hand"]
print(f"variable: {variable['status']}, hand closest {task['min_goal_distance_m'] * 100:.2f} cm"
      + (f", reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else ", missed"))
holds = reached(variable, "right_hand") and balanced(variable)
''', "the hand misses or the balance is lost."),
    Check("D5", "The task error plot shows that, the right hand task incurs a large amount of "
          "error as in the static case [...]",
          "The largest hand error $\\|\\varepsilon\\|$ of the variable run is at least as large "
          "as the static run's (which ends at its fall).",
          '''
largest = {w: float(np.linalg.norm(series(r, "right_hand", "error"), axis=1).max())
           for w, r in runs.items()}
print("largest hand error: " + ", ".join(f"{w} {e * 100:.1f} cm" for w, e in largest.items()))
holds = largest["variable"] >= largest["static"]
''', "the variable run's error stays smaller than the static run's."),
    Check("D6", "[...] but because this occurs during a period of high variance, this error only "
          "partially perturbs the ZMP balancing.",
          "The sweep's apex (the rightmost point of its reference) is where its variance is "
          "highest: there the y weight should be at its floor, $(1 - 0.99)/\\beta$ (eq. 6 with "
          "the 0.99 clamp), and it is still low when the error is largest.",
          '''
run, t = runs["variable"], times(runs["variable"])
(spec,) = scenario.hands
floor = (1.0 - scenario.max_scaled_variance) / spec.beta
apex = int(np.argmin(series(run, "right_hand", "reference")[:, 1]))
worst = int(np.argmax(np.linalg.norm(series(run, "right_hand", "error"), axis=1)))
w = series(run, "right_hand", "weights")
print(f"apex at {t[apex]:.2f} s: weights (x, y, z) {w[apex]}, floor (1 − 0.99)/β = {floor:.3f}")
print(f"largest error at {t[worst]:.2f} s, y weight then {w[worst, 1]:.4f}"
      f" (static: 1/β = {1 / spec.beta:.1f})")
holds = bool(np.isclose(w[apex, 1], floor, rtol=0.05) and w[worst, 1] < 0.1 / spec.beta)
''', "the y weight is not at its floor at the apex, or not low when the error is largest."),
    Check("D7", "The CoP is deviated somewhat from its goal location in order to compensate for "
          "some of the right hand error but it remains safely within the PoS as shown in Fig. "
          "5(c).",
          "The commanded CoP moves from its initial position (by more than 1 mm), less than "
          "under static weights, and stays inside the polygon of support.",
          '''
moved = {}
for w, r in runs.items():
    cop = np.array([sample.commanded_cop for sample in r.samples])
    moved[w] = float(np.nanmax(np.linalg.norm(cop - cop[0], axis=1)))
print("largest CoP displacement: " + ", ".join(f"{w} {m * 100:.2f} cm" for w, m in moved.items()))
print(f"variable: commanded CoP at least {variable['balance']['min_cop_margin_m'] * 100:.1f} cm"
      f" inside the polygon of support")
holds = bool(0.001 < moved["variable"] < moved["static"]
             and not variable["balance"]["cop_outside_support"])
''', "the CoP does not move, moves more than under static weights, or leaves the polygon."),
]

BP_LIMITS = [
    Check("E1", "[with hard sole CoP limits] Using static weights for the right hand task results "
          "in a loss of balance and ultimately a failure for both tasks [...]",
          "The claim of the results table for §IV-C's static run: balance lost or the CoP out "
          "of the polygon, and the hand misses.",
          '''
for w, m in limits.items():
    task = m["tasks"]["right_hand"]
    print(f"hard CoP limits, {w}: {m['status']}, largest foot tilt"
          f" {m['balance']['max_foot_tilt_deg']:.2f}°, hand closest"
          f" {task['min_goal_distance_m'] * 100:.2f} cm"
          + (f", reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else ""))
holds = not balanced(limits["static"]) and not reached(limits["static"], "right_hand")
''', "with the sole CoP held inside each sole by the QP, the static run keeps its balance (and "
          "see whether its hand reaches): the failure of §IV-C needs balance to be a task."),
    Check("E2", "[with hard sole CoP limits] In the variable weight case [...] the robot "
          "successfully attains the goal position of the hand task while remaining balanced.",
          "As D4, with the hard limits.",
          '''
holds = reached(limits["variable"], "right_hand") and balanced(limits["variable"])
print(f"hard CoP limits, variable: reached {reached(limits['variable'], 'right_hand')},"
      f" balanced {balanced(limits['variable'])}")
''', "the hand misses or the balance is lost with the hard limits."),
]

SOLE_COP = code('''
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
''')

SOLE_COP_RUN = code('''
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
''')

NB06 = [
    md(f"""
# 06 — Balance perturbation: static against variable weights

{PAPER}, §III-C (the scenario), §IV-C (its results) and Fig. 5.*

One right hand task sweeps wide to the right and back in front of the chest, with no middle
waypoint, beside **CoP (ZMP) balancing** at weight 1. The hand has $\\beta = 10$: with static
weights $W = I/10$, balancing is ten times as important. Yet the sweep's apex is out of reach,
the hand's error grows there, and its PD term asks for accelerations that tip the robot over
(§IV-C). With variable weights the apex is where the variance is highest, the weight drops to
$(1 - 0.99)/\\beta$, the hand lags instead of dragging the body, and it reaches its goal once the
variance returns to zero.

Balancing is a *task* here ([Conventions](../README.md#balance)) (weight 1), not a constraint:
hard sole CoP limits would
let no soft task tip the robot in the model. Both are reported here: the scenario as designed,
then `balance_perturbation_cop_limits` with the hard limits.

In this notebook you will:

1. load the scenario and read, from its file, why the sweep perturbs the balance;
2. run it in full with static and with variable weights, each recorded for Rerun;
3. draw the figure of Fig. 5(c): weights, errors, distance to goal, CoP against the polygon of
   support;
4. watch both runs in the embedded Rerun viewer;
5. go through §IV-C sentence by sentence, each checked against the data: an `assert` where it
   holds on this robot, and a plain statement of what happens where it does not;
6. run the same sweep with hard CoP limits and compare.
"""),
    setup(runs__claims="balanced reached", frames="SOLES", model__support="polygon_margin",
          views__recording="sole_contact_arrows"),
    HELPERS,
    md("""
## 1. The scenario

§III-C: "the right hand follows a sweeping trajectory from the hand's starting waypoint to its
end waypoint - no intermediary waypoints are considered [...] The right hand task lasts 8.6 s and
is executed with β = 10.0." A single segment between two waypoints would be a straight line; the
sweep is bent by a control point (`via`), which the path does not pass, so the variance of the
GP (zero at the two waypoints) peaks mid-sweep.
"""),
    *load_cells("balance_perturbation"),
    md(RUN_TEXT),
    RUN,
    md("""
## 3. The figure of Fig. 5(c)

Both runs side by side (static left, variable right): the hand task's weights per DoF, its
errors, its distance to goal, and in the last row the commanded CoP (red, the CoP of the QP's
contact wrenches) and the measured CoP (blue) against the polygon of support (grey).
"""),
    code('''
fig = scenario_figure(scenario.title, {w: r.samples for w, r in runs.items()},
                      scenario.goal_margin, cop=True)
plt.show()
'''),
    md(VIEWER_TEXT),
    VIEWER,
    md("""
## 5. §IV-C, sentence by sentence

### Static weights
"""),
    *BP_STATIC,
    md("""
**Where the balance is lost.** The net CoP averages the two feet. Balancing is a task on that
net CoP, with no per-sole limit, so the QP may ask one sole for a CoP on or beyond its own edge
— which the ground cannot supply: that foot rolls. The observer below (a `RunObserver`, as the
`Recorder` is) computes each sole's commanded CoP with `recording.sole_contact_arrows` and its
distance to that sole's edges; the static run is run once more to collect them.
"""),
    SOLE_COP,
    SOLE_COP_RUN,
    Check(
        "D3", "Despite the ZMP balancing being 10x more important than the right hand task, it "
        "still fails because the accumulated error at the apex of the sweeping movement "
        "generates large enough accelerations in the y direction to perturb the ZMP balancing.",
        "The static hand weights are $1/\\beta$ against the balancing's 1, and when the static "
        "run ends (its fall) the hand's error is above the goal margin with y its largest "
        "component.",
        '''
(spec,) = scenario.hands
print(f"static hand weight 1/β = {1 / spec.beta:.1f}, CoP balancing weight"
      f" {scenario.balance.cop_weight:.1f}")
e = series(runs["static"], "right_hand", "error")[-1]
print(f"static, at {times(runs['static'])[-1]:.2f} s: hand error (x, y, z) ="
      f" {np.round(e * 100, 1)} cm")
holds = bool(scenario.balance.cop_weight / (1 / spec.beta) == 10
             and np.argmax(np.abs(e)) == 1 and np.linalg.norm(e) > scenario.goal_margin)
''', "the error is small or not mainly along y when the robot falls."),
    md("### Variable weights"),
    *BP_VARIABLE,
    md("""
## 6. With hard sole CoP limits

`balance_perturbation_cop_limits` is the same sweep with each sole's CoP held inside the sole by
the QP (a hard constraint, `cop_limits = true`). It is judged by the same claims. Both runs again,
in full (not recorded):
"""),
    code('''
variant = load_scenario("balance_perturbation_cop_limits")
limits = {w: run_scenario(variant, w).metrics for w in ("static", "variable")}
'''),
    *BP_LIMITS,
    *summary_cells("06", "[static, variable, *limits.values()]",
                   ", and for the variant with hard CoP limits"),
]

# ---------------------------------------------------------------------------------------------
# 00 — Quick start
# ---------------------------------------------------------------------------------------------

NB00 = [
    md(f"""
# 00 — Quick start: run a scenario, open its recording, read the results

{PAPER}, §III (the scenarios) and §IV (their results).*

`vmwbc` simulates the iCub in PyBullet under a whole-body QP (eq. 4) whose hand tasks are
weighted by the variance of their trajectories (eqs. 5–13). The paper's three scenarios are files
in `data/scenarios/`; each runs with **static** weights ($W = I/\\beta$) and with **variable**
weights (eq. 6), and §IV compares the two.

In this notebook you will:

1. run one scenario — the workspace violation of §III-B, with variable weights — from Python;
2. read its metrics, the numbers §IV judges a run by;
3. find its Rerun recording, open it outside Jupyter, and watch it here;
4. read the results table, and see how `vmwbc reproduce` writes it for all the scenarios.

The notebooks 04–06 then take each scenario in turn, static against variable.
"""),
    code('''
import os
import subprocess
import sys
from pathlib import Path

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

OUT = Path("results")  # beside this notebook (git-ignored), wherever it is run
print("scenarios:", ", ".join(known_scenarios()))
'''),
    md("""
## 1. Run a scenario

`load_scenario(name)` reads and checks `data/scenarios/NAME.toml`: the hand tasks (waypoints,
times, β, gains), the balance tasks, the goal margin of 3 cm, and whether a hand is deactivated
at its goal (here it is: "the object has been picked", §III-B).

`run_scenario(scenario, weights, observers=[...])` runs it in full and returns a `RunResult`:
`.metrics` (a dict, the JSON of `vmwbc run --json`), `.samples` (one `StepSample` per control
step: hand positions, weights, errors, CoP…) and `.events` (deactivations, falls, the end). An
observer follows the run step by step: the `Recorder` writes everything into a Rerun recording.
"""),
    code('''
scenario = load_scenario("workspace_violation")
path = OUT / "quickstart_workspace_violation_variable.rrd"
recorder = Recorder(file_recording(path, recording_name="workspace_violation_variable"))
result = run_scenario(scenario, "variable", observers=[recorder])
print(f"{scenario.title}, variable weights: {result.metrics['status']},"
      f" {len(result.samples)} control steps")
for event in result.events:
    print(f"  {event.t:.2f} s ({event.severity}): {event.text}")
assert path.is_file() and recorder.finished
'''),
    md("""
## 2. Its metrics

Per hand task: whether it came within the goal margin (`goal_reached`, when: `reached_at_s`,
and `deactivated_at_s`), its closest and final distances to goal; the balance (`lost` if a foot
tilted more than 5° or the waist dropped more than 5 cm; whether the CoP commanded by the QP left
the polygon of support); the left-arm joints' distances to their limits (Fig. 3(c)); the QP's
failures. The cell prints them in words (the JSON of `vmwbc run --json` holds the same keys, and
timings, which depend on the machine). A joint's distance to its limit can be a hair below zero:
the QP bounds the joints' accelerations so that they stop at their limits within a short horizon,
and a joint driven hard against its limit may end a few hundredths of a degree past it.
"""),
    code('''
metrics = result.metrics
for name, task in metrics["tasks"].items():
    when = f"reached at {task['reached_at_s']:.2f} s" if task["goal_reached"] else "not reached"
    deactivated = task["deactivated_at_s"]
    print(f"{name}: {when}, closest {100 * task['min_goal_distance_m']:.1f} cm, final "
          f"{100 * task['final_goal_distance_m']:.1f} cm"
          + (f", deactivated at {deactivated:.2f} s" if deactivated is not None else ""))
balance = metrics["balance"]
print(f"balance: {'lost' if balance['lost'] else 'kept'}; commanded CoP left the support: "
      f"{balance['cop_outside_support']}; largest foot tilt {balance['max_foot_tilt_deg']:.2f}°; "
      f"smallest CoP margin {100 * balance['min_cop_margin_m']:.1f} cm")
for joint, distance in metrics["joints"].items():
    print(f"{joint}: closest to a limit {distance['min_limit_distance_deg']:.2f}°, at the end "
          f"{distance['final_limit_distance_deg']:.2f}°")
print(f"QP: {metrics['qp']['failures']} failures in {metrics['qp']['steps']} steps")
print("keys of the JSON:", ", ".join(metrics))
'''),
    md("""
## 3. Its recording

The recording is a file, `results/quickstart_workspace_violation_variable.rrd` beside this
notebook. Outside Jupyter, open it with the Rerun viewer installed in `.venv/` (from the
repository's root):

```bash
.venv/bin/rerun notebooks/results/quickstart_workspace_violation_variable.rrd
.venv/bin/rerun --serve-web --bind 127.0.0.1 \\
    notebooks/results/quickstart_workspace_violation_variable.rrd
```

The first opens a window; the second serves the viewer on this machine, to open in a browser at
the address it prints (useful on a machine without a display). The same run from the command
line, recording included, is `vmwbc run workspace_violation --weights variable --rrd FILE`:
"""),
    code('''
print("recording:", path)
help_text = subprocess.run([Path(sys.executable).parent / "vmwbc", "run", "--help"],
                           capture_output=True, text=True, check=True,
                           env={**os.environ, "COLUMNS": "100"}).stdout   # a fixed width
print(help_text)
'''),
    md("""
In Jupyter, `show_recordings(path)` embeds the viewer, with the recording sent through the
notebook's connection; the viewer is installed with `rerun-notebook` and served from this
machine, so nothing comes from the network. The layout is that of Fig. 3(c): the robot in 3D with
its goals, paths and variance tubes beside the time series of the weights, errors, distances to
goal, left-arm joints and CoP. Drag the time cursor to replay the run. Under the viewer, a picture
of the same recording, drawn from the file: it stays when the notebook is saved, where a live
viewer does not.
"""),
    code('''
# NBVAL_IGNORE_OUTPUT
show_recordings(path)
'''),
    md("""
## 4. The results table

§IV compares a static and a variable run of each scenario. `vmwbc.runs.claims` holds its claims,
each
a sentence of §IV and a test of the two runs' metrics; `check_claims(runs)` says which hold and
`results_table(runs, claims)` writes them as Markdown. With this single run there is no pair to
judge yet, so the table has only the run's line: closest distance to goal per hand (with when it
was reached), the largest foot tilt, whether the commanded CoP left the support, QP failures.
"""),
    code('''
claims = check_claims([result.metrics])
assert claims == []   # the claims compare a static and a variable run
print(results_table([result.metrics], claims))
'''),
    md("""
`vmwbc reproduce` does the whole job: the four scenarios (the three of §III and the balance
perturbation with hard CoP limits), each run static and variable, eight runs on two processes,
and writes into `results/` (git-ignored; `--out DIR` to change):

- `SCENARIO_WEIGHTS.json` and `SCENARIO_WEIGHTS.rrd`: each run's metrics and recording;
- `SCENARIO.png`: each scenario's figure in the layout of Figs. 3(c)–5(c);
- `fig1_variance_and_weights.png`: Fig. 1;
- `results.md`: the claims table, each claim marked holds or **no**, and the runs' table.

```bash
.venv/bin/vmwbc reproduce             # or: python3 bootstrap.py reproduce
```

The table it writes is the same call as above, on all eight runs:
`results_table(runs, check_claims(runs))`. Here it is for one scenario, built from a static run
beside the variable one above (the static run takes as long):
"""),
    code('''
static = run_scenario(scenario, "static").metrics
runs = [static, result.metrics]
table = results_table(runs, check_claims(runs))
(OUT / "quickstart_results.md").write_text(table)
print(table)
'''),
    md("""
Each line of the first table is a claim of §IV, marked **no** where it does not hold on this
robot; notebook 05 goes through this scenario's claims sentence by sentence, 04 and 06 through
the others'.

**Next:** `01_gaussian_process_variance` for the method from its first equation, or
`04_constrained_configuration` for the first scenario.
"""),
]

NOTEBOOKS: dict[str, tuple[str, list]] = {
    "00": ("00_quickstart", NB00),
    "04": ("04_constrained_configuration", NB04),
    "05": ("05_workspace_violation", NB05),
    "06": ("06_balance_perturbation", NB06),
}


def cells_for(items: list, verdicts: dict[str, bool]) -> list[Cell]:
    """The cells of a notebook, each :class:`Check` written for its verdict."""
    cells: list[Cell] = []
    for item in items:
        if isinstance(item, Check):
            cells += check_cells(item, verdicts.get(item.key, True))
        else:
            cells.append(item)
    return cells


def notebook(cells: list[Cell]) -> nbformat.NotebookNode:
    """A notebook of ``cells``, with stable cell ids."""
    nb = nbformat.v4.new_notebook()
    nb.metadata = {"kernelspec": dict(KERNELSPEC), "language_info": {"name": "python"}}
    for i, cell in enumerate(cells):
        make = nbformat.v4.new_markdown_cell if cell.kind == "markdown" else \
            nbformat.v4.new_code_cell
        nb.cells.append(make(cell.source, id=f"cell-{i:02d}"))
    return nb


def execute(nb: nbformat.NotebookNode, allow_errors: bool) -> None:
    """Run ``nb`` in place, from the notebooks' folder."""
    NotebookClient(nb, timeout=1800, kernel_name="python3", record_timing=False,
                   allow_errors=allow_errors, store_widget_state=False,
                   resources={"metadata": {"path": str(HERE)}}).execute()


WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def drop_live_widgets(nb: nbformat.NotebookNode) -> None:
    """Remove the outputs that only a running kernel can show (the live viewers' widgets).

    Stored, they would read "Error displaying widget: model not found" in JupyterLab and nothing
    on a web page; the picture that ``show_recordings`` leaves under them stays.
    """
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = [output for output in cell.outputs
                            if WIDGET_VIEW not in output.get("data", {})]


def errors(nb: nbformat.NotebookNode) -> list[str]:
    """The error outputs of an executed notebook, as one line each."""
    return [f"{output.ename}: {output.evalue}" for cell in nb.cells if cell.cell_type == "code"
            for output in cell.outputs if output.output_type == "error"]


def expected_verdicts(number: str) -> dict[str, bool]:
    """The verdicts of the last execution, or :data:`LAST_VERDICTS`."""
    path = VERDICTS_DIR / f"{number}_verdicts.json"
    if path.is_file():
        return json.loads(path.read_text())
    return dict(LAST_VERDICTS.get(number, {}))


def build(number: str, run: bool = True) -> dict[str, bool]:
    """Write notebook ``number``, executed (twice if its verdicts changed); its verdicts."""
    name, items = NOTEBOOKS[number]
    target = HERE / f"{name}.ipynb"
    verdicts = expected_verdicts(number)
    nb = notebook(cells_for(items, verdicts))
    if run:
        execute(nb, allow_errors=True)
        found = expected_verdicts(number)
        if found != verdicts:
            print(f"{name}: verdicts changed, rebuilding the text: {found}")
            nb = notebook(cells_for(items, found))
            execute(nb, allow_errors=True)
            verdicts = found
        problems = errors(nb)
        if problems:
            nbformat.write(nb, target)
            raise SystemExit(f"{name}: errors in the executed notebook:\n" + "\n".join(problems))
        drop_live_widgets(nb)
    nbformat.write(nb, target)
    print(f"wrote notebooks/{target.name}" + (" (executed)" if run else ""))
    return verdicts


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("numbers", nargs="*", metavar="NN",
                        help=f"which notebooks, of {', '.join(NOTEBOOKS)} (default: all)")
    parser.add_argument("--no-execute", action="store_true",
                        help="write the notebooks without running them")
    args = parser.parse_args()
    unknown = sorted(set(args.numbers) - set(NOTEBOOKS))
    if unknown:
        parser.error(f"unknown notebooks {unknown}, expected some of {', '.join(NOTEBOOKS)}")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    for number in args.numbers or list(NOTEBOOKS):
        found = build(number, run=not args.no_execute)
        if found:
            print(f'    "{number}": {found!r},')
