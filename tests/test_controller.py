"""The whole-body QP of eq. 4: it is DPP, satisfies its constraints, balances, reaches, trades."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from qp_checks import assert_satisfies_the_constraints

from vmwbc import VmwbcInputError
from vmwbc.method.trajectory import WaypointTrajectory
from vmwbc.method.weights import VarianceWeights
from vmwbc.model.robot import load_posture, load_robot
from vmwbc.runs.control_loop import run_controller
from vmwbc.runs.demos import run_demo
from vmwbc.runs.stack import balance_tasks
from vmwbc.sim.world import World
from vmwbc.wbc import dense_qp
from vmwbc.wbc.controller import ControllerSettings, WholeBodyQP, check_control_rate
from vmwbc.wbc.tasks import HandPositionTask, PostureTask, WaistHeightTask


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def hand_task(robot, q, offset, duration=3.0, name="left_hand", frame="left_hand", beta=1.0,
              variable=True):
    start = robot.frame_position(q, frame)
    trajectory = WaypointTrajectory([start, start + np.asarray(offset)], [0.0, duration])
    weights = VarianceWeights(trajectory, beta=beta, variable=variable)
    return HandPositionTask(name, frame, trajectory, weights)


def tilt_deg(placement):
    return np.degrees(np.arccos(np.clip(placement.rotation[2, 2], -1.0, 1.0)))


def record(world, qp, duration):
    """Run and keep, per control step, the model state and the solution."""
    steps = []
    run_controller(world, qp, duration, on_step=steps.append)
    return steps


@pytest.fixture(scope="module")
def standing(robot):
    with World(robot) as world:
        q0, _ = world.state()
        qp = WholeBodyQP(robot, balance_tasks(robot, q0))
        return qp, record(world, qp, 10.0)


@pytest.fixture(scope="module")
def reaching(robot):
    with World(robot) as world:
        q0, _ = world.state()
        task = hand_task(robot, q0, [0.15, 0.0, 0.10])
        qp = WholeBodyQP(robot, [task, *balance_tasks(robot, q0)])
        return qp, task, record(world, qp, 3.5)


def test_demo_report_measures_the_run():
    report = run_demo("reaching", duration=0.5, control_rate=100.0)
    assert report.qp_steps == 50 and report.sim_time_s == pytest.approx(0.5)
    assert report.qp_failures == 0 and report.final_goal_distance_m > 0.0


def test_problem_is_dpp(robot):
    q = robot.standing_configuration(load_posture())
    qp = WholeBodyQP(robot, [hand_task(robot, q, [0.1, 0, 0]), *balance_tasks(robot, q)])
    assert qp.problem.is_dcp(dpp=True)


def test_standing_for_10_s(standing):
    qp, steps = standing
    first, last = steps[0].state, steps[-1].state
    assert len(steps) == 10_000 and qp.failures == 0
    waist = [s.state.frames["waist"].placement.translation[2] for s in steps]
    assert np.abs(np.array(waist) - waist[0]).max() <= 0.01
    com_drift = [np.linalg.norm(s.state.com[:2] - first.com[:2]) for s in steps]
    assert max(com_drift) <= 0.01
    for sole in ("left_sole", "right_sole"):
        slip = np.linalg.norm(last.frames[sole].placement.translation[:2]
                              - first.frames[sole].placement.translation[:2])
        assert slip <= 0.002
        assert max(tilt_deg(s.state.frames[sole].placement) for s in steps) <= 1.0


def test_reaching_a_goal_15_cm_forward_10_cm_up(reaching):
    qp, task, steps = reaching
    assert qp.failures == 0
    assert task.distance_to_goal(steps[-1].state) <= 0.01  # 0.5 s after the trajectory ends
    for sole in ("left_sole", "right_sole"):
        assert max(tilt_deg(s.state.frames[sole].placement) for s in steps) <= 1.0
    waist = [s.state.frames["waist"].placement.translation[2] for s in steps]
    assert np.abs(np.array(waist) - waist[0]).max() <= 0.01


def test_every_step_satisfies_the_constraints(robot, reaching):
    """Over the first second of the reach: dynamics, friction cone, torque limits."""
    qp, _, steps = reaching
    for step in steps[:1000]:
        assert_satisfies_the_constraints(qp, robot, step)


def test_cvxpy_and_dense_paths_agree(robot, reaching):
    """The fast path solves the same QP as the cvxpy formulation (DESIGN: same terms, DAQP)."""
    qp, _, steps = reaching
    reference = WholeBodyQP(robot, qp.tasks, ControllerSettings(qp="cvxpy"))
    for step in steps[::700]:
        expected = reference.solve(step.state, step.t)
        got = qp.solve(step.state, step.t)
        assert expected.success and got.success
        assert np.abs(got.tau - expected.tau).max() <= 1e-6 * np.linalg.norm(expected.tau)


@pytest.fixture(scope="module")
def conflict(robot):
    """One QP, two tasks on the left hand that want it in two places 20 cm apart."""
    q = robot.standing_configuration(load_posture())
    first = hand_task(robot, q, [0.2, 0.0, 0.0], name="first", variable=False)
    second = hand_task(robot, q, [0.0, 0.2, 0.0], name="second", variable=False)
    qp = WholeBodyQP(robot, [first, second, *balance_tasks(robot, q)])
    return qp, first, second, qp.dynamics(q, np.zeros(robot.nv))


def task_error(task, state, solution, t):
    term = task.term(state, t)
    return np.linalg.norm(term.matrix @ solution.qdd - term.target)


@settings(max_examples=15, deadline=None)
@given(st.floats(0.05, 5.0), st.floats(1.2, 10.0))
def test_raising_a_weight_lowers_its_error_and_raises_the_others(conflict, weight, factor):
    qp, first, second, state = conflict
    errors = []
    for w in (weight, weight * factor):
        first.weighting.beta = 1.0 / w  # static weights: W = I/β
        solution = qp.solve(state, 1.5)
        assert solution.success
        errors.append((task_error(first, state, solution, 1.5),
                       task_error(second, state, solution, 1.5)))
    (first_low, second_low), (first_high, second_high) = errors
    assert first_high < first_low
    assert second_high > second_low


def test_a_deactivated_task_is_as_if_absent(robot):
    q = robot.standing_configuration(load_posture())
    state_tasks = balance_tasks(robot, q)
    kept = hand_task(robot, q, [0.2, 0.0, 0.0])
    dropped = hand_task(robot, q, [0.0, -0.2, 0.0], name="right_hand", frame="right_hand")
    dropped.deactivate()
    with_it = WholeBodyQP(robot, [kept, dropped, *state_tasks])
    without = WholeBodyQP(robot, [kept, *state_tasks])
    state = with_it.dynamics(q, np.zeros(robot.nv))
    a, b = with_it.solve(state, 1.0), without.solve(state, 1.0)
    assert np.abs(a.tau - b.tau).max() <= 1e-9 * np.linalg.norm(b.tau)
    assert np.abs(a.qdd - b.qdd).max() <= 1e-9 * np.linalg.norm(b.qdd)


def test_a_failed_solve_falls_back_and_is_counted(robot):
    q = robot.standing_configuration(load_posture())
    qp = WholeBodyQP(robot, balance_tasks(robot, q), ControllerSettings(min_normal_force=1e6))
    state = qp.dynamics(q, np.zeros(robot.nv))
    solution = qp.solve(state, 0.0)  # 1 MN under each foot cannot balance 33 kg: infeasible
    assert not solution.success and qp.failures == 1
    np.testing.assert_allclose(solution.tau, state.nonlinear_effects[6:])


def on_frame(task, frame):
    task.frame = frame
    return task


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda r, q: WaistHeightTask(height=0.6, kp=-1.0), r"^kp: got -1"),
        (lambda r, q: WaistHeightTask(height=0.6, kd=np.nan), r"^kd: got nan"),
        (lambda r, q: PostureTask(q[7:], weight=-1e-4), r"^weight: got"),
        (lambda r, q: hand_task(r, q, [0.1, 0, 0], beta=0.0), r"^beta: got 0"),
        (lambda r, q: WholeBodyQP(r, [on_frame(hand_task(r, q, [0.1, 0, 0]), "nose")]),
         r"^left_hand: got frame 'nose', expected one of left_hand"),
        (lambda r, q: WholeBodyQP(r, balance_tasks(r, q), soles=("left_sole", "l_foot")),
         r"^soles: got frame 'l_foot', expected one of"),
        (lambda r, q: ControllerSettings(qp="fast"), r"^qp: got 'fast'"),
        (lambda r, q: check_control_rate(300.0, 1000.0), r"^control_rate: got 300 Hz"),
    ],
)
def test_bad_input_is_named(robot, make, message):
    q = robot.standing_configuration(load_posture())
    with pytest.raises(VmwbcInputError, match=message) as error:
        make(robot, q)
    assert "\n" not in str(error.value)


def test_a_planned_task_gives_what_it_would_compute(robot):
    """A run samples each hand's reference and weights at its control instants beforehand."""
    q = robot.standing_configuration(load_posture())
    planned, computed = (hand_task(robot, q, [0.1, 0.1, 0.1]) for _ in range(2))
    instants = np.arange(700) / 200.0
    planned.plan(instants)
    # an instant accumulated step by step as the world's clock is (1.235 s, the 247th) finds its
    # planned value
    for t in [*instants[::97], sum([1e-3] * 1235), 0.00123]:
        for got, expected in zip(planned.reference(t).__dict__.values(),
                                 computed.reference(t).__dict__.values(), strict=True):
            np.testing.assert_allclose(got, expected, rtol=0, atol=1e-9)
        np.testing.assert_allclose(planned.weights(t), computed.weights(t), rtol=0, atol=1e-12)
    # and the planned values are looked up, not recomputed; an instant off the plan is computed
    def refuse(*args):
        raise AssertionError("computed at a planned instant")

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(planned.trajectory, "sample", refuse)
        patch.setattr(planned.weighting, "_weights", refuse)
        planned.reference(sum([1e-3] * 1235))
        planned.weights(sum([1e-3] * 1235))
        with pytest.raises(AssertionError, match="computed"):
            planned.reference(0.00123)
    t = float(instants[300])
    planned.weighting.beta = computed.weighting.beta = 7.0  # a plan holds for its parameters
    np.testing.assert_array_equal(planned.weights(t), computed.weights(t))
    assert planned.weights(t).max() <= 1.0 / 7.0


def test_the_reused_dense_matrices_equal_fresh_ones(robot, reaching):
    """The controller writes each step into matrices allocated once: nothing of the previous
    step may stay in them."""
    qp, _, steps = reaching
    assembler = None
    for step in steps[::350]:
        costs, rows = qp.terms(step.state, step.t)
        if assembler is None:
            assembler = dense_qp.DenseAssembler(qp.layout, costs, rows)
        reused, reused_torques = assembler.assemble(costs, rows)
        fresh, fresh_torques = dense_qp.assemble(qp.layout, costs, rows)
        for got, expected in [*zip(reused, fresh, strict=True),
                              *zip(reused_torques, fresh_torques, strict=True)]:
            np.testing.assert_array_equal(got, expected)
