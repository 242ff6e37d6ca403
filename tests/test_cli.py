"""The command line: bad input gives exit code 2, one line on stderr and no output file."""

import subprocess
import sys

import pytest

from vmwbc.cli import EXIT_BAD_INPUT, main


def fails_with_one_line(argv, capsys, *expected):
    assert main(argv) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("vmwbc: error: ")
    assert "Traceback" not in err
    for text in expected:
        assert text in err
    return err


def test_an_unknown_scenario_lists_the_known_ones(capsys):
    fails_with_one_line(["run", "nope", "--weights", "static"], capsys,
                        "unknown 'nope'", "constrained_configuration")


def test_unknown_weights_are_refused(capsys):
    fails_with_one_line(["run", "workspace_violation", "--weights", "heavy"], capsys,
                        "--weights: got 'heavy'", "static, variable")


@pytest.mark.parametrize(("option", "value", "expected"), [
    ("--duration", "-1", "--duration: got -1"),
    ("--duration", "nan", "--duration: got nan"),
    ("--duration", "1e308", "expected at most 600 s"),
    ("--control-rate", "300", "control_rate: got 300 Hz"),
])
def test_bad_numbers_are_refused_before_simulating(capsys, option, value, expected):
    fails_with_one_line(["run", "workspace_violation", "--weights", "static", option, value],
                        capsys, expected)


def test_an_unwritable_json_path_is_refused_and_nothing_is_written(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    target = blocker / "metrics.json"
    fails_with_one_line(["run", "workspace_violation", "--weights", "static", "--json",
                         str(target)], capsys, "--json", "expected a writable folder")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_an_unwritable_output_folder_is_refused(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    fails_with_one_line(["reproduce", "--out", str(blocker / "results")], capsys, "--out")


def test_the_installed_command_gives_one_line_and_exit_code_2(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("name = \n")
    done = subprocess.run([sys.executable, "-m", "vmwbc.cli", "run", str(bad), "--weights",
                           "static"], capture_output=True, text=True, timeout=120)
    assert done.returncode == EXIT_BAD_INPUT
    assert done.stderr.count("\n") == 1 and str(bad) in done.stderr
    assert "not valid TOML" in done.stderr and done.stdout == ""


@pytest.mark.parametrize("argv", [
    ["run"], ["run", "workspace_violation"], ["frobnicate"], ["reproduce", "--jobs", "0"],
    ["run", "workspace_violation", "--weights", "static", "--control-rate", "abc"],
])
def test_usage_errors_are_one_line_too(capsys, argv):
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error:" in err and "--help" in err
