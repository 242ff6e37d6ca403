"""Writing outputs: regular files atomically, everything else in place, failures in one line.

Every output of vmwbc (metrics JSON, figures, tables, cached URDFs, recordings) that goes to a
regular file, or to a path that does not exist yet, is written to a *partial* file beside it and
renamed onto it once complete: a run that is interrupted or fails leaves the previous file, or
nothing, never a truncated one.

What is not a regular file is written in place and never replaced, since a rename would put a
regular file where a device or a pipe was: standard output (``-``), a device (``/dev/null``
discards an output), a FIFO (another program reading). A symbolic link is followed: its target
is written, atomically if it is a regular file, and the link stays.

A write that fails (a full disk, a file-size limit, a folder removed meanwhile) raises
:class:`OutputError`, whose one-line message names the file, the operating system's reason and
what is left on disk.
"""

from __future__ import annotations

import json
import os
import stat
import sys
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO

#: The name that means standard output, as for most command-line tools.
STDOUT = "-"


class OutputError(Exception):
    """An output that could not be written; the message names it, the OS error and what is left.

    Attributes:
        path: the output as it was given.
    """

    def __init__(self, path: Path | str, error: OSError, left: str) -> None:
        super().__init__(f"{path}: could not be written ({error.strerror or error}); {left}")
        self.path = path


def is_stdout(path: Path | str) -> bool:
    """Whether ``path`` is ``-``, standard output."""
    return str(path) == STDOUT


def in_place(path: Path | str) -> bool:
    """Whether ``path`` is written in place: standard output, or an existing file (a link
    followed) that is neither a regular file nor a folder: a device, a FIFO, a socket."""
    if is_stdout(path):
        return True
    try:
        mode = os.stat(path).st_mode
    except OSError:  # nothing there yet (or a dangling link): a regular file will be made
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


def partial_path(path: Path) -> Path:
    """Where ``path`` is written until it is complete: ``NAME.partial-PID.SUFFIX`` beside it.

    The name says the file is incomplete, keeps the suffix (writers such as matplotlib choose
    the format from it) and holds the process id, so two processes writing the same file (the
    workers of a study loading the robot) never share one.
    """
    path = Path(path)
    return path.with_name(f"{path.stem}.partial-{os.getpid()}{path.suffix}")


def destination(path: Path | str) -> Path:
    """The regular file that receives ``path``'s content: ``path``, or the target of its link."""
    return Path(os.path.realpath(path))


def write_atomically(path: Path | str, write: Callable[[Path], None]) -> None:
    """Call ``write`` on :func:`partial_path` of ``path``, then move it into place.

    The folder of ``path`` is created if needed; if ``write`` or the move fails, the partial file
    is removed, ``path`` is left as it was and :class:`OutputError` says why. A device or a FIFO
    (:func:`in_place`) is given to ``write`` itself; standard output, which has no path to give,
    is for :func:`save_text` and :class:`OutputStream`.
    """
    if in_place(path):
        try:
            write(Path(path))
        except OSError as error:
            raise OutputError(path, error, "what it received is incomplete") from None
        return
    target = destination(path)
    partial = partial_path(target)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        write(partial)
        os.replace(partial, target)
    except OSError as error:
        raise OutputError(path, error, "it was left as it was, no partial file kept") from None
    finally:
        partial.unlink(missing_ok=True)


def save_text(path: Path | str, text: str) -> None:
    """``text`` at ``path`` (UTF-8), atomically; ``-`` prints it on standard output."""
    if not is_stdout(path):
        write_atomically(path, lambda partial: partial.write_text(text, encoding="utf-8"))
        return
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except OSError as error:
        raise OutputError(path, error, "standard output received part of it") from None


def save_json(path: Path | str, data: object) -> None:
    """``data`` as indented JSON at ``path``, atomically; ``-`` prints it on standard output."""
    save_text(path, json.dumps(data, indent=2) + "\n")


class OutputStream:
    """An output written piece by piece (a recording), then closed.

    A regular file's pieces go to its :func:`partial_path`, moved into place by :meth:`close`;
    standard output, a device or a FIFO receive them in place. After a failed write, the
    partial file is removed at once (a full disk gets its space back), later pieces are dropped
    and :meth:`close` raises the :class:`OutputError`.

    Args:
        path: where the output goes (``-`` for standard output).
    """

    def __init__(self, path: Path | str) -> None:
        self.path = path
        self.error: OutputError | None = None
        self._target: Path | None = None
        self._file: BinaryIO
        try:
            if is_stdout(path):
                self._file = sys.stdout.buffer
            elif in_place(path):
                self._file = open(path, "wb")
            else:
                self._target = destination(path)
                self._target.parent.mkdir(parents=True, exist_ok=True)
                self._file = open(partial_path(self._target), "wb")
        except OSError as error:
            raise OutputError(path, error, "nothing was written") from None

    def write(self, data: bytes) -> None:
        """Write ``data``, or drop it if an earlier write failed."""
        if self.error is not None:
            return
        try:
            self._file.write(data)
        except OSError as error:
            self._fail(error)

    def close(self) -> Path | str:
        """Flush and close; move a regular file into place. Returns the path given.

        Raises:
            OutputError: a write, the flush or the move failed (no partial file is left).
        """
        if self.error is None:
            try:
                self._file.flush()
                if not is_stdout(self.path):
                    self._file.close()
                if self._target is not None:
                    os.replace(partial_path(self._target), self._target)
            except OSError as error:
                self._fail(error)
        if self.error is not None:
            raise self.error
        return self.path

    def _fail(self, error: OSError) -> None:
        """Keep ``error`` for :meth:`close`, and :meth:`discard` the output."""
        left = ("what it received is incomplete" if self._target is None else
                "the incomplete file was removed")
        self.error = OutputError(self.path, error, left)
        self.discard()

    def discard(self) -> None:
        """Close the output and remove the partial file: the output is abandoned."""
        if not is_stdout(self.path):
            try:
                self._file.close()
            except OSError:
                pass  # the error to report is the first one
        if self._target is not None:
            partial_path(self._target).unlink(missing_ok=True)
