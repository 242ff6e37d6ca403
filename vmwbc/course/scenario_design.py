"""Exercise 5: design a scenario where static weights fail and variable weights succeed.

The student's answer is the text of a scenario file (the TOML of ``data/scenarios/``). The grader
writes it to a temporary file, reads it with :func:`vmwbc.runs.scenario.load_scenario` (so a bad
value is reported as the scenario loader words it), refuses runs longer than
:data:`MAX_DURATION`, then runs it with static and with variable weights and judges both with
the checks of :mod:`vmwbc.runs.claims`: a run *succeeds* when every hand reaches its goal after
its trajectory has started and balance is kept (no fall, the CoP never left the support). The
paper's settings (:data:`PAPER_SETTINGS`) are fixed: a design that changes the goal margin, the
clamp or the control rate is refused before it runs.

Whatever the verdict, once both runs are made its message gives the numbers of both (each hand's
closest approach and when, its peak task error, the largest foot tilt, the smallest CoP margin,
a fall and when), and a notebook shows it with
:func:`~vmwbc.views.figures.static_vs_variable_figure` of the two runs below it, so that the
student sees what to change in the next try.
"""

from __future__ import annotations

import io
import re
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from vmwbc.course.feedback import Feedback, correct, describe_type, not_solved, not_yet
from vmwbc.runs.claims import balanced, reached
from vmwbc.runs.monitor import RunSeries
from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import Scenario, ScenarioError, load_scenario
from vmwbc.views.figures import static_vs_variable_figure

EXERCISE = "Exercise 5"
#: The longest run the grader accepts, simulated seconds: it runs each design twice.
MAX_DURATION = 8.0
#: The shortest reach a design may ask of a hand, m: its goal at least this far from where the
#: hand starts, so that the exercise's reach is one (a goal within the goal margin of the start
#: counts as reached at once, and one a little farther asks for little motion).
MIN_REACH = 0.10
#: The paper's settings (§III), which a design must keep: the 3.0 cm goal margin, the 0.99
#: clamp of eq. 6, and the control rate the scenarios were designed at.
PAPER_SETTINGS = {"goal_margin": 0.03, "max_scaled_variance": 0.99, "control_rate": 200.0}

#: The exercise's starting point: a plain reach beside CoP balancing, which both weightings
#: succeed at.
TEMPLATE = '''\
name = "my_scenario"
title = "A right-hand reach beside CoP balancing"
control_rate = 200.0          # Hz; the physics runs at 1 kHz
goal_margin = 0.03            # m: a goal is reached within 3 cm
max_scaled_variance = 0.99    # the clamp of eq. 6
deactivate_at_goal = false
shared_normalizer = false
extra_time = 0.5              # s after the longest trajectory

[balance]
waist_height_weight = 1.0
cop_weight = 1.0              # CoP (ZMP) balancing, a task of weight 1
cop_limits = false            # balance is a task, not a hard constraint: the robot can fall
posture_kp = 10.0

[tasks.right_hand]
times = [0.0, 2.0]                  # from the hand's initial position, in 2 s...
waypoints = [[0.30, -0.02, 0.65]]   # ...to this goal, in front of the chest (world axes, m)
beta = 10.0                         # balance 10 times more important than the hand
kp = 40.0
kd = 12.6
'''

#: The keys a table of a scenario may leave out, by the table's place ('tasks.*.': any hand):
#: the loader's 'unknown key' message lists only the keys it has read, so a missing optional key
#: such as ``via``, which the handout recommends, would not be named there.
OPTIONAL_KEYS = {"": ("claims",), "balance.": ("torso_weight",),
                 "tasks.*.": ("alpha_l", "profile", "via")}
UNKNOWN_KEY = re.compile(r"(?P<table>(?:\w+\.)*)(?P<key>\w+): got an unknown key, expected only "
                         r"(?P<keys>.*)$")

Metrics = dict[str, Any]


def every_accepted_key(message: str) -> str:
    """The loader's 'unknown key' ``message`` with every key its table accepts, the optional
    ones too (marked so); any other message as it is."""
    found = UNKNOWN_KEY.search(message)
    if found is None:
        return message
    table = found["table"]
    place = "tasks.*." if table.startswith("tasks.") and table.count(".") == 2 else table
    read = [key for key in found["keys"].split(", ") if key != "no keys"]
    optional = [key for key in OPTIONAL_KEYS.get(place, ()) if key not in read]
    keys = sorted([*read, *(f"{key} (optional)" for key in optional)])
    return (f"{message[:found.start()]}{table}{found['key']}: got an unknown key, expected one of "
            f"{', '.join(keys)}")


@dataclass(frozen=True)
class Run:
    """One run as the grader judges and shows it: its metrics (reached, balance kept) and its
    series over time (when the closest approach came, the peak task error, the figure)."""

    metrics: Metrics
    series: RunSeries


Runner = Callable[[Scenario, str], Run]


def simulate(scenario: Scenario, weights: str) -> Run:
    """One run of ``scenario`` with ``weights`` ('static' or 'variable') on the simulated iCub."""
    result = run_scenario(scenario, weights)
    return Run(result.metrics, RunSeries.from_samples(result.samples))


@dataclass(frozen=True, repr=False)
class ScenarioFeedback(Feedback):
    """A verdict on a scenario with the two runs it was judged on. A notebook shows the verdict,
    then :func:`~vmwbc.views.figures.static_vs_variable_figure` of the runs."""

    runs: dict[str, Run] = field(compare=False, kw_only=True)

    def _ipython_display_(self) -> None:
        from IPython.display import Image, display

        display({"text/markdown": self._repr_markdown_(), "text/plain": str(self)}, raw=True)
        figure = static_vs_variable_figure({weights: run.series
                                            for weights, run in self.runs.items()},
                                           PAPER_SETTINGS["goal_margin"])
        png = io.BytesIO()
        figure.savefig(png, format="png", dpi=90)
        plt.close(figure)
        display(Image(data=png.getvalue(), format="png"))


def reached_after_start(run: Metrics, hand: str) -> bool:
    """The hand came within the goal margin after its trajectory started: a goal that is
    already reached at the first control step is where the hand began, not a reach."""
    return reached(run, hand) and run["tasks"][hand]["reached_at_s"] > 0.0


def succeeded(run: Metrics) -> bool:
    """Every hand reached its goal after starting, and balance was kept."""
    return all(reached_after_start(run, hand) for hand in run["tasks"]) and balanced(run)


def what_failed(run: Metrics) -> str:
    """Why a run did not succeed, in words: the hands that missed their goal, a lost balance
    (the tasks conflicted enough to topple it)."""
    reasons = [f"the {hand.split('_')[0]} hand did not reach its goal"
               for hand in run["tasks"] if not reached_after_start(run, hand)]
    if not balanced(run):
        reasons.append("the tasks conflict enough to cost it its balance")
    return " and ".join(reasons)


def summary(run: Run) -> str:
    """One run in words and numbers: for each hand whether it reached its goal, its closest
    approach and when, its peak task error ‖ε‖ and when; then the balance."""
    metrics, series = run.metrics, run.series
    parts = []
    for hand, task in metrics["tasks"].items():
        side = hand.split("_")[0]
        closest = int(np.argmin(series.distance_to_goal[hand]))
        peak = int(np.argmax(series.task_error[hand]))
        numbers = (f"closest {100 * task['min_goal_distance_m']:.1f} cm at "
                   f"{series.t[closest]:.1f} s, peak task error "
                   f"{100 * series.task_error[hand][peak]:.1f} cm at {series.t[peak]:.1f} s")
        if reached_after_start(metrics, hand):
            parts.append(f"{side} hand reached its goal at {task['reached_at_s']:.1f} s "
                         f"({numbers})")
        elif task["goal_reached"]:
            parts.append(f"{side} hand was within the margin of its goal from the start "
                         f"({numbers}): a goal must be somewhere to go")
        else:
            parts.append(f"{side} hand missed its goal ({numbers})")
    balance = metrics["balance"]
    numbers = (f"largest foot tilt {balance['max_foot_tilt_deg']:.1f}°, smallest CoP margin "
               f"{100 * balance['min_cop_margin_m']:.1f} cm")
    if balance["lost"]:
        parts.append(f"balance lost: the robot fell at {metrics['sim_time_s']:.1f} s ({numbers})")
    elif balance["cop_outside_support"]:
        parts.append(f"balance lost: the CoP left the polygon of support ({numbers})")
    else:
        parts.append(f"balance kept ({numbers})")
    return "; ".join(parts)


def both_runs(verdict: Feedback, runs: dict[str, Run]) -> ScenarioFeedback:
    """``verdict`` with both runs' numbers under it, and the runs to draw."""
    lines = "\n".join(f"- {weights} weights: {summary(run)}" for weights, run in runs.items())
    return ScenarioFeedback(verdict.passed, f"{verdict.message}\n\n{lines}", verdict.exercise,
                            runs=runs)


def grade_scenario(answer: Any, run: Runner = simulate) -> Feedback:
    """Exercise 5: ``answer`` is a scenario's TOML text; static must fail and variable succeed.

    Args:
        answer: the text of the scenario file.
        run: how a run is made, ``run(scenario, weights) -> Run``; the default simulates it
            (tests pass a stand-in).
    """
    if answer is None:
        return not_solved(EXERCISE)
    if not isinstance(answer, str):
        return not_yet(EXERCISE, f"`answer` is {describe_type(answer)}, expected the text of a "
                                 "scenario file as a string (a TOML document in triple quotes)")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "your_scenario.toml"
        path.write_text(answer, encoding="utf-8")
        try:
            scenario = load_scenario(str(path))
        except ScenarioError as error:
            text = every_accepted_key(str(error).replace(str(path), "your scenario"))
            return not_yet(EXERCISE, f"the scenario cannot be read — {text}")
    for key, value in PAPER_SETTINGS.items():
        if getattr(scenario, key) != value:
            return not_yet(EXERCISE, f"{key} is {getattr(scenario, key):g}: keep the paper's "
                                     f"{key} = {value:g} (§III) — the design must make the "
                                     "tasks conflict, not change how a run is judged")
    if scenario.duration > MAX_DURATION:
        return not_yet(EXERCISE, f"the scenario lasts {scenario.duration:g} s (its longest "
                                 f"trajectory plus extra_time), keep it ≤ {MAX_DURATION:g} s so "
                                 "that it runs quickly: shorten the times or extra_time")
    runs = {}
    for weights in ("static", "variable"):
        try:
            runs[weights] = run(scenario, weights)
        except Exception as error:  # a run that cannot even start says so, it does not raise
            return not_yet(EXERCISE, f"the {weights} run failed: {type(error).__name__}: "
                                     f"{error}")
        if not len(runs[weights].series.t):
            return not_yet(EXERCISE, f"the scenario lasts {scenario.duration:g} s, shorter than "
                                     f"one control step ({1 / scenario.control_rate:g} s): "
                                     "nothing was run")
    static, variable = (runs[weights].metrics for weights in ("static", "variable"))
    start = {hand: float(distance[0])
             for hand, distance in runs["variable"].series.distance_to_goal.items()}
    near = [hand for hand, distance in start.items() if distance < MIN_REACH]
    if near:
        hand = near[0]
        verdict = not_yet(EXERCISE, f"the {hand.split('_')[0]} hand's goal is "
                                    f"{100 * start[hand]:.1f} cm from the start: keep every goal "
                                    f"at least {100 * MIN_REACH:g} cm from where its hand starts,"
                                    " so that the hand has somewhere to go")
    elif succeeded(static) and not succeeded(variable):
        verdict = not_yet(EXERCISE, f"static weights succeed but variable weights fail "
                                    f"({what_failed(variable)}): the design shows the opposite "
                                    "of the paper's claim — static must fail and variable "
                                    "succeed")
    elif succeeded(static):
        verdict = not_yet(EXERCISE, "static weights already succeed: the tasks do not conflict "
                                    "— make the path between the waypoints demand what the "
                                    "robot cannot give")
    elif not succeeded(variable):
        verdict = not_yet(EXERCISE, "static weights fail, but variable weights fail too: the "
                                    "goals and the waypoints themselves must stay reachable, "
                                    "only the path between them may be hard")
    else:
        verdict = correct(EXERCISE, "static weights fail; variable weights succeed")
    return both_runs(verdict, runs)
