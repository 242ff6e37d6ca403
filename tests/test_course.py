"""The course: every grader accepts the solution, rejects typical wrong answers in plain words,
never raises; the exercise notebooks run unsolved and say 'not solved'; the notebooks are what
course/build_notebooks.py writes."""

import copy
import importlib.util
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest
from nbclient import NotebookClient

from vmwbc.course import (
    Feedback,
    grade_friction_rows,
    grade_kernel,
    grade_scenario,
    grade_task_term,
    grade_trade_off,
    grade_variance,
    grade_weight_bounds,
    grade_weights,
)

ROOT = Path(__file__).resolve().parent.parent
COURSE = ROOT / "course"


def _load_builder():
    spec = importlib.util.spec_from_file_location("build_notebooks", COURSE / "build_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["build_notebooks"] = module
    spec.loader.exec_module(module)
    return module


BUILD = _load_builder()


def _solutions():
    """The solution functions, executed from the notebooks' single source."""
    namespace = {"np": np}
    for cells in BUILD.NOTEBOOKS.values():
        for cell in cells:
            if cell.stub is not None and "def " in cell.source:
                exec(cell.source, namespace)
    return namespace


SOLUTION = _solutions()
kernel, variance, weights = SOLUTION["kernel"], SOLUTION["variance"], SOLUTION["weights"]
term, friction_rows = SOLUTION["term"], SOLUTION["friction_rows"]
weight_bounds, trade_off = SOLUTION["weight_bounds"], SOLUTION["trade_off"]


def rejects(feedback, *fragments):
    assert isinstance(feedback, Feedback)
    assert not feedback.passed, feedback
    assert feedback.message.startswith("not yet: "), feedback
    for fragment in fragments:
        assert fragment in feedback.message, feedback


FUNCTION_GRADERS = {
    grade_kernel: kernel, grade_variance: variance, grade_weights: weights,
    grade_task_term: term, grade_friction_rows: friction_rows,
    grade_weight_bounds: weight_bounds, grade_trade_off: trade_off,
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


@pytest.mark.parametrize("grader", [*FUNCTION_GRADERS, grade_scenario],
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


# --- Exercise 1a: the kernel -----------------------------------------------------------------

def test_the_kernel_grader_names_the_usual_slips():
    rejects(grade_kernel(lambda m, c, s2, ell: s2 * np.exp(-(m[:, None] - c) ** 2 / ell**2)),
            "2 l_k², not l_k²")
    rejects(grade_kernel(lambda m, c, s2, ell: np.exp(-(m[:, None] - c) ** 2 / (2 * ell**2))),
            "multiplied by σ_k²")
    rejects(grade_kernel(lambda m, c, s2, ell: kernel(m, c, s2, ell).T), "looks transposed")
    rejects(grade_kernel(lambda m, c, s2, ell: s2 * np.exp(-(m[:, None] - c) ** 2 / (2 * ell))),
            "(l_k squared)")
    rejects(grade_kernel(lambda m, c, s2, ell: kernel(m, c, s2, ell)[:, :2]), "wrong shape")
    rejects(grade_kernel(lambda m, c, s2, ell: kernel(m, c, s2, ell) * np.nan), "NaN")


# --- Exercise 1b: the variance ---------------------------------------------------------------

def _variance_with(m_of, scale="sigma2", ddof=1, length_of=lambda n: n / 10.0):
    def wrong(path, samples, alpha_l=10.0):
        n = len(samples)
        centers = np.arange(1.0, n + 1.0)
        m = m_of(path.shape[0], samples, centers)
        gram, k_star = kernel(centers, centers, 1.0, length_of(n)), kernel(m, centers, 1.0,
                                                                         length_of(n))
        unit = np.maximum(1.0 - np.sum(k_star * np.linalg.solve(gram, k_star.T).T, axis=1), 0.0)
        sigma2 = np.var(path, axis=0, ddof=ddof) if scale == "sigma2" else np.ones(path.shape[1])
        return unit[:, None] * sigma2[None, :]
    return wrong


def piecewise(n_r, samples, centers):
    return np.interp(np.arange(n_r), samples, centers)


def test_the_variance_grader_names_the_usual_slips():
    rejects(grade_variance(_variance_with(piecewise, ddof=0)), "N_r − 1 denominator")
    rejects(grade_variance(_variance_with(piecewise, scale="unit")), "multiply the unit-kernel")
    rejects(grade_variance(_variance_with(lambda n_r, s, c: np.linspace(1, c[-1], n_r))),
            "on a 2-D trajectory with uneven segments, at waypoint 2", "expected 0",
            "must vanish where the trajectory is certain")
    rejects(grade_variance(_variance_with(piecewise, length_of=lambda n: 10.0 / n)),
            "l_k = N_λ / α_l")
    rejects(grade_variance(lambda path, s: np.tile(np.var(path, axis=0, ddof=1), (len(path), 1))),
            "at waypoint 1", "expected 0")
    rejects(grade_variance(lambda path, s: -variance(path, s) - 1.0), "never negative")


# --- Exercise 2: the weights -----------------------------------------------------------------

def test_the_weights_grader_names_the_usual_slips():
    def scaled(v):
        v = np.asarray(v, dtype=float)
        return np.minimum(v / v.max(), 0.99) if v.max() > 0 else v

    rejects(grade_weights(lambda v, b: (1.0 - scaled(v)) * b), "β must divide")
    rejects(grade_weights(lambda v, b: (1.0 - np.minimum(v / v.max(axis=0), 0.99)) / b),
            "each DoF seems normalised by its own maximum", "one scalar")
    rejects(grade_weights(lambda v, b: (1.0 - v / v.max()) / b), "clamp the scaled variance")
    rejects(grade_weights(lambda v, b: (1.0 + scaled(v)) / b),
            "not decreasing with variance")
    with np.errstate(invalid="ignore"):
        rejects(grade_weights(lambda v, b: (1.0 - np.minimum(v / v.max(), 0.99)) / b),
                "never varies")
    rejects(grade_weights(lambda v, b: ((1.0 - scaled(v)) / b).ravel()), "wrong shape")


# --- Exercise 3: the task term ---------------------------------------------------------------

def _term_with(change):
    def wrong(task, state, t):
        frame = state.frames[task.frame]
        desired = task.reference(t)
        parts = {"ff": desired.acceleration, "e": desired.position - frame.placement.translation,
                 "de": desired.velocity - frame.velocity_world[:3],
                 "drift": frame.drift_world[:3], "J": frame.jacobian_world[:3],
                 "w": task.weights(t)}
        change(parts)
        xi = parts["ff"] + task.kp * parts["e"] + task.kd * parts["de"]
        return parts["J"], xi - parts["drift"], parts["w"]
    return wrong


def test_the_task_term_grader_names_the_usual_slips():
    def no_drift(p):
        p["drift"] = 0.0 * p["drift"]

    def flipped(p):
        p["e"], p["de"], p["drift"] = -p["e"], -p["de"], p["drift"]

    def squared(p):
        p["w"] = p["w"] ** 2

    def no_feedforward(p):
        p["ff"] = 0.0 * p["ff"]

    def static(p):
        p["w"] = np.ones(3)

    rejects(grade_task_term(_term_with(no_drift)), "subtract the drift")
    rejects(grade_task_term(_term_with(flipped)), "ε = r_des − p")
    rejects(grade_task_term(_term_with(squared)), "enter once")
    rejects(grade_task_term(_term_with(no_feedforward)), "feedforward")
    rejects(grade_task_term(_term_with(static)), "static weights")
    rejects(grade_task_term(lambda task, state, t: (state.frames[task.frame].jacobian_world,
                                                    *term(task, state, t)[1:])),
            "A at t = 0.6 s has the wrong shape: (6, 9), expected (3, 9)")
    rejects(grade_task_term(lambda task, state, t: (state.frames[task.frame].jacobian_world[3:],
                                                    *term(task, state, t)[1:])), "linear rows")
    rejects(grade_task_term(lambda task, state, t: term(task, state, t)[:2]), "expected three")


def test_the_task_term_grader_takes_a_task_term_too():
    from vmwbc.wbc.tasks import TaskTerm
    assert grade_task_term(lambda task, state, t: TaskTerm("qdd", *term(task, state, t))).passed


# --- Exercise 4: the friction rows -----------------------------------------------------------

def test_the_friction_grader_judges_rows_by_behaviour():
    def rows(mu, f_min):
        return friction_rows(mu, f_min)

    # another order, another scale, an inscribed pyramid: all right
    assert grade_friction_rows(lambda mu, f: (3.0 * rows(mu, f)[0][::-1],
                                              3.0 * rows(mu, f)[1][::-1])).passed
    assert grade_friction_rows(lambda mu, f: rows(mu / np.sqrt(2.0), f)).passed
    assert grade_friction_rows(lambda mu, f: tuple(np.asarray(x).tolist() for x in rows(mu, f)))

    rejects(grade_friction_rows(lambda mu, f: (-rows(mu, f)[0], -rows(mu, f)[1])),
            "reject a wrench inside the cone", "check the signs")
    rejects(grade_friction_rows(lambda mu, f: (rows(mu, f)[0][:3], rows(mu, f)[1][:3])),
            "slides along +y")
    rejects(grade_friction_rows(lambda mu, f: rows(mu, 0.0)), "below f_min")
    rejects(grade_friction_rows(lambda mu, f: (rows(mu, f)[0] + [0, 0, 0, 0.1, 0, 0],
                                               rows(mu, f)[1])), "because of its moment")
    rejects(grade_friction_rows(lambda mu, f: rows(0.5, f)), "μ = 1, f_min = 5",
            "reject a wrench inside the cone")
    rejects(grade_friction_rows(lambda mu, f: (rows(mu, f)[0][:, :3], rows(mu, f)[1])),
            "expected (k, 6)")
    mu_swapped = lambda mu, f: (np.array([[0, 0, -1.0, 0, 0, 0], [mu, 0, -1, 0, 0, 0],  # noqa: E731
                                          [-mu, 0, -1, 0, 0, 0], [0, mu, -1, 0, 0, 0],
                                          [0, -mu, -1, 0, 0, 0]]), np.array([-f, 0, 0, 0, 0]))
    rejects(grade_friction_rows(mu_swapped), "slides along +x")
    rejects(grade_friction_rows(lambda mu, f: rows(mu, f)[0]), "expected two values")


# --- Exercise 5: the scenario ----------------------------------------------------------------

def _metrics(reached, lost=False, outside=False):
    return {"sim_time_s": 2.0,
            "tasks": {"right_hand": {"goal_reached": reached, "reached_at_s": 1.5 if reached
                                     else None, "min_goal_distance_m": 0.01 if reached else 0.2}},
            "balance": {"lost": lost, "cop_outside_support": outside}}


def _runner(static, variable):
    calls = []

    def run(scenario, weights):
        calls.append(weights)
        outcome = {"static": static, "variable": variable}[weights]
        if isinstance(outcome, Exception):
            raise outcome
        return outcome
    return run, calls


def test_the_scenario_grader_reads_and_limits_before_it_runs():
    never, _ = _runner(RuntimeError("no run expected"), RuntimeError("no run expected"))
    rejects(grade_scenario("name = 'x'\ntitle = ", run=never), "cannot be read",
            "not valid TOML")
    rejects(grade_scenario(BUILD.TEMPLATE.replace("posture_kp = 10.0\n", ""), run=never),
            "cannot be read", "balance.posture_kp: missing")
    rejects(grade_scenario(BUILD.TEMPLATE.replace("beta = 10.0", "beta = -1.0"), run=never),
            "tasks.right_hand.beta: got -1.0")
    assert "/tmp" not in grade_scenario("x = [", run=never).message
    rejects(grade_scenario(BUILD.TEMPLATE.replace("[0.0, 2.0]", "[0.0, 9.0]"), run=never),
            "lasts 9.5 s", "keep it ≤ 8 s")
    rejects(grade_scenario(b"name = 'x'", run=never), "expected the text of a scenario file")


def test_the_scenario_grader_judges_the_two_runs():
    run, calls = _runner(_metrics(True), _metrics(True))
    rejects(grade_scenario(BUILD.TEMPLATE, run=run), "static weights already succeed")
    assert calls == ["static"]          # no second run when the first already says no
    run, _ = _runner(_metrics(False, lost=True), _metrics(False))
    rejects(grade_scenario(BUILD.TEMPLATE, run=run), "variable weights fail too",
            "robot fell at 2.0 s", "missed its goal (closest 20 cm)")
    run, _ = _runner(_metrics(False), _metrics(True, outside=True))
    rejects(grade_scenario(BUILD.TEMPLATE, run=run), "variable weights fail too",
            "the CoP left the polygon of support")
    run, _ = _runner(_metrics(False), RuntimeError("QP exploded"))
    rejects(grade_scenario(BUILD.TEMPLATE, run=run), "the run failed", "QP exploded")
    run, _ = _runner(_metrics(True, lost=True), _metrics(True))
    feedback = grade_scenario(BUILD.TEMPLATE, run=run)
    assert feedback.passed and "balance lost" in feedback.message


def test_the_template_is_rejected_on_a_real_run():
    rejects(grade_scenario(BUILD.TEMPLATE), "static weights already succeed",
            "right hand reached its goal")


def test_the_solution_scenario_passes_on_real_runs():
    feedback = grade_scenario(BUILD.SOLUTION_SCENARIO)
    assert feedback.passed, feedback
    assert "static weights fail" in feedback.message and "variable weights succeed" in (
        feedback.message)


# --- Exercise 6: β ---------------------------------------------------------------------------

def test_the_weight_bounds_grader_names_the_usual_slips():
    rejects(grade_weight_bounds(lambda b, c=0.99: ((1 - c) * b, b)), "β divides")
    rejects(grade_weight_bounds(lambda b, c=0.99: (1 / b, (1 - c) / b)), "comes first")
    rejects(grade_weight_bounds(lambda b, c=0.99: (0.0, 1 / b)), "never reaches 0")
    rejects(grade_weight_bounds(lambda b, c=0.99: (0.01 / b, 1 / b)), "the clamp 0.8")
    rejects(grade_weight_bounds(lambda b, c=0.99: 1 / b), "expected two numbers")


def test_the_trade_off_grader_names_the_usual_slips():
    def weighted(w_hand, w_balance, a, b):
        return (w_hand * a + w_balance * b) / (w_hand + w_balance)

    rejects(grade_trade_off(lambda beta, a, b, w=1.0: weighted(beta, w, a, b)),
            "β must divide")
    rejects(grade_trade_off(lambda beta, a, b, w=1.0: weighted(1 / beta**2, w**2, a, b)),
            "enter once")
    rejects(grade_trade_off(lambda beta, a, b, w=1.0: (a + b) / 2), "plain mean")
    rejects(grade_trade_off(lambda beta, a, b, w=1.0: 1 / (1 + beta * w)),
            "not the hand's share")
    rejects(grade_trade_off(lambda beta, a, b, w=1.0: np.array([1.0, 2.0])),
            "expected one number")


# --- The notebooks ---------------------------------------------------------------------------

EXERCISES = sorted((COURSE / "exercises").glob("*.ipynb"))


def test_the_notebooks_are_what_the_builder_writes():
    assert [path.stem for path in EXERCISES] == list(BUILD.NOTEBOOKS)
    assert len(EXERCISES) >= 6
    for name, cells in BUILD.NOTEBOOKS.items():
        for folder, solution in (("exercises", False), ("solutions", True)):
            stored = nbformat.read(COURSE / folder / f"{name}.ipynb", as_version=4)
            built = BUILD.notebook(cells, solution=solution)
            assert [c.source for c in stored.cells] == [c.source for c in built.cells], (
                f"{folder}/{name}.ipynb is stale: run .venv/bin/python course/build_notebooks.py")
        assert sum(c.stub is not None for c in cells) >= 1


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
