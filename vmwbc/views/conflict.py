"""Why one hand wins the workspace violation's conflict (§IV-B), read from its weights.

Under variable weights the two hands of §III-B both want the torso along y, and the hand that is
deactivated first wins. The hand tasks' weights are functions of time fixed before the run (eqs.
5-13), so what each hand weighs while they fight is computed here from the scenario's hand
tasks, as :func:`~vmwbc.runs.stack.hand_tasks` builds them for the run, and set beside the run's
deactivation times. :func:`conflict_reason` writes the explanation from these quantities, with
whether they bear it out, for :meth:`~vmwbc.views.verdicts.Reasons.say`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from vmwbc.model.robot import Robot
from vmwbc.runs.scenario import Scenario
from vmwbc.runs.stack import hand_tasks


@dataclass(frozen=True)
class Conflict:
    """What each hand weighs along y from its goal's time to the first deactivation.

    Attributes:
        first: the hand deactivated first (the winner); ``other`` the other hand.
        start: the later of the hands' middle-waypoint times, s (where both are at their goals
            in the file's design); ``stop`` the first deactivation, s.
        mean_y: each hand's mean y weight over (start, stop], at the control instants (eq. 6).
        rises: each hand's first instant in (start, stop] at which its y weight rises, or None.
        largest_variance: each hand's largest variance over its path, m² (eq. 5's normaliser is
            the larger of the two when the scenario shares it).
        ends: each hand's trajectory end time, s.
    """

    first: str
    other: str
    start: float
    stop: float
    mean_y: dict[str, float]
    rises: dict[str, float | None]
    largest_variance: dict[str, float]
    ends: dict[str, float]


def read_conflict(scenario: Scenario, robot: Robot, q0: np.ndarray,
                  tasks: Mapping[str, Mapping[str, Any]]) -> Conflict | None:
    """The conflict of ``scenario``'s two hands under variable weights, or None if no hand is
    deactivated.

    Args:
        scenario: a scenario with two hand tasks, such as ``workspace_violation``.
        robot, q0: the robot and its initial configuration, from which the paths start.
        tasks: the variable run's metrics per hand (``metrics["tasks"]``), for
            ``deactivated_at_s``.
    """
    off = {name: task["deactivated_at_s"] for name, task in tasks.items()
           if task["deactivated_at_s"] is not None}
    if not off:
        return None
    first = min(off, key=off.get)
    (other,) = (spec.name for spec in scenario.hands if spec.name != first)
    start = max(float(spec.times[-2]) for spec in scenario.hands)
    stop = float(off[first])
    step = 1.0 / scenario.control_rate   # the instants at which the run weighs its tasks
    t = np.arange(round(start / step) + 1, round(stop / step) + 1) * step
    mean_y, rises, largest, ends = {}, {}, {}, {}
    for task in hand_tasks(scenario, robot, q0, "variable"):
        w_y = np.array([task.weighting(s)[1] for s in t])
        rising = np.flatnonzero(np.diff(w_y) > 0)
        mean_y[task.name] = float(w_y.mean()) if len(t) else float("nan")
        rises[task.name] = float(t[rising[0] + 1]) if len(rising) else None
        largest[task.name] = float(task.trajectory.max_variance)
        ends[task.name] = float(task.trajectory.end_time)
    return Conflict(first, other, start, stop, mean_y, rises, largest, ends)


def hand(name: str) -> str:
    """``left_hand`` as "left hand"."""
    return name.replace("_", " ")


def conflict_reason(conflict: Conflict | None, shared_normalizer: bool) -> tuple[str, bool]:
    """The explanation of which hand wins, and whether ``conflict``'s quantities bear it out.

    The explanation: the winner is *not* the hand whose trajectory ends first (it is deactivated
    well before its trajectory ends); it is the hand with the larger y weight over the conflict,
    because eq. 5's normaliser, shared by both hands (vmwbc's convention, as the authors' code
    did), is set by the *other* hand's larger variance.
    """
    if conflict is None:
        return "no hand is deactivated, so no hand wins the conflict.", False
    c, first, other = conflict, conflict.first, conflict.other
    rising = {name: t for name, t in c.rises.items() if t is not None}
    rise = (f"the {hand(min(rising, key=rising.get))}'s y weight is the first to rise, at "
            f"{min(rising.values()):.2f} s" if rising else "neither hand's y weight rises")
    sentence = (
        f"The {hand(first)} wins, and not because its trajectory ends first: the "
        f"{hand(first)}'s ends at {c.ends[first]:g} s, the {hand(other)}'s at "
        f"{c.ends[other]:g} s, and the {hand(first)} is deactivated at {c.stop:.2f} s, "
        f"{c.ends[first] - c.stop:.2f} s before its own end. Between the goals' time "
        f"({c.start:g} s) and that deactivation {rise}. Eq. 5 divides a trajectory's variance "
        f"by its maximum; vmwbc, as the authors' code did, takes one maximum for both hands "
        f"([one normaliser](../docs/conventions.md#one-normaliser)), here set by the "
        f"{hand(other)}'s path (largest variance "
        f"{c.largest_variance[other]:.2e} m² against {c.largest_variance[first]:.2e} m²), so the "
        f"{hand(other)}'s weight falls lower: over the conflict, {c.start:g} s to {c.stop:.2f} s, "
        f"the mean y weights are {hand(first)} {c.mean_y[first]:.3f} against {hand(other)} "
        f"{c.mean_y[other]:.3f}. The {hand(first)} dominates along y, reaches its goal and is "
        f"deactivated; the {hand(other)} is then the only hand task left.")
    holds = (shared_normalizer and c.stop < c.ends[first]
             and c.mean_y[first] > c.mean_y[other]
             and c.largest_variance[other] > c.largest_variance[first])
    return sentence, holds
