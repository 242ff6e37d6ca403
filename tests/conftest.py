"""Settings and fixtures shared by the whole suite.

Property tests are reproducible: the ``reproducible`` profile, the default, derandomises
hypothesis (every run tries the same examples, so a test cannot pass on one run and fail on the
next) and keeps no example database. To search for new counterexamples while developing, run
with ``HYPOTHESIS_PROFILE=explore``; add what it finds to the test as an ``@example``.

A SIGTERM to pytest (a CI timeout) interrupts it as Ctrl-C does, so every fixture is torn down
and what the fixtures started is ended (``owned_processes.py``).

The package as a user installs it (:func:`installed`): a wheel built from this tree, in a venv
outside the clone. The venv is made in seconds: it holds only vmwbc's wheel, and reaches every
dependency in the locked environment that runs the tests (``.venv/``) through a ``.pth`` file, so
what it runs is the wheel's vmwbc with the locked versions of everything else.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import venv
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import settings
from owned_processes import interrupt_on_sigterm

import vmwbc  # first: it pins NumPy's and OpenBLAS's kernels (test_numerics.py)

settings.register_profile("reproducible", derandomize=True, database=None, print_blob=True)
settings.register_profile("explore", max_examples=1000)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "reproducible"))
interrupt_on_sigterm()

ROOT = Path(__file__).resolve().parents[1]
#: What the build reads: the project file, the package and the folders it ships.
BUILD_INPUTS = ("pyproject.toml", "README.md", "vmwbc", "data", "notebooks", "course/exercises",
                "course/solutions", "docs", "vmwbc_jupyter.py", "jupyter-config")


@dataclass(frozen=True)
class Installed:
    """A venv with vmwbc's wheel installed, and the course copied out of it."""

    work: Path
    venv: Path
    course: Path

    @property
    def python(self) -> Path:
        return self.venv / "bin" / "python"

    @property
    def vmwbc(self) -> Path:
        return self.venv / "bin" / "vmwbc"

    def site_packages(self) -> Path:
        return Path(sysconfig.get_path("purelib", vars={"base": str(self.venv)}))


def build_wheel(work: Path) -> Path:
    """vmwbc's wheel, built from a copy of its inputs (the build leaves ``build/`` there)."""
    source = work / "source"
    for name in BUILD_INPUTS:
        if (ROOT / name).is_dir():
            shutil.copytree(ROOT / name, source / name, ignore=shutil.ignore_patterns(
                "__pycache__", "results", ".ipynb_checkpoints"))
        else:
            source.mkdir(exist_ok=True)
            shutil.copy2(ROOT / name, source / name)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "-q", "-w", str(work / "dist"), str(source)], check=True,
                   stdout=subprocess.DEVNULL)
    return next((work / "dist").glob("vmwbc-*.whl"))


@pytest.fixture(scope="session")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Installed:
    """The wheel installed in a fresh venv outside the clone, and ``vmwbc course copy`` run."""
    work = tmp_path_factory.mktemp("installed")
    wheel = build_wheel(work)
    target = Installed(work, work / "venv", work / "course")
    venv.create(target.venv, with_pip=False)
    locked = sysconfig.get_path("purelib")
    (target.site_packages() / "locked_environment.pth").write_text(
        f"import site; site.addsitedir({locked!r})\n")
    subprocess.run([str(target.python), "-m", "pip", "install", "--no-deps", "--no-index", "-q",
                    "--disable-pip-version-check", str(wheel)], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run([str(target.vmwbc), "course", "copy", str(target.course)], cwd=work,
                   check=True, stdout=subprocess.DEVNULL)
    return target


@pytest.fixture(scope="module")
def start() -> tuple[vmwbc.Robot, object]:
    """``(robot, q0)``: the iCub and the configuration a run starts from (standing, in PyBullet)."""
    robot = vmwbc.load_robot()
    with vmwbc.World(robot) as world:
        q0, _ = world.state()
    return robot, q0


#: The test files that take longest, longest first: with ``--dist loadfile`` each file goes whole
#: to one worker, in this order, so that the long ones start at once on different cores and the
#: short ones fill in around them (the slowest tests: ``--durations=20``).
LONGEST_FIRST = ("test_course_copy.py", "test_browser.py", "test_reproduce.py", "test_docs.py",
                 "test_controller.py", "test_beyond_data.py")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Run the files of :data:`LONGEST_FIRST` first, in that order, the rest as collected."""
    def rank(item: pytest.Item) -> int:
        name = item.path.name
        return LONGEST_FIRST.index(name) if name in LONGEST_FIRST else len(LONGEST_FIRST)
    items.sort(key=rank)  # a stable sort: the order inside each file is kept
