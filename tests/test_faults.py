"""Faults of the environment and inputs too large: each reproduced without root, each checked for
its message, its exit code and what is left on disk.

- a full disk (a file-size limit in a child process), a folder removed during a run, an output
  path that is a folder: the metrics are kept, the incomplete output removed, exit code 3;
- outputs that are not regular files (a FIFO, /dev/null, ``-``, a symbolic link): written in
  place or through the link, never replaced;
- a scenario too long, with too many waypoints or with gains that overflow: exit code 2, before
  anything is simulated;
- a run whose QP fails on most steps: status ``controller_failed``, exit code 4.
"""

from __future__ import annotations

import json
import os
import re
import resource
import signal
import stat
import subprocess
import sys
import threading
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import vmwbc.runs.runner
from vmwbc.checked_toml import MAX_SCENARIO_BYTES
from vmwbc.cli import (
    EXIT_BAD_INPUT,
    EXIT_CONTROLLER_FAILED,
    EXIT_OUTPUT_FAILED,
    build_parser,
    main,
)
from vmwbc.errors import MAX_WAYPOINTS, VmwbcInputError
from vmwbc.files import OutputError, partial_path
from vmwbc.method.variance import waypoint_variance
from vmwbc.runs.runner import MAX_FAILED_SHARE, run_scenario
from vmwbc.runs.scenario import Scenario, load_scenario
from vmwbc.views.recorder import Recorder
from vmwbc.views.sinks import close_recording, file_recording
from vmwbc.wbc.controller import WholeBodyQP

RERUN = Path(sys.executable).parent / "rerun"
SHORT = ["--duration", "0.2"]
RUN = ["run", "workspace_violation", "--weights", "static", *SHORT]


def verify(recording: Path) -> None:
    """`rerun rrd verify` accepts ``recording``."""
    done = subprocess.run([str(RERUN), "rrd", "verify", str(recording)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr


def error_lines(err: str) -> list[str]:
    """The lines of stderr that report an error; there is no traceback."""
    assert "Traceback" not in err
    return [line for line in err.splitlines() if line.startswith("vmwbc: error: ")]


def shortened(scenario: Scenario, factor: float = 0.05) -> Scenario:
    """``scenario`` with its trajectories ``factor`` times as long and no extra time."""
    return replace(scenario, extra_time=0.0,
                   hands=tuple(replace(hand, times=hand.times * factor)
                               for hand in scenario.hands))


# ---- outputs that cannot be written ------------------------------------------------------

def limit_file_size() -> None:
    """In the child: files of at most 2 MB, and a write beyond fails (EFBIG) instead of killing
    the process (SIGXFSZ ignored), as a full disk fails with ENOSPC."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (2_000_000, 2_000_000))


def test_a_full_disk_keeps_the_metrics_and_removes_the_incomplete_recording(tmp_path):
    out = tmp_path / "small"
    done = subprocess.run(
        [sys.executable, "-m", "vmwbc.cli", *RUN, "--rrd", str(out / "a.rrd"),
         "--json", str(out / "a.json")],
        capture_output=True, text=True, timeout=300, preexec_fn=limit_file_size,
        env=dict(os.environ, MPLBACKEND="Agg"))
    assert done.returncode == EXIT_OUTPUT_FAILED
    assert error_lines(done.stderr) == [
        f"vmwbc: error: {out / 'a.rrd'}: could not be written (File too large); "
        "the incomplete file was removed"]
    assert sorted(p.name for p in out.iterdir()) == ["a.json"]
    metrics = json.loads((out / "a.json").read_text())
    assert metrics["status"] == "completed" and json.loads(done.stdout) == metrics


def test_a_folder_removed_during_the_run_fails_the_recording_not_the_run(tmp_path):
    folder = tmp_path / "gone"
    path = folder / "run.rrd"
    recorder = Recorder(file_recording(path))

    class RemoveFolder:
        """Removes the recording's folder at the fifth step."""

        def start(self, setup): ...
        def event(self, event): ...
        def finish(self, metrics): ...

        def step(self, sample, step):
            if sample.index == 5:
                partial_path(path).unlink()
                folder.rmdir()

    result = run_scenario(load_scenario("workspace_violation"), "static", duration=0.2,
                          observers=[recorder, RemoveFolder()])
    assert result.metrics["status"] == "completed" and result.metrics["qp"]["steps"] == 40
    assert recorder.finished and recorder.path is None
    assert isinstance(recorder.error, OutputError)
    assert str(recorder.error) == (f"{path}: could not be written (No such file or directory); "
                                   "the incomplete file was removed")
    assert not folder.exists()


def test_a_recording_that_cannot_be_moved_into_place_leaves_no_partial_file(tmp_path):
    path = tmp_path / "run.rrd"
    path.mkdir()  # a folder where the file should go: the final rename fails
    stream = file_recording(path)
    with pytest.raises(OutputError, match=r"run\.rrd: could not be written \(Is a directory\)"):
        close_recording(stream)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.rrd"] and path.is_dir()


def test_reproduce_names_the_outputs_that_failed_and_keeps_the_others(tmp_path, monkeypatch):
    import vmwbc.studies.reproduce as reproduce_module

    short = shortened(load_scenario("workspace_violation"))
    monkeypatch.setattr(reproduce_module, "load_scenario", lambda name: short)
    out = tmp_path / "results"
    (out / "workspace_violation_static.rrd").mkdir(parents=True)  # these two cannot be written
    (out / "fig1_variance_and_weights.png").mkdir()
    report = reproduce_module.reproduce(out, scenarios=["workspace_violation"], jobs=1,
                                        progress=lambda line: None)
    assert sorted(report["failed_outputs"]) == [
        f"{out / 'fig1_variance_and_weights.png'}: could not be written (Is a directory); "
        "it was left as it was, no partial file kept",
        f"{out / 'workspace_violation_static.rrd'}: could not be written (Is a directory); "
        "the incomplete file was removed"]
    kept = {p.name for p in out.iterdir() if p.is_file()}
    assert kept == {"workspace_violation_static.json", "workspace_violation_variable.json",
                    "workspace_violation_variable.rrd", "workspace_violation_strict.json",
                    "workspace_violation_strict.rrd", "workspace_violation.png", "results.md"}
    verify(out / "workspace_violation_variable.rrd")
    verify(out / "workspace_violation_strict.rrd")


def test_the_exit_codes_are_in_the_help():
    text = " ".join(build_parser().format_help().split())
    assert "3 an output could not be written" in text and "4 the controller failed" in text
    assert "5 a study's Dask scheduler did not answer" in text


# ---- outputs that are not regular files ----------------------------------------------------

def read_fifo(path: Path) -> tuple[threading.Thread, list[bytes]]:
    """A thread that reads everything written to the FIFO ``path``."""
    received: list[bytes] = []

    def read() -> None:
        with open(path, "rb") as fifo:
            received.append(fifo.read())

    thread = threading.Thread(target=read, daemon=True)
    thread.start()
    return thread, received


def test_outputs_to_fifos_are_written_in_place(tmp_path, capsys):
    metrics_fifo, recording_fifo = tmp_path / "metrics.json", tmp_path / "run.rrd"
    os.mkfifo(metrics_fifo)
    os.mkfifo(recording_fifo)
    metrics_reader, metrics = read_fifo(metrics_fifo)
    recording_reader, recording = read_fifo(recording_fifo)
    assert main([*RUN, "--json", str(metrics_fifo), "--rrd", str(recording_fifo)]) == 0
    metrics_reader.join(60)
    recording_reader.join(60)
    assert json.loads(metrics[0]) == json.loads(capsys.readouterr().out)
    assert stat.S_ISFIFO(metrics_fifo.lstat().st_mode)
    assert stat.S_ISFIFO(recording_fifo.lstat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["metrics.json", "run.rrd"]
    copy = tmp_path / "copy.rrd"
    copy.write_bytes(recording[0])
    verify(copy)


def test_dev_null_discards_the_outputs_and_stays_a_device(capsys):
    assert main([*RUN, "--json", "/dev/null", "--rrd", "/dev/null"]) == 0
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert not list(Path("/dev").glob("null.partial-*"))
    assert json.loads(capsys.readouterr().out)["status"] == "completed"


def test_json_dash_writes_the_metrics_alone_on_standard_output(tmp_path):
    done = subprocess.run([sys.executable, "-m", "vmwbc.cli", *RUN, "--json", "-"],
                          capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["status"] == "completed"
    assert list(tmp_path.iterdir()) == []


def test_both_outputs_on_standard_output_are_refused(capsys):
    assert main([*RUN, "--json", "-", "--rrd", "-"]) == EXIT_BAD_INPUT
    assert error_lines(capsys.readouterr().err) == [
        "vmwbc: error: --rrd: got '-', but --json already writes to standard output; "
        "expected one of them to go elsewhere"]


def test_a_symbolic_link_is_followed_not_replaced(tmp_path, capsys):
    target, link = tmp_path / "target.json", tmp_path / "link.json"
    target.write_text("{}\n")
    link.symlink_to(target.name)
    dangling, missing = tmp_path / "dangling.json", tmp_path / "sub" / "new.json"
    (tmp_path / "sub").mkdir()
    dangling.symlink_to(missing)
    assert main([*RUN, "--json", str(link)]) == 0
    assert main([*RUN, "--json", str(dangling)]) == 0
    assert link.is_symlink() and dangling.is_symlink()
    assert json.loads(target.read_text())["status"] == "completed"
    assert json.loads(missing.read_text())["status"] == "completed"
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "dangling.json", "link.json", "sub", "target.json"]


# ---- inputs too large ----------------------------------------------------------------------

@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if a run starts: bad input must be refused before."""
    def refuse(*args, **kwargs):
        raise AssertionError("a run started")
    monkeypatch.setattr(vmwbc.runs.runner, "run_scenario", refuse)


def scenario_with(tmp_path: Path, n_waypoints: int | None = None, **values: str) -> Path:
    """The workspace violation scenario with ``n_waypoints`` on the left hand, or ``values``
    (TOML text) in place of its left hand's keys."""
    lines = load_scenario("workspace_violation").path.read_text().splitlines()
    start = lines.index("[tasks.left_hand]")
    for key, value in values.items():
        k = next(i for i in range(start, len(lines)) if lines[i].startswith(f"{key} ="))
        lines[k] = f"{key} = {value}"
    if n_waypoints is not None:
        times = np.linspace(0.0, 6.0, n_waypoints + 1)
        for key, value in [("times", str(times.tolist())),
                           ("waypoints", str([[0.1, 0.55, 0.62]] * n_waypoints))]:
            k = next(i for i in range(start, len(lines)) if lines[i].startswith(f"{key} ="))
            lines[k] = f"{key} = {value}"
    path = tmp_path / "scenario.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_scenario_file_too_long_is_refused_before_reading_it_all(tmp_path, capsys,
                                                                   no_simulation):
    path = scenario_with(tmp_path, n_waypoints=20_000)
    assert path.stat().st_size > MAX_SCENARIO_BYTES
    target = tmp_path / "metrics.json"
    argv = ["run", str(path), "--weights", "static", "--json", str(target)]
    assert main(argv) == EXIT_BAD_INPUT
    assert error_lines(capsys.readouterr().err) == [
        f"vmwbc: error: {path}: got a file of more than 65536 bytes, expected at most 65536 "
        "(twenty times the longest shipped scenario; 50 waypoints per hand fit in far less)"]
    assert not target.exists()


def test_too_many_waypoints_are_refused_with_the_reason(tmp_path, capsys, no_simulation):
    path = scenario_with(tmp_path, n_waypoints=MAX_WAYPOINTS)
    assert path.stat().st_size < MAX_SCENARIO_BYTES
    assert main(["run", str(path), "--weights", "static"]) == EXIT_BAD_INPUT
    assert error_lines(capsys.readouterr().err) == [
        f"vmwbc: error: {path}: tasks.left_hand.waypoints: got 50 waypoints, expected at most "
        "49 after the initial position (at most 50 in all: beyond about 15 the GP variance "
        "between waypoints is ~0 (eqs. 8-13) and its kernel matrix grows as N_λ²)"]


def test_the_largest_number_of_waypoints_is_accepted(tmp_path):
    scenario = load_scenario(str(scenario_with(tmp_path, n_waypoints=MAX_WAYPOINTS - 1)))
    assert len(scenario.hands[0].waypoints) == MAX_WAYPOINTS - 1


def test_waypoint_variance_refuses_too_many_waypoints():
    path = np.linspace(0.0, 1.0, 200)[:, None]
    with pytest.raises(VmwbcInputError, match=r"got 51 waypoints, expected at most 50 in all"):
        waypoint_variance(path, np.linspace(0, 199, MAX_WAYPOINTS + 1).round())


@pytest.mark.parametrize(("key", "value", "expected"), [
    ("kp", "1e300", "tasks.left_hand.kp: got 1e+300, expected a number ≥ 0 and < 1e+07 "
                    "(a loop faster than the 1 kHz physics cannot be followed, and larger gains "
                    "overflow the QP's squared terms)"),
    ("kd", "1e300", "tasks.left_hand.kd: got 1e+300, expected a number ≥ 0 and < 10000"),
    ("beta", "1e-300", "tasks.left_hand.beta: got 1e-300, expected a number ≥ 1e-06 (weights "
                       "beyond 1e6 leave the other tasks to rounding"),
])
def test_gains_and_weights_that_overflow_are_refused_before_simulating(
        tmp_path, capsys, no_simulation, key, value, expected):
    path = scenario_with(tmp_path, **{key: value})
    target = tmp_path / "metrics.json"
    assert main(["run", str(path), "--weights", "static", "--json", str(target)]) == (
        EXIT_BAD_INPUT)
    [line] = error_lines(capsys.readouterr().err)
    assert line.startswith(f"vmwbc: error: {path}: {expected}")
    assert not target.exists()


# ---- a controller that fails ---------------------------------------------------------------

def fail_qp_steps(monkeypatch, every: int) -> None:
    """Make one QP solve in ``every`` fail (all of them for 1), as a solver would."""
    solve = WholeBodyQP._solve_dense
    calls = iter(range(10**9))

    def failing(self, problem, torques):
        if next(calls) % every == 0:
            return None, "forced failure", float("nan")
        return solve(self, problem, torques)

    monkeypatch.setattr(WholeBodyQP, "_solve_dense", failing)


def test_a_run_whose_qp_fails_on_most_steps_is_controller_failed(monkeypatch):
    fail_qp_steps(monkeypatch, every=1)
    result = run_scenario(load_scenario("workspace_violation"), "static", duration=0.2)
    metrics = result.metrics
    # On fallback torques alone the robot falls within 0.1 s: the status names the cause.
    assert metrics["status"] == "controller_failed" and metrics["balance"]["lost"]
    steps = metrics["qp"]["steps"]
    assert metrics["qp"]["failures"] == steps and metrics["qp"]["failed_share"] == 1.0
    failed = [event for event in result.events if "controller failed" in event.text]
    assert [event.severity for event in failed] == ["error"]
    assert failed[0].text == (f"the QP failed on {steps} of {steps} steps (100%, more than "
                              "50%): the controller failed")
    assert result.events[-1].text.startswith("run controller_failed after")
    assert result.events[-1].severity == "error"


def test_half_the_steps_failed_is_not_yet_a_failed_controller(monkeypatch):
    fail_qp_steps(monkeypatch, every=2)
    metrics = run_scenario(load_scenario("workspace_violation"), "static", duration=0.2).metrics
    assert metrics["qp"]["failed_share"] == MAX_FAILED_SHARE == 0.5
    assert metrics["status"] == "completed"


def test_the_command_says_the_controller_failed_with_exit_code_4(monkeypatch, tmp_path, capsys):
    fail_qp_steps(monkeypatch, every=1)
    target, recording = tmp_path / "metrics.json", tmp_path / "run.rrd"
    assert main([*RUN, "--json", str(target), "--rrd", str(recording)]) == (
        EXIT_CONTROLLER_FAILED)
    err = capsys.readouterr().err
    assert re.search(r"^vmwbc: controller failed: the QP failed on (\d+) of \1 steps \(100%\)$",
                     err, re.MULTILINE)
    assert error_lines(err) == []
    assert json.loads(target.read_text())["status"] == "controller_failed"
    verify(recording)
