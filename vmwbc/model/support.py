"""The polygon of support: the convex hull of the feet on the ground, and a point's margin in it.

§IV-C judges balance by the CoP against the polygon of support. Here that polygon is the hull of
both soles' contact-face corners placed in the world (or of measured contact points), and
:func:`polygon_margin` is a point's signed distance to its edges. Both run at every control step
on a handful of points, so they use plain floats rather than a general hull routine.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from vmwbc.frames import SOLES


def convex_hull(points: np.ndarray) -> np.ndarray:
    """The convex hull of a few 2D points, (K, 2), counter-clockwise (Andrew's monotone chain).

    Collinear and repeated points are dropped; fewer than 3 points give themselves.
    """
    ordered = sorted(map(tuple, np.asarray(points, dtype=float)[:, :2].tolist()))
    if len(ordered) < 3:
        return np.array(ordered).reshape(-1, 2)

    def half(chain_points: list[tuple[float, float]]) -> list[tuple[float, float]]:
        chain: list[tuple[float, float]] = []
        for point in chain_points:
            while len(chain) >= 2 and ((chain[-1][0] - chain[-2][0]) * (point[1] - chain[-2][1])
                                       - (chain[-1][1] - chain[-2][1]) * (point[0] - chain[-2][0])
                                       ) <= 0.0:
                chain.pop()
            chain.append(point)
        return chain[:-1]

    return np.array(half(ordered) + half(ordered[::-1]))


def sole_corners_in_world(sole_corners: Mapping[str, np.ndarray],
                          placements: Mapping[str, pin.SE3]) -> np.ndarray:
    """Both soles' contact-face corners in the world, (4·2, 3), in :data:`~vmwbc.frames.SOLES`
    order, from each sole frame's world placement."""
    return np.vstack([(placements[sole].rotation @ sole_corners[sole].T).T
                      + placements[sole].translation for sole in SOLES])


def support_polygon(sole_corners: Mapping[str, np.ndarray],
                    placements: Mapping[str, pin.SE3]) -> np.ndarray:
    """The polygon of support: the hull of both soles' corners in the world, (K, 2), CCW."""
    return convex_hull(sole_corners_in_world(sole_corners, placements))


def polygon_margin(polygon: np.ndarray, point: np.ndarray) -> float:
    """The signed distance from ``point`` to the edges of a convex CCW ``polygon`` (> 0 inside).

    Each edge from (x₁, y₁) to (x₂, y₂) has the inward normal (−(y₂ − y₁), x₂ − x₁); the margin
    is the least distance along them; a point that is not finite has margin −∞.
    """
    x, y = float(point[0]), float(point[1])
    if not (math.isfinite(x) and math.isfinite(y)):
        return -math.inf
    vertices = polygon.tolist()
    margin = math.inf
    for (x1, y1), (x2, y2) in zip(vertices, vertices[1:] + vertices[:1], strict=True):
        margin = min(margin, ((x2 - x1) * (y - y1) - (y2 - y1) * (x - x1))
                     / math.hypot(x2 - x1, y2 - y1))
    return margin
