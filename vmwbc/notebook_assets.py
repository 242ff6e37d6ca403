"""Where the notebook viewer's files come from, chosen before anything imports ``rerun_notebook``.

``rerun_notebook`` reads :data:`NOTEBOOK_ASSET_VARIABLE` once, when it is first imported, to know
where its viewer's files come from. ``import vmwbc`` calls :func:`choose_notebook_assets` first,
so that they are the installed files, nothing from the network (see :mod:`vmwbc.views.notebook`).
"""

from __future__ import annotations

import os

#: The variable ``rerun_notebook`` reads for its viewer's files.
NOTEBOOK_ASSET_VARIABLE = "RERUN_NOTEBOOK_ASSET"
#: Set by vmwbc's Jupyter server extension (``vmwbc_jupyter``) for the kernels it starts: the
#: address of the viewer's ``widget.js`` on that server.
SERVED_VIEWER_VARIABLE = "VMWBC_JUPYTER_VIEWER_URL"


def choose_notebook_assets() -> None:
    """Unless :data:`NOTEBOOK_ASSET_VARIABLE` is set already: the files served by the Jupyter
    server that started this kernel if it says so in :data:`SERVED_VIEWER_VARIABLE`, else
    (``serve-local``) the installed files served from localhost."""
    os.environ.setdefault(NOTEBOOK_ASSET_VARIABLE,
                          os.environ.get(SERVED_VIEWER_VARIABLE, "serve-local"))
