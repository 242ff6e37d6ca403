"""``vmwbc bench``: where a control step's time goes, the fast path beside the cvxpy reference.

On a scenario run with the fast (dense) path, every control step's state is also solved by the
cvxpy formulation of the same QP, in the same process: the two paths' times are measured on the
same states, side by side, so their ratio means something on a noisy machine, and the largest
difference between their torques is the check that they compute the same solution. Two more
runs of the scenario, with and without a Rerun recording, give its real-time factor.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from vmwbc.control_loop import ControlStep
from vmwbc.controller import WholeBodyQP
from vmwbc.monitor import StepSample
from vmwbc.runner import RunSetup, run_scenario
from vmwbc.scenario import load_scenario

#: The targets of issue 8: fast control step (model + assembly + solve) median, ms; the least
#: ratio of the cvxpy path's control step to the fast one's; the largest relative τ difference;
#: the least real-time factor of a run with recording (issue 8), and the most wall time a
#: recording may add (issue 6).
TARGETS = {"fast_control_step_ms": 0.3, "speedup": 6.0, "tau_difference": 1e-6,
           "real_time_factor": 2.0, "recording_overhead": 1.25}


@dataclass
class PathComparison:
    """A run observer that re-solves every step's state with the cvxpy path and times both."""

    times_ms: dict[str, list[float]] = field(default_factory=lambda: {
        "model update": [], "fast assembly": [], "fast solve": [], "physics": [],
        "cvxpy assembly": [], "cvxpy solve": []})
    tau_difference: float = 0.0
    reference: WholeBodyQP | None = None

    def start(self, setup: RunSetup) -> None:
        """Build the cvxpy controller over the run's own tasks."""
        settings = replace(setup.controller.settings, qp="cvxpy")
        self.reference = WholeBodyQP(setup.robot, setup.controller.tasks, settings)

    def step(self, sample: StepSample, step: ControlStep) -> None:
        """Solve the step's state with cvxpy; keep both paths' times and the τ difference."""
        reference = self.reference.solve(step.state, step.t)
        fast = step.solution
        for name, seconds in [("model update", step.model_time_s),
                              ("fast assembly", fast.assembly_time_s),
                              ("fast solve", fast.solve_time_s),
                              ("physics", step.physics_time_s),
                              ("cvxpy assembly", reference.assembly_time_s),
                              ("cvxpy solve", reference.solve_time_s)]:
            self.times_ms[name].append(seconds * 1e3)
        if fast.success and reference.success:
            difference = np.linalg.norm(reference.tau - fast.tau) / np.linalg.norm(fast.tau)
            self.tau_difference = max(self.tau_difference, float(difference))

    def event(self, t: float, text: str) -> None:
        """Events do not matter here."""

    def finish(self, metrics: dict[str, object]) -> None:
        """Nothing to close."""

    def control_steps_ms(self, path: str) -> np.ndarray:
        """Model update + assembly + solve of each step on ``path`` ('fast' or 'cvxpy')."""
        return (np.array(self.times_ms["model update"])
                + np.array(self.times_ms[f"{path} assembly"])
                + np.array(self.times_ms[f"{path} solve"]))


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

    def event(self, t: float, text: str) -> None:
        self._timed("event", t, text)

    def finish(self, metrics: dict[str, object]) -> None:
        self._timed("finish", metrics)


def real_time_factors(name: str, weights: str) -> dict[str, float]:
    """Simulated over wall time of a whole run, without and with a Rerun recording."""
    from vmwbc.recording import Recorder, file_recording

    scenario = load_scenario(name)
    plain = run_scenario(scenario, weights).metrics
    with tempfile.TemporaryDirectory() as folder:
        recorder = TimedObserver(Recorder(file_recording(Path(folder) / "bench.rrd")))
        start = time.perf_counter()
        recorded = run_scenario(scenario, weights, observers=[recorder]).metrics
        wall = time.perf_counter() - start
    return {"without_recording": plain["sim_time_s"] / plain["wall_time_s"],
            "with_recording": recorded["sim_time_s"] / wall,
            "recording_ms_per_step": recorder.seconds * 1e3 / recorded["qp"]["steps"],
            "steps": recorded["qp"]["steps"]}


def bench_scenario(name: str, weights: str = "variable") -> dict[str, object]:
    """Both paths on the same states of one run, then the run's real-time factors."""
    comparison = PathComparison()
    run_scenario(load_scenario(name), weights, observers=[comparison])
    phases = {phase: {"median_ms": float(np.median(values)),
                      "p95_ms": float(np.percentile(values, 95))}
              for phase, values in comparison.times_ms.items()}
    fast, cvxpy = comparison.control_steps_ms("fast"), comparison.control_steps_ms("cvxpy")
    rates = real_time_factors(name, weights)
    # Recording buffers each step and sends columns in chunks: only its mean per step is known.
    phases["recording (mean)"] = {"median_ms": rates["recording_ms_per_step"], "p95_ms": None}
    return {
        "scenario": name, "weights": weights, "steps": len(fast), "phases": phases,
        "fast_control_step_ms": {"median": float(np.median(fast)),
                                 "p95": float(np.percentile(fast, 95))},
        "cvxpy_control_step_ms": {"median": float(np.median(cvxpy)),
                                  "p95": float(np.percentile(cvxpy, 95))},
        "speedup": float(np.median(cvxpy / fast)),
        "tau_difference": comparison.tau_difference,
        "real_time_factor": {"without_recording": rates["without_recording"],
                             "with_recording": rates["with_recording"]},
    }


def targets_met(result: dict[str, object]) -> dict[str, bool]:
    """Each target of issue 8 against one scenario's figures."""
    return {
        "fast control step median ≤ 0.3 ms":
            result["fast_control_step_ms"]["median"] <= TARGETS["fast_control_step_ms"],
        "cvxpy / fast ≥ 6×": result["speedup"] >= TARGETS["speedup"],
        "τ difference ≤ 1e-6 ‖τ‖": result["tau_difference"] <= TARGETS["tau_difference"],
        "real time ≥ 2× with recording":
            result["real_time_factor"]["with_recording"] >= TARGETS["real_time_factor"],
        "recording costs ≤ 1.25× the wall time":
            result["real_time_factor"]["without_recording"]
            <= TARGETS["recording_overhead"] * result["real_time_factor"]["with_recording"],
    }


def report(results: list[dict[str, object]]) -> str:
    """The benchmark as a Markdown table, then the targets, met or not."""
    lines = []
    for result in results:
        lines += [f"### {result['scenario']} ({result['weights']} weights, "
                  f"{result['steps']} control steps)", "",
                  "| per control step | median, ms | p95, ms |", "|---|---|---|"]
        lines += [f"| {phase} | {values['median_ms']:.3f} | "
                  + ("—" if values["p95_ms"] is None else f"{values['p95_ms']:.3f}") + " |"
                  for phase, values in result["phases"].items()]
        fast, cvxpy = result["fast_control_step_ms"], result["cvxpy_control_step_ms"]
        rtf = result["real_time_factor"]
        lines += [
            f"| **fast control step** (model + assembly + solve) | {fast['median']:.3f} | "
            f"{fast['p95']:.3f} |",
            f"| **cvxpy control step** | {cvxpy['median']:.3f} | {cvxpy['p95']:.3f} |", "",
            f"- cvxpy / fast control step (median of per-step ratios): "
            f"**{result['speedup']:.1f}×**",
            f"- largest ‖τ_cvxpy − τ_fast‖ / ‖τ_fast‖ over the run: "
            f"**{result['tau_difference']:.1e}**",
            f"- real-time factor: {rtf['without_recording']:.2f}× without recording, "
            f"{rtf['with_recording']:.2f}× with (a run with recording takes "
            f"{rtf['without_recording'] / rtf['with_recording']:.2f}× the wall time)", ""]
        lines += [f"- target {name}: {'met' if met else '**not met**'}"
                  for name, met in targets_met(result).items()]
        lines.append("")
    return "\n".join(lines)
