"""Silence what C libraries print: PyBullet writes its messages from C, past Python's streams."""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator


@contextlib.contextmanager
def silenced_c_output() -> Iterator[None]:
    """Send file descriptors 1 and 2 to /dev/null for the duration of the block.

    ``contextlib.redirect_stdout`` only reaches Python's ``sys.stdout``; PyBullet prints its
    build time (on import, to stderr) and its URDF warnings (to stdout) from C.
    """
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in saved:
            os.dup2(devnull, fd)
        yield
    finally:
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)
