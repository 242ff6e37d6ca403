"""Goals moved by 2 cm in four directions, both weightings, every scenario of §III:
the counts of where each claim holds are those stored in data/robustness.json and shown in the
README. The whole sweep runs here (24 runs on 2 processes, a few minutes)."""

import json
from pathlib import Path

from vmwbc.studies.robustness import counts_table, robustness

ROOT = Path(__file__).resolve().parent.parent


def test_the_goal_variants_give_the_stored_and_shown_counts():
    report = robustness(jobs=2)
    stored = json.loads((ROOT / "data" / "robustness.json").read_text())
    assert report["counts"] == stored["counts"]
    assert counts_table(report["counts"]).strip() in (ROOT / "README.md").read_text()
    for variant in report["variants"]:
        assert len(variant["runs"]) == 2 and variant["claims"]
