"""``bootstrap.py test`` asks before it installs Chromium, and skips the browser tests if not.

No real apt-get runs here: the checks for apt-get and root and the commands are replaced.
"""

from __future__ import annotations

import importlib.util
import subprocess
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def bootstrap(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> ModuleType:
    """bootstrap.py on a machine without Chromium, with apt-get, as root; its commands are
    recorded in ``module.commands`` instead of run."""
    spec = importlib.util.spec_from_file_location("bootstrap", ROOT / "bootstrap.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.commands = []

    def run(command: list[str], **options: object) -> subprocess.CompletedProcess:
        module.commands.append((command, options.get("env")))
        return subprocess.CompletedProcess(command, 0, "", "")

    monkeypatch.setattr(module, "CHROMIUM", tmp_path / "no-chromium")
    monkeypatch.setattr(module.shutil, "which", lambda name: f"/usr/bin/{name}")
    monkeypatch.setattr(module.os, "geteuid", lambda: 0)
    monkeypatch.setattr(module.subprocess, "run", run)
    monkeypatch.setattr(module, "set_up", lambda: None)
    return module


def apt_calls(bootstrap: ModuleType) -> list[list[str]]:
    return [command[1:] for command, _ in bootstrap.commands if command[0].endswith("apt-get")]


def must_not_happen(what: str) -> str:
    raise AssertionError(f"called: {what!r}")


def test_install_installs_unattended(bootstrap: ModuleType) -> None:
    reason = bootstrap.install_chromium({"VMWBC_CHROMIUM": "install"}, interactive=False)
    assert reason == f"apt-get installed chromium, but not as {bootstrap.CHROMIUM}"
    assert apt_calls(bootstrap) == [["update", "-q"], ["install", "-y", "-q", "chromium"]]


@pytest.mark.parametrize("interactive", [True, False])
def test_skip_installs_nothing_and_says_so(bootstrap: ModuleType, interactive: bool) -> None:
    reason = bootstrap.install_chromium({"VMWBC_CHROMIUM": "skip"}, interactive=interactive)
    assert reason is not None and "VMWBC_CHROMIUM=skip" in reason
    assert apt_calls(bootstrap) == []


def test_without_a_terminal_nothing_is_installed_and_the_reason_says_how_to_opt_in(
        bootstrap: ModuleType) -> None:
    reason = bootstrap.install_chromium({}, interactive=False)
    assert reason is not None and "VMWBC_CHROMIUM=install" in reason and "MB" in reason
    assert apt_calls(bootstrap) == []


@pytest.mark.parametrize(("answer", "installs"),
                         [("y", True), ("Yes\n", True), ("", False), ("n", False), ("no", False)])
def test_a_terminal_is_asked_with_the_size_and_the_default_is_no(
        bootstrap: ModuleType, answer: str, installs: bool) -> None:
    questions = []

    def ask(question: str) -> str:
        questions.append(question)
        return answer

    assert (bootstrap.chromium_refusal({}, interactive=True, ask=ask) is None) == installs
    assert len(questions) == 1 and "MB" in questions[0] and questions[0].endswith("[y/N] ")


def test_a_closed_input_counts_as_no(bootstrap: ModuleType) -> None:
    def closed(question: str) -> str:
        raise EOFError

    assert "declined" in bootstrap.chromium_refusal({}, interactive=True, ask=closed)


def test_the_variable_is_not_asked_about(bootstrap: ModuleType) -> None:
    assert bootstrap.chromium_refusal({"VMWBC_CHROMIUM": "install"}, True, must_not_happen) is None


def test_the_test_command_passes_the_reason_to_the_browser_tests(
        bootstrap: ModuleType, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("VMWBC_CHROMIUM", "skip")
    assert bootstrap.main(["test", "-k", "nothing"]) == 0
    (pytest_command, environment), = bootstrap.commands
    assert pytest_command[1:3] == ["-m", "pytest"] and pytest_command[-2:] == ["-k", "nothing"]
    assert "VMWBC_CHROMIUM=skip" in environment["VMWBC_BROWSER_UNAVAILABLE"]


def test_a_wrong_value_is_refused_before_anything_runs(
        bootstrap: ModuleType, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("VMWBC_CHROMIUM", "yes")
    monkeypatch.setattr(bootstrap, "set_up", lambda: must_not_happen("to set up"))
    assert bootstrap.main(["test"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        "bootstrap.py: VMWBC_CHROMIUM='yes', expected install or skip"]
    assert bootstrap.commands == []
