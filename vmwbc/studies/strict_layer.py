"""A claim map's strict layer: each cell's strict run against the variable run on the same goals.

The paper makes no claim about strict priorities (balance ≻ hands and posture, solved level by
level, :mod:`vmwbc.wbc.hierarchy`; the hands keep their static weights W = I/β within their
level), so a strict run is judged by what every run of a scenario
is asked for: *the scenario's goal met*, every hand reaches its goal
(:func:`~vmwbc.runs.claims.reached`) with balance kept (:func:`~vmwbc.runs.claims.balanced`).
Each cell of a goal grid falls in one of :data:`CATEGORIES`, by which of the strict and the
variable run met it; a run that did not is told by how it went
(:func:`~vmwbc.runs.claims.outcome`) and how close its missing hands came to their goals.

The strict results are those of a study with ``weightings = ["strict"]``, the variable ones
the stored claim map of the same grid (``vmwbc study FILE --compare-with MAP.json``).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from vmwbc.errors import VmwbcInputError
from vmwbc.runs.claims import Metrics, balanced, outcome, reached
from vmwbc.studies.summaries import ZONES_M, Result, in_zone, zone_table
from vmwbc.views.claim_maps import category_map_figure

#: A cell's category: which of the two weightings met the scenario's goal, and its colour in
#: every map's layer (fixed, so that a colour means the same in every figure).
CATEGORY_COLOURS = {"both meet it": "#4daf4a", "only strict": "#377eb8",
                    "only variable": "#ff7f00", "neither": "#e41a1c"}
#: The categories alone, in that order (the tables' and the legend's).
CATEGORIES = tuple(CATEGORY_COLOURS)
#: The two runs a cell compares.
COMPARED = ("strict", "variable")

Cell = dict[str, Any]


def goal_met(run: Metrics) -> bool:
    """Every hand reached its goal and balance was kept."""
    return balanced(run) and all(reached(run, hand) for hand in run["tasks"])


def category(strict: Metrics, variable: Metrics) -> str:
    """The cell's :data:`CATEGORIES` entry, from whether each run met the goal."""
    return CATEGORIES[2 * (not goal_met(strict)) + (not goal_met(variable))]


def _cell_key(result: Result) -> str:
    return json.dumps(result["variant"], sort_keys=True)


def _run(result: Result, weights: str, where: str) -> Metrics:
    runs = [run for run in result["runs"] if run["weights"] == weights]
    if not runs:
        raise VmwbcInputError(f"{where}: got a cell {_cell_key(result)} without a {weights} run, "
                              f"expected one")
    return runs[0]


def check_counterpart(variants: Sequence[dict[str, Any]], soft: Sequence[Result],
                      where: str) -> None:
    """Raise unless every one of ``variants``' axis values (``{"scenario", "goal_offset"}``…) is
    a cell of ``soft`` that holds a variable run: ``where`` names the soft results' file."""
    cells = {_cell_key(result): result for result in soft}
    for values in variants:
        key = json.dumps(values, sort_keys=True)
        if key not in cells:
            raise VmwbcInputError(f"{where}: got no cell {key}, expected the same cells as the "
                                  "strict study")
        _run(cells[key], "variable", where)


def read_counterpart(path: Path, variants: Sequence[dict[str, Any]]) -> list[Result]:
    """The stored results at ``path`` (``vmwbc study --json``, a claim map) that a strict study
    is compared with, checked to hold a variable run for each of its ``variants``."""
    try:
        soft = json.loads(Path(path).read_text(encoding="utf-8"))["variants"]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise VmwbcInputError(f"{path}: got no study results ({type(error).__name__}: "
                              f"{error}), expected the JSON of vmwbc study --json") from None
    if not isinstance(soft, list) or not all(
            isinstance(r, dict) and isinstance(r.get("variant"), dict)
            and isinstance(r.get("runs"), list) for r in soft):
        raise VmwbcInputError(f"{path}: got variants that are not study results, expected the "
                              "JSON of vmwbc study --json")
    check_counterpart(variants, soft, str(path))
    return soft


def compare(strict: Sequence[Result], soft: Sequence[Result], where: str = "variable results"
            ) -> list[Cell]:
    """Each cell of ``strict`` beside the same cell of ``soft``: its goal offset, category and
    the two runs (``{"strict": …, "variable": …}``), in ``strict``'s order."""
    check_counterpart([result["variant"] for result in strict], soft, where)
    cells = {_cell_key(result): result for result in soft}
    paired = []
    for result in strict:
        runs = {"strict": _run(result, "strict", "strict results"),
                "variable": _run(cells[_cell_key(result)], "variable", where)}
        paired.append({"variant": result["variant"], "category": category(**runs), "runs": runs})
    return paired


def category_shares(cells: Sequence[Cell], zones: Sequence[float] = ZONES_M
                    ) -> dict[str, dict[float, tuple[int, int]]]:
    """For each category: ``{zone: (cells in it, cells)}`` over goals moved ≤ zone."""
    shares: dict[str, dict[float, tuple[int, int]]] = {name: {} for name in CATEGORIES}
    for zone in zones:
        inside = [cell["category"] for cell in cells if in_zone(cell, zone)]
        for name in CATEGORIES:
            shares[name][zone] = (inside.count(name), len(inside))
    return shares


def failures(cells: Sequence[Cell], zones: Sequence[float] = ZONES_M) -> list[dict[str, Any]]:
    """Why each weighting missed the goal: one row per weighting and :func:`outcome`, with its
    cells per zone and each missing hand's closest approach to its goal (m, least and most over
    the cells; none when every hand reached)."""
    groups: dict[tuple[str, str], list[Cell]] = {}
    for cell in cells:
        for weights in COMPARED:
            run = cell["runs"][weights]
            if not goal_met(run):
                groups.setdefault((weights, outcome(run)), []).append(cell)
    rows = []
    for (weights, how), failed in sorted(groups.items(), key=lambda item: (
            COMPARED.index(item[0][0]), -len(item[1]), item[0][1])):
        closest: dict[str, list[float]] = {}
        for cell in failed:
            for hand, task in cell["runs"][weights]["tasks"].items():
                if not task["goal_reached"]:
                    closest.setdefault(hand, []).append(task["min_goal_distance_m"])
        rows.append({"weights": weights, "outcome": how,
                     "cells": {zone: sum(in_zone(cell, zone) for cell in failed)
                               for zone in zones},
                     "closest_m": {hand: (min(distances), max(distances))
                                   for hand, distances in sorted(closest.items())}})
    return rows


def failure_table(rows: Sequence[dict[str, Any]], zones: Sequence[float] = ZONES_M) -> str:
    """:func:`failures` as Markdown."""
    lines = ["| Weights | How the run went | " + " | ".join(
        f"Cells within ±{zone * 100:g} cm" for zone in zones)
        + " | Missing hand's closest approach to its goal, cm |",
        "|---|---|" + "---|" * (len(zones) + 1)]
    for row in rows:
        shown = ", ".join(f"{hand.split('_')[0]} {_range_cm(*closest)}"
                          for hand, closest in row["closest_m"].items()) or "—"
        lines.append(f"| {row['weights']} | {row['outcome']} | "
                     + " | ".join(str(row["cells"][zone]) for zone in zones) + f" | {shown} |")
    return "\n".join(lines) + "\n"


def _range_cm(least: float, most: float) -> str:
    low, high = f"{least * 100:.1f}", f"{most * 100:.1f}"
    return low if low == high else f"{low} to {high}"


def layer_summary(cells: Sequence[Cell]) -> str:
    """The two tables of a strict layer: the categories by zone, and why runs missed the goal."""
    scenario = cells[0]["variant"]["scenario"] if cells else ""
    rows = failures(cells)
    return zone_table(scenario, category_shares(cells), "Every hand reaches, balance kept",
                      "Within") + "\n" + (
        failure_table(rows) if rows else "Both weightings meet the goal in every cell.\n")


def layer_figure(title: str, cells: Sequence[Cell], axes: Sequence[int]) -> Figure:
    """The strict layer of a claim map: each cell's category over the goal offsets along
    ``axes`` (two of 0 x, 1 y, 2 z), in the colours of :data:`CATEGORY_COLOURS`."""
    counts = ", ".join(f"{name} {sum(c['category'] == name for c in cells)}"
                       for name in CATEGORIES)
    return category_map_figure(title, cells, axes, CATEGORY_COLOURS,
                               f"every hand reaches, balance kept: strict against variable "
                               f"({counts} of {len(cells)})")
