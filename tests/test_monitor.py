"""The run's metrics: the polygon of support and the CoP margin, foot tilt."""

import numpy as np
import pytest

from vmwbc.monitor import foot_tilt_deg, polygon_margin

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
