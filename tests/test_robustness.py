"""Goals moved by 2 cm in four directions, both weightings, every scenario of §III: the studies
page (docs/studies.md) shows the counts of data/robustness.json (written by `vmwbc robustness
--json-dir data`), and a sample of its variants re-run gives the stored results."""

from pathlib import Path

from stored_studies import rerun, stored

from vmwbc.studies.summaries import claim_counts, counts_table

STUDIES = Path(__file__).resolve().parent.parent / "docs" / "studies.md"


def test_the_studies_page_shows_the_stored_counts():
    results = stored("robustness")["variants"]
    assert len(results) == 12 and all(len(r["runs"]) == 2 and r["claims"] for r in results)
    assert counts_table(claim_counts(results)).strip() in STUDIES.read_text()


def test_a_goal_variant_re_run_gives_the_stored_results(tmp_path):
    rerun("robustness", [1], tmp_path)  # constrained configuration, goals moved 2 cm back
