"""The decision variable 𝕏 = [q̈ᵀ, w_eᵀ, τᵀ]ᵀ of eq. 4, and where each of its parts sits."""

from __future__ import annotations

from dataclasses import dataclass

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
