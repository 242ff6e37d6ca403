"""The run's metrics: the polygon of support (a convex hull), the CoP margin, foot tilt."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull, QhullError

from vmwbc.model.support import convex_hull, polygon_margin
from vmwbc.runs.monitor import foot_tilt_deg

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])  # counter-clockwise


@pytest.mark.parametrize(("point", "margin"), [
    ([0.5, 0.5], 0.5), ([0.1, 0.5], 0.1), ([0.5, 0.9], 0.1), ([1.2, 0.5], -0.2),
    ([0.5, -0.3], -0.3), ([1.0, 0.5], 0.0),
])
def test_polygon_margin_is_the_signed_distance_to_the_nearest_edge(point, margin):
    assert polygon_margin(SQUARE, np.array(point)) == pytest.approx(margin)


def test_no_cop_is_outside():
    assert polygon_margin(SQUARE, np.array([np.nan, np.nan])) == -np.inf


def test_foot_tilt():
    angle = np.radians(7.0)
    rotation = np.array([[1, 0, 0], [0, np.cos(angle), -np.sin(angle)],
                         [0, np.sin(angle), np.cos(angle)]])
    assert foot_tilt_deg(rotation) == pytest.approx(7.0)
    assert foot_tilt_deg(np.eye(3)) == 0.0


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Twice the signed area of the triangle o, a, b (> 0 when a → b turns left seen from o)."""
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


#: Points an order of magnitude above rounding (the hull's points are of order 0.1–1 m).
TOLERANCE = 1e-12


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=3, max_size=12,
                unique=True))
# Three points on one line, a rounding error off it once divided by 100: a hull may keep the
# middle one (this one does) or drop it (Qhull does). Either is the same polygon.
@example([(0, 0), (-27, 50), (-37, 40), (-41, 36)])
def test_the_convex_hull_holds_every_point_and_is_convex_counter_clockwise(points):
    points = np.array(points) / 100.0
    hull = convex_hull(points)
    assert all(any(np.array_equal(vertex, p) for p in points) for vertex in hull)
    try:  # Qhull's polygon has the same area, whichever collinear points each keeps
        area = ConvexHull(points).volume
    except QhullError:  # Qhull finds no 2D hull of (almost) collinear points
        area = 0.0
    if len(hull) < 3:  # collinear or coincident points: no polygon
        assert area == pytest.approx(0.0, abs=TOLERANCE)
        return
    turns = [_cross(hull[k - 1], hull[k], hull[(k + 1) % len(hull)]) for k in range(len(hull))]
    assert min(turns) > -TOLERANCE, "the hull is not convex counter-clockwise"
    assert min(polygon_margin(hull, p) for p in points) > -TOLERANCE, "a point is outside"
    x, y = hull[:, 0], hull[:, 1]
    assert 0.5 * (x * np.roll(y, -1) - np.roll(x, -1) * y).sum() == pytest.approx(area, rel=1e-9)
