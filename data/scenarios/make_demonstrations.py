r"""Write the demonstrations of ``constrained_configuration_demonstrated.toml``, deterministically.

    .venv/bin/python data/scenarios/make_demonstrations.py

Each hand's demonstrations are its trajectory in ``constrained_configuration`` (the same
waypoints, times and profile, from the hand's initial position on the simulated iCub), each moved
by a smooth offset along the chord of every segment that vanishes at the waypoints:

.. math::  \mathbf{r}_d(t) = \mathbf{r}(t) + f_d \sin^2(\pi\tau)\,(\lambda_{j+1} - \lambda_j),
           \quad f_d = A \cos(2\pi d / n),\quad d = 0 \dots n - 1,

with τ the fraction of segment j done at t (0 at :math:`\lambda_j`, 1 at :math:`\lambda_{j+1}`).
Demonstration d runs ahead of the trajectory (:math:`f_d > 0`) or behind it (:math:`f_d < 0`),
by up to :data:`AHEAD` of the segment half-way along it, and every demonstration passes through
every waypoint at its time, at rest relative to the trajectory (the offset's slope is zero
there). The :math:`f_d` sum to zero, so the demonstrations' mean is the trajectory itself, and
their variance per DoF is :math:`A^2 \frac{n}{2(n-1)} \sin^4(\pi\tau)\,\Delta_k^2` for a segment
that moves :math:`\Delta_k` along DoF k: like the GP's σ_k² (eq. 12), it grows with how far the
hand travels along that DoF. No random numbers: the files are the same on every machine.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vmwbc.model.robot import load_robot
from vmwbc.runs.scenario import load_scenario
from vmwbc.runs.stack import hand_tasks
from vmwbc.sim.world import World

#: The scenario whose trajectories are demonstrated.
SOURCE = "constrained_configuration"
#: The number of demonstrations n of each hand.
DEMONSTRATIONS = 5
#: A: how far ahead of the trajectory the first demonstration runs half-way along a segment, as
#: a fraction of the segment's chord.
AHEAD = 0.25
#: The time between rows, s: every waypoint time of the source scenario is a multiple of it.
ROW_PERIOD = 0.05
#: Where the files go: beside this script and the scenario file that names them.
FOLDER = Path(__file__).resolve().parent


def offsets(times: np.ndarray, waypoint_times: np.ndarray, waypoints: np.ndarray) -> np.ndarray:
    """Each demonstration's offset from the trajectory at ``times``, (n, N, 3)."""
    segment = np.clip(np.searchsorted(waypoint_times, times, side="right") - 1, 0,
                      len(waypoint_times) - 2)
    tau = (times - waypoint_times[segment]) / np.diff(waypoint_times)[segment]
    chord = np.diff(waypoints, axis=0)[segment]
    factors = AHEAD * np.cos(2.0 * np.pi * np.arange(DEMONSTRATIONS) / DEMONSTRATIONS)
    return factors[:, None, None] * (np.sin(np.pi * tau) ** 2)[None, :, None] * chord[None]


def main() -> None:
    scenario = load_scenario(SOURCE)
    robot = load_robot()
    with World(robot) as world:
        q0, _ = world.state()
    for task in hand_tasks(scenario, robot, q0, "variable"):
        trajectory = task.trajectory
        times = np.round(np.linspace(0.0, trajectory.end_time,
                                     round(trajectory.end_time / ROW_PERIOD) + 1), 2)
        paths = trajectory.sample(times).position[None] + offsets(
            times, trajectory.times, trajectory.waypoints)
        table = np.column_stack([times, paths.transpose(1, 0, 2).reshape(len(times), -1)])
        columns = ", ".join(["t", *(f"{axis}_{d + 1}" for d in range(DEMONSTRATIONS)
                                    for axis in "xyz")])
        header = (f"{DEMONSTRATIONS} demonstrations of the {task.name} task of {SOURCE}, made "
                  f"by make_demonstrations.py (beside this file).\nTime (s), then each "
                  f"demonstration's world position (m).\n{columns}")
        target = FOLDER / f"{SOURCE}_demonstrated_{task.name}.csv"
        np.savetxt(target, table, fmt=["%.2f"] + ["%.6f"] * (table.shape[1] - 1),
                   delimiter=", ", header=header, comments="# ")
        print(f"wrote {target} ({len(times)} rows)")


if __name__ == "__main__":
    main()
