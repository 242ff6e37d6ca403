"""Record the lessons' outputs: execute each notebook in place, from this folder.

Each lesson is written as a Jupytext percent-format ``NN_name.py`` paired with ``NN_name.ipynb``,
which keeps the outputs that nbval checks. After editing a ``.py``, or after a change of the
package or of the lock, record the outputs again (from the repository's root)::

    .venv/bin/python notebooks/record.py            # every lesson (about ten minutes)
    .venv/bin/python notebooks/record.py 04 06      # some of them

The ``.ipynb`` is first brought in line with its ``.py`` (``jupytext --sync``), then executed.
The live Rerun viewers' outputs are not kept: stored, they read "Error displaying widget: model
not found" in JupyterLab and show nothing on a web page, while the picture that
``show_recordings`` leaves under them stays.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import jupytext
import nbformat
from nbclient import NotebookClient

from vmwbc.views.notebook import WIDGET_VIEW

HERE = Path(__file__).resolve().parent


def lessons() -> dict[str, Path]:
    """The paired lessons by number: ``{"00": notebooks/00_quickstart.py, ...}``."""
    return {path.name.split("_")[0]: path for path in sorted(HERE.glob("[0-9][0-9]*_*.py"))}


def drop_live_widgets(nb: nbformat.NotebookNode) -> None:
    """Remove the outputs that only a running kernel can show, and the widgets' state."""
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = [output for output in cell.outputs
                            if WIDGET_VIEW not in output.get("data", {})]


def record(source: Path) -> None:
    """Sync ``source``'s notebook with it, execute the notebook and write its outputs."""
    target = source.with_suffix(".ipynb")
    nb = jupytext.read(source)
    if target.exists():  # keep the stored notebook's metadata (its pairing) and cell ids
        stored = nbformat.read(target, as_version=4)
        nb.metadata = stored.metadata
        ids = {(cell.cell_type, cell.source): cell.id for cell in stored.cells}
        for cell in nb.cells:
            cell.id = ids.get((cell.cell_type, cell.source), cell.id)
    NotebookClient(nb, timeout=1800, kernel_name="python3", record_timing=False,
                   resources={"metadata": {"path": str(HERE)}}).execute()
    drop_live_widgets(nb)
    nbformat.write(nb, target)
    print(f"recorded notebooks/{target.name}", flush=True)


def main() -> None:
    """Record the lessons named on the command line (by number), or all of them."""
    known = lessons()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("numbers", nargs="*", metavar="NN",
                        help=f"which lessons, of {', '.join(known)} (default: all)")
    args = parser.parse_args()
    unknown = sorted(set(args.numbers) - set(known))
    if unknown:
        parser.error(f"unknown lessons {unknown}, expected some of {', '.join(known)}")
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    for number in args.numbers or list(known):
        record(known[number])


if __name__ == "__main__":
    main()
