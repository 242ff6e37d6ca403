"""Beyond three hand-picked scenarios: do the claims survive goals moved by 2 cm?

Every goal of a scenario is moved by 2 cm in each of four directions (±x, ±y), one variant per
direction, and each variant runs with static and with variable weights. The claims of §IV are
checked on each variant; :func:`robustness` counts in how many variants each claim holds.
``vmwbc robustness --json data/robustness.json`` writes the figures that the README and the
notebooks quote, and a test re-runs a sample of them and checks that they match.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vmwbc.runs.claims import check_claims
from vmwbc.runs.runner import WEIGHTINGS
from vmwbc.runs.scenario import load_scenario
from vmwbc.studies.reproduce import PAPER_SCENARIOS, RunJob, run_jobs

#: The goal offsets, m.
OFFSET_M = 0.02
DIRECTIONS = {"+x": np.array([OFFSET_M, 0.0, 0.0]), "-x": np.array([-OFFSET_M, 0.0, 0.0]),
              "+y": np.array([0.0, OFFSET_M, 0.0]), "-y": np.array([0.0, -OFFSET_M, 0.0])}


def variant_jobs(scenario_names: Sequence[str], directions: Sequence[str]) -> list[RunJob]:
    """A static and a variable run of every scenario with its goals moved in each direction."""
    return [RunJob(load_scenario(name).with_goal_offset(DIRECTIONS[d]), weights, None)
            for name in scenario_names for d in directions for weights in WEIGHTINGS]


def robustness(
    scenario_names: Sequence[str] = PAPER_SCENARIOS,
    directions: Sequence[str] = tuple(DIRECTIONS),
    jobs: int = 2,
) -> dict[str, object]:
    """Run the goal variants and check the claims on each.

    Returns:
        ``{"offset_m", "variants": [{"scenario", "direction", "claims": [...], "runs": [...]}],
        "counts": {scenario: {claim: [holding, variants]}}}``.
    """
    work = variant_jobs(scenario_names, directions)
    results = run_jobs(work, jobs, "goal variants")
    variants = []
    for i in range(0, len(work), len(WEIGHTINGS)):
        runs = [result.metrics for result in results[i:i + len(WEIGHTINGS)]]
        direction = directions[(i // len(WEIGHTINGS)) % len(directions)]
        variants.append({"scenario": runs[0]["scenario"], "direction": direction,
                         "claims": check_claims(runs), "runs": runs})
    counts: dict[str, dict[str, list[int]]] = {}
    for variant in variants:
        for claim in variant["claims"]:
            held = counts.setdefault(variant["scenario"], {}).setdefault(claim["claim"], [0, 0])
            held[0] += claim["holds"]
            held[1] += 1
    return {"offset_m": OFFSET_M, "variants": variants, "counts": counts}


def counts_table(counts: dict[str, dict[str, list[int]]]) -> str:
    """The counts as Markdown: in how many goal variants each claim holds."""
    lines = ["| Scenario | Claim (§IV) | Holds in goal variants |", "|---|---|---|"]
    lines += [f"| {scenario} | {claim} | {held}/{total} |"
              for scenario, claims in counts.items() for claim, (held, total) in claims.items()]
    return "\n".join(lines) + "\n"
