"""The files shipped inside the package: scenarios, postures and stored study results.

They live in the repository's top-level ``data/`` folder, where a user looks for scenario files,
and the build installs that folder as the package ``vmwbc.data``, so that an installed vmwbc
(a wheel, not only a clone) finds them through :mod:`importlib.resources`.
"""

from __future__ import annotations

from importlib.resources import files
from importlib.resources.abc import Traversable


def data_file(*parts: str) -> Traversable:
    """A file or folder of the shipped data, e.g. ``data_file("scenarios", "name.toml")``."""
    location = files("vmwbc.data")
    for part in parts:
        location = location / part
    return location


def names(folder: str, suffix: str = ".toml") -> list[str]:
    """The names (without ``suffix``) of the files ending in ``suffix`` in a shipped folder."""
    return sorted(entry.name.removesuffix(suffix) for entry in data_file(folder).iterdir()
                  if entry.name.endswith(suffix))
