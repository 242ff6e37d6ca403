"""Each lesson is written as a Jupytext percent-format ``.py`` paired with the ``.ipynb`` that
keeps its outputs: the two must hold the same cells."""

from pathlib import Path

import jupytext
import nbformat
import pytest

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
PAIRED = [path for path in sorted(NOTEBOOKS.glob("*.ipynb"))
          if "py:percent" in nbformat.read(path, as_version=4).metadata.get("jupytext", {})
          .get("formats", "")]


def test_every_lesson_is_paired():
    lessons = sorted(NOTEBOOKS.glob("[0-9][0-9]*_*.ipynb"))
    assert len(lessons) >= 8 and PAIRED == lessons
    assert all(path.with_suffix(".py").is_file() for path in lessons)


@pytest.mark.parametrize("notebook", PAIRED, ids=lambda path: path.stem)
def test_a_lesson_and_its_source_hold_the_same_cells(notebook):
    stored = nbformat.read(notebook, as_version=4)
    source = jupytext.read(notebook.with_suffix(".py"))
    assert [(c.cell_type, c.source) for c in stored.cells] == [
        (c.cell_type, c.source) for c in source.cells], (
        f"{notebook.name} and its .py differ: run .venv/bin/jupytext --sync {notebook}")


def output_text(cell: nbformat.NotebookNode) -> str:
    """Everything a reader of the stored notebook sees under ``cell``, as text."""
    return "\n".join(output.get("text", "") + output.get("data", {}).get("text/markdown", "")
                     + output.get("data", {}).get("text/plain", "")
                     for output in cell.get("outputs", []))


def test_a_stored_prediction_gives_nothing_of_the_outcome_away():
    graded = {}
    for notebook in PAIRED:
        cells = nbformat.read(notebook, as_version=4).cells
        graded |= {(notebook.stem, i): output_text(cell) for i, cell in enumerate(cells)
                   if cell.cell_type == "code" and "grade_prediction(" in cell.source}
        asked = [cell for cell in cells if cell.cell_type == "code"
                 and cell.source.startswith("prediction = None")]
        assert all(not cell.outputs for cell in asked), notebook.name
    assert {stem for stem, _ in graded} >= {"04_constrained_configuration",
                                            "05_workspace_violation", "06_balance_perturbation",
                                            "08_strict_or_soft"}
    for where, text in graded.items():
        assert "make your prediction, then run the cells below" in text, where
        for outcome in ("the runs say", "Why", "you predicted"):
            assert outcome not in text, where
