"""The Rerun notebook viewer's files, served by the Jupyter server itself.

``rerun_notebook``'s widget (``widget.js``) and viewer (``re_viewer_bg.wasm``) are installed
with it, in ``rerun_notebook/static/``. This Jupyter server extension serves that folder at
``{base_url}vmwbc/rerun/{version}/``: from the server that serves the notebook, under its own
address and behind its own login, so a browser on another machine (a JupyterHub, a remote
kernel) loads the viewer from where it loads the notebook. It tells the kernels it starts
where, in :data:`VIEWER_URL_VARIABLE`, which :mod:`vmwbc.views.notebook` reads. The extension is
enabled by the file ``jupyter_server_config.d/vmwbc.json`` that vmwbc installs.
"""

from __future__ import annotations

import importlib.metadata
import importlib.util
import os
from collections.abc import Awaitable
from pathlib import Path

from jupyter_server.base.handlers import JupyterHandler
from jupyter_server.serverapp import ServerApp
from jupyter_server.utils import url_path_join
from tornado import web

VIEWER_URL_VARIABLE = "VMWBC_JUPYTER_VIEWER_URL"
"""The address of the served ``widget.js``, as this server sees itself (its kernels' variable)."""
VERSION = importlib.metadata.version("rerun-notebook")
STATIC = Path(importlib.util.find_spec("rerun_notebook").origin).parent / "static"
"""``rerun_notebook``'s files (found, not imported: importing it may start its own server)."""
ROUTE = "vmwbc/rerun"
"""Where the files are served, under the server's base URL, then ``rerun_notebook``'s version."""


class ViewerFileHandler(JupyterHandler, web.StaticFileHandler):
    """``rerun_notebook/static/``'s files, to a browser logged in to this server.

    Unlike the server's handler of the user's files, it does not refuse a request without a
    ``Referer`` (a guard against other sites reading those files): the viewer's module is
    imported from anywidget's in-memory (``blob:``) module, which sends none, and these files
    are the same in every installation. They are cached for a year, since their address holds
    their version.
    """

    @web.authenticated
    def head(self, path: str) -> Awaitable[None]:
        return super().head(path)

    @web.authenticated
    def get(self, path: str, include_body: bool = True) -> Awaitable[None]:
        return super().get(path, include_body)

    def get_cache_time(self, path: str, modified: object, mime_type: str) -> int:
        return 365 * 24 * 3600


def _jupyter_server_extension_points() -> list[dict[str, str]]:
    return [{"module": "vmwbc_jupyter"}]


def _load_jupyter_server_extension(server: ServerApp) -> None:
    folder = url_path_join(server.base_url, ROUTE, VERSION)
    server.web_app.add_handlers(".*$", [(url_path_join(folder, "(.*)"), ViewerFileHandler,
                                         {"path": str(STATIC)})])
    os.environ[VIEWER_URL_VARIABLE] = url_path_join(server.connection_url, ROUTE,
                                                    VERSION, "widget.js")
    server.log.info("vmwbc: the Rerun viewer is served at %s", folder)
