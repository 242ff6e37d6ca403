"""Claim maps: one heat map per claim of §IV over a grid of moved goals.

Each cell of a map is one variant of a goal-grid study (its goals moved by the cell's offset);
it is green where the claim holds, and where it does not, its colour says which weighting's run
made it fail and how (``static: reached`` for a claim that static weights miss a goal,
``variable: fell``, ``variable: missed right``…). A category map draws the same grid with
one label per cell from a fixed colour table (a claim map's strict layer,
:mod:`vmwbc.studies.strict_layer`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch, Rectangle

from vmwbc.runs.claims import joints_at_limit, outcome

HOLDS = "holds"
AXIS_NAMES = "xyz"
#: The colours of a claim map's labels, green (:data:`HOLDS`) first.
COLOURS = ("#4daf4a", "#e41a1c", "#377eb8", "#984ea3", "#ff7f00", "#a65628", "#f781bf",
           "#999999", "#ffff33")


def failure(claim: str, runs: dict[str, dict[str, Any]]) -> str:
    """Why ``claim`` fails on a pair of runs: the weighting it is about, and that run's outcome."""
    weights = claim.split(":")[0]
    if weights in runs:
        return f"{weights}: {outcome(runs[weights])}"
    # The joint claim is about both runs: no joint pinned under static, or one still pinned.
    if not joints_at_limit(runs["static"]):
        return "static: no joint at a limit"
    return "variable: a joint still at its limit"


def cell_labels(results: Sequence[dict[str, Any]]) -> dict[str, list[str]]:
    """For each claim, each variant's label: :data:`HOLDS` or its :func:`failure`."""
    labels: dict[str, list[str]] = {}
    for result in results:
        runs = {run["weights"]: run for run in result["runs"]}
        for claim in result["claims"]:
            labels.setdefault(claim["claim"], []).append(
                HOLDS if claim["holds"] else failure(claim["claim"], runs))
    return labels


def claim_map_figure(title: str, results: Sequence[dict[str, Any]],
                     axes: Sequence[int]) -> Figure:
    """One heat map per claim over the goal offsets along ``axes`` (two of 0 x, 1 y, 2 z)."""
    labels = cell_labels(results)
    kinds = [HOLDS, *sorted({label for claim in labels.values() for label in claim} - {HOLDS})]
    colour_map = ListedColormap(COLOURS[:len(kinds)])
    figure = Figure(figsize=(4.2 * len(labels), 5.4), layout="constrained")
    for ax, (claim, claim_labels) in zip(figure.subplots(1, len(labels), squeeze=False)[0],
                                         labels.items(), strict=True):
        _heat_map(ax, results, [kinds.index(label) for label in claim_labels], axes, colour_map)
        held = claim_labels.count(HOLDS)
        ax.set_title(f"{_wrapped(claim)}\nholds in {held}/{len(claim_labels)}", fontsize=8)
    _legend_and_title(figure, title, kinds, colour_map)
    return figure


def category_map_figure(title: str, cells: Sequence[dict[str, Any]], axes: Sequence[int],
                        colours: dict[str, str], caption: str) -> Figure:
    """One heat map over the goal offsets along ``axes``, each cell (a ``variant`` and its
    ``category``) coloured by ``colours``: a fixed table of every category, in the legend's
    order, so that two maps' colours mean the same."""
    kinds = list(colours)
    colour_map = ListedColormap(list(colours.values()))
    figure = Figure(figsize=(6.0, 6.2), layout="constrained")
    ax = figure.subplots()
    _heat_map(ax, cells, [kinds.index(cell["category"]) for cell in cells], axes, colour_map)
    ax.set_title(_wrapped(caption, 70), fontsize=8)
    _legend_and_title(figure, title, kinds, colour_map, width=60)
    return figure


def _heat_map(ax: Any, results: Sequence[dict[str, Any]], kinds: Sequence[int],
              axes: Sequence[int], colour_map: ListedColormap) -> None:
    """Each variant's cell at its goal offset (cm) along ``axes``, coloured ``kinds``' entry."""
    offsets = np.array([result["variant"]["goal_offset"] for result in results]) * 100.0
    columns, rows = (np.unique(offsets[:, axis]) for axis in axes)
    grid = np.full((len(rows), len(columns)), np.nan)
    for offset, kind in zip(offsets, kinds, strict=True):
        grid[np.searchsorted(rows, offset[axes[1]]),
             np.searchsorted(columns, offset[axes[0]])] = kind
    step = (columns[1] - columns[0]) / 2 if len(columns) > 1 else 0.5
    ax.imshow(grid, origin="lower", cmap=colour_map, vmin=-0.5, vmax=colour_map.N - 0.5,
              extent=(columns[0] - step, columns[-1] + step, rows[0] - step, rows[-1] + step))
    ax.add_patch(_square(2.0, step))
    ax.set(xlabel=f"goal moved in {AXIS_NAMES[axes[0]]} (cm)",
           ylabel=f"goal moved in {AXIS_NAMES[axes[1]]} (cm)")


def _legend_and_title(figure: Figure, title: str, kinds: Sequence[str],
                      colour_map: ListedColormap, width: int | None = None) -> None:
    """The legend of ``kinds`` below, the title above (wrapped at ``width`` characters)."""
    figure.legend(handles=[Patch(color=colour_map(i), label=kind) for i, kind in enumerate(kinds)],
                  loc="outside lower center", ncols=min(len(kinds), 4), fontsize=8)
    title = f"{title} (dashed: ±2 cm)"
    figure.suptitle(_wrapped(title, width) if width else title, fontsize=10)


def _square(half: float, step: float) -> Rectangle:
    """The ±``half`` cm zone, around the cells' edges, dashed."""
    edge = half + step
    return Rectangle((-edge, -edge), 2 * edge, 2 * edge, fill=False, ls="--", lw=1.2)


def _wrapped(text: str, width: int = 45) -> str:
    words, lines = text.split(), [""]
    for word in words:
        if len(lines[-1]) + len(word) + 1 > width:
            lines.append("")
        lines[-1] = f"{lines[-1]} {word}".strip()
    return "\n".join(lines)
