"""The robot model: the iCub's URDF made fit for both tools, its Pinocchio model, its dynamics.

:mod:`~vmwbc.model.urdf` cleans and caches the URDF, :mod:`~vmwbc.model.robot` builds the model
with the paper's frames, :mod:`~vmwbc.model.dynamics` computes M, h and the frame Jacobians at a
state (eq. 4), and :mod:`~vmwbc.model.support` the polygon of support of the feet.
"""

from vmwbc.exports import lazy_exports

_MODULES = {
    "dynamics": ["DynamicsState", "FrameKinematics", "compute_dynamics"],
    "robot": ["Robot", "load_posture", "load_robot"],
    "support": ["convex_hull", "polygon_margin", "support_polygon"],
}
__getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__ = sorted(name for names in _MODULES.values() for name in names)
