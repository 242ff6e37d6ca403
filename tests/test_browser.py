"""The Rerun viewer in a real browser, offline: served by ``rerun --serve-web``, and in JupyterLab.

Debian's Chromium (``/usr/bin/chromium``, installed by ``bootstrap.py test`` when missing) is
driven headless by Playwright from PyPI; no browser is downloaded. Every request to a host other
than this machine is blocked and written down. Each test waits until the viewer has drawn the
robot in its 3D view and the task weights in its plots, judged from the pixels of screenshots,
and saves its last screenshot in ``results/browser/`` (with the blocked requests and the load
times) for CI to keep. A recording without the robot is shown to fail that judgement.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from io import BytesIO
from pathlib import Path
from urllib.parse import urlparse

import numpy as np
import pytest
from PIL import Image
from playwright.sync_api import Browser, Locator, Page, Playwright, Route, sync_playwright
from playwright.sync_api import TimeoutError as PlaywrightTimeout
from rerun.chunk import RrdReader

from vmwbc import Recorder, file_recording, load_scenario, run_scenario
from vmwbc.views.recording import AXIS_COLORS

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "results" / "browser"
CHROMIUM = Path("/usr/bin/chromium")
BIN = Path(sys.executable).parent
LOCAL_HOSTS = {"127.0.0.1", "localhost"}
FLAGS = ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
         "--use-angle=swiftshader", "--disable-background-networking",
         "--disable-component-update", "--no-first-run"]
VIEWPORT = {"width": 1600, "height": 900}
LOAD_TIMEOUT_S = 150.0

UNAVAILABLE = os.environ.get("VMWBC_BROWSER_UNAVAILABLE")
"""Why ``bootstrap.py test`` could not install Chromium, if it could not (then the tests skip)."""

if not CHROMIUM.exists() and UNAVAILABLE:
    pytest.skip(f"no Chromium: {UNAVAILABLE}", allow_module_level=True)

pytestmark = pytest.mark.browser


# ---- what the viewer draws --------------------------------------------------------------------

ROBOT_RED = ((110, 200), (20, 90), (20, 90))
"""The iCub's dark red covers, shaded (RGB ranges): not a colour of the plots or of the tasks."""
CURVE_COLORS = np.array(list(AXIS_COLORS.values()))
"""The weights' colours per axis (a static run's curves lie on top of each other)."""


@dataclass(frozen=True)
class Region:
    """A part of a screenshot, as fractions of its width and height."""

    left: float
    top: float
    right: float
    bottom: float

    def of(self, image: np.ndarray) -> np.ndarray:
        height, width = image.shape[:2]
        return image[int(self.top * height):int(self.bottom * height),
                     int(self.left * width):int(self.right * width)]


def robot_pixels(image: np.ndarray) -> int:
    """How many pixels have the robot's red."""
    rgb = image[..., :3].astype(int)
    inside = np.ones(rgb.shape[:2], dtype=bool)
    for channel, (low, high) in enumerate(ROBOT_RED):
        inside &= (rgb[..., channel] >= low) & (rgb[..., channel] <= high)
    return int(inside.sum())


def weight_pixels(image: np.ndarray) -> int:
    """How many pixels are drawn in a weight curve's colour (within 30 per channel)."""
    rgb = image[..., None, :3].astype(int)
    distance = np.abs(rgb - CURVE_COLORS).max(axis=-1).min(axis=-1)
    return int((distance <= 30).sum())


def draws_the_run(image: np.ndarray, scene: Region, plots: Region) -> tuple[bool, str]:
    """Whether ``image`` shows the robot in ``scene`` and the weights' curves in ``plots``."""
    robot, weights = robot_pixels(scene.of(image)), weight_pixels(plots.of(image))
    return robot > 400 and weights > 150, f"{robot} robot pixels, {weights} weight-curve pixels"


# ---- the browser ------------------------------------------------------------------------------

Judge = Callable[[np.ndarray], tuple[bool, str]]
"""Says whether a screenshot shows what is awaited, and what it saw."""


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def start_server(command: list[str], **options: object) -> subprocess.Popen:
    """Start a server in a process group of its own (``rerun`` runs its binary as a child)."""
    return subprocess.Popen(command, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, **options)


def stop_server(server: subprocess.Popen) -> None:
    """End the server's whole process group, and wait for it."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(server.pid, signal.SIGTERM)
    server.wait(timeout=30)


def wait_for_port(port: int, process: subprocess.Popen, timeout_s: float = 60.0) -> None:
    """Wait until ``process`` listens on ``port`` of this machine."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        assert process.poll() is None, f"the server exited with code {process.returncode}"
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1.0).close()
            return
        except OSError:
            time.sleep(0.2)
    raise AssertionError(f"nothing listens on port {port} after {timeout_s:g} s")


def launch_chromium(playwright: Playwright) -> Browser:
    """Debian's Chromium, headless, with a software rasteriser and no background traffic."""
    return playwright.chromium.launch(executable_path=str(CHROMIUM), args=FLAGS, headless=True)


@dataclass
class OfflinePage:
    """A browser page whose requests may only go to this machine.

    Attributes:
        page: the Playwright page.
        blocked: every URL it asked for elsewhere (those requests were aborted).
        errors: the uncaught JavaScript errors of the page.
    """

    page: Page
    blocked: list[str]
    errors: list[str]


def offline_page(browser: Browser) -> OfflinePage:
    """A new page (in a new context) that blocks every request to another host."""
    context = browser.new_context(viewport=VIEWPORT)
    blocked: list[str] = []

    def only_local(route: Route) -> None:
        url = route.request.url
        parsed = urlparse(url)
        if parsed.scheme in ("data", "blob") or parsed.hostname in LOCAL_HOSTS:
            route.continue_()
        else:
            blocked.append(url)
            route.abort()

    context.route("**/*", only_local)
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    return OfflinePage(page, blocked, errors)


def screenshot(target: Page | Locator) -> np.ndarray:
    """A page's or an element's screenshot, as an RGB array."""
    return np.asarray(Image.open(BytesIO(target.screenshot(timeout=60_000))).convert("RGB"))


def wait_until(judge: Judge, target: Page | Locator, shot: Path,
               timeout_s: float = LOAD_TIMEOUT_S,
               ) -> tuple[bool, str, float]:
    """Screenshot ``target`` until ``judge(image)`` says yes or ``timeout_s`` passes.

    Returns:
        Whether it said yes, what it said last, and the seconds waited; the last screenshot is
        saved to ``shot``.
    """
    start, image, ok, detail = time.monotonic(), None, False, "no screenshot yet"
    while True:
        try:
            image = screenshot(target)
            ok, detail = judge(image)
        except PlaywrightTimeout:  # the page is too busy to be shot (the viewer is compiling)
            pass
        waited = time.monotonic() - start
        if ok or waited > timeout_s:
            if image is not None:
                shot.parent.mkdir(parents=True, exist_ok=True)
                Image.fromarray(image).save(shot)
            return ok, detail, waited
        time.sleep(2.0)


def note(name: str, **facts: object) -> None:
    """Add ``facts`` under ``name`` to ``results/browser/report.json`` (kept by CI)."""
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / "report.json"
    report = json.loads(path.read_text()) if path.is_file() else {}
    report[name] = facts
    path.write_text(json.dumps(report, indent=1) + "\n")


# ---- fixtures ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def browser() -> Iterator[Browser]:
    if not CHROMIUM.exists():
        pytest.fail(f"{CHROMIUM} is missing: `python3 bootstrap.py test` installs it "
                    "(apt-get install chromium), or says why it cannot")
    with sync_playwright() as playwright:
        chromium = launch_chromium(playwright)
        yield chromium
        chromium.close()


@pytest.fixture(scope="module")
def recordings(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Two short runs of the workspace violation, and the variable one without the robot."""
    folder = tmp_path_factory.mktemp("recordings")
    scenario = load_scenario("workspace_violation")
    paths = {}
    for weights in ("static", "variable"):
        paths[weights] = folder / f"workspace_violation_{weights}.rrd"
        run_scenario(scenario, weights, duration=2.0,
                     observers=[Recorder(file_recording(paths[weights]))])
    paths["scalars only"] = folder / "scalars_only.rrd"
    scene = {chunk.entity_path for chunk in RrdReader(paths["variable"]).stream()
             if chunk.entity_path.startswith(("/robot", "/tasks", "/world"))}
    subprocess.run([str(BIN / "rerun"), "rrd", "filter", "-o", str(paths["scalars only"]),
                    *(arg for entity in sorted(scene) for arg in ("--drop-entity", entity)),
                    str(paths["variable"])], check=True, capture_output=True, timeout=120)
    return paths


@pytest.fixture(scope="module")
def jupyterlab(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, Path]]:
    """A JupyterLab server on this machine, without token, over a fresh folder."""
    folder = tmp_path_factory.mktemp("lab")
    port = free_port()
    environment = {key: value for key, value in os.environ.items()
                   if key != "RERUN_NOTEBOOK_ASSET"}  # what the package sets is under test
    settings = folder / ".config" / "lab" / "user-settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text('{"fetchNews": "false"}')
    environment |= {"JUPYTER_CONFIG_DIR": str(folder / ".config"),
                    "JUPYTER_RUNTIME_DIR": str(folder / ".runtime"),
                    "JUPYTERLAB_WORKSPACES_DIR": str(folder / ".workspaces"),
                    "RERUN_ANALYTICS": "0", "OMP_NUM_THREADS": "1"}
    server = start_server(
        [str(BIN / "jupyter"), "lab", "--no-browser", "--ip", "127.0.0.1", f"--port={port}",
         "--IdentityProvider.token=", "--ServerApp.password=", "--allow-root",
         f"--ServerApp.root_dir={folder}"],
        cwd=folder, env=environment)
    try:
        wait_for_port(port, server)
        yield f"http://127.0.0.1:{port}", folder
    finally:
        stop_server(server)


# ---- rerun --serve-web ------------------------------------------------------------------------

FULL_SCENE = Region(0.0, 0.06, 0.5, 0.75)
"""Where the recordings' own blueprint puts the 3D view (left half) and the weights (top right)."""
FULL_PLOTS = Region(0.5, 0.06, 1.0, 0.2)


def serve_and_watch(browser: Browser, recording: Path, name: str,
                    judge: Judge) -> tuple[OfflinePage, tuple[bool, str, float]]:
    """Serve ``recording`` with ``rerun --serve-web --bind 127.0.0.1`` and watch it."""
    web, grpc = free_port(), free_port()
    server = start_server(
        [str(BIN / "rerun"), "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port",
         str(web), "--port", str(grpc), str(recording)],
        env={**os.environ, "RERUN_ANALYTICS": "0"})
    try:
        wait_for_port(web, server)
        wait_for_port(grpc, server)
        offline = offline_page(browser)
        offline.page.goto(f"http://127.0.0.1:{web}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}"
                          "%2Fproxy")
        result = wait_until(judge, offline.page, OUT / f"{name}.png")
        offline.page.context.close()
        return offline, result
    finally:
        stop_server(server)


def test_served_web_viewer_draws_the_robot_and_the_plots(
        browser: Browser, recordings: dict[str, Path]) -> None:
    offline, (ok, detail, waited) = serve_and_watch(
        browser, recordings["variable"], "serve_web",
        lambda image: draws_the_run(image, FULL_SCENE, FULL_PLOTS))
    note("serve_web", drawn=ok, detail=detail, seconds=round(waited, 1),
         blocked=sorted(offline.blocked), page_errors=offline.errors)
    assert ok, f"rerun --serve-web: the viewer did not draw the run in {waited:.0f} s ({detail})"
    assert all(urlparse(url).hostname not in LOCAL_HOSTS for url in offline.blocked)


def test_the_same_check_fails_on_a_recording_without_the_robot(
        browser: Browser, recordings: dict[str, Path]) -> None:
    def plots_drawn(image: np.ndarray) -> tuple[bool, str]:
        weights = weight_pixels(FULL_PLOTS.of(image))
        return weights > 150, f"{weights} weight-curve pixels"

    _, (plots_ok, detail, waited) = serve_and_watch(
        browser, recordings["scalars only"], "serve_web_scalars_only", plots_drawn)
    assert plots_ok, f"the viewer did not even draw the plots in {waited:.0f} s ({detail})"
    image = np.asarray(Image.open(OUT / "serve_web_scalars_only.png").convert("RGB"))
    drawn, detail = draws_the_run(image, FULL_SCENE, FULL_PLOTS)
    note("serve_web_scalars_only", drawn=drawn, detail=detail)
    assert not drawn, f"the robot check passed on a recording without the robot ({detail})"


# ---- JupyterLab -------------------------------------------------------------------------------

NARROW_SCENE = Region(0.0, 0.1, 1.0, 0.55)
"""Where :func:`vmwbc.views.notebook.narrow_blueprint` puts the 3D view and the weights tab."""
NARROW_PLOTS = Region(0.0, 0.65, 1.0, 0.97)
ERROR_BOXES = ("Click to show javascript error", "Error displaying widget")
RELEASE_CHECK = "https://api.github.com/repos/rerun-io/rerun/releases/latest"
"""The viewer's own check for a newer Rerun, which it makes wherever it runs (blocked here)."""


KERNEL_IDLE = "() => document.body.innerText.includes('(ipykernel) | Idle')"
RUNNING = r"""() => [...document.querySelectorAll('.jp-CodeCell .jp-InputPrompt')]
                      .some(prompt => prompt.textContent.includes('[*]'))"""


def run_all(lab: OfflinePage, url: str) -> None:
    """Open the notebook at ``url`` alone (``?reset``: no tab of an earlier test restored), and
    once its kernel is idle run all its cells from the Run menu."""
    page = lab.page
    page.goto(f"{url}?reset")
    page.wait_for_function(KERNEL_IDLE, timeout=180_000)
    page.locator(".lm-MenuBar-itemLabel", has_text="Run").click()
    page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
    page.wait_for_function(RUNNING, timeout=60_000)


def wait_for_the_kernel(lab: OfflinePage, timeout_s: float = 600.0) -> None:
    """Wait until no cell is queued or running any more."""
    lab.page.wait_for_function(f"() => !({RUNNING})() && ({KERNEL_IDLE})()",
                               timeout=timeout_s * 1000)


def check_viewers(lab: OfflinePage, count: int, scene: Region, plots: Region,
                  name: str) -> list[float]:
    """Wait until ``count`` embedded viewers each draw their run; the seconds each took."""
    page, start = lab.page, time.monotonic()
    boxes = json.dumps(ERROR_BOXES)
    page.wait_for_function(f"""() => document.querySelector('.rerun_notebook canvas')
        || {boxes}.some(box => document.body.innerText.includes(box))""", timeout=300_000)
    shown = [box for box in ERROR_BOXES if box in page.inner_text("body")]
    assert not shown, f"{name}: the page shows {shown} where the viewer should be"
    viewers = page.locator(".rerun_notebook")
    assert viewers.count() == count, f"{viewers.count()} embedded viewers, expected {count}"
    seconds = []
    for k in range(count):
        viewer = viewers.nth(k)
        viewer.scroll_into_view_if_needed()
        ok, detail, _ = wait_until(lambda image: draws_the_run(image, scene, plots), viewer,
                                   OUT / f"{name}_viewer_{k}.png")
        seconds.append(round(time.monotonic() - start, 1))
        assert ok, f"{name}: embedded viewer {k} did not draw the run ({detail})"
    page.screenshot(path=str(OUT / f"{name}.png"))
    return seconds


def assert_no_errors(lab: OfflinePage, name: str) -> None:
    text = lab.page.inner_text("body")
    boxes = [box for box in ERROR_BOXES if box in text]
    failed = lab.page.locator("[data-mime-type='application/vnd.jupyter.error']").count()
    assert not boxes, f"{name}: the page shows {boxes}"
    assert failed == 0, f"{name}: {failed} cells failed"
    elsewhere = [url for url in lab.blocked if url != RELEASE_CHECK]
    assert not elsewhere, f"{name}: the page asked for {elsewhere}"


def test_lesson_00_in_jupyterlab_draws_the_run_offline(
        browser: Browser, jupyterlab: tuple[str, Path]) -> None:
    url, folder = jupyterlab
    shutil.copy(ROOT / "notebooks" / "00_quickstart.ipynb", folder)
    lab = offline_page(browser)
    start = time.monotonic()
    run_all(lab, f"{url}/lab/tree/00_quickstart.ipynb")
    seconds = check_viewers(lab, 1, FULL_SCENE, FULL_PLOTS, "jupyterlab_00_quickstart")
    wait_for_the_kernel(lab)
    note("jupyterlab_00_quickstart", viewer_drawn_after_run_all_s=seconds,
         run_all_done_s=round(time.monotonic() - start, 1), blocked=lab.blocked,
         page_errors=lab.errors)
    assert_no_errors(lab, "00_quickstart")
    lab.page.context.close()


def test_two_runs_side_by_side_in_jupyterlab(
        browser: Browser, jupyterlab: tuple[str, Path], recordings: dict[str, Path]) -> None:
    import nbformat

    url, folder = jupyterlab
    runs = {title: str(recordings[title]) for title in ("static", "variable")}
    notebook = nbformat.v4.new_notebook(metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}})
    notebook.cells = [nbformat.v4.new_code_cell(
        "from pathlib import Path\nfrom vmwbc import show_recordings\n\n"
        f"show_recordings({{title: Path(path) for title, path in {runs!r}.items()}})")]
    nbformat.write(notebook, folder / "side_by_side.ipynb")
    lab = offline_page(browser)
    start = time.monotonic()
    run_all(lab, f"{url}/lab/tree/side_by_side.ipynb")
    seconds = check_viewers(lab, 2, NARROW_SCENE, NARROW_PLOTS, "jupyterlab_side_by_side")
    wait_for_the_kernel(lab)
    pictures = lab.page.locator(".jp-OutputArea-output img").count()
    note("jupyterlab_side_by_side", viewers_drawn_after_run_all_s=seconds,
         total_s=round(time.monotonic() - start, 1), blocked=lab.blocked,
         page_errors=lab.errors)
    assert_no_errors(lab, "side_by_side")
    assert pictures == 1, f"{pictures} pictures under the viewers, expected 1"
    lab.page.context.close()
