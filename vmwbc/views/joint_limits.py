"""The left arm's joints against their limits (§IV-A, Fig. 3(c)), static beside variable.

§IV-A says that under static weights the left-arm joints move to their limits, and that under
variable weights the right hand's weight rises first and makes them deviate: "These deviations
pull the left arm DoF away from their limit values, freeing these articulations for the left hand
movement when its weight increases." This module reads both halves from runs' samples: for each
joint and each of its two limits, the time intervals it spends within
:data:`~vmwbc.runs.claims.AT_LIMIT_DEG` of it (:func:`limit_table`), its distance to the limit at
chosen instants, such as the instants a hand's weight rises back (:func:`weight_rises`), and a
figure of each joint's distance to its nearer limit against time (:func:`limit_figure`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from vmwbc.frames import FREE_FLYER_NQ, LEFT_ARM_JOINTS
from vmwbc.model.robot import Robot
from vmwbc.runs.claims import AT_LIMIT_DEG
from vmwbc.runs.monitor import StepSample, hand_series, sample_times
from vmwbc.views.figures import WEIGHTING_STYLES
from vmwbc.views.verdicts import degrees

LIMITS = ("lower", "upper")


@dataclass(frozen=True)
class LimitDistances:
    """How far each joint is from each of its limits at every sample of a run, degrees.

    Attributes:
        t: (N,) the samples' times, s.
        joints: the joints, in the order of the columns.
        distance: {'lower': (N, J) angle above the lower limit,
            'upper': (N, J) angle below the upper limit}.
    """

    t: np.ndarray
    joints: tuple[str, ...]
    distance: dict[str, np.ndarray]

    def nearer(self) -> np.ndarray:
        """(N, J) the distance to the nearer limit."""
        return np.minimum(self.distance["lower"], self.distance["upper"])

    def at(self, instants: Sequence[float]) -> dict[str, np.ndarray]:
        """The distances at the samples nearest to ``instants``: {limit: (len(instants), J)}."""
        rows = [int(np.argmin(np.abs(self.t - instant))) for instant in instants]
        return {limit: distance[rows] for limit, distance in self.distance.items()}


def limit_distances(samples: Sequence[StepSample], robot: Robot,
                    joints: Sequence[str] = LEFT_ARM_JOINTS) -> LimitDistances:
    """Each of ``joints``' distance to its lower and to its upper limit over a run, degrees."""
    index = [robot.joint_names.index(name) for name in joints]
    angles = np.array([sample.q[FREE_FLYER_NQ:][index] for sample in samples])
    return LimitDistances(
        t=sample_times(samples), joints=tuple(joints),
        distance={"lower": np.degrees(angles - robot.position_lower[index]),
                  "upper": np.degrees(robot.position_upper[index] - angles)})


def intervals(t: np.ndarray, inside: np.ndarray) -> list[tuple[float, float]]:
    """The (first, last) sample times of each run of consecutive samples where ``inside``."""
    edges = np.diff(np.concatenate([[0], inside.astype(int), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(float(t[a]), float(t[b])) for a, b in zip(starts, stops, strict=True)]


def weight_rises(samples: Sequence[StepSample], hand: str, level: float = 0.5) -> np.ndarray:
    """The instants the weight of ``hand`` rises back through ``level`` of its largest value 1/β.

    The weight is that of the hand's DoF whose weight falls lowest during the run (eq. 6: the DoF
    along which its trajectory varies most); a static run's weights never move, and have none.
    """
    t, weights = sample_times(samples), hand_series(samples, hand, "weights")
    weight = weights[:, np.argmin(weights.min(axis=0))]
    threshold = level * weight.max()
    return t[1:][(weight[:-1] < threshold) & (weight[1:] >= threshold)]


def limit_table(runs: dict[str, LimitDistances], instants: Sequence[float] = (),
                within_deg: float = AT_LIMIT_DEG) -> str:
    """Markdown: each joint and limit that some run comes within ``within_deg`` of, per run the
    share of its time there and the intervals, and the distance to that limit at ``instants``."""
    header = ["Joint", "Limit", *(f"{weights}: time at it" for weights in runs),
              *(f"at {instant:.2f} s, {weights} [°]" for instant in instants for weights in runs)]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    first = next(iter(runs.values()))
    for k, joint in enumerate(first.joints):
        for limit in LIMITS:
            near = {weights: run.distance[limit][:, k] <= within_deg
                    for weights, run in runs.items()}
            if not any(inside.any() for inside in near.values()):
                continue
            cells = [joint, limit]
            for weights, run in runs.items():
                spans = ", ".join(f"{a:.2f}–{b:.2f} s" for a, b in intervals(run.t, near[weights]))
                cells.append(f"{near[weights].mean():.0%} ({spans or 'never'})")
            at = {weights: run.at(instants)[limit][:, k] for weights, run in runs.items()}
            cells += [degrees(at[weights][i], 1) for i in range(len(instants)) for weights in runs]
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def limit_figure(runs: dict[str, LimitDistances], instants: Sequence[float] = (),
                 within_deg: float = AT_LIMIT_DEG) -> Figure:
    """One row per joint: its distance to its nearer limit against time, one line per run
    (static solid, variable dashed), the ``within_deg`` band shaded and ``instants`` marked."""
    first = next(iter(runs.values()))
    figure, axes = plt.subplots(len(first.joints), 1, figsize=(8, 1.8 * len(first.joints)),
                                sharex=True, layout="constrained", squeeze=False)
    for k, (ax, joint) in enumerate(zip(axes[:, 0], first.joints, strict=True)):
        for weights, run in runs.items():
            ax.plot(run.t, run.nearer()[:, k], WEIGHTING_STYLES.get(weights, "-"), label=weights)
        ax.axhspan(0.0, within_deg, color="tab:red", alpha=0.2, lw=0)
        for instant in instants:
            ax.axvline(instant, color="0.5", lw=0.8, ls=":")
        ax.set(ylabel=f"{joint}\nto limit [°]", ylim=(0.0, None))
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    return figure
