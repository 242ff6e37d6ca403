"""vmwbc.views.recorder (with its sinks and blueprint): a recorded run verifies, holds every
step and ends with its cause."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import get_args

import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from vmwbc.files import partial_path
from vmwbc.frames import HANDS, LEFT_ARM_JOINTS
from vmwbc.model.robot import load_robot
from vmwbc.runs.runner import RunResult, Severity, run_scenario
from vmwbc.runs.scenario import load_scenario
from vmwbc.views.blueprint import blueprint, level_entity
from vmwbc.views.recorder import EVENT_LEVELS, Recorder, RevoluteJointColumns
from vmwbc.views.sinks import NO_ANALYTICS, close_recording, file_recording

RERUN = Path(sys.executable).parent / "rerun"


def verify(path: Path) -> None:
    """``rerun rrd verify`` accepts ``path``."""
    done = subprocess.run([str(RERUN), "rrd", "verify", str(path)], capture_output=True,
                          text=True, timeout=120, env={**os.environ, **NO_ANALYTICS})
    assert done.returncode == 0, done.stdout + done.stderr


def read_back(path: Path) -> dict[str, list[tuple[np.ndarray, object]]]:
    """Per entity path, its temporal chunks as (step index, values of the last column)."""
    entities: dict[str, list[tuple[np.ndarray, object]]] = {}
    for chunk in RrdReader(path).stream():
        rows = entities.setdefault(chunk.entity_path, [])
        if "step" in chunk.timeline_names:
            batch = chunk.to_record_batch()
            rows.append((np.asarray(batch.column("step").to_pylist()),
                         batch.column(batch.schema.names[-1]).to_pylist()))
    return entities


def last_value(chunks: list[tuple[np.ndarray, object]]) -> tuple[int, object]:
    """The step index and value of the latest row over ``chunks`` (the last logged on ties)."""
    steps = np.concatenate([chunk_steps for chunk_steps, _ in chunks])
    values = [value for _, chunk_values in chunks for value in chunk_values]
    last = len(steps) - 1 - int(np.argmax(steps[::-1]))
    return int(steps[last]), values[last]


def row_count(chunks: list[tuple[np.ndarray, object]]) -> int:
    """The number of steps logged over ``chunks``, checked to be 0, 1, 2… each once."""
    steps = np.sort(np.concatenate([steps for steps, _ in chunks]))
    np.testing.assert_array_equal(steps, np.arange(len(steps)))
    return len(steps)


def series(chunks: list[tuple[np.ndarray, object]]) -> np.ndarray:
    """The scalars logged over ``chunks``, in step order."""
    steps = np.concatenate([steps for steps, _ in chunks])
    values = np.array([value[0] for _, chunk_values in chunks for value in chunk_values])
    return values[np.argsort(steps)]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, RunResult]:
    """A 1 s run of the workspace violation scenario, variable weights, recorded to a file."""
    path = tmp_path_factory.mktemp("recording") / "run.rrd"
    recorder = Recorder(file_recording(path, recording_name="test run"), chunk_steps=64)
    result = run_scenario(load_scenario("workspace_violation"), "variable",
                          observers=[recorder], duration=1.0)
    return path, result


def test_recording_is_complete_and_verifies(recorded: tuple[Path, RunResult]) -> None:
    path, result = recorded
    assert path.is_file() and not partial_path(path).exists()
    assert result.metrics["status"] == "completed"
    assert path.stat().st_size <= 40e6
    verify(path)
    properties = [chunk.to_record_batch().to_pylist() for chunk in RrdReader(path).stream()
                  if chunk.entity_path == "/__properties"]
    names = [row.get("RecordingInfo:name") for rows in properties for row in rows]
    assert ["test run"] in names


def test_recording_has_the_robot_the_tasks_and_the_cop(
        recorded: tuple[Path, RunResult]) -> None:
    entities = read_back(recorded[0])
    paths = set(entities)
    assert any(p.startswith("/robot/iCub/visual_geometries/") for p in paths)
    assert not any("collision_geometries" in p for p in paths)
    assert {"/robot/base", "/world/ground", "/world/support_polygon", "/world/cop",
            "/plots/cop/measured/x", "/plots/cop/commanded/y", "/events",
            "/plots/qp/solve_time_ms", "/plots/qp/status"} <= paths
    for hand in HANDS:
        assert {f"/plots/weights/{hand}/{axis}" for axis in "xyz"} <= paths
        assert {f"/plots/errors/{hand}/{axis}" for axis in "xyz"} <= paths
        assert {f"/tasks/{hand}/{part}" for part in (
            "waypoints", "goal", "path", "variance_tube", "position", "reference")} <= paths
    for joint in LEFT_ARM_JOINTS:
        assert {f"/plots/joints/{joint}", f"/plots/joints/{joint}/lower",
                f"/plots/joints/{joint}/upper", f"/robot/joints/{joint}"} <= paths


def test_recording_holds_every_step_and_the_final_distance(
        recorded: tuple[Path, RunResult]) -> None:
    path, result = recorded
    entities = read_back(path)
    steps = result.metrics["qp"]["steps"]
    assert steps == len(result.samples) > 64  # more than one chunk of columns
    for hand in HANDS:
        assert row_count(entities[f"/plots/weights/{hand}/x"]) == steps
        last_step, distance = last_value(entities[f"/plots/distance_to_goal/{hand}"])
        assert last_step == steps - 1
        final = result.metrics["tasks"][hand]["final_goal_distance_m"]
        assert abs(distance[0] - final) <= 1e-9
        np.testing.assert_array_equal(  # every step's value, at its own step
            series(entities[f"/plots/distance_to_goal/{hand}"]),
            [sample.hands[hand].distance_to_goal for sample in result.samples])
        np.testing.assert_array_equal(
            series(entities[f"/plots/weights/{hand}/y"]),
            [sample.hands[hand].weights[1] for sample in result.samples])
    assert row_count(entities["/robot/joints/l_elbow"]) == steps
    _, text = last_value(entities["/events"])
    assert text == ["run completed after 1 s"]


class StopAfter:
    """An observer that raises ``error`` (Ctrl-C by default) at its ``n``-th step."""

    def __init__(self, n: int, error: BaseException | None = None) -> None:
        self.n, self.seen = n, 0
        self.error = KeyboardInterrupt() if error is None else error

    def start(self, setup: object) -> None:
        pass

    def step(self, sample: object, step: object) -> None:
        self.seen += 1
        if self.seen == self.n:
            raise self.error

    def event(self, event: object) -> None:
        pass

    def finish(self, metrics: dict[str, object]) -> None:
        pass


def test_interrupted_run_leaves_a_verifiable_recording(tmp_path: Path) -> None:
    path = tmp_path / "interrupted.rrd"
    recorder = Recorder(file_recording(path))
    result = run_scenario(load_scenario("workspace_violation"), "variable",
                          observers=[recorder, StopAfter(30)], duration=1.0)
    assert result.metrics["status"] == "interrupted"
    verify(path)
    entities = read_back(path)
    assert row_count(entities["/plots/weights/left_hand/x"]) == result.metrics["qp"]["steps"] == 30
    _, text = last_value(entities["/events"])
    assert "interrupted" in text[0]


def test_run_stopped_by_an_error_leaves_a_verifiable_recording(tmp_path: Path) -> None:
    path = tmp_path / "error.rrd"
    recorder = Recorder(file_recording(path))
    with pytest.raises(RuntimeError, match="solver exploded"):
        run_scenario(load_scenario("workspace_violation"), "variable", duration=1.0,
                     observers=[recorder, StopAfter(10, RuntimeError("solver exploded"))])
    verify(path)
    entities = read_back(path)
    assert row_count(entities["/plots/errors/right_hand/z"]) == 10
    _, text = last_value(entities["/events"])
    assert text == ["run stopped by an error: RuntimeError: solver exploded"]


def column_values(columns: rr.ComponentColumnList) -> dict[str, list[object]]:
    """Each component of ``columns`` by name, as Python values, one per row."""
    return {column.component_descriptor().component: column.as_arrow_array().to_pylist()
            for column in columns}


def test_joint_columns_agree_with_rerun() -> None:
    robot = load_robot()
    tree = rr.urdf.UrdfTree.from_file_path(robot.urdf_path)
    angles = np.random.default_rng(0).uniform(-1.5, 1.5, 7)
    for name in robot.joint_names:
        joint = tree.get_joint_by_name(name)
        ours = column_values(RevoluteJointColumns(joint).columns(angles))
        theirs = column_values(joint.compute_transform_columns(angles, clamp=False))
        assert ours["Transform3D:parent_frame"] == theirs["Transform3D:parent_frame"]
        assert ours["Transform3D:child_frame"] == theirs["Transform3D:child_frame"]
        np.testing.assert_allclose(np.squeeze(ours["Transform3D:translation"]),
                                   np.squeeze(theirs["Transform3D:translation"]), atol=1e-6)
        q_ours = np.squeeze(ours["Transform3D:quaternion"])
        q_theirs = np.squeeze(theirs["Transform3D:quaternion"])
        signs = np.sign(np.sum(q_ours * q_theirs, axis=1))[:, None]  # q and −q: one rotation
        np.testing.assert_allclose(q_ours * signs, q_theirs, atol=1e-6)


def test_every_event_severity_has_a_log_level() -> None:
    assert set(EVENT_LEVELS) == set(get_args(Severity))
    assert EVENT_LEVELS["error"] == "ERROR" and EVENT_LEVELS["warning"] == "WARN"


def test_blueprint_builds() -> None:
    assert blueprint(HANDS, LEFT_ARM_JOINTS) is not None


def view_names(part: object) -> list[str]:
    """The names of a blueprint part's views and containers, depth first."""
    return [str(getattr(part, "name", None)), *(name for child in getattr(part, "contents", [])
                                                  for name in view_names(child))]


def test_a_strict_blueprint_adds_the_level_errors_view_and_a_soft_one_does_not() -> None:
    levels = ["balance", "hands", "posture and regularisation"]
    strict = view_names(blueprint(HANDS, LEFT_ARM_JOINTS, levels).root_container)
    soft = view_names(blueprint(HANDS, LEFT_ARM_JOINTS).root_container)
    assert "Level errors" in strict and "Level errors" not in soft
    assert sorted(set(strict) - set(soft)) == ["Level errors"]
    assert level_entity("posture and regularisation") == "/plots/levels/posture_and_regularisation"


def test_a_strict_recording_logs_every_level_error_at_every_step(tmp_path: Path) -> None:
    path = tmp_path / "strict.rrd"
    recorder = Recorder(file_recording(path), chunk_steps=64)
    result = run_scenario(load_scenario("balance_perturbation"), "strict", observers=[recorder],
                          duration=0.5)
    verify(path)
    entities = read_back(path)
    names = list(result.metrics["hierarchy"]["levels"])
    assert {level_entity(name) for name in names} == {
        entity for entity in entities if entity.startswith("/plots/levels/")}
    for k, name in enumerate(names):
        np.testing.assert_array_equal(series(entities[level_entity(name)]),
                                      [sample.levels[k].error for sample in result.samples])


def test_a_soft_recording_has_no_level_errors(recorded: tuple[Path, RunResult]) -> None:
    assert not any(entity.startswith("/plots/levels") for entity in read_back(recorded[0]))


def test_file_appears_only_when_complete(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "empty.rrd"
    stream = file_recording(path)
    stream.log("/events", rr.TextLog("hello"))
    assert partial_path(path).exists() and not path.exists()
    assert close_recording(stream) == path
    assert path.exists() and not partial_path(path).exists()
    verify(path)
