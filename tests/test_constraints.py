"""Each constraint family of eq. 4 against what it stands for, computed another way.

The equations of motion against Pinocchio's inverse dynamics (RNEA), the rigid contacts against
the soles' motion by finite differences, the friction pyramid and the sole CoP rows against the
cone and the sole's rectangle they linearise, the torque rows against the effort limits, and the
joint-limit rows against the position a constant acceleration reaches within the horizon.
States: a standing posture moved by a fixed pseudo-random offset and velocity (seeded).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from vmwbc.frames import SOLES
from vmwbc.model.robot import load_posture, load_robot
from vmwbc.wbc import constraints
from vmwbc.wbc.controller import ControllerSettings, WholeBodyQP, standing_constraints


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def qp(robot):
    return WholeBodyQP(robot, [])


@pytest.fixture(scope="module", params=[0, 1], ids=["state 0", "state 1"])
def state(robot, qp, request):
    rng = np.random.default_rng(request.param)
    q = pin.integrate(robot.model, robot.standing_configuration(load_posture()),
                      0.2 * rng.standard_normal(robot.nv))
    return qp.dynamics(q, 0.5 * rng.standard_normal(robot.nv))


def residual(rows, x):
    """Σ_b C_b x_b − d: zero for an equality met, ≤ 0 for inequalities met."""
    return sum(matrix @ x[block] for block, matrix in rows.blocks.items()) - rows.bound


# ---- equalities ----------------------------------------------------------------------------

def test_the_equations_of_motion_are_the_inverse_dynamics(robot, state):
    """For any q̈, w_e and τ, the rows' residual M q̈ + h − J_cᵀ w_e − Sᵀ τ is RNEA's
    generalised force less the wrenches' and the motors' (the base rows get no motor)."""
    rng = np.random.default_rng(3)
    qdd, wrench = rng.standard_normal(robot.nv), rng.standard_normal(6 * len(SOLES))
    tau = rng.standard_normal(robot.na)
    contact = np.vstack([state.frames[s].jacobian_local for s in SOLES])
    expected = (pin.rnea(robot.model, robot.data, state.q, state.v, qdd) - contact.T @ wrench
                - np.r_[np.zeros(6), tau])
    rows = constraints.equations_of_motion(state, SOLES, robot.na)
    actual = residual(rows, {"qdd": qdd, "wrench": wrench, "tau": tau})
    np.testing.assert_allclose(actual, expected, atol=1e-9 * np.abs(expected).max())


def test_rigid_contacts_hold_the_soles_twist_at_its_damped_rate(robot, state):
    """J_c q̈ + J̇_c v = −K_c J_c v: the rows' q̈ makes each sole's body twist change at that rate
    (the change computed by finite differences along v, plus J_c q̈)."""
    damping = 5.0
    rows = constraints.rigid_contacts(state, SOLES, damping)
    jacobian = rows.blocks["qdd"]
    qdd = np.linalg.lstsq(jacobian, rows.bound, rcond=None)[0]
    step = 1e-6

    def twist(sign):
        q = pin.integrate(robot.model, state.q, sign * step * state.v)
        pin.computeJointJacobians(robot.model, robot.data, q)
        pin.updateFramePlacements(robot.model, robot.data)
        return np.concatenate([pin.getFrameJacobian(robot.model, robot.data,
                                                    robot.frame_id(s), pin.LOCAL) @ state.v
                               for s in SOLES])
    rate = (twist(1) - twist(-1)) / (2 * step) + jacobian @ qdd
    np.testing.assert_allclose(rate, -damping * (jacobian @ state.v), atol=1e-6)


# ---- inequalities --------------------------------------------------------------------------

def test_the_friction_pyramid_holds_the_cone_and_touches_it_on_the_axes():
    mu, f_min, fz = 0.5, 5.0, 100.0
    rows = constraints.friction_cones(1, mu, f_min)

    def allowed(force):
        return bool(np.all(residual(rows, {"wrench": np.r_[force, 0, 0, 0]}) <= 1e-12))

    for angle in np.linspace(0.0, 2 * np.pi, 16, endpoint=False):   # the cone's rim: inside
        assert allowed([mu * fz * np.cos(angle), mu * fz * np.sin(angle), fz])
    for direction in ([1, 0], [-1, 0], [0, 1], [0, -1]):          # on the axes: the rim is a face
        assert not allowed([*(1.001 * mu * fz * np.array(direction)), fz])
    assert allowed([0.99 * mu * fz, 0.99 * mu * fz, fz])            # the corner: up to √2 μ f_z
    assert allowed([0.0, 0.0, f_min]) and not allowed([0.0, 0.0, 0.99 * f_min])


def test_the_sole_cop_rows_are_the_sole_s_rectangle(robot):
    corners = robot.sole_corners[SOLES[0]]
    (x_lo, y_lo), (x_hi, y_hi) = corners[:, :2].min(axis=0), corners[:, :2].max(axis=0)
    rows = constraints.sole_cop_limits([corners])
    fz = 150.0

    def allowed(cop_x, cop_y):
        # a wrench at the sole's origin whose CoP is (cop_x, cop_y): m_x = y f_z, m_y = −x f_z
        wrench = np.array([3.0, -2.0, fz, cop_y * fz, -cop_x * fz, 0.4])
        return bool(np.all(residual(rows, {"wrench": wrench}) <= 1e-9))

    for x in np.linspace(x_lo, x_hi, 5):
        for y in np.linspace(y_lo, y_hi, 5):
            assert allowed(x, y)
    margin = 1e-3
    assert not allowed(x_hi + margin, 0.5 * (y_lo + y_hi))
    assert not allowed(x_lo - margin, 0.5 * (y_lo + y_hi))
    assert not allowed(0.5 * (x_lo + x_hi), y_hi + margin)
    assert not allowed(0.5 * (x_lo + x_hi), y_lo - margin)


def test_the_torque_rows_are_the_effort_limits(robot):
    rows = constraints.torque_limits(robot.effort_limit)
    for sign in (1.0, -1.0):
        assert np.all(residual(rows, {"tau": sign * robot.effort_limit}) <= 0.0)
        for k in (0, robot.na - 1):
            tau = np.zeros(robot.na)
            tau[k] = sign * 1.001 * robot.effort_limit[k]
            assert np.count_nonzero(residual(rows, {"tau": tau}) > 0.0) == 1


def test_a_joint_at_its_acceleration_bound_ends_the_horizon_at_its_limit(robot, state):
    horizon = 0.05
    n = robot.na
    rows = constraints.joint_limits(state, robot.position_lower, robot.position_upper, horizon)
    selection = rows.blocks["qdd"][:n]
    upper, lower = rows.bound[:n], -rows.bound[n:]
    q, v = state.q[-n:], state.v[-n:]
    for bound, limit in ((upper, robot.position_upper), (lower, robot.position_lower)):
        np.testing.assert_allclose(q + v * horizon + bound * horizon**2 / 2, limit, atol=1e-12)
    assert np.all(upper > lower)                                    # never empty
    qdd = np.zeros(robot.nv)
    qdd[6:] = 0.5 * (upper + lower)
    assert np.all(residual(rows, {"qdd": qdd}) <= 0.0)
    np.testing.assert_array_equal(selection[:, 6:], np.eye(n))


# ---- the controller's list ------------------------------------------------------------------

def test_the_controller_solves_with_the_constraints_it_is_given(robot, qp, state):
    """By default a standing robot's six families (the sole CoP rows with ``cop_limits``); a list
    given instead is what the QP holds, row for row."""
    names = [c.name for c in standing_constraints(robot, ControllerSettings(cop_limits=False))]
    assert names == ["dynamics", "rigid_contacts", "joint_limits", "friction", "torque_limits"]
    assert [c.name for c in qp.constraints] == [*names, "sole_cop"]
    chosen = [constraints.EquationsOfMotion(SOLES, robot.na),
              constraints.FrictionCones(len(SOLES), 0.3)]
    custom = WholeBodyQP(robot, [], constraints=chosen)
    _, rows = custom.terms(state, 0.0)
    assert [row.name for row in rows] == ["dynamics", "friction"]
    np.testing.assert_array_equal(rows[1].blocks["wrench"],
                                  constraints.friction_cones(len(SOLES), 0.3).blocks["wrench"])
