r"""The equations of motion as equality rows of eq. 4: the dynamics every solution obeys."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.constraints.rows import ConstraintRows
from vmwbc.wbc.layout import joint_selection


def equations_of_motion(
    state: DynamicsState, soles: tuple[str, ...], n_joints: int
) -> ConstraintRows:
    r"""The equations of motion :math:`M\ddot q + h = S^T\tau + J_c^T w_e`.

    As rows: :math:`M\ddot q - J_c^T w_e - S^T\tau = -h`.
    :math:`J_c` stacks the soles' Jacobians in their own frames, matching their local wrenches;
    :math:`S = [0_{n_a \times 6}\; I]` selects the actuated joints.
    """
    contact_jacobian = np.vstack([state.frames[s].jacobian_local for s in soles])
    selection = joint_selection(state.v.size, n_joints)
    return ConstraintRows(
        "dynamics",
        {"qdd": state.mass_matrix, "wrench": -contact_jacobian.T, "tau": -selection.T},
        -state.nonlinear_effects,
        equality=True,
    )


@dataclass(frozen=True)
class EquationsOfMotion:
    """:func:`equations_of_motion` for the soles in contact and the actuated joints."""

    soles: tuple[str, ...]
    n_joints: int
    name: str = "dynamics"

    def rows(self, state: DynamicsState) -> ConstraintRows:
        """The rows at ``state`` (M, h and the soles' Jacobians are the state's)."""
        return equations_of_motion(state, self.soles, self.n_joints)
