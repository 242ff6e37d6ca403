"""Exercise 7: the student's own weights (eqs. 5–6) and task term (eqs. 2–3) drive the iCub.

The answer is the pair ``(weights, term)`` of exercises 2 and 3. The grader first checks each
with its own exercise's grader, then runs the balance perturbation of §III-C with variable
weights twice: once with the library's code and once with the student's, which replace the
library's inside :func:`vmwbc.runs.runner.run_scenario` (``weight_map`` and ``hand_term``). It
compares the two runs' metrics: a correct pair gives the same run, to the numbers' precision.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from vmwbc.course.feedback import Feedback, correct, describe_type, not_solved, not_yet
from vmwbc.course.task_term import grade_task_term
from vmwbc.course.weights import grade_weights
from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import load_scenario

EXERCISE = "Exercise 7"
#: The scenario the student's code drives: one hand task, so eq. 5 normalises it alone.
SCENARIO = "balance_perturbation"
#: How close the student's run must come to the library's: 1 mm, 0.01 s, 0.1°.
TOLERANCES = {"distance_m": 1e-3, "time_s": 1e-2, "tilt_deg": 0.1}

Metrics = dict[str, Any]


def _numbers(run: Metrics) -> str:
    """One run's numbers in words: the hand's closest approach, the balance."""
    hand = run["tasks"]["right_hand"]
    reached = (f"reached its goal at {hand['reached_at_s']:.2f} s" if hand["goal_reached"]
               else "missed its goal")
    balance = run["balance"]
    return (f"{run['status']}, the hand {reached} (closest "
            f"{100 * hand['min_goal_distance_m']:.1f} cm), largest foot tilt "
            f"{balance['max_foot_tilt_deg']:.2f}°")


def _differences(mine: Metrics, reference: Metrics) -> list[str]:
    """Where the student's run differs from the library's beyond :data:`TOLERANCES`."""
    found = []
    if mine["status"] != reference["status"]:
        found.append(f"the run {mine['status']} where the library's {reference['status']}")
    hand, ref = mine["tasks"]["right_hand"], reference["tasks"]["right_hand"]
    if hand["goal_reached"] != ref["goal_reached"] or (
            hand["goal_reached"]
            and abs(hand["reached_at_s"] - ref["reached_at_s"]) > TOLERANCES["time_s"]):
        found.append("the hand reaches its goal at another time")
    if abs(hand["min_goal_distance_m"] - ref["min_goal_distance_m"]) > TOLERANCES["distance_m"]:
        found.append("its closest approach differs by "
                     f"{100 * abs(hand['min_goal_distance_m'] - ref['min_goal_distance_m']):.1f}"
                     " cm")
    tilt, ref_tilt = mine["balance"]["max_foot_tilt_deg"], reference["balance"]["max_foot_tilt_deg"]
    if not math.isclose(tilt, ref_tilt, abs_tol=TOLERANCES["tilt_deg"]):
        found.append(f"the feet tilt up to {tilt:.2f}° where the library's tilt "
                     f"{ref_tilt:.2f}°")
    return found


def grade_closed_loop(answer: Any, recording: Path | str | None = None) -> Feedback:
    """Exercise 7: ``answer = (weights, term)`` drives the balance perturbation like the library.

    Args:
        answer: the student's ``weights(variance, beta, max_scaled_variance)`` and
            ``term(task, state, t)``.
        recording: if given, the ``.rrd`` file the student's run is recorded into.
    """
    if answer is None:
        return not_solved(EXERCISE)
    if not (isinstance(answer, tuple | list) and len(answer) == 2):
        return not_yet(EXERCISE, f"`answer` is {describe_type(answer)}, expected the pair of "
                                 "your functions: answer = (weights, term)")
    for part, name in zip(answer, ("weights", "term"), strict=True):
        if not callable(part):
            return not_yet(EXERCISE, f"the pair's {name} is {describe_type(part)}, expected your "
                                     f"function {name} (write `answer = (weights, term)`, the "
                                     "functions' names without parentheses)")
    weights, term = answer
    verdicts = {"weights (exercise 2)": grade_weights(weights),
                "term (exercise 3)": grade_task_term(term)}
    if not any(verdicts.values()) and grade_weights(term) and grade_task_term(weights):
        return not_yet(EXERCISE, "the pair is the wrong way round: write "
                                 "`answer = (weights, term)`, the weights first")
    for name, verdict in verdicts.items():
        if not verdict.passed:
            return not_yet(EXERCISE, f"first make {name} pass its own grader: "
                                     f"{verdict.message.removeprefix('not yet: ')}")
    scenario = load_scenario(SCENARIO)
    reference = run_scenario(scenario, "variable").metrics
    observers = []
    if recording is not None:
        from vmwbc.views.recorder import Recorder
        from vmwbc.views.sinks import file_recording

        observers.append(Recorder(file_recording(Path(recording),
                                                 recording_name="closed_loop_yours")))
    try:
        mine = run_scenario(scenario, "variable", observers=observers, weight_map=weights,
                            hand_term=term).metrics
    except Exception as error:  # the student's code inside the run: report it, never raise
        return not_yet(EXERCISE, f"the run with your code stopped: {type(error).__name__}: "
                                 f"{error}")
    differences = _differences(mine, reference)
    if differences:
        return not_yet(EXERCISE, f"your run differs from the library's: {'; '.join(differences)}"
                                 f" (yours: {_numbers(mine)}; the library's: "
                                 f"{_numbers(reference)})")
    return correct(EXERCISE, f"your weights and term drive the balance perturbation as the "
                             f"library's do: {_numbers(mine)}")
