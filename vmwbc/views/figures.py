"""Figures in the layout of the paper: Fig. 1 (a trajectory, its variance and its weights) and
Figs. 3(c)–5(c) (a scenario's task weights, errors, distances to goal and more, static beside
variable), and a small figure of the same comparison for the course's scenario exercise."""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from vmwbc.frames import FREE_FLYER_NQ, LEFT_ARM_JOINTS
from vmwbc.method.trajectory import WaypointTrajectory
from vmwbc.model.robot import Robot
from vmwbc.runs.monitor import MAX_FOOT_TILT_DEG, RunSeries, StepSample, hand_series

DOF_NAMES = ("x", "y", "z")
DOF_COLORS = ("tab:red", "tab:green", "tab:blue")


def fig1_variance_and_weights(trajectory: WaypointTrajectory, beta: float = 1.0,
                              max_scaled_variance: float = 0.99) -> Figure:
    """Fig. 1: the 3D path with its waypoints and variance, and the weight of each DoF over time.

    Left, the path coloured by its total scaled variance, with a tube of one standard deviation
    per DoF drawn as error bars; right, for each DoF, the scaled variance V̄ (eq. 5) and the
    weight (1 − V̄)/β (eq. 6) against time.
    """
    times, path = trajectory.sample_times, trajectory.path
    variance = trajectory.variance_profile
    weights = trajectory.weights(times, beta=beta, max_scaled_variance=max_scaled_variance)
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


HAND_STYLES = {"left_hand": "-", "right_hand": "--"}


def scenario_figure(
    title: str,
    runs: dict[str, list[StepSample]],
    goal_margin: float,
    robot: Robot | None = None,
    cop: bool = False,
) -> Figure:
    """Figs. 3(c)–5(c): one column per weighting ('static', 'variable', 'strict'), one row per
    quantity.

    Rows: the hand tasks' weights per DoF (eq. 6), their errors ε per DoF, their distances to
    goal with the goal margin (a circle where a task was deactivated); with ``robot``, the
    left-arm joints against their limits (Fig. 3(c)); with ``cop``, the commanded and measured
    CoP against the polygon of support (Fig. 5(c)). Left hand solid, right hand dashed.
    """
    rows = 3 + (robot is not None) + cop
    figure, axes = plt.subplots(rows, len(runs), figsize=(6 * len(runs), 2.4 * rows),
                                layout="constrained", squeeze=False)
    figure.suptitle(title)
    for column, (weights, samples) in enumerate(runs.items()):
        t = np.array([sample.t for sample in samples])
        ax_w, ax_e, ax_d = axes[:3, column]
        ax_w.set_title("strict priorities, static weights" if weights == "strict"
                       else f"{weights} weights")
        for hand, style in HAND_STYLES.items():
            if hand not in samples[0].hands:
                continue
            weight = hand_series(samples, hand, "weights")
            error = hand_series(samples, hand, "error")
            for k, dof in enumerate(DOF_NAMES):
                label = f"{hand.split('_')[0]} {dof}"
                ax_w.plot(t, weight[:, k], style, color=DOF_COLORS[k], label=label)
                ax_e.plot(t, error[:, k] * 100, style, color=DOF_COLORS[k], label=label)
            distance = hand_series(samples, hand, "distance_to_goal")
            active = hand_series(samples, hand, "active")
            ax_d.plot(t, distance * 100, style, color="k", label=hand.replace("_", " "))
            if not active.all():
                # deactivated at the step before the first inactive sample (the runner
                # deactivates a task after measuring the step that brought it within the margin)
                off = int(np.argmin(active)) - 1
                ax_d.plot(t[off], distance[off] * 100, "o", color="tab:orange")
        ax_d.axhline(goal_margin * 100, color="tab:orange", lw=0.8, label="goal margin")
        ax_w.set(ylabel="weight $w$")
        ax_e.set(ylabel="error ε [cm]")
        ax_d.set(ylabel="distance to goal [cm]", yscale="log")
        for ax in (ax_w, ax_d):
            ax.legend(fontsize=6, ncol=2, loc="upper right")
        row = 3
        if robot is not None:
            ax = axes[row, column]
            for k, name in enumerate(LEFT_ARM_JOINTS):
                i = robot.joint_names.index(name)
                colour = f"C{k}"
                angles = [sample.q[FREE_FLYER_NQ + i] for sample in samples]
                ax.plot(t, np.degrees(angles), color=colour,
                        label=name)
                for limit in (robot.position_lower[i], robot.position_upper[i]):
                    ax.axhline(np.degrees(limit), color=colour, ls=":", lw=0.8)
            ax.set(ylabel="left arm [°]")
            ax.legend(fontsize=6, ncol=2, loc="upper right")
            row += 1
        axes[row - 1, column].set_xlabel("time [s]")
        if cop:
            ax = axes[row, column]
            polygon = samples[0].support_polygon
            ax.fill(*polygon.T, color="0.9", label="polygon of support")
            commanded = np.array([sample.commanded_cop for sample in samples])
            measured = np.array([sample.measured_cop for sample in samples])
            ax.plot(*commanded.T, color="tab:red", lw=0.8, label="commanded CoP")
            ax.plot(*measured.T, color="tab:blue", lw=0.8, label="measured CoP")
            ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal")
            ax.legend(fontsize=6, loc="upper right")
    return figure


WEIGHTING_STYLES = {"static": "-", "variable": "--"}
HAND_COLORS = {"left_hand": "tab:purple", "right_hand": "tab:blue"}


def static_vs_variable_figure(runs: Mapping[str, RunSeries], goal_margin: float) -> Figure:
    """A small Figs. 3(c)–5(c): the runs of one scenario on shared axes, static solid, variable
    dashed, one colour per hand.

    Rows: each hand's distance to its goal against the goal margin; its task error ‖ε‖ (eq. 3's
    ε, reference minus position); the commanded CoP's margin inside the polygon of support
    (below zero it is outside); the largest foot tilt against the 5° at which balance is lost.

    Args:
        runs: a weighting ('static', 'variable') → that run's series.
        goal_margin: the distance within which a goal is reached, m.
    """
    figure, (ax_d, ax_e, ax_c, ax_f) = plt.subplots(4, 1, figsize=(6, 6.4), sharex=True,
                                                    layout="constrained")
    for weights, series in runs.items():
        style = WEIGHTING_STYLES[weights]
        for hand, distance in series.distance_to_goal.items():
            label = f"{weights}, {hand.replace('_', ' ')}"
            ax_d.plot(series.t, distance * 100, style, color=HAND_COLORS[hand], label=label)
            ax_e.plot(series.t, series.task_error[hand] * 100, style, color=HAND_COLORS[hand],
                      label=label)
        ax_c.plot(series.t, series.cop_margin_m * 100, style, color="k", label=weights)
        ax_f.plot(series.t, series.foot_tilt_deg, style, color="k", label=weights)
    for ax, limit, label in ((ax_d, goal_margin * 100, "goal margin"),
                             (ax_c, 0.0, "edge of the support"),
                             (ax_f, MAX_FOOT_TILT_DEG, "balance lost")):
        ax.axhline(limit, color="tab:red", ls=":", lw=1.0, label=label)
    ax_d.set(ylabel="distance to\ngoal [cm]", yscale="log")
    ax_e.set(ylabel="task error\n‖ε‖ [cm]")
    ax_c.set(ylabel="CoP margin\n[cm]")
    ax_f.set(ylabel="foot tilt [°]", xlabel="time [s]")
    for ax in (ax_d, ax_e, ax_c, ax_f):
        ax.legend(fontsize=6, ncol=2, loc="best")
    return figure
