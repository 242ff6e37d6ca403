"""What every solution of the whole-body QP must satisfy, soft or strict: shared by the tests."""

import numpy as np


def assert_satisfies_the_constraints(qp, robot, step, tolerance=1e-9):
    """The equations of motion (to 1e-6 of ‖h‖), the friction cones and the torque limits (to
    ``tolerance``, N or N·m) hold at ``step``'s solution; ``qp`` is the controller that solved it
    (its soles and settings)."""
    state, solution = step.state, step.solution
    mu = qp.settings.friction
    contact_jacobian = np.vstack([state.frames[s].jacobian_local for s in qp.soles])
    residual = (state.mass_matrix @ solution.qdd + state.nonlinear_effects
                - np.concatenate([np.zeros(6), solution.tau])
                - contact_jacobian.T @ solution.wrench)
    assert np.abs(residual).max() <= 1e-6 * np.linalg.norm(state.nonlinear_effects)
    for force in solution.wrench.reshape(-1, 6)[:, :3]:
        assert force[2] >= qp.settings.min_normal_force - tolerance
        assert abs(force[0]) <= mu * force[2] + tolerance
        assert abs(force[1]) <= mu * force[2] + tolerance
    assert np.all(np.abs(solution.tau) <= robot.effort_limit + tolerance)
