"""The run's metrics: the polygon of support (a convex hull), the CoP margin, foot tilt."""

import numpy as np
import pytest
from hypothesis import given, settings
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


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=3, max_size=12,
                unique=True))
def test_the_convex_hull_is_scipys_counter_clockwise(points):
    points = np.array(points) / 100.0  # on a cm grid: no points a rounding error off an edge
    try:
        expected = points[ConvexHull(points).vertices]
    except QhullError:  # collinear or coincident points have no 2D hull
        return
    hull = convex_hull(points)
    assert {tuple(p) for p in hull} == {tuple(p) for p in expected}
    x, y = hull[:, 0], hull[:, 1]
    assert (x * np.roll(y, -1) - np.roll(x, -1) * y).sum() > 0  # counter-clockwise
