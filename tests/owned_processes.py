"""Servers, kernels and browsers that tests start, each in a process group its fixture owns.

A process started here (:func:`start_owned`) is the leader of a new session, so of a new process
group, and is registered until :func:`end_owned` ends it. Ending it ends its whole tree: the
leader's group and the group of every descendant that started one of its own (Jupyter starts
each kernel in a new session), first with SIGTERM, then, after a grace, with SIGKILL.

Every way out of a test reaches :func:`end_owned`: the fixtures call it in ``finally`` blocks,
which run on a normal end, on an exception and on Ctrl-C (``KeyboardInterrupt``); a SIGTERM to
pytest (a CI timeout, ``timeout -s TERM``) is turned into a ``KeyboardInterrupt`` by
:func:`interrupt_on_sigterm`, installed by ``conftest.py``, so the same blocks run; and whatever
is still registered when the interpreter exits is ended by an ``atexit`` hook.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from types import FrameType

import psutil

BIN = Path(sys.executable).parent
CHROMIUM = Path("/usr/bin/chromium")
GRACE_S = 10.0
"""How long a process group has to end after SIGTERM before it gets SIGKILL."""
QUIET = {"CI": "1"}
"""Rerun reads ``CI`` alone to keep its analytics off (and shows no banner about them)."""

_OWNED: dict[int, subprocess.Popen] = {}
"""The processes started here and not yet ended, by pid."""


def start_owned(command: list[str], **options: object) -> subprocess.Popen:
    """Start ``command`` as the leader of a new process group, registered until it is ended."""
    process = subprocess.Popen(command, start_new_session=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, **options)
    _OWNED[process.pid] = process
    return process


def _groups(process: subprocess.Popen) -> set[int]:
    """The process groups of ``process``'s tree: its own and those its descendants started."""
    groups = {process.pid}
    with contextlib.suppress(psutil.NoSuchProcess):
        for child in psutil.Process(process.pid).children(recursive=True):
            with contextlib.suppress(ProcessLookupError):
                groups.add(os.getpgid(child.pid))
    return groups


def _signal_groups(groups: set[int], signum: int) -> None:
    for group in groups:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(group, signum)


def _alive(groups: set[int]) -> list[psutil.Process]:
    """The processes still in ``groups`` (zombies count as ended)."""
    alive = []
    for candidate in psutil.process_iter(["status"]):
        with contextlib.suppress(psutil.NoSuchProcess, ProcessLookupError):
            if (os.getpgid(candidate.pid) in groups
                    and candidate.info["status"] != psutil.STATUS_ZOMBIE):
                alive.append(candidate)
    return alive


def end_owned(process: subprocess.Popen, grace_s: float = GRACE_S) -> None:
    """End ``process``'s whole tree: SIGTERM to each of its process groups, SIGKILL after
    ``grace_s`` to what is left, then reap the leader."""
    groups = _groups(process)
    _signal_groups(groups, signal.SIGTERM)
    deadline = time.monotonic() + grace_s
    while _alive(groups) and time.monotonic() < deadline:
        with contextlib.suppress(subprocess.TimeoutExpired):
            process.wait(timeout=0.2)
    _signal_groups(groups, signal.SIGKILL)
    process.wait()
    _OWNED.pop(process.pid, None)


@contextlib.contextmanager
def owned(command: list[str], **options: object) -> Iterator[subprocess.Popen]:
    """``command`` running in a process group of its own while the block runs."""
    process = start_owned(command, **options)
    try:
        yield process
    finally:
        end_owned(process)


@atexit.register
def end_every_owned() -> None:
    """End what no fixture ended (an interpreter exiting in the middle of a test)."""
    for process in list(_OWNED.values()):
        end_owned(process, grace_s=2.0)


def interrupt_on_sigterm() -> None:
    """Make a SIGTERM to this process raise ``KeyboardInterrupt``, once, as Ctrl-C does.

    pytest then tears down every fixture before it exits, which ends what the fixtures started.
    A second SIGTERM ends the process at once (the default action).
    """
    def interrupt(signum: int, frame: FrameType | None) -> None:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        raise KeyboardInterrupt(f"signal {signal.Signals(signum).name}")

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, interrupt)


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_for_port(port: int, process: subprocess.Popen, timeout_s: float = 120.0) -> None:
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


# ---- the servers and the browser --------------------------------------------------------------

@contextlib.contextmanager
def rerun_web_server(*recordings: Path) -> Iterator[str]:
    """``rerun --serve-web`` of ``recordings`` on 127.0.0.1; yields the viewer's address."""
    web, grpc = free_port(), free_port()
    with owned([str(BIN / "rerun"), "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port",
                str(web), "--port", str(grpc), *map(str, recordings)],
               env={**os.environ, **QUIET}) as server:
        wait_for_port(web, server)
        wait_for_port(grpc, server)
        yield f"http://127.0.0.1:{web}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}%2Fproxy"


@contextlib.contextmanager
def jupyterlab_server(folder: Path) -> Iterator[str]:
    """A JupyterLab server on 127.0.0.1, without token, over ``folder``; yields its address.

    Its settings, runtime files and workspaces stay in ``folder``; its kernels are ended with
    it (they are its descendants, each in a process group of its own).
    """
    port = free_port()
    environment = {key: value for key, value in os.environ.items()
                   if key != "RERUN_NOTEBOOK_ASSET"}  # what the package sets is under test
    settings = folder / ".config" / "lab" / "user-settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text('{"fetchNews": "false"}')
    environment |= {"JUPYTER_CONFIG_DIR": str(folder / ".config"),
                    "JUPYTER_RUNTIME_DIR": str(folder / ".runtime"),
                    "JUPYTERLAB_WORKSPACES_DIR": str(folder / ".workspaces"),
                    "OMP_NUM_THREADS": "1", **QUIET}
    with owned([str(BIN / "jupyter"), "lab", "--no-browser", "--ip", "127.0.0.1",
                f"--port={port}", "--IdentityProvider.token=", "--ServerApp.password=",
                "--allow-root", f"--ServerApp.root_dir={folder}"],
               cwd=folder, env=environment) as server:
        wait_for_port(port, server)
        yield f"http://127.0.0.1:{port}"


CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader", "--disable-background-networking", "--disable-component-update",
    "--no-first-run", "--no-default-browser-check", "--disable-extensions", "--disable-sync",
    "--password-store=basic", "--disable-dev-shm-usage", "--mute-audio", "--hide-scrollbars",
    "--force-color-profile=srgb", "--disable-background-timer-throttling",
    "--disable-backgrounding-occluded-windows", "--disable-renderer-backgrounding"]
"""Headless with a software rasteriser and no background traffic, plus what Playwright's own
launch passes that the screenshots depend on: sRGB colours, no scrollbars, no throttling."""


@contextlib.contextmanager
def chromium(profile: Path) -> Iterator[str]:
    """Debian's Chromium, headless, in a process group of its own, with its profile in
    ``profile``; yields the address of its DevTools endpoint (for Playwright's
    ``connect_over_cdp``)."""
    port = free_port()
    with owned([str(CHROMIUM), *CHROMIUM_FLAGS, f"--remote-debugging-port={port}",
                f"--user-data-dir={profile}", "about:blank"]) as browser:
        wait_for_port(port, browser)
        yield f"http://127.0.0.1:{port}"
