"""How a recording looks in the viewer: its layout (the blueprint) and its colours.

The layout is that of Fig. 3(c): the 3D view beside the time series (weights, errors, distance
to goal, the left arm's joints against their limits, the CoP) and, for a strict run, each level's
error. The entity paths it shows are those :mod:`vmwbc.views.recorder` writes.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np
import rerun.blueprint as rrb

AXIS_COLORS = {"x": (220, 50, 47), "y": (60, 170, 60), "z": (38, 110, 220)}
HAND_COLORS = [(255, 140, 0), (150, 80, 220), (0, 170, 170), (200, 60, 120)]


def level_entity(name: str) -> str:
    """The entity path of a level's error series: its name, a word character run at a time."""
    return "/plots/levels/" + "_".join(re.findall(r"\w+", name))


def blueprint(hand_names: Sequence[str], joint_names: Sequence[str],
              level_names: Sequence[str] = ()) -> rrb.Blueprint:
    """The layout of Fig. 3(c): the 3D scene beside the task and balance time series.

    Args:
        hand_names: the hand tasks plotted (``left_hand``, ``right_hand``).
        joint_names: the joints plotted against their limits (:data:`LEFT_ARM_JOINTS`).
        level_names: a strict run's levels, highest first: a "Level errors" view is added.
    """
    def series(name: str, origin: str, contents: Sequence[str] | None = None,
               ) -> rrb.TimeSeriesView:
        return rrb.TimeSeriesView(
            name=name, origin=origin, contents="$origin/**" if contents is None else contents,
            plot_legend=rrb.PlotLegend(corner="RightTop", visible=True))

    def per_hand(kind: str) -> list[str]:
        return [f"/plots/{kind}/{hand}/**" for hand in hand_names]

    scene = rrb.Spatial3DView(name="iCub", origin="/",
                              contents=["+ /**", "- /plots/**", "- /events/**"])
    tasks = rrb.Vertical(
        series("Task weights", "/plots/weights", per_hand("weights")),
        series("Task errors (m)", "/plots/errors", per_hand("errors")),
        series("Distance to goal (m)", "/plots/distance_to_goal", per_hand("distance_to_goal")),
        name="Tasks")
    joints = rrb.Grid(*[series(f"{joint} (rad)", f"/plots/joints/{joint}")
                        for joint in joint_names], name="Left arm DoF")
    levels = ([series("Level errors", "/plots/levels",
                      [level_entity(name) for name in level_names])] if level_names else [])
    balance = rrb.Horizontal(series("CoP (m)", "/plots/cop"),
                             series("QP solve time (ms)", "/plots/qp/solve_time_ms"),
                             series("QP solved (1) or fallback (0)", "/plots/qp/status"),
                             *levels, name="Balance and QP")
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(scene, rrb.TextLogView(name="Events", origin="/events"),
                         row_shares=[4, 1]),
            rrb.Vertical(tasks, joints, balance, row_shares=[3, 2, 1]),
            column_shares=[1, 1]),
        collapse_panels=True)


def variance_colors(variance: np.ndarray, max_variance: float) -> np.ndarray:
    """RGBA colours from blue (no variance) to red (``max_variance``), one per row of ``variance``.

    Args:
        variance: (N, D) per-DoF variance; a row's colour follows its largest entry.
        max_variance: the variance that gets pure red.
    """
    level = np.clip(np.max(variance, axis=1) / max(max_variance, 1e-12), 0.0, 1.0)[:, None]
    blue, red = np.array([40, 90, 230, 255]), np.array([230, 40, 40, 255])
    return ((1.0 - level) * blue + level * red).astype(np.uint8)
