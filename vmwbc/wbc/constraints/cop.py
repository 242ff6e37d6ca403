r"""Each sole's CoP inside the sole: inequality rows on the contact wrenches (optional)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vmwbc.model.dynamics import DynamicsState
from vmwbc.wbc.constraints.rows import ConstraintRows


def sole_cop_limits(sole_corners: list[np.ndarray]) -> ConstraintRows:
    r"""The CoP of each sole stays inside the sole's rectangle :math:`[x_-, x_+] \times [y_-, y_+]`.

    In the sole frame the CoP is :math:`(-m_y/f_z,\ m_x/f_z)`; with :math:`f_z > 0` the limits are
    linear: :math:`x_- f_z \le -m_y \le x_+ f_z` and :math:`y_- f_z \le m_x \le y_+ f_z`.
    """
    blocks = []
    for corners in sole_corners:
        (x_lo, y_lo), (x_hi, y_hi) = corners[:, :2].min(axis=0), corners[:, :2].max(axis=0)
        blocks.append(np.array([
            [0, 0, -x_hi, 0, -1.0, 0],  # -m_y <= x_+ f_z
            [0, 0, x_lo, 0, 1.0, 0],  # x_- f_z <= -m_y
            [0, 0, -y_hi, 1.0, 0, 0],  # m_x <= y_+ f_z
            [0, 0, y_lo, -1.0, 0, 0],  # y_- f_z <= m_x
        ]))
    n = 4 * len(blocks)
    wrench = np.zeros((n, 6 * len(blocks)))
    for i, block in enumerate(blocks):
        wrench[4 * i: 4 * i + 4, 6 * i: 6 * i + 6] = block
    return ConstraintRows("sole_cop", {"wrench": wrench}, np.zeros(n), equality=False)


@dataclass(frozen=True)
class SoleCoPLimits:
    """:func:`sole_cop_limits` for the soles' corners; the rows are the same at every state."""

    sole_corners: tuple[np.ndarray, ...]
    name: str = "sole_cop"
    _rows: ConstraintRows = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_rows", sole_cop_limits(list(self.sole_corners)))

    def rows(self, state: DynamicsState) -> ConstraintRows:
        """The rows (they do not depend on ``state``)."""
        return self._rows
