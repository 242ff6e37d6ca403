"""Writing outputs so that no reader ever sees half a file.

Every output of vmwbc (metrics JSON, figures, tables, cached URDFs, recordings) is written to a
*partial* file beside its destination, then renamed onto it once complete: a run that is
interrupted or fails leaves the previous file, or nothing, never a truncated one.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path


def partial_path(path: Path) -> Path:
    """Where ``path`` is written until it is complete: ``NAME.partial-PID.SUFFIX`` beside it.

    The name says the file is incomplete, keeps the suffix (writers such as matplotlib choose
    the format from it) and holds the process id, so two processes writing the same file (the
    workers of a study loading the robot) never share one.
    """
    path = Path(path)
    return path.with_name(f"{path.stem}.partial-{os.getpid()}{path.suffix}")


def move_into_place(path: Path) -> Path:
    """Rename the complete :func:`partial_path` of ``path`` onto ``path``; return ``path``."""
    os.replace(partial_path(path), path)
    return Path(path)


def write_atomically(path: Path, write: Callable[[Path], None]) -> None:
    """Call ``write`` on :func:`partial_path` of ``path``, then move it into place.

    The folder of ``path`` is created if needed; if ``write`` fails, the partial file is removed
    and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        write(partial_path(path))
        move_into_place(path)
    finally:
        partial_path(path).unlink(missing_ok=True)


def save_text(path: Path, text: str) -> None:
    """``text`` at ``path`` (UTF-8), atomically."""
    write_atomically(path, lambda partial: partial.write_text(text, encoding="utf-8"))


def save_json(path: Path, data: object) -> None:
    """``data`` as indented JSON at ``path``, atomically."""
    save_text(path, json.dumps(data, indent=2) + "\n")
