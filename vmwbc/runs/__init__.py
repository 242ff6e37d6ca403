"""Runs of the paper's scenarios: scenario files, the control loop, the metrics and the claims.

A scenario file (:mod:`~vmwbc.runs.scenario`) → its controller stack (:mod:`~vmwbc.runs.stack`)
→ a run with static or variable weights, or strict (:mod:`~vmwbc.runs.runner`, stepping
:mod:`~vmwbc.runs.control_loop`) → its metrics at every step (:mod:`~vmwbc.runs.monitor`) → the
claims of §IV checked on a static and a variable run (:mod:`~vmwbc.runs.claims`); strict and
weighted runs compared level by level (:mod:`~vmwbc.runs.level_errors`).
"""

from vmwbc.exports import lazy_exports

_MODULES = {
    "claims": ["check_claims", "results_table"],
    "runner": ["RunEvent", "RunResult", "RunSetup", "run_scenario"],
    "scenario": ["Scenario", "known_scenarios", "load_scenario"],
    "stack": ["ControllerStack", "Weighting", "balance_tasks", "build_stack", "hand_tasks"],
}
__getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__ = sorted(name for names in _MODULES.values() for name in names)
