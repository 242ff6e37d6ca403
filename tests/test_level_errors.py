"""vmwbc.runs.level_errors: a weighted run's errors measured level by level, as a strict run's."""

import numpy as np
import pytest

from vmwbc.errors import VmwbcInputError
from vmwbc.runs.level_errors import LevelErrors
from vmwbc.runs.runner import run_scenario
from vmwbc.runs.scenario import load_scenario
from vmwbc.wbc.hierarchy import Hierarchy

#: How far the error measured at the final solution may differ from the one a strict level
#: reports at its own optimum. The levels below keep a level's weighted residual as equality rows;
#: measured on these states the two differ by at most 6e-15 (round-off), against a balance error
#: of about 5e-6: 1e-12 (and 1e-9 of the larger, hands-level errors) leaves room for round-off
#: and is far below the errors compared.
KEPT_TOLERANCE = 1e-12
SHORT = 0.5  # s: the first control steps of the workspace violation, both hands active


@pytest.fixture(scope="module")
def strict_run():
    levels = LevelErrors(every=5)
    run = run_scenario(load_scenario("workspace_violation"), "strict", duration=SHORT,
                       observers=[levels])
    return run, levels


def test_at_a_strict_solution_each_level_is_measured_as_its_level_reported_it(strict_run):
    run, levels = strict_run
    reported = {sample.t: [level.error for level in sample.levels] for sample in run.samples}
    assert len(levels.times) == len(run.samples[::5]) >= 20
    for t, measured in zip(levels.times, levels.errors, strict=True):
        np.testing.assert_allclose(measured, reported[t], rtol=1e-9, atol=KEPT_TOLERANCE)
    summary = levels.summary()
    assert list(summary) == list(run.metrics["hierarchy"]["levels"])
    for values in summary.values():
        assert values["max_error"] >= values["mean_error"] >= 0.0


def test_a_weighted_run_is_measured_in_the_levels_asked_and_cut_at_a_time():
    levels = LevelErrors(Hierarchy.of([("everything", ["left_hand", "right_hand", "cop",
                                                       "waist_height", "posture"])]), every=1)
    run = run_scenario(load_scenario("workspace_violation"), "static", duration=0.1,
                       observers=[levels])
    assert len(levels.errors) == len(run.samples) and list(levels.summary()) == ["everything"]
    assert len(levels.until(0.05)) == sum(t <= 0.05 + 1e-9 for t in levels.times) < len(run.samples)


@pytest.mark.parametrize("every", [0, 1.5, True, "10"])
def test_a_bad_step_count_is_one_line(every):
    with pytest.raises(VmwbcInputError, match="expected a whole number"):
        LevelErrors(every=every)


def test_a_level_naming_no_task_of_the_run_is_one_line():
    levels = LevelErrors(Hierarchy.of([("hands", ["left_hand", "nose"])]))
    with pytest.raises(VmwbcInputError, match="got 'nose', expected one of the run's tasks"):
        run_scenario(load_scenario("workspace_violation"), "static", duration=0.05,
                     observers=[levels])
