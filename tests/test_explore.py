"""Fig. 1 under sliders: every position of every slider draws the paper's properties."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from matplotlib import pyplot as plt

from vmwbc.views.explore import RANGES, draw_fig1, explorer_trajectory, fig1_sliders


@pytest.mark.parametrize(("n", "alpha_l"), list(itertools.product(
    (RANGES["n_waypoints"][0], 4, RANGES["n_waypoints"][1]), (RANGES["alpha_l"][0], 10.0,
                                                             RANGES["alpha_l"][1]))))
def test_every_slider_position_keeps_zero_variance_at_the_waypoints(n, alpha_l):
    trajectory = explorer_trajectory(n, alpha_l)
    assert len(trajectory.waypoints) == n
    np.testing.assert_allclose(trajectory.variance_profile[trajectory.waypoint_samples], 0.0,
                               atol=1e-12)


@pytest.mark.parametrize(("beta", "clamp"), list(itertools.product(
    (RANGES["beta"][0], 1.0, RANGES["beta"][1]),
    (RANGES["max_scaled_variance"][0], 0.99, RANGES["max_scaled_variance"][1]))))
def test_the_weights_drawn_stay_within_the_clamped_range(beta, clamp):
    trajectory = explorer_trajectory(4, 10.0)
    weights = trajectory.weights(trajectory.sample_times, beta, clamp)
    assert weights.min() == pytest.approx((1.0 - clamp) / beta)
    assert weights.max() == pytest.approx(1.0 / beta)
    figure = draw_fig1(4, 10.0, beta, clamp)
    drawn = _weight_axis(figure).lines[1].get_ydata()  # the x DoF's weight, as plotted
    np.testing.assert_allclose(drawn, weights[:, 0])
    plt.close(figure)


def _weight_axis(figure):
    """The axes of the x DoF's scaled variance and weight."""
    return next(ax for ax in figure.axes if ax.get_ylabel() == "x")


def _widget_tree(widget):
    yield widget
    for child in getattr(widget, "children", ()):
        yield from _widget_tree(child)


def test_moving_a_slider_redraws_with_its_value():
    import ipywidgets as widgets

    open_before = set(plt.get_fignums())  # figures other tests of this worker left open
    sliders = fig1_sliders()
    by_name = {child.description: child for child in sliders.children if hasattr(child, "value")
               and hasattr(child, "description")}
    assert set(by_name) == {"N_λ", "α_l", "β", "clamp"}
    picture = next(child for child in _widget_tree(sliders) if isinstance(child, widgets.Image))
    first, drawn_in = picture.value, sliders.redraw_seconds
    assert first[:4] == b"\x89PNG" and drawn_in > 0.0
    by_name["N_λ"].value = 7
    by_name["β"].value = 2.0
    figure = sliders.figure
    assert len(figure.axes[0].collections[-1].get_offsets()) == 7  # the 7 waypoints drawn
    assert max(_weight_axis(figure).lines[1].get_ydata()) == pytest.approx(0.5)  # 1/β
    assert picture.value[:4] == b"\x89PNG" and picture.value != first
    assert sliders.redraw_seconds != drawn_in   # the time of the last move, not of the first
    assert set(plt.get_fignums()) == open_before  # each drawing left to the Image widget


def test_the_figure_is_never_captured_by_an_output_widget():
    """nbclient mirrors an Output widget's captured outputs back to the kernel mid-cell."""
    import ipywidgets as widgets

    assert not any(isinstance(child, widgets.Output) for child in _widget_tree(fig1_sliders()))
