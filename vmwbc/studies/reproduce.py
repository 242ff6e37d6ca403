"""``vmwbc reproduce``: the paper's results, from Fig. 1 to the three scenarios of §IV.

Each scenario of §III runs with static and with variable weights, and, beyond the paper, with strict
priorities (static weights inside the default levels, balance ≻ hands and posture). Each run's
metrics are written as JSON and its every control step as a Rerun recording (``.rrd``); each
scenario's three runs are drawn as a figure in the layout of Figs. 3(c)–5(c); the claims of §IV,
checked against the static and variable metrics, make a Markdown table, with each run's numbers and
what the strict runs measured (the paper claims nothing of them). Runs go in parallel on the
machine's cores; every output is written to a temporary name and moved into place, so a failed or
interrupted reproduction leaves no half-written file. An output that cannot be written (a full disk)
is named in the report's ``failed_outputs`` and the reproduction goes on: every other output is
kept.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import matplotlib
import numpy as np
from tqdm import tqdm

from vmwbc.files import OutputError, save_json, save_text, write_atomically
from vmwbc.method.trajectory import WaypointTrajectory
from vmwbc.runs.claims import check_claims, results_table
from vmwbc.runs.runner import RunResult, run_scenario
from vmwbc.runs.scenario import Scenario, load_scenario
from vmwbc.runs.stack import ALL_WEIGHTINGS, WEIGHTINGS

#: Fig. 1 of the paper: a 3D trajectory through 4 waypoints (positions in m, times in s).
FIG1_WAYPOINTS = np.array(
    [[0.0, 0.0, 0.0], [0.10, 0.25, 0.10], [0.30, 0.15, 0.25], [0.45, 0.35, 0.05]]
)
FIG1_TIMES = np.array([0.0, 2.0, 4.0, 6.0])
#: The scenarios of §III, in the paper's order.
PAPER_SCENARIOS = ("constrained_configuration", "workspace_violation", "balance_perturbation")
#: What ``vmwbc reproduce`` runs: the paper's scenarios, and the balance perturbation with hard
#: CoP limits, the controller option reported beside it (docs/conventions.md).
REPRODUCED = (*PAPER_SCENARIOS, "balance_perturbation_cop_limits")


@dataclass(frozen=True)
class RunJob:
    """One run of a reproduction: a scenario, a weighting, where its outputs go (if anywhere)."""

    scenario: Scenario
    weights: str
    out: Path | None
    qp: str = "dense"

    @property
    def stem(self) -> str:
        """The run's file name without suffix, e.g. ``workspace_violation_static``."""
        return f"{self.scenario.name}_{self.weights}"


def run_job(job: RunJob) -> tuple[RunResult, list[str]]:
    """Run one job; with an output folder, write its metrics JSON and its Rerun recording.

    Returns:
        The run, and a message for each of its outputs that could not be written (the others
        are kept: a recording that fails never stops the run nor its JSON).
    """
    if job.out is None:
        return run_scenario(job.scenario, job.weights, qp=job.qp), []
    from vmwbc.views.recorder import Recorder
    from vmwbc.views.sinks import file_recording

    failed = []
    try:
        recorders = [Recorder(file_recording(job.out / f"{job.stem}.rrd",
                                             recording_name=job.stem))]
    except OutputError as error:
        failed, recorders = [str(error)], []
    result = run_scenario(job.scenario, job.weights, qp=job.qp, observers=recorders)
    keep_going(failed, save_json, job.out / f"{job.stem}.json", result.metrics)
    failed += [str(recorder.error) for recorder in recorders if recorder.error is not None]
    return result, failed


def recorded_runs(scenario: Scenario, folder: Path) -> dict[str, RunResult]:
    """Run ``scenario`` with static and with variable weights, each recorded by a
    :class:`Recorder` into ``folder/NAME_WEIGHTS.rrd``: the two runs §IV compares.

    Each run is ``run_scenario(scenario, weights, observers=[Recorder(file_recording(path))])``.

    Returns:
        The runs by weighting, ``{"static": ..., "variable": ...}``.
    """
    from vmwbc.views.recorder import Recorder
    from vmwbc.views.sinks import file_recording

    runs = {}
    for weights in WEIGHTINGS:
        name = f"{scenario.name}_{weights}"
        recorder = Recorder(file_recording(Path(folder) / f"{name}.rrd", recording_name=name))
        runs[weights] = run_scenario(scenario, weights, observers=[recorder])
    return runs


def keep_going(failed: list[str], write: Callable[..., Path | None], *args: object,
               ) -> Path | None:
    """``write(*args)``, or ``None`` if its output could not be written: then why is added to
    ``failed``, and the caller goes on."""
    try:
        return write(*args)
    except OutputError as error:
        failed.append(str(error))
        return None


def run_jobs(work: Sequence[RunJob], jobs: int, description: str,
             failed: list[str] | None = None) -> list[RunResult]:
    """Run ``work`` on ``jobs`` processes with a progress bar; the results in ``work``'s order.

    The runs' outputs that could not be written are named on the progress bar and added to
    ``failed``.
    """
    results: dict[int, RunResult] = {}
    with (ProcessPoolExecutor(max_workers=max(1, jobs)) as pool,
          tqdm(total=len(work), desc=description, unit="run") as bar):
        futures = {pool.submit(run_job, job): i for i, job in enumerate(work)}
        for future in as_completed(futures):
            i = futures[future]
            results[i], outputs_failed = future.result()
            bar.update()
            bar.write(f"{work[i].stem}: {results[i].metrics['status']} in "
                      f"{results[i].metrics['wall_time_s']:.1f} s")
            for message in outputs_failed:
                bar.write(f"{work[i].stem}: output failed: {message}")
            if failed is not None:
                failed += outputs_failed
    return [results[i] for i in range(len(work))]


def fig1(out: Path) -> Path:
    """Fig. 1 of the paper, the GP variance of a 4-waypoint trajectory and its weights."""
    from vmwbc.views.figures import fig1_variance_and_weights

    target = out / "fig1_variance_and_weights.png"
    figure = fig1_variance_and_weights(WaypointTrajectory(FIG1_WAYPOINTS, FIG1_TIMES))
    write_atomically(target, lambda path: figure.savefig(path, dpi=120))
    return target


def save_scenario_figure(scenario: Scenario, results: dict[str, RunResult], out: Path) -> Path:
    """The scenario's figure in the layout of Figs. 3(c)–5(c): static, variable, strict."""
    from vmwbc.model.robot import load_robot
    from vmwbc.views.figures import scenario_figure as draw

    figure = draw(scenario.title, {w: results[w].samples for w in ALL_WEIGHTINGS},
                  scenario.goal_margin,
                  robot=load_robot() if scenario.claims == "constrained_configuration" else None,
                  cop=scenario.claims == "balance_perturbation")
    target = out / f"{scenario.name}.png"
    write_atomically(target, lambda path: figure.savefig(path, dpi=100))
    return target


def reproduce(
    out: Path,
    scenarios: Sequence[str] | None = None,
    qp: str = "dense",
    jobs: int = 2,
    progress: Callable[[str], None] = print,
) -> dict[str, object]:
    """Run the scenarios (:data:`REPRODUCED` by default) the three ways; write the runs, figures
    and the results' tables into ``out``.

    Returns:
        A dict with ``"runs"`` (each run's metrics), ``"claims"`` (each a dict with
        ``"scenario"``, ``"claim"`` and ``"holds"``), ``"table"``, and ``"failed_outputs"`` (a
        message for each output not written).
    """
    matplotlib.use("Agg")
    loaded = [load_scenario(name) for name in (scenarios or REPRODUCED)]
    failed: list[str] = []
    written = keep_going(failed, fig1, out)
    if written:
        progress(f"Fig. 1: {written}")
    work = [RunJob(scenario, weights, out, qp) for scenario in loaded
            for weights in ALL_WEIGHTINGS]
    done = run_jobs(work, jobs, "scenario runs", failed)
    results = {(job.scenario.name, job.weights): result
               for job, result in zip(work, done, strict=True)}
    for scenario in loaded:
        by_weights = {w: results[scenario.name, w] for w in ALL_WEIGHTINGS}
        written = keep_going(failed, save_scenario_figure, scenario, by_weights, out)
        if written:
            progress(f"{scenario.title}: {written}")
    runs = [results[job.scenario.name, job.weights].metrics for job in work]
    claims = check_claims(runs)
    table = results_table(runs, claims)
    keep_going(failed, save_text, out / "results.md", table)
    return {"runs": runs, "claims": claims, "table": table, "failed_outputs": failed}
