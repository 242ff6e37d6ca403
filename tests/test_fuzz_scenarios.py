"""Fuzzing: corrupted scenario files either run or fail with exit code 2 and one line."""

import re

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vmwbc.cli import EXIT_BAD_INPUT, main
from vmwbc.runs.scenario import known_scenarios, load_scenario

TEXTS = {name: load_scenario(name).path.read_text() for name in known_scenarios()}
NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d+)?(e-?\d+)?")
REPLACEMENTS = st.sampled_from(["nan", "inf", "-inf", "-1", "0", "1e308", "-0.0", '"x"', "true",
                                "[]", "[1, 2]", "{}", "", "1e-300", "12345678901234567890"])


@st.composite
def corrupted(draw):
    """A shipped scenario with one corruption: a number replaced, a line dropped or doubled, the
    file cut short, or random characters inserted."""
    text = draw(st.sampled_from(sorted(TEXTS.values())))
    lines = text.splitlines(keepends=True)
    kind = draw(st.sampled_from(["number", "drop", "double", "truncate", "insert"]))
    if kind == "number":
        spans = [m.span() for m in NUMBER.finditer(text)]
        start, end = draw(st.sampled_from(spans))
        return text[:start] + draw(REPLACEMENTS) + text[end:]
    if kind in ("drop", "double"):
        i = draw(st.integers(0, len(lines) - 1))
        return "".join(lines[:i] + ([] if kind == "drop" else [lines[i]] * 2) + lines[i + 1:])
    cut = draw(st.integers(0, len(text)))
    if kind == "truncate":
        return text[:cut]
    return text[:cut] + draw(st.text(min_size=1, max_size=5)) + text[cut:]


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=corrupted())
def test_a_corrupted_scenario_runs_or_fails_in_one_line(tmp_path, capsys, text):
    path = tmp_path / "fuzzed.toml"
    path.write_text(text, encoding="utf-8", errors="surrogateescape")
    code = main(["run", str(path), "--weights", "variable", "--duration", "0.02"])
    err = capsys.readouterr().err
    if code == 0:
        assert "Traceback" not in err
    else:
        assert code == EXIT_BAD_INPUT
        assert err.count("\n") == 1 and err.startswith("vmwbc: error: "), err
