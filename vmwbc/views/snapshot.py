"""A picture of a saved recording, read back from its ``.rrd`` file: what the viewer shows, still.

A live Rerun viewer exists only while its notebook runs: a saved notebook, its HTML or a
repository's web page keep no trace of it. :func:`recording_figure` draws instead what matters
in the viewer, from the file itself (the entity paths of :mod:`vmwbc.views.recorder`): each hand's
desired path, waypoints and goal seen from in front of the robot (world y, the robot's left, to the
right of the picture; z up), the path the hand actually took, and its per-DoF task weights
over the run. One column per recording, so a static run stands beside a variable one.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pyarrow as pa
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from rerun.chunk import RrdReader

from vmwbc.views.blueprint import AXIS_COLORS, HAND_COLORS
from vmwbc.views.recorder import AXES, GOAL_RADIUS_M

FRONT = (1, 2)
"""The coordinates drawn: world y and z, the robot seen from in front (x points forward, y to
the robot's left: facing it, its left is on your right)."""
HAND_STYLES = ("-", "--", ":", "-.")

_HAND_ENTITY = re.compile(r"^/tasks/(?P<hand>[^/]+)/(?P<what>waypoints|goal|path|position)$")
_WEIGHT_ENTITY = re.compile(r"^/plots/weights/(?P<hand>[^/]+)/(?P<axis>[xyz])$")


@dataclass
class HandTrack:
    """One hand task as recorded: its geometry (static) and its per-step values.

    Attributes:
        path: (N, 3) the desired path; waypoints: (M, 3); goal: (3,).
        positions: (T, 3) the hand at every recorded step; weights: axis → (T,) weights.
        times: (T,) sim time of each step, s; weight_times: the same for the weights.
    """

    path: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    waypoints: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    goal: np.ndarray | None = None
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    positions: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    weight_times: dict[str, np.ndarray] = field(default_factory=dict)
    weights: dict[str, np.ndarray] = field(default_factory=dict)


def _points(column: pa.ChunkedArray | pa.Array) -> np.ndarray:
    """The 3D points of a list-of-points column (one or more rows), as an (N, 3) array."""
    values = column.combine_chunks() if isinstance(column, pa.ChunkedArray) else column
    while pa.types.is_list(values.type) or pa.types.is_large_list(values.type):
        values = values.flatten()
    return values.flatten().to_numpy(zero_copy_only=False).reshape(-1, 3).astype(float)


def _seconds(batch: pa.RecordBatch) -> np.ndarray:
    """The ``sim_time`` column of a temporal chunk, in seconds."""
    return batch.column("sim_time").cast(pa.int64()).to_numpy() * 1e-9


def _append(old: np.ndarray, new: np.ndarray) -> np.ndarray:
    return np.concatenate([old, new]) if len(old) else new


def read_hand_tracks(path: Path) -> dict[str, HandTrack]:
    """Every hand task of the recording ``path``, by task name, its steps in time order."""
    hands: dict[str, HandTrack] = {}
    for chunk in RrdReader(Path(path)).stream():
        hand_match = _HAND_ENTITY.match(chunk.entity_path)
        weight_match = _WEIGHT_ENTITY.match(chunk.entity_path)
        if hand_match is None and weight_match is None:
            continue
        batch = chunk.to_record_batch()
        if hand_match is not None:
            track, what = hands.setdefault(hand_match["hand"], HandTrack()), hand_match["what"]
            if what == "path":
                segments = _points(batch.column("LineStrips3D:strips")).reshape(-1, 2, 3)
                track.path = np.vstack([segments[:, 0], segments[-1:, 1]])
            elif what == "waypoints":
                track.waypoints = _points(batch.column("Points3D:positions"))
            elif what == "goal":
                track.goal = _points(batch.column("Ellipsoids3D:centers"))[0]
            elif "sim_time" in batch.schema.names:
                track.times = _append(track.times, _seconds(batch))
                track.positions = _append(track.positions,
                                          _points(batch.column("Points3D:positions")))
        elif "sim_time" in batch.schema.names:
            track, axis = hands.setdefault(weight_match["hand"], HandTrack()), weight_match["axis"]
            scalars = batch.column("Scalars:scalars").flatten().to_numpy(zero_copy_only=False)
            track.weight_times[axis] = _append(track.weight_times.get(axis, np.zeros(0)),
                                               _seconds(batch))
            track.weights[axis] = _append(track.weights.get(axis, np.zeros(0)), scalars)
    for track in hands.values():
        order = np.argsort(track.times, kind="stable")
        track.times, track.positions = track.times[order], track.positions[order]
        for axis, times in track.weight_times.items():
            order = np.argsort(times, kind="stable")
            track.weight_times[axis], track.weights[axis] = times[order], track.weights[axis][order]
    return hands


def _at_least_half_as_tall(scene: plt.Axes) -> None:
    """Widen the z range of ``scene`` (kept at equal scales) to half its y range or more."""
    (y_low, y_high), (z_low, z_high) = scene.get_xlim(), scene.get_ylim()
    half = max(z_high - z_low, 0.5 * (y_high - y_low)) / 2
    middle = (z_low + z_high) / 2
    scene.set_ylim(middle - half, middle + half)


def recording_figure(recordings: Mapping[str, Path]) -> Figure:
    """The hands' paths from the front and their task weights, one column per recording.

    Args:
        recordings: a title (``"static"``, ``"variable"``) → a saved ``.rrd`` file.
    """
    figure, axes = plt.subplots(2, len(recordings), figsize=(5.5 * len(recordings), 7.0),
                                squeeze=False, sharex="row", sharey="row", height_ratios=(3, 2),
                                layout="constrained")
    for column, (title, path) in enumerate(recordings.items()):
        scene, weights = axes[0, column], axes[1, column]
        for k, (name, track) in enumerate(read_hand_tracks(path).items()):
            color = np.array(HAND_COLORS[k % len(HAND_COLORS)]) / 255
            y, z = FRONT
            scene.plot(track.path[:, y], track.path[:, z], ls=":", color=color, lw=1.2,
                       label=f"{name}: desired path")
            scene.plot(track.waypoints[:, y], track.waypoints[:, z], "o", color=color, ms=5)
            if track.goal is not None:
                scene.add_patch(Circle((track.goal[y], track.goal[z]), GOAL_RADIUS_M,
                                       color=color, alpha=0.3, lw=0))
            if len(track.positions):
                scene.plot(track.positions[:, y], track.positions[:, z], color=color, lw=2,
                           label=f"{name}: the hand")
                scene.plot(*track.positions[-1, [y, z]], "x", color="k", ms=8)
            style = HAND_STYLES[k % len(HAND_STYLES)]
            for axis in AXES:
                if axis in track.weights:
                    weights.plot(track.weight_times[axis], track.weights[axis], ls=style,
                                 color=np.array(AXIS_COLORS[axis]) / 255, label=f"{name} {axis}")
        scene.set_title(f"{title}: {Path(path).name}", wrap=True)   # a long name on 2 lines
        scene.set(xlabel="y (m), to the robot's left", ylabel="z (m), up")
        scene.set_aspect("equal", adjustable="box")
        scene.legend(loc="best", fontsize=7)
        weights.set(xlabel="sim time (s)", ylabel="task weight (diagonal of W)", ylim=(-0.05, None))
        weights.legend(loc="best", fontsize=7, ncols=2)
    _at_least_half_as_tall(axes[0, 0])
    figure.suptitle("Seen from the front: goals (3 cm discs), waypoints (dots), desired paths "
                    "(dotted), the hands (solid, × at the end)", fontsize=10, wrap=True)
    return figure
