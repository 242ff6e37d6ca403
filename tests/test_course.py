"""The course: every grader accepts the solution and never raises (tests/test_graders.py holds
the catalogue of wrong answers); the exercise notebooks run unsolved and say 'not solved'; the
notebooks are what course/make_notebooks.py writes from their sources."""

import copy
import importlib.util
import sys
from pathlib import Path

import cvxpy as cp
import jupytext
import nbformat
import numpy as np
import pytest
from nbclient import NotebookClient

from vmwbc.course import (
    Feedback,
    grade_cascade,
    grade_closed_loop,
    grade_friction_rows,
    grade_kernel,
    grade_scenario,
    grade_task_term,
    grade_trade_off,
    grade_variance,
    grade_weight_bounds,
    grade_weights,
)
from vmwbc.course.scenario_design import TEMPLATE

ROOT = Path(__file__).resolve().parent.parent
COURSE = ROOT / "course"


def _load_maker():
    spec = importlib.util.spec_from_file_location("make_notebooks", COURSE / "make_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["make_notebooks"] = module
    spec.loader.exec_module(module)
    return module


MAKE = _load_maker()
SOURCES = sorted(MAKE.SOURCES.glob("*.py"))


def _tagged(source, tag):
    return [cell for cell in jupytext.read(source).cells if tag in cell.metadata.get("tags", [])]


def _answers(source):
    """The solution's answer cells: those that set `answer` (a solution may also hold cells of
    its own, such as the reason an exercise asks the student to give)."""
    return [cell for cell in _tagged(source, "solution") if cell.cell_type == "code"
            and any(line.startswith("answer = ") for line in cell.source.splitlines())]


def _solutions():
    """The solution functions and answers, executed from the notebooks' sources."""
    namespace = {"np": np, "cp": cp}
    for source in SOURCES:
        for cell in _answers(source):
            exec(cell.source, namespace)
        namespace[source.stem] = namespace.pop("answer")
    return namespace


SOLUTION = _solutions()
kernel, variance, weights = SOLUTION["kernel"], SOLUTION["variance"], SOLUTION["weights"]
term, friction_rows = SOLUTION["term"], SOLUTION["friction_rows"]
weight_bounds, trade_off = SOLUTION["weight_bounds"], SOLUTION["trade_off"]
cascade = SOLUTION["cascade"]


def rejects(feedback, *fragments):
    assert isinstance(feedback, Feedback)
    assert not feedback.passed, feedback
    assert feedback.message.startswith("not yet: "), feedback
    for fragment in fragments:
        assert fragment in feedback.message, feedback


FUNCTION_GRADERS = {
    grade_kernel: kernel, grade_variance: variance, grade_weights: weights,
    grade_task_term: term, grade_friction_rows: friction_rows,
    grade_weight_bounds: weight_bounds, grade_trade_off: trade_off, grade_cascade: cascade,
}


@pytest.mark.parametrize("grader", list(FUNCTION_GRADERS), ids=lambda g: g.__name__)
def test_a_grader_accepts_the_solution(grader):
    feedback = grader(FUNCTION_GRADERS[grader])
    assert feedback.passed and feedback.message.startswith("correct: "), feedback
    assert "✔" in repr(feedback) and "✔" in feedback._repr_markdown_()


GARBAGE = ("hello", 3.0, [1, 2, 3], np.zeros((2, 2)),
           lambda *args: "a string", lambda *args: np.zeros((2, 7)),
           lambda *args: np.full((7, 4), np.nan), lambda *args: None,
           lambda *args: 1 / 0, lambda: 0, lambda *args: (np.zeros(3),) * 5)


@pytest.mark.parametrize("grader", [*FUNCTION_GRADERS, grade_scenario, grade_closed_loop],
                         ids=lambda g: g.__name__)
def test_a_grader_says_not_solved_on_none_and_never_raises_on_garbage(grader):
    unsolved = grader(None)
    assert not unsolved.passed and not unsolved.solved
    assert unsolved.message == "not solved: replace `answer = None` with your code"
    assert "not solved" in repr(unsolved) and "✘" in unsolved._repr_markdown_()
    for value in GARBAGE:
        feedback = grader(value)
        assert isinstance(feedback, Feedback) and not feedback.passed, (value, feedback)
        assert feedback.message.startswith("not yet: ") and len(feedback.message) > 20


# --- Exercise 3: the task term ---------------------------------------------------------------

def test_the_task_term_grader_takes_a_task_term_too():
    from vmwbc.wbc.tasks import TaskTerm
    assert grade_task_term(lambda task, state, t: TaskTerm("qdd", *term(task, state, t))).passed


# --- Exercise 5: the scenario ----------------------------------------------------------------
# (the verdicts on made-up runs are in tests/test_graders.py; here the reading, and real runs)

def never(scenario, weights):
    raise RuntimeError("no run expected")


def test_the_scenario_grader_reads_and_limits_before_it_runs():
    rejects(grade_scenario("name = 'x'\ntitle = ", run=never), "cannot be read",
            "not valid TOML")
    rejects(grade_scenario(TEMPLATE.replace("posture_kp = 10.0\n", ""), run=never),
            "cannot be read", "balance.posture_kp: missing")
    rejects(grade_scenario(TEMPLATE.replace("beta = 10.0", "beta = -1.0"), run=never),
            "tasks.right_hand.beta: got -1.0")
    assert "/tmp" not in grade_scenario("x = [", run=never).message
    rejects(grade_scenario(TEMPLATE.replace("[0.0, 2.0]", "[0.0, 9.0]"), run=never),
            "lasts 9.5 s", "keep it ≤ 8 s")
    rejects(grade_scenario(b"name = 'x'", run=never), "expected the text of a scenario file")


def test_the_template_is_rejected_on_a_real_run():
    rejects(grade_scenario(TEMPLATE), "static weights already succeed",
            "right hand reached its goal")


def test_the_solution_scenario_passes_on_real_runs():
    feedback = grade_scenario(SOLUTION["05_design_a_scenario"])
    assert feedback.passed, feedback
    assert "static weights fail" in feedback.message and "variable weights succeed" in (
        feedback.message)
    for weights, run in feedback.runs.items():  # the peak error is read off the run's samples
        error = run.series.task_error["right_hand"]
        assert len(error) == round(run.metrics["sim_time_s"] * 200)
        assert (f"- {weights} weights: " in feedback.message
                and f"peak task error {100 * error.max():.1f} cm" in feedback.message), feedback


# --- The notebooks ---------------------------------------------------------------------------

EXERCISES = sorted((COURSE / "exercises").glob("*.ipynb"))


def test_the_notebooks_are_what_their_sources_make():
    assert [path.stem for path in EXERCISES] == [source.stem for source in SOURCES]
    assert len(EXERCISES) >= 7
    for source in SOURCES:
        for folder, solution in (("exercises", False), ("solutions", True)):
            stored = nbformat.read(COURSE / folder / f"{source.stem}.ipynb", as_version=4)
            made = MAKE.notebook(source, solution=solution)
            assert [(c.cell_type, c.source) for c in stored.cells] == [
                (c.cell_type, c.source) for c in made.cells], (
                f"{folder}/{source.stem}.ipynb is stale: run "
                f".venv/bin/python course/make_notebooks.py {source.stem[:2]}")
        stubs = [cell for cell in _tagged(source, "exercise") if cell.cell_type == "code"]
        answer_stubs = [cell for cell in stubs
                        if cell.source.splitlines()[-1].startswith("answer = None")]
        assert stubs and len(answer_stubs) == len(_answers(source))
        assert all(cell.source.splitlines()[-1].startswith(("answer = None", "prediction = None"))
                   for cell in stubs)


def _text(output):
    if output.get("output_type") == "stream":
        return output["text"]
    return output.get("data", {}).get("text/plain", "")


@pytest.mark.parametrize("path", EXERCISES, ids=lambda p: p.stem)
def test_an_exercise_notebook_runs_unsolved_and_says_not_solved(path, tmp_path):
    nb = nbformat.read(path, as_version=4)
    NotebookClient(copy.deepcopy(nb), timeout=300, kernel_name="python3")  # a valid notebook
    client = NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}})
    client.execute()  # raises on any error in any cell
    graded = [cell for cell in nb.cells if cell.cell_type == "code" and "grade_" in cell.source
              and "import" not in cell.source]
    assert graded
    for cell in graded:
        texts = [_text(output) for output in cell.outputs]
        assert any("not solved: replace `answer = None`" in text for text in texts), (
            cell.source, texts)
        assert not any("correct:" in text or "not yet:" in text for text in texts)


@pytest.mark.parametrize("shape", [(), (1,), (1, 1)])
def test_the_beta_analysis_takes_every_answer_its_grader_accepts(shape):
    """6c draws the share from the student's trade_off: a 1-element array, which 6b accepts (the
    natural result of the handout's np.linalg.lstsq), must not break it."""
    cells = [cell.source for cell in jupytext.read(MAKE.SOURCES / "06_effect_of_beta.py").cells
             if cell.cell_type == "code" and not {"solution", "exercise"} & set(
                 cell.metadata.get("tags", []))]
    namespace = {}
    exec("\n".join(line for line in cells[0].splitlines() if not line.startswith("%")), namespace)
    solution = _solutions()["06_effect_of_beta"]
    namespace["answer"] = lambda *args: np.reshape(solution(*args), shape)
    out = []
    namespace["print"] = out.append
    for source in cells[2:]:
        exec(source, namespace)
    namespace["plt"].close("all")
    assert namespace["trade_off_feedback"].passed
    # β, then the hand's weight and share at a waypoint, then at the variance's peak
    assert ["10.0", "0.100", "0.091", "0.00100", "0.0010"] in [line.split() for line in out], out


@pytest.mark.parametrize(("prediction", "passed"), [("same", True), (" Same ", True),
                                                    ("closer", False), ("farther", False)])
def test_the_cascade_prediction_is_what_the_solved_toy_does(prediction, passed):
    """8c grades the prediction against the solved toy: the hand ends where it was, the arm at
    its limit both times, the numbers in the explanation read off the student's cascade."""
    made = MAKE.notebook(MAKE.SOURCES / "08_strict_priorities.py", solution=True)
    cells = [cell.source for cell in made.cells if cell.cell_type == "code"]
    grader = next(k for k, source in enumerate(cells) if "grade_posture_prediction(" in source
                  and "import" not in source)
    namespace = {}
    for source in cells[:grader]:
        exec("\n".join(line for line in source.splitlines() if not line.startswith("%")),
             namespace)
    namespace["plt"].close("all")
    namespace["prediction"] = prediction
    feedback = eval(cells[grader], namespace)
    assert feedback.passed == passed, feedback
    assert "the hand ends at 0.2800 m with the posture's weight 0.01 and at 0.2800 m with 0.1" in (
        feedback.message), feedback


def test_the_cascade_solution_stores_8c_graded_and_answers_what_to_think_about():
    """The teacher's copy of exercise 8 sets a prediction and stores its grading, and answers
    the questions to think about from a run; the exercise keeps prediction = None."""
    stored = nbformat.read(COURSE / "solutions" / "08_strict_priorities.ipynb", as_version=4)
    text = "\n".join(str(output.get("text", "")) + str(output.get("data", {}).get(
        "text/markdown", "")) for cell in stored.cells if cell.cell_type == "code"
        for output in cell.outputs)
    assert "**Prediction** ✔ correct: you predicted it" in text, text
    assert "the hand ends farther from its goal" in text and "the third level changes nothing" in (
        text), text
    exercise = MAKE.notebook(MAKE.SOURCES / "08_strict_priorities.py", solution=False)
    assert any(cell.source.startswith("prediction = None") for cell in exercise.cells)
    assert not any("prediction = \"" in cell.source for cell in exercise.cells)
