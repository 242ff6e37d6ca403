"""``vmwbc pushes``: how hard a push the robot survives, with static and with variable weights.

Beyond the paper. The balance-perturbation scenario (as in the paper, and with hard sole CoP
limits) runs with a push on the chest at
:data:`PUSH_TIME` (a 0.1 s impulse along ±y, the direction the sweep perturbs), and the force
grows by :data:`FORCE_STEP` until the robot falls within :data:`RECOVERY_TIME` after the push.
With static weights the scenario falls by itself at about 3.5 s (§IV-C), so the push comes
earlier, while the hand still follows its reference, and survival is judged over the recovery
window only.
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor

from vmwbc.runs.runner import WEIGHTINGS, run_scenario
from vmwbc.runs.scenario import load_scenario
from vmwbc.sim.pushes import Push

#: The balance perturbation as in the paper (balance a task) and with hard sole CoP limits.
SCENARIOS = ("balance_perturbation", "balance_perturbation_cop_limits")
PUSH_TIME = 1.5
PUSH_DURATION = 0.1
RECOVERY_TIME = 1.5
FORCE_STEP = 10.0
MAX_FORCE = 600.0


def survives(scenario: str, weights: str, force: float) -> bool:
    """Whether the robot is still standing :data:`RECOVERY_TIME` after a push of ``force`` N."""
    push = Push(PUSH_TIME, force, "y", PUSH_DURATION)
    result = run_scenario(load_scenario(scenario), weights, pushes=[push],
                          duration=PUSH_TIME + PUSH_DURATION + RECOVERY_TIME)
    return result.metrics["status"] == "completed"


def largest_push(scenario: str, weights: str, sign: float) -> float | None:
    """The largest force (multiple of :data:`FORCE_STEP`, sign ``sign``) survived, or None."""
    survived = None
    force = FORCE_STEP
    while force <= MAX_FORCE and survives(scenario, weights, sign * force):
        survived = force
        force += FORCE_STEP
    return survived


def push_sweep(scenarios: Sequence[str] = SCENARIOS, weightings: Sequence[str] = WEIGHTINGS,
               jobs: int = 2) -> list[dict[str, object]]:
    """For each scenario, weighting and direction (+y, −y), the largest push survived."""
    cases = [(scenario, weights, sign)
             for scenario in scenarios for weights in weightings for sign in (1.0, -1.0)]
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        forces = list(pool.map(largest_push, *zip(*cases, strict=True)))
    return [{"scenario": scenario, "weights": weights,
             "direction": f"{'+' if sign > 0 else '-'}y", "largest_push_survived_n": force,
             "push_time_s": PUSH_TIME, "push_duration_s": PUSH_DURATION}
            for (scenario, weights, sign), force in zip(cases, forces, strict=True)]


def push_table(results: list[dict[str, object]]) -> str:
    """The sweep as Markdown."""
    lines = [f"| Scenario | Weights | Push along | Largest push survived ({PUSH_DURATION:g} s "
             f"at t = {PUSH_TIME:g} s) |", "|---|---|---|---|"]
    for row in results:
        force = row["largest_push_survived_n"]
        shown = "none" if force is None else f"{force:g} N ({force * PUSH_DURATION:g} N·s)"
        lines.append(f"| {row['scenario']} | {row['weights']} | {row['direction']} | {shown} |")
    return "\n".join(lines) + "\n"
