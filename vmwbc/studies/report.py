"""What a finished study hands over: its collated results, its summary and its figure.

``vmwbc study`` runs a study file (:mod:`vmwbc.studies.engine`) and then makes its report here,
as ``vmwbc reproduce`` makes its own in :mod:`vmwbc.studies.reproduce`: the variants' results
collated into one JSON, the tables of :mod:`vmwbc.studies.summaries` (and, for strict runs
compared with a stored claim map, the strict layer's, :mod:`vmwbc.studies.strict_layer`), and
for a claim map its figure.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from vmwbc.files import save_json, save_text, write_atomically
from vmwbc.studies.engine import collate
from vmwbc.studies.study import Study
from vmwbc.studies.summaries import summary

Result = dict[str, Any]


@dataclass(frozen=True)
class StudyReport:
    """A study's report: the collated results (the JSON), the summary (Markdown), the figure."""

    collated: dict[str, Any]
    text: str
    figure: Figure | None


def study_report(study: Study, results: Sequence[Result], axes: Sequence[int] = (),
                 soft: Sequence[Result] | None = None, soft_name: str = "variable results",
                 draw: bool = False) -> StudyReport:
    """The report of ``study``'s ``results``.

    Args:
        study, results: the study and its variants' results (from the engine).
        axes: for a claim map, its two axes (:func:`~vmwbc.studies.summaries.goal_grid_axes`).
        soft: the stored results of the same grid whose variable runs the strict runs are
            compared with (the strict layer), named ``soft_name`` in errors; None for no layer.
        draw: make the figure: the claim map, or the strict layer if ``soft`` is given.
    """
    collated = collate(study, results)
    text = summary(collated)
    figure = None
    if soft is None:
        if draw:
            from vmwbc.views.claim_maps import claim_map_figure

            figure = claim_map_figure(study.title, results, axes)
    else:
        from vmwbc.studies.strict_layer import compare, layer_figure, layer_summary

        cells = compare(results, soft, soft_name)
        text += "\n" + layer_summary(cells)
        if draw:
            figure = layer_figure(study.title, cells, axes)
    return StudyReport(collated, text, figure)


def save_report(report: StudyReport, out: Path, target: Path | None = None,
                figure: Path | None = None) -> list[Path]:
    """Write ``report`` into ``out`` (``study.json``, ``summary.md``), its JSON also to
    ``target`` and its figure to ``figure`` if given; returns those two it wrote."""
    save_json(out / "study.json", report.collated)
    save_text(out / "summary.md", report.text)
    written = []
    if target is not None:
        save_json(target, report.collated)
        written.append(target)
    if figure is not None and report.figure is not None:
        drawn = report.figure
        write_atomically(figure, lambda path: drawn.savefig(path, dpi=90))
        written.append(figure)
    return written
