"""The whole-body controller: the weighted QP of eq. 4 over 𝕏 = [q̈, w_e, τ].

:mod:`~vmwbc.wbc.layout` names the blocks of 𝕏, :mod:`~vmwbc.wbc.tasks` gives each task's
weighted term (eqs. 2–3), :mod:`~vmwbc.wbc.constraints` the rows of the dynamics, contacts and
limits, :mod:`~vmwbc.wbc.controller` writes the problem in cvxpy and solves it, through
:mod:`~vmwbc.wbc.dense_qp` (the same QP as dense matrices, τ eliminated) by default.

Strict priorities instead of weights: :mod:`~vmwbc.wbc.hierarchy` gives the levels as data,
:mod:`~vmwbc.wbc.cascade` solves them as a cascade of cvxpy QPs (the reference) through
:mod:`~vmwbc.wbc.dense_hierarchy` (the same cascade as dense QPs) by default
(docs/conventions.md: strict priorities).
"""

from vmwbc.exports import lazy_exports

_MODULES = {
    "tasks": ["CoPTask", "HandPositionTask", "PostureTask", "Regularization", "Task", "TaskTerm",
              "UprightTask", "WaistHeightTask"],
    "controller": ["ControllerSettings", "QPSolution", "WholeBodyQP"],
    "cascade": ["StrictSolution", "StrictWholeBodyQP"],
    "hierarchy": ["Hierarchy", "Level", "default_hierarchy"],
    "layout": ["VariableLayout"],
}
__getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__ = sorted(name for names in _MODULES.values() for name in names)
