"""The ``vmwbc`` command line: ``vmwbc reproduce`` (the paper's results) and friends.

Exit codes: 0 done (a run that fell is a result, not a failure); 2 bad input, before anything is
simulated; 3 an output could not be written (one line on stderr per output, naming it and the
OS error; every other output is kept); 4 the controller failed (the QP failed on more than half
of a run's steps); 1 a study's worker process died; 5 a study's Dask scheduler did not answer
(nothing was run); 130 interrupted (Ctrl-C). When several apply, the first of 130, 3, 4 wins.

The module holds every command's flags, their checks (a bad flag is one line naming it, exit 2,
before any work) and its printout, and nothing the library does: about 500 lines, one short
function per command, kept in one file so that the command line's words and its exit codes are
read in one place.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, TextIO

from vmwbc.errors import VmwbcInputError, check_duration
from vmwbc.files import OutputError, destination, in_place, is_stdout
from vmwbc.runs.scenario import known_scenarios

if TYPE_CHECKING:
    from vmwbc.studies.study import Study

EXIT_BAD_INPUT = 2
EXIT_OUTPUT_FAILED = 3
EXIT_CONTROLLER_FAILED = 4
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report Ctrl-C
EXIT_STUDY_INTERRUPTED = 1  # a worker process died: the finished variants are saved
EXIT_CLUSTER_UNREACHABLE = 5  # a study's Dask scheduler did not answer: nothing was run
EXIT_CODES = ("Exit codes: 0 done (a fall is a result), 1 a study's worker process died (its "
              "finished variants are kept: run it again to resume), 2 bad input, 3 an output "
              "could not be written, 4 the controller failed (its QP failed on most steps), "
              "5 a study's Dask scheduler did not answer (nothing was run), 130 interrupted")
OUTPUTS = ("Outputs: a file path (written atomically), '-' for standard output, or a device or "
           "FIFO (written in place; /dev/null discards).")
#: The scenarios ``vmwbc bench`` times: a two-hand one and the balance perturbation.
BENCH_SCENARIOS = ("constrained_configuration", "balance_perturbation")

def writable_directory(path: Path, option: str = "--out") -> Path:
    """``path`` created if needed and checked writable, before any work starts."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as error:
        raise VmwbcInputError(
            f"{option}: cannot write into {str(path)!r} ({error.strerror}), "
            "expected a writable folder"
        ) from None
    return path


def writable_file(text: str, option: str) -> Path:
    """The output ``text`` checked writable before any work starts: ``-`` (standard output), a
    device or a FIFO that may be written, or a file whose folder (a link's, if it is one) takes
    files."""
    path = Path(text)
    if is_stdout(text):
        return path
    if in_place(path):
        if not os.access(path, os.W_OK):
            raise VmwbcInputError(f"{option}: cannot write to {text!r} (permission denied), "
                                  "expected a writable file, device or FIFO")
        return path
    target = destination(path)
    writable_directory(target.parent, option)
    if target.is_dir():
        raise VmwbcInputError(f"{option}: got {text!r}, a folder; expected a file path")
    return path


def printout(*targets: Path | None) -> TextIO:
    """Where the command's own printout goes: stderr if one of ``targets`` is standard output
    (``-``), so that it holds that output alone; else stdout."""
    return sys.stderr if any(t is not None and is_stdout(t) for t in targets) else sys.stdout


def report_failures(failures: Sequence[object]) -> int:
    """One line on stderr per output that could not be written; the exit code they make."""
    for failure in failures:
        print(f"vmwbc: error: {failure}", file=sys.stderr)
    return EXIT_OUTPUT_FAILED if failures else 0


def reproduce(args: argparse.Namespace) -> int:
    """Reproduce the paper's results into ``args.out`` and print the claims table."""
    from vmwbc.files import save_json
    from vmwbc.studies.reproduce import reproduce as run_all

    out = writable_directory(Path(args.out))
    target = writable_file(args.json, "--json") if args.json else None
    shown = printout(target)
    report = run_all(out, qp=args.qp, jobs=args.jobs,
                     progress=lambda line: print(line, file=shown))
    failures = list(report["failed_outputs"])
    print(file=shown)
    print(report["table"], file=shown)
    print(f"Results table: {out / 'results.md'}", file=shown)
    if target is not None:
        try:
            save_json(target, {"runs": report["runs"], "claims": report["claims"]})
        except OutputError as error:
            failures.append(error)
    return report_failures(failures)


class Announce:
    """A run observer that says on stderr when the simulation starts: Ctrl-C stops it from then."""

    def __init__(self, text: str) -> None:
        self.text = text

    def start(self, setup: object) -> None:
        """Print the line."""
        print(self.text, file=sys.stderr, flush=True)

    def step(self, sample: object, step: object) -> None:
        """Nothing per step."""

    def event(self, event: object) -> None:
        """Nothing per event."""

    def finish(self, metrics: dict[str, object]) -> None:
        """Nothing at the end."""


def run(args: argparse.Namespace) -> int:
    """Run one scenario with static or variable weights, or strict, and print its metrics."""
    from vmwbc.files import save_json
    from vmwbc.runs.runner import run_scenario
    from vmwbc.runs.scenario import load_scenario
    from vmwbc.runs.stack import check_weights, strict_hierarchy
    from vmwbc.sim.pushes import parse_push
    from vmwbc.sim.world import TIME_STEP
    from vmwbc.views.recorder import Recorder
    from vmwbc.views.sinks import file_recording
    from vmwbc.wbc.controller import check_control_rate

    scenario = load_scenario(args.scenario)
    check_weights(args.weights, "--weights")
    strict_hierarchy(scenario)
    target = writable_file(args.json, "--json") if args.json else None
    if args.duration is not None:
        check_duration("--duration", args.duration)
    rrd = writable_file(args.rrd, "--rrd") if args.rrd else None
    if target is not None and rrd is not None and is_stdout(target) and is_stdout(rrd):
        raise VmwbcInputError("--rrd: got '-', but --json already writes to standard output; "
                              "expected one of them to go elsewhere")
    pushes = [parse_push(text, "--push") for text in args.push]
    # run_scenario checks these too, but only after the recording streams below exist: checked
    # here, bad input leaves no recording file behind.
    check_control_rate(scenario.control_rate if args.control_rate is None else args.control_rate,
                       1.0 / TIME_STEP)
    name = f"{scenario.name}_{args.weights}"
    recorder = Recorder(file_recording(rrd, recording_name=name)) if rrd else None
    viewer = Recorder(spawn_viewer(name)) if args.spawn else None
    how = "strict priorities" if args.weights == "strict" else f"{args.weights} weights"
    announce = Announce(f"vmwbc: running {scenario.name} with {how} "
                        "(Ctrl-C stops it)")
    result = run_scenario(scenario, args.weights, qp=args.qp, duration=args.duration,
                          control_rate=args.control_rate, pushes=pushes,
                          observers=[announce, *(r for r in (recorder, viewer) if r)])
    # The metrics first, whatever became of the recording (a failed one never stops a run).
    metrics = result.metrics
    if target is None or not is_stdout(target):
        print(json.dumps(metrics, indent=2), file=printout(rrd))
    failures: list[object] = []
    if target is not None:
        try:
            save_json(target, metrics)
        except OutputError as error:
            failures.append(error)
    if recorder is not None and recorder.error is not None:
        failures.append(recorder.error)
    elif rrd and not in_place(rrd):
        print(f"Recording: {rrd} (open it with: rerun {rrd})", file=sys.stderr)
    code = report_failures(failures)
    if metrics["status"] == "interrupted":
        return EXIT_INTERRUPTED
    if metrics["status"] == "controller_failed":
        qp = metrics["qp"]
        print(f"vmwbc: controller failed: the QP failed on {qp['failures']} of {qp['steps']} "
              f"steps ({qp['failed_share']:.0%})", file=sys.stderr)
        return code or EXIT_CONTROLLER_FAILED
    return code


def spawn_viewer(name: str) -> Any:
    """``--spawn``: a recording stream to a live viewer, a failure to start it named after the
    option."""
    from vmwbc.views.sinks import spawned_recording

    try:
        return spawned_recording(recording_name=name)
    except VmwbcInputError as error:
        raise VmwbcInputError(f"--spawn: {error}") from None


def print_and_save(args: argparse.Namespace, compute: Callable[[], Any],
                   table: Callable[[Any], str]) -> None:
    """Check ``--json`` first, run ``compute``, print its ``table``, save it as JSON if asked."""
    from vmwbc.files import save_json

    target = writable_file(args.json, "--json") if args.json else None
    report = compute()
    print(table(report), file=printout(target))
    if target is not None:
        save_json(target, report)


def run_one_study(name_or_path: str, out: Path, args: argparse.Namespace,
                  target: Path | None = None, figure: Path | None = None,
                  compare_with: Path | None = None) -> int:
    """Run a study into ``out`` (resuming), print its summary, write its collated JSON and
    summary there, and also to ``target`` and its claim map to ``figure`` if asked; with
    ``compare_with`` (a stored claim map of the same grid), its strict runs against that map's
    variable ones: the strict layer's tables, and the figure is the layer's.

    Returns the exit code: 0, :data:`EXIT_STUDY_INTERRUPTED` when a worker process died, or
    :data:`EXIT_CLUSTER_UNREACHABLE` when the Dask scheduler did not answer.
    """
    from vmwbc.studies.engine import (
        ClusterUnreachableError,
        StudyInterruptedError,
        check_cluster,
        run_study,
    )
    from vmwbc.studies.report import save_report, study_report
    from vmwbc.studies.study import load_study
    from vmwbc.studies.summaries import goal_grid_axes

    study = load_study(name_or_path)
    if args.cluster:
        check_cluster(args.cluster, "--cluster")
    axes = goal_grid_axes([{"variant": variant.values} for variant in study.variants])
    if figure is not None and not axes:
        raise VmwbcInputError(f"--figure: got {str(figure)!r} for a study that is not a claim "
                              "map, expected a study whose goals move on a grid of two axes")
    soft = None if compare_with is None else counterpart(study, compare_with)
    if figure is not None and soft is None and not {"static", "variable"} <= set(
            study.weightings):
        raise VmwbcInputError(f"--figure: got {str(figure)!r} for a study without static and "
                              "variable runs (no claims), expected --compare-with a claim map "
                              "to draw the strict layer")
    writable_directory(out)
    try:
        run = run_study(study, out, jobs=args.jobs, cluster=args.cluster)
    except (StudyInterruptedError, ClusterUnreachableError) as error:
        print(f"vmwbc: error: {error}", file=sys.stderr)
        return (EXIT_STUDY_INTERRUPTED if isinstance(error, StudyInterruptedError)
                else EXIT_CLUSTER_UNREACHABLE)
    report = study_report(study, run.results, axes, soft, str(compare_with),
                          draw=figure is not None)
    print(report.text)
    executor = f"Dask cluster {args.cluster}" if args.cluster else f"{args.jobs} local processes"
    print(f"{study.name}: {len(study.variants)} variants, {run.ran} run now and {run.reused} "
          f"found in {out}, in {run.wall_time_s:.0f} s on {executor}"
          + (f" ({run.runs_per_minute:.1f} runs per minute)" if run.ran else ""))
    for path in save_report(report, out, target, figure):
        print(f"Written: {path}")
    return 0


def counterpart(study: Study, path: Path) -> list[dict[str, Any]]:
    """``--compare-with``: the stored results a study's strict runs are compared with, checked
    to hold a variable run on each of its variants, before any run."""
    from vmwbc.studies.strict_layer import read_counterpart

    if "strict" not in study.weightings:
        raise VmwbcInputError(f"--compare-with: got {str(path)!r} for a study without strict "
                              "runs, expected a study whose weightings include strict")
    try:
        return read_counterpart(path, [variant.values for variant in study.variants])
    except VmwbcInputError as error:
        raise VmwbcInputError(f"--compare-with: {error}") from None


def study(args: argparse.Namespace) -> int:
    """Run a study file's variants, each with the study's weightings, and print where the claims
    hold (and, with ``--compare-with``, its strict runs against a claim map's variable ones)."""
    target = writable_file(Path(args.json), "--json") if args.json else None
    figure = writable_file(Path(args.figure), "--figure") if args.figure else None
    compare_with = Path(args.compare_with) if args.compare_with else None
    return run_one_study(args.file, Path(args.out), args, target, figure, compare_with)


#: The short commands for the shipped studies of ``data/studies/`` they run.
SHORT_STUDIES = {
    "robustness": ("the claims with goals moved by 2 cm", ("robustness",)),
    "sensitivity": ("β, α_l and the conflict timed together or staggered",
                    ("sensitivity_beta", "sensitivity_alpha_l", "conflict")),
    "pushes": ("the largest push survived, both weightings", ("pushes",)),
}


def short_study(args: argparse.Namespace) -> int:
    """Run the shipped studies of a short command, each into ``--out``/NAME."""
    _, names = SHORT_STUDIES[args.command]
    folder = writable_directory(Path(args.json_dir), "--json-dir") if args.json_dir else None
    for name in names:
        code = run_one_study(name, Path(args.out) / name, args,
                             folder / f"{name}.json" if folder else None)
        if code:
            return code
    return 0


def bench(args: argparse.Namespace) -> None:
    """Time the fast and the cvxpy paths side by side and print the table of figures; with
    ``--study``, time a study on the local pool and on a local Dask cluster instead."""
    from vmwbc.studies.bench import bench_scenario, executor_report, executor_speed, report

    if args.study:
        from vmwbc.studies.study import load_study

        loaded = load_study(args.study)
        print_and_save(args, lambda: executor_speed(loaded, args.jobs), executor_report)
        return

    def run_all() -> list[dict[str, object]]:
        results = []
        for name in args.scenarios:
            print(f"vmwbc bench: {name} ...", file=sys.stderr, flush=True)
            results.append(bench_scenario(name))
        return results

    print_and_save(args, run_all, report)


def demo(args: argparse.Namespace) -> None:
    """Run a controller demo and print (and optionally save) its measurements."""
    from vmwbc.files import save_json
    from vmwbc.runs.demos import run_demo

    target = writable_file(args.json, "--json") if args.json else None
    if args.duration is not None:
        check_duration("--duration", args.duration)
    report = run_demo(args.name, args.duration, args.control_rate, args.qp).as_dict()
    width = max(map(len, report))
    for key, value in report.items():
        shown = f"{value:.6g}" if isinstance(value, float) else str(value)
        print(f"{key:<{width}}  {shown}", file=printout(target))
    if target is not None:
        save_json(target, report)


def add_qp_argument(command: argparse.ArgumentParser) -> None:
    """The ``--qp`` option: which path solves the QP."""
    command.add_argument("--qp", choices=("dense", "cvxpy"), default="dense",
                         help="the fast dense path (default) or the cvxpy reference")


def add_jobs_argument(command: argparse.ArgumentParser) -> None:
    """The ``--jobs`` option: how many runs go in parallel."""
    command.add_argument("--jobs", type=positive_int, default=min(2, os.cpu_count() or 1),
                         help="runs in parallel (default: 2, or 1 on a single core)")


def add_executor_arguments(command: argparse.ArgumentParser) -> None:
    """``--jobs`` and ``--cluster``: where a study's variants run."""
    add_jobs_argument(command)
    command.add_argument("--cluster", metavar="ADDRESS",
                         help="run on a Dask cluster: tcp://HOST:PORT of its scheduler, or "
                              "local:N to start N local workers (needs vmwbc[cluster])")


def positive_int(text: str) -> int:
    """An argparse type: a whole number ≥ 1."""
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"got {text!r}, expected a whole number ≥ 1")
    return int(text)


class OneLineErrors(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, exit code 2, no usage dump."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``vmwbc`` and its sub-commands."""
    parser = OneLineErrors(
        prog="vmwbc", description="Variance Modulated Task Prioritization in Whole-Body Control.",
        epilog=f"{OUTPUTS} {EXIT_CODES}.")
    parser.add_argument("--debug", action="store_true", help="show a traceback on errors")
    commands = parser.add_subparsers(dest="command", required=True)
    command = commands.add_parser("reproduce", help="reproduce the paper's results")
    command.add_argument("--out", default="results", help="output folder (default: results/)")
    command.add_argument("--json", help="also write all runs' metrics and the claims here")
    add_jobs_argument(command)
    add_qp_argument(command)
    command.set_defaults(handler=reproduce)
    command = commands.add_parser("run", help="run one scenario with static or variable weights, "
                                  "or strict priorities",
                                  epilog=f"{OUTPUTS} {EXIT_CODES}.")
    command.add_argument("scenario", help="a name in data/scenarios/ or a path to a TOML file")
    command.add_argument("--weights", required=True,
                         help="static, variable, or strict (static weights in the levels of "
                              "the scenario's [[hierarchy]], by default balance ≻ hands "
                              "and posture)")
    command.add_argument("--json", help="also write the run's metrics to this JSON file")
    command.add_argument("--duration", type=float, help="simulated seconds (default: the "
                         "longest trajectory plus the scenario's extra_time)")
    command.add_argument("--control-rate", type=float, help="Hz (default: the scenario's)")
    command.add_argument("--rrd", help="write a Rerun recording of every control step here")
    command.add_argument("--spawn", action="store_true",
                         help="stream the run live to a Rerun viewer (needs a display)")
    command.add_argument("--push", action="append", default=[], metavar="SPEC",
                         help='push the chest, e.g. "t=3.0,force=40,axis=y,duration=0.1" '
                              "(repeatable)")
    add_qp_argument(command)
    command.set_defaults(handler=run)
    command = commands.add_parser("study", help="run a study file: variants × weightings "
                                  "(static and variable, or the file's)")
    command.add_argument("file", help="a name in data/studies/ or a path to a study TOML file")
    command.add_argument("--out", required=True,
                         help="output folder: one JSON per finished variant (a study resumes)")
    command.add_argument("--json", help="also write the collated results to this JSON file")
    command.add_argument("--figure", help="also draw a goal grid's claim map into this PNG "
                         "(with --compare-with, its strict layer)")
    command.add_argument("--compare-with", metavar="JSON",
                         help="a stored claim map of the same goal grid (data/claim_maps/"
                              "map_NAME.json): compare the study's strict runs with its "
                              "variable ones, cell by cell")
    add_executor_arguments(command)
    command.set_defaults(handler=study)
    for name, (what, names) in SHORT_STUDIES.items():
        command = commands.add_parser(name, help=f"{what} (vmwbc study {', '.join(names)})")
        command.add_argument("--out", default="results",
                             help="each study goes into OUT/NAME (default: results/)")
        command.add_argument("--json-dir", help="also write each study's results to "
                             "DIR/NAME.json (the stored ones: --json-dir data)")
        add_executor_arguments(command)
        command.set_defaults(handler=short_study)
    command = commands.add_parser("bench", help="time the fast and the cvxpy QP paths, soft and "
                                  "strict")
    command.add_argument("--json", help="also write the figures to this JSON file")
    command.add_argument("--scenarios", nargs="+", default=list(BENCH_SCENARIOS),
                         choices=known_scenarios(), help="default: %(default)s")
    command.add_argument("--study", help="instead, runs per minute of this study on the local "
                         "pool and on a local Dask cluster of --jobs workers")
    add_jobs_argument(command)
    command.set_defaults(handler=bench)
    command = commands.add_parser("demo", help="run the controller standing or reaching")
    command.add_argument("name", choices=("standing", "reaching"))
    command.add_argument("--duration", type=float, help="simulated seconds (10 / 3.5 by default)")
    command.add_argument("--control-rate", type=float, default=1000.0, help="Hz (default 1000)")
    add_qp_argument(command)
    command.add_argument("--json", help="also write the measurements to this JSON file")
    command.set_defaults(handler=demo)
    course = commands.add_parser("course", help="hand out the course: lessons, exercises, "
                                 "solutions").add_subparsers(dest="action", required=True)
    command = course.add_parser("copy", help="copy the lessons, exercises and solutions into a "
                                "new or empty folder, laid out as in the repository")
    command.add_argument("folder", type=Path, help="where the copy goes (new or empty)")
    command.add_argument("--no-solutions", dest="solutions", action="store_false",
                         help="leave course/solutions/ out (for students)")
    command.set_defaults(handler=course_copy)
    return parser


def course_copy(args: argparse.Namespace) -> int:
    """``vmwbc course copy FOLDER``: the shipped course, laid out as in the repository."""
    from vmwbc.course.handout import copy_course

    copied = copy_course(args.folder, solutions=args.solutions)
    lessons = sum(path.parent.name == "notebooks" for path in copied)
    print(f"copied {len(copied)} files into {args.folder}: {lessons} lessons in notebooks/, "
          f"the course in course/, the pages they link to in docs/")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``vmwbc``; bad input gives one line on stderr and exit code 2, an output that could
    not be written exit code 3, Ctrl-C 130 (the module docstring lists them all)."""
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args) or 0
    except (VmwbcInputError, OutputError) as error:
        if args.debug:
            traceback.print_exc()
        print(f"vmwbc: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT if isinstance(error, VmwbcInputError) else EXIT_OUTPUT_FAILED
    except KeyboardInterrupt:
        print("vmwbc: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
