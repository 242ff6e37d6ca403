"""vmwbc: Variance Modulated Task Prioritization in Whole-Body Control, as a teaching package.

Lober, Padois and Sigaud (2015) weight each task of a whole-body QP by the variance of its
trajectory: where a trajectory may vary, its task gives way to the others. The subpackages
follow the method's data flow, each importing only those before it:

- :mod:`vmwbc.method`: trajectories (§II-B) → their GP variance (eqs. 7–13) → weights (eqs. 5–6);
- :mod:`vmwbc.model`: the iCub's URDF, its Pinocchio model and dynamics (§III);
- :mod:`vmwbc.sim`: the iCub in PyBullet under torque control;
- :mod:`vmwbc.wbc`: tasks (eqs. 2–3), constraints and the weighted QP (eq. 4);
- :mod:`vmwbc.runs`: scenario files, runs, their metrics and the claims of §IV;
- :mod:`vmwbc.views`: Rerun recordings and the paper's figures;
- :mod:`vmwbc.studies`: the reproduction and the studies made of many runs;
- :mod:`vmwbc.course`: the graders of the course's exercises.

Every public name of the subpackages is also a name of this package (``from vmwbc import
run_scenario, load_scenario``), imported when first used.
"""

from vmwbc.notebook_assets import NOTEBOOK_ASSET_VARIABLE as NOTEBOOK_ASSET_VARIABLE
from vmwbc.notebook_assets import SERVED_VIEWER_VARIABLE as SERVED_VIEWER_VARIABLE
from vmwbc.notebook_assets import choose_notebook_assets

choose_notebook_assets()  # before anything imports rerun_notebook

from vmwbc.numerics import pin_numerics  # noqa: E402

pin_numerics()  # before anything imports NumPy

from vmwbc import method, model, runs, sim, studies, views, wbc  # noqa: E402
from vmwbc.errors import VmwbcInputError as VmwbcInputError  # noqa: E402
from vmwbc.exports import lazy_exports  # noqa: E402
from vmwbc.files import OutputError as OutputError  # noqa: E402

_MODULES = {package.__name__.removeprefix("vmwbc."): tuple(package.__all__)
            for package in (method, model, sim, wbc, runs, views, studies)}
__getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__ = sorted(["OutputError", "VmwbcInputError",
                  *(name for names in _MODULES.values() for name in names)])
