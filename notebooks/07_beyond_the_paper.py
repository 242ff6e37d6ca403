# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 07 — Beyond the paper: sensitivity, robustness, hierarchies, and where the method fails
#
# *Lober, Padois, Sigaud (2015), §II-A (footnote 1: strict hierarchies), §II-C (β, eq. 6; α_l, eq. 13), §IV and §V ("If an incompatibility occurs when all tasks require low variance … our method will not work").*
#
# The paper shows three scenarios, each with one setting of its parameters. This notebook asks what the paper does not:
#
# 1. **How sensitive is the balance perturbation (§III-C) to β and to α_l?** The paper uses β = 10 and α_l = 10 and shows one run of each weighting.
# 2. **Do the claims survive goals moved?** Three hand-picked scenarios could be lucky: by 2 cm in four directions, then on claim maps, 9 × 9 grids of goals over ±4 cm.
# 3. **What would a strict hierarchy do instead?** The paper's footnote 1 mentions null-space projection and moves on.
# 4. **Where does the method fail?** §V says: when all tasks need low variance at once. We build that case.
#
# The studies hold hundreds of runs, each a full simulation (the first cell prints how long the stored runs of the balance perturbation took), so the runs are not made here. Each study is a file in `data/studies/` (a base scenario and axes whose product gives the variants, each run with static and with variable weights, the claims checked on each pair); one engine, `vmwbc study`, runs them and writes their results into `data/`; this notebook loads them, and `tests/test_beyond_data.py` re-runs a sample and checks that it matches. The cheap parts — variance profiles, weights, a small least-squares example — are computed here directly.
#
# | file | command | runs |
# |---|---|---|
# | `data/sensitivity_beta.json`, `sensitivity_alpha_l.json`, `conflict.json` | `vmwbc sensitivity --json-dir data` | 20 (β, α_l, the conflict) |
# | `data/robustness.json` | `vmwbc robustness --json-dir data` | 24 (goals moved 2 cm) |
# | `data/pushes.json` | `vmwbc pushes --json-dir data` | 100 (pushes from −120 to 120 N) |
# | `data/claim_maps/map_*.json` | `vmwbc study data/studies/map_NAME.toml --out results/map_NAME --json data/claim_maps/map_NAME.json` | 162 per map |

# %%
# %matplotlib inline
import json
from itertools import pairwise

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from vmwbc import WaypointTrajectory, load_posture, load_robot, load_scenario
from vmwbc.package_data import data_file
from vmwbc.runs.runner import hand_tasks
from vmwbc.studies.study import load_study
from vmwbc.studies.summaries import claim_counts, largest_pushes, zone_shares
from vmwbc.views.conflict import conflict_reason, read_conflict
from vmwbc.views.verdicts import Reasons

np.set_printoptions(precision=4, suppress=True)
reasons = Reasons()     # each explanation, shown only if the stored runs bear it out


def load(name, command):
    # data/<name> as a dict (shipped in the package), or None (and the command that writes it)
    path = data_file(*name.split("/"))
    if not path.is_file():
        print(f"data/{name} is not there yet: run `{command}` from the repository root")
        return None
    return json.loads(path.read_text())


def runs_of(study):
    # one dict per run of a stored study: the variant's axis values and the run's metrics
    return [{**result["variant"], **run} for result in study["variants"] for run in result["runs"]]


def cm(metres):
    return "  n/a" if metres is None else f"{100 * metres:5.1f}"


by_beta = runs_of(load("sensitivity_beta.json", "vmwbc sensitivity --json-dir data"))
by_alpha = runs_of(load("sensitivity_alpha_l.json", "vmwbc sensitivity --json-dir data"))
conflict = runs_of(load("conflict.json", "vmwbc sensitivity --json-dir data"))
ALPHAS = load_study("sensitivity_alpha_l").variants
ALPHAS = [variant.values["alpha_l"] for variant in ALPHAS]
print("β runs:", len(by_beta), " α_l runs:", len(by_alpha), " conflict runs:", len(conflict),
      " α_l values:", ALPHAS)
wall = [run["wall_time_s"] for run in by_beta]
print(f"wall time of a stored β run: {min(wall):.1f} to {max(wall):.1f} s on the machine that made"
      " them (a run that falls stops early)")


# %% [markdown]
# ## 1. Sensitivity to β
#
# Eq. 6 sets the weights $W = \mathrm{diag}(1 - \bar\sigma^2)/\beta$: **β divides** ([Conventions](../docs/conventions.md#beta-divides); the sentence after eq. 6 in the paper says the opposite, the balance scenario's "ZMP balancing 10× more important than the hand" with β = 10 agrees with the formula). In the balance perturbation the CoP task has weight 1, so β is the ratio *balance : hand*. Static weights are the same formula with the variance forced to zero: $W = I/\beta$ at every instant.
#
# We ran the scenario (`data/scenarios/balance_perturbation.toml`: a right-hand sweep whose apex is out of reach) with β ∈ {1, 3, 10, 30}, static and variable, α_l = 10. For each run: was the goal reached (within 3 cm at some instant), how close the hand came, did the robot fall, and the smallest margin of the CoP to the edge of the polygon of support (negative: the CoP left it).

# %%
def table(runs, columns):
    # one line per run: the case columns, then the hand's and the balance's figures
    print("".join(f"{c:>9s}" for c in columns) + "  reached  min dist (cm)  fell  min CoP margin (cm)")
    for run in runs:
        (hand,) = run["tasks"].values()
        print("".join(f"{run[c]:>9g}" if isinstance(run[c], float) else f"{run[c]:>9s}"
                      for c in columns)
              + f"  {hand['goal_reached']!s:7s}  {cm(hand['min_goal_distance_m']):>13s}"
              + f"  {run['balance']['lost']!s:5s} {cm(run['balance']['min_cop_margin_m']):>20s}")

table(by_beta, ("weights", "beta"))

# what the text below says of this table
static_by_beta = {run["beta"]: run for run in by_beta if run["weights"] == "static"}
fell = [beta for beta, run in static_by_beta.items() if run["balance"]["lost"]]
assert fell == [1.0, 3.0, 10.0] and static_by_beta[30.0]["tasks"]["right_hand"]["goal_reached"]
assert all(static_by_beta[beta]["tasks"]["right_hand"]["min_goal_distance_m"] > 0.16
           and static_by_beta[beta]["balance"]["min_cop_margin_m"] > 0 for beta in fell)
variable_by_beta = [run for run in by_beta if run["weights"] == "variable"]
assert all(run["tasks"]["right_hand"]["goal_reached"] and not run["balance"]["lost"]
           for run in variable_by_beta)
assert np.all(np.diff([run["balance"]["min_cop_margin_m"] for run in variable_by_beta]) > 0)

# %%
fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
for weights, marker in (("static", "s"), ("variable", "o")):
    runs = [run for run in by_beta if run["weights"] == weights]
    beta = [run["beta"] for run in runs]
    axes[0].plot(beta, [100 * run["tasks"]["right_hand"]["min_goal_distance_m"] for run in runs],
                 marker=marker, label=weights)
    axes[1].plot(beta, [100 * run["balance"]["min_cop_margin_m"] for run in runs], marker=marker,
                 label=weights)
    for run in runs:
        if run["balance"]["lost"]:
            axes[1].annotate("fell", (run["beta"], 100 * run["balance"]["min_cop_margin_m"]),
                             textcoords="offset points", xytext=(4, -10), fontsize=8)
axes[0].axhline(3.0, color="grey", ls="--", lw=1, label="goal margin 3 cm")
axes[1].axhline(0.0, color="grey", ls="--", lw=1, label="edge of the support polygon")
axes[0].set(xscale="log", xlabel="β (hand weight = 1/β)", ylabel="closest to goal (cm)",
            yscale="log", title="Did the hand get there?")
axes[1].set(xscale="log", xlabel="β (hand weight = 1/β)", ylabel="min CoP margin (cm)",
            title="Did the robot stay balanced?")
for ax in axes:
    ax.legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
#
# **Static weights fall for every β up to the paper's 10** and survive only at β = 30: with the hand's weight 1, 1/3 or 1/10 of balance's, the error accumulated once the reference leaves the arm's reach drives accelerations that roll a foot (the run stops at the fall, a sole tilted by more than 5°, before the net CoP has left the polygon of support: the margin printed is still positive; the cell below says when, against the sweep's apex, and how close the hand came before the fall). Only when the hand is 30× less important than balance does the static robot stay up — and then its hand still reaches the goal, which is reachable: every variable run reaches it.
#
# **Variable weights reach the goal and keep the balance for every β from 1 to 30**, even at β = 1 where the hand weighs as much as balance. The mechanism does not depend on β: at the apex the y weight falls to $(1-0.99)/\beta$, a factor 100 below its static value whatever β is, and it recovers at the goal where the hand can be served. So the paper's choice β = 10 is not delicate for the variable weights; for the static ones it sits in the failing range, which is what the comparison of §IV-C needs. The margin of the CoP grows slowly with β: a weaker hand perturbs balance less.
#

# %%
robot = load_robot()
q0 = robot.standing_configuration(load_posture())
balance_scenario = load_scenario("balance_perturbation")
(sweep_task,) = hand_tasks(balance_scenario, robot, q0, "variable")
apex = float(sweep_task.trajectory.sample_times[np.argmin(sweep_task.trajectory.path[:, 1])])
falls = {beta: run["sim_time_s"] for beta, run in static_by_beta.items() if run["balance"]["lost"]}
reasons.say("apex", "Not at the apex: the static runs fall at "
            + ", ".join(f"{t_fall:.2f} s (β = {beta:g})" for beta, t_fall in falls.items())
            + f", all before the sweep's apex (its rightmost point) at {apex:.2f} s; the error "
            "that tips them is the one accumulated on the way there.",
            holds=bool(falls) and max(falls.values()) < apex)
start = float(np.linalg.norm(sweep_task.trajectory.path[0] - sweep_task.trajectory.path[-1]))
closest = min(static_by_beta[beta]["tasks"]["right_hand"]["min_goal_distance_m"] for beta in falls)
print(f"the hand starts {100 * start:.1f} cm from its goal; the static runs that fell came no"
      f" closer than {100 * closest:.1f} cm"
      + (": they fell before the hand had come any nearer" if closest > start - 0.001 else ""))

# %% [markdown]
# ## 2. Sensitivity to α_l: first the variance profile itself
#
# α_l sets the GP length scale of eq. 13, $l_k = N_\lambda/\alpha_l$, in units of the waypoint index (whose spacing is 1). It acts on the variance profile before any simulation, so we can look at it directly: it is cheap. Static weights do not depend on it at all.
#
# **The sweep of §III-C** has two waypoints ($N_\lambda$, the number of waypoints, is 2: start and goal). Eq. 5 divides the variance by its own maximum, so whatever α_l, the scaled variance peaks at 1 and the weight drops to the clamp, $(1 - 0.99)/\beta$; α_l decides *how long* the weight stays low. Small α_l (long length scale) gives a smooth bump, low only around the middle; large α_l (short length scale) makes the variance rise to its plateau right after the start and fall only right before the goal: the hand is almost free for the whole sweep.

# %%
t = np.linspace(0.0, balance_scenario.duration, 961)

fig, ax = plt.subplots(figsize=(7, 3.4))
print(" α_l   l_k   max variance (m²)   time with the y weight < 5 % of 1/β (s)")
low_times, largest_variances = [], []
for alpha in ALPHAS:
    (task,) = hand_tasks(balance_scenario.with_hands(alpha_l=alpha), robot, q0, "variable")
    w_y = np.array([task.weighting(s)[1] for s in t]) * task.weighting.beta   # W_y β, in [0.01, 1]
    low = float(np.mean(w_y < 0.05) * t[-1])
    print(f"{alpha:4g}  {2 / alpha:4.2f}   {task.trajectory.max_variance:14.2e}   {low:10.1f}")
    ax.plot(t, w_y, label=f"α_l = {alpha:g}")
    low_times.append(low)
    largest_variances.append(task.trajectory.max_variance)
    assert np.isclose(w_y.min(), 1 - balance_scenario.max_scaled_variance, rtol=1e-3)  # the clamp
ax.set(xlabel="t (s)", ylabel="β · weight, y", title="Right-hand y weight of the sweep (β factored out)")
ax.legend(fontsize=8)
plt.show()
sweep = balance_scenario.hands[0].times[-1]   # the text above: low around the middle only at
assert low_times[0] < sweep / 4 < sweep / 2 < low_times[-1]   # small α_l, most of the sweep at large


# %% [markdown]
# **Many waypoints collapse the variance** ([Conventions](../docs/conventions.md#few-waypoints)). With $N_\lambda$ waypoints, $l_k = N_\lambda/\alpha_l$ grows with $N_\lambda$ while the spacing between waypoints stays 1: past about ten waypoints at α_l = 10, the kernel is wider than the gaps, the GP interpolates between waypoints almost exactly, and the variance between them collapses to nothing. Eq. 5 then divides by a tiny maximum — the weights still reach the clamp *somewhere*, but the raw variance between waypoints, relative to the per-DoF path variance $\sigma_k^2$ (eq. 12: the variance of the path's positions along DoF k), is what says whether the trajectory carries any information. We measure it on a straight 0.3 m path cut into $N_\lambda$ equal segments.

# %%

def largest_relative_variance(n_waypoints, alpha):
    # the largest variance between waypoints over σ_k² (eq. 12), on a straight path of N_λ waypoints
    waypoints = np.column_stack([np.linspace(0.0, 0.3, n_waypoints), np.zeros(n_waypoints),
                                 np.zeros(n_waypoints)])
    trajectory = WaypointTrajectory(waypoints, np.arange(n_waypoints, dtype=float), alpha_l=alpha)
    sigma2 = np.var(trajectory.path[:, 0], ddof=1)
    return float(trajectory.variance_profile[:, 0].max() / sigma2)

counts = (2, 3, 4, 6, 10, 15, 20)
print("N_λ " + "".join(f"   α_l={alpha:<4g}" for alpha in ALPHAS))
fig, ax = plt.subplots(figsize=(7, 3.4))
grid = {alpha: [largest_relative_variance(n, alpha) for n in counts] for alpha in ALPHAS}
for i, n in enumerate(counts):
    print(f"{n:3d} " + "".join(f"   {grid[alpha][i]:9.3f}" for alpha in ALPHAS))
# the text below: the variance collapses with N_λ, sooner for smaller α_l
assert all(np.all(np.diff(grid[alpha]) <= 1e-12) for alpha in ALPHAS)
assert all(np.all(np.array(grid[a]) <= np.array(grid[b]) + 1e-12) for a, b in pairwise(ALPHAS))
for alpha in ALPHAS:
    ax.plot(counts, np.maximum(grid[alpha], 1e-6), marker="o", label=f"α_l = {alpha:g}")
ax.set(xlabel="number of waypoints $N_\\lambda$", ylabel="max variance / $\\sigma_k^2$ (floor 1e-6)",
       yscale="log", ylim=(1e-6, 2.0),
       title="The variance between waypoints collapses as $N_\\lambda$ grows")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
#
# The table reproduces the [Conventions](../docs/conventions.md#few-waypoints): at the paper's α_l = 10, 3 waypoints leave 0.88 of $\sigma_k^2$ between waypoints, 4 leave 0.60, 10 only 0.014, and 15 or more essentially nothing. Smaller α_l (longer length scales) collapses sooner, larger α_l later. Eq. 5 rescales a trajectory's variance by its own maximum, so taken alone its weights still dip to the clamp between waypoints; but the variance then says only *where* the gaps are, not how much the path spreads, and with a normaliser shared by both hands (vmwbc's convention in §III-A and B, as the authors' code did: [one normaliser](../docs/conventions.md#one-normaliser)) a hand with many waypoints beside one with few would have its small variance divided by the other's far larger maximum, and get almost no freedom at all. **The method as published suits few waypoints**, or an α_l chosen with the number of waypoints ($\alpha_l \propto N_\lambda$ keeps $l_k$ constant in index units).
#
#
# ### α_l in the balance perturbation
#
# The runs (variable weights, β = 10) with α_l ∈ {1, 3, 10, 30}; the static run does not depend on α_l (the study runs it in every variant all the same, so that the claims are checked on each pair).

# %%
by_alpha_variable = [run for run in by_alpha if run["weights"] == "variable"]
table(by_alpha_variable, ("weights", "alpha_l"))
assert all(run["tasks"]["right_hand"]["goal_reached"] and not run["balance"]["lost"]
           for run in by_alpha_variable)
margins = [run["balance"]["min_cop_margin_m"] for run in by_alpha_variable]
assert max(margins) - min(margins) < 0.01   # within a centimetre of each other
reasons.say(
    "alpha", "Every α_l from 1 to 30 reaches the goal and keeps the balance, with CoP margins "
    f"within {100 * (max(margins) - min(margins)):.1f} cm of each other. Yet small α_l does "
    f"collapse the sweep's raw variance: its largest value is {largest_variances[0]:.2e} m² at "
    f"α_l = {ALPHAS[0]:g} against {largest_variances[ALPHAS.index(10.0)]:.2e} m² at α_l = 10 "
    f"({grid[ALPHAS[0]][0]:.3f} of $\\sigma_k^2$ for two waypoints in the table above). It does "
    "not matter here because the sweep is one hand, its variance divided by its own maximum "
    "(eq. 5, no shared normaliser): the scaled variance still peaks at 1 and the y weight still "
    "drops to the clamp at every α_l (the first plot of this section). What α_l changes is how "
    f"long the weight stays low, {low_times[0]:.1f} s at α_l = {ALPHAS[0]:g} against "
    f"{low_times[-1]:.1f} s at α_l = {ALPHAS[-1]:g}, and that matters little: the balance "
    "perturbation is not sensitive to α_l. A scenario with many waypoints, or a shared "
    "normaliser, would be (previous cell).",
    holds=not balance_scenario.shared_normalizer and largest_variances[0] < largest_variances[-1]
    and all(run["tasks"]["right_hand"]["goal_reached"] and not run["balance"]["lost"]
            for run in by_alpha_variable))

# %% [markdown]
#
#
# ## 3. Success over perturbed goals
#
# `vmwbc robustness` (the study `data/studies/robustness.toml`) moves every goal of the three scenarios by 2 cm along ±x and ±y (4 variants each), runs each variant with both weightings and checks every claim of §IV on it (`vmwbc.runs.claims`). If the claims held only for the exact waypoints we chose, they would say little about the method.

# %%
robustness = load("robustness.json", "vmwbc robustness --json-dir data")
if robustness is not None:
    print("goals moved by 2 cm; in how many variants each claim holds:")
    for scenario, claims in claim_counts(robustness["variants"]).items():
        print(scenario)
        for claim, (held, total) in claims.items():
            print(f"   {held}/{total}  {claim}")
    print()
    print(f"{'scenario':25s} goal (cm)     weights   {'hands reached':36s}  fell")
    for run in runs_of(robustness):
        reached = ", ".join(f"{name} {task['goal_reached']}" for name, task in run["tasks"].items())
        goal = " ".join(f"{100 * c:+.0f}" for c in run["goal_offset"])
        print(f"{run['scenario']:25s} {goal:12s}  {run['weights']:8s}  {reached:36s}  "
              f"{run['balance']['lost']}")
    short = [f"{scenario}, \"{claim}\" ({held}/{total})"
             for scenario, claims in claim_counts(robustness["variants"]).items()
             for claim, (held, total) in claims.items() if held < total]
    display(Markdown("**Goals moved by 2 cm.** " + (
        "Every claim holds in every variant." if not short else
        "Every claim holds in every variant, except: " + "; ".join(short) + ".")))
    assert all("left-arm joints" in line for line in short)   # what the text below says

# %% [markdown]
#
# A claim that holds in 4/4 variants does not depend on the exact goal, within 2 cm; one that holds in fewer depends on the design of the scenario (the joint claim of the constrained configuration holds in none: lesson 04, section 6, reads why in its runs).
#
#
# ### Claim maps: where the claims hold
#
# Four directions are still few. The claim maps (`data/studies/map_*.toml`) move the goals on a 9 × 9 grid, 1 cm apart, over ±4 cm in x–y (and in x–z for the two-hand scenarios), 162 runs per map. Each cell is green where a claim holds; elsewhere its colour says which weighting's run made the claim fail, and how. The same maps are in [Studies](../docs/studies.md#claim-maps), with the share of cells where each claim holds within ±2 cm and within ±4 cm.

# %%
from vmwbc.studies.summaries import goal_grid_axes
from vmwbc.views.claim_maps import claim_map_figure

failing = []   # (map, claim, (held, cells) within ±2 cm and ±4 cm, runs fallen per weighting)
MAPS = ("map_constrained_configuration_xy", "map_constrained_configuration_xz",
        "map_workspace_violation_xy", "map_workspace_violation_xz", "map_balance_perturbation_xy")
for name in MAPS:
    claim_map = load(f"claim_maps/{name}.json", f"vmwbc study data/studies/{name}.toml --out "
                     f"results/{name} --json data/claim_maps/{name}.json")
    if claim_map is None:
        continue
    print(claim_map["title"])
    for claim, by_zone in zone_shares(claim_map["variants"]).items():
        print("   " + "   ".join(f"±{100 * zone:g} cm: {held:2d}/{total}" for zone, (held, total)
                                 in by_zone.items()) + f"   {claim}")
    results = claim_map["variants"]
    fell = {weights: sum(run["balance"]["lost"] for cell in results for run in cell["runs"]
                         if run["weights"] == weights) for weights in ("static", "variable")}
    print(f"   cells where the run fell: static {fell['static']}/{len(results)},"
          f" variable {fell['variable']}/{len(results)}")
    failing += [(claim_map["title"], claim, by_zone[min(by_zone)], by_zone[max(by_zone)], fell)
                for claim, by_zone in zone_shares(results).items()
                if 0 < by_zone[max(by_zone)][0] < by_zone[max(by_zone)][1]]
    display(claim_map_figure(claim_map["title"], results, goal_grid_axes(results)))
display(Markdown("**Over ±4 cm**, the claims that hold in some cells but not all (the joint claim "
                 "of the constrained configuration, which holds in none, aside): " + "; ".join(
    f"{title}: \"{claim}\" in {far[0]}/{far[1]}, {near[0]}/{near[1]} within ±2 cm (runs "
    f"fallen: static {fell['static']}, variable {fell['variable']})"
    for title, claim, near, far, fell in failing)
    + ". Each map's colours show, cell by cell, which run made a claim fail, and how."))

# %% [markdown]
# ### Pushes
#
# `vmwbc pushes` (the study `data/studies/pushes.toml`) pushes the chest sideways for 0.1 s during the balance perturbation, with forces from −120 N to +120 N, 10 N apart, with balance a task (as in the paper) and with hard sole CoP limits. A push is **survived** when the run has not fallen by its end; these runs are cut short (the cell prints when the push comes and when the runs end, against the static run's own fall without any push, section 1), so they test the push alone, not the sweep's apex. The largest push survived is the largest force below which every push of that sign was survived.

# %%
pushes = load("pushes.json", "vmwbc pushes --json-dir data")
if pushes is not None:
    print("scenario                          weights   push   largest survived (N)")
    for row in largest_pushes(pushes["variants"]):
        force = row["largest_push_survived_n"]
        print(f"{row['scenario']:33s} {row['weights']:8s}  {row['direction']:>4s}   "
              f"{'none' if force is None else f'{force:g}':>8s}")
    (push_time,) = {cell["variant"]["push"]["t"] for cell in pushes["variants"]}
    print(f"the push at t = {push_time:g} s; every run ends at t = {pushes['duration_s']:g} s; the"
          f" static run without a push falls by itself at {static_by_beta[10.0]['sim_time_s']:.2f}"
          " s (β = 10, section 1)")
    survived = {(row["scenario"], row["weights"], row["direction"]): row["largest_push_survived_n"]
               for row in largest_pushes(pushes["variants"])}
    alike = all(force == survived[(scenario, "static", direction)]
                for (scenario, _, direction), force in survived.items())
    by_setting = {scenario: {force for (name, _, _), force in survived.items() if name == scenario}
                  for scenario, _, _ in survived}
    display(Markdown(
        f"**What the pushes show.** The runs end at {pushes['duration_s']:g} s, before the static "
        f"run's own fall ({static_by_beta[10.0]['sim_time_s']:.2f} s): that is why a static run "
        "can survive a push here. "
        + ("Static and variable weights survive the same largest push in each setting, in both "
           "directions: this early in the sweep the push study does not separate them. "
           if alike else "The two weightings survive different pushes (table above). ")
        + "By setting: " + "; ".join(
            f"{scenario} {', '.join(f'{force:g} N' for force in sorted(forces))}"
            for scenario, forces in by_setting.items()) + "."))
    # what the summary says of these runs
    assert alike and min(by_setting["balance_perturbation_cop_limits"]) > max(
        by_setting["balance_perturbation"])

# %% [markdown]
# ## 4. What a strict hierarchy would do instead
#
# Eq. 4 *weights* tasks: every task pulls, in proportion to its weight, and the solution is a compromise. Footnote 1 of §II-A mentions the alternative: a **strict hierarchy**, where task 2 is solved only in the null space of task 1, so that task 1 is met as well as it can be whatever task 2 asks. The variable weights of the paper are a *soft, time-varying* priority; a hierarchy is a *hard, fixed* one.
#
# A small example is enough to see the difference. Three unknowns $x$ (think joint accelerations), two tasks of two rows each, $A_1 x = b_1$ and $A_2 x = b_2$: four equations for three unknowns, so they conflict in one direction.
#
# - **Hierarchy, 1 over 2:** $x_1 = A_1^+ b_1$, then $x = x_1 + (A_2 N_1)^+ (b_2 - A_2 x_1)$ with $N_1 = I - A_1^+ A_1$ the null-space projector of task 1.
# - **Weighting:** $\min_x\ w_1\lVert A_1x - b_1\rVert^2 + w_2\lVert A_2x - b_2\rVert^2 + \epsilon\lVert x\rVert^2$, as in eq. 4 (ε plays the role of $w_0$, the small weight of eq. 4's regularisation task $T_0$, which keeps the solution unique).

# %%
A1 = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]])
b1 = np.array([1.0, 0.0])
A2 = np.array([[1.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
b2 = np.array([0.5, 1.0])
eps = 1e-9

def hierarchy(Aa, ba, Ab, bb):
    # task a strictly above task b (null-space projection)
    xa = np.linalg.pinv(Aa) @ ba
    N = np.eye(3) - np.linalg.pinv(Aa) @ Aa
    return xa + np.linalg.pinv(Ab @ N) @ (bb - Ab @ xa)

def weighted(w1, w2):
    H = w1 * A1.T @ A1 + w2 * A2.T @ A2 + eps * np.eye(3)
    return np.linalg.solve(H, w1 * A1.T @ b1 + w2 * A2.T @ b2)

def errors(x):
    return np.linalg.norm(A1 @ x - b1), np.linalg.norm(A2 @ x - b2)

x_ls = np.linalg.lstsq(np.vstack([A1, A2]), np.concatenate([b1, b2]), rcond=None)[0]
print(f"no x meets both: the best joint residual is {np.linalg.norm(np.vstack([A1, A2]) @ x_ls - np.concatenate([b1, b2])):.4f}")
one_over_two, two_over_one = hierarchy(A1, b1, A2, b2), hierarchy(A2, b2, A1, b1)
for label, x in (("1 over 2", one_over_two), ("2 over 1", two_over_one)):
    e1, e2 = errors(x)
    print(f"hierarchy {label}: x = {np.round(x, 4) + 0.0}, errors ({e1:.4f}, {e2:.4f})")

ratios = np.logspace(-4, 4, 81)                      # w1 / w2
errs = np.array([errors(weighted(r, 1.0)) for r in ratios])
for r in (1e-4, 1e-2, 1.0, 1e2, 1e4):
    e1, e2 = errors(weighted(r, 1.0))
    print(f"weights w1/w2 = {r:7g}: errors ({e1:.4f}, {e2:.4f})")
np.testing.assert_allclose(weighted(1e4, 1.0), one_over_two, atol=1e-4)     # the limits of the weighting
np.testing.assert_allclose(weighted(1e-4, 1.0), two_over_one, atol=1e-4)

# %%
fig, ax = plt.subplots(figsize=(7, 3.4))
ax.plot(ratios, errs[:, 0], label="task 1 error (weighted)")
ax.plot(ratios, errs[:, 1], label="task 2 error (weighted)")
for x, style, label in ((one_over_two, ":", "1 over 2"), (two_over_one, "--", "2 over 1")):
    e1, e2 = errors(x)
    ax.axhline(e1, color="C0", ls=style, lw=1)
    ax.axhline(e2, color="C1", ls=style, lw=1, label=f"hierarchy {label} (both tasks)")
ax.set(xscale="log", xlabel="$w_1 / w_2$", ylabel="task error",
       title="Weighting moves continuously between the two hierarchies")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# As $w_1/w_2 \to \infty$ the weighted solution tends to the hierarchy "1 over 2", as $w_1/w_2 \to 0$ to "2 over 1", and in between it is a compromise that neither hierarchy can express. What this means for the paper's scenarios:
#
# - A **hierarchy needs the order decided in advance.** In the workspace violation (§III-B) "right hand over left hand" would let the right hand reach its goal, then (after deactivation) the left: the behaviour the variable weights found by themselves, but only because we chose the order. In the constrained configuration (§III-A) the paper's point is that the order should *change* during the motion (the paper: the right hand's weight rises 0.25 s before the left's; lesson 04 measures it); a fixed hierarchy cannot do that, and switching the order of a hierarchy mid-motion jumps from one end of the plot above to the other — a discontinuity in the solution, hence in the torques, unless it is smoothed (which is a weighting again).
# - **Balance above the hand** (§III-C) would never let the sweep tip the robot, with any β: the hand would only move in what balance leaves free. That is safe, but it is not what the paper studies: a weighting lets a low-variance (important) moment of the hand borrow some balance margin, a hierarchy never does.
# - A hierarchy costs one QP per level (or a lexicographic solver), where eq. 4 is one QP per step.
#
# ## 5. Where the method fails: all tasks need low variance at once
#
# §V is candid: "High task variance allows one to handle conflicts between tasks but provides no guarantee that the tasks will be accomplished. If an incompatibility occurs when all tasks require low variance, or high priority, then our method will not work." Variable weights help only if the conflict happens while one of the tasks has variance to give.
#
# We build that case from the workspace violation (§III-B): two goals placed further apart than the arms can span standing (its design). In §III-B itself the conflict falls while the hands hold their goals, between waypoints, with variance to give; the cell below reads from its stored run (the centre of its claim map: goals not moved) why the right hand wins there.

# %%
stored = load("claim_maps/map_workspace_violation_xy.json", "vmwbc study "
              "data/studies/map_workspace_violation_xy.toml")
(design,) = [cell for cell in stored["variants"] if not any(cell["variant"]["goal_offset"])]
(design_run,) = [run for run in design["runs"] if run["weights"] == "variable"]
violation = load_scenario("workspace_violation")
reasons.say("wins", *conflict_reason(read_conflict(violation, robot, q0, design_run["tasks"]),
                                     violation.shared_normalizer))

# %% [markdown]
# The case §V describes is a conflict in which no task has variance to give that the other has not. We build it with two hands whose weights are the same at every instant, written down in `data/scenarios/conflict_together.toml` and `conflict_staggered.toml` (fixed there, independent of the tuning of `workspace_violation.toml`). Here we time both trajectories **together** (the same waypoint times for both hands, printed below): the two hands' variance profiles, hence their weights, should then be the same at every instant. For contrast, the same goals **staggered**, the right hand's trajectory shorter than the left's.

# %%
CONFLICTS = {}   # by how much earlier the right hand's trajectory ends, s
for name in ("conflict_together", "conflict_staggered"):
    scenario = load_scenario(name)
    ends = {spec.name: float(spec.times[-1]) for spec in scenario.hands}
    CONFLICTS[round(ends["left_hand"] - ends["right_hand"], 6)] = scenario
    print(scenario.describe())
t_c = np.linspace(0.0, 7.0, 701)
for stagger, scenario in CONFLICTS.items():
    left, right = hand_tasks(scenario, robot, q0, "variable")
    w_l = np.array([left.weighting(s) for s in t_c])
    w_r = np.array([right.weighting(s) for s in t_c])
    gap = np.abs(w_l - w_r).max()
    print(f"right hand {stagger:g} s ahead: max |W_left − W_right| = {gap:.1e}; lowest y weight:"
          f" left {w_l[:, 1].min():.3f} at {t_c[np.argmin(w_l[:, 1])]:.2f} s, right"
          f" {w_r[:, 1].min():.3f} at {t_c[np.argmin(w_r[:, 1])]:.2f} s")
    assert gap < 1e-3 if stagger == 0.0 else gap > 0.5   # as the text below says

fig, axes = plt.subplots(1, 2, figsize=(10, 3.4), sharey=True)
for ax, (stagger, scenario) in zip(axes, CONFLICTS.items(), strict=True):
    left, right = hand_tasks(scenario, robot, q0, "variable")
    ax.plot(t_c, [left.weighting(s)[1] for s in t_c], label="left hand, y")
    ax.plot(t_c, [right.weighting(s)[1] for s in t_c], ls="--", label="right hand, y")
    ax.set(xlabel="t (s)", title="timed together" if stagger == 0.0 else
           f"right hand {stagger:g} s ahead")
axes[0].set(ylabel="weight (β = 1)")
axes[0].legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# The two weights differ by less than $10^{-3}$ when the trajectories are timed together (the robot is not exactly left–right symmetric, nor are its start positions), and by most of their range when staggered, the right hand's trajectory ending earlier (the times printed above). The stored runs of both timings, with both weightings (the study `data/studies/conflict.toml`):

# %%
print("timing     weights   left: reached  min dist (cm)   right: reached  min dist (cm)   fell")
for run in conflict:
    left, right = run["tasks"]["left_hand"], run["tasks"]["right_hand"]
    print(f"{run['scenario'].removeprefix('conflict_'):10s} {run['weights']:8s}  "
          f"{left['goal_reached']!s:>13s}  {cm(left['min_goal_distance_m']):>13s}   "
          f"{right['goal_reached']!s:>14s}  {cm(right['min_goal_distance_m']):>13s}   "
          f"{run['balance']['lost']}")

together = {run["weights"]: run for run in conflict if run["scenario"] == "conflict_together"}
gap = max(abs(together["static"]["tasks"][h]["final_goal_distance_m"]
              - together["variable"]["tasks"][h]["final_goal_distance_m"]) for h in together["static"]["tasks"])
print(f"\ntimed together: final distances, static vs variable, differ by {100 * gap:.1f} cm at most")
print("timed together, smallest CoP margin: " + ", ".join(
    f"{weights} {100 * run['balance']['min_cop_margin_m']:.2f} cm" for weights, run in together.items()))
# what the text below says of these runs
for run in conflict:
    hands = run["tasks"].values()
    if run["scenario"] == "conflict_together":
        assert not any(task["goal_reached"] for task in hands)
        assert all(0.03 < task["final_goal_distance_m"] < 0.04 for task in hands)
    else:
        right, left = run["tasks"]["right_hand"], run["tasks"]["left_hand"]
        assert right["deactivated_at_s"] < left["reached_at_s"] and not run["balance"]["lost"]
        print(f"staggered, {run['weights']}: right hand deactivated at"
              f" {right['deactivated_at_s']:.2f} s, left hand reached at {left['reached_at_s']:.2f} s")
assert (together["variable"]["balance"]["min_cop_margin_m"]
        > together["static"]["balance"]["min_cop_margin_m"])

# %% [markdown]
#
# **Timed together, static and variable weights fail the same way**: neither hand gets within 3 cm of its goal, both stop about 3.5 cm short (the table), held between the two goals as the static run of §IV-B is. The variable weights do dip, between the waypoints (the plot: both y weights fall to the clamp), but the two hands' weights are equal at every instant (the gap printed under the plot): at no instant does one hand weigh more than the other, so nothing breaks the tie and the variable weights end in the same compromise as the static ones. The one difference between the two runs is along the way (the variable run perturbs balance less: a larger CoP margin), not at the end.
#
# **Staggered, both weightings succeed**: the right hand gets there first, is deactivated, and the left follows. What resolves this conflict is the *timing of the plan*, not the weights — which is §V's conclusion: when all tasks need low variance at once, "some form of planning must occur".
#
#
# ## Summary
#
#
# - **β** (eq. 6, it divides): in the balance perturbation, static weights fall for β = 1, 3 and the paper's 10, and survive only at β = 30; variable weights reach the goal and keep the balance from β = 1 to 30. At the apex of the sweep they lower the hand's weight 100× whatever β is.
# - **α_l** (eq. 13): the balance perturbation succeeds with variable weights for α_l from 1 to 30. α_l matters when there are many waypoints: at α_l = 10 the variance between waypoints is 0.88 of $\sigma_k^2$ with 3 waypoints, 0.014 with 10, and essentially 0 from 15 — the method as published suits few waypoints.
# - **Perturbed goals**: with the goals moved by 2 cm every claim of §IV holds in every variant but the joint claim of the constrained configuration, which holds in none; the claim maps show where each holds over ±4 cm (section 3).
# - **Pushes**: the push runs end before the static run's own fall; static and variable weights survive the same largest push, and hard sole CoP limits a larger one (section 3).
# - **A strict hierarchy** is the limit of the weighting as the weight ratio goes to infinity; it needs the order fixed in advance and jumps when the order is switched, where (variable) weights move continuously between orders.
# - **The failure §V admits is real**: two hands timed together have the same weights at every instant; static and variable weights then give the same failure. Re-timing the plan resolves it, for both weightings.
#

# %%
print(reasons.summary())
