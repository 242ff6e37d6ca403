"""The study engine: study files checked with one-line errors, variants as the axes' product,
the same results from the local pool and from a real Dask cluster, resuming after an
interruption, and no finished variant lost when a worker dies.

The runs are short (0.4 s of simulated time, the balance perturbation): six variants of a 3 × 2
goal grid, twelve runs, a few seconds each on 2 cores."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from vmwbc.cli import EXIT_CLUSTER_UNREACHABLE, main
from vmwbc.errors import MAX_VARIANTS
from vmwbc.runs.claims import CLAIMS
from vmwbc.runs.scenario import load_scenario
from vmwbc.studies.engine import (
    StudyInterruptedError,
    run_study,
    variant_file,
    without_wall_clock,
)
from vmwbc.studies.study import StudyError, known_studies, load_study
from vmwbc.studies.summaries import largest_pushes, zone_shares

SMALL = """\
name = "small"
title = "A small study"
scenarios = ["balance_perturbation"]
duration = 0.4

[axes.goal_offset]
x = { from = -0.01, to = 0.01, step = 0.01 }
y = [-0.01, 0.01]
"""


def write(folder: Path, text: str, name: str = "study.toml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def files(out: Path) -> dict[str, object]:
    """The variant files of an output folder, without their wall-clock fields."""
    return {path.name: without_wall_clock(json.loads(path.read_text()))
            for path in sorted((out / "variants").glob("*.json"))}


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The small study, and its results from the local pool of 2 processes: the reference."""
    folder = tmp_path_factory.mktemp("small")
    study = load_study(str(write(folder, SMALL)))
    out = folder / "pool"
    run = run_study(study, out, jobs=2, progress=False)
    assert (run.ran, run.reused) == (6, 0)
    return study, out


def test_the_variants_are_the_product_of_the_axes(tmp_path):
    study = load_study(str(write(tmp_path, SMALL + "\n[axes]\nbeta = [1.0, 10.0]\n"
                                 "time_scale = { from = 0.5, to = 1.5, step = 0.5 }\n")))
    assert len(study.variants) == 3 * 2 * 2 * 3
    assert {tuple(v.values["goal_offset"]) for v in study.variants} == {
        (x, y, 0.0) for x in (-0.01, 0.0, 0.01) for y in (-0.01, 0.01)}
    last = study.variants[-1]
    assert last.values == {"scenario": "balance_perturbation", "goal_offset": [0.01, 0.01, 0.0],
                           "beta": 10.0, "time_scale": 1.5}
    (hand,) = last.scenario.hands
    assert hand.beta == 10.0 and hand.times[-1] == pytest.approx(8.6 * 1.5)
    assert len({v.key for v in study.variants}) == len(study.variants)


def test_the_claim_maps_are_9_by_9_grids_over_4_cm_each_with_a_strict_layer_on_its_cells():
    maps = [name for name in known_studies() if name.startswith("map_")]
    layers = [name for name in maps if name.endswith("_strict")]
    assert len(layers) == 5 and {name.removesuffix("_strict") for name in layers} == set(
        maps) - set(layers)
    for name in maps:
        study = load_study(name)
        offsets = [v.values["goal_offset"] for v in study.variants]
        assert len(offsets) == 81
        assert max(max(abs(c) for c in offset) for offset in offsets) == pytest.approx(0.04)
        assert study.weightings == (("strict",) if name in layers else ("static", "variable"))
        if name in layers:
            soft = load_study(name.removesuffix("_strict"))
            assert [v.values for v in study.variants] == [v.values for v in soft.variants]


@pytest.mark.parametrize(("change", "expected"), [
    (("scenarios = [\"balance_perturbation\"]", "scenarios = []"), "scenarios: got []"),
    (("scenarios = [\"balance_perturbation\"]", "scenarios = [\"nowhere\"]"),
     "scenarios: got 'nowhere', expected a scenario that loads"),
    (("duration = 0.4", "duraton = 0.4"), "duraton: got an unknown key"),
    (("step = 0.01", "step = 0.0"), "axes.goal_offset.x.step: got 0.0, expected a number > 0"),
    (("y = [-0.01, 0.01]", "y = [-0.01, \"a\"]"), "axes.goal_offset.y: got [-0.01, 'a']"),
    (("y = [-0.01, 0.01]", "y = [-0.01, 0.01]\n[axes]\nbeta = [0.0]"),
     "axes.beta: got [0.0], expected numbers > 0"),
    (("y = [-0.01, 0.01]", "y = [-0.01, 0.01]\n[axes]\ncontrol_rate = [300.0]"),
     "axes.control_rate: got 300.0"),
    (("y = [-0.01, 0.01]", "y = [-0.01, 0.01]\n[axes]\ngains = [[40, 12.6]]"),
     "axes.gains: got an unknown key"),
    (("y = [-0.01, 0.01]", "y = [-0.01, 0.01]\n[axes.push]\nt = 1.0\nforce = 10\n"
      "duration = 0.1\naxis = \"w\""), "axes.push.axis: got 'w', expected x, y or z"),
    (("name = \"small\"", "name = "), "not valid TOML"),
    (("duration = 0.4", "duration = 0.4\nweightings = [\"strct\"]"),
     "weightings: got ['strct'], expected a list of distinct names among static, variable, "
     "strict"),
    (("duration = 0.4", "duration = 0.4\nweightings = []"), "weightings: got []"),
    (("duration = 0.4", "duration = 0.4\nweightings = [\"strict\", \"strict\"]"),
     "weightings: got ['strict', 'strict']"),
    (("duration = 0.4", "duration = 0.4\nweightings = \"strict\""), "weightings: got 'strict'"),
])
def test_a_bad_study_file_is_one_line_naming_file_and_key_and_exit_2(tmp_path, capsys, change,
                                                                      expected):
    path = write(tmp_path, SMALL.replace(*change))
    with pytest.raises(StudyError, match=None) as raised:
        load_study(str(path))
    assert str(path) in str(raised.value) and expected in str(raised.value)
    assert main(["study", str(path), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and expected in error
    assert not (tmp_path / "out").exists()


TINY_STRICT = """\
name = "tiny_strict"
title = "Static, variable and strict, two goals"
scenarios = ["balance_perturbation"]
duration = 0.2
weightings = ["static", "variable", "strict"]

[axes.goal_offset]
points = [[0.0, 0.0, 0.0], [0.01, 0.0, 0.0]]
"""


def test_a_study_runs_the_weightings_its_file_names_strict_included(tmp_path):
    study = load_study(str(write(tmp_path, TINY_STRICT)))
    assert study.weightings == ("static", "variable", "strict") and study.runs == 6
    run = run_study(study, tmp_path / "out", jobs=2, progress=False)
    assert (run.ran, run.runs) == (2, 6)
    for result in run.results:
        assert [r["weights"] for r in result["runs"]] == ["static", "variable", "strict"]
        strict = result["runs"][2]
        assert "hierarchy" in strict and all("hierarchy" not in r for r in result["runs"][:2])
        assert list(strict["hierarchy"]["levels"]) == ["balance", "hands and posture"]
        # The claims compare the static and the variable run, as without the strict one.
        assert {c["claim"] for c in result["claims"]} == {
            c.text for c in CLAIMS if c.scenario == "balance_perturbation"}


def test_the_weightings_enter_a_variant_s_key_only_when_not_the_default(tmp_path):
    keys = {}
    for name, line in (("default", ""), ("explicit", 'weightings = ["static", "variable"]\n'),
                       ("strict", 'weightings = ["static", "variable", "strict"]\n'),
                       ("alone", 'weightings = ["strict"]\n')):
        text = TINY_STRICT.replace('weightings = ["static", "variable", "strict"]\n', line)
        study = load_study(str(write(tmp_path, text, f"{name}.toml")))
        keys[name] = [variant.key for variant in study.variants]
    assert keys["default"] == keys["explicit"]  # the stored studies' keys are kept
    assert len({tuple(k) for k in keys.values()}) == 3


def test_a_strict_study_on_a_bad_hierarchy_is_refused_at_load(tmp_path):
    scenario = tmp_path / "bad.toml"
    scenario.write_text(Path(str(load_scenario("balance_perturbation").path)).read_text()
                        + '\n[[hierarchy]]\nname = "all"\ntasks = ["cop"]\n')
    text = TINY_STRICT.replace('scenarios = ["balance_perturbation"]', 'scenarios = ["bad.toml"]')
    with pytest.raises(StudyError) as raised:
        load_study(str(write(tmp_path, text)))
    message = str(raised.value)
    assert "scenarios: got 'bad.toml', expected a scenario that loads" in message
    assert "task 'right_hand' is in no level" in message and "\n" not in message


def test_a_bad_cluster_address_or_no_dask_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch):
    path = write(tmp_path, SMALL)
    assert main(["study", str(path), "--out", str(tmp_path), "--cluster", "tcp://x"]) == 2
    assert "--cluster: got 'tcp://x', expected tcp://HOST:PORT or local:N" in (
        capsys.readouterr().err)
    monkeypatch.setitem(sys.modules, "distributed", None)  # as if Dask were not installed
    assert main(["study", str(path), "--out", str(tmp_path), "--cluster", "local:2"]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "pip install 'vmwbc[cluster]'" in error
    assert not (tmp_path / "variants").exists()


@pytest.mark.parametrize(("axes", "expected"), [
    # 8001 × 8001 goal offsets: refused from the axes' lengths, before 64 million are made
    ("[axes.goal_offset]\nx = { from = -0.04, to = 0.04, step = 0.00001 }\n"
     "y = { from = -0.04, to = 0.04, step = 0.00001 }\n",
     "axes.goal_offset: got 64016001 combinations (8001 x × 8001 y × 1 z), expected at most "
     f"{MAX_VARIANTS} variants"),
    ("[axes]\nbeta = { from = 1, to = 101, step = 1 }\n"
     "alpha_l = { from = 1, to = 100, step = 1 }\n",
     "axes: got 10100 combinations (1 scenarios × 101 beta × 100 alpha_l), expected at most "
     f"{MAX_VARIANTS} variants"),
    ("[axes.push]\nt = { from = 0, to = 10, step = 0.001 }\nforce = [10, 20]\n"
     "duration = 0.1\naxis = \"y\"\n",
     "axes.push: got 20002 combinations (10001 t × 2 force × 1 axis × 1 duration)"),
])
def test_a_study_of_too_many_variants_is_refused_from_its_axes_before_any_run(
        tmp_path, capsys, axes, expected):
    base = SMALL[:SMALL.index("[axes.goal_offset]")]
    path = write(tmp_path, base + axes)
    assert main(["study", str(path), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and expected in error and "step too small" in error
    assert not (tmp_path / "out").exists()


def test_the_largest_study_allowed_is_accepted(tmp_path):
    path = write(tmp_path, SMALL[:SMALL.index("[axes.goal_offset]")]
                 + "[axes]\nbeta = { from = 1, to = 100, step = 1 }\n"
                 "alpha_l = { from = 1, to = 100, step = 1 }\n")
    assert len(load_study(str(path)).variants) == MAX_VARIANTS


def test_an_unreachable_cluster_is_one_line_naming_it_and_the_wait_and_exit_5(tmp_path):
    """Dask retries for ``distributed.comm.timeouts.connect`` (set to 2 s here, 30 s by
    default); the command then names the address and the time it tried, without a traceback."""
    with socket.socket() as sock:  # a port of this machine that nothing listens on
        sock.bind(("127.0.0.1", 0))
        address = f"tcp://127.0.0.1:{sock.getsockname()[1]}"
    done = subprocess.run(
        [sys.executable, "-m", "vmwbc.cli", "study", str(write(tmp_path, SMALL)), "--out",
         str(tmp_path / "out"), "--cluster", address], capture_output=True, text=True,
        timeout=300, env={**os.environ, "DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT": "2s"})
    assert done.returncode == EXIT_CLUSTER_UNREACHABLE, done.stderr
    assert "Traceback" not in done.stderr
    (line,) = [line for line in done.stderr.splitlines() if line.startswith("vmwbc: error:")]
    waited = r"(?:[2-9]|[1-9]\d+) s"  # at least the 2 s Dask was told to try for
    assert re.search(rf"no Dask scheduler answered at {address} after {waited}", line), line
    assert "nothing was run" in line
    assert not list((tmp_path / "out").glob("variants/*.json"))


def test_a_dask_cluster_gives_the_pool_s_results_and_loses_nothing_when_a_worker_dies(small,
                                                                                    tmp_path):
    """A LocalCluster of two worker processes, reached by its tcp:// address; once the first
    variant is written, one worker is killed: the scheduler gives its task to the other (or to
    the worker the nanny restarts), and every variant ends equal to the local pool's."""
    distributed = pytest.importorskip("distributed")
    study, reference = small
    out = tmp_path / "dask"
    with (distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                   dashboard_address=None) as cluster,
          distributed.Client(cluster) as client):
        pids = list(client.run(os.getpid).values())
        killed = threading.Event()

        def kill_one_worker_after_the_first_variant() -> None:
            while not killed.is_set():
                if list((out / "variants").glob("*.json")):
                    os.kill(pids[0], signal.SIGKILL)
                    killed.set()
                time.sleep(0.05)

        killer = threading.Thread(target=kill_one_worker_after_the_first_variant, daemon=True)
        killer.start()
        run = run_study(study, out, cluster=cluster.scheduler_address, progress=False)
        killed.set()
    assert run.ran == 6 and not psutil.pid_exists(pids[0])
    assert files(out) == files(reference)
    assert [without_wall_clock(r) for r in run.results] == list(files(reference).values())


def test_a_study_resumes_without_rerunning_the_finished_variants(small, tmp_path):
    study, reference = small
    out = tmp_path / "resumed"
    shutil.copytree(reference, out)
    variant_file(out, study.variants[1]).unlink()
    variant_file(out, study.variants[4]).write_text("{\"key\": \"half-writ")  # a torn file
    stale = json.loads(variant_file(out, study.variants[5]).read_text())
    variant_file(out, study.variants[5]).write_text(json.dumps({**stale, "key": "another"}))
    before = variant_file(out, study.variants[0]).stat().st_mtime_ns
    run = run_study(study, out, jobs=2, progress=False)
    assert (run.ran, run.reused) == (3, 3)
    assert variant_file(out, study.variants[0]).stat().st_mtime_ns == before
    assert files(out) == files(reference)


def test_a_killed_pool_worker_stops_the_study_with_its_finished_variants_saved(small, tmp_path):
    """``vmwbc study`` in its own process; a pool worker killed once the first variant is in:
    the command says so in one line (exit 1), the finished variants stay, and the same command
    run again ends the study with the reference's results."""
    study, reference = small
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "vmwbc.cli", "study", str(study.path), "--out", str(out),
               "--jobs", "2"]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL,
                               text=True, env={**os.environ, "MPLBACKEND": "Agg"})
    deadline = time.monotonic() + 120
    while not list((out / "variants").glob("*.json")) and time.monotonic() < deadline:
        time.sleep(0.05)
    psutil.Process(process.pid).children()[0].kill()
    _, error = process.communicate(timeout=120)
    assert process.returncode == 1
    (line,) = [line for line in error.splitlines() if line.startswith("vmwbc:")]
    assert "a worker process died" in line and "run the same command again" in line
    saved = files(out)
    assert 1 <= len(saved) < 6 and all(saved[name] == files(reference)[name] for name in saved)
    rerun = subprocess.run(command, capture_output=True, text=True, timeout=300,
                           env={**os.environ, "MPLBACKEND": "Agg"})
    assert rerun.returncode == 0, rerun.stderr
    assert f"{6 - len(saved)} run now and {len(saved)} found" in rerun.stdout
    assert files(out) == files(reference)


def test_the_local_pool_raises_when_a_worker_dies(small, tmp_path, monkeypatch):
    """The library's side of the same: :class:`StudyInterruptedError`, nothing half-written."""
    study, _ = small
    monkeypatch.setattr("vmwbc.studies.engine.run_variant", _die)
    with pytest.raises(StudyInterruptedError, match="0 of 6 variants are saved"):
        run_study(study, tmp_path, jobs=1, progress=False)
    assert not list(tmp_path.rglob("*.json"))


def _die(variant):
    os._exit(9)


def test_the_summaries_derive_the_largest_push_and_the_zone_shares():
    def result(force, completed, offset=(0.0, 0.0, 0.0), holds=True):
        run = {"weights": "static", "status": "completed" if completed else "fell"}
        return {"variant": {"scenario": "s", "goal_offset": list(offset),
                            "push": {"t": 1.0, "force": force, "axis": "y", "duration": 0.1}},
                "runs": [run], "claims": [{"claim": "c", "holds": holds}]}

    pushes = [result(f, ok) for f, ok in [(-20, False), (-10, True), (0, True), (10, True),
                                          (20, True), (30, False), (40, True)]]
    rows = {row["direction"]: row["largest_push_survived_n"] for row in largest_pushes(pushes)}
    assert rows == {"+y": 20, "-y": 10}
    cells = [result(0, True, (x, y, 0.0), holds=abs(x) < 0.03)
             for x in (-0.04, -0.02, 0.0, 0.02, 0.04) for y in (-0.04, 0.0, 0.04)]
    assert zone_shares(cells) == {"c": {0.02: (3, 3), 0.04: (9, 15)}}


def test_the_bench_runs_a_study_on_both_executors_with_the_same_results(tmp_path):
    """`vmwbc bench --study`: the local pool, then a `local:2` Dask cluster started by the
    engine, on a one-variant study; it reports both speeds and that the results agree."""
    pytest.importorskip("distributed")
    from vmwbc.studies.bench import executor_report, executor_speed

    study = load_study(str(write(tmp_path, SMALL.replace("duration = 0.4", "duration = 0.2")
                                 .replace("y = [-0.01, 0.01]", "y = [0.0]")
                                 .replace("x = { from = -0.01, to = 0.01, step = 0.01 }",
                                          "x = [0.0]"))))
    result = executor_speed(study, jobs=2)
    assert result["same_results"] and result["runs"] == 2
    assert all(t["runs_per_minute"] > 0 for t in result["executors"].values())
    assert "the same results from both: **yes**" in executor_report(result)


def test_a_figure_of_a_study_that_is_not_a_goal_grid_is_refused_before_any_run(tmp_path, capsys):
    assert main(["study", "robustness", "--out", str(tmp_path / "out"), "--figure",
                 str(tmp_path / "map.png")]) == 2
    assert "--figure: got" in capsys.readouterr().err and not (tmp_path / "out").exists()
