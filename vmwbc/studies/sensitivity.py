"""Beyond the paper: how the balance perturbation depends on β and α_l, and where the method fails.

**Sensitivity.** The balance-perturbation scenario (§III-C) is run with the hand's β of eq. 6 in
:data:`BETAS` (the paper's is 10) with static and with variable weights, and with the GP length
scale coefficient α_l of eq. 13 in :data:`ALPHAS` (the paper's is 10) with variable weights; static
weights, W = I/β, do not depend on α_l.

**Where the method fails** (§V: "if an incompatibility occurs when all tasks require low variance
… our method will not work"). :func:`conflict_scenario` is a workspace violation (§III-B) written
down here, fixed, so that it does not follow the tuning of ``data/scenarios/``: the two goals are
further apart than the arms can span while standing. Timed *together* (both trajectories 6.2 s,
middle waypoints at 3.1 s) the two hands have the same variance at every instant, so the same
weights: the variable weights set no priority between them, their variance is zero at the goals
where they conflict: static and variable weights give the same failure, both hands stopped short
of their goals. Staggered (the right hand's trajectory ends :data:`STAGGER_S` = 0.6 s before the
left's; the 0.1 s of §III-B is not enough with these goals) the right hand gets there first, is
deactivated, and the left follows, with either weighting: what resolves this conflict is the
timing of the plan, not the weights, as §V says ("some form of planning must occur").

``vmwbc sensitivity --json data/sensitivity.json`` writes :func:`sensitivity_report`; notebook 07
reads it, and ``tests/test_beyond_data.py`` re-runs a sample of it and checks that it matches.
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

from vmwbc.runs.runner import WEIGHTINGS, run_scenario
from vmwbc.runs.scenario import BalanceSpec, HandTaskSpec, Scenario, load_scenario

SCENARIO = "balance_perturbation"
#: β of the hand task (eq. 6); the paper's is 10.
BETAS = (1.0, 3.0, 10.0, 30.0)
#: α_l of eq. 13; the paper's is 10.
ALPHAS = (1.0, 3.0, 10.0, 30.0)
PAPER_BETA, PAPER_ALPHA = 10.0, 10.0
#: The right hand leads by this much in the staggered conflict, s.
STAGGER_S = 0.6


def summary(metrics: dict[str, object]) -> dict[str, object]:
    """The figures of a run that notebook 07 plots: per hand and for balance, JSON-ready."""
    balance = metrics["balance"]
    return {"status": metrics["status"], "fell": bool(balance["lost"]),
            "sim_time_s": metrics["sim_time_s"],
            "hands": {name: {"reached": task["goal_reached"],
                             "reached_at_s": task["reached_at_s"],
                             "min_goal_distance_m": task["min_goal_distance_m"],
                             "final_goal_distance_m": task["final_goal_distance_m"]}
                      for name, task in metrics["tasks"].items()},
            "min_cop_margin_m": balance["min_cop_margin_m"],
            "cop_outside_support": balance["cop_outside_support"],
            "max_foot_tilt_deg": balance["max_foot_tilt_deg"],
            "qp_failures": metrics["qp"]["failures"],
            "wall_time_s": metrics["wall_time_s"]}


def with_hands(scenario: Scenario, **values: float) -> Scenario:
    """``scenario`` with every hand's ``values`` (``beta``, ``alpha_l``) set."""
    return replace(scenario, hands=tuple(replace(hand, **values) for hand in scenario.hands))


def sensitivity_cases() -> list[dict[str, object]]:
    """(weights, β, α_l) of the sensitivity runs: β × both weightings, then α_l × variable."""
    cases = [{"weights": weights, "beta": beta, "alpha_l": PAPER_ALPHA}
             for beta in BETAS for weights in WEIGHTINGS]
    cases += [{"weights": "variable", "beta": PAPER_BETA, "alpha_l": alpha}
              for alpha in ALPHAS if alpha != PAPER_ALPHA]
    return cases


def run_sensitivity_case(case: dict[str, object]) -> dict[str, object]:
    """One sensitivity run: the case and its :func:`summary`."""
    scenario = with_hands(load_scenario(SCENARIO), beta=float(case["beta"]),
                          alpha_l=float(case["alpha_l"]))
    return {**case, **summary(run_scenario(scenario, str(case["weights"])).metrics)}


def conflict_scenario(stagger_s: float = 0.0) -> Scenario:
    """Two goals beyond the arms' span; the right hand ahead by ``stagger_s`` (0: together)."""
    def hand(name: str, side: float, end: float) -> HandTaskSpec:
        return HandTaskSpec(name, times=np.array([0.0, end / 2.0, end]),
                            waypoints=np.array([[0.25, side * 0.30, 0.62],
                                                [0.15, side * 0.50, 0.62]]),
                            via=None, beta=1.0, kp=40.0, kd=12.6)

    name = "conflict_together" if stagger_s == 0.0 else "conflict_staggered"
    return Scenario(
        name=name, title=f"Workspace conflict, right hand {stagger_s:g} s ahead",
        claims="workspace_violation", path=Path(__file__),
        hands=(hand("left_hand", 1.0, 6.2 + stagger_s), hand("right_hand", -1.0, 6.2)),
        balance=BalanceSpec(waist_height_weight=1.0, cop_weight=1.0, cop_limits=True,
                            posture_kp=10.0),
        control_rate=200.0, goal_margin=0.03, max_scaled_variance=0.99,
        deactivate_at_goal=True, shared_normalizer=True, extra_time=1.0)


def conflict_cases() -> list[dict[str, object]]:
    """The conflict timed together and staggered, each with both weightings."""
    return [{"timing": timing, "stagger_s": stagger, "weights": weights}
            for timing, stagger in (("together", 0.0), ("staggered", STAGGER_S))
            for weights in WEIGHTINGS]


def run_conflict_case(case: dict[str, object]) -> dict[str, object]:
    """One conflict run: the case and its :func:`summary`, with the tasks' deactivation times."""
    metrics = run_scenario(conflict_scenario(float(case["stagger_s"])),
                           str(case["weights"])).metrics
    result = {**case, **summary(metrics)}
    for name, task in metrics["tasks"].items():
        result["hands"][name]["deactivated_at_s"] = task["deactivated_at_s"]
    return result


def _run(kind_and_case: tuple[str, dict[str, object]]) -> dict[str, object]:
    kind, case = kind_and_case
    return run_sensitivity_case(case) if kind == "sensitivity" else run_conflict_case(case)


def sensitivity_report(jobs: int = 2, sensitivity: Sequence[dict[str, object]] | None = None,
                       conflict: Sequence[dict[str, object]] | None = None
                       ) -> dict[str, object]:
    """Run the sensitivity and the conflict cases (by default all of them) on ``jobs`` processes.

    Returns:
        ``{"scenario", "paper": {"beta", "alpha_l"}, "sensitivity": [...], "conflict": [...]}``,
        each run its case and its :func:`summary`.
    """
    sensitivity = sensitivity_cases() if sensitivity is None else list(sensitivity)
    conflict = conflict_cases() if conflict is None else list(conflict)
    work = [("sensitivity", case) for case in sensitivity] + [("conflict", c) for c in conflict]
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        results = list(pool.map(_run, work))
    return {"scenario": SCENARIO, "paper": {"beta": PAPER_BETA, "alpha_l": PAPER_ALPHA},
            "sensitivity": results[:len(sensitivity)], "conflict": results[len(sensitivity):]}


def sensitivity_table(report: dict[str, object]) -> str:
    """The report as Markdown, one line per run."""
    lines = ["| Run | Weights | β | α_l | Reached | Min distance (cm) | Fell "
             "| Min CoP margin (cm) |", "|---|---|---|---|---|---|---|---|"]
    for run in report["sensitivity"]:
        (hand,) = run["hands"].values()
        lines.append(f"| sensitivity | {run['weights']} | {run['beta']:g} | {run['alpha_l']:g} | "
                     f"{hand['reached']} | {hand['min_goal_distance_m'] * 100:.1f} | "
                     f"{run['fell']} | {_cm(run['min_cop_margin_m'])} |")
    for run in report["conflict"]:
        reached = ", ".join(f"{name} {hand['reached']}" for name, hand in run["hands"].items())
        lines.append(f"| conflict {run['timing']} | {run['weights']} | 1 | 10 | {reached} | "
                     + ", ".join(f"{hand['min_goal_distance_m'] * 100:.1f}"
                                 for hand in run["hands"].values())
                     + f" | {run['fell']} | {_cm(run['min_cop_margin_m'])} |")
    return "\n".join(lines) + "\n"


def _cm(value: float | None) -> str:
    return "n/a" if value is None else f"{value * 100:.1f}"
