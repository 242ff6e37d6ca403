"""Rerun's usage reports stay off wherever vmwbc starts Rerun, without the user's own setting.

Rerun 0.41 writes its analytics setting to ``~/.config/rerun/analytics.json`` (enabled unless the
user ran ``rerun analytics disable``) and queues its reports in ``~/.local/share/rerun/analytics/``
until they are sent. Each test here runs in a home folder of its own, where nobody has turned
analytics off, and looks at what was written there.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import rerun as rr

from vmwbc.errors import VmwbcInputError
from vmwbc.views import sinks
from vmwbc.views.sinks import NO_ANALYTICS

BIN = Path(sys.executable).parent


def fresh_home(home: Path) -> dict[str, str]:
    """The environment of a user whose home is ``home``, with no analytics setting of Rerun's."""
    environment = {key: value for key, value in os.environ.items()
                   if key not in ("CI", "FORCE_RERUN_ANALYTICS", "XDG_CONFIG_HOME",
                                  "XDG_DATA_HOME")}
    home.mkdir(exist_ok=True)
    return {**environment, "HOME": str(home), "MPLBACKEND": "Agg",
            "VMWBC_CACHE_DIR": os.environ.get("VMWBC_CACHE_DIR",
                                              str(Path.home() / ".cache" / "vmwbc"))}


def reports(home: Path) -> tuple[bool, list[Path]]:
    """Whether Rerun's setting in ``home`` has analytics enabled, and the reports it queued."""
    setting = home / ".config" / "rerun" / "analytics.json"
    enabled = setting.is_file() and json.loads(setting.read_text())["analytics_enabled"]
    queued = sorted((home / ".local" / "share" / "rerun").rglob("*.json"))
    return enabled, queued


@pytest.fixture(scope="module")
def commands_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """vmwbc's commands run by a user with no Rerun setting: a run recorded, the course copied."""
    work = tmp_path_factory.mktemp("analytics")
    home = work / "home"
    environment = fresh_home(home)
    for command in (["run", "balance_perturbation", "--weights", "variable", "--duration", "0.1",
                     "--rrd", "run.rrd"], ["course", "copy", "course"]):
        done = subprocess.run([str(BIN / "vmwbc"), *command], cwd=work, env=environment,
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    return home, work / "run.rrd"


def test_vmwbc_commands_write_no_analytics_setting_and_queue_no_report(commands_run) -> None:
    home, _ = commands_run
    assert reports(home) == (False, [])


def test_the_rerun_program_reports_unless_given_vmwbc_s_environment(commands_run,
                                                                    tmp_path: Path) -> None:
    """The check can fail: the same ``rerun rrd verify`` without the environment does report."""
    _, recorded = commands_run
    for name, extra, expected in (("quiet", NO_ANALYTICS, False), ("plain", {}, True)):
        home = tmp_path / name
        done = subprocess.run([str(BIN / "rerun"), "rrd", "verify", str(recorded)],
                              env={**fresh_home(home), **extra}, capture_output=True, text=True,
                              timeout=120)
        assert done.returncode == 0, done.stderr
        enabled, queued = reports(home)
        assert (enabled, bool(queued)) == (expected, expected), name


def test_the_viewer_vmwbc_spawns_is_started_with_analytics_off(monkeypatch) -> None:
    seen = []

    def spawn(**_: object) -> None:
        seen.append({name: os.environ.get(name) for name in NO_ANALYTICS})
        raise RuntimeError("no display")

    monkeypatch.delenv("CI", raising=False)
    monkeypatch.setattr(rr, "spawn", spawn)
    with pytest.raises(VmwbcInputError, match="could not start the Rerun viewer"):
        sinks.spawned_recording(port=19876)
    assert seen == [NO_ANALYTICS]
    assert "CI" not in os.environ  # the user's own environment is left as it was
