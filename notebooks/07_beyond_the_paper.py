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
# *Lober, Padois, Sigaud (2015), §II-A (footnote 1: strict hierarchies), §II-C (β, eq. 6), §II-D (α_l, eq. 13), §IV and §V ("If an incompatibility occurs when all tasks require low variance, or high priority, then our method will not work").*
#
# The paper shows three scenarios, each with one setting of its parameters. This notebook asks what the paper does not:
#
# 1. **How sensitive is the balance perturbation (§III-C) to β and to α_l?** The paper uses β = 10 and α_l = 10 and shows one run of each weighting.
# 2. **Do the claims survive goals moved?** Three hand-picked scenarios could be lucky. We move the goals by 2 cm in four directions, then over claim maps: 9 × 9 grids of goals over ±4 cm.
# 3. **How does a strict hierarchy differ from a weighting?** Footnote 1 of §II-A mentions it and moves on. This lesson compares the two on a small least-squares example; it runs no scenario under a strict hierarchy ([lesson 08](08_strict_or_soft.ipynb) does).
# 4. **Where can the method not help?** §V says it will not work when an incompatibility occurs while all tasks require low variance, or high priority. We build a case we can measure: two tasks the variance weights alike.
#
# The studies hold hundreds of runs, each a full simulation, so the runs are not made here: this notebook loads their stored results (the first cell prints how long a stored run of the balance perturbation took).
#
# Each study is a file in `data/studies/`: a base scenario, and axes whose product gives the variants. Each variant is run with static and with variable weights, and the claims of §IV are checked on each pair. One engine, `vmwbc study`, runs the studies and writes their results into `data/`; `tests/test_beyond_data.py` re-runs a sample and checks that it matches.
#
# The cheap parts — variance profiles, weights, a small least-squares example — are computed here directly.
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

from vmwbc import WaypointTrajectory, hand_tasks, load_posture, load_robot, load_scenario
from vmwbc.package_data import data_file
from vmwbc.runs.monitor import MAX_FOOT_TILT_DEG, MAX_WAIST_DROP_M
from vmwbc.studies.study import load_study
from vmwbc.studies.summaries import claim_counts, largest_pushes, zone_shares
from vmwbc.views.conflict import read_conflict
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
# Eq. 6 sets the weights $W = \mathrm{diag}(1 - \bar\sigma^2)/\beta$, where $\bar\sigma^2$ is the **scaled variance**: the trajectory's variance divided by its largest value (eq. 5), between 0 and 1. **β divides** ([Conventions](../docs/conventions.md#beta-divides)). The paper's sentence after eq. 6 says the opposite, that β < 1 makes a task less important; its balance scenario, "ZMP balancing being 10x more important than the right hand task" with β = 10, agrees with the formula.
#
# In the balance perturbation the balancing task has weight 1. The paper calls it "Zero Moment Point (ZMP) balancing"; its objective is "to maintain the Center of Pressure, or CoP, (x, y) coordinates at $(0, 0)$, its initial position". The **CoP** (centre of pressure) is the ground point through which the ground's push on the soles acts (lesson 06 builds the task). So β is the ratio *balance : hand*. Static weights are the same formula with the variance forced to zero: $W = I/\beta$ at every instant.
#
# We ran the scenario (`data/scenarios/balance_perturbation.toml`, lesson 06: a wide sweep of the right hand out to its right, then in to a goal in front of the chest) with β ∈ {1, 3, 10, 30}, static and variable, α_l = 10. For each run the table gives: was the goal reached (the hand within the 3 cm goal margin at some instant), how close the hand came, did the robot fall (a foot tilted more than 5° or the waist dropped more than 5 cm; the run then stops), the largest foot tilt, and the smallest margin of the CoP to the edge of the **polygon of support** (the convex hull of the soles' corners; negative: the CoP left it).

# %%
def table(runs, columns):
    # one line per run: the case columns, then the hand's and the balance's figures
    print("".join(f"{c:>9s}" for c in columns)
          + "  reached  min dist (cm)  fell  tilt (°)  min CoP margin (cm)")
    for run in runs:
        (hand,) = run["tasks"].values()
        print("".join(f"{run[c]:>9g}" if isinstance(run[c], float) else f"{run[c]:>9s}"
                      for c in columns)
              + f"  {hand['goal_reached']!s:7s}  {cm(hand['min_goal_distance_m']):>13s}"
              + f"  {run['balance']['lost']!s:5s} {run['balance']['max_foot_tilt_deg']:8.1f}"
              + f" {cm(run['balance']['min_cop_margin_m']):>20s}")

balance_scenario = load_scenario("balance_perturbation")
print(f"α_l = {balance_scenario.hands[0].alpha_l:g}; balancing's weight"
      f" {balance_scenario.balance.cop_weight:g}; goal margin"
      f" {balance_scenario.goal_margin * 100:g} cm; a fall: a foot tilted more than"
      f" {MAX_FOOT_TILT_DEG:g}° or the waist dropped more than {MAX_WAIST_DROP_M * 100:g} cm")
table(by_beta, ("weights", "beta"))

# what the text below says of this table
static_by_beta = {run["beta"]: run for run in by_beta if run["weights"] == "static"}
fell = [beta for beta, run in static_by_beta.items() if run["balance"]["lost"]]
assert fell == [1.0, 3.0, 10.0] and static_by_beta[30.0]["tasks"]["right_hand"]["goal_reached"]
assert all(static_by_beta[beta]["tasks"]["right_hand"]["min_goal_distance_m"] > 0.16
           and static_by_beta[beta]["balance"]["min_cop_margin_m"] > 0
           and static_by_beta[beta]["balance"]["max_foot_tilt_deg"] > 5 for beta in fell)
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
# **Static weights fall at each β tried up to the paper's 10** (1, 3 and 10) and survive at β = 30. Each of those runs stops at its fall, a foot tilted past 5° (the table's tilt column), while the net CoP is still inside the polygon of support: the margin printed is positive. §IV-C says the CoP moves outside the polygon; on this robot it has not when the robot falls (lesson 06 looks at each sole on its own). The cell below says when they fall, against the sweep's **apex** (its rightmost point), and how close the hand came before.
#
# Read the right panel with care: a static run that fell stopped at its fall, between 3.0 and 3.5 s in (the cell below prints when), so its smallest CoP margin is taken over a shorter run than that of a variable run, which goes on to the end.
#
# At β = 30, the hand 30× less important than balance, the static robot stays up, and its hand still reaches the goal: the goal is reachable, as every variable run shows by reaching it.
#
# **Variable weights reach the goal and keep the balance at every β tried, from 1 to 30**, even at β = 1 where the hand weighs as much as balance. Where the sweep's variance is high, the y weight falls to $(1-0.99)/\beta$, a factor 100 below its static value 1/β whatever β is. The 0.99 is the paper's bound on the scaled variance (§II-C: "0.99 is used in this study"), **the clamp**. So the paper's choice β = 10 is not delicate for the variable weights; for the static ones it sits in the failing range, which is what the comparison of §IV-C needs. The CoP margin of the variable runs grows with β (the table): the smaller the hand's weight, the less the balance is moved.
#

# %%
robot = load_robot()
q0 = robot.standing_configuration(load_posture())
(sweep_task,) = hand_tasks(balance_scenario, robot, q0, "variable")
apex = float(sweep_task.trajectory.sample_times[np.argmin(sweep_task.trajectory.path[:, 1])])
falls = {beta: run["sim_time_s"] for beta, run in static_by_beta.items() if run["balance"]["lost"]}
reasons.say("apex", "§IV-C puts the cause at the apex; on this robot the static runs fall "
            "before it, at "
            + ", ".join(f"{t_fall:.2f} s (β = {beta:g})" for beta, t_fall in falls.items())
            + f", all before the sweep's apex (its rightmost point) at {apex:.2f} s. Lesson 06 "
            "prints what the hand asks for at the fall (β = 10).",
            holds=bool(falls) and max(falls.values()) < apex)
start = float(np.linalg.norm(sweep_task.trajectory.path[0] - sweep_task.trajectory.path[-1]))
closest = min(static_by_beta[beta]["tasks"]["right_hand"]["min_goal_distance_m"] for beta in falls)
print(f"the hand starts {100 * start:.1f} cm from its goal; the static runs that fell came no"
      f" closer than {100 * closest:.1f} cm"
      + (": they fell before the hand had come any nearer" if closest > start - 0.001 else ""))

# %% [markdown]
# ## 2. Sensitivity to α_l: first the variance profile itself
#
# The trajectory's variance is that of a **Gaussian process** (GP, eqs. 7–13, lesson 01): a probabilistic interpolation through the waypoints, exact at them and uncertain between them. With $N_\lambda$ the number of waypoints, α_l sets the GP's length scale (eq. 13, §II-D), $l_k = N_\lambda/\alpha_l$, in units of the waypoint index (whose spacing is 1). It acts on the variance profile before any simulation, so we can look at it directly: it is cheap. Static weights do not depend on it at all.
#
# **The sweep of §III-C** has two waypoints ($N_\lambda = 2$: start and goal). Eq. 5 divides the variance by its own maximum, so whatever α_l, the scaled variance peaks at 1 and the weight drops to the clamp, $(1 - 0.99)/\beta$; α_l decides *how long* the weight stays low. Small α_l (long length scale) gives a smooth bump, low only around the middle; large α_l (short length scale) makes the variance rise to its plateau right after the start and fall only right before the goal: the hand is almost free for most of the sweep (the times printed below).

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
print(f"the sweep lasts {sweep:g} s")
assert low_times[0] < sweep / 4 < sweep / 2 < low_times[-1]   # small α_l, most of the sweep at large


# %% [markdown]
# **Many waypoints, and the raw variance** ([Conventions](../docs/conventions.md#few-waypoints)). $l_k = N_\lambda/\alpha_l$ grows with $N_\lambda$ while the spacing between waypoints stays 1. Once the length scale is wider than the gaps, the GP interpolates between waypoints almost exactly, and the variance between them is small.
#
# We measure the largest variance between waypoints relative to $\sigma_k^2$ (eq. 12: the variance of the path's positions along DoF k), on a straight 0.3 m path cut into $N_\lambda$ equal segments.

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
# The table reproduces the [Conventions](../docs/conventions.md#few-waypoints): at the paper's α_l = 10, 3 waypoints leave 0.876 of $\sigma_k^2$ between waypoints, 4 leave 0.598, 10 only 0.014, and 15 or more 0.000 to the digits printed. Smaller α_l (longer length scales) collapses sooner, larger α_l later.
#
# This is the raw variance only. Eq. 5 rescales a trajectory's variance by its own maximum, so taken alone its weights still dip to the clamp between waypoints, however small that maximum. What a collapsed variance does to a run is not run here.
#
# In the workspace violation (§III-B, asserted in section 5) the package divides both hands' variances by one shared maximum, where the paper's eq. 5 divides each trajectory's by its own: the package's choice ([one normaliser](../docs/conventions.md#one-normaliser)). What that does to a hand with many waypoints beside one with few is not run here either.
#
#
# ### α_l in the balance perturbation
#
# The runs with α_l ∈ {1, 3, 10, 30}, both weightings, at the β printed below. Static weights do not depend on α_l: the study runs the static run in every variant all the same, so that the claims are checked on each pair, and its rows are alike.

# %%
print(f"β = {balance_scenario.hands[0].beta:g} (the scenario's)")
table(by_alpha, ("weights", "alpha_l"))
by_alpha_variable = [run for run in by_alpha if run["weights"] == "variable"]
static_rows = {(run["tasks"]["right_hand"]["min_goal_distance_m"], run["sim_time_s"],
                run["balance"]["min_cop_margin_m"]) for run in by_alpha if run["weights"] == "static"}
assert len(static_rows) == 1   # the static run is the same in every variant
assert all(run["tasks"]["right_hand"]["goal_reached"] and not run["balance"]["lost"]
           for run in by_alpha_variable)
margins = [run["balance"]["min_cop_margin_m"] for run in by_alpha_variable]
assert max(margins) - min(margins) < 0.01   # within a centimetre of each other
reasons.say(
    "alpha", "Every α_l from 1 to 30 reaches the goal and keeps the balance, with CoP margins "
    f"within {100 * (max(margins) - min(margins)):.1f} cm of each other. Yet small α_l does "
    f"collapse the sweep's raw variance: its largest value is {largest_variances[0]:.2e} m² at "
    f"α_l = {ALPHAS[0]:g} against {largest_variances[ALPHAS.index(10.0)]:.2e} m² at α_l = 10 "
    f"({grid[ALPHAS[0]][0]:.3f} of $\\sigma_k^2$ for two waypoints in the table above). The "
    "sweep is one hand, its variance divided by its own maximum (eq. 5, no shared normaliser), "
    "so its scaled variance still peaks at 1 and its y weight still drops to the clamp at every "
    "α_l (the first plot of this section). What α_l changes is how long the weight stays low, "
    f"{low_times[0]:.1f} s at α_l = {ALPHAS[0]:g} against {low_times[-1]:.1f} s at "
    f"α_l = {ALPHAS[-1]:g}, and over that range the runs' outcome does not change. Whether a "
    "scenario with many waypoints, or a shared normaliser, would change is not run here.",
    holds=not balance_scenario.shared_normalizer and largest_variances[0] < largest_variances[-1]
    and all(run["tasks"]["right_hand"]["goal_reached"] and not run["balance"]["lost"]
            for run in by_alpha_variable))

# %% [markdown]
#
#
# ## 3. Success over perturbed goals
#
# `vmwbc robustness` (the study `data/studies/robustness.toml`) moves every goal of the three scenarios by 2 cm along ±x and ±y (4 variants each), runs each variant with both weightings and checks every claim of §IV on it (`vmwbc.runs.claims`). If the claims held only for the exact waypoints we chose, they would say little about the method.
#
# One word in the claims: in the workspace violation (§III-B) a hand within the goal margin of its goal is **deactivated**, its weight 0 from then on (in the paper, "the object has been picked").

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
# A claim that holds in 4/4 variants survived these four moves of 2 cm. That is weaker than holding for every goal within 2 cm: the claim maps below test 25 goals within ±2 cm. The joint claim of the constrained configuration holds in none of the four; the maps print whether it holds at their centre, the goals not moved (lesson 04, section 6, reads its runs).
#
#
# ### Claim maps: where the claims hold
#
# Four directions are still few. The claim maps (`data/studies/map_*.toml`) move the goals on a 9 × 9 grid, 1 cm apart, over ±4 cm in x–y (and in x–z for the two-hand scenarios), 162 runs per map. Each cell is green where a claim holds; elsewhere its colour says which weighting's run made the claim fail, and how. Apart from green, colours are given per figure, from the outcomes that figure holds: read each figure's own legend, since one colour may mean two outcomes in two figures. The same maps are in [Studies](../docs/studies.md#claim-maps), with the share of cells where each claim holds within ±2 cm and within ±4 cm.

# %%
from vmwbc.studies.summaries import goal_grid_axes
from vmwbc.views.claim_maps import claim_map_figure

falls, at_centre = [], []   # maps where one weighting falls more; claims failing at the centre
variable_shares = {}   # per map: (cells where the variable claim holds, cells), over ±4 cm
near_misses = []   # (map, claim, held, cells) of claims failing in some cell within ±2 cm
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
    (centre,) = [cell for cell in results if not any(cell["variant"]["goal_offset"])]
    print("   at the centre (goals not moved): " + "; ".join(
        f"{claim['claim'].split(':')[0]} {'holds' if claim['holds'] else 'does NOT hold'}"
        for claim in centre["claims"]))
    falls += [(claim_map["title"], fell)] if fell["variable"] != fell["static"] else []
    (variable_shares[claim_map["title"]],) = [
        by_zone[max(by_zone)] for claim, by_zone in zone_shares(results).items()
        if claim.startswith("variable:")]
    at_centre += [(claim_map["title"], claim["claim"]) for claim in centre["claims"]
                  if not claim["holds"]]
    near_misses += [(claim_map["title"], claim, *by_zone[min(by_zone)])
                    for claim, by_zone in zone_shares(results).items()
                    if 0 < by_zone[min(by_zone)][0] < by_zone[min(by_zone)][1]]
    display(claim_map_figure(claim_map["title"], results, goal_grid_axes(results)))
display(Markdown(
    "**Within ±2 cm**, claims that fail in some of the 25 cells: " + "; ".join(
        f"{title}: \"{claim}\" {held}/{cells}" for title, claim, held, cells in near_misses)
    + ".\n\n**At the centre**, the goals not moved, these claims do not hold: " + "; ".join(
        f"{title}: \"{claim}\"" for title, claim in at_centre)
    + ". A claim that fails at the centre is not reproduced at the scenario's own goals."
    + "\n\n**Falls**, where one weighting falls in more cells than the other: " + "; ".join(
        f"{title}: static {fell['static']}, variable {fell['variable']}" for title, fell in falls)
    + ".\n\n**Against the method**, over ±4 cm: the variable run falls in more cells than the "
    "static one in " + "; ".join(
        f"{title} ({fell['variable']} against {fell['static']})" for title, fell in falls
        if fell["variable"] > fell["static"])
    + ". The variable claim holds in fewer than three cells in four in " + "; ".join(
        f"{title} ({held}/{cells})" for title, (held, cells) in variable_shares.items()
        if held < 0.75 * cells)
    + ". These maps do not show why."))
# what the summary and the text above say of the maps
every_move = {(scenario, claim) for scenario, claims in claim_counts(robustness["variants"]).items()
              for claim, (held, total) in claims.items() if held == total}
assert any(title.startswith(scenario) and claim == held_claim for title, claim, _, _ in near_misses
           for scenario, held_claim in every_move)   # 4/4 in the 2 cm study, not in every cell
assert [title for title, fell in falls if fell["variable"] > fell["static"]] == [
    "workspace_violation, goals moved over ±4 cm in x–y"]   # the summary
assert {claim for _, claim in at_centre} == {
    claim for claim, (held, total) in claim_counts(robustness["variants"])[
        "constrained_configuration"].items() if held == 0}

# %% [markdown]
# ### Pushes
#
# `vmwbc pushes` (the study `data/studies/pushes.toml`) pushes the chest sideways during the balance perturbation (`vmwbc.sim.pushes.Push` applies its force at the chest link; the forces, their axis, the push's length and the scenarios' β are printed below). The paper has no pushes. The study runs them in two settings: balance as a task, as in the paper's scenario, and with **hard sole CoP limits**, the package's variant in which a constraint of the QP holds each sole's CoP inside that sole (lesson 06, section 6).
#
# A push is **survived** when the run has not fallen by its end. These runs are cut short: the cell prints when the push comes and when the runs end, against the static run's own fall without any push (section 1). The largest push survived is the largest force below which every push of that sign was survived.

# %%
pushes = load("pushes.json", "vmwbc pushes --json-dir data")
if pushes is not None:
    print("scenario                          weights   push   largest survived (N)")
    for row in largest_pushes(pushes["variants"]):
        force = row["largest_push_survived_n"]
        print(f"{row['scenario']:33s} {row['weights']:8s}  {row['direction']:>4s}   "
              f"{'none' if force is None else f'{force:g}':>8s}")
    (push_time,) = {cell["variant"]["push"]["t"] for cell in pushes["variants"]}
    (push_length,) = {cell["variant"]["push"]["duration"] for cell in pushes["variants"]}
    (push_axis,) = {cell["variant"]["push"]["axis"] for cell in pushes["variants"]}
    forces = sorted({cell["variant"]["push"]["force"] for cell in pushes["variants"]})
    print(f"forces from {forces[0]:g} N to {forces[-1]:g} N, {np.diff(forces).min():g} N apart,"
          f" along world {push_axis}, each for {push_length:g} s; β = " + ", ".join(
              f"{load_scenario(name).hands[0].beta:g} ({name})"
              for name in sorted({cell["variant"]["scenario"] for cell in pushes["variants"]})))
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
# ## 4. A strict hierarchy against a weighting, on a toy example
#
# Eq. 4 *weights* tasks: every task pulls, in proportion to its weight, and the solution is a compromise. Footnote 1 of §II-A mentions the alternative: "It is also common to resolve this optimization hierarchically in order of task priority, projecting the lower priority tasks into the null space of the higher priority tasks." In such a **strict hierarchy** task 2 is solved only in the null space of task 1, so that task 1 is met as well as it can be whatever task 2 asks. The variable weights of the paper are a *soft, time-varying* priority; a hierarchy is a *hard, fixed* one.
#
# This section is a small least-squares example, not a run of the robot. The package has a strict-priority controller ([Conventions](../docs/conventions.md#strict-priorities)), but this lesson runs no scenario with it.
#
# The example: Three unknowns $x$ (think joint accelerations), two tasks of two rows each, $A_1 x = b_1$ and $A_2 x = b_2$: four equations for three unknowns, so they conflict in one direction.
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
for x, at, marker, label in ((one_over_two, ratios[-1], "s", "1 over 2, at the right end"),
                             (two_over_one, ratios[0], "D", "2 over 1, at the left end")):
    e1, e2 = errors(x)   # each hierarchy's two errors, drawn where the weighting tends to it
    ax.plot([at, at], [e1, e2], ls="none", marker=marker, mfc="none", mec="k", ms=9,
            label=f"hierarchy {label} (tasks 1 and 2)")
ax.set(xscale="log", xlabel="$w_1 / w_2$", ylabel="task error",
       title="Weighting moves continuously between the two hierarchies")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# As $w_1/w_2 \to \infty$ the weighted solution tends to the hierarchy "1 over 2", as $w_1/w_2 \to 0$ to "2 over 1" (both asserted above), and in between it is a compromise that neither hierarchy gives.
#
# What would this mean for the paper's scenarios? None of the following is tested here: they are questions for runs this lesson does not make ([lesson 08](08_strict_or_soft.ipynb) makes strict runs with balance above the hands, and one with the left hand above the right).
#
# - A hierarchy needs its order decided in advance. In the workspace violation (§III-B), would "right hand over left hand" let the right hand reach its goal, then, once it is deactivated, the left?
# - Of the constrained configuration the paper reports (§IV-A) that "the right hand task weight increases approximately 0.25s prior to the left hand weight" (lesson 04 measures it); a fixed order cannot change during the motion. What would switching a hierarchy's order mid-motion do to the robot's torques?
# - With balance above the hand (§III-C), could the sweep still tip the robot, at some β?
#
# The toy above projects each task into the null space of the one above. The package's strict-priority controller instead solves one QP per level, a cascade in which each level minimises its own tasks' cost while keeping the levels above at their optimum ([Conventions](../docs/conventions.md#strict-priorities)); eq. 4 is one QP per step.
#
# ## 5. Where the method cannot help: two tasks weighted alike
#
# §V is candid: "High task variance allows one to handle conflicts between tasks but provides no guarantee that the tasks will be accomplished. If an incompatibility occurs when all tasks require low variance, or high priority, then our method will not work."
#
# First, the conflict the paper does show: the workspace violation (§III-B), two goals placed further apart than the arms can span standing (the scenario's design, [Conventions](../docs/conventions.md#designs)), each hand **deactivated** at its goal (section 3).
#
# The paper says only "The trajectories pass through waypoints at the beginning, middle and end of the movements." In the package's scenario file each hand reaches its goal at its middle waypoint and holds it until its last waypoint, at the same point (printed below). The conflict falls in that hold, between two waypoints, where the variance is not zero.
#
# The package divides both hands' variances by one shared maximum, where the paper's eq. 5 divides each trajectory's by its own: the package's choice ([one normaliser](../docs/conventions.md#one-normaliser)). The cell below reads from the stored run of §III-B (the centre of its claim map: goals not moved) which hand wins there, and why.

# %%
stored = load("claim_maps/map_workspace_violation_xy.json", "vmwbc study "
              "data/studies/map_workspace_violation_xy.toml")
(design,) = [cell for cell in stored["variants"] if not any(cell["variant"]["goal_offset"])]
(design_run,) = [run for run in design["runs"] if run["weights"] == "variable"]
violation = load_scenario("workspace_violation")
for spec in violation.hands:
    print(f"{spec.name}: waypoints at {spec.times} s, the last two {spec.waypoints.tolist()} m")
c = read_conflict(violation, robot, q0, design_run["tasks"])
win, lose = c.first.replace("_", " "), c.other.replace("_", " ")
reasons.say("wins", f"The {win} wins, not because its trajectory ends first: it "
            f"is deactivated at {c.stop:.2f} s, before either trajectory ends (the {win}'s at "
            f"{c.ends[c.first]:g} s, the {lose}'s at {c.ends[c.other]:g} s). From {c.start:g} s, when both references "
            f"reach their goals, to that deactivation, the mean y weights are {win} {c.mean_y[c.first]:.3f} "
            f"against {lose} {c.mean_y[c.other]:.3f}. The shared maximum is the {lose}'s "
            f"({c.largest_variance[c.other]:.2e} m² against {c.largest_variance[c.first]:.2e} m²), "
            f"so the {lose}'s scaled variance peaks at 1 (clamped to 0.99) and the {win}'s only at "
            f"{c.largest_variance[c.first] / c.largest_variance[c.other]:.2f}: the {lose}'s "
            "weight can fall the lower. Whether "
            "that weight difference is what makes the winner win is not run here (lesson 05 runs "
            "each hand with its own maximum).",
            holds=violation.shared_normalizer and c.stop < min(c.ends.values())
            and c.mean_y[c.first] > c.mean_y[c.other]
            and c.largest_variance[c.other] > c.largest_variance[c.first])

# %% [markdown]
# §V's case, all tasks needing low variance at once, is not one we can time exactly. A case we can measure: a conflict in which the variance gives neither task priority over the other, two hands whose weights are the same at every instant, written down in `data/scenarios/conflict_together.toml` and `conflict_staggered.toml`. These have goals and timings of their own (printed below), not the workspace violation's (printed above). Here we time both trajectories **together** (the same waypoint times for both hands, printed below): the two hands' variance profiles, hence their weights, should then be the same at every instant. For contrast, the same goals **staggered**, the right hand's trajectory shorter than the left's.

# %%
CONFLICTS = {}   # by how much earlier the right hand's trajectory ends, s
for name in ("conflict_together", "conflict_staggered"):
    scenario = load_scenario(name)
    ends = {spec.name: float(spec.times[-1]) for spec in scenario.hands}
    CONFLICTS[round(ends["left_hand"] - ends["right_hand"], 6)] = scenario
    print(scenario.describe())
t_c = np.arange(0.0, max(s.duration for s in CONFLICTS.values()) + 1e-9, 0.01)  # every 10 ms
for stagger, scenario in CONFLICTS.items():
    left, right = hand_tasks(scenario, robot, q0, "variable")
    w_l = np.array([left.weighting(s) for s in t_c])
    w_r = np.array([right.weighting(s) for s in t_c])
    gap = np.abs(w_l - w_r).max()
    if stagger == 0.0:
        print(f"start positions: left {left.trajectory.path[0]}, right {right.trajectory.path[0]}"
              " m")
    print(f"right hand {stagger:g} s ahead: max |W_left − W_right| = {gap:.1e}, of weights from"
          f" {min(w_l.min(), w_r.min()):.2f} to {max(w_l.max(), w_r.max()):.2f}; lowest y weight:"
          f" left {w_l[:, 1].min():.3f} at {t_c[np.argmin(w_l[:, 1])]:.2f} s, right"
          f" {w_r[:, 1].min():.3f} at {t_c[np.argmin(w_r[:, 1])]:.2f} s")
    spread = max(w_l.max(), w_r.max()) - min(w_l.min(), w_r.min())
    assert gap < 1e-3 if stagger == 0.0 else 0.4 < gap / spread < 0.6   # the text below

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
# The two weights differ by less than $10^{-3}$ (sampled every 10 ms over the whole runs) when the trajectories are timed together, not exactly zero: the hands' start positions (printed) are not exact mirror images, so neither are their paths. Staggered, the right hand's trajectory ending earlier (the times printed above), they differ by about half their range. The stored runs of both timings, with both weightings (the study `data/studies/conflict.toml`):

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
print("\ntimed together, final distance to goal: " + "; ".join(
    f"{weights} " + ", ".join(f"{hand.split('_')[0]} {100 * task['final_goal_distance_m']:.1f} cm"
                              for hand, task in run["tasks"].items())
    for weights, run in together.items()))
print(f"timed together: final distances, static vs variable, differ by {100 * gap:.1f} cm at most")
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
# **Timed together, static and variable weights fail the same way**: neither hand gets within the 3 cm goal margin, and each ends between 3 and 4 cm from its goal (the final distances printed). The variable weights do dip between the waypoints (the plot: both y weights fall to the clamp), but the two hands' weights stay within $10^{-3}$ of each other (max |W_left − W_right|, printed above the plot): nothing breaks the tie, and the variable weights end in the same compromise as the static ones. Of what the lines above compare, the two runs differ in the CoP margin along the way (larger for the variable run), not in the final distances.
#
# **Staggered, both weightings succeed**: the right hand gets there first, is deactivated, and the left follows (the times printed). Here the *timing of the plan*, not the weights, resolves the conflict. §V also points to planning ("some form of planning must occur"), there in the sense of its ref. [17], optimising the tasks over their entire execution, not re-timing waypoints.
#
#
# ## Summary
#
#
# - **β** (eq. 6, it divides): in the balance perturbation, static weights fall for β = 1, 3 and the paper's 10, and survive only at β = 30; variable weights reach the goal and keep the balance from β = 1 to 30. Where the sweep's variance is high they lower the hand's y weight 100× (the clamp), whatever β is.
# - **α_l** (eq. 13): the balance perturbation succeeds with variable weights for α_l from 1 to 30. With many waypoints the raw variance between waypoints collapses: at α_l = 10 it is 0.876 of $\sigma_k^2$ with 3 waypoints, 0.014 with 10, and 0.000 from 15. What that does to a run is not run here.
# - **Perturbed goals**: with the goals moved by 2 cm every claim of §IV holds in every variant but the joint claim of the constrained configuration, which holds in none, nor at the claim maps' centre. Over the maps, some claims that held in all four variants fail at some goals within ±2 cm. Over ±4 cm the maps are not all in the method's favour: in the workspace violation's x–y map the variable run falls in more cells than the static one (section 3).
# - **Pushes**: the push runs end before the static run's own fall; static and variable weights survive the same largest push, and hard sole CoP limits a larger one (section 3).
# - **A strict hierarchy**, on a toy least-squares example, is the limit of the weighting as the weight ratio goes to infinity; its order is fixed in advance and its solution jumps when the order is switched, where weights move continuously between orders. What a hierarchy does on the robot is not run here.
# - **Where the weights cannot tell two tasks apart, variable weights change neither hand's outcome**: two hands timed together have weights within $10^{-3}$ of each other (every 10 ms); static and variable weights then give the same failure, the kind of case §V admits. Re-timing the plan resolves it, for both weightings.
#

# %%
print(reasons.summary())
