"""``vmwbc study``: run a study's variants on a local process pool or a Dask cluster, resumably.

Each variant (:mod:`vmwbc.studies.study`) is one task: a run per weighting of its study (static
and variable by default, strict if asked) and the claims checked on the static and variable
pair. The process that runs the study collects the results as they finish
and writes each one to ``OUT/variants/NNNN.json`` at once (atomically, :mod:`vmwbc.files`), so
that whatever stops the study (Ctrl-C, a killed process, a lost worker) leaves every finished
variant on disk; run the same command again and it goes on with the missing ones only.

Two executors run the tasks, with the same results bit for bit (wall-clock fields aside):

- a local process pool (``--jobs N``, the default);
- a Dask distributed cluster (``--cluster tcp://HOST:PORT``, or ``--cluster local:N`` to start a
  local one of N single-threaded worker processes), with Dask installed as the optional extra
  ``vmwbc[cluster]``. The workers need vmwbc installed, not the study's folder: every task
  carries its scenario, and the results come back to the process that writes them. A worker
  that dies takes only its running task with it, which the scheduler gives to another worker.
"""

from __future__ import annotations

import json
import re
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from vmwbc.errors import VmwbcInputError
from vmwbc.files import save_json
from vmwbc.runs.claims import check_claims
from vmwbc.runs.runner import run_scenario
from vmwbc.studies.study import Study, Variant

#: The fields that measure the machine rather than the run: left out when results are compared.
WALL_CLOCK_FIELDS = ("wall_time_s", "median_solve_ms")
CLUSTER_FORMS = "tcp://HOST:PORT or local:N"

Submit = Callable[[Callable[[Variant], dict[str, Any]], Variant], Future]


def run_variant(variant: Variant) -> dict[str, Any]:
    """Run ``variant`` with each of its weightings; its runs' metrics and the claims on the
    static and variable pair (none without it)."""
    runs = [run_scenario(variant.scenario, weights, duration=variant.duration,
                         control_rate=variant.control_rate, pushes=variant.pushes).metrics
            for weights in variant.weightings]
    if any(run["status"] == "interrupted" for run in runs):
        raise KeyboardInterrupt  # Ctrl-C reached the worker too: a cut run is not a result
    return {"index": variant.index, "key": variant.key, "variant": variant.values,
            "claims": check_claims(runs), "runs": runs}


def variant_file(out: Path, variant: Variant) -> Path:
    """Where ``variant``'s result is written in the output folder ``out``."""
    return out / "variants" / f"{variant.index:04d}.json"


def stored_result(out: Path, variant: Variant) -> dict[str, Any] | None:
    """``variant``'s result from an earlier run of the study into ``out``, if it is there."""
    path = variant_file(out, variant)
    try:
        result = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return result if result.get("key") == variant.key else None


def check_cluster(address: str, name: str = "cluster") -> str:
    """``address`` checked to be ``tcp://HOST:PORT`` or ``local:N``; an error names the argument
    ``name``."""
    if not re.fullmatch(r"tcp://[^\s:/]+:\d+|local:[1-9]\d*", address):
        raise VmwbcInputError(f"{name}: got {address!r}, expected {CLUSTER_FORMS}")
    return address


@contextmanager
def local_pool(jobs: int) -> Iterator[tuple[Submit, Callable]]:
    """A pool of ``jobs`` local processes: its submit and its as_completed."""
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        yield pool.submit, as_completed


@contextmanager
def dask_cluster(address: str) -> Iterator[tuple[Submit, Callable]]:
    """A Dask cluster, at ``tcp://HOST:PORT`` or started here for ``local:N``."""
    check_cluster(address)
    try:
        from distributed import Client, LocalCluster
        from distributed import as_completed as dask_as_completed
    except ImportError:
        raise VmwbcInputError(
            f"cluster: got {address!r}, but Dask is not installed; expected it "
            "installed with: pip install 'vmwbc[cluster]'") from None
    cluster = None
    if address.startswith("local:"):
        cluster = LocalCluster(n_workers=int(address.removeprefix("local:")),
                               threads_per_worker=1, processes=True, dashboard_address=None)
    try:
        with connect(Client, cluster or address) as client:
            def submit(function: Callable, variant: Variant) -> Future:
                # pure=False: a task is a simulation, never shared between two submissions.
                return client.submit(function, variant, pure=False)

            yield submit, dask_as_completed
    finally:
        if cluster is not None:
            cluster.close()


def connect(client_class: type, cluster: Any) -> Any:
    """A Dask client of ``cluster`` (an address or a local cluster), or a one-line error.

    Dask retries a scheduler that does not answer for as long as its setting
    ``distributed.comm.timeouts.connect`` says (30 s unless set, e.g. through the environment
    variable ``DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT``), then raises ``OSError``.
    """
    start = time.perf_counter()
    try:
        return client_class(cluster)
    except OSError:
        raise ClusterUnreachableError(
            f"no Dask scheduler answered at {cluster} after {time.perf_counter() - start:.0f} s "
            "of trying: start one there (`dask scheduler`) or check the address; nothing was "
            "run") from None


class ClusterUnreachableError(RuntimeError):
    """The Dask scheduler a study was sent to did not answer; nothing was run."""


class StudyInterruptedError(RuntimeError):
    """A study stopped before its end (a worker process died); its finished variants are saved."""


@dataclass(frozen=True)
class StudyRun:
    """What a call of :func:`run_study` did: the results, how many variants it ran and found
    stored, and how many runs it made (one per variant and weighting), how fast."""

    results: list[dict[str, Any]]
    ran: int
    reused: int
    wall_time_s: float
    runs: int

    @property
    def runs_per_minute(self) -> float:
        """The runs this call made per minute of its wall time."""
        return self.runs * 60.0 / self.wall_time_s if self.ran else 0.0


def run_study(study: Study, out: Path, jobs: int = 2, cluster: str | None = None,
              progress: bool = True) -> StudyRun:
    """Run the variants of ``study`` not yet in ``out``; return all of them, in study order.

    Args:
        study: from :func:`~vmwbc.studies.study.load_study`.
        out: the output folder; ``out/variants/`` holds one JSON file per finished variant.
        jobs: local processes, without ``cluster``.
        cluster: a Dask scheduler's ``tcp://HOST:PORT``, or ``local:N``.
        progress: show a progress bar (tqdm) on stderr.
    """
    start = time.perf_counter()
    results = {v.index: stored_result(out, v) for v in study.variants}
    todo = [v for v in study.variants if results[v.index] is None]
    reused = len(study.variants) - len(todo)
    if todo:
        executor = dask_cluster(cluster) if cluster else local_pool(jobs)
        try:
            with (executor as (submit, completed),
                  tqdm(total=len(study.variants), initial=reused, desc=study.name,
                       unit="variant", disable=not progress) as bar):
                futures = {submit(run_variant, variant): variant for variant in todo}
                for future in completed(futures):
                    variant = futures[future]
                    results[variant.index] = result = future.result()
                    save_json(variant_file(out, variant), result)
                    bar.update()
        except BrokenProcessPool:
            saved = sum(result is not None for result in results.values())
            raise StudyInterruptedError(
                f"a worker process died; {saved} of {len(study.variants)} variants are saved in "
                f"{out / 'variants'}: run the same command again to go on") from None
    return StudyRun([results[v.index] for v in study.variants], len(todo), reused,
                    time.perf_counter() - start, sum(len(v.weightings) for v in todo))


def collate(study: Study, results: list[dict[str, Any]]) -> dict[str, Any]:
    """The study's results as one JSON-ready dict: what ``--json`` writes and ``data/`` stores."""
    return {"study": study.name, "title": study.title, "duration_s": study.duration,
            "variants": results}


def without_wall_clock(value: Any) -> Any:
    """``value`` (nested dicts and lists) without the :data:`WALL_CLOCK_FIELDS`."""
    if isinstance(value, dict):
        return {k: without_wall_clock(v) for k, v in value.items()
                if k not in WALL_CLOCK_FIELDS}
    if isinstance(value, list):
        return [without_wall_clock(v) for v in value]
    return value
