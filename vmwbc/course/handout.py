"""The course as the package ships it, copied into a folder of its own for students.

The wheel carries the lessons (``notebooks/*.ipynb`` in a clone), the exercises and the solutions
(``course/``) and the pages of ``docs/`` that they link to, as the packages ``vmwbc.lessons``,
``vmwbc.exercises``, ``vmwbc.solutions`` and ``vmwbc.docs``. :func:`copy_course` lays them out
as in the repository, so that every relative link of a lesson resolves in the copy as in the
clone, and nothing in the copy refers back to where vmwbc is installed.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from importlib.resources import files
from pathlib import Path

from vmwbc.errors import VmwbcInputError
from vmwbc.files import OutputError

#: Each shipped package and the folder of the copy it goes to, with the files it hands out.
LAYOUT = {
    "vmwbc.lessons": ("notebooks", "*.ipynb"),
    "vmwbc.exercises": ("course/exercises", "*.ipynb"),
    "vmwbc.solutions": ("course/solutions", "*.ipynb"),
    "vmwbc.docs": ("docs", "*.md"),
}


def course_files(solutions: bool = True) -> dict[str, bytes]:
    """The course's files by their path in the copy (``notebooks/00_quickstart.ipynb``, ...)."""
    found = {}
    for package, (folder, pattern) in LAYOUT.items():
        if package == "vmwbc.solutions" and not solutions:
            continue
        for entry in files(package).iterdir():
            if entry.is_file() and Path(entry.name).match(pattern):
                found[f"{folder}/{entry.name}"] = entry.read_bytes()
    return dict(sorted(found.items()))


def copy_course(target: Path, solutions: bool = True) -> list[Path]:
    """Copy the course into ``target``, a new or empty folder; returns the files written.

    The copy is made in a folder beside ``target`` and renamed onto it once complete, so an
    interrupted or failed copy leaves no half-written course.

    Raises:
        VmwbcInputError: ``target`` is a file, or a folder that is not empty, or its parent
            folder cannot be written.
        OutputError: a file could not be written (a full disk...); nothing is left of the copy.
    """
    target = Path(target)
    if target.exists() and not target.is_dir():
        raise VmwbcInputError(f"{target}: is a file; expected a new or empty folder")
    if target.is_dir() and any(target.iterdir()):
        raise VmwbcInputError(f"{target}: the folder is not empty; expected a new or empty "
                              "folder (the copy never overwrites a student's work)")
    parent = target.absolute().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=parent))
    except OSError as error:
        raise VmwbcInputError(f"{target}: cannot create it in {str(parent)!r} "
                              f"({error.strerror}); expected a writable folder") from None
    try:
        for name, content in course_files(solutions).items():
            (staging / name).parent.mkdir(parents=True, exist_ok=True)
            (staging / name).write_bytes(content)
        staging.chmod(0o777 & ~_umask())
        if target.is_dir():
            target.rmdir()
        os.rename(staging, target)
    except OSError as error:
        raise OutputError(target, error, "nothing of the course was left there") from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return sorted(path for path in target.rglob("*") if path.is_file())


def _umask() -> int:
    """The process's file-creation mask (read by setting it, then put back)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask
