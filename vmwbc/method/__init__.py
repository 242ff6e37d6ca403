"""The method of the paper: a trajectory's Gaussian-process variance and the task weights it gives.

Data flow: a trajectory through timed waypoints (:mod:`~vmwbc.method.trajectory`, §II-B) → its
variance between the waypoints (:mod:`~vmwbc.method.variance`, eqs. 7–13), or that of
demonstrations read from a file (:mod:`~vmwbc.method.demonstrations`, §II-B) → the diagonal task
weights (:mod:`~vmwbc.method.weights`, eqs. 5–6).
"""

from vmwbc.exports import lazy_exports

_MODULES = {
    "demonstrations": ["Demonstrations", "read_demonstrations"],
    "trajectory": ["TrajectorySample", "WaypointTrajectory"],
    "variance": ["demonstration_variance", "squared_exponential", "waypoint_variance"],
    "weights": ["VarianceWeights", "variance_to_weights"],
}
__getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__ = sorted(name for names in _MODULES.values() for name in names)
