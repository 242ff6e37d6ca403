"""Write the course's notebooks from their one source each, ``course/src/NN_name.py``.

Each source is a notebook in Jupytext's percent format (lint it with ruff, read it in a diff). An
answer is two cells: one tagged ``solution`` (the worked answer) and one tagged ``exercise`` (the
stub ending in ``answer = None``); a Markdown cell may be tagged the same way, and a cell tagged
``solution`` with no ``exercise`` twin (the reason a "to think about" asks for) is the solution's
alone. From a source this
writes ``exercises/NN_name.ipynb`` (the ``solution`` cells left out, no outputs) and
``solutions/NN_name.ipynb`` (the ``exercise`` cells left out), executed, whose stored outputs
nbval then checks. Run from the repository's root::

    .venv/bin/python course/make_notebooks.py              # every exercise
    .venv/bin/python course/make_notebooks.py 03 07        # some of them
    .venv/bin/python course/make_notebooks.py --no-execute
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import jupytext
import nbformat
from nbclient import NotebookClient

COURSE = Path(__file__).resolve().parent
SOURCES = COURSE / "src"
KERNELSPEC = {"display_name": "Python 3", "language": "python", "name": "python3"}


def notebook(source: Path, solution: bool) -> nbformat.NotebookNode:
    """The exercise (``solution=False``) or the solution notebook of ``source``, unexecuted."""
    leave_out = "exercise" if solution else "solution"
    written = nbformat.v4.new_notebook()
    written.metadata = {"kernelspec": dict(KERNELSPEC), "language_info": {"name": "python"}}
    kept = [cell for cell in jupytext.read(source).cells
            if leave_out not in cell.metadata.get("tags", [])]
    for i, cell in enumerate(kept):
        make = nbformat.v4.new_markdown_cell if cell.cell_type == "markdown" else \
            nbformat.v4.new_code_cell
        written.cells.append(make(cell.source, id=f"cell-{i:02d}"))
    return written


def write(source: Path, execute: bool = True) -> None:
    """Write the exercise and the solution notebook of ``source``."""
    name = source.stem
    nbformat.write(notebook(source, solution=False), COURSE / "exercises" / f"{name}.ipynb")
    solved = notebook(source, solution=True)
    if execute:
        NotebookClient(solved, timeout=600, kernel_name="python3", record_timing=False,
                       resources={"metadata": {"path": str(COURSE / "solutions")}}).execute()
    nbformat.write(solved, COURSE / "solutions" / f"{name}.ipynb")
    print(f"wrote exercises/{name}.ipynb and solutions/{name}.ipynb")


def main() -> None:
    """Write the notebooks named on the command line (by number), or all of them."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("numbers", nargs="*", help="e.g. 03 07 (default: every exercise)")
    parser.add_argument("--no-execute", action="store_true", help="write without running")
    args = parser.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    for source in sorted(SOURCES.glob("*.py")):
        if not args.numbers or source.stem[:2] in args.numbers:
            write(source, execute=not args.no_execute)


if __name__ == "__main__":
    main()
