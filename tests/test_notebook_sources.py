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
