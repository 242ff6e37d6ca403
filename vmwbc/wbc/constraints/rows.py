r"""What a constraint gives the QP of eq. 4: rows over the blocks of 𝕏, and the protocol."""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np

from vmwbc.model.dynamics import DynamicsState


class ConstraintRows(NamedTuple):
    r"""Rows :math:`\sum_b C_b \mathbb{X}_b = d` (``equality``) or :math:`\preceq d`, blocks b."""

    name: str
    blocks: dict[str, np.ndarray]
    bound: np.ndarray
    equality: bool


class Constraint(Protocol):
    """What the controller needs of a constraint: a name, and its rows at a state.

    The rows' number and blocks must stay the same for the whole run: the QP is built once.
    """

    name: str

    def rows(self, state: DynamicsState) -> ConstraintRows:
        """The constraint's rows at ``state``."""
