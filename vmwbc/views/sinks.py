"""Where a recording goes: a file, a spawned Rerun viewer or a web viewer served from here.

A :class:`~vmwbc.views.recorder.Recorder` writes into a ``rerun.RecordingStream``; this module
makes the stream: :func:`file_recording` (the default), :func:`spawned_recording` or
:func:`served_recording`, and :func:`close_recording` ends it. A saved file is shown in a notebook
by :mod:`vmwbc.views.notebook`.

A file recording is written under a partial name beside its path (``run.partial-PID.rrd`` for
``run.rrd``, see :func:`vmwbc.files.partial_path`) and moved into place when the recorder
finishes (the runner calls ``finish`` from a
``finally``, so also after a fall, a Ctrl-C or an exception): a file at the path given is always
a complete recording, and a process killed outright leaves only the partial file. A device, a
FIFO or ``-`` (standard output) is written in place (:mod:`vmwbc.files`).

Rerun does not write the file itself: its file sink writes into a private FIFO, and a thread
copies what comes out to the output (:class:`_CopiedRecording`). Rerun's own sink reports a
failed write (a full disk, a file-size limit) only once the run is over, as "File-writer thread
shut down prematurely", after lines of its own on stderr; copying the bytes here turns it into
an ``OSError`` with its reason when it happens, and the partial file is removed at once, so a
full disk gets its space back for the run's metrics. The recorder then goes on without a file
and keeps the failure in :attr:`Recorder.error`: a recording that fails never stops a run.
"""

from __future__ import annotations

import os
import shutil
import socket
import sys
import tempfile
import threading
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from urllib.parse import quote

import rerun as rr

from vmwbc.errors import VmwbcInputError
from vmwbc.files import OutputStream


class _CopiedRecording:
    """A file recording's bytes: Rerun writes them into a private FIFO, a thread copies them out.

    The FIFO's read end is opened first (without waiting for a writer), so that Rerun's file sink
    opens its end at once; both ends open, the FIFO's name is removed. The thread then copies
    until Rerun closes its end, and after a failed write goes on reading (and dropping), so that
    Rerun never waits on a full pipe. POSIX only (``os.mkfifo``).
    """

    def __init__(self, stream: rr.RecordingStream, path: Path | str) -> None:
        self.output = OutputStream(path)
        folder = tempfile.mkdtemp(prefix="vmwbc-recording-")
        pipe = Path(folder) / "pipe.rrd"
        try:
            os.mkfifo(pipe)
            read_end = os.open(pipe, os.O_RDONLY | os.O_NONBLOCK)
            stream.save(pipe)  # Rerun opens the write end here
        except BaseException:
            self.output.discard()
            raise
        finally:
            pipe.unlink(missing_ok=True)
            os.rmdir(folder)
        os.set_blocking(read_end, True)
        self._thread = threading.Thread(target=self._copy, args=(read_end,), daemon=True,
                                        name=f"vmwbc recording to {path}")
        self._thread.start()

    def _copy(self, read_end: int) -> None:
        with open(read_end, "rb") as pipe:
            while chunk := pipe.read(1 << 16):
                self.output.write(chunk)

    def close(self) -> Path | str:
        """Wait for the last bytes (Rerun has closed its end) and close the output."""
        self._thread.join()
        return self.output.close()


_PENDING_FILES: dict[str, _CopiedRecording] = {}
"""Recording id -> the copy of each stream made by :func:`file_recording`."""


def _new_stream(application_id: str) -> rr.RecordingStream:
    """A recording stream with a fresh recording id (so that two runs never merge)."""
    return rr.RecordingStream(application_id, recording_id=str(uuid.uuid4()))


def _name(stream: rr.RecordingStream, recording_name: str | None) -> rr.RecordingStream:
    """``stream``, named ``recording_name`` in the viewer's recording list if one is given."""
    if recording_name is not None:
        stream.send_recording_name(recording_name)
    return stream


def file_recording(path: Path | str, application_id: str = "vmwbc",
                   recording_name: str | None = None) -> rr.RecordingStream:
    """A recording stream saved to ``path``, complete once the recorder finishes.

    The data go to :func:`~vmwbc.files.partial_path` first; :func:`close_recording` (called by
    :meth:`vmwbc.views.recorder.Recorder.finish`) flushes and closes the file and renames it to
    ``path``. A device, a FIFO or ``-`` (standard output) is written in place.

    Args:
        path: the ``.rrd`` file to write; its folder is created if needed.
        application_id: Rerun's application id (recordings of one id share a blueprint).
        recording_name: a name shown in the viewer's recording list.

    Raises:
        OutputError: ``path`` cannot be opened for writing.
    """
    stream = _new_stream(application_id)
    _PENDING_FILES[stream.get_recording_id()] = _CopiedRecording(stream, path)
    return _name(stream, recording_name)


def _rerun_executable() -> str | None:
    """The ``rerun`` CLI beside this Python (a venv's ``bin``), else whatever is on PATH."""
    beside = Path(sys.executable).parent / "rerun"
    return str(beside) if beside.exists() else shutil.which("rerun")


#: The environment under which Rerun 0.41's native analytics (the usage reports of the
#: ``rerun`` program and viewer) stay off: it reads ``CI`` (any value) for that, and no other
#: variable (``RERUN_ANALYTICS`` is not one). Its user setting, ``rerun analytics disable``, is
#: the user's own; vmwbc gives this environment to the viewer it starts, so that even without
#: that setting no report is written or queued. Recording to a file or serving a web viewer
#: from the Python SDK writes none.
NO_ANALYTICS = {"CI": "1"}


@contextmanager
def no_analytics_environment() -> Iterator[None]:
    """:data:`NO_ANALYTICS` in ``os.environ`` while a Rerun program is started, then as it was."""
    before = {name: os.environ.get(name) for name in NO_ANALYTICS}
    os.environ.update(NO_ANALYTICS)
    try:
        yield
    finally:
        for name, value in before.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def spawned_recording(application_id: str = "vmwbc", recording_name: str | None = None,
                      port: int = 9876, memory_limit: str = "25%") -> rr.RecordingStream:
    """A recording stream sent live to a newly spawned Rerun viewer (``--spawn``), started with
    its analytics off (:data:`NO_ANALYTICS`).

    Raises:
        VmwbcInputError: the viewer could not be started (no ``rerun`` executable, no display…).
    """
    executable = _rerun_executable()
    if executable is None:
        raise VmwbcInputError("no `rerun` executable found to start a viewer; save a recording "
                              "instead")
    stream = _new_stream(application_id)
    try:
        with no_analytics_environment():
            rr.spawn(port=port, memory_limit=memory_limit, hide_welcome_screen=True,
                     executable_path=executable, recording=stream)
        problem = None if _listening(port) else "it exited at once: is there a display?"
    except Exception as error:  # the bindings raise RuntimeError, OSError, …
        problem = " ".join(str(error).split()) or type(error).__name__
    if problem is not None:
        stream.disconnect()
        raise VmwbcInputError(f"could not start the Rerun viewer ({problem}); "
                              "save a recording to a file instead")
    return _name(stream, recording_name)


def _listening(port: int) -> bool:
    """Whether something accepts connections on ``port`` of this machine."""
    try:
        socket.create_connection(("127.0.0.1", port), timeout=2.0).close()
    except OSError:
        return False
    return True


def served_recording(application_id: str = "vmwbc", recording_name: str | None = None,
                     grpc_port: int = 9876, web_port: int = 9090,
                     ) -> tuple[rr.RecordingStream, str]:
    """A recording stream served over gRPC with a web viewer, both on this machine.

    Returns:
        The stream, and the URL to open in a browser (the viewer is served, not opened).
    """
    stream = _new_stream(application_id)
    uri = stream.serve_grpc(grpc_port=grpc_port)
    rr.serve_web_viewer(web_port=web_port, open_browser=False, connect_to=uri)
    return _name(stream, recording_name), f"http://127.0.0.1:{web_port}/?url={quote(uri, safe='')}"


def close_recording(stream: rr.RecordingStream) -> Path | None:
    """Flush ``stream``; for a :func:`file_recording`, close the file and move it into place.

    Returns:
        The path of the finished file (``-`` for standard output), or ``None`` if the stream
        does not write one.

    Raises:
        OutputError: the file could not be written; no partial file is left.
    """
    stream.flush()
    pending = _PENDING_FILES.pop(stream.get_recording_id(), None)
    if pending is None:
        return None
    stream.disconnect()  # closes the file sink: writes the footer and the last bytes
    return Path(pending.close())
