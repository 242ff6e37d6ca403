"""TOML files read and checked one key at a time: what scenario and study files share.

A file is found by name among the shipped ones or by path (:func:`shipped_or_file`), read with a
size limit (:func:`read_toml`), and its tables taken apart key by key (:class:`CheckedTable`),
each bad value reported in one line as ``file: key: got …, expected …``.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from vmwbc.errors import MAX_WAYPOINTS, VmwbcInputError
from vmwbc.package_data import data_file, names


def shipped_or_file(name_or_path: str, folder: str, what: str,
                    error: type[VmwbcInputError]) -> Path | Traversable:
    """The TOML file of a ``what`` given by name (shipped in ``data/FOLDER/``) or by path."""
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.parent != Path():
        if not path.is_file():
            raise error(f"{what}: no file {name_or_path!r}, expected a TOML file")
        return path
    shipped = names(folder)
    if name_or_path not in shipped:
        raise error(f"{what}: unknown {name_or_path!r}, expected one of {', '.join(shipped)} "
                    "or a path to a .toml file")
    return data_file(folder, f"{name_or_path}.toml")


#: The longest scenario (or study) file, bytes: twenty times the longest shipped scenario (about
#: 3 KB), more than hands of 49 waypoints with their control points and comments need. Only this
#: much is read, so a huge file is refused before it is parsed or held in memory.
MAX_SCENARIO_BYTES = 64 * 1024


def read_toml(path: Path | Traversable, error: type[VmwbcInputError]) -> dict[str, Any]:
    """The TOML file at ``path`` as a dict; too long (:data:`MAX_SCENARIO_BYTES`), unreadable or
    invalid, a one-line ``error``."""
    try:
        with path.open("rb") as file:
            raw = file.read(MAX_SCENARIO_BYTES + 1)
        if len(raw) > MAX_SCENARIO_BYTES:
            raise error(
                f"{path}: got a file of more than {MAX_SCENARIO_BYTES} bytes, expected at most "
                f"{MAX_SCENARIO_BYTES} (twenty times the longest shipped scenario; "
                f"{MAX_WAYPOINTS} waypoints per hand fit in far less)")
        return tomllib.loads(raw.decode("utf-8"))
    except tomllib.TOMLDecodeError as problem:
        raise error(f"{path}: not valid TOML: {problem}") from None
    except (OSError, UnicodeDecodeError) as problem:
        raise error(f"{path}: cannot read the file: {problem}") from None


class CheckedTable:
    """A TOML table whose values are taken one key at a time, each checked on the way.

    A bad value raises :attr:`error` as one line: ``file: key: got …, expected …``; scenario and
    study files each subclass it with their own error.
    """

    error: type[VmwbcInputError] = VmwbcInputError

    def __init__(self, data: Any, file: str, prefix: str) -> None:
        self.file, self.prefix = file, prefix
        if not isinstance(data, dict):
            raise self.error(f"{file}: {prefix.rstrip('.')}: got {data!r}, expected a table")
        self.data, self.used = data, set()

    def __contains__(self, key: str) -> bool:
        return key in self.data

    def fail(self, key: str, got: str, expected: str) -> NoReturn:
        raise self.error(f"{self.file}: {self.prefix}{key}: got {got}, expected {expected}")

    def get(self, key: str) -> Any:
        if key not in self.data:
            typo = difflib.get_close_matches(key, [k for k in self.data if k not in self.used], 1)
            hint = f" (is {typo[0]!r} a typo for it?)" if typo else ""
            raise self.error(
                f"{self.file}: {self.prefix}{key}: missing, expected it to be set{hint}")
        self.used.add(key)
        return self.data[key]

    def keys(self, allowed: tuple[str, ...]) -> list[str]:
        """The table's keys, each one of ``allowed``."""
        for key in self.data:
            if key not in allowed:
                self.fail(key, "an unknown task", f"one of {', '.join(allowed)}")
        return list(self.data)

    def table(self, key: str) -> CheckedTable:
        return type(self)(self.get(key), self.file, f"{self.prefix}{key}.")

    def string(self, key: str) -> str:
        value = self.get(key)
        if not isinstance(value, str):
            self.fail(key, repr(value), "a string")
        return value

    def boolean(self, key: str) -> bool:
        value = self.get(key)
        if not isinstance(value, bool):
            self.fail(key, repr(value), "true or false")
        return value

    def number(self, key: str, minimum: float, strict: bool = False,
               below: float = math.inf, reason: str = "") -> float:
        """A finite number ≥ ``minimum`` (> if ``strict``) and < ``below``; ``reason`` says why
        the bounds are what they are."""
        value = self.get(key)
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
                value):
            self.fail(key, repr(value), "a finite number")
        if value < minimum or (strict and value == minimum) or value >= below:
            bound = f"{'>' if strict else '≥'} {minimum:g}"
            self.fail(key, repr(value), f"a number {bound}" + (
                f" and < {below:g}" if below < math.inf else "") + (
                f" ({reason})" if reason else ""))
        return float(value)

    def array(self, key: str, ndim: int, columns: int | None = None) -> np.ndarray:
        value = self.get(key)
        shape = "a list of numbers" if ndim == 1 else "a list of [x, y, z] points"
        try:
            array = np.array(value, dtype=float)
        except (TypeError, ValueError):
            self.fail(key, repr(value), shape)
        if array.ndim != ndim or (columns is not None and array.shape[-1] != columns) or any(
                isinstance(v, bool) for v in np.ravel(np.array(value, dtype=object))):
            self.fail(key, repr(value), shape)
        if not np.all(np.isfinite(array)):
            self.fail(key, repr(value), "finite numbers (no nan or inf)")
        return array

    def done(self) -> None:
        """Reject the keys nobody asked for (typos, keys from another version)."""
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            self.fail(unknown[0], "an unknown key",
                      f"only {', '.join(sorted(self.used)) or 'no keys'}")
