r"""Demonstrations of a movement, read from a file: §II-B's other route to a task's variance.

When several demonstrations of the same movement exist, the variance of a task needs no kernel
(§II-B): at each instant it is the sample variance of the demonstrations' positions there
(:func:`~vmwbc.method.variance.demonstration_variance`), instead of the Gaussian process over one
path's waypoints (eqs. 7–13). The demonstrations must be *time-aligned*: row n of every one is
the same instant.

The file (docs/conventions.md: demonstrations) is comma-separated text, one row per instant:
the time in seconds, then the world position (x, y, z, m) of the task frame in each of the
n ≥ 2 demonstrations, so 1 + 3n columns. Lines that start with ``#`` are comments::

    # t, x_1, y_1, z_1, x_2, y_2, z_2
    0.00, 0.273, 0.164, 0.583, 0.273, 0.164, 0.583
    0.05, 0.273, 0.165, 0.583, 0.274, 0.163, 0.583

A hand task given demonstrations still follows its waypoints' trajectory: only its variance
comes from the demonstrations (:class:`~vmwbc.method.trajectory.WaypointTrajectory`).
"""

from __future__ import annotations

import io
import warnings
from dataclasses import dataclass
from importlib.resources.abc import Traversable
from pathlib import Path

import numpy as np

from vmwbc.errors import VmwbcInputError, as_finite_array, check_strictly_increasing
from vmwbc.method.variance import demonstration_variance

#: The columns of one demonstration: the task frame's x, y, z.
AXES = 3
#: How far a waypoint time may be from a row's time and still be that row, s: the nanosecond of a
#: control instant's key (:func:`~vmwbc.method.weights.instant_key`), far below any sampling.
TIME_TOLERANCE_S = 1e-9
#: The longest demonstrations file, bytes. Ten demonstrations of a 60 s movement at 100 Hz (6 001
#: rows of 31 numbers, written to the micrometre as the shipped ones) take 1.9 MB; only this much
#: is read, so a huge file is refused before it is parsed.
MAX_DEMONSTRATIONS_BYTES = 4 * 1024 * 1024
#: What a demonstrations file holds, for the error messages.
FORMAT = ("comma-separated rows: a time (s), then x, y, z (m) of each of at least 2 "
          "demonstrations (docs/conventions.md: demonstrations)")


@dataclass(frozen=True)
class Demonstrations:
    """Time-aligned demonstrations: ``paths[d, n]`` is demonstration d's position at ``times[n]``.

    Attributes:
        times: (N,) strictly increasing instants, s.
        paths: (n_demos, N, 3) positions, at least 2 demonstrations.
    """

    times: np.ndarray
    paths: np.ndarray

    def __post_init__(self) -> None:
        times = as_finite_array("times", self.times, ndim=1)
        paths = as_finite_array("paths", self.paths, ndim=3)
        if paths.shape[0] < 2 or paths.shape[1:] != (times.size, AXES):
            raise VmwbcInputError(
                f"paths: got an array of shape {paths.shape}, expected (n_demos, {times.size}, "
                f"{AXES}) with n_demos ≥ 2: each demonstration's x, y, z at every time")
        if times.size < 2:
            raise VmwbcInputError(f"times: got {times.size} instant(s), expected at least 2 rows")
        check_strictly_increasing("times", times)
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "paths", paths)

    @property
    def variance(self) -> np.ndarray:
        """The variance across the demonstrations at every instant, (N, 3) (§II-B)."""
        return demonstration_variance(self.paths)

    @property
    def mean(self) -> np.ndarray:
        """The demonstrations' mean position at every instant, (N, 3)."""
        return self.paths.mean(axis=0)

    def waypoint_rows(self, waypoint_times: np.ndarray) -> np.ndarray:
        """The row of each waypoint time: the demonstrations must start at the first waypoint's
        time, end at the last one's and have a row at every one in between."""
        waypoint_times = as_finite_array("waypoint times", waypoint_times, ndim=1)
        last = self.times.size - 1
        rows = np.minimum(np.searchsorted(self.times, waypoint_times - TIME_TOLERANCE_S), last)
        matched = np.abs(self.times[rows] - waypoint_times) <= TIME_TOLERANCE_S
        if not matched.all() or rows[0] != 0 or rows[-1] != last:
            raise VmwbcInputError(
                f"times: got {self.times.size} rows from {self.times[0]:g} s to "
                f"{self.times[-1]:g} s, expected rows from the first waypoint time to the last "
                f"with one at every waypoint time {waypoint_times.tolist()} s")
        return rows

    def time_scaled(self, scale: float) -> Demonstrations:
        """The same demonstrations performed ``scale`` times slower (their times multiplied)."""
        return Demonstrations(self.times * scale, self.paths)


def read_demonstrations(file: Path | Traversable,
                        waypoint_times: np.ndarray | None = None) -> Demonstrations:
    """The demonstrations in ``file`` (the format of this module's docstring), with a row at each
    of ``waypoint_times`` if given (:meth:`Demonstrations.waypoint_rows`); each problem a
    one-line :class:`~vmwbc.errors.VmwbcInputError` naming the file."""
    try:
        with file.open("rb") as stream:
            raw = stream.read(MAX_DEMONSTRATIONS_BYTES + 1)
    except OSError as problem:
        raise VmwbcInputError(f"{file}: cannot read the file: {problem}") from None
    if len(raw) > MAX_DEMONSTRATIONS_BYTES:
        raise VmwbcInputError(
            f"{file}: got a file of more than {MAX_DEMONSTRATIONS_BYTES} bytes, expected at most "
            f"{MAX_DEMONSTRATIONS_BYTES} (ten demonstrations of a minute at 100 Hz take 1.9 MB)")
    try:
        with warnings.catch_warnings():  # a file of comments only: an empty table, refused below
            warnings.simplefilter("ignore", UserWarning)
            table = np.loadtxt(io.StringIO(raw.decode("utf-8")), delimiter=",", comments="#",
                               ndmin=2)
    except (ValueError, UnicodeDecodeError) as problem:
        # numpy's own words, up to its advice on its own arguments
        said = (str(problem).splitlines() or [type(problem).__name__])[0].split(";")[0]
        raise VmwbcInputError(f"{file}: {said.rstrip('.')}, expected {FORMAT}") from None
    rows, columns = table.shape
    if table.size == 0 or (columns - 1) % AXES or columns == 1:
        raise VmwbcInputError(f"{file}: got {rows} rows of {columns} columns, expected {FORMAT}: "
                              f"1 + {AXES}n columns")
    if columns < 1 + 2 * AXES:
        raise VmwbcInputError(
            f"{file}: got 1 demonstration ({columns} columns), expected at least 2 "
            f"({1 + 2 * AXES} columns or more): the variance of one demonstration is undefined")
    if not np.isfinite(table).all():
        row, column = np.argwhere(~np.isfinite(table))[0]
        raise VmwbcInputError(f"{file}: row {row + 1}, column {column + 1}: got "
                              f"{table[row, column]}, expected finite numbers (no nan or inf)")
    paths = table[:, 1:].reshape(table.shape[0], -1, AXES).transpose(1, 0, 2)
    try:
        demonstrations = Demonstrations(table[:, 0], paths)
        if waypoint_times is not None:
            demonstrations.waypoint_rows(waypoint_times)
    except VmwbcInputError as error:
        raise VmwbcInputError(f"{file}: {error}") from None
    return demonstrations
