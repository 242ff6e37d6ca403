"""Saved recordings in a notebook: live Rerun viewers, side by side, and a picture that stays.

**Where the viewer comes from.** ``rerun_notebook`` loads its widget (``widget.js``, 0.5 MB) and
the viewer itself (``re_viewer_bg.wasm``, 67 MB) from Rerun's web site unless the environment
variable ``RERUN_NOTEBOOK_ASSET`` says otherwise when ``rerun_notebook`` is first imported.
``import vmwbc`` sets it, if it is not set already
(:data:`vmwbc.notebook_assets.NOTEBOOK_ASSET_VARIABLE`), to
the files installed with it (``rerun_notebook/static/``), served from one of two places:

- by the Jupyter server that started the kernel, if vmwbc's server extension
  (``vmwbc_jupyter``) runs there: it serves them under the server's base URL and login, and
  gives their address in :data:`vmwbc.notebook_assets.SERVED_VIEWER_VARIABLE`. The widget then
  imports them
  from that path on the notebook page's own address (:func:`_served_viewer_class`), so a
  browser on another machine (a JupyterHub) gets them from where it gets the notebook;
- otherwise (``serve-local``) by a small HTTP server on ``localhost``, started in the kernel,
  which only a browser on the kernel's machine reaches.

Nothing comes from the network, and the notebook stores only a reference to the widget, never
the viewer. (``inline`` would put the whole 67 MB viewer inside every widget: a kernel of about
400 MB and notebooks that JupyterLab struggles to reopen.)

**What stays in a saved notebook.** A live viewer exists only while the kernel runs: a saved
notebook, its HTML or a repository's web page show nothing in its place. :func:`show_recordings`
therefore also shows a picture of the recordings (:func:`~vmwbc.views.snapshot.recording_figure`)
and the command that opens them in a browser.
"""

from __future__ import annotations

import contextlib
import functools
import io
import json
import os
from collections.abc import Mapping
from pathlib import Path
from urllib.parse import urlsplit

import ipywidgets
import matplotlib.pyplot as plt
import rerun as rr
import rerun.blueprint as rrb
import rerun.chunk
from IPython.display import Image, Markdown, display

from vmwbc.errors import VmwbcInputError
from vmwbc.notebook_assets import NOTEBOOK_ASSET_VARIABLE, SERVED_VIEWER_VARIABLE
from vmwbc.views.snapshot import recording_figure

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
"""The output type of a live widget (kept by a running notebook only)."""
HOSTED_ASSETS = "https://app.rerun.io/"
"""Where ``rerun_notebook`` loads the viewer from when nothing else is set (needs the network)."""


def _viewer_class() -> type:
    """``rerun_notebook.Viewer``, imported quietly (its asset server prints its port)."""
    with contextlib.redirect_stdout(io.StringIO()):
        import rerun_notebook
    if rerun_notebook.ASSET_ENV.startswith(HOSTED_ASSETS):
        raise VmwbcInputError(
            "rerun_notebook was imported before vmwbc, with its default: the viewer would be "
            f"loaded from {HOSTED_ASSETS}. Restart the kernel and import vmwbc first, or set "
            f"{NOTEBOOK_ASSET_VARIABLE}=serve-local before anything imports rerun_notebook")
    if rerun_notebook.ASSET_ENV == os.environ.get(SERVED_VIEWER_VARIABLE):
        return _served_viewer_class(rerun_notebook.Viewer, urlsplit(rerun_notebook.ASSET_ENV).path)
    return rerun_notebook.Viewer


@functools.cache
def _served_viewer_class(viewer: type, path: str) -> type:
    """``viewer``, loading its widget from ``path`` on the server of the notebook's page.

    The address the Jupyter server gives is its own (``http://127.0.0.1:8888/user/…``); the
    browser may reach it under another (a JupyterHub's proxy), so the widget is imported from
    the same path at the page's origin, by a two-line module that anywidget gets as source. It
    passes the widget's ``default`` export on by name (``export *`` would leave it out, and
    anywidget reads only that one).
    """
    loader = (f"const widget = await import(new URL({json.dumps(path)}, document.baseURI));\n"
              "export default widget.default;\n")
    return type("ServedViewer", (viewer,), {"_esm": loader})


def notebook_viewer(path: Path, width: int | str = "auto", height: int | str = 640,
                    layout: rrb.Blueprint | None = None) -> object:
    """A Rerun viewer widget showing the saved recording ``path`` in a Jupyter notebook.

    The file is sent to the viewer through the notebook's connection. Display the returned
    widget by leaving it last in a cell; :func:`show_recordings` also leaves a picture of it.

    Args:
        path: a ``.rrd`` file (by :func:`~vmwbc.views.sinks.file_recording`).
        width: pixels, or ``"auto"`` for the cell's width.
        height: pixels, or ``"auto"`` for 16:9 of the width.
        layout: a blueprint to show the recording with instead of its own, in this viewer
            only.
    """
    path = Path(path)
    if not path.is_file():
        raise VmwbcInputError(f"notebook_viewer: got {str(path)!r}, expected a saved .rrd file")
    viewer = _viewer_class()(width=width, height=height)
    # queued until the widget is ready
    viewer.send_rrd(path.read_bytes() if layout is None else _with_layout(path, layout))
    return viewer


def _with_layout(path: Path, layout: rrb.Blueprint) -> bytes:
    """The recording saved at ``path`` without its own blueprint, then ``layout``: one stream.

    The viewer decodes each message it is sent in a task of its own, the tasks taking turns:
    sent as two messages, the recording's own blueprint could be read after ``layout`` and
    replace it. In one stream, with the recording's own left out, ``layout`` is the only one.
    """
    reader = rerun.chunk.RrdReader(path)
    entries = reader.recordings()
    if len(entries) != 1:
        raise VmwbcInputError(f"notebook_viewer: {str(path)!r} holds {len(entries)} "
                              "recordings, expected one")
    (entry,) = entries
    stream = rr.RecordingStream(entry.application_id, recording_id=entry.recording_id,
                                send_properties=False)  # its own properties are in its chunks
    memory = stream.memory_recording()
    stream.send_chunks(reader.store(store=entry))
    stream.send_blueprint(layout)
    stream.flush()
    return memory.drain_as_bytes()


def narrow_blueprint() -> rrb.Blueprint:
    """A layout for half a notebook's width: the 3D scene above, the time series in tabs below."""
    def series(name: str, origin: str) -> rrb.TimeSeriesView:
        return rrb.TimeSeriesView(name=name, origin=origin,
                                  plot_legend=rrb.PlotLegend(corner="RightTop", visible=True))

    scene = rrb.Spatial3DView(name="iCub", origin="/",
                              contents=["+ /**", "- /plots/**", "- /events/**"])
    plots = rrb.Tabs(series("Task weights", "/plots/weights"),
                     series("Distance to goal (m)", "/plots/distance_to_goal"),
                     series("Task errors (m)", "/plots/errors"),
                     series("Left arm DoF (rad)", "/plots/joints"),
                     series("CoP (m)", "/plots/cop"),
                     rrb.TextLogView(name="Events", origin="/events"))
    return rrb.Blueprint(rrb.Vertical(scene, plots, row_shares=[3, 2]), collapse_panels=True)


def live_viewers(recordings: Mapping[str, Path], height: int = 640) -> ipywidgets.Widget:
    """One live viewer per recording, side by side, each under its title.

    With more than one recording each viewer gets :func:`narrow_blueprint`; a single recording
    keeps its own layout at the cell's full width.
    """
    layout = narrow_blueprint() if len(recordings) > 1 else None
    columns = [ipywidgets.VBox([ipywidgets.HTML(f"<b>{title}</b>: {Path(path).name}"),
                                notebook_viewer(path, height=height, layout=layout)],
                               layout=ipywidgets.Layout(flex="1 1 0", min_width="0"))
               for title, path in recordings.items()]
    return ipywidgets.HBox(columns, layout=ipywidgets.Layout(width="100%"))


def show_recordings(recordings: Mapping[str, Path] | Path, height: int = 640) -> None:
    """Show saved recordings: live viewers side by side, then a picture of them that stays.

    The live viewers run only while the notebook's kernel does; the picture
    (:func:`~vmwbc.views.snapshot.recording_figure`) and the line under it, saying how to open
    each file in a browser, stay in the saved notebook and its HTML.

    Args:
        recordings: a title (``"static"``, ``"variable"``) → a saved ``.rrd`` file, or one file.
        height: the live viewers' height, pixels.
    """
    if isinstance(recordings, str | Path):
        recordings = {Path(recordings).stem: Path(recordings)}
    missing = [str(path) for path in recordings.values() if not Path(path).is_file()]
    if missing:
        raise VmwbcInputError(f"show_recordings: got {missing}, expected saved .rrd files")
    viewers = live_viewers(recordings, height=height)
    display({WIDGET_VIEW: {
        "model_id": viewers.model_id, "version_major": 2, "version_minor": 0},
        "text/plain": "Live Rerun viewers (shown while the notebook runs)"}, raw=True)
    figure = recording_figure(recordings)
    png = io.BytesIO()
    figure.savefig(png, format="png", dpi=80)
    plt.close(figure)
    display(Image(data=png.getvalue(), format="png"))
    commands = "\n".join(f"rerun --serve-web --bind 127.0.0.1 {path}"
                         for path in recordings.values())
    one = len(recordings) == 1
    display(Markdown(
        f"Above, the live {'viewer' if one else 'viewers'} (while the notebook runs) and a "
        f"picture of the same {'recording' if one else 'recordings'}, which stays when the "
        "notebook is saved. To replay a recording outside "
        "Jupyter, run this in the notebook's folder (`rerun` is installed beside vmwbc) and "
        "open the address it prints in a browser on this machine:\n\n"
        f"```bash\n{commands}\n```"))
