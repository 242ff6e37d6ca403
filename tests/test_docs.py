"""The documentation site: built from ``docs/`` with warnings as errors, and offline when opened.

The build (``sphinx-build -W``, into a temporary folder) must not warn and must write nothing
into the repository. Its pages must show every lesson and every notebook of the course with the
outputs stored in them, and the API reference every subpackage's public names; no page may load
anything from another machine. Then a real browser (Debian's Chromium driven by Playwright, every
request off this machine blocked and written down) opens a few pages served from 127.0.0.1 and
checks that MathJax has typeset their math, that their images have loaded, and that nothing was
asked of the network.
"""

from __future__ import annotations

import contextlib
import importlib
import json
import os
import pkgutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import urlparse

import pytest
from bs4 import BeautifulSoup
from owned_processes import end_owned, free_port, start_owned, wait_for_port

import vmwbc

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
NOTEBOOKS = sorted([*ROOT.glob("notebooks/[0-9]*.ipynb"), *ROOT.glob("course/exercises/*.ipynb"),
                    *ROOT.glob("course/solutions/*.ipynb")])
OUT = ROOT / "results" / "browser"
CHROMIUM = Path("/usr/bin/chromium")
LOCAL_HOSTS = {"127.0.0.1", "localhost"}
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--no-first-run"]
#: The pages the browser opens, and what each must show: a lesson (its math and its stored
#: figures), the results (the figures of data/images/), the API reference (the docstrings).
BROWSED = {"notebooks/02_variance_to_weights.html": {"math", "images"},
           "results.html": {"images"},
           "api.html": {"docstrings"}}
#: Where a page may load a resource from: a tag, and its attribute holding the address.
RESOURCES = {"script": "src", "img": "src", "iframe": "src", "source": "src", "video": "src",
             "audio": "src", "embed": "src", "object": "data"}
LOADED_LINKS = {"stylesheet", "icon", "preload", "modulepreload", "prefetch", "manifest"}


# ---- the build ---------------------------------------------------------------------------------

def _files(folder: Path) -> dict[str, tuple[int, int]]:
    """Every file under ``folder`` (through its links to other folders), with size and mtime."""
    found = {}
    for where, folders, names in os.walk(folder, followlinks=True):
        folders[:] = [name for name in folders if name != "__pycache__"]
        for name in names:
            stat = (Path(where) / name).stat()
            found[os.path.relpath(Path(where) / name, folder)] = (stat.st_size, stat.st_mtime_ns)
    return found


@pytest.fixture(scope="module")
def build(tmp_path_factory: pytest.TempPathFactory,
          ) -> tuple[Path, subprocess.CompletedProcess[str], set[str]]:
    """The site built into a temporary folder; the build's output; what it changed in docs/."""
    out = tmp_path_factory.mktemp("docs")
    before = _files(DOCS)
    done = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", str(out / "doctrees"), str(DOCS), str(out / "html")],
        cwd=ROOT, capture_output=True, text=True, timeout=900,
        env={**os.environ, "MPLBACKEND": "Agg"})
    after = _files(DOCS)
    changed = {name for name in before.keys() | after.keys() if before.get(name) != after.get(name)}
    return out / "html", done, changed


@pytest.fixture(scope="module")
def site(build: tuple[Path, subprocess.CompletedProcess[str], set[str]]) -> Path:
    html, done, _ = build
    assert done.returncode == 0, f"sphinx-build -W failed:\n{done.stderr[-5000:]}"
    return html


def page(site: Path, name: str) -> BeautifulSoup:
    return BeautifulSoup((site / name).read_text(), "html.parser")


def test_the_site_builds_without_a_single_warning(build) -> None:
    _, done, _ = build
    warnings = [line for line in done.stderr.splitlines() if "WARNING" in line or "ERROR" in line]
    assert done.returncode == 0 and not warnings, "\n".join(warnings) or done.stderr[-5000:]


def test_the_build_writes_nothing_into_the_repository(build) -> None:
    _, _, changed = build
    assert not changed, f"the build changed files under docs/: {sorted(changed)}"


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda path: str(path.relative_to(ROOT)))
def test_each_notebook_has_a_page_with_its_stored_outputs(site: Path, notebook: Path) -> None:
    cells = json.loads(notebook.read_text())["cells"]
    outputs = [output for cell in cells for output in cell.get("outputs", [])]
    built = page(site, str(notebook.relative_to(ROOT).with_suffix(".html")))
    shown = built.select(".cell_output")
    pictures = [output for output in outputs if "image/png" in output.get("data", {})]
    assert len(built.select(".cell_output img")) == len(pictures)
    streams = [output["text"] for output in outputs if output["output_type"] == "stream"]
    if streams:
        first = "".join(streams[0]).strip().splitlines()[0].strip()
        assert any(first in block.get_text() for block in shown), first
    if not outputs:  # an exercise as handed out: its code cells, without a single output
        assert not shown and built.select(".cell_input")


def test_no_page_loads_anything_from_another_machine(site: Path) -> None:
    remote = []
    for path in sorted(site.rglob("*.html")):
        for tag in page(site, str(path.relative_to(site))).find_all(True):
            address = tag.get(RESOURCES[tag.name]) if tag.name in RESOURCES else None
            if tag.name == "link" and LOADED_LINKS & set(tag.get("rel", [])):
                address = tag.get("href")
            if address and urlparse(address).scheme not in ("", "data"):
                remote.append(f"{path.relative_to(site)}: <{tag.name}> {address}")
    for path in sorted(site.rglob("*.css")):
        if "url(http" in path.read_text().replace(" ", "") or "@import url(" in path.read_text():
            remote.append(f"{path.relative_to(site)}: a url() off this machine")
    assert not remote, "\n".join(remote)


def subpackages() -> list[object]:
    return [vmwbc, *(importlib.import_module(info.name) for info in
                     pkgutil.walk_packages(vmwbc.__path__, prefix="vmwbc.") if info.ispkg)]


def test_the_api_reference_documents_every_public_name(site: Path) -> None:
    reference = page(site, "api.html")
    documented = {tag["id"] for tag in reference.select("dt[id]")}
    modules = {tag["id"].removeprefix("module-") for tag in reference.select("[id^=module-]")}
    for package in subpackages():
        assert package.__name__ in modules, f"{package.__name__} has no section"
        for name in getattr(package, "__all__", []):
            value = getattr(package, name)
            assert any(full.rpartition(".")[2] == name and full.startswith(package.__name__)
                       for full in documented) or not callable(value), (
                f"{package.__name__}.{name} is not documented")
    (entry,) = reference.select("dt[id$='.variance_to_weights']")
    first_line = vmwbc.variance_to_weights.__doc__.strip().splitlines()[0]
    assert " ".join(first_line.split()[:6]) in entry.find_next_sibling("dd").get_text(" ")


# ---- in a browser ------------------------------------------------------------------------------

@contextlib.contextmanager
def served(folder: Path) -> Iterator[str]:
    """``folder`` served over HTTP on 127.0.0.1 by a server in its own process group, ended on
    every way out (:mod:`owned_processes`)."""
    port = free_port()
    server = start_owned([sys.executable, "-m", "http.server", str(port), "--bind", "127.0.0.1",
                          "--directory", str(folder)])
    try:
        wait_for_port(port, server)
        yield f"http://127.0.0.1:{port}"
    finally:
        end_owned(server)


UNAVAILABLE = os.environ.get("VMWBC_BROWSER_UNAVAILABLE")
"""Why ``bootstrap.py test`` could not install Chromium, if it could not (then the test skips)."""


@pytest.mark.browser
@pytest.mark.skipif(not CHROMIUM.exists() and bool(UNAVAILABLE),
                    reason=f"no Chromium: {UNAVAILABLE}")
def test_pages_show_their_math_and_images_offline_in_a_browser(site: Path) -> None:
    from playwright.sync_api import Route, sync_playwright

    blocked: list[str] = []
    failed: list[str] = []
    report: dict[str, object] = {}

    def only_local(route: Route) -> None:
        address = urlparse(route.request.url)
        if address.scheme in ("data", "blob") or address.hostname in LOCAL_HOSTS:
            route.continue_()
        else:
            blocked.append(route.request.url)
            route.abort()

    OUT.mkdir(parents=True, exist_ok=True)
    with served(site) as base, sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=str(CHROMIUM), args=FLAGS)
        try:
            context = browser.new_context(viewport={"width": 1400, "height": 900})
            context.route("**/*", only_local)
            tab = context.new_page()
            errors: list[str] = []
            tab.on("pageerror", lambda error: errors.append(str(error)))
            tab.on("requestfailed", lambda request: failed.append(request.url))
            tab.on("response", lambda response: response.status >= 400
                   and failed.append(f"{response.status} {response.url}"))
            for name, shows in BROWSED.items():
                start = time.monotonic()
                tab.goto(f"{base}/{name}", wait_until="load", timeout=60_000)
                if tab.locator(".math").count():  # Sphinx loads MathJax on pages with math
                    tab.wait_for_function("() => window.MathJax?.startup?.promise",
                                          timeout=60_000)
                    tab.evaluate("() => MathJax.startup.promise")  # settles once typeset
                seen = tab.evaluate("""() => ({
                    math: document.querySelectorAll('.math').length,
                    typeset: document.querySelectorAll('.math mjx-container svg').length,
                    errors: document.querySelectorAll('mjx-merror').length,
                    images: document.images.length,
                    broken: [...document.images].filter(i => !(i.complete && i.naturalWidth > 0))
                                                .map(i => i.src),
                    text: document.body.innerText})""")
                report[name] = {"seconds": round(time.monotonic() - start, 2),
                                **{key: seen[key] for key in ("math", "typeset", "images")}}
                tab.screenshot(path=str(OUT / f"docs_{Path(name).stem}.png"))
                assert seen["typeset"] == seen["math"], f"{name}: {seen}"
                assert seen["errors"] == 0, f"{name}: {seen['errors']} math errors"
                assert not seen["broken"], f"{name}: images not loaded: {seen['broken']}"
                if "math" in shows:
                    assert seen["math"] > 0, f"{name} shows no math"
                if "images" in shows:
                    assert seen["images"] > 0, f"{name} shows no image"
                if "docstrings" in shows:
                    first_line = vmwbc.variance_to_weights.__doc__.strip().splitlines()[0]
                    assert " ".join(first_line.split()[:6]) in " ".join(seen["text"].split())
            assert not errors, errors
        finally:
            browser.close()
            (OUT / "docs.json").write_text(json.dumps(
                {"pages": report, "blocked": blocked, "failed": failed}, indent=1) + "\n")
    assert not blocked, f"requests off this machine: {blocked}"
    assert not failed, f"requests that failed: {failed}"
