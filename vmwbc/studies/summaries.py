"""What a study's results say, as tables: where each claim holds, each run, the largest push.

Every function reads the collated results of :func:`vmwbc.studies.engine.collate` (the JSON of
``vmwbc study --json`` and of the files in ``data/``), so that the tables of docs/studies.md,
notebook 07 and the tests derive their figures the same way from the same data.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

Result = dict[str, Any]
#: The claim maps' two zones: goals moved by at most this much on each axis, m.
ZONES_M = (0.02, 0.04)


def claim_counts(results: Sequence[Result]) -> dict[str, dict[str, list[int]]]:
    """For each base scenario and claim: ``[variants where it holds, variants]``."""
    counts: dict[str, dict[str, list[int]]] = {}
    for result in results:
        for claim in result["claims"]:
            held = counts.setdefault(result["variant"]["scenario"], {}).setdefault(
                claim["claim"], [0, 0])
            held[0] += claim["holds"]
            held[1] += 1
    return counts


def counts_table(counts: dict[str, dict[str, list[int]]]) -> str:
    """The counts as Markdown: in how many variants each claim holds."""
    lines = ["| Scenario | Claim (§IV) | Holds in variants |", "|---|---|---|"]
    lines += [f"| {scenario} | {claim} | {held}/{total} |"
              for scenario, claims in counts.items() for claim, (held, total) in claims.items()]
    return "\n".join(lines) + "\n"


def goal_grid_axes(results: Sequence[Result]) -> list[int]:
    """The two axes (0 x, 1 y, 2 z) of a claim map: the variants' goal offsets make a full grid
    over them, each point once per base scenario; none (an empty list) otherwise."""
    offsets = np.array([result["variant"].get("goal_offset", [0.0] * 3) for result in results])
    axes = [axis for axis in range(3) if len(np.unique(offsets[:, axis])) > 1]
    scenarios = {result["variant"]["scenario"] for result in results}
    cells = np.prod([len(np.unique(offsets[:, axis])) for axis in axes])
    return axes if len(axes) == 2 and len(results) == cells * len(scenarios) else []


def in_zone(result: Result, zone: float) -> bool:
    """The variant's goals are moved by at most ``zone`` (m) on each axis."""
    return bool(np.abs(result["variant"]["goal_offset"]).max() <= zone + 1e-9)


def share(count: int, total: int) -> str:
    """``count`` of ``total`` cells, and as a percentage."""
    return f"{count}/{total} ({100 * count / total:.0f} %)"


def zone_shares(results: Sequence[Result], zones: Sequence[float] = ZONES_M
                ) -> dict[str, dict[float, tuple[int, int]]]:
    """For each claim: ``{zone: (cells where it holds, cells)}`` over goals moved ≤ zone."""
    shares: dict[str, dict[float, tuple[int, int]]] = {}
    for zone in zones:
        cells = [r for r in results if in_zone(r, zone)]
        for claim in cells[0]["claims"] if cells else []:
            held = sum(c["holds"] for r in cells for c in r["claims"] if c["claim"] == claim[
                "claim"])
            shares.setdefault(claim["claim"], {})[zone] = (held, len(cells))
    return shares


def zone_table(scenario: str, shares: dict[str, dict[float, tuple[int, int]]],
               row: str = "Claim (§IV)", within: str = "Holds within") -> str:
    """Shares by zone as Markdown, one line per entry of ``shares`` (a claim of
    :func:`zone_shares`, or any ``{name: {zone: (count, cells)}}``): ``row`` heads the names'
    column, ``within`` each zone's."""
    zones = sorted({zone for by_zone in shares.values() for zone in by_zone})
    lines = [f"| Scenario | {row} | " + " | ".join(
        f"{within} ±{zone * 100:g} cm" for zone in zones) + " |",
        "|---|---|" + "---|" * len(zones)]
    for name, by_zone in shares.items():
        cells = " | ".join(share(*by_zone[zone]) for zone in zones)
        lines.append(f"| {scenario} | {name} | {cells} |")
    return "\n".join(lines) + "\n"


def _cm(value: float | None) -> str:
    return "n/a" if value is None else f"{value * 100:.1f}"


def _shown(value: Any) -> str:
    if isinstance(value, dict):
        return f"{value['force']:g} N along {value['axis']} at {value['t']:g} s"
    if isinstance(value, list):
        return "(" + ", ".join(f"{v * 100:g}" if abs(v) < 1 else f"{v:g}" for v in value) + ")"
    return f"{value:g}" if isinstance(value, float) else str(value)


def runs_table(results: Sequence[Result]) -> str:
    """Every run as Markdown: the variant's axis values, then how the run went."""
    axes = [key for key in results[0]["variant"] if key != "scenario"] if results else []
    header = ["Scenario", *[f"{axis} (cm)" if axis == "goal_offset" else axis for axis in axes],
              "Weights", "Status", "Closest to goal, cm (reached)", "Fell", "Min CoP margin (cm)"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for result in results:
        for run in result["runs"]:
            closest = ", ".join(
                f"{hand.split('_')[0]} {_cm(task['min_goal_distance_m'])}"
                + (" (yes)" if task["goal_reached"] else "") for hand, task in run["tasks"].items())
            values = [_shown(result["variant"][axis]) for axis in axes]
            lines.append("| " + " | ".join([
                result["variant"]["scenario"], *values, run["weights"], run["status"], closest,
                "yes" if run["balance"]["lost"] else "no",
                _cm(run["balance"]["min_cop_margin_m"])]) + " |")
    return "\n".join(lines) + "\n"


def largest_pushes(results: Sequence[Result]) -> list[dict[str, Any]]:
    """For each scenario, weighting and push direction, the largest push survived.

    A push is survived when the run did not fall; the largest survived is the largest force
    below which every push of the same sign was survived (None: not even the weakest), as a
    search that raises the force until the first fall would find.
    """
    groups: dict[tuple[str, str, str], list[tuple[float, bool]]] = {}
    for result in results:
        push = result["variant"]["push"]
        if push["force"] == 0.0:
            continue
        direction = f"{'+' if push['force'] > 0 else '-'}{push['axis']}"
        for run in result["runs"]:
            groups.setdefault((result["variant"]["scenario"], run["weights"], direction),
                              []).append((abs(push["force"]), run["status"] == "completed"))
    rows = []
    for (scenario, weights, direction), pushes in sorted(groups.items()):
        survived = None
        for force, completed in sorted(pushes):
            if not completed:
                break
            survived = force
        rows.append({"scenario": scenario, "weights": weights, "direction": direction,
                     "largest_push_survived_n": survived,
                     "strongest_push_tried_n": max(force for force, _ in pushes)})
    return rows


def push_table(rows: Sequence[dict[str, Any]], push: dict[str, Any]) -> str:
    """:func:`largest_pushes` as Markdown; ``push`` one of the study's pushes (time, length)."""
    lines = [f"| Scenario | Weights | Push along | Largest push survived ({push['duration']:g} s "
             f"at t = {push['t']:g} s) |", "|---|---|---|---|"]
    for row in rows:
        force = row["largest_push_survived_n"]
        at_least = "≥ " if force == row["strongest_push_tried_n"] else ""  # none failed
        shown = "none" if force is None else (
            f"{at_least}{force:g} N ({force * push['duration']:g} N·s)")
        lines.append(f"| {row['scenario']} | {row['weights']} | {row['direction']} | {shown} |")
    return "\n".join(lines) + "\n"


def summary(collated: dict[str, Any]) -> str:
    """The tables that fit the study: claim counts; shares by zone for a goal grid of several
    cells; the largest pushes for a push axis; every run for a small study."""
    results = collated["variants"]
    claimed = any(result["claims"] for result in results)  # none without static and variable
    parts = [counts_table(claim_counts(results))] if claimed else []
    if claimed and goal_grid_axes(results):
        by_scenario: dict[str, list[Result]] = {}
        for result in results:
            by_scenario.setdefault(result["variant"]["scenario"], []).append(result)
        parts += [zone_table(name, zone_shares(cells)) for name, cells in by_scenario.items()]
    pushes = [r["variant"]["push"] for r in results if "push" in r["variant"]]
    if len({push["force"] for push in pushes}) > 1:
        parts.append(push_table(largest_pushes(results), pushes[0]))
    if len(results) <= 8:
        parts.append(runs_table(results))
    return "\n".join(parts)
