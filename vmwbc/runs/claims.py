"""The paper's claims (§IV), each checked against the metrics of a static and a variable run.

Each claim is a sentence of §IV and a test of the two runs' metrics (the JSON of
``vmwbc run --json``). :func:`check_claims` says which hold, and :func:`results_table` writes
them, with the runs' figures, as the Markdown table of the README. The paper makes no claim on
strict priorities: of strict runs the table says only what they measured
(:func:`strict_table`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

Metrics = dict[str, Any]

#: A joint "sits at its limit" when it is within this of it, degrees. Joint-limit constraints stop
#: the joints a little short of the limit (the bound acts within a horizon), so exactly zero is
#: never reached; 1° is far below the deviations of Fig. 3(c).
AT_LIMIT_DEG = 1.0


@dataclass(frozen=True)
class Claim:
    """A sentence of §IV and the test of a static and a variable run that checks it."""

    scenario: str
    text: str
    test: Callable[[Metrics, Metrics], bool]


def reached(run: Metrics, hand: str) -> bool:
    """The hand came within the goal margin of its goal during the run."""
    return bool(run["tasks"][hand]["goal_reached"])


def balanced(run: Metrics) -> bool:
    """No fall and the commanded CoP never left the polygon of support."""
    return not run["balance"]["lost"] and not run["balance"]["cop_outside_support"]


def outcome(run: Metrics) -> str:
    """How a run went, in a few words: fell; or balanced (or the CoP left the support), and
    reached or which hands missed."""
    if run["balance"]["lost"]:
        return "fell"
    balance = "CoP left support" if run["balance"]["cop_outside_support"] else "balanced"
    missed = [hand.split("_")[0] for hand, task in run["tasks"].items()
              if not task["goal_reached"]]
    if not missed:
        return f"{balance}, reached"
    return f"{balance}, missed " + (" and ".join(missed) if len(missed) < len(run["tasks"])
                                    else "all" if len(missed) > 1 else missed[0])


def joints_at_limit(run: Metrics) -> list[str]:
    """The watched joints within :data:`AT_LIMIT_DEG` of a limit at the end of the run."""
    return [name for name, joint in run["joints"].items()
            if joint["final_limit_distance_deg"] <= AT_LIMIT_DEG]


def joints_move_away(static: Metrics, variable: Metrics) -> bool:
    """Some joints end at their limits under static weights, none of them under variable."""
    pinned = joints_at_limit(static)
    return bool(pinned) and not set(pinned) & set(joints_at_limit(variable))


def one_then_the_other(run: Metrics) -> bool:
    """Both hands reach their goals, the first is deactivated before the second reaches."""
    hands = sorted(run["tasks"].values(), key=lambda task: task["reached_at_s"] or float("inf"))
    first, second = hands
    return (first["goal_reached"] and second["goal_reached"]
            and first["deactivated_at_s"] is not None
            and first["deactivated_at_s"] < second["reached_at_s"])


CLAIMS = (
    Claim("constrained_configuration", "static: at least one hand misses its goal",
          lambda s, v: not (reached(s, "left_hand") and reached(s, "right_hand"))),
    Claim("constrained_configuration", "variable: both hands reach their goals, balance kept",
          lambda s, v: reached(v, "left_hand") and reached(v, "right_hand") and balanced(v)),
    Claim("constrained_configuration",
          "the left-arm joints at their limits under static weights move away under variable",
          joints_move_away),
    Claim("workspace_violation", "static: neither hand reaches its goal",
          lambda s, v: not reached(s, "left_hand") and not reached(s, "right_hand")),
    Claim("workspace_violation",
          "variable: one hand reaches and is deactivated, then the other reaches too",
          lambda s, v: one_then_the_other(v) and balanced(v)),
    Claim("balance_perturbation",
          "static: balance is lost or the CoP leaves the polygon of support, the hand misses",
          lambda s, v: not balanced(s) and not reached(s, "right_hand")),
    Claim("balance_perturbation", "variable: the hand reaches its goal and balance is kept",
          lambda s, v: reached(v, "right_hand") and balanced(v)),
)


def check_claims(runs: Sequence[Metrics]) -> list[dict[str, object]]:
    """Each claim of every scenario run both ways, with whether it holds.

    A scenario is judged by the claims of the paper's scenario named in its runs' ``claims``
    (its own name for the three of §III).
    """
    by_key = {(run["scenario"], run["weights"]): run for run in runs}
    scenarios = dict.fromkeys(run["scenario"] for run in runs)
    judged_by = {run["scenario"]: run.get("claims", run["scenario"]) for run in runs}
    return [
        {"scenario": scenario, "claim": claim.text,
         "holds": claim.test(by_key[scenario, "static"], by_key[scenario, "variable"])}
        for scenario in scenarios
        if (scenario, "static") in by_key and (scenario, "variable") in by_key
        for claim in CLAIMS if claim.scenario == judged_by[scenario]
    ]


def _distances(run: Metrics) -> str:
    return ", ".join(
        f"{hand.split('_')[0]} {task['min_goal_distance_m'] * 100:.1f}"
        + (f" @{task['reached_at_s']:.2f} s" if task["goal_reached"] else "")
        for hand, task in run["tasks"].items())


def results_table(runs: Sequence[Metrics], claims: Sequence[dict[str, object]]) -> str:
    """The claims and the runs as Markdown."""
    lines = ["| Scenario | Claim (§IV) | Holds |", "|---|---|---|"]
    lines += [f"| {c['scenario']} | {c['claim']} | {'yes' if c['holds'] else '**no**'} |"
              for c in claims]
    lines += ["", "| Scenario | Weights | Status | Closest to goal, cm (reached at) | "
              "Max foot tilt, ° | Commanded CoP left the support | QP failures |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['scenario']} | {r['weights']} | {r['status']} | {_distances(r)} | "
              f"{r['balance']['max_foot_tilt_deg']:.2f} | "
              f"{'yes' if r['balance']['cop_outside_support'] else 'no'} | "
              f"{r['qp']['failures']} |" for r in runs]
    strict = [run for run in runs if "hierarchy" in run]
    return "\n".join(lines) + "\n" + ("\n" + strict_table(strict) if strict else "")


def _level_errors(run: Metrics) -> str:
    return ", ".join(f"{name} {_number(level['mean_error'])} ({_number(level['max_error'])})"
                     for name, level in run["hierarchy"]["levels"].items())


def _number(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.1e}"


def strict_table(runs: Sequence[Metrics]) -> str:
    """What strict priorities did in each strict run: the hands that reached their goals,
    whether balance was kept (:func:`balanced`), each level's error (mean, and largest in
    brackets, in the tasks' weighted units), the steps each level was left unsolved and those
    whose hard constraints were infeasible."""
    lines = ["| Scenario (strict) | Status | Hands reached | Balance kept | "
             "Level errors, mean (max) | Unsolved steps per level | Level 0 infeasible |",
             "|---|---|---|---|---|---|---|"]
    for run in runs:
        hands = ", ".join(hand.split("_")[0] for hand in run["tasks"] if reached(run, hand))
        levels = run["hierarchy"]["levels"]
        lines.append(
            f"| {run['scenario']} | {run['status']} at {run['sim_time_s']:g} s | "
            f"{hands or 'none'} | {'yes' if balanced(run) else 'no'} | {_level_errors(run)} | "
            + ", ".join(str(level["unsolved_steps"]) for level in levels.values())
            + f" | {run['hierarchy']['infeasible_steps']} |")
    return "\n".join(lines) + "\n"
