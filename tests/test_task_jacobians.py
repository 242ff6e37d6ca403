"""Every task's A and drift against the quantity it regulates, by finite differences.

A task asks an acceleration of a feature of the configuration (a hand's position, the waist's
height, the chest's tilt, the joints) through :math:`A\\ddot q = \\xi^* - \\dot A\\dot q` (eq. 2).
Its :math:`A` must be the feature's derivative along the generalised velocity, and its drift
:math:`\\dot A\\dot q` the feature's acceleration at :math:`\\ddot q = 0`. Both are checked here
against the feature itself, moved along a velocity with ``pin.integrate`` (which is how the
floating base moves under a constant body twist), with central differences; the CoP task, whose
term is over the wrenches, against the CoP of the net wrench it is built from.

The states are a standing posture moved by a fixed pseudo-random offset and velocity (seeded: the
same on every run). Central differences with a step of 1e-6 have a truncation error of order
1e-12 and a rounding error of order 1e-16/1e-6 = 1e-10 in these units, so 1e-7 (relative to
the derivative's size, or absolute below 1) leaves a margin of a thousand on both.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from vmwbc.frames import CHEST, GRAVITY, SOLES, WAIST
from vmwbc.model.robot import load_posture, load_robot
from vmwbc.runs.scenario import load_scenario
from vmwbc.runs.stack import balance_tasks, hand_tasks
from vmwbc.wbc.controller import WholeBodyQP
from vmwbc.wbc.tasks import UprightTask, sole_wrench_to_world

STEP = 1e-6
TOLERANCE = 1e-7


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def tasks(robot):
    q0 = robot.standing_configuration(load_posture())
    scenario = load_scenario("constrained_configuration")
    balance = balance_tasks(robot, q0)
    upright = [UprightTask(axis=[0.0, 0.0, 1.0], frame=CHEST, name="upright_chest"),
               UprightTask(axis=[0.0, 0.0, 1.0], frame=WAIST, name="upright_waist")]
    return [*hand_tasks(scenario, robot, q0, "variable"), balance.waist_height, *upright,
            balance.posture, balance.cop]


@pytest.fixture(scope="module")
def qp(robot, tasks):
    return WholeBodyQP(robot, tasks)


@pytest.fixture(scope="module", params=[0, 1, 2], ids=["state 0", "state 1", "state 2"])
def moving(robot, request):
    """A posture away from the standing one and a velocity, both fixed by the seed."""
    rng = np.random.default_rng(request.param)
    q0 = robot.standing_configuration(load_posture())
    q = pin.integrate(robot.model, q0, 0.2 * rng.standard_normal(robot.nv))
    return q, 0.5 * rng.standard_normal(robot.nv)


def along(robot, q, v, feature):
    """d/ds feature(q ⊕ s v) at s = 0, by central differences."""
    plus, minus = (feature(pin.integrate(robot.model, q, sign * STEP * v)) for sign in (1, -1))
    return (plus - minus) / (2 * STEP)


def assert_close(actual, expected):
    scale = max(1.0, float(np.abs(expected).max()))
    assert np.abs(actual - expected).max() <= TOLERANCE * scale, (actual, expected)


def task_feature(qp, task, q):
    """The quantity ``task`` regulates at ``q``, in the rows of its term."""
    state = qp.dynamics(q, np.zeros(qp.robot.nv))
    if task.name == "posture":
        return state.q[-task.reference.size:]
    frame = state.frames[task.frame].placement
    if task.name == "waist_height":
        return frame.translation[2:3]
    return frame.translation


TRANSLATING = ["left_hand", "right_hand", "waist_height", "posture"]


@pytest.mark.parametrize("name", TRANSLATING)
def test_a_is_the_derivative_of_the_regulated_quantity(robot, qp, tasks, moving, name):
    q, v = moving
    task = next(task for task in tasks if task.name == name)
    matrix = task.term(qp.dynamics(q, v), 1.0).matrix
    assert_close(matrix @ v, along(robot, q, v, lambda q_: task_feature(qp, task, q_)))


@pytest.mark.parametrize("name", ["left_hand", "right_hand", "waist_height"])
def test_the_drift_is_the_acceleration_at_zero_joint_acceleration(robot, qp, tasks, moving,
                                                                 name):
    """ξ* − b = drift: the feature's second derivative along a constant velocity."""
    q, v = moving
    task = next(task for task in tasks if task.name == name)
    frame = task.frame
    rows = slice(2, 3) if name == "waist_height" else slice(0, 3)
    drift = qp.dynamics(q, v).frames[frame].drift_world[rows]
    velocity = along(robot, q, v,
                     lambda q_: qp.dynamics(q_, v).frames[frame].velocity_world[rows])
    assert_close(drift, velocity)


def world_angular_velocity(robot, qp, q, v, frame):
    """The frame's angular velocity in world axes, from its orientation at q ⊕ ±s v."""
    plus, minus = (qp.dynamics(pin.integrate(robot.model, q, sign * STEP * v),
                               np.zeros(robot.nv)).frames[frame].placement.rotation
                   for sign in (1, -1))
    return pin.log3(plus @ minus.T) / (2 * STEP)


@pytest.mark.parametrize("name", ["upright_chest", "upright_waist"])
def test_an_upright_task_s_rows_are_its_frame_s_horizontal_angular_velocity(
        robot, qp, tasks, moving, name):
    q, v = moving
    task = next(task for task in tasks if task.name == name)
    state = qp.dynamics(q, v)
    omega = world_angular_velocity(robot, qp, q, v, task.frame)
    assert_close(task.term(state, 1.0).matrix @ v, omega[:2])
    drift = state.frames[task.frame].drift_world[3:5]
    assert_close(drift, along(robot, q, v, lambda q_: qp.dynamics(q_, v).frames[
        task.frame].velocity_world[3:5]))


@pytest.mark.parametrize("name", ["upright_chest", "upright_waist"])
def test_an_upright_task_s_error_turns_its_axis_towards_the_vertical(robot, qp, tasks, moving,
                                                                    name):
    """ε = a × e_z: turning the frame by a small ε (world axes) brings the axis closer to the
    vertical, by |ε|² to first order in the cosine."""
    q, v = moving
    task = next(task for task in tasks if task.name == name)
    state = qp.dynamics(q, v)
    rotation = state.frames[task.frame].placement.rotation
    axis = rotation @ task.axis
    error = np.array([axis[1], -axis[0], 0.0])
    assert np.linalg.norm(error) > 1e-3                       # the states are tilted
    turned = pin.exp3(1e-3 * error) @ axis
    assert turned[2] > axis[2]


def test_the_cop_term_is_the_cop_error_times_the_normal_force(qp, tasks, moving):
    """A w_e = ω²/(mg) · F_z (p − p_ref), p the CoP of the net wrench, for any wrench."""
    q, v = moving
    cop_task = next(task for task in tasks if task.name == "cop")
    state = qp.dynamics(q, v)
    term = cop_task.term(state, 1.0)
    rng = np.random.default_rng(7)
    for _ in range(5):
        wrench = rng.standard_normal(6 * len(SOLES)) * np.tile([10, 10, 100, 5, 5, 5], len(SOLES))
        wrench[2::6] = np.abs(wrench[2::6]) + 50.0
        net = sole_wrench_to_world(state, SOLES) @ wrench
        expected = (cop_task.omega**2 / (cop_task.total_mass * GRAVITY) * net[2]
                    * (cop_task.cop(net) - cop_task.cop_reference(state)))
        np.testing.assert_allclose(term.matrix @ wrench - term.target, expected, rtol=1e-12,
                                   atol=1e-12)
