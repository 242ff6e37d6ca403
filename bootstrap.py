"""Set up vmwbc in a virtual environment inside the repo, then run its main job or its tests.

    python3 bootstrap.py reproduce [ARGS...]   # set up, then `vmwbc reproduce ARGS...`
    python3 bootstrap.py test [PYTEST ARGS...] # set up, then the whole test suite
    python3 bootstrap.py lock                  # re-resolve pyproject.toml into requirements.lock

Only Python 3.11, 3.12 or 3.13 with pip and its venv module is needed (Debian and Ubuntu ship
the venv module apart: `apt install python3-venv`). The first call creates `.venv/` and installs
the package in editable mode with its dev, cluster (Dask) and docs (Sphinx) extras, every
dependency at the version `requirements.lock` pins (the versions the stored notebook outputs
were made with); later calls reinstall only when `pyproject.toml` or the lock changed, so they
start at once. Outside the
repo, the set-up writes Rerun's own user setting that turns its analytics off
(`~/.config/rerun/`; `rerun analytics enable` undoes it), and the first run caches the iCub's
cleaned URDFs in `~/.cache/vmwbc`.
The test command also needs a browser (`tests/test_browser.py`, `tests/test_docs.py`). When
`/usr/bin/chromium` is missing it can install Debian's `chromium` package system-wide (`apt-get`,
as root: about 115 MB to download, 360 MB on disk, about a minute and a half), and asks first.
`VMWBC_CHROMIUM=install` installs it without asking (CI's `.ci/run` sets it),
`VMWBC_CHROMIUM=skip` never installs it; unset, a terminal is asked y/N, and without a terminal
nothing is installed. When it is not installed, the test command says why and the browser tests
are skipped with that reason.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import venv
from collections.abc import Callable, Mapping
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
STAMP = VENV / ".vmwbc-installed"
LOCK = ROOT / "requirements.lock"
EXTRAS = "dev,cluster,docs"
"""The optional dependencies installed with vmwbc: the tests' tools, Dask, the documentation's."""
#: The newest Python that pyproject.toml admits (``requires-python``).
NEWEST_PYTHON = (3, 13)


def install_stamp() -> str:
    """What the installed environment depends on: the project file, the lock and this Python."""
    inputs = (ROOT / "pyproject.toml").read_bytes() + LOCK.read_bytes()
    return hashlib.sha256(inputs + sys.version.encode()).hexdigest()


def set_up() -> None:
    """Create `.venv/` and install vmwbc into it, unless that is already done."""
    if not (3, 11) <= sys.version_info[:2] <= NEWEST_PYTHON:
        sys.exit(f"bootstrap.py: Python 3.11 to {'.'.join(map(str, NEWEST_PYTHON))} is needed, "
                 f"this is {sys.version.split()[0]}")
    if not (BIN / "python").exists():
        print(f"bootstrap.py: creating the virtual environment {VENV}", flush=True)
        venv.create(VENV, with_pip=True)
    if STAMP.exists() and STAMP.read_text() == install_stamp():
        return
    print("bootstrap.py: installing vmwbc and its locked dependencies (about a minute)",
          flush=True)
    pip = [str(BIN / "python"), "-m", "pip", "install", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "-c", str(LOCK), "-e", f"{ROOT}[{EXTRAS}]"], check=True)
    print("bootstrap.py: turning off Rerun's analytics (its user setting in ~/.config/rerun/)",
          flush=True)
    # With CI in its environment, Rerun's CLI neither shows its analytics banner nor queues a
    # report of this very command before writing the setting.
    subprocess.run([str(BIN / "rerun"), "analytics", "disable"], check=True,
                   stdout=subprocess.DEVNULL, env={**os.environ, "CI": "1"})
    STAMP.write_text(install_stamp())


CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_CHOICE = "VMWBC_CHROMIUM"
"""The environment variable that says whether to install Chromium: ``install`` or ``skip``."""
CHROMIUM_PACKAGE = ("Debian's chromium package system-wide, with apt-get (about 115 MB to "
                    "download, 360 MB on disk, plus the libraries it needs that are missing; "
                    "about a minute and a half)")
"""What installing it means (chromium 156 and chromium-common of Debian 12, as measured)."""


def chromium_refusal(environment: Mapping[str, str], interactive: bool,
                     ask: Callable[[str], str] = input) -> str | None:
    """Whether Chromium may be installed: ``None`` if so, else why not.

    Args:
        environment: where :data:`CHROMIUM_CHOICE` is read.
        interactive: whether someone at a terminal can be asked (when the variable is unset).
        ask: asks a question and returns the answer.
    """
    choice = environment.get(CHROMIUM_CHOICE, "")
    if choice == "install":
        return None
    if choice == "skip":
        return f"{CHROMIUM_CHOICE}=skip: Chromium is not installed"
    opt_in = f"{CHROMIUM_CHOICE}=install installs {CHROMIUM_PACKAGE}"
    if not interactive:
        return f"no terminal to ask whether to install Chromium; {opt_in}"
    try:
        answer = ask(f"bootstrap.py: the browser tests need Chromium. Install {CHROMIUM_PACKAGE}"
                     "? [y/N] ")
    except EOFError:
        answer = ""
    return None if answer.strip().lower() in ("y", "yes") else f"declined; {opt_in}"


def install_chromium(environment: Mapping[str, str] = os.environ,
                     interactive: bool | None = None) -> str | None:
    """Install Debian's chromium for the browser tests if it is missing, and allowed to
    (:func:`chromium_refusal`).

    Returns:
        ``None`` once ``/usr/bin/chromium`` is there, else why it is not.
    """
    if CHROMIUM.exists():
        return None
    apt = shutil.which("apt-get")
    if apt is None:
        return "no apt-get here: install Chromium as /usr/bin/chromium to run the browser tests"
    if os.geteuid() != 0:
        return "not root: `sudo apt-get install chromium` to run the browser tests"
    refusal = chromium_refusal(environment, sys.stdin.isatty() if interactive is None
                               else interactive)
    if refusal is not None:
        return refusal
    print(f"bootstrap.py: installing {CHROMIUM_PACKAGE}", flush=True)
    environment = {**environment, "DEBIAN_FRONTEND": "noninteractive"}
    for arguments in (["update", "-q"], ["install", "-y", "-q", "chromium"]):
        done = subprocess.run([apt, *arguments], env=environment, capture_output=True, text=True)
        if done.returncode != 0:
            last = (done.stderr.strip().splitlines() or ["no message"])[-1]
            return f"`apt-get {' '.join(arguments)}` failed: {last}"
    return None if CHROMIUM.exists() else f"apt-get installed chromium, but not as {CHROMIUM}"


def lock() -> None:
    """Resolve pyproject.toml's ranges afresh in a scratch environment, and pin the result.

    After it, `python3 bootstrap.py test` installs the new versions; re-record the notebooks'
    outputs with them (README, *Refreshing the lock*) and commit both together.
    """
    scratch = ROOT / ".venv-lock"
    venv.create(scratch, with_pip=True, clear=True)
    python = str(scratch / BIN.name / "python")
    subprocess.run([python, "-m", "pip", "install", "--disable-pip-version-check", "-q",
                    f"{ROOT}[{EXTRAS}]"], check=True)
    frozen = subprocess.run([python, "-m", "pip", "freeze", "--all", "--exclude", "pip",
                             "--exclude", "vmwbc"], check=True, capture_output=True, text=True)
    other = subprocess.run([python, "-c", OTHER_PYTHONS_PINS, str(ROOT / "pyproject.toml"),
                            ".".join(map(str, NEWEST_PYTHON))],
                           check=True, capture_output=True, text=True)
    LOCK.write_text("# Every package the README's commands install, at the version the stored\n"
                    "# notebook outputs were made with. Written by `python3 bootstrap.py lock`.\n"
                    + frozen.stdout + other.stdout)
    shutil.rmtree(scratch)


#: Run in the scratch environment of :func:`lock`: a pin for each requirement that this Python
#: leaves out by its marker but the newest admitted Python takes (pybullet-arm64 from 3.12 on),
#: at the version pip picks for that Python from wheels alone.
OTHER_PYTHONS_PINS = """
import os, subprocess, sys, tempfile, tomllib
from packaging.requirements import Requirement
project = tomllib.load(open(sys.argv[1], "rb"))["project"]
newest = {"python_version": sys.argv[2], "python_full_version": sys.argv[2] + ".0"}
for text in project["dependencies"]:
    wanted = Requirement(text)
    if wanted.marker is None or wanted.marker.evaluate() or not wanted.marker.evaluate(newest):
        continue
    with tempfile.TemporaryDirectory() as folder:
        subprocess.run([sys.executable, "-m", "pip", "download", "-q", "--no-deps",
                        "--only-binary=:all:", "--python-version", sys.argv[2], "-d", folder,
                        f"{wanted.name}{wanted.specifier}"], check=True)
        wheel = os.listdir(folder)[0]
    print(f"{wanted.name}=={wheel.split('-')[1]}")
"""


def main(argv: list[str]) -> int:
    """Set up, then run `vmwbc reproduce` or the test suite with the remaining arguments."""
    if not argv or argv[0] not in ("reproduce", "test", "lock"):
        print(__doc__, file=sys.stderr)
        return 2
    if argv[0] == "lock":
        lock()
        return 0
    if argv[0] == "test" and os.environ.get(CHROMIUM_CHOICE, "install") not in ("install", "skip"):
        print(f"bootstrap.py: {CHROMIUM_CHOICE}={os.environ[CHROMIUM_CHOICE]!r}, expected "
              "install or skip", file=sys.stderr)
        return 2
    set_up()
    environment = {**os.environ, "MPLBACKEND": "Agg"}
    if argv[0] == "reproduce":
        command = [str(BIN / "vmwbc"), *argv]
    else:
        unavailable = install_chromium()
        if unavailable is not None:
            print(f"bootstrap.py: the browser tests will be skipped: {unavailable}", flush=True)
            environment["VMWBC_BROWSER_UNAVAILABLE"] = unavailable
        command = [str(BIN / "python"), "-m", "pytest", *argv[1:]]
    return subprocess.run(command, cwd=ROOT, env=environment).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
