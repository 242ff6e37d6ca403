"""Re-running samples of the stored study results (data/*.json, data/claim_maps/*.json)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from vmwbc.studies.engine import run_study, without_wall_clock
from vmwbc.studies.study import load_study

DATA = Path(__file__).resolve().parents[1] / "data"


def stored(name: str) -> dict:
    """A stored study's collated results, from data/NAME.json or data/claim_maps/NAME.json."""
    path = DATA / f"{name}.json"
    return json.loads((path if path.exists() else DATA / "claim_maps" / path.name).read_text())


def flat(value, prefix=""):
    """Nested dicts and lists as one {"a.b.0": leaf} dict."""
    if isinstance(value, dict):
        items = list(value.items())
    elif isinstance(value, list):
        items = list(enumerate(value))
    else:
        return {prefix: value}
    return {key: leaf for k, v in items for key, leaf in flat(v, f"{prefix}.{k}").items()}


def assert_same(rerun, saved):
    """Equal but for the wall-clock fields, numbers to 1e-6 (another CPU may round otherwise)."""
    rerun, saved = flat(without_wall_clock(rerun)), flat(without_wall_clock(saved))
    assert rerun.keys() == saved.keys()
    for key, value in saved.items():
        assert rerun[key] == (value if isinstance(value, bool | str | None)
                              else pytest.approx(value, rel=1e-6, abs=1e-9)), key


def rerun(name: str, indices: list[int], out: Path) -> None:
    """Re-run the variants ``indices`` of the shipped study ``name``; check them against the
    stored results (the same key: the study and its scenarios have not changed since)."""
    study = load_study(name)
    sample = replace(study, variants=tuple(study.variants[i] for i in indices))
    saved = stored(name)["variants"]
    for result in run_study(sample, out, jobs=2, progress=False).results:
        assert result["key"] == saved[result["index"]]["key"], f"{name}: stale stored data"
        assert_same(result, saved[result["index"]])
