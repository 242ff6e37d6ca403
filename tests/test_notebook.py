"""vmwbc.views.notebook and .snapshot: the viewer from the installed files, a picture that stays."""

from __future__ import annotations

import ast
import os
import re
import shutil
import subprocess
import sys
import urllib.request
from pathlib import Path
from urllib.parse import urlsplit

import numpy as np
import pytest
from IPython.display import Image, Markdown
from owned_processes import BIN, free_port, owned, wait_for_port

import vmwbc_jupyter
from vmwbc.errors import VmwbcInputError
from vmwbc.runs.runner import RunResult, run_scenario
from vmwbc.runs.scenario import load_scenario
from vmwbc.views import notebook
from vmwbc.views.recorder import Recorder
from vmwbc.views.sinks import file_recording
from vmwbc.views.snapshot import read_hand_tracks, recording_figure

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, RunResult]:
    path = tmp_path_factory.mktemp("notebook") / "run.rrd"
    result = run_scenario(load_scenario("workspace_violation"), "variable", duration=0.5,
                          observers=[Recorder(file_recording(path), chunk_steps=40)])
    return path, result


def in_fresh_python(code: str, **environment: str) -> subprocess.CompletedProcess:
    """Run ``code`` in a new interpreter, without ``RERUN_NOTEBOOK_ASSET`` nor the Jupyter
    server's address for the viewer unless given."""
    base = {key: value for key, value in os.environ.items()
            if key not in ("RERUN_NOTEBOOK_ASSET", "VMWBC_JUPYTER_VIEWER_URL")}
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300, env=base | environment)


def test_the_viewer_is_served_from_the_installed_files_unless_the_user_says_otherwise() -> None:
    code = ("import os, vmwbc, rerun_notebook\n"
            "print(os.environ['RERUN_NOTEBOOK_ASSET'], rerun_notebook.ESM_MOD)")
    served = in_fresh_python(code)
    assert served.returncode == 0, served.stderr
    setting, module = served.stdout.split()[-2:]
    assert setting == "serve-local"
    assert module.startswith("http://localhost:") and module.endswith("/widget.js")
    chosen = in_fresh_python("import os, vmwbc; "
                             "print(os.environ['RERUN_NOTEBOOK_ASSET'])",
                             RERUN_NOTEBOOK_ASSET="https://example.invalid/widget.js")
    assert chosen.stdout.split() == ["https://example.invalid/widget.js"]


def test_a_kernel_of_a_jupyter_server_with_the_extension_loads_the_viewer_from_its_page() -> None:
    served = "http://127.0.0.1:8888/user/ada/vmwbc/rerun/0.41.0/widget.js"
    done = in_fresh_python(
        "from vmwbc.views.notebook import _viewer_class\nimport rerun_notebook\n"
        "print(repr(rerun_notebook.ESM_MOD))\nprint(repr(_viewer_class()._esm))",
        VMWBC_JUPYTER_VIEWER_URL=served)
    assert done.returncode == 0, done.stderr
    module, loader = map(ast.literal_eval, done.stdout.splitlines()[-2:])
    assert module == served  # no server of the kernel's own on localhost
    assert 'import(new URL("/user/ada/vmwbc/rerun/0.41.0/widget.js", document.baseURI))' in loader
    assert "export default widget.default;" in loader
    assert len(loader) < 200  # a reference to the viewer, not the viewer


def test_the_extension_and_the_kernel_name_the_same_variable() -> None:
    """The server extension cannot import vmwbc (a heavy import in the server's process), so it
    spells the variable it sets for its kernels itself: the one ``import vmwbc`` reads."""
    import vmwbc

    assert vmwbc_jupyter.VIEWER_URL_VARIABLE == vmwbc.SERVED_VIEWER_VARIABLE


def test_the_server_extension_serves_the_viewer_to_a_logged_in_browser_only(
        tmp_path: Path) -> None:
    config = tmp_path / "config" / "jupyter_server_config.d"
    config.mkdir(parents=True)
    shutil.copy(ROOT / "jupyter-config" / "jupyter_server_config.d" / "vmwbc.json", config)
    port = free_port()
    environment = {**os.environ, "JUPYTER_CONFIG_DIR": str(tmp_path / "config"),
                   "JUPYTER_RUNTIME_DIR": str(tmp_path / "runtime"), "CI": "1"}
    with owned([str(BIN / "jupyter"), "server", "--no-browser", "--allow-root", "--ip",
                "127.0.0.1", f"--port={port}", "--IdentityProvider.token=secret",
                "--ServerApp.base_url=/user/ada/", f"--ServerApp.root_dir={tmp_path}"],
               env=environment) as server:
        wait_for_port(port, server)
        folder = f"http://127.0.0.1:{port}/user/ada/vmwbc/rerun/{vmwbc_jupyter.VERSION}/"
        with urllib.request.urlopen(folder + "widget.js", timeout=60) as anonymous:
            assert urlsplit(anonymous.url).path == "/user/ada/login"  # sent to log in
        for name, kind in (("widget.js", "javascript"), ("re_viewer_bg.wasm", "application/wasm")):
            request = urllib.request.Request(folder + name,
                                             headers={"Authorization": "token secret"})
            with urllib.request.urlopen(request, timeout=60) as response:
                assert kind in response.headers["Content-Type"]
                assert response.read() == (vmwbc_jupyter.STATIC / name).read_bytes()


def test_a_viewer_imported_before_vmwbc_is_refused_with_the_remedy(recorded: tuple) -> None:
    done = in_fresh_python(
        "import rerun_notebook\nfrom vmwbc.views.notebook import notebook_viewer\n"
        f"notebook_viewer({str(recorded[0])!r})")
    assert done.returncode != 0
    assert "Restart the kernel and import vmwbc first" in done.stderr


def views(reader, blueprint) -> int:
    """How many views a blueprint store of a recording file lays out."""
    return len(re.findall(r"^/view/[0-9a-f-]+ rows", reader.store(store=blueprint).summary(),
                          flags=re.MULTILINE))


def test_notebook_viewer_sends_one_stream_whose_only_blueprint_is_the_layout(
        recorded: tuple, tmp_path: Path) -> None:
    import rerun.chunk
    from rerun_notebook import Viewer

    viewer = notebook.notebook_viewer(recorded[0], width=800, height=450)
    assert isinstance(viewer, Viewer)
    (_, (sent,)), = viewer._event_queue
    assert bytes(sent) == recorded[0].read_bytes()  # its own layout: the file as it is
    narrow = notebook.notebook_viewer(recorded[0], layout=notebook.narrow_blueprint())
    (_, (sent,)), = narrow._event_queue  # one message: the viewer reads it in order
    (tmp_path / "sent.rrd").write_bytes(bytes(sent))
    original, received = (rerun.chunk.RrdReader(path)
                          for path in (recorded[0], tmp_path / "sent.rrd"))
    assert received.recordings() == original.recordings()  # the same recording, same ids
    assert (received.store(store=received.recordings()[0]).summary()
            == original.store(store=original.recordings()[0]).summary())
    (layout,) = received.blueprints()  # the recording's own left out
    assert layout.recording_id != original.blueprints()[0].recording_id
    assert views(received, layout) == 7  # the narrow layout's, not the recording's 12
    assert views(original, original.blueprints()[0]) == 12
    with pytest.raises(VmwbcInputError, match=r"expected a saved \.rrd file"):
        notebook.notebook_viewer(tmp_path / "missing.rrd")


def test_the_picture_is_read_back_from_the_recording(recorded: tuple[Path, RunResult]) -> None:
    path, result = recorded
    tracks = read_hand_tracks(path)
    assert set(tracks) == set(result.samples[0].hands)
    for name, track in tracks.items():
        positions = np.array([sample.hands[name].position for sample in result.samples])
        weights = np.array([sample.hands[name].weights for sample in result.samples])
        np.testing.assert_allclose(track.positions, positions, atol=1e-6)  # float32 in Rerun
        for k, axis in enumerate("xyz"):
            np.testing.assert_allclose(track.weights[axis], weights[:, k], atol=1e-12)
        np.testing.assert_allclose(track.times, [sample.t for sample in result.samples],
                                   atol=1e-9)
        assert track.goal is not None and len(track.waypoints) >= 2 and len(track.path) > 2
    figure = recording_figure({"static": path, "variable": path})
    assert len(figure.axes) == 4


def test_show_recordings_leaves_the_viewers_a_picture_and_the_command(
        recorded: tuple, monkeypatch: pytest.MonkeyPatch) -> None:
    shown: list[object] = []
    monkeypatch.setattr(notebook, "display", lambda item, **_: shown.append(item))
    notebook.show_recordings({"static": recorded[0], "variable": recorded[0]})
    bundle, picture, how = shown
    assert notebook.WIDGET_VIEW in bundle
    assert isinstance(picture, Image) and picture.data[:4] == b"\x89PNG"
    assert isinstance(how, Markdown)
    assert f"rerun --serve-web --bind 127.0.0.1 {recorded[0]}" in how.data
    with pytest.raises(VmwbcInputError, match=r"expected saved \.rrd files"):
        notebook.show_recordings(Path("missing.rrd"))
