r"""Fig. 1 under sliders: move α_l, β, the clamp or the number of waypoints and see it redrawn.

The lessons on the GP variance and on the weights end with these sliders. Each move rebuilds a
trajectory through :math:`N_\lambda` waypoints along one fixed curve (2 s apart), its variance
(eqs. 8–13, with :math:`l_k = N_\lambda/\alpha_l`) and its weights (eqs. 5–6), and draws
:func:`~vmwbc.views.figures.fig1_variance_and_weights`: nothing is simulated, and most of the
time of a move (a second or two) goes to drawing the picture; the panel keeps the last redraw's
wall time as ``redraw_seconds``.
"""

from __future__ import annotations

import io
from time import perf_counter

import numpy as np
from matplotlib import pyplot as plt
from matplotlib.figure import Figure

from vmwbc.method.trajectory import WaypointTrajectory
from vmwbc.views.figures import fig1_variance_and_weights

#: The slider ranges: (smallest, largest) of each argument of :func:`draw_fig1`.
RANGES = {"n_waypoints": (2, 15), "alpha_l": (1.0, 100.0), "beta": (0.1, 10.0),
          "max_scaled_variance": (0.5, 0.999)}


def explorer_trajectory(n_waypoints: int, alpha_l: float) -> WaypointTrajectory:
    """A trajectory through ``n_waypoints`` points of one 3D curve, 2 s apart, with ``alpha_l``."""
    s = np.linspace(0.0, 1.0, int(n_waypoints))
    waypoints = np.column_stack([0.45 * s, 0.35 * s + 0.1 * np.sin(2.0 * np.pi * s),
                                 0.2 * np.sin(np.pi * s)])
    return WaypointTrajectory(waypoints, 2.0 * np.arange(len(s)), alpha_l=alpha_l,
                              sample_period=0.02)


def draw_fig1(n_waypoints: int = 4, alpha_l: float = 10.0, beta: float = 1.0,
              max_scaled_variance: float = 0.99) -> Figure:
    """Fig. 1 for a trajectory of :func:`explorer_trajectory`, with ``beta`` and the clamp."""
    return fig1_variance_and_weights(explorer_trajectory(n_waypoints, alpha_l), beta,
                                     max_scaled_variance)


def fig1_sliders() -> object:
    """Sliders for N_λ, α_l, β and the clamp over :func:`draw_fig1`'s figure, redrawn on each move.

    Returns an ``ipywidgets.VBox``: the four sliders, then the figure as a PNG in an
    ``ipywidgets.Image`` (its last :class:`~matplotlib.figure.Figure` is the box's ``figure``, the
    wall time of that redraw its ``redraw_seconds``).
    The picture is not shown through an ``ipywidgets.Output`` widget (``interact``): a notebook
    runner (nbclient, so ``jupyter nbconvert --execute``) copies each output an Output widget
    captures back to the kernel on the channel where the cell's reply comes, and then at times
    misses that reply and waits for ever. An Image widget's value only goes from the kernel out.
    """
    import ipywidgets as widgets

    low, high = RANGES["n_waypoints"]
    controls = {
        "n_waypoints": widgets.IntSlider(4, low, high, description="N_λ"),
        "alpha_l": widgets.FloatLogSlider(10.0, min=0.0, max=2.0, description="α_l"),
        "beta": widgets.FloatLogSlider(1.0, min=-1.0, max=1.0, description="β"),
        "max_scaled_variance": widgets.FloatSlider(
            0.99, min=RANGES["max_scaled_variance"][0], max=RANGES["max_scaled_variance"][1],
            step=0.001, description="clamp"),
    }
    picture = widgets.Image(format="png")
    panel = widgets.VBox([*controls.values(), picture])

    def redraw(_change: object = None) -> None:
        start = perf_counter()
        figure = draw_fig1(**{name: control.value for name, control in controls.items()})
        png = io.BytesIO()
        figure.savefig(png, format="png", bbox_inches="tight")
        plt.close(figure)  # shown by the Image widget only, not again by the notebook's backend
        picture.value = png.getvalue()
        panel.figure = figure
        panel.redraw_seconds = perf_counter() - start

    for control in controls.values():
        control.observe(redraw, names="value")
    redraw()
    return panel
