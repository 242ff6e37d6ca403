"""The Rerun viewer in a real browser, offline: served by ``rerun --serve-web``, and in JupyterLab.

Debian's Chromium (``/usr/bin/chromium``, installed by ``bootstrap.py test`` when missing) runs
headless in a process group the test owns and is driven by Playwright from PyPI over its DevTools
endpoint; no browser is downloaded. Every request to a host other than this machine is blocked and
written down. Each test first waits for the viewer's own word that it holds the whole recording:
its state (the Viewer Control API's ``GetStateResponse``, read through the page) lists every
timeline of the file up to its last time, and nothing still loading. Only then does it judge the
pixels of screenshots: the robot in the 3D view and the task weights in the plots. It saves its
last screenshot in ``results/browser/`` (with the blocked requests and the times) for CI to keep.
A machine too slow to get there within :data:`LOAD_LIMIT_S` gets an error saying so: its load
average, the time waited, how far the viewer had loaded and what it had drawn. A recording
without the robot is shown to fail the judgement. One test lets the browser reach only the Jupyter
server, as a JupyterHub's student would: the viewer comes through the server's extension, and
does not come without it.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import subprocess
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from io import BytesIO
from pathlib import Path
from urllib.parse import urlparse

import numpy as np
import psutil
import pyarrow as pa
import pyarrow.compute as pc
import pytest
from owned_processes import BIN, CHROMIUM, chromium, jupyterlab_server, rerun_web_server
from PIL import Image
from playwright.sync_api import Browser, Locator, Page, Route, sync_playwright
from playwright.sync_api import TimeoutError as PlaywrightTimeout
from rerun.chunk import RrdReader

from vmwbc import Recorder, file_recording, load_scenario, run_scenario
from vmwbc.views.blueprint import AXIS_COLORS

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "results" / "browser"
LOCAL_HOSTS = {"127.0.0.1", "localhost"}
VIEWPORT = {"width": 1600, "height": 900}
LOAD_LIMIT_S = 1200.0
"""How long a viewer may take to hold its recording and draw it, from when its page opens. On 2
cores at load average 11 to 13 (two busy loops beside the tests and other work), the served
viewer held its recording after 268 s and was drawn after 756 s: one screenshot of its busy page
took 490 s. The limit leaves half as much again."""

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


# ---- what the viewer holds --------------------------------------------------------------------

TimeRanges = dict[str, tuple[int, int]]
"""A recording's first and last time on each of its timelines (integers, as Rerun keeps them)."""


def time_ranges(recording: Path) -> TimeRanges:
    """The first and last time of every timeline that ``recording`` logs on."""
    ranges: TimeRanges = {}
    for chunk in RrdReader(recording).stream():
        if chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        for name in chunk.timeline_names:
            span = pc.min_max(batch.column(name).cast(pa.int64()))
            first, last = span["min"].as_py(), span["max"].as_py()
            known = ranges.get(name, (first, last))
            ranges[name] = (min(known[0], first), max(known[1], last))
    return ranges


VIEWER_HOOK = """
window.rerunViewers = [];
const register = FinalizationRegistry.prototype.register;
FinalizationRegistry.prototype.register = function (target, ...rest) {
  if (target && typeof target.viewer_state === "function") {
    const viewer = { handle: target, canvas: null };
    const start = target.start;
    target.start = function (canvas) { viewer.canvas = canvas; return start.call(this, canvas); };
    window.rerunViewers.push(viewer);
  }
  return register.call(this, target, ...rest);
};
"""
"""Run in every page before its own scripts: keeps each Rerun viewer's ``WebHandle`` (the wasm
module's object behind the viewer; wasm-bindgen registers each one for finalisation when it is
made) with the canvas it starts on, in ``window.rerunViewers``."""
VIEWER_STATES = """() => {
  const embedded = [...document.querySelectorAll('.rerun_notebook')];
  return window.rerunViewers.map(viewer => {
    let state = null;
    try { state = Array.from(viewer.handle.viewer_state()); } catch (error) {}
    return { element: embedded.findIndex(element => element.contains(viewer.canvas)), state };
  });
}"""
"""Each viewer's state, as ``WebHandle.viewer_state`` encodes it (a ``GetStateResponse``), and
which embedded viewer (``.rerun_notebook``) holds its canvas (-1: none, a page of its own)."""


def protobuf_fields(message: bytes) -> Iterator[tuple[int, int | bytes]]:
    """The (field number, value) pairs of a protocol buffer: varints and length-delimited
    values (strings, messages); fixed-width values are skipped."""
    def varint(at: int) -> tuple[int, int]:
        value = shift = 0
        while True:
            byte = message[at]
            value, shift, at = value | (byte & 0x7F) << shift, shift + 7, at + 1
            if byte < 0x80:
                return value, at

    at = 0
    while at < len(message):
        key, at = varint(at)
        number, wire_type = key >> 3, key & 7
        if wire_type == 0:
            value, at = varint(at)
            yield number, value
        elif wire_type == 2:
            length, at = varint(at)
            yield number, message[at:at + length]
            at += length
        else:
            at += {1: 8, 5: 4}[wire_type]


def int64(value: int) -> int:
    """A protocol buffer ``int64`` read as an unsigned varint, back to its sign."""
    return value - (1 << 64) if value >= 1 << 63 else value


# Field numbers of rerun 0.41's viewer_control.proto and common.proto.
STATE_RECORDINGS, STATE_VIEWS, STATE_LOADING = 3, 5, 7  # GetStateResponse
RECORDING_TIMELINES = 2  # ViewerRecording
VIEW_NAME = 3  # ViewerView
TIMELINE_TIMELINE, TIMELINE_TIME_RANGE = 1, 3  # ViewerTimeline
NAME = 1  # Timeline, ViewerLoadingSource
RANGE_START, RANGE_END = 1, 2  # TimeRange


@dataclass(frozen=True)
class ViewerState:
    """What a viewer holds, from its ``GetStateResponse``.

    Attributes:
        recordings: each open recording's time range on each of its timelines.
        loading: the sources it is still loading.
        views: the names of the views of its active blueprint.
    """

    recordings: tuple[TimeRanges, ...]
    loading: tuple[str, ...]
    views: frozenset[str]

    @classmethod
    def decode(cls, message: bytes) -> ViewerState:
        recordings, loading, views = [], [], set()
        for number, value in protobuf_fields(message):
            if number == STATE_VIEWS:
                views.add(dict(protobuf_fields(value))[VIEW_NAME].decode())
            elif number == STATE_LOADING:
                loading += [name.decode() for field, name in protobuf_fields(value)
                            if field == NAME]
            elif number == STATE_RECORDINGS:
                recordings.append(dict(cls._timeline(timeline)
                                       for field, timeline in protobuf_fields(value)
                                       if field == RECORDING_TIMELINES))
        return cls(tuple(recordings), tuple(loading), frozenset(views))

    @staticmethod
    def _timeline(message: bytes) -> tuple[str, tuple[int, int]]:
        fields = dict(protobuf_fields(message))
        span = dict(protobuf_fields(fields.get(TIMELINE_TIME_RANGE, b"")))
        name = dict(protobuf_fields(fields[TIMELINE_TIMELINE]))[NAME].decode()
        return name, (int64(span.get(RANGE_START, 0)), int64(span.get(RANGE_END, 0)))

    def holds(self, expected: TimeRanges, views: frozenset[str] | None = None) -> bool:
        """Whether it has loaded everything, a recording with every timeline of ``expected``
        over its whole range, and, if given, a blueprint of the views ``views``."""
        return not self.loading and (views is None or self.views == views) and any(
            all(recording.get(name) == span for name, span in expected.items())
            for recording in self.recordings)

    def progress(self, expected: TimeRanges) -> str:
        """How far it has got, e.g. ``step up to 120 of 399, 1 source(s) loading, ...``."""
        name, (_, last) = next(iter(expected.items()))
        reached = [recording[name][1] for recording in self.recordings if name in recording]
        return (f"{name} up to {max(reached) if reached else 'nothing'} of {last}, "
                f"{len(self.loading)} source(s) loading, views {sorted(self.views)}")


def viewer_state(page: Page, element: int = -1) -> ViewerState | None:
    """The state of the page's viewer on its embedded viewer ``element`` (-1: its only
    viewer), or ``None`` while that viewer has not started."""
    for viewer in page.evaluate(VIEWER_STATES):
        if viewer["element"] == element and viewer["state"] is not None:
            return ViewerState.decode(bytes(viewer["state"]))
    return None


# ---- the browser ------------------------------------------------------------------------------

Judge = Callable[[np.ndarray], tuple[bool, str]]
"""Says whether a screenshot shows what is awaited, and what it saw."""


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


def offline_page(browser: Browser, only: str | None = None) -> OfflinePage:
    """A new page (in a new context) that blocks every request to another host, or with
    ``only`` (a ``host:port``) to any other address than that one, and keeps its Rerun viewers
    reachable (:data:`VIEWER_HOOK`)."""
    context = browser.new_context(viewport=VIEWPORT)
    blocked: list[str] = []

    def only_local(route: Route) -> None:
        url = route.request.url
        parsed = urlparse(url)
        reachable = parsed.netloc == only if only else parsed.hostname in LOCAL_HOSTS
        if parsed.scheme in ("data", "blob") or reachable:
            route.continue_()
        else:
            blocked.append(url)
            route.abort()

    context.route("**/*", only_local)
    context.add_init_script(VIEWER_HOOK)
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    return OfflinePage(page, blocked, errors)


def screenshot(target: Page | Locator) -> np.ndarray:
    """A page's or an element's screenshot, as an RGB array."""
    return np.asarray(Image.open(BytesIO(target.screenshot(timeout=60_000))).convert("RGB"))


class MachineTooSlowError(Exception):
    """The machine did not get the viewer to its recording within :data:`LOAD_LIMIT_S`."""


@dataclass(frozen=True)
class Watched:
    """How a viewer got to its recording, in seconds from the start of the watch.

    Attributes:
        loaded_s: when its state held the whole recording.
        drawn_s: when a screenshot showed what was awaited.
        detail: what the judge saw on that screenshot.
        shots: how many screenshots were judged.
    """

    loaded_s: float
    drawn_s: float
    detail: str
    shots: int


def watch(page: Page, expected: TimeRanges, target: Page | Locator, judge: Judge, shot: Path,
          element: int = -1, start: float | None = None,
          views: frozenset[str] | None = None) -> Watched:
    """Wait until the viewer (:func:`viewer_state`) holds the whole recording of ``expected``
    (and a blueprint of the views ``views``, if given), then until a screenshot of ``target``
    satisfies ``judge``; the last one is saved to ``shot``.

    Raises:
        MachineTooSlowError: after :data:`LOAD_LIMIT_S` from ``start`` (default: now), with
            the load average, the time waited, how far the viewer had loaded and what it had
            drawn.
    """
    start = time.monotonic() if start is None else start
    if isinstance(target, Locator):  # a viewer out of sight may never start: show it first
        target.scroll_into_view_if_needed(timeout=LOAD_LIMIT_S * 1000)
    loaded_s, ok, detail, progress = None, False, "no screenshot yet", "no viewer started"
    shots = 0
    while True:
        if loaded_s is None:
            state = viewer_state(page, element)
            if state is not None:
                progress = state.progress(expected)
                if state.holds(expected, views):
                    loaded_s = time.monotonic() - start
        waited = time.monotonic() - start
        if loaded_s is not None or waited > LOAD_LIMIT_S:
            try:
                image = screenshot(target)
                ok, detail = judge(image)
                shots += 1
                shot.parent.mkdir(parents=True, exist_ok=True)
                Image.fromarray(image).save(shot)
            except PlaywrightTimeout:  # the page is too busy to be shot
                detail = "no screenshot: the page was too busy"
        if loaded_s is not None and ok:
            return Watched(round(loaded_s, 1), round(time.monotonic() - start, 1), detail, shots)
        if waited > LOAD_LIMIT_S:
            load = ", ".join(f"{value:.1f}" for value in os.getloadavg())
            held = "held the whole recording" if loaded_s is not None else f"had loaded {progress}"
            raise MachineTooSlowError(
                f"machine too slow: after {waited:.0f} s (load average {load}) the viewer "
                f"{held}, and had drawn {detail}")
        time.sleep(1.0)


def note(name: str, **facts: object) -> None:
    """Add ``facts`` under ``name`` to ``results/browser/report.json`` (kept by CI)."""
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / "report.json"
    report = json.loads(path.read_text()) if path.is_file() else {}
    report[name] = facts
    path.write_text(json.dumps(report, indent=1) + "\n")


# ---- fixtures ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Browser]:
    """Debian's Chromium in a process group of this fixture's, driven through Playwright."""
    if not CHROMIUM.exists():
        pytest.fail(f"{CHROMIUM} is missing: `python3 bootstrap.py test` installs it "
                    "(apt-get install chromium), or says why it cannot")
    with sync_playwright() as playwright, \
            chromium(tmp_path_factory.mktemp("chromium")) as endpoint:
        yield playwright.chromium.connect_over_cdp(endpoint, timeout=120_000)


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
    with jupyterlab_server(folder) as url:
        yield url, folder


# ---- rerun --serve-web ------------------------------------------------------------------------

FULL_SCENE = Region(0.0, 0.06, 0.5, 0.75)
"""Where the recordings' own blueprint puts the 3D view (left half) and the weights (top right)."""
FULL_PLOTS = Region(0.5, 0.06, 1.0, 0.2)


def serve_and_watch(browser: Browser, recording: Path, name: str,
                    judge: Judge) -> tuple[OfflinePage, Watched]:
    """Serve ``recording`` with ``rerun --serve-web --bind 127.0.0.1`` and :func:`watch` it."""
    with rerun_web_server(recording) as url:
        offline = offline_page(browser)
        offline.page.goto(url)
        try:
            return offline, watch(offline.page, time_ranges(recording), offline.page, judge,
                                  OUT / f"{name}.png")
        finally:
            offline.page.context.close()


def test_served_web_viewer_draws_the_robot_and_the_plots(
        browser: Browser, recordings: dict[str, Path]) -> None:
    offline, watched = serve_and_watch(
        browser, recordings["variable"], "serve_web",
        lambda image: draws_the_run(image, FULL_SCENE, FULL_PLOTS))
    note("serve_web", **vars(watched), load_average=os.getloadavg(),
         blocked=sorted(offline.blocked), page_errors=offline.errors)
    assert all(urlparse(url).hostname not in LOCAL_HOSTS for url in offline.blocked)


def test_the_same_check_fails_on_a_recording_without_the_robot(
        browser: Browser, recordings: dict[str, Path]) -> None:
    def plots_drawn(image: np.ndarray) -> tuple[bool, str]:
        weights = weight_pixels(FULL_PLOTS.of(image))
        return weights > 150, f"{weights} weight-curve pixels"

    serve_and_watch(browser, recordings["scalars only"], "serve_web_scalars_only", plots_drawn)
    image = np.asarray(Image.open(OUT / "serve_web_scalars_only.png").convert("RGB"))
    drawn, detail = draws_the_run(image, FULL_SCENE, FULL_PLOTS)
    note("serve_web_scalars_only", drawn=drawn, detail=detail)
    assert not drawn, f"the robot check passed on a recording without the robot ({detail})"


# ---- JupyterLab -------------------------------------------------------------------------------

NARROW_SCENE = Region(0.0, 0.1, 1.0, 0.55)
"""Where :func:`vmwbc.views.notebook.narrow_blueprint` puts the 3D view and the weights tab."""
NARROW_PLOTS = Region(0.0, 0.65, 1.0, 0.97)
NARROW_VIEWS = frozenset({"iCub", "Task weights", "Distance to goal (m)", "Task errors (m)",
                          "Left arm DoF (rad)", "CoP (m)", "Events"})
"""The views of that layout (the recording's own blueprint, which a viewer shows until the layout
has arrived, has others: one plot per joint, the QP's)."""
ERROR_BOXES = ("Click to show javascript error", "Error displaying widget")
RELEASE_CHECK = "https://api.github.com/repos/rerun-io/rerun/releases/latest"
"""The viewer's own check for a newer Rerun, which it makes wherever it runs (blocked here)."""
QUICKSTART_RECORDING = "quickstart_workspace_violation_variable.rrd"
"""What lesson 00 records, in ``results/`` beside it, and shows."""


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


def check_viewers(lab: OfflinePage, recordings: list[Path], scene: Region, plots: Region,
                  name: str, views: frozenset[str] | None = None) -> list[Watched]:
    """Wait until embedded viewer k holds ``recordings[k]`` (and a blueprint of the views
    ``views``, if given), and draws its run."""
    page = lab.page
    boxes = json.dumps(ERROR_BOXES)
    page.wait_for_function(f"""() => document.querySelector('.rerun_notebook canvas')
        || {boxes}.some(box => document.body.innerText.includes(box))""", timeout=300_000)
    start = time.monotonic()
    errors = [box for box in ERROR_BOXES if box in page.inner_text("body")]
    assert not errors, f"{name}: the page shows {errors} where the viewer should be"
    viewers = page.locator(".rerun_notebook")
    assert viewers.count() == len(recordings), (f"{name}: {viewers.count()} embedded viewers, "
                                                f"expected {len(recordings)}")
    watched = []
    for k, recording in enumerate(recordings):  # a viewer's screenshot scrolls it into view
        watched.append(watch(page, time_ranges(recording), viewers.nth(k),
                             lambda image: draws_the_run(image, scene, plots),
                             OUT / f"{name}_viewer_{k}.png", element=k, start=start,
                             views=views))
    page.screenshot(path=str(OUT / f"{name}.png"))
    return watched


def assert_no_errors(lab: OfflinePage, name: str) -> None:
    text = lab.page.inner_text("body")
    boxes = [box for box in ERROR_BOXES if box in text]
    failed = lab.page.locator("[data-mime-type='application/vnd.jupyter.error']").count()
    assert not boxes, f"{name}: the page shows {boxes}"
    assert failed == 0, f"{name}: {failed} cells failed"
    elsewhere = [url for url in lab.blocked if url != RELEASE_CHECK]
    assert not elsewhere, f"{name}: the page asked for {elsewhere}"


def one_cell_notebook(path: Path, call: str) -> None:
    """Write a notebook of one cell that imports ``Path`` and ``show_recordings``, then makes
    ``call``."""
    import nbformat

    notebook = nbformat.v4.new_notebook(metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}})
    notebook.cells = [nbformat.v4.new_code_cell(
        f"from pathlib import Path\nfrom vmwbc import show_recordings\n\n{call}")]
    nbformat.write(notebook, path)


def test_two_runs_side_by_side_in_jupyterlab(
        browser: Browser, jupyterlab: tuple[str, Path], recordings: dict[str, Path]) -> None:
    url, folder = jupyterlab
    runs = {title: str(recordings[title]) for title in ("static", "variable")}
    one_cell_notebook(folder / "side_by_side.ipynb",
                      f"show_recordings({{title: Path(path) for title, path in {runs!r}.items()}})")
    lab = offline_page(browser)
    start = time.monotonic()
    run_all(lab, f"{url}/lab/tree/side_by_side.ipynb")
    watched = check_viewers(lab, [recordings[title] for title in runs], NARROW_SCENE,
                            NARROW_PLOTS, "jupyterlab_side_by_side", views=NARROW_VIEWS)
    wait_for_the_kernel(lab)
    pictures = lab.page.locator(".jp-OutputArea-output img").count()
    note("jupyterlab_side_by_side", viewers=[vars(viewer) for viewer in watched],
         total_s=round(time.monotonic() - start, 1), load_average=os.getloadavg(),
         blocked=lab.blocked, page_errors=lab.errors)
    assert_no_errors(lab, "side_by_side")
    assert pictures == 1, f"{pictures} pictures under the viewers, expected 1"
    lab.page.context.close()


# ---- a browser on another machine than the kernel ----------------------------------------------

SERVER_EXTENSION = ROOT / "jupyter-config" / "jupyter_server_config.d" / "vmwbc.json"
"""What an installed vmwbc puts in ``etc/jupyter/`` to enable its server extension
(``vmwbc_jupyter``); an editable install does not."""


@pytest.mark.parametrize("served", [
    True, pytest.param(False, marks=pytest.mark.xfail(
        strict=True, raises=AssertionError,
        reason="serve-local: the viewer's files are on the kernel's localhost, out of reach"))],
    ids=["served by the Jupyter server", "serve-local"])
def test_lesson_00_through_the_jupyter_server_alone_draws_the_run(
        browser: Browser, recordings: dict[str, Path], tmp_path: Path, served: bool) -> None:
    """A JupyterHub's student reaches one address, the hub's, which forwards to the Jupyter
    server; ``localhost`` is the student's own computer, where nothing of the kernel's listens.
    The page here may reach only the Jupyter server's host and port: every other request is
    aborted, as it would fail from another machine (the kernel's own server for the viewer's
    files, on this machine's ``localhost``, included), so what draws comes through the server.
    With the server extension off (``serve-local``), the same check must fail.

    Served, the page is lesson 00 itself, run whole in JupyterLab (its own run, its recording and
    its embedded viewer); with serve-local, a notebook of one cell showing a saved recording is
    enough for the check to fail, and cheaper."""
    extension = json.loads(SERVER_EXTENSION.read_text())
    extension["ServerApp"]["jpserver_extensions"]["vmwbc_jupyter"] = served
    config = tmp_path / ".config" / "jupyter_server_config.d"
    config.mkdir(parents=True)
    (config / "vmwbc.json").write_text(json.dumps(extension))
    if served:
        shutil.copy(ROOT / "notebooks" / "00_quickstart.ipynb", tmp_path)
        page, recording = "00_quickstart.ipynb", tmp_path / "results" / QUICKSTART_RECORDING
    else:
        one_cell_notebook(tmp_path / "one_run.ipynb",
                          f"show_recordings(Path({str(recordings['variable'])!r}))")
        page, recording = "one_run.ipynb", recordings["variable"]
    name = "jupyterlab_00_quickstart" if served else "only_the_jupyter_server_serve_local"
    with jupyterlab_server(tmp_path) as url:
        lab = offline_page(browser, only=urlparse(url).netloc)
        try:
            start = time.monotonic()
            run_all(lab, f"{url}/lab/tree/{page}")
            watched = check_viewers(lab, [recording], FULL_SCENE, FULL_PLOTS, name)
            wait_for_the_kernel(lab)
            note(name, viewers=[vars(viewer) for viewer in watched],
                 run_all_done_s=round(time.monotonic() - start, 1),
                 load_average=os.getloadavg(), blocked=lab.blocked, page_errors=lab.errors)
            assert_no_errors(lab, name)
        finally:
            lab.page.context.close()


# ---- nothing left running ---------------------------------------------------------------------

INTERRUPTED_TEST = '''
import json, os, time, urllib.request
from pathlib import Path
from owned_processes import chromium, jupyterlab_server, rerun_web_server
from playwright.sync_api import sync_playwright


def start_kernel(lab: str) -> None:
    request = urllib.request.Request(f"{lab}/api/kernels", data=b"{}", method="POST", headers={
        "Cookie": "_xsrf=same", "X-XSRFToken": "same", "Content-Type": "application/json"})
    urllib.request.urlopen(request, timeout=120).close()


def test_in_the_middle_of_a_browser_test(tmp_path):
    (tmp_path / "lab").mkdir()
    with jupyterlab_server(tmp_path / "lab") as lab, rerun_web_server(), \\
            sync_playwright() as playwright, chromium(tmp_path / "profile") as endpoint:
        start_kernel(lab)
        page = playwright.chromium.connect_over_cdp(endpoint, timeout=120_000).new_page()
        page.goto(lab, timeout=120_000)
        Path(os.environ["READY"]).write_text("started")
        time.sleep(600)
'''
"""A browser test in short: JupyterLab with a kernel, ``rerun --serve-web`` and Chromium driven
by Playwright, all started by this module's helpers, then a wait to be interrupted in."""
STARTED = {"jupyter-lab": "jupyter-lab", "kernel": "ipykernel", "rerun": "rerun --serve-web",
           "chromium": "chromium", "playwright": "playwright"}
"""What the interrupted test starts, by a piece of each one's command line."""


def running_commands(processes: list[psutil.Process]) -> list[str]:
    """The command lines of those of ``processes`` still running: a zombie (ended, not yet
    reaped by its parent) or a process gone meanwhile has none to read and runs nothing."""
    commands = []
    for process in processes:
        with contextlib.suppress(psutil.NoSuchProcess, psutil.ZombieProcess):
            if process.status() != psutil.STATUS_ZOMBIE:
                commands.append(" ".join(process.cmdline()))
    return commands


@pytest.mark.parametrize("workers", [["-p", "no:xdist"], ["-n", "1"]],
                         ids=["one process", "xdist workers"])
def test_a_sigterm_to_pytest_leaves_nothing_running(tmp_path: Path, workers: list[str]) -> None:
    (tmp_path / "conftest.py").write_text(
        "from owned_processes import interrupt_on_sigterm\n\ninterrupt_on_sigterm()\n")
    (tmp_path / "test_interrupted.py").write_text(INTERRUPTED_TEST)
    ready = tmp_path / "ready"
    environment = {**os.environ, "PYTHONPATH": str(ROOT / "tests"), "READY": str(ready),
                   "CI": "1"}
    run = subprocess.Popen(
        [str(BIN / "python"), "-m", "pytest", "-q", "-p", "no:cacheprovider", *workers,
         "test_interrupted.py", "--basetemp", str(tmp_path / "base")],
        cwd=tmp_path, env=environment, start_new_session=True,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    descendants: list[psutil.Process] = []
    try:
        deadline = time.monotonic() + LOAD_LIMIT_S
        while not ready.exists():
            assert run.poll() is None, f"the test ended before it was ready: {run.stdout.read()}"
            assert time.monotonic() < deadline, f"not ready after {LOAD_LIMIT_S:g} s"
            time.sleep(0.5)
        descendants = psutil.Process(run.pid).children(recursive=True)
        commands = running_commands(descendants)
        missing = [kind for kind, piece in STARTED.items()
                   if not any(piece in command for command in commands)]
        assert not missing, f"the test did not start {missing}: {commands}"
        run.send_signal(signal.SIGTERM)
        output, _ = run.communicate(timeout=120)
        left = running_commands(descendants)
        assert not left, f"left running after a SIGTERM to pytest: {left}"
        assert run.returncode == pytest.ExitCode.INTERRUPTED, output
    finally:  # whatever the outcome, nothing of this test's is left either
        if run.poll() is None:
            run.kill()
        for process in descendants:
            with contextlib.suppress(psutil.NoSuchProcess):
                process.kill()
