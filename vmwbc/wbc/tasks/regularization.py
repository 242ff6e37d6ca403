"""The regularisation task T₀ of eq. 4: small penalties that make the QP strictly convex."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vmwbc.wbc.tasks.term import TaskTerm


@dataclass
class Regularization:
    r"""The regularisation task :math:`T_0` of eq. 4: small penalties on q̈, w_e and τ.

    .. math::  w_0 T_0 = \epsilon_{\ddot q}\lVert\ddot q\rVert^2 + \epsilon_w\lVert w_e\rVert^2
               + \epsilon_\tau\lVert\tau\rVert^2

    The other tasks constrain only some directions of 𝕏 (a hand task has 3 rows for 82
    unknowns), so their cost alone is flat along many directions and the QP has infinitely many
    minimisers. With every ε > 0 the cost's Hessian is positive definite: the problem is strictly
    convex and its minimiser unique. Each ε is orders of magnitude below the task weights
    (w_0 ≪ w_i), so it picks among the task-optimal solutions without changing them visibly.
    """

    qdd: float = 1e-7
    wrench: float = 1e-9
    tau: float = 1e-8
    name: str = "regularization"

    def terms(self, sizes: dict[str, int]) -> list[TaskTerm]:
        """One identity term per block of 𝕏."""
        weights = {"qdd": self.qdd, "wrench": self.wrench, "tau": self.tau}
        return [TaskTerm(block, np.eye(n), np.zeros(n), np.full(n, weights[block]))
                for block, n in sizes.items()]
