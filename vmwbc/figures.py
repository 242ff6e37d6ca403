"""Figures in the layout of the paper: Fig. 1 (a trajectory, its variance and its weights)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from vmwbc.trajectory import WaypointTrajectory

DOF_NAMES = ("x", "y", "z")
DOF_COLORS = ("tab:red", "tab:green", "tab:blue")


def fig1_variance_and_weights(trajectory: WaypointTrajectory, beta: float = 1.0) -> Figure:
    """Fig. 1: the 3D path with its waypoints and variance, and the weight of each DoF over time.

    Left, the path coloured by its total scaled variance, with a tube of one standard deviation
    per DoF drawn as error bars; right, for each DoF, the scaled variance V̄ (eq. 5) and the
    weight (1 − V̄)/β (eq. 6) against time.
    """
    times, path = trajectory.sample_times, trajectory.path
    variance = trajectory.variance_profile
    weights = trajectory.weights(times, beta=beta)
    scaled = 1.0 - beta * weights  # V̄ of eq. 5, read back from eq. 6

    figure = plt.figure(figsize=(11, 5), layout="constrained")
    grid = figure.add_gridspec(3, 2, width_ratios=(1.2, 1.0))
    ax3d = figure.add_subplot(grid[:, 0], projection="3d")
    colour = ax3d.scatter(*path.T, c=scaled.sum(axis=1), cmap="viridis", s=4)
    step = max(1, len(times) // 40)
    std = np.sqrt(variance[::step])
    for (x, y, z), (sx, sy, sz) in zip(path[::step], std, strict=True):
        ax3d.plot([x - sx, x + sx], [y, y], [z, z], color="0.6", lw=0.6)
        ax3d.plot([x, x], [y - sy, y + sy], [z, z], color="0.6", lw=0.6)
        ax3d.plot([x, x], [y, y], [z - sz, z + sz], color="0.6", lw=0.6)
    ax3d.scatter(*trajectory.waypoints.T, color="k", s=40, label="waypoints")
    ax3d.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", title="path, waypoints and ±σ")
    ax3d.legend(loc="upper left")
    figure.colorbar(colour, ax=ax3d, shrink=0.6, label="Σ scaled variance")

    for k, name in enumerate(DOF_NAMES[: path.shape[1]]):
        ax = figure.add_subplot(grid[k, 1])
        ax.plot(times, scaled[:, k], color=DOF_COLORS[k], ls="--",
                label=f"scaled variance $\\bar V_{name}$")
        ax.plot(times, weights[:, k], color=DOF_COLORS[k], label=f"weight $w_{name}$")
        for t in trajectory.times:
            ax.axvline(t, color="0.8", lw=0.8, zorder=0)
        ax.set(ylim=(-0.05, 1.05 / beta), ylabel=name)
        ax.legend(loc="upper right", fontsize=7)
    ax.set_xlabel("time [s]")
    return figure
