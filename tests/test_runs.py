"""Scenario runs: repeatable, and complete even when the QP fails, the robot falls or Ctrl-C."""

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from vmwbc import VmwbcInputError
from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import load_scenario
from vmwbc.sim.pushes import PushError, parse_push
from vmwbc.views.recorder import Recorder
from vmwbc.views.sinks import file_recording

RERUN = Path(sys.executable).parent / "rerun"


def verify(recording: Path) -> None:
    """`rerun rrd verify` passes on a recording, and no temporary file is left beside it."""
    done = subprocess.run([str(RERUN), "rrd", "verify", str(recording)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert not list(recording.parent.glob("*.partial"))

TIMING = ("wall_time_s", "median_solve_ms")
KEYS = {"scenario", "weights", "status", "sim_time_s", "wall_time_s", "tasks", "balance", "qp"}


def without_timing(metrics):
    """The metrics with the fields that measure the machine, not the run, taken out."""
    if isinstance(metrics, dict):
        return {k: without_timing(v) for k, v in metrics.items() if k not in TIMING}
    return metrics


def test_the_same_run_twice_gives_identical_metrics():
    scenario = load_scenario("workspace_violation")
    first = run_scenario(scenario, "variable", duration=1.5).metrics
    second = run_scenario(scenario, "variable", duration=1.5).metrics
    assert KEYS <= set(first) and first["status"] == "completed"
    assert json.dumps(without_timing(first)) == json.dumps(without_timing(second))
    assert first["qp"]["steps"] == 1.5 * scenario.control_rate


def test_a_push_that_topples_the_robot_ends_the_run_as_fell(tmp_path):
    scenario = load_scenario("balance_perturbation")
    push = parse_push("t=0.5,force=300,axis=y,duration=0.2")
    recording = tmp_path / "fell.rrd"
    result = run_scenario(scenario, "variable", duration=4.0, pushes=[push],
                          observers=[Recorder(file_recording(recording))])
    verify(recording)
    assert result.metrics["status"] == "fell" and result.metrics["balance"]["lost"]
    assert result.metrics["sim_time_s"] < 4.0
    assert "balance lost" in result.events[-2].text and "fell" in result.events[-1].text
    assert result.events[-2].severity == result.events[-1].severity == "error"
    json.dumps(result.metrics, allow_nan=False)  # complete, valid JSON


def test_an_unreachable_goal_with_huge_gains_is_handled_by_the_fallback(tmp_path):
    text = load_scenario("balance_perturbation").path.read_text()
    for old, new in [("kp = 40.0", "kp = 1.0e5"), ("kd = 12.6", "kd = 600.0"),
                     ("times = [0.0, 8.6]", "times = [0.0, 1.0]")]:
        text = text.replace(old, new)
    hand = next(line for line in text.splitlines() if line.startswith("waypoints"))
    path = tmp_path / "unreachable.toml"
    path.write_text(text.replace(hand, "waypoints = [[1.5, -0.40, 0.60]]"))
    recording = tmp_path / "fallback.rrd"
    result = run_scenario(load_scenario(str(path)), "static", duration=2.0,
                          observers=[Recorder(file_recording(recording))])
    verify(recording)
    metrics = result.metrics
    assert metrics["qp"]["failures"] >= 1
    assert any("fallback" in event.text and event.severity == "warning" for event in result.events)
    assert metrics["status"] in ("completed", "fell")
    json.dumps(metrics, allow_nan=False)


@pytest.mark.parametrize("text", [
    "t=3.0,force=40,axis=w,duration=0.1", "t=3.0,force=40,axis=y", "force=40",
    "t=-1,force=40,axis=y,duration=0.1", "t=3,force=nan,axis=y,duration=0.1",
    "t=3,force=40,axis=y,duration=0.1,colour=red", "t=3;force=40",
])
def test_a_bad_push_is_refused(text):
    with pytest.raises(PushError, match=r"^push: "):
        parse_push(text)


def test_a_push_acts_only_during_its_duration():
    push = parse_push("t=3.0,force=-40,axis=y,duration=0.1")
    assert push.force_at(2.999) is None and push.force_at(3.1) is None
    np.testing.assert_array_equal(push.force_at(3.05), [0.0, -40.0, 0.0])


def test_ctrl_c_ends_a_run_as_interrupted_with_its_metrics_and_recording(tmp_path):
    target, recording = tmp_path / "metrics.json", tmp_path / "run.rrd"
    env = dict(os.environ, OMP_NUM_THREADS="1")
    process = subprocess.Popen(
        [sys.executable, "-m", "vmwbc.cli", "run", "workspace_violation", "--weights", "static",
         "--duration", "60", "--json", str(target), "--rrd", str(recording)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    assert "running workspace_violation" in process.stderr.readline()  # the loop is starting
    try:
        process.wait(timeout=1.5)
    except subprocess.TimeoutExpired:
        process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    metrics = json.loads(Path(target).read_text())
    assert metrics["status"] == "interrupted" and 0 < metrics["sim_time_s"] < 60
    assert json.loads(out) == metrics
    assert sorted(p.name for p in tmp_path.iterdir()) == ["metrics.json", "run.rrd"]
    verify(recording)


def test_a_students_weights_and_term_in_place_of_the_librarys_give_the_same_run():
    """The course's hooks: eqs. 5–6 and the hand term written again give the library's run."""
    def weights(variance, beta, max_scaled_variance=0.99):
        largest = variance.max()
        return (1.0 - np.minimum(variance / largest, max_scaled_variance)) / beta

    def term(task, state, t):
        frame, desired = state.frames[task.frame], task.reference(t)
        xi = (desired.acceleration + task.kp * (desired.position - frame.placement.translation)
              + task.kd * (desired.velocity - frame.velocity_world[:3]))
        return frame.jacobian_world[:3], xi - frame.drift_world[:3], task.weights(t)

    scenario = load_scenario("balance_perturbation")
    reference = run_scenario(scenario, "variable", duration=1.5)
    mine = run_scenario(scenario, "variable", duration=1.5, weight_map=weights, hand_term=term)
    assert [s.q.tolist() for s in mine.samples] == [s.q.tolist() for s in reference.samples]
    squared = run_scenario(scenario, "variable", duration=1.5,
                           weight_map=lambda v, b, c: weights(v, b, c) ** 2)
    assert squared.samples[-1].hands["right_hand"].weights.tolist() != (
        reference.samples[-1].hands["right_hand"].weights.tolist())


def test_a_weight_map_is_refused_where_two_hands_share_a_normaliser():
    with pytest.raises(VmwbcInputError, match=r"^weight_map: .*one-hand scenario"):
        run_scenario(load_scenario("workspace_violation"), "variable", duration=0.1,
                     weight_map=lambda v, b, c: v)


def test_a_runs_series_are_its_samples_by_step():
    scenario = load_scenario("workspace_violation")
    run = run_scenario(scenario, "variable", duration=0.3)
    t = run.times()
    assert t.shape == (len(run.samples),)
    np.testing.assert_allclose(np.diff(t), 1 / scenario.control_rate)
    error = run.hand_series("right_hand", "error")
    assert error.shape == (len(run.samples), 3)
    k = len(run.samples) // 2
    np.testing.assert_array_equal(error[k], run.samples[k].hands["right_hand"].error)
    assert run.index_at(t[k] + 0.4 / scenario.control_rate) == k
    assert run.index_at(-1.0) == 0 and run.index_at(1e9) == len(run.samples) - 1


def test_a_run_describes_how_it_ended_and_each_hands_reach():
    run = run_scenario(load_scenario("workspace_violation"), "static", duration=0.3)
    lines = run.describe().splitlines()
    assert lines[0] == "static: completed after 0.30 s"
    for line, (name, task) in zip(lines[1:], run.metrics["tasks"].items(), strict=True):
        assert line == f"  {name}: closest {task['min_goal_distance_m'] * 100:.1f} cm, missed"


def test_recorded_runs_makes_both_weightings_each_with_its_recording(tmp_path):
    from vmwbc.studies.reproduce import recorded_runs

    scenario = load_scenario("workspace_violation")
    short = scenario.with_time_scale(0.05)   # a 0.3 s trajectory, 1.3 s with extra_time
    runs = recorded_runs(short, tmp_path)
    assert list(runs) == ["static", "variable"]
    for weights, run in runs.items():
        assert run.metrics["weights"] == weights
        verify(tmp_path / f"{scenario.name}_{weights}.rrd")
