"""The course as a teaching assistant hands it out: ``vmwbc course copy`` from the built wheel.

Every lesson and solution is executed there, once, from the installed package: nbval runs them
in the wheel's venv and checks their stored outputs against the fresh run (this replaces running
nbval over the clone's notebooks, so each notebook runs once per suite). The two lessons that end
on sliders are pre-executed as well with ``jupyter nbconvert --execute`` (nbclient) at its
default settings, Matplotlib's backend left to Jupyter.
"""

from __future__ import annotations

import os
import subprocess
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import nbformat
import pytest
from test_links import anchors, relative_links

from vmwbc.cli import main

ROOT = Path(__file__).resolve().parents[1]
SANITIZE = ROOT / "tests" / "nbval_sanitize.cfg"
#: Every notebook that must run as handed out, by its path in the copy.
EXECUTED = sorted([*(f"notebooks/{path.name}" for path in ROOT.glob("notebooks/[0-9]*.ipynb")),
                   *(f"course/solutions/{path.name}" for path in
                     ROOT.glob("course/solutions/*.ipynb"))])
#: The pages of docs/ that lessons and exercises link to, which the wheel carries with them.
LINKED_PAGES = ("docs/conventions.md", "docs/studies.md")
#: The lessons whose last cell shows ipywidgets sliders.
SLIDERS = ["notebooks/01_gaussian_process_variance.ipynb", "notebooks/02_variance_to_weights.ipynb"]
#: A limit for one lesson's pre-execution; each takes well under a minute on two cores.
PRE_EXECUTION_LIMIT = 900


def test_the_copy_holds_every_lesson_exercise_solution_and_linked_page(installed) -> None:
    copied = {str(path.relative_to(installed.course)) for path in installed.course.rglob("*")
              if path.is_file()}
    wanted = {*EXECUTED, *(f"course/exercises/{path.name}" for path in
                          ROOT.glob("course/exercises/*.ipynb")), *LINKED_PAGES}
    assert copied == wanted
    for name in EXECUTED:
        assert (installed.course / name).read_bytes() == (ROOT / name).read_bytes(), name


def test_every_relative_link_of_the_copy_resolves_in_the_copy(installed) -> None:
    """The links of tests/test_links.py, followed in the copied tree (no ``..`` out of it)."""
    checked = 0
    for notebook in sorted(installed.course.rglob("*.ipynb")):
        text = "\n".join(cell.source for cell in nbformat.read(notebook, as_version=4).cells
                         if cell.cell_type == "markdown")
        for link in relative_links(text):
            target, _, anchor = link.partition("#")
            path = (notebook.parent / target).resolve()
            assert path.is_relative_to(installed.course.resolve()) and path.exists(), (
                f"{notebook.name}: {link} leaves the copy or is not there")
            if anchor:
                assert anchor in anchors(path), f"{notebook.name}: {link}: no anchor {anchor!r}"
            checked += 1
    assert checked >= 20  # the lessons link to docs/conventions.md that often


@pytest.fixture(scope="module")
def nbval_run(installed) -> dict[str, object]:
    """nbval over the copied lessons and solutions, in the wheel's venv: failures by notebook."""
    report = installed.work / "nbval.xml"
    # Spread over the cores like the suite (a notebook per worker at a time): the longest file of
    # the suite would otherwise end alone on one core.
    subprocess.run([str(installed.python), "-m", "pytest", "-p", "no:cacheprovider", "-q",
                    "-n", "auto", "--dist", "loadfile", "--nbval", "--nbval-current-env",
                    "--nbval-sanitize-with", str(SANITIZE),
                    f"--junitxml={report}", "--rootdir", str(installed.course), *EXECUTED],
                   cwd=installed.course, env={**os.environ, "OMP_NUM_THREADS": "1"},
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    failures: dict[str, str] = {}
    ran: set[str] = set()
    for case in ElementTree.parse(report).iter("testcase"):
        name = case.get("classname", "")  # "notebooks.NN_name.ipynb" for notebooks/NN_name.ipynb
        ran.add(name)
        for problem in (*case.iter("failure"), *case.iter("error")):
            failures.setdefault(name, (problem.get("message") or "")[:2000])
    return {"ran": ran, **failures}


@pytest.mark.parametrize("name", EXECUTED)
def test_each_copied_notebook_runs_from_the_wheel_and_matches_its_stored_outputs(
        nbval_run, name: str) -> None:
    key = name.replace("/", ".")
    assert key in nbval_run["ran"], f"nbval did not run {name}"
    assert key not in nbval_run, f"{name}: {nbval_run[key]}"


@pytest.mark.parametrize("name", SLIDERS)
def test_nbconvert_pre_executes_the_slider_lessons_at_its_defaults(installed, name) -> None:
    environment = {key: value for key, value in os.environ.items() if key != "MPLBACKEND"}
    done = subprocess.run(
        [str(installed.python), "-m", "nbconvert", "--to", "notebook", "--execute",
         "--output-dir", str(installed.work / "pre-executed"), name],
        cwd=installed.course, env=environment, capture_output=True, text=True,
        timeout=PRE_EXECUTION_LIMIT)
    assert done.returncode == 0, done.stderr[-2000:]
    executed = nbformat.read(installed.work / "pre-executed" / Path(name).name, as_version=4)
    last = executed.cells[-1] if executed.cells[-1].cell_type == "code" else next(
        cell for cell in reversed(executed.cells) if cell.cell_type == "code")
    views = [output for output in last.outputs
             if "application/vnd.jupyter.widget-view+json" in output.get("data", {})]
    assert views, "the sliders' widget is not in the pre-executed notebook"


def test_course_copy_refuses_a_folder_that_is_not_empty(tmp_path, capsys) -> None:
    (tmp_path / "work.ipynb").write_text("a student's work")
    assert main(["course", "copy", str(tmp_path)]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "not empty" in error and str(tmp_path) in error
    assert [path.name for path in tmp_path.iterdir()] == ["work.ipynb"]
    assert main(["course", "copy", str(tmp_path / "work.ipynb")]) == 2
    assert "is a file" in capsys.readouterr().err


def test_course_copy_fills_an_empty_folder_and_can_leave_the_solutions_out(tmp_path) -> None:
    (tmp_path / "empty").mkdir()
    assert main(["course", "copy", str(tmp_path / "empty"), "--no-solutions"]) == 0
    assert not (tmp_path / "empty" / "course" / "solutions").exists()
    assert sorted(path.name for path in (tmp_path / "empty" / "course" / "exercises").iterdir()) \
        == sorted(path.name for path in ROOT.glob("course/exercises/*.ipynb"))
    assert [path.name for path in tmp_path.iterdir()] == ["empty"]  # no staging folder left
