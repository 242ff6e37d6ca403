"""The upright task (beyond §III-A): zero at the standing posture, a restoring term when tilted."""

import numpy as np
import pytest

from vmwbc import UprightTask, VmwbcInputError, compute_dynamics
from vmwbc.frames import FREE_FLYER_NQ
from vmwbc.runs.stack import upright_tasks


def state_at(robot, q):
    return compute_dynamics(robot.model, robot.data, q, np.zeros(robot.nv), robot.frame_ids,
                            ("chest", "waist"))


def test_the_standing_posture_is_upright_and_a_pitched_torso_is_pulled_back(start):
    robot, q0 = start
    upright = upright_tasks(robot, q0, 0.3)
    assert [t.frame for t in upright] == ["chest", "waist"]
    assert all(t.weight == 0.3 for t in upright)
    chest = upright[0]
    at_rest = chest.term(state_at(robot, q0), 0.0)
    assert chest.tilt(state_at(robot, q0)) == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(at_rest.target, 0.0, atol=1e-9)
    q = q0.copy()
    q[FREE_FLYER_NQ + robot.joint_names.index("torso_pitch")] = np.radians(30.0)
    state = state_at(robot, q)
    assert np.degrees(chest.tilt(state)) == pytest.approx(30.0, abs=1e-6)
    term = chest.term(state, 0.0)
    # The chest's angular acceleration asked for turns it back toward the vertical: the
    # requested acceleration, applied as a rotation, lowers the tilt.
    axis = state.frames["chest"].placement.rotation @ chest.axis
    requested = np.array([*term.target, 0.0])
    assert np.cross(requested, axis)[2] > 0.0
    assert term.matrix.shape == (2, robot.nv) and term.block == "qdd"


def test_no_upright_task_without_a_torso_weight(start):
    robot, q0 = start
    assert upright_tasks(robot, q0, 0.0) == []


def test_a_zero_axis_is_refused():
    with pytest.raises(VmwbcInputError, match=r"^axis: got .*expected"):
        UprightTask(axis=np.zeros(3))
