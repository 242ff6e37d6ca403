"""vmwbc: Variance Modulated Task Prioritization in Whole-Body Control, as a teaching package.

Lober, Padois and Sigaud (2015) weight each task of a whole-body QP by the variance of its
trajectory: where a trajectory may vary, its task gives way to the others. The modules follow
the data flow of the method, one idea each:

- :mod:`vmwbc.variance`: the Gaussian-process variance of a trajectory (eqs. 7–13);
- :mod:`vmwbc.weights`: variance to diagonal task weights (eqs. 5–6);
- :mod:`vmwbc.trajectory`: smooth trajectories through timed waypoints (§II-B);
- :mod:`vmwbc.robot` and :mod:`vmwbc.simulation`: the iCub model and its PyBullet twin (§III).
"""

from vmwbc.errors import VmwbcInputError

__all__ = ["VmwbcInputError"]
