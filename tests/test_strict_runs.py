"""Strict runs: ``weights="strict"`` on the scenarios of ``vmwbc reproduce`` (every level
measured, the dynamics held, the first level no worse than under eq. 4's weights), from the
library and the command line; a scenario's own ``[[hierarchy]]`` and its one-line errors."""

import json
from pathlib import Path

import numpy as np
import pytest
from qp_checks import assert_satisfies_the_constraints

from vmwbc.cli import EXIT_BAD_INPUT, main
from vmwbc.runs.level_errors import weighted_residual
from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import ScenarioError, known_scenarios, load_scenario, scenario_path
from vmwbc.runs.stack import task_names
from vmwbc.studies.reproduce import REPRODUCED
from vmwbc.wbc.controller import WholeBodyQP
from vmwbc.wbc.hierarchy import level_error

#: How far a strict solution may cross an inequality row (friction, torque limits), N or N·m.
#: Each level is a DAQP solve that keeps the levels above as equality rows, and DAQP meets its
#: rows to its primal tolerance, 1e-6: the worst crossing measured on these runs is 1.5e-6 N (a
#: friction row, workspace violation), about that tolerance, where eq. 4's single solve meets
#: them to machine precision. Ten times DAQP's tolerance.
STRICT_TOLERANCE = 1e-5
#: How far the strict first level's error may exceed the soft solution's (the test says why).
LEXICOGRAPHIC_TOLERANCE = 1e-6
#: Every this many control steps (10 Hz at 200 Hz) a state is checked: the soft QP solved beside.
EVERY = 20


class CheckStates:
    """A run observer: at every ``EVERY``-th step, the strict solution's constraints, and the
    soft (eq. 4, the same static weights) solution at the same state."""

    def __init__(self):
        self.n, self.checked = 0, []

    def start(self, setup):
        self.robot, self.strict = setup.robot, setup.controller
        self.soft = WholeBodyQP(setup.robot, self.strict.tasks, self.strict.settings)

    def step(self, sample, step):
        self.n += 1
        if self.n % EVERY or not step.solution.success:
            return
        assert_satisfies_the_constraints(self.strict, self.robot, step, STRICT_TOLERANCE)
        soft = self.soft.solve(step.state, step.t)
        costs, _ = self.soft.terms(step.state, step.t)
        first = self.strict.plan.levels[0]
        self.checked.append({
            "strict": step.solution.levels[0].error,
            "soft": level_error([weighted_residual(costs[k], soft) for k in first.costs]),
            "soft_success": soft.success})

    def event(self, event):
        pass

    def finish(self, metrics):
        pass


@pytest.fixture(scope="module", params=REPRODUCED)
def strict_run(request):
    check = CheckStates()
    run = run_scenario(load_scenario(request.param), "strict", observers=[check])
    return run, check.checked


def test_a_strict_run_measures_every_level(strict_run):
    run, _ = strict_run
    metrics = run.metrics
    assert metrics["weights"] == "strict" and metrics["status"] in ("completed", "fell")
    levels = metrics["hierarchy"]["levels"]
    hands = [hand for hand in ("left_hand", "right_hand") if hand in metrics["tasks"]]
    assert levels["hands and posture"]["tasks"] == [*hands, "posture"]
    assert list(levels) == ["balance", "hands and posture"]
    infeasible = sum(not sample.feasible for sample in run.samples)
    assert metrics["hierarchy"]["infeasible_steps"] == infeasible <= metrics["qp"]["failures"]
    first = [event.text for event in run.events if "level 0" in event.text]
    assert len(first) == (infeasible > 0)  # one event, at the first infeasible step
    for name, level in levels.items():
        errors = np.array([next(lv.error for lv in sample.levels if lv.name == name)
                           for sample in run.samples])
        reached = errors[np.isfinite(errors)]  # NaN: a step whose QP failed above the level
        assert len(reached) >= len(errors) - metrics["qp"]["failures"]
        assert level["mean_error"] == pytest.approx(reached.mean(), rel=1e-12)
        assert level["max_error"] == reached.max() >= level["mean_error"] >= 0.0
        assert level["unsolved_steps"] == sum(
            not lv.solved for sample in run.samples for lv in sample.levels if lv.name == name)


def test_the_first_level_is_no_worse_than_under_the_weights(strict_run):
    """At states of the run, the strict balance error is ≤ the soft (eq. 4) solution's.

    The soft optimum meets every hard constraint, so it is a feasible point of the strict first
    level, whose exact optimum can only be lower or equal. The cascade's is not exact by two
    small amounts: T₀ in the level's cost moves its optimum by about w₀/wᵢ ≈ 1e-7 of the tasks'
    scale (docs/conventions.md: strict priorities), and DAQP meets its rows to its primal
    tolerance, 1e-6. Hence 1e-6 (the errors are 1e-5 to 1e-2 here; the strict one was below the
    soft one by at least 7e-5 at every state checked).
    """
    _, checked = strict_run
    assert len(checked) >= 10
    for state in checked:
        assert state["soft_success"]
        assert state["strict"] <= state["soft"] + LEXICOGRAPHIC_TOLERANCE


#: The posture in a level of its own below the hand: the default levels before they held the
#: posture with the hands (docs/conventions.md: strict priorities).
POSTURE_LAST = '''
[[hierarchy]]
name = "balance"
tasks = ["cop", "waist_height"]

[[hierarchy]]
name = "hands"
tasks = ["right_hand"]

[[hierarchy]]
name = "posture"
tasks = ["posture"]
'''
#: The largest joint acceleration a standing strict run may ask, rad/s². Over the first 2.6 s of
#: the balance perturbation, eq. 4 (static weights) peaks at 14 rad/s² and the default levels at
#: 16; with the posture below the hand, the hand's level asks up to 1251 (the wrists, the neck,
#: the torso). 100 is ~6× above the one and ~12× below the other.
MAX_JOINT_ACCELERATION = 100.0


class PeakAcceleration:
    """A run observer: the largest joint acceleration the controller asked, rad/s²."""

    peak = 0.0

    def start(self, setup):
        self.na = setup.robot.na

    def step(self, sample, step):
        if step.solution.success:
            self.peak = max(self.peak, float(np.max(np.abs(step.solution.qdd[-self.na:]))))

    def event(self, event):
        pass

    def finish(self, metrics):
        pass


@pytest.mark.parametrize("plan, stands", [("", True), (POSTURE_LAST, False)],
                         ids=["default levels", "posture last"])
def test_the_posture_must_share_the_hands_level(tmp_path, plan, stands):
    """The balance perturbation's sweep, strictly: with the posture below the hand (the old
    default), the hand's level has only T₀ (1e-7 on q̈) to bound its least-squares optimum as
    the arm stretches out, asks joint accelerations of ~1000 rad/s², and the robot falls at
    2.48 s; with the posture in the hand's level it stands, its accelerations those of eq. 4."""
    peak = PeakAcceleration()
    run = run_scenario(load_scenario(str(scenario_file(tmp_path, plan))), "strict",
                       observers=[peak], duration=2.6)
    assert (run.metrics["status"] == "completed") == stands
    assert (peak.peak <= MAX_JOINT_ACCELERATION) == stands, peak.peak


#: A hierarchy that puts the hand above balance: the reverse of the default's first two levels.
HANDS_FIRST = '''
[[hierarchy]]
name = "reach"
tasks = ["right_hand"]

[[hierarchy]]
name = "stand"
tasks = ["cop", "waist_height", "posture"]
'''


def scenario_file(tmp_path: Path, extra: str, name: str = "balance_perturbation") -> Path:
    """A copy of a shipped scenario's file with ``extra`` TOML: appended, or, a top-level key
    (no table), put first."""
    path = tmp_path / f"{name}_custom.toml"
    text = Path(str(scenario_path(name))).read_text()
    path.write_text(text + extra if extra.lstrip().startswith("[") else extra + text)
    return path


def fails_with_one_line(argv, capsys, *expected):
    assert main(argv) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("vmwbc: error: ")
    for text in expected:
        assert text in err
    return err


def test_strict_weights_on_the_command_line(capsys, tmp_path):
    target = tmp_path / "run.json"
    assert main(["run", "balance_perturbation", "--weights", "strict", "--duration", "0.2",
                 "--json", str(target)]) == 0
    metrics = json.loads(target.read_text())
    assert metrics["weights"] == "strict" and metrics["status"] == "completed"
    assert list(metrics["hierarchy"]["levels"]) == ["balance", "hands and posture"]
    assert metrics["hierarchy"]["levels"]["hands and posture"]["tasks"] == ["right_hand",
                                                                           "posture"]


def test_a_misspelt_weighting_is_one_line_and_exit_2(capsys):
    fails_with_one_line(["run", "balance_perturbation", "--weights", "strct"], capsys,
                        "--weights: got 'strct'", "static, variable, strict")


def test_a_scenario_gives_its_own_hierarchy(tmp_path):
    scenario = load_scenario(str(scenario_file(tmp_path, HANDS_FIRST)))
    assert scenario.hierarchy == (("reach", ("right_hand",)),
                                  ("stand", ("cop", "waist_height", "posture")))
    run = run_scenario(scenario, "strict", duration=0.2)
    levels = run.metrics["hierarchy"]["levels"]
    assert list(levels) == ["reach", "stand"]
    assert [level.name for level in run.samples[0].levels] == ["reach", "stand"]
    # The hand alone in the first level is met (its 3 rows against 32 joints' worth of room).
    assert levels["reach"]["max_error"] <= 1e-6


def test_soft_runs_of_a_scenario_with_a_hierarchy_are_as_without_it(tmp_path):
    custom = load_scenario(str(scenario_file(tmp_path, HANDS_FIRST)))
    plain = load_scenario("balance_perturbation")
    with_table = run_scenario(custom, "static", duration=0.2).metrics
    without = run_scenario(plain, "static", duration=0.2).metrics
    for metrics in (with_table, without):
        metrics.pop("wall_time_s"), metrics["qp"].pop("median_solve_ms")
    assert "hierarchy" not in with_table and with_table == without


@pytest.mark.parametrize(("extra", "expected"), [
    ('hierarchy = "balance"\n', "hierarchy: got 'balance', expected [[hierarchy]] tables"),
    ('[[hierarchy]]\nname = 3\ntasks = ["cop"]\n', "hierarchy[0].name: got 3, expected a string"),
    ('[[hierarchy]]\nname = "a"\ntasks = []\n', "hierarchy[0].tasks: got [], expected a non-empty"),
    ('[[hierarchy]]\nname = "a"\ntasks = "cop"\n', "hierarchy[0].tasks: got 'cop'"),
    ('[[hierarchy]]\nname = "a"\ntask = ["cop"]\n', "hierarchy[0].tasks: missing"),
    ('[[hierarchy]]\nname = "a"\ntasks = ["cop"]\nweight = 2\n', "hierarchy[0].weight: got an "
     "unknown key"),
    ('[[hierarchy]]\nname = "a"\ntasks = ["cop"]\n[[hierarchy]]\nname = "a"\ntasks = ["posture"]\n',
     "hierarchy[1].name: got 'a', expected a name no other level has"),
])
def test_a_badly_formed_hierarchy_is_one_line_at_load(tmp_path, extra, expected):
    with pytest.raises(ScenarioError) as error:
        load_scenario(str(scenario_file(tmp_path, extra)))
    assert expected in str(error.value) and "\n" not in str(error.value)


@pytest.mark.parametrize(("levels", "expected"), [
    ('["elbow", "cop", "waist_height", "posture", "right_hand"]', "got 'elbow', expected a task"),
    ('["cop", "waist_height", "posture"]', "task 'right_hand' is in no level"),
    ('["cop", "cop", "waist_height", "posture", "right_hand"]', "task 'cop' is in two levels"),
])
def test_a_hierarchy_that_does_not_fit_the_tasks_is_one_line_before_a_run(capsys, tmp_path,
                                                                           levels, expected):
    path = scenario_file(tmp_path, f'[[hierarchy]]\nname = "all"\ntasks = {levels}\n')
    rrd = tmp_path / "run.rrd"
    err = fails_with_one_line(["run", str(path), "--weights", "strict", "--rrd", str(rrd)],
                              capsys, str(path), expected)
    if "elbow" in levels:  # the constraints a level may hold are listed, those it has only
        assert "joint_limits" in err
        assert ("sole_cop" in err) == load_scenario(str(path)).balance.cop_limits
    assert not rrd.exists() and not list(tmp_path.glob("*.rrd*"))


@pytest.mark.parametrize("name", known_scenarios())
def test_the_task_names_a_hierarchy_is_checked_against_are_the_controllers(name):
    """``task_names`` lists, before any robot is loaded, the tasks ``run_scenario`` builds: a
    scenario's ``[[hierarchy]]`` is checked against it before a run starts."""
    class Tasks(CheckStates):
        def start(self, setup):
            self.names = [task.name for task in setup.controller.tasks]

        def step(self, sample, step):
            pass

    tasks = Tasks()
    run_scenario(load_scenario(name), "static", observers=[tasks], duration=0.01)
    assert task_names(load_scenario(name)) == tasks.names
