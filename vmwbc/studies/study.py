"""Study files: a base scenario and axes whose Cartesian product gives a study's variants.

A study asks *where* the method works. Its TOML file names one or more base scenarios (shipped
names, or paths relative to the study file) and the axes to vary::

    name = "map_balance_perturbation"
    title = "Balance perturbation, goal moved over ±4 cm in x–y"
    scenarios = ["balance_perturbation"]
    duration = 3.1                 # optional: simulated seconds of every run
    weightings = ["static", "variable", "strict"]   # optional: static and variable by default

    [axes.goal_offset]             # every hand's goal moved, m: a grid of x, y, z values ...
    x = { from = -0.04, to = 0.04, step = 0.01 }
    y = { from = -0.04, to = 0.04, step = 0.01 }
    # ... or a list of offsets instead: points = [[0.02, 0.0, 0.0], [-0.02, 0.0, 0.0]]

    [axes]
    beta = [1.0, 10.0]             # β of eq. 6, every hand
    alpha_l = [10.0]               # α_l of eq. 13, every hand
    time_scale = [1.0, 1.5]        # every waypoint time multiplied by this
    hand_gains = [[40.0, 12.6]]    # (kp, kd) of eq. 3, every hand
    control_rate = [100.0, 200.0]  # Hz, a divisor of the physics' 1 kHz

    [axes.push]                    # a push on the chest (sim/pushes.py)
    t = 1.5
    duration = 0.1
    axis = "y"
    force = { from = -120, to = 120, step = 10 }

Every number axis is a list or a ``{from, to, step}`` range, and every key is optional. Each
variant runs with each of the ``weightings`` (static and variable weights by default; ``strict``
adds a run with strict priorities, :mod:`vmwbc.runs.runner`), and the claims of the paper's
scenario that its base scenario is judged by are checked on the static and variable pair
(:mod:`vmwbc.runs.claims`), when both are run. Bad values are reported as
``file: key: got …, expected …`` before anything runs.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from vmwbc.checked_toml import CheckedTable, read_toml, shipped_or_file
from vmwbc.errors import MAX_DURATION_S, MAX_VARIANTS, VARIANTS_REASON, VmwbcInputError
from vmwbc.package_data import names
from vmwbc.runs.scenario import Scenario, load_scenario
from vmwbc.runs.stack import ALL_WEIGHTINGS, WEIGHTINGS, strict_hierarchy
from vmwbc.sim.pushes import AXES, Push
from vmwbc.sim.world import TIME_STEP
from vmwbc.wbc.controller import check_control_rate

#: The axes, in the order their product is taken (the first varies slowest after the scenario).
AXIS_NAMES = ("goal_offset", "beta", "alpha_l", "time_scale", "hand_gains", "control_rate",
              "push")
class StudyError(VmwbcInputError):
    """A study file that cannot be read or holds a bad value."""


class StudyTable(CheckedTable):
    """A table of a study file: the scenario files' checks, raising :class:`StudyError`."""

    error = StudyError

    def values(self, key: str, minimum: float, strict: bool = True) -> list[float]:
        """A number axis: a number, a list of numbers, or a ``{from, to, step}`` range."""
        value = self.data.get(key)
        if isinstance(value, dict):
            grid = type(self)(value, self.file, f"{self.prefix}{key}.")
            start, stop = grid.number("from", -math.inf), grid.number("to", -math.inf)
            step = grid.number("step", 0.0, strict=True)
            grid.done()
            if stop < start or (stop - start) / step > MAX_VARIANTS:
                self.fail(key, repr(value), f"from ≤ to, and {VARIANTS_REASON}")
            count = math.floor((stop - start) / step + 1e-9) + 1
            self.used.add(key)
            numbers = [round(start + i * step, 9) for i in range(count)]
        else:
            numbers = self.array(key, ndim=1).tolist() if isinstance(value, list) else [
                self.number(key, -math.inf)]
        for number in numbers:
            if number < minimum or (strict and number == minimum):
                self.fail(key, repr(value), f"numbers {'>' if strict else '≥'} {minimum:g}")
        if not numbers:
            self.fail(key, "[]", "at least one value")
        return numbers

    def product(self, key: str, axes: dict[str, list[Any]]) -> list[tuple[Any, ...]]:
        """Every combination of the ``axes``' values, counted before any is made (at most
        :data:`~vmwbc.errors.MAX_VARIANTS`: a step too small would otherwise fill the memory)."""
        count = math.prod(len(values) for values in axes.values())
        if count > MAX_VARIANTS:
            sizes = " × ".join(f"{len(values)} {name}" for name, values in axes.items())
            where = f"{self.prefix}{key}".rstrip(".")
            raise self.error(f"{self.file}: {where}: got {count} combinations ({sizes}), "
                             f"expected {VARIANTS_REASON}")
        return list(itertools.product(*axes.values()))


@dataclass(frozen=True)
class Variant:
    """One cell of a study: the axis values, the scenario they give, how it is run.

    ``key`` fingerprints everything the runs depend on (the values, the base scenario file's
    text and its demonstrations' numbers if it has any, the duration, the weightings when not
    the default two): a stored result is reused only under the same key.
    """

    index: int
    values: dict[str, Any]
    scenario: Scenario
    duration: float | None
    control_rate: float | None
    pushes: tuple[Push, ...]
    key: str
    weightings: tuple[str, ...] = WEIGHTINGS


@dataclass(frozen=True)
class Study:
    """A study file, read and checked: its name, title, weightings and variants."""

    name: str
    title: str
    path: Path
    duration: float | None
    variants: tuple[Variant, ...]
    weightings: tuple[str, ...] = WEIGHTINGS

    @property
    def runs(self) -> int:
        """One run per variant and weighting."""
        return len(self.weightings) * len(self.variants)


def known_studies() -> list[str]:
    """The names of the study files shipped in ``data/studies/``."""
    return names("studies")


def load_study(name_or_path: str) -> Study:
    """Read and check a study file (by name, see :func:`known_studies`, or by path), and build
    its variants."""
    path = Path(str(shipped_or_file(name_or_path, "studies", "study", StudyError)))
    data = read_toml(path, StudyError)
    top = StudyTable(data, str(path), "")
    name, title = top.string("name"), top.string("title")
    scenarios = _scenarios(top, path)
    duration = top.number("duration", 0.0, strict=True) if "duration" in top else None
    if duration is not None and duration > MAX_DURATION_S:
        top.fail("duration", repr(duration), f"at most {MAX_DURATION_S:g} s")
    weightings = _weightings(top) if "weightings" in top else WEIGHTINGS
    axes = _axes(top.table("axes")) if "axes" in top else {}
    top.done()
    cells = top.product("axes", {"scenarios": scenarios, **axes})
    variants = tuple(_variant(i, scenario, text, dict(zip(axes, values, strict=True)), duration,
                              weightings)
                     for i, ((scenario, text), *values) in enumerate(cells))
    return Study(name, title, path, duration, variants, weightings)


def _weightings(top: StudyTable) -> tuple[str, ...]:
    """The ``weightings`` each variant runs with: a non-empty list of distinct names."""
    listed = top.get("weightings")
    if (not isinstance(listed, list) or not listed or len(set(map(str, listed))) < len(listed)
            or not all(isinstance(w, str) and w in ALL_WEIGHTINGS for w in listed)):
        top.fail("weightings", repr(listed),
                 f"a list of distinct names among {', '.join(ALL_WEIGHTINGS)}")
    return tuple(listed)


def _scenarios(top: StudyTable, path: Path) -> list[tuple[Scenario, str]]:
    """The base scenarios and their files' texts; names resolve as shipped or beside the file."""
    listed = top.get("scenarios")
    if not isinstance(listed, list) or not listed or not all(isinstance(n, str) for n in listed):
        top.fail("scenarios", repr(listed), "a list of scenario names or .toml paths")
    loaded = []
    for entry in listed:
        beside = path.parent / entry
        try:
            scenario = load_scenario(str(beside) if entry.endswith(".toml") else entry)
            strict_hierarchy(scenario)
        except VmwbcInputError as error:
            top.fail("scenarios", repr(entry), f"a scenario that loads ({error})")
        # A run depends on its demonstrations too: their numbers join the file's text.
        demonstrated = [hashlib.sha256(hand.demonstrations.times.tobytes()
                                       + hand.demonstrations.paths.tobytes()).hexdigest()
                        for hand in scenario.hands if hand.demonstrations is not None]
        loaded.append((scenario, "".join([scenario.path.read_text(encoding="utf-8"),
                                          *demonstrated])))
    return loaded


def _axes(table: StudyTable) -> dict[str, list[Any]]:
    """Each axis set in ``[axes]`` and its values, in :data:`AXIS_NAMES` order."""
    axes: dict[str, list[Any]] = {}
    for name in AXIS_NAMES:
        if name not in table:
            continue
        if name == "goal_offset":
            axes[name] = _goal_offsets(table.table(name))
        elif name == "push":
            axes[name] = _pushes(table.table(name))
        elif name == "hand_gains":
            gains = table.array(name, ndim=2, columns=2)
            if np.any(gains < 0.0):
                table.fail(name, str(gains.tolist()), "[kp, kd] pairs of numbers ≥ 0")
            axes[name] = gains.tolist()
        else:
            axes[name] = table.values(name, 0.0)
            if name == "control_rate":
                for rate in axes[name]:
                    try:
                        check_control_rate(rate, 1.0 / TIME_STEP)
                    except VmwbcInputError as error:
                        table.fail(name, repr(rate), f"a valid control rate ({error})")
    table.done()
    return axes


def _goal_offsets(table: StudyTable) -> list[list[float]]:
    """The goal offsets: a grid of x, y, z values, or a list of points."""
    if "points" in table:
        points = table.array("points", ndim=2, columns=3)
        table.done()
        return points.tolist()
    grid = {axis: table.values(axis, -math.inf) if axis in table else [0.0] for axis in "xyz"}
    table.done()
    return [list(point) for point in table.product("", grid)]


def _pushes(table: StudyTable) -> list[dict[str, Any]]:
    """The pushes: every combination of the times, forces, axes and durations given."""
    times = table.values("t", 0.0, strict=False)
    forces = table.values("force", -math.inf)
    durations = table.values("duration", 0.0)
    axes = table.get("axis")
    axes = axes if isinstance(axes, list) else [axes]
    if not axes or any(axis not in AXES for axis in axes):
        table.fail("axis", repr(table.data["axis"]), "x, y or z, or a list of them")
    table.done()
    combinations = table.product("", {"t": times, "force": forces, "axis": axes,
                                      "duration": durations})
    return [{"t": t, "force": force, "axis": axis, "duration": duration}
            for t, force, axis, duration in combinations]


def _variant(index: int, base: Scenario, text: str, values: dict[str, Any],
             duration: float | None, weightings: tuple[str, ...] = WEIGHTINGS) -> Variant:
    """The scenario that ``values`` make of ``base``, and how it is run."""
    scenario = base
    if "goal_offset" in values:
        scenario = scenario.with_goal_offset(np.array(values["goal_offset"]))
    for name in ("beta", "alpha_l"):
        if name in values:
            scenario = scenario.with_hands(**{name: values[name]})
    if "time_scale" in values:
        scenario = scenario.with_time_scale(values["time_scale"])
    if "hand_gains" in values:
        kp, kd = values["hand_gains"]
        scenario = scenario.with_hands(kp=kp, kd=kd)
    pushes = (Push(**values["push"]),) if "push" in values else ()
    described = {"scenario": base.name, **values}
    # The default weightings stay out of the fingerprint: the stored studies' keys predate them.
    chosen = [list(weightings)] if weightings != WEIGHTINGS else []
    fingerprint = json.dumps([described, text, duration, *chosen], sort_keys=True)
    return Variant(index, described, scenario, duration, values.get("control_rate"), pushes,
                   hashlib.sha256(fingerprint.encode()).hexdigest()[:16], weightings)
