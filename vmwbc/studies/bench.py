"""``vmwbc bench``: where a control step's time goes, the fast path beside the cvxpy reference;
``vmwbc bench --study FILE``: a study's runs per minute on the local pool and on Dask.

Three runs of each scenario, in one process:

1. a plain run (the fast path, no recording): each control step's phases, as a user's run has
   them, and the real-time factor without recording;
2. the same run with a Rerun recording: the real-time factor with it;
3. a comparison run, where every control step's state is also solved by the cvxpy formulation of
   the same QP: the two paths' times on the same states, side by side, so that their ratio means
   something on a noisy machine, and the largest difference between their torques, the check
   that they compute the same solution. There the fast path runs between two cvxpy solves, which
   leave the caches cold, so its times are longer than in the plain run: the ratio is a
   conservative one. The same states are solved by the strict hierarchy too
   (:class:`~vmwbc.wbc.cascade.StrictWholeBodyQP`, its default levels), on its fast path and as
   the cvxpy cascade: its control step beside the soft fast path's, as a ratio, and the largest
   difference between its two paths' torques.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from vmwbc.runs.control_loop import ControlStep
from vmwbc.runs.monitor import StepSample
from vmwbc.runs.runner import RunEvent, RunSetup, run_scenario
from vmwbc.runs.scenario import load_scenario
from vmwbc.studies.engine import run_study, without_wall_clock
from vmwbc.studies.study import Study
from vmwbc.wbc.cascade import StrictWholeBodyQP
from vmwbc.wbc.controller import QPSolution, WholeBodyQP

#: The speed targets: fast control step (model + assembly + solve) median, ms; the least
#: ratio of the cvxpy path's control step to the fast one's; the largest relative τ difference;
#: the least real-time factor of a run with recording, and the most wall time a
#: recording may add.
TARGETS = {"fast_control_step_ms": 0.3, "speedup": 6.0, "tau_difference": 1e-6,
           "real_time_factor": 2.0, "recording_overhead": 1.25}
#: The controllers the comparison run solves each state with, beside the run's own fast path:
#: each one's name, its path and whether it is the strict hierarchy.
COMPARED = (("cvxpy", "cvxpy", False), ("strict", "dense", True),
            ("strict cvxpy", "cvxpy", True))


@dataclass
class StepTimes:
    """A run observer that keeps the time of each phase of every control step, in ms."""

    times_ms: dict[str, list[float]] = field(default_factory=lambda: {
        "model update": [], "fast assembly": [], "fast solve": [],
        "of which DAQP itself": [], "physics": []})

    def start(self, setup: RunSetup) -> None:
        """Nothing to prepare."""

    def step(self, sample: StepSample, step: ControlStep) -> None:
        """Keep the step's phase times."""
        for name, seconds in [("model update", step.model_time_s),
                              ("fast assembly", step.solution.assembly_time_s),
                              ("fast solve", step.solution.solve_time_s),
                              ("of which DAQP itself", step.solution.solver_time_s),
                              ("physics", step.physics_time_s)]:
            self.times_ms[name].append(seconds * 1e3)

    def event(self, event: RunEvent) -> None:
        """Events do not matter here."""

    def finish(self, metrics: dict[str, object]) -> None:
        """Nothing to close."""

    def control_steps_ms(self, path: str = "fast") -> np.ndarray:
        """Model update + assembly + solve of each step on ``path`` ('fast' or 'cvxpy')."""
        return (np.array(self.times_ms["model update"])
                + np.array(self.times_ms[f"{path} assembly"])
                + np.array(self.times_ms[f"{path} solve"]))


@dataclass
class PathComparison(StepTimes):
    """Step times, and every step's state re-solved by the cvxpy path and by both paths of the
    strict hierarchy, timed, their torques compared."""

    tau_difference: float = 0.0
    strict_tau_difference: float = 0.0
    controllers: dict[str, WholeBodyQP] = field(default_factory=dict)

    def start(self, setup: RunSetup) -> None:
        """Build the other controllers over the run's own tasks."""
        for name, path, strict in COMPARED:
            settings = replace(setup.controller.settings, qp=path)
            kind = StrictWholeBodyQP if strict else WholeBodyQP
            self.controllers[name] = kind(setup.robot, setup.controller.tasks, settings)
            self.times_ms.update({f"{name} assembly": [], f"{name} solve": []})

    def step(self, sample: StepSample, step: ControlStep) -> None:
        """Solve the step's state with each controller; keep the times and the τ differences."""
        super().step(sample, step)
        solutions = {}
        for name, controller in self.controllers.items():
            solutions[name] = controller.solve(step.state, step.t)
            self.times_ms[f"{name} assembly"].append(solutions[name].assembly_time_s * 1e3)
            self.times_ms[f"{name} solve"].append(solutions[name].solve_time_s * 1e3)
        self.tau_difference = max(self.tau_difference,
                                  relative_difference(solutions["cvxpy"], step.solution))
        self.strict_tau_difference = max(
            self.strict_tau_difference,
            relative_difference(solutions["strict cvxpy"], solutions["strict"]))


def relative_difference(reference: QPSolution, fast: QPSolution) -> float:
    """‖τ_reference − τ_fast‖ / ‖τ_fast‖, 0 unless both were solved."""
    if not (fast.success and reference.success):
        return 0.0
    return float(np.linalg.norm(reference.tau - fast.tau) / np.linalg.norm(fast.tau))


@dataclass
class TimedObserver:
    """Wraps an observer and adds up the wall time spent in it."""

    inner: object
    seconds: float = 0.0

    def _timed(self, method: str, *args: object) -> None:
        start = time.perf_counter()
        getattr(self.inner, method)(*args)
        self.seconds += time.perf_counter() - start

    def start(self, setup: RunSetup) -> None:
        self._timed("start", setup)

    def step(self, sample: StepSample, step: ControlStep) -> None:
        self._timed("step", sample, step)

    def event(self, event: RunEvent) -> None:
        self._timed("event", event)

    def finish(self, metrics: dict[str, object]) -> None:
        self._timed("finish", metrics)


def _summary(values: list[float] | np.ndarray) -> dict[str, float]:
    return {"median_ms": float(np.median(values)), "p95_ms": float(np.percentile(values, 95))}


def bench_scenario(name: str, weights: str = "variable") -> dict[str, object]:
    """A plain run's phase times, the real-time factors, and both paths on the same states."""
    from vmwbc.views.recorder import Recorder
    from vmwbc.views.sinks import file_recording

    scenario = load_scenario(name)
    # Both real-time factors are of the whole run: loading the robot, the run, the recording.
    plain = StepTimes()
    start = time.perf_counter()
    plain_metrics = run_scenario(scenario, weights, observers=[plain]).metrics
    plain_wall = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as folder:
        recorder = TimedObserver(Recorder(file_recording(Path(folder) / "bench.rrd")))
        start = time.perf_counter()
        recorded = run_scenario(scenario, weights, observers=[recorder]).metrics
        recorded_wall = time.perf_counter() - start
    comparison = PathComparison()
    run_scenario(scenario, weights, observers=[comparison])

    phases = {phase: _summary(values) for phase, values in plain.times_ms.items()}
    # Recording buffers each step and sends columns in chunks: only its mean per step is known.
    phases["recording (mean)"] = {
        "median_ms": recorder.seconds * 1e3 / recorded["qp"]["steps"], "p95_ms": None}
    fast = plain.control_steps_ms()
    side_by_side = {path: comparison.control_steps_ms(path)
                    for path in ("fast", *(name for name, _, _ in COMPARED))}
    return {
        "scenario": name, "weights": weights, "steps": len(fast), "phases": phases,
        "fast_control_step_ms": {"median": float(np.median(fast)),
                                 "p95": float(np.percentile(fast, 95))},
        "side_by_side_ms": {
            **{phase: _summary(comparison.times_ms[phase])
               for phase in ("cvxpy assembly", "cvxpy solve")},
            **{f"{path} control step": _summary(values)
               for path, values in side_by_side.items()}},
        "speedup": float(np.median(side_by_side["cvxpy"] / side_by_side["fast"])),
        "tau_difference": comparison.tau_difference,
        "strict_over_fast": float(np.median(side_by_side["strict"] / side_by_side["fast"])),
        "strict_tau_difference": comparison.strict_tau_difference,
        "real_time_factor": {
            "without_recording": plain_metrics["sim_time_s"] / plain_wall,
            "with_recording": recorded["sim_time_s"] / recorded_wall},
        # Within the recorded run itself (two runs minutes apart differ by more, here):
        # its wall time over the same minus the time spent recording.
        "recording_overhead": recorded_wall / (recorded_wall - recorder.seconds),
    }


def targets_met(result: dict[str, object]) -> dict[str, bool]:
    """Each speed target against one scenario's figures."""
    return {
        "fast control step median ≤ 0.3 ms":
            result["fast_control_step_ms"]["median"] <= TARGETS["fast_control_step_ms"],
        "cvxpy / fast ≥ 6×": result["speedup"] >= TARGETS["speedup"],
        "τ difference ≤ 1e-6 ‖τ‖": result["tau_difference"] <= TARGETS["tau_difference"],
        "strict paths' τ difference ≤ 1e-6 ‖τ‖":
            result["strict_tau_difference"] <= TARGETS["tau_difference"],
        "real time ≥ 2× with recording":
            result["real_time_factor"]["with_recording"] >= TARGETS["real_time_factor"],
        "recording costs ≤ 1.25× the wall time":
            result["recording_overhead"] <= TARGETS["recording_overhead"],
    }


def _row(name: str, values: dict[str, float | None]) -> str:
    p95 = "—" if values["p95_ms"] is None else f"{values['p95_ms']:.3f}"
    return f"| {name} | {values['median_ms']:.3f} | {p95} |"


def report(results: list[dict[str, object]]) -> str:
    """The benchmark as a Markdown table, then the targets, met or not."""
    lines = []
    for result in results:
        fast, rtf = result["fast_control_step_ms"], result["real_time_factor"]
        lines += [f"### {result['scenario']} ({result['weights']} weights, "
                  f"{result['steps']} control steps)", "",
                  "| per control step (a plain run) | median, ms | p95, ms |", "|---|---|---|"]
        lines += [_row(phase, values) for phase, values in result["phases"].items()]
        lines += [_row("**fast control step** (model + assembly + solve)",
                       {"median_ms": fast["median"], "p95_ms": fast["p95"]}), "",
                  "| both paths on the same states (the comparison run) | median, ms | p95, ms |",
                  "|---|---|---|"]
        lines += [_row(phase, values) for phase, values in result["side_by_side_ms"].items()]
        lines += [
            "",
            f"- cvxpy / fast control step, side by side (median of per-step ratios): "
            f"**{result['speedup']:.1f}×**",
            f"- largest ‖τ_cvxpy − τ_fast‖ / ‖τ_fast‖ over the run: "
            f"**{result['tau_difference']:.1e}**",
            f"- strict / soft fast control step, side by side (median of per-step ratios): "
            f"**{result['strict_over_fast']:.1f}×**",
            f"- largest ‖τ_strict cvxpy − τ_strict‖ / ‖τ_strict‖ over the run: "
            f"**{result['strict_tau_difference']:.1e}**",
            f"- real-time factor: {rtf['without_recording']:.2f}× without recording, "
            f"{rtf['with_recording']:.2f}× with; within the recorded run, recording made it "
            f"last {result['recording_overhead']:.2f}× as long", ""]
        lines += [f"- target {name}: {'met' if met else '**not met**'}"
                  for name, met in targets_met(result).items()]
        lines.append("")
    return "\n".join(lines)


def executor_speed(study: Study, jobs: int = 2) -> dict[str, object]:
    """Runs per minute of ``study`` on ``jobs`` local processes and on a local Dask cluster of
    ``jobs`` workers, one after the other in this call, each from an empty output folder; and
    whether the two gave the same results (wall-clock fields aside).

    The Dask figure includes starting and stopping the cluster, as a user's run has it.
    """
    timings, results = {}, {}
    for executor, cluster in (("local pool", None), ("Dask local cluster", f"local:{jobs}")):
        with tempfile.TemporaryDirectory() as folder:
            run = run_study(study, Path(folder), jobs=jobs, cluster=cluster, progress=False)
        timings[executor] = {"wall_time_s": run.wall_time_s,
                             "runs_per_minute": run.runs_per_minute}
        results[executor] = without_wall_clock(run.results)
    local, dask = timings.values()
    return {"study": study.name, "runs": study.runs, "workers": jobs, "executors": timings,
            "dask_over_local": dask["runs_per_minute"] / local["runs_per_minute"],
            "same_results": results["local pool"] == results["Dask local cluster"]}


def executor_report(result: dict[str, object]) -> str:
    """:func:`executor_speed` as Markdown."""
    lines = [f"### {result['study']}: {result['runs']} runs on {result['workers']} workers", "",
             "| executor | wall time, s | runs per minute |", "|---|---|---|"]
    lines += [f"| {name} | {t['wall_time_s']:.1f} | {t['runs_per_minute']:.1f} |"
              for name, t in result["executors"].items()]
    lines += ["", f"- Dask / local pool, runs per minute: **{result['dask_over_local']:.2f}**",
              f"- the same results from both: **{'yes' if result['same_results'] else 'NO'}**",
              ""]
    return "\n".join(lines)
