"""The ``vmwbc`` command line: ``vmwbc reproduce`` (the paper's results) and friends."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from vmwbc.errors import VmwbcInputError, check_positive

EXIT_BAD_INPUT = 2

#: Fig. 1 of the paper: a 3D trajectory through 4 waypoints (positions in m, times in s).
FIG1_WAYPOINTS = np.array(
    [[0.0, 0.0, 0.0], [0.10, 0.25, 0.10], [0.30, 0.15, 0.25], [0.45, 0.35, 0.05]]
)
FIG1_TIMES = np.array([0.0, 2.0, 4.0, 6.0])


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


def writable_file(path: Path, option: str) -> Path:
    """``path`` checked writable (its folder exists and takes files), before any work starts."""
    writable_directory(path.parent, option)
    if path.is_dir():
        raise VmwbcInputError(f"{option}: got {str(path)!r}, a folder; expected a file path")
    return path


def save_atomically(path: Path, write: Callable[[Path], None]) -> None:
    """Call ``write`` on a temporary file beside ``path``, then move it into place.

    A run that fails half-way leaves no half-written output behind.
    """
    handle, temporary = tempfile.mkstemp(
        dir=path.parent, prefix=f".{path.stem}-", suffix=path.suffix
    )
    os.close(handle)
    try:
        write(Path(temporary))
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.unlink(temporary)


def reproduce(args: argparse.Namespace) -> None:
    """Reproduce what exists of the paper's results into ``args.out``."""
    import matplotlib

    matplotlib.use("Agg")
    from vmwbc.figures import fig1_variance_and_weights
    from vmwbc.trajectory import WaypointTrajectory

    out = writable_directory(Path(args.out))
    trajectory = WaypointTrajectory(FIG1_WAYPOINTS, FIG1_TIMES)
    figure = fig1_variance_and_weights(trajectory)
    target = out / "fig1_variance_and_weights.png"
    save_atomically(target, lambda path: figure.savefig(path, dpi=120))
    print(f"Fig. 1 (GP variance of a 4-waypoint trajectory and its weights): {target}")
    sigma2 = np.var(trajectory.path, axis=0, ddof=1)  # σ_k² of eq. 12
    largest = trajectory.variance_profile.max(axis=0) / sigma2
    print(f"  largest var/σ_k² per DoF between waypoints: {np.round(largest, 3).tolist()}")
    print(
        "Not yet reproduced: the three scenarios of §III (constrained configuration, workspace "
        "violation, balance perturbation) need the iCub, the whole-body QP and the scenario "
        "runner, which are still being built."
    )


def demo(args: argparse.Namespace) -> None:
    """Run a controller demo and print (and optionally save) its measurements."""
    from vmwbc.demos import run_demo

    target = writable_file(Path(args.json), "--json") if args.json else None
    if args.duration is not None:
        check_positive("--duration", args.duration)
    report = run_demo(args.name, args.duration, args.control_rate, args.qp).as_dict()
    width = max(map(len, report))
    for key, value in report.items():
        shown = f"{value:.6g}" if isinstance(value, float) else str(value)
        print(f"{key:<{width}}  {shown}")
    if target is not None:
        save_atomically(target, lambda path: path.write_text(json.dumps(report, indent=2)))


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``vmwbc`` and its sub-commands."""
    parser = argparse.ArgumentParser(
        prog="vmwbc", description="Variance Modulated Task Prioritization in Whole-Body Control."
    )
    parser.add_argument("--debug", action="store_true", help="show a traceback on errors")
    commands = parser.add_subparsers(dest="command", required=True)
    command = commands.add_parser("reproduce", help="reproduce the paper's results")
    command.add_argument("--out", default="results", help="output folder (default: results/)")
    command.set_defaults(handler=reproduce)
    command = commands.add_parser("demo", help="run the controller standing or reaching")
    command.add_argument("name", choices=("standing", "reaching"))
    command.add_argument("--duration", type=float, help="simulated seconds (10 / 3.5 by default)")
    command.add_argument("--control-rate", type=float, default=1000.0, help="Hz (default 1000)")
    command.add_argument("--qp", choices=("dense", "cvxpy"), default="dense",
                         help="the fast dense path (default) or the cvxpy reference")
    command.add_argument("--json", help="also write the measurements to this JSON file")
    command.set_defaults(handler=demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``vmwbc``; bad input gives one line on stderr and exit code 2."""
    args = build_parser().parse_args(argv)
    try:
        args.handler(args)
    except VmwbcInputError as error:
        if args.debug:
            traceback.print_exc()
        print(f"vmwbc: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
