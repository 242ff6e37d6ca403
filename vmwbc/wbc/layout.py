"""The decision variable 𝕏 = [q̈ᵀ, w_eᵀ, τᵀ]ᵀ of eq. 4, and where each of its parts sits."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

#: The blocks of 𝕏, in order: joint-space accelerations, external (contact) wrenches, torques.
BLOCKS = ("qdd", "wrench", "tau")


@dataclass(frozen=True)
class VariableLayout:
    """Sizes and offsets of the blocks of 𝕏 = [q̈, w_e, τ] (eq. 4).

    Attributes:
        nv: size of q̈ (the free-flyer's 6 plus one per joint).
        n_wrench: size of w_e (6 per foot in contact: force then moment, in the sole frame).
        na: size of τ (one per actuated joint).
    """

    nv: int
    n_wrench: int
    na: int

    @property
    def size(self) -> int:
        """The size of 𝕏."""
        return self.nv + self.n_wrench + self.na

    def block(self, name: str) -> slice:
        """Where block ``name`` ('qdd', 'wrench' or 'tau') sits in 𝕏."""
        sizes = {"qdd": self.nv, "wrench": self.n_wrench, "tau": self.na}
        start = 0
        for block in BLOCKS:
            if block == name:
                return slice(start, start + sizes[block])
            start += sizes[block]
        raise KeyError(name)

    def block_size(self, name: str) -> int:
        """The size of block ``name``."""
        block = self.block(name)
        return block.stop - block.start


@cache
def joint_selection(nv: int, n_joints: int) -> np.ndarray:
    """S = [0 I], the (n_joints, nv) matrix that picks the joint part out of q̈ (or v).

    The free-flyer's coordinates come first, the joints last. Built once per size and
    read-only, since the control loop asks for it at every step.
    """
    selection = np.hstack([np.zeros((n_joints, nv - n_joints)), np.eye(n_joints)])
    selection.flags.writeable = False
    return selection
