"""Set up vmwbc in a virtual environment inside the repo, then run its main job or its tests.

    python3 bootstrap.py reproduce [ARGS...]   # set up, then `vmwbc reproduce ARGS...`
    python3 bootstrap.py test [PYTEST ARGS...] # set up, then the whole test suite

Only Python ≥ 3.11 with pip is needed. The first call creates `.venv/` and installs the package
in editable mode with its dev extra; later calls reinstall only when `pyproject.toml` changed,
so they start at once.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
STAMP = VENV / ".vmwbc-installed"


def install_stamp() -> str:
    """What the installed environment depends on: the project file and this Python."""
    project = (ROOT / "pyproject.toml").read_bytes()
    return hashlib.sha256(project + sys.version.encode()).hexdigest()


def set_up() -> None:
    """Create `.venv/` and install vmwbc into it, unless that is already done."""
    if sys.version_info < (3, 11):  # noqa: UP036 (this file runs before any install)
        sys.exit(f"bootstrap.py: Python >= 3.11 is needed, this is {sys.version.split()[0]}")
    if not (BIN / "python").exists():
        print(f"bootstrap.py: creating the virtual environment {VENV}", flush=True)
        venv.create(VENV, with_pip=True)
    if STAMP.exists() and STAMP.read_text() == install_stamp():
        return
    print("bootstrap.py: installing vmwbc and its dependencies (about a minute)", flush=True)
    pip = [str(BIN / "python"), "-m", "pip", "install", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "-e", f"{ROOT}[dev]"], check=True)
    # Rerun's analytics would try the network, which these machines do not have.
    subprocess.run([str(BIN / "rerun"), "analytics", "disable"], check=True,
                   stdout=subprocess.DEVNULL)
    STAMP.write_text(install_stamp())


def main(argv: list[str]) -> int:
    """Set up, then run `vmwbc reproduce` or the test suite with the remaining arguments."""
    if not argv or argv[0] not in ("reproduce", "test"):
        print(__doc__, file=sys.stderr)
        return 2
    set_up()
    environment = {**os.environ, "MPLBACKEND": "Agg"}
    if argv[0] == "reproduce":
        command = [str(BIN / "vmwbc"), *argv]
    else:
        command = [str(BIN / "python"), "-m", "pytest", *argv[1:]]
    return subprocess.run(command, cwd=ROOT, env=environment).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
