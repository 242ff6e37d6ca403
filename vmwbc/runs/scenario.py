"""The paper's scenarios (§III) as data: a TOML file per scenario, read and checked here.

A scenario file says which hand tasks run (their waypoints after the hand's initial position,
their times, β and gains), how the robot balances, and the numbers of §III: the 3.0 cm goal
margin, the 0.99 clamp, whether a hand task is deactivated at its goal. Every value is checked
before anything is simulated, and a bad one is reported as ``file: key: got …, expected …``.

A scenario may also give the levels its strict runs (``--weights strict``) solve, highest first,
each a name and the tasks it holds (docs/conventions.md: strict priorities)::

    [[hierarchy]]
    name = "balance"
    tasks = ["cop", "waist_height"]

    [[hierarchy]]
    name = "hands"
    tasks = ["left_hand", "right_hand"]

    [[hierarchy]]
    name = "posture"
    tasks = ["posture"]

Without it, strict runs use the default, balance ≻ hands and posture. The file is checked here for
its form; that the names are the scenario's tasks (or the constraints a level may hold), each in
one level, is checked by :func:`vmwbc.runs.stack.strict_hierarchy` before a run starts.

A hand task may take its variance from demonstrations instead of its waypoints' Gaussian process
(§II-B): ``demonstrations = "FILE.csv"`` in its table names a file of time-aligned demonstrations
(:mod:`vmwbc.method.demonstrations`), beside the scenario file or else shipped in
``data/scenarios/``. It is read and checked here, against the task's waypoint times and
waypoints; the hand still follows its waypoints (docs/conventions.md: demonstrations).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from importlib.resources.abc import Traversable
from pathlib import Path

import numpy as np

from vmwbc.checked_toml import CheckedTable, read_toml, shipped_or_file
from vmwbc.errors import (
    GAIN_REASON,
    MAX_DURATION_S,
    MAX_KD,
    MAX_KP,
    MAX_WAYPOINTS,
    MAX_WEIGHT,
    MIN_BETA,
    WAYPOINTS_REASON,
    WEIGHT_REASON,
    VmwbcInputError,
)
from vmwbc.frames import HANDS
from vmwbc.method.demonstrations import Demonstrations, read_demonstrations
from vmwbc.method.trajectory import PROFILES
from vmwbc.package_data import data_file, names


class ScenarioError(VmwbcInputError):
    """A scenario file that cannot be read or holds a bad value."""


class ScenarioTable(CheckedTable):
    """A table of a scenario file: a bad value raises a :class:`ScenarioError`."""

    error = ScenarioError


@dataclass(frozen=True)
class HandTaskSpec:
    """One hand task: a trajectory from the hand's initial position through ``waypoints``.

    Attributes:
        name: the hand, 'left_hand' or 'right_hand' (also the task frame).
        times: (N_λ,) waypoint times, the first (the hand's initial position) at 0.
        waypoints: (N_λ − 1, 3) the waypoints after the initial position, the last one the goal.
        via: (N_λ − 1, 3) a sweep's control point per segment, or None for straight segments.
        beta: β of eq. 6.
        kp, kd: the gains of eq. 3.
        alpha_l: α_l of eq. 13 (optional in the file; the paper's 10 by default).
        profile: how the trajectory goes through its middle waypoints (optional in the file):
            'stop' (the default: minimum-jerk segments that pause at each waypoint) or 'through'
            (one minimum-jerk path that passes through them without stopping).
        demonstrations: the demonstrations whose variance the task takes (optional in the file,
            as a file name), or None for the GP variance of its waypoints (eqs. 7–13).
    """

    name: str
    times: np.ndarray
    waypoints: np.ndarray
    via: np.ndarray | None
    beta: float
    kp: float
    kd: float
    alpha_l: float = 10.0
    profile: str = "stop"
    demonstrations: Demonstrations | None = None

    @property
    def goal(self) -> np.ndarray:
        """The last waypoint."""
        return self.waypoints[-1]


@dataclass(frozen=True)
class BalanceSpec:
    """How the robot stands: waist height (§III-A), CoP balancing (§III-C), posture.

    ``torso_weight`` (optional in the file, 0 by default: no such task) is the static weight of
    tasks that keep the chest and the waist upright (:class:`~vmwbc.wbc.tasks.UprightTask`),
    beyond the tasks that §III-A lists.
    """

    waist_height_weight: float
    cop_weight: float
    cop_limits: bool
    posture_kp: float
    torso_weight: float = 0.0


@dataclass(frozen=True)
class Scenario:
    """A scenario of §III, as read from its file.

    ``claims`` names the scenario of §III whose claims (:mod:`vmwbc.runs.claims`) this one is judged
    by: its own name, or the paper's scenario that it varies. ``hierarchy`` is the levels of its
    strict runs as ``((name, (task, ...)), ...)``, highest first; empty for the default.
    """

    name: str
    title: str
    claims: str
    path: Path | Traversable
    hands: tuple[HandTaskSpec, ...]
    balance: BalanceSpec
    control_rate: float
    goal_margin: float
    max_scaled_variance: float
    deactivate_at_goal: bool
    shared_normalizer: bool
    extra_time: float
    hierarchy: tuple[tuple[str, tuple[str, ...]], ...] = ()

    @property
    def duration(self) -> float:
        """A run lasts the longest trajectory plus ``extra_time``."""
        return max(hand.times[-1] for hand in self.hands) + self.extra_time

    def describe(self) -> str:
        """The scenario in a few lines: its duration, rate and goal margin, then each hand task's
        β, waypoint times and goal (and its demonstrations, if it has some)."""
        lines = [f"{self.title}: {self.duration:g} s at {self.control_rate:g} Hz, goal margin "
                 f"{self.goal_margin * 100:g} cm"]
        lines += [f"{hand.name}: β = {hand.beta:g}, waypoint times {hand.times} s, goal "
                  f"{hand.goal} m" + ("" if hand.demonstrations is None else
                                      f", variance from {len(hand.demonstrations.paths)} "
                                      "demonstrations") for hand in self.hands]
        return "\n".join(lines)

    def comments(self) -> str:
        """The comments at the top of the scenario's file (why its waypoints are what they are),
        without their ``#``."""
        header = []
        for line in self.path.read_text(encoding="utf-8").splitlines():
            if not line.startswith("#"):
                break
            header.append(line[2:])
        return "\n".join(header)

    def with_goal_offset(self, offset: np.ndarray) -> Scenario:
        """The same scenario with every hand's goal moved by ``offset`` (m)."""
        moved = []
        for hand in self.hands:
            waypoints = hand.waypoints.copy()
            waypoints[-1] += offset
            moved.append(replace(hand, waypoints=waypoints))
        return replace(self, hands=tuple(moved))

    def with_hands(self, **values: float) -> Scenario:
        """The same scenario with every hand's ``values`` set (``beta``, ``alpha_l``, ``kp``…)."""
        return replace(self, hands=tuple(replace(hand, **values) for hand in self.hands))

    def with_time_scale(self, scale: float) -> Scenario:
        """The same scenario with every waypoint time (and demonstration time) multiplied by
        ``scale``."""
        return replace(self, hands=tuple(replace(
            hand, times=hand.times * scale, demonstrations=None if hand.demonstrations is None
            else hand.demonstrations.time_scaled(scale)) for hand in self.hands))


def known_scenarios() -> list[str]:
    """The names of the scenarios shipped in ``data/scenarios/``."""
    return names("scenarios")


def scenario_path(name_or_path: str) -> Path | Traversable:
    """The file of a scenario given by name (shipped in ``data/scenarios/``) or by path."""
    return shipped_or_file(name_or_path, "scenarios", "scenario", ScenarioError)


def load_scenario(name_or_path: str) -> Scenario:
    """Read and check a scenario: by name (see :func:`known_scenarios`) or a TOML file's path."""
    path = scenario_path(name_or_path)
    return _parse(ScenarioTable(read_toml(path, ScenarioError), str(path), ""), path)


def _parse(top: CheckedTable, path: Path) -> Scenario:
    balance = top.table("balance")
    hands = top.table("tasks")
    name = top.string("name")
    scenario = Scenario(
        name=name,
        title=top.string("title"),
        claims=top.string("claims") if "claims" in top else name,
        path=path,
        hands=tuple(_hand(hands.table(name), name, path) for name in hands.keys(HANDS)),
        balance=BalanceSpec(
            waist_height_weight=balance.number("waist_height_weight", minimum=0.0,
                                               below=MAX_WEIGHT, reason=WEIGHT_REASON),
            cop_weight=balance.number("cop_weight", minimum=0.0, below=MAX_WEIGHT,
                                      reason=WEIGHT_REASON),
            cop_limits=balance.boolean("cop_limits"),
            posture_kp=balance.number("posture_kp", minimum=0.0, below=MAX_KP,
                                      reason=GAIN_REASON),
            torso_weight=balance.number("torso_weight", minimum=0.0, below=MAX_WEIGHT,
                                        reason=WEIGHT_REASON)
            if "torso_weight" in balance else 0.0,
        ),
        control_rate=top.number("control_rate", minimum=0.0, strict=True),
        goal_margin=top.number("goal_margin", minimum=0.0, strict=True),
        max_scaled_variance=top.number("max_scaled_variance", minimum=0.0, strict=True,
                                       below=1.0),
        deactivate_at_goal=top.boolean("deactivate_at_goal"),
        shared_normalizer=top.boolean("shared_normalizer"),
        extra_time=top.number("extra_time", minimum=0.0),
        hierarchy=_hierarchy(top) if "hierarchy" in top else (),
    )
    balance.done()
    hands.done()
    top.done()
    if not scenario.hands:
        raise ScenarioError(f"{path}: tasks: got no hand task, expected one of {', '.join(HANDS)}")
    if scenario.duration > MAX_DURATION_S:
        raise ScenarioError(
            f"{path}: extra_time: got {scenario.extra_time:g}, expected the run (the longest "
            f"trajectory plus extra_time) to last at most {MAX_DURATION_S:g} s")
    return scenario


def _hierarchy(top: CheckedTable) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """The ``[[hierarchy]]`` levels: a non-empty list of tables, each a name of its own and a
    non-empty list of task names."""
    listed = top.get("hierarchy")
    if not isinstance(listed, list) or not listed:
        top.fail("hierarchy", repr(listed), "[[hierarchy]] tables, each with a name and tasks")
    levels = []
    for k, entry in enumerate(listed):
        level = type(top)(entry, top.file, f"hierarchy[{k}].")
        name = level.string("name")
        tasks = level.get("tasks")
        if (not isinstance(tasks, list) or not tasks
                or not all(isinstance(task, str) for task in tasks)):
            level.fail("tasks", repr(tasks), "a non-empty list of task names")
        if name in dict(levels):
            level.fail("name", repr(name), "a name no other level has")
        level.done()
        levels.append((name, tuple(tasks)))
    return tuple(levels)


#: How far from the world's origin (the robot stands there) a waypoint may be, m, per axis: the
#: iCub's arms reach about 0.5 m; a point 10 m away is a typo.
MAX_DISTANCE_M = 10.0
#: The shortest segment between two waypoints, s: one physics step. A shorter one cannot be
#: followed, and its acceleration (about distance / T²) grows without bound in the QP's terms.
MIN_SEGMENT_S = 1e-3
#: How far the demonstrations' mean may pass from a waypoint at its time, m: the goal margin of
#: §III (3.0 cm). Farther, they do not demonstrate the task's movement.
DEMONSTRATED_WAYPOINT_M = 0.03


def _demonstrations(table: CheckedTable, path: Path | Traversable, times: np.ndarray,
                    waypoints: np.ndarray) -> Demonstrations:
    """The demonstrations named by the table's ``demonstrations`` key, read from beside the
    scenario file or else from the shipped ``data/scenarios/``, checked against the task's
    waypoint times and its waypoints after the initial position."""
    name = table.string("demonstrations")
    beside, shipped = Path(str(path)).parent / name, data_file("scenarios", name)
    file = next((each for each in (beside, shipped) if each.is_file()), None)
    if file is None:
        table.fail("demonstrations", repr(name), f"a demonstrations file beside {path} or "
                   "shipped in data/scenarios/")
    try:
        demonstrations = read_demonstrations(file, times)
    except VmwbcInputError as error:
        raise ScenarioError(f"{table.file}: {table.prefix}demonstrations: {error}") from None
    rows = demonstrations.waypoint_rows(times)
    misses = np.linalg.norm(demonstrations.mean[rows[1:]] - waypoints, axis=1)
    if misses.max() > DEMONSTRATED_WAYPOINT_M:
        worst = int(np.argmax(misses))
        table.fail("demonstrations", f"{name!r}, whose mean passes {misses[worst]:.3f} m from "
                   f"the waypoint {waypoints[worst].tolist()} at {times[worst + 1]:g} s",
                   f"demonstrations of this task, their mean within "
                   f"{DEMONSTRATED_WAYPOINT_M * 100:g} cm of each waypoint at its time")
    return demonstrations


def _hand(table: CheckedTable, name: str, path: Path | Traversable) -> HandTaskSpec:
    times = table.array("times", ndim=1)
    waypoints = table.array("waypoints", ndim=2, columns=3)
    via = table.array("via", ndim=2, columns=3) if "via" in table else None
    profile = table.string("profile") if "profile" in table else "stop"
    if profile not in PROFILES:
        table.fail("profile", repr(profile), f"one of {', '.join(map(repr, PROFILES))}")
    if via is not None and profile != "stop":
        table.fail("via", "control points", "none with profile 'through' (a sweep's control "
                   "points shape 'stop' segments)")
    if len(waypoints) < 1:
        table.fail("waypoints", "[]", "at least one waypoint after the initial position")
    if len(waypoints) + 1 > MAX_WAYPOINTS:
        table.fail("waypoints", f"{len(waypoints)} waypoints",
                   f"at most {MAX_WAYPOINTS - 1} after the initial position ({WAYPOINTS_REASON})")
    if len(times) != len(waypoints) + 1:
        table.fail("times", str(times.tolist()),
                   f"{len(waypoints) + 1} times: 0 for the initial position, then one per waypoint")
    if times[0] != 0.0 or np.any(np.diff(times) <= 0.0):
        table.fail("times", str(times.tolist()), "strictly increasing times starting at 0")
    if np.any(np.diff(times) < MIN_SEGMENT_S):
        table.fail("times", str(times.tolist()),
                   f"times at least {MIN_SEGMENT_S * 1e3:g} ms apart (one physics step: a "
                   "shorter segment cannot be followed and its acceleration overflows)")
    if times[-1] > MAX_DURATION_S:
        table.fail("times", str(times.tolist()), f"times up to {MAX_DURATION_S:g} s")
    if via is not None and via.shape != waypoints.shape:
        table.fail("via", f"{len(via)} points", f"{len(waypoints)}, one control point per segment")
    for key, points in [("waypoints", waypoints), ("via", via)]:
        if points is not None and np.abs(points).max() > MAX_DISTANCE_M:
            table.fail(key, str(points.tolist()),
                       f"points within {MAX_DISTANCE_M:g} m of the origin on each axis")
    spec = HandTaskSpec(
        name=name, times=times, waypoints=waypoints, via=via,
        beta=table.number("beta", minimum=MIN_BETA, reason=WEIGHT_REASON),
        kp=table.number("kp", minimum=0.0, below=MAX_KP, reason=GAIN_REASON),
        kd=table.number("kd", minimum=0.0, below=MAX_KD, reason=GAIN_REASON),
        alpha_l=table.number("alpha_l", minimum=0.0, strict=True) if "alpha_l" in table else 10.0,
        profile=profile,
        demonstrations=_demonstrations(table, path, times, waypoints)
        if "demonstrations" in table else None,
    )
    table.done()
    return spec
