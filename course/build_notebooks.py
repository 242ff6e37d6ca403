"""Build the course notebooks from one source: the solutions and, from them, the exercises.

Every notebook of the course is written here once, as a list of cells. A cell made with
:func:`answer` holds the solution code; in the exercise notebook it becomes its stub (the
function's signature with an empty body and ``answer = None``). So exercises and solutions never
drift apart. Run from the repository's root::

    .venv/bin/python course/build_notebooks.py

It writes ``course/exercises/*.ipynb`` (no outputs: the student runs them) and
``course/solutions/*.ipynb``, executed so that their stored outputs can be checked by nbval.
``--no-execute`` writes the solutions without running them.
"""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass
from pathlib import Path

import nbformat
from nbclient import NotebookClient

COURSE = Path(__file__).resolve().parent
KERNELSPEC = {"display_name": "Python 3", "language": "python", "name": "python3"}


@dataclass(frozen=True)
class Cell:
    """A notebook cell; ``stub`` is set for an answer cell (its exercise version)."""

    kind: str
    source: str
    stub: str | None = None


def md(source: str) -> Cell:
    """A Markdown cell."""
    return Cell("markdown", source.strip())


def code(source: str) -> Cell:
    """A code cell, the same in both notebooks."""
    return Cell("code", source.strip())


def solution_note(solution: str, exercise: str) -> Cell:
    """A Markdown cell that explains the solution in the solutions, ``exercise`` instead in the
    exercises (so the handout does not give the answer away)."""
    return Cell("markdown", solution.strip(), exercise.strip())


def answer(solution: str, stub: str) -> Cell:
    """An answer cell: ``solution`` in the solutions, ``stub`` (ending in ``answer = None``)."""
    stub = stub.strip()
    assert stub.splitlines()[-1].startswith("answer = None"), stub
    return Cell("code", solution.strip(), stub)


def setup(*imports: str, plots: bool = True) -> Cell:
    """The first code cell: numpy (and matplotlib), then the vmwbc imports, sorted."""
    lines = ["%matplotlib inline", "import matplotlib.pyplot as plt"] if plots else []
    lines += ["import numpy as np", "", *sorted(imports), "",
              "np.set_printoptions(precision=4, suppress=True)"]
    return code("\n".join(lines))


#: The solutions of exercises 2 and 3, which exercise 7 runs on the robot.
WEIGHTS_SOLUTION = """
def weights(variance, beta, max_scaled_variance=0.99):
    variance = np.asarray(variance, dtype=float)
    largest = variance.max()                      # one scalar over all DoF and times (eq. 5)
    if largest == 0.0:                            # never varies: every weight at its maximum
        return np.full_like(variance, 1.0 / beta)
    scaled = np.minimum(variance / largest, max_scaled_variance)
    return (1.0 - scaled) / beta                  # eq. 6: β divides
"""
TERM_SOLUTION = """
def term(task, state, t):
    frame = state.frames[task.frame]
    desired = task.reference(t)
    error = desired.position - frame.placement.translation           # ε
    error_rate = desired.velocity - frame.velocity_world[:3]         # ε̇
    xi_star = desired.acceleration + task.kp * error + task.kd * error_rate   # eq. 3
    jacobian = frame.jacobian_world[:3]                              # A = J_p: the linear rows
    target = xi_star - frame.drift_world[:3]                         # b = ξ* − J̇q̇ (eq. 2)
    weights = task.weights(t)                                        # the diagonal of W, once
    return jacobian, target, weights
"""


# ---------------------------------------------------------------------------------------------
# 1. The squared-exponential kernel and the GP variance
# ---------------------------------------------------------------------------------------------

EX1 = [
    md(r"""
# Exercise 1 — The squared-exponential kernel and the GP variance

*Lober, Padois, Sigaud (2015), §II-D, eqs. 7–13. Lesson: `notebooks/01_gaussian_process_variance`.*

The paper gives each hand task a weight that follows the **variance** of its trajectory. That
variance comes from a Gaussian process with one kernel on each waypoint: zero at the waypoints,
high between them. In this exercise you write both pieces yourself:

- **1a** the squared-exponential kernel of eq. 7;
- **1b** the posterior variance of every path sample (eqs. 8–13).

Each answer cell ends with `answer = None`. Write your function, set `answer = your_function`,
and run the grader cell below it: it says what is right, or the first thing that is wrong.
"""),
    setup("from vmwbc.course import grade_kernel, grade_variance",
          "from vmwbc.method.trajectory import WaypointTrajectory"),
    md(r"""
## 1a. The kernel (eq. 7)

$$k_i(m) = \sigma_k^2 \exp\left(-\frac{(m - c_i)^2}{2 l_k^2}\right)$$

Write `kernel(m, centers, sigma2, length)` that evaluates **every** input against **every**
centre: for `m` of shape `(N,)` and `centers` of shape `(N_k,)` it returns the `(N, N_k)` array
whose row `n` holds $k_1(m_n), \dots, k_{N_k}(m_n)$. One line with numpy broadcasting
(`m[:, None] - centers[None, :]`) is enough.
"""),
    answer("""
def kernel(m, centers, sigma2, length):
    m = np.atleast_1d(np.asarray(m, dtype=float))
    centers = np.atleast_1d(np.asarray(centers, dtype=float))
    return sigma2 * np.exp(-((m[:, None] - centers[None, :]) ** 2) / (2.0 * length**2))


answer = kernel
""", """
def kernel(m, centers, sigma2, length):
    # return the (N, N_k) array of k_i(m_n): one row per input, one column per centre
    ...


answer = None  # when your function is ready: answer = kernel
"""),
    code("grade_kernel(answer)"),
    md(r"""
## 1b. The posterior variance (eqs. 8–13)

For a path of $N_r$ samples through $N_\lambda$ waypoints (`waypoint_samples[j]` is the sample
index of waypoint $j + 1$, the first 0 and the last $N_r - 1$), for each DoF $k$:

1. the kernel centres are the waypoint indices, $c_j = j$ for $j = 1 \dots N_\lambda$;
2. each sample $i$ gets an input $m_i \in [1, N_\lambda]$, **piecewise linearly** so that the
   sample of waypoint $j$ maps to $m = j$: `np.interp(np.arange(N_r), waypoint_samples, centers)`;
3. $\sigma_k^2$ is the sample variance of the path's positions of that DoF, with the $N_r - 1$
   denominator (eq. 12), and $l_k = N_\lambda / \alpha_l$ with $\alpha_l = 10$ (eq. 13);
4. $\mathrm{var}(m^*) = K_{**} - K_* K^{-1} K_*^T$ (eq. 8), with $K_{ij} = k_j(c_i)$ (eq. 9),
   $K_* = [k_1(m^*) \dots k_{N_\lambda}(m^*)]$ (eq. 10) and $K_{**} = \sigma_k^2$ (eq. 11).

Write `variance(path, waypoint_samples, alpha_l=10.0)` that returns the `(N_r, D)` variance (the
grader also calls it with other α_l). Use your `kernel`. Two hints: all DoF share $c_j$ and
$l_k$, so you can compute the variance of a *unit* kernel ($\sigma_k^2 = 1$) once and multiply by
each DoF's $\sigma_k^2$; and never form $K^{-1}$: `np.linalg.solve(K, K_star.T)` gives
$K^{-1} K_*^T$.
"""),
    answer("""
def variance(path, waypoint_samples, alpha_l=10.0):
    path = np.asarray(path, dtype=float)
    n_r = path.shape[0]
    n_lambda = len(waypoint_samples)
    centers = np.arange(1.0, n_lambda + 1.0)                    # c_j = j
    m = np.interp(np.arange(n_r), waypoint_samples, centers)     # each sample's input m*
    length = n_lambda / alpha_l                                  # eq. 13
    sigma2 = np.var(path, axis=0, ddof=1)                        # eq. 12, one per DoF
    gram = kernel(centers, centers, 1.0, length)                 # K of eq. 9, unit height
    k_star = kernel(m, centers, 1.0, length)                     # K_* of eq. 10, row per sample
    explained = np.sum(k_star * np.linalg.solve(gram, k_star.T).T, axis=1)
    unit = np.maximum(1.0 - explained, 0.0)                      # eq. 8 with K** = 1
    return unit[:, None] * sigma2[None, :]                       # times σ_k² (eq. 11)


answer = variance
""", """
def variance(path, waypoint_samples, alpha_l=10.0):
    # return the (N_r, D) posterior variance of every sample and DoF
    ...


answer = None  # when your function is ready: answer = variance
"""),
    code("variance_feedback = grade_variance(answer)\nvariance_feedback"),
    md(r"""
## What it looks like

Once 1b passes, the cell below draws your variance along the Fig. 1 trajectory (four waypoints,
2 s apart): zero at each waypoint, close to $0.6\,\sigma_k^2$ half-way between them.
"""),
    code("""
trajectory = WaypointTrajectory(
    np.array([[0.0, 0.0, 0.0], [0.1, 0.25, 0.1], [0.3, 0.15, 0.25], [0.45, 0.35, 0.05]]),
    np.array([0.0, 2.0, 4.0, 6.0]))
if variance_feedback.passed:
    V = answer(trajectory.path, trajectory.waypoint_samples)
    fig, ax = plt.subplots(figsize=(7, 3))
    for k, name in enumerate("xyz"):
        ax.plot(trajectory.sample_times, V[:, k], label=name)
    ax.plot(trajectory.times, np.zeros(4), "ko", label="waypoints")
    ax.set(xlabel="t [s]", ylabel="variance [m²]", title="Your GP variance")
    ax.legend()
    plt.show()
    print("largest variance / σ_k² per DoF:",
          np.round(V.max(axis=0) / np.var(trajectory.path, axis=0, ddof=1), 3))
else:
    print("Solve 1b above to see your variance here.")
"""),
    md(r"""
**To think about.** Add waypoints (say 10, evenly spread along the same path) and recompute:
$l_k = N_\lambda / 10$ grows past the spacing of the centres (1), the kernels overlap, and the
variance between waypoints collapses. The method as published suits few waypoints.
"""),
]


# ---------------------------------------------------------------------------------------------
# 2. Variance to weights
# ---------------------------------------------------------------------------------------------

EX2 = [
    md(r"""
# Exercise 2 — From variance to weights

*§II-C, eqs. 5–6. Lessons: `notebooks/01_gaussian_process_variance` §5,
`notebooks/02_variance_to_weights`.*

The variance $V_\Upsilon$ of a task's trajectory becomes the diagonal of its weight matrix:

$$\bar V_\Upsilon = \min\left(\frac{V_\Upsilon}{\max(V_\Upsilon)},\ 0.99\right) \quad (5),
\qquad W_i = \mathrm{diag}\left(\frac{1 - \bar\sigma^2_{\Upsilon_x}}{\beta},
\frac{1 - \bar\sigma^2_{\Upsilon_y}}{\beta}, \frac{1 - \bar\sigma^2_{\Upsilon_z}}{\beta}\right)
\quad (6)$$

Three details decide whether your weights are right:

- $\max(V_\Upsilon)$ is **one scalar**, the largest variance over all DoF and all times (not one
  maximum per DoF);
- the scaled variance is clamped at `max_scaled_variance` (0.99 in the paper), so no weight
  reaches zero;
- $\beta$ **divides** (the sentence after eq. 6 says the opposite; the formula, the balance
  scenario and the authors' code agree on dividing — see the README's Conventions).

And one trap: a trajectory that never varies has $\max(V_\Upsilon) = 0$.
"""),
    setup("from vmwbc.course import grade_weights",
          "from vmwbc.method.trajectory import WaypointTrajectory"),
    md(r"""
## Your function

Write `weights(variance, beta, max_scaled_variance=0.99)`: it takes a variance of any shape
(typically `(N_r, 3)`) and returns the weights, same shape. The grader calls it with several β
and several clamps.
"""),
    answer(WEIGHTS_SOLUTION + """


answer = weights
""", """
def weights(variance, beta, max_scaled_variance=0.99):
    # return the weights of eq. 6, the same shape as variance
    ...


answer = None  # when your function is ready: answer = weights
"""),
    code("weights_feedback = grade_weights(answer)\nweights_feedback"),
    md(r"""
## What it looks like

On the Fig. 1 trajectory, with β = 1: every DoF at 1 at the waypoints, dipping between them.
The x DoF, which varies most, dips to $1 - 0.99 = 0.01$; y and z, scaled by the same maximum,
dip less.
"""),
    code("""
trajectory = WaypointTrajectory(
    np.array([[0.0, 0.0, 0.0], [0.1, 0.25, 0.1], [0.3, 0.15, 0.25], [0.45, 0.35, 0.05]]),
    np.array([0.0, 2.0, 4.0, 6.0]))
if weights_feedback.passed:
    W = answer(trajectory.variance_profile, 1.0)
    fig, ax = plt.subplots(figsize=(7, 3))
    for k, name in enumerate("xyz"):
        ax.plot(trajectory.sample_times, W[:, k], label=name)
    ax.set(xlabel="t [s]", ylabel="weight", ylim=(0, 1.05), title="Your weights, β = 1")
    ax.legend()
    plt.show()
    print("smallest weight per DoF:", np.round(W.min(axis=0), 4))
else:
    print("Solve the exercise above to see your weights here.")
"""),
]


# ---------------------------------------------------------------------------------------------
# 3. The cost term of one task
# ---------------------------------------------------------------------------------------------

EX3 = [
    md(r"""
# Exercise 3 — The cost term of one hand task

*§II-A, eqs. 2–4. Lesson: `notebooks/03_whole_body_qp` §5.*

Every task of the whole-body QP adds one weighted least-squares term to its cost:

$$T_i = (A_i \ddot q - b_i)^T\, W_i\, (A_i \ddot q - b_i),$$

and for a hand that follows a trajectory $r_{des}(t)$ (eq. 2 with the reference acceleration of
eq. 3):

$$A_i = J_p(q), \qquad b_i = \xi^* - \dot J_p \dot q, \qquad
\xi^* = \ddot r_{des} + K_p\,\epsilon + K_d\,\dot\epsilon,\qquad
\epsilon = r_{des} - p(q),\quad \dot\epsilon = \dot r_{des} - J_p \dot q.$$

$W_i$ is the diagonal of per-DoF weights from the trajectory's variance (Exercise 2), entering
**once**. Everything is taken at the control instant $t$ itself: the reference
$r_{des}(t)$, its derivatives and the weights at $t$, no look-ahead. (The paper's eq. 2 writes
$J\dot q$ where it means $J\ddot q$: a motion task constrains the acceleration.) You write the
term; the grader compares it with the library's `HandPositionTask.term` on made-up states of two
tasks with different β and gains.
"""),
    setup("from vmwbc.course import grade_task_term",
          "from vmwbc.course.task_term import example_state, example_task", plots=False),
    md(r"""
## What you are given

`task` is a `vmwbc.wbc.tasks.HandPositionTask`. You need from it:

- `task.frame`, the name of the hand's frame; `task.kp`, `task.kd`, the gains of eq. 3;
- `task.reference(t)`: the desired `.position`, `.velocity` and `.acceleration` at `t` (each (3,));
- `task.weights(t)`: the diagonal of $W_i$ at `t`, (3,).

`state` is a `vmwbc.model.dynamics.DynamicsState`; `frame = state.frames[task.frame]` gives:

- `frame.placement.translation`, the hand's position $p(q)$, world axes;
- `frame.velocity_world`, its spatial velocity $[v; \omega] = J \dot q$, (6,);
- `frame.jacobian_world`, its Jacobian $J$ (6, n_v), linear rows first; `frame.drift_world`,
  $\dot J \dot q$ (6,), the same order.

Here is one of the grader's made-up states (a 9-DoF "robot"):
"""),
    code("""
task, state, t = example_task(), example_state(0), 0.6
frame = state.frames[task.frame]
print("hand at", np.round(frame.placement.translation, 4), " desired",
      np.round(task.reference(t).position, 4))
print("J:", frame.jacobian_world.shape, " weights at t = 0.6 s:", np.round(task.weights(t), 4))
"""),
    md(r"""
## Your function

Write `term(task, state, t)` that returns `A, b, w`: the (3, n_v) matrix, the (3,) target and
the (3,) weights.
"""),
    answer(TERM_SOLUTION + """


answer = term
""", """
def term(task, state, t):
    # return A (3, n_v), b (3,), w (3,) of the hand task's term at time t
    ...


answer = None  # when your function is ready: answer = term
"""),
    code("term_feedback = grade_task_term(answer)\nterm_feedback"),
    md(r"""
## On the iCub

Once your term passes, the cell below evaluates it on the real iCub model standing still, for a
left-hand trajectory 10 cm forward in 2 s, and compares it with the library's. At rest the drift
is zero, and half-way to the middle waypoint ($t = 0.5$ s) the target is mostly the
trajectory's feedforward acceleration and the PD on the lag behind it.
"""),
    code("""
from vmwbc import (
    HandPositionTask,
    VarianceWeights,
    WaypointTrajectory,
    compute_dynamics,
    load_posture,
    load_robot,
)

if term_feedback.passed:
    robot = load_robot()
    q0 = robot.standing_configuration(load_posture())
    icub = compute_dynamics(robot.model, robot.data, q0, np.zeros(robot.nv), robot.frame_ids,
                            ["left_hand"])
    start = robot.frame_position(q0, "left_hand")
    offsets = np.array([[0.0, 0.0, 0.0], [0.05, 0.02, 0.0], [0.10, 0.0, 0.0]])
    reach = WaypointTrajectory(start + offsets, np.array([0.0, 1.0, 2.0]))
    left = HandPositionTask("left_hand", "left_hand", reach, VarianceWeights(reach))
    a, b, w = answer(left, icub, 0.5)
    reference = left.term(icub, 0.5)
    print("A:", a.shape, " b:", np.round(b, 4) + 0.0, " w:", np.round(w, 4) + 0.0)
    print("the same as HandPositionTask.term:",
          np.allclose(a, reference.matrix) and np.allclose(b, reference.target)
          and np.allclose(w, reference.weights))
else:
    print("Solve the exercise above to try your term on the iCub.")
"""),
]


# ---------------------------------------------------------------------------------------------
# 4. The friction-cone rows
# ---------------------------------------------------------------------------------------------

EX4 = [
    md(r"""
# Exercise 4 — The friction-cone rows of one sole

*§II-A, eq. 4 ($G\mathbb{X} \preceq \mathbf{h}$). Lesson: `notebooks/03_whole_body_qp` §4.*

A sole in contact exerts a wrench $w = [f_x, f_y, f_z, m_x, m_y, m_z]$ on the robot, in the
sole's own frame ($z$ is the normal). The ground can only **push** ($f_z \ge f_{min}$, with
$f_{min} \ge 0$) and friction holds only inside the cone $\lVert (f_x, f_y) \rVert \le \mu f_z$.
A QP takes linear inequalities only, so the cone is replaced by a **pyramid**:

$$f_z \ge f_{min}, \qquad |f_x| \le \mu f_z, \qquad |f_y| \le \mu f_z.$$

Write these as rows $G w \le h$: every row reads *(something linear in $w$) ≤ (a number)*, so
$f_z \ge f_{min}$ becomes $-f_z \le -f_{min}$, and $|f_x| \le \mu f_z$ is two rows. The grader
judges your rows by what they do, on a set of test wrenches: accept those well inside the cone,
whatever their moment, and reject those that pull, press too lightly or slide. Row order and
scale are yours.
"""),
    setup("from vmwbc.wbc import constraints", "from vmwbc.course import grade_friction_rows"),
    answer("""
def friction_rows(mu, f_min):
    rows = np.array([                      # G
        [0.0, 0.0, -1.0, 0.0, 0.0, 0.0],   # −f_z ≤ −f_min
        [1.0, 0.0, -mu, 0.0, 0.0, 0.0],    # f_x ≤ μ f_z
        [-1.0, 0.0, -mu, 0.0, 0.0, 0.0],   # −f_x ≤ μ f_z
        [0.0, 1.0, -mu, 0.0, 0.0, 0.0],    # f_y ≤ μ f_z
        [0.0, -1.0, -mu, 0.0, 0.0, 0.0],   # −f_y ≤ μ f_z
    ])
    bound = np.array([-f_min, 0.0, 0.0, 0.0, 0.0])   # h
    return rows, bound


answer = friction_rows
""", """
def friction_rows(mu, f_min):
    # return G (k, 6) and h (k,) such that G @ w <= h exactly for the wrenches w in the pyramid
    ...


answer = None  # when your function is ready: answer = friction_rows
"""),
    code("friction_feedback = grade_friction_rows(answer)\nfriction_feedback"),
    md(r"""
## The library's rows

`vmwbc.wbc.constraints.friction_cones(n_soles, mu, f_min)` gives the rows the QP uses, for all soles
at once: one block of five rows per sole, on that sole's 6 wrench entries (`np.kron` puts the
blocks on the diagonal). Once your rows pass, the cell below checks that they agree with the
library's on many random wrenches.
"""),
    code("""
library = constraints.friction_cones(1, 0.5, 5.0)
print("library G:")
print(library.blocks["wrench"])
print("library h:", library.bound)

if friction_feedback.passed:
    g, h = answer(0.5, 5.0)
    rng = np.random.default_rng(0)
    wrenches = rng.normal(size=(2000, 6)) * [40.0, 40.0, 60.0, 5.0, 5.0, 5.0] + [0, 0, 50, 0, 0, 0]
    yours = np.all(wrenches @ np.asarray(g).T <= np.asarray(h) + 1e-9, axis=1)
    theirs = np.all(wrenches @ library.blocks["wrench"].T <= library.bound + 1e-9, axis=1)
    print(f"inside the pyramid: {theirs.sum()} of {len(wrenches)} random wrenches; "
          f"your rows agree on {np.sum(yours == theirs)}")
"""),
    md(r"""
## Pyramid or cone?

The library's pyramid touches the cone along the x and y axes, so it lets through a little more
than the cone, diagonally: up to $\sqrt 2\,\mu f_z$. A pyramid *inscribed* in the cone ($\mu$
replaced by $\mu/\sqrt 2$) is safe but lets through less. The grader accepts both. Seen from
above at $f_z = 1$:
"""),
    code("""
mu = 0.5
angle = np.linspace(0.0, 2.0 * np.pi, 200)
fig, ax = plt.subplots(figsize=(4, 4))
ax.plot(mu * np.cos(angle), mu * np.sin(angle), label="cone  ‖f_xy‖ ≤ μ f_z")
ax.plot([mu, -mu, -mu, mu, mu], [mu, mu, -mu, -mu, mu], label="pyramid (the library's)")
inner = mu / np.sqrt(2.0)
ax.plot([inner, -inner, -inner, inner, inner], [inner, inner, -inner, -inner, inner], "--",
        label="inscribed pyramid")
ax.set(xlabel="f_x / f_z", ylabel="f_y / f_z", aspect="equal", title="μ = 0.5")
ax.legend(fontsize=8, loc="upper right")
plt.show()
"""),
]


# ---------------------------------------------------------------------------------------------
# 5. Design a scenario
# ---------------------------------------------------------------------------------------------


SOLUTION_SCENARIO = '''\
name = "short_sweep"
title = "A short unreachable sweep beside CoP balancing"
control_rate = 200.0
goal_margin = 0.03
max_scaled_variance = 0.99
deactivate_at_goal = false
shared_normalizer = false
extra_time = 0.5

[balance]
waist_height_weight = 1.0
cop_weight = 1.0
cop_limits = false
posture_kp = 10.0

[tasks.right_hand]
times = [0.0, 4.0]                  # one segment, 4 s, no waypoint in the middle
waypoints = [[0.30, -0.02, 0.65]]   # the goal: reachable, in front of the chest
via = [[0.30, -1.20, 0.65]]         # the sweep's control point: the apex is out of reach
beta = 10.0
kp = 40.0
kd = 12.6
'''

EX5 = [
    md(r"""
# Exercise 5 — Design a scenario where static weights fail and variable weights succeed

*§III–IV. Lesson: `notebooks/03_whole_body_qp`, and the scenarios of `data/scenarios/`.*

The paper's point is a comparison. With **static** weights ($W = I/\beta$ all along) a task that
cannot be met drags the rest of the body with it; with **variable** weights it gives way where
its trajectory's variance is high, and takes its accuracy back at its waypoints. Your job:
write a scenario where this makes the difference — static weights fail (a goal missed, or
balance lost), variable weights succeed (every goal reached, balance kept).

A scenario is a TOML file, the format of `data/scenarios/*.toml`. The template below is a plain
reach: the right hand goes to a point in front of the chest in 2 s, beside a CoP balancing task
ten times more important ($\beta = 10$). It is too easy: both weightings succeed.

**Hints.** The variance is zero at the waypoints and high between them, so the conflict must
happen *between* waypoints, and the waypoints themselves (the goal above all) must stay easy. A
hand segment can be bent into a sweep by a control point, `via = [[x, y, z]]`, one per segment:
the path bulges toward it without passing through it, and its apex is not a waypoint. With
`cop_limits = false` the robot can really topple. Keep the run short: the grader refuses a
scenario longer than 8 s (its longest `times` plus `extra_time`), and each run costs about as
much wall time as it simulates.
"""),
    code("""
from vmwbc.course import grade_scenario
from vmwbc.course.scenario_design import MAX_DURATION, TEMPLATE

print(TEMPLATE)
print(f"the grader runs scenarios of at most {MAX_DURATION:g} s")"""),
    md(r"""
## Your scenario

Set `answer` to the text of your scenario: edit a copy of `TEMPLATE` (for instance with
`TEMPLATE.replace(...)`) or write your own. The grader reads it with
`vmwbc.runs.scenario.load_scenario`, which names any bad key or value, then runs it with static
weights and, if those fail, with variable weights (a few seconds each).
"""),
    answer("answer = '''\n" + SOLUTION_SCENARIO + "'''", """
# answer = TEMPLATE.replace("...", "...")   or your own TOML text between ''' '''
answer = None
"""),
    code("grade_scenario(answer)"),
    solution_note(r"""
**Why it works** (the solution's design). The sweep's control point is 1.2 m to the right: the
path's apex, half-way through, is out of the right arm's reach while its end is not. With
static weights the hand keeps its weight $1/\beta = 0.1$ all along, its error grows as the
reference leaves the workspace, and its PD term asks for lateral accelerations only the whole
body can give: the body leans, a sole rolls onto its edge, and the robot falls. With variable
weights the y variance peaks at the apex, the y weight falls to $(1 - 0.99)/\beta = 0.001$, and
the hand lags the unreachable apex instead of dragging the body; as the variance returns to zero
at the goal the weight recovers and the hand gets there.
""", r"""
**After each try**, read the grader's numbers for both runs: each hand's closest approach and
when it reached its goal, the largest foot tilt and the smallest CoP margin. A design that works
has static weights lose a goal or the balance *between* the waypoints, where variable weights
let the hand give way, while both weightings can still reach the goal itself."""),
]


# ---------------------------------------------------------------------------------------------
# 6. The effect of β
# ---------------------------------------------------------------------------------------------

EX6 = [
    md(r"""
# Exercise 6 — The effect of β

*§II-C, eq. 6; §III-C ("ZMP balancing 10× more important"). Lesson:
`notebooks/02_variance_to_weights`.*

β, the *maximum weight factor*, scales a task's whole weight profile: $W = (1 - \bar V)/\beta$.
Here you find what it does, first to the weights, then to the compromise between two tasks that
disagree.
"""),
    setup("from vmwbc.course import grade_trade_off, grade_weight_bounds"),
    md(r"""
## 6a. The range of the weights

The scaled variance $\bar V$ lies in $[0, c]$, with the clamp $c = 0.99$ of §II-C. Write
`weight_bounds(beta, max_scaled_variance=0.99)` that returns `(smallest, largest)`: the range of
a task's weight for that β.
"""),
    answer("""
def weight_bounds(beta, max_scaled_variance=0.99):
    return (1.0 - max_scaled_variance) / beta, 1.0 / beta


answer = weight_bounds
""", """
def weight_bounds(beta, max_scaled_variance=0.99):
    # return (smallest weight, largest weight) of eq. 6
    ...


answer = None  # when your function is ready: answer = weight_bounds
"""),
    code("grade_weight_bounds(answer)"),
    md(r"""
## 6b. A conflict in one DoF

Reduce the whole-body QP to one unknown $x$ (say, the hand's lateral position) and two tasks
that disagree: the hand wants $x = a$, with weight $1/\beta$ (a waypoint: zero variance), and
balance wants $x = b$, with weight $w_b$. The QP's answer is the weighted least-squares
compromise

$$x^* = \arg\min_x\ \tfrac{1}{\beta}(x - a)^2 + w_b\,(x - b)^2 .$$

Write `trade_off(beta, hand_target, balance_target, balance_weight=1.0)` that returns $x^*$.
Solve it as the QP does, as a least-squares problem: stack the two tasks' rows $A x = t$ with
$A = [1; 1]$, $t = [a; b]$, scale each row by the **square root** of its weight (so that the
squared residuals are weighted by $w$ once), and call `np.linalg.lstsq`.
"""),
    answer("""
def trade_off(beta, hand_target, balance_target, balance_weight=1.0):
    w = np.array([1.0 / beta, balance_weight])       # the hand's weight: 1/β
    rows = np.array([[1.0], [1.0]])                  # A: both tasks act on x
    targets = np.array([hand_target, balance_target])
    root = np.sqrt(w)                                # rows scaled by √w: residuals weighted by w
    x, *_ = np.linalg.lstsq(root[:, None] * rows, root * targets, rcond=None)
    return float(x[0])


answer = trade_off
""", """
def trade_off(beta, hand_target, balance_target, balance_weight=1.0):
    # return the compromise x* of the two tasks
    ...


answer = None  # when your function is ready: answer = trade_off
"""),
    code("trade_off_feedback = grade_trade_off(answer)\ntrade_off_feedback"),
    md(r"""
## 6c. Analysis

The hand's **share** of the conflict is how far it gets from balance's target toward its own:
$s = (x^* - b)/(a - b)$. Once 6b passes, the cell below tabulates it for the balance scenario's
numbers ($w_b = 1$) and draws it against β.
"""),
    code("""
betas = np.array([0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 100.0])
if trade_off_feedback.passed:
    shares = np.array([answer(b, 1.0, 0.0, 1.0) for b in betas])   # a = 1, b = 0: x* is s
    for beta, share in zip(betas, shares, strict=True):
        print(f"β = {beta:6.1f}: hand weight {1 / beta:7.3f}, the hand gets {share:.3f} "
              "of the conflict")
    fig, ax = plt.subplots(figsize=(6, 3))
    grid = np.geomspace(0.05, 200.0, 100)
    ax.semilogx(grid, [answer(b, 1.0, 0.0, 1.0) for b in grid])
    ax.semilogx(betas, shares, "ko")
    ax.set(xlabel="β", ylabel="hand's share of the conflict", ylim=(0, 1))
    plt.show()
else:
    print("Solve 6b above to see the analysis.")
"""),
    md(r"""
**What it says.** The share is $1/(1 + \beta w_b)$: at β = 1 the two tasks split the conflict
evenly; at β = 10, the balance scenario's value, the hand gets only 1/11 of it, and balance is
held ten times more firmly. β *divides*: the larger it is, the less the task matters. Variable
weights then act on top of this: where the variance is high the hand's weight falls a further
factor of up to 100 (the clamp 0.99), to $0.01/\beta$, and its share with it.

**To think about.** The sentence after eq. 6 says "β < 1 means the variable weight task is less
important". Which of your results contradicts it?
"""),
]


# ---------------------------------------------------------------------------------------------
# 7. Close the loop
# ---------------------------------------------------------------------------------------------

EX7 = [
    md(r"""
# Exercise 7 — Close the loop: your weights and your term drive the iCub

*§III-C and §IV-C. Exercises 2 and 3 first; lesson: `notebooks/06_balance_perturbation`.*

Your `weights` of exercise 2 (eqs. 5–6) and your `term` of exercise 3 (eqs. 2–3) have passed
their graders on made-up inputs. Here they replace the library's own code inside the controller
(`run_scenario(..., weight_map=weights, hand_term=term)`) and drive the simulated iCub through
the balance perturbation of §III-C: a wide sweep of the right hand beside a CoP balancing task
ten times more important (β = 10), with variable weights. The grader runs it twice, once with the
library's code and once with yours, and compares the runs: a correct pair gives the same run.
Then you watch your run in the viewer.
"""),
    setup("from vmwbc import notebook_viewer", "from vmwbc.course import grade_closed_loop",
          plots=False),
    md(r"""
## Your two functions

Paste your `weights` from exercise 2 and your `term` from exercise 3, then set
`answer = (weights, term)`. The run takes about as long as it simulates (9.6 s), twice.
"""),
    answer(WEIGHTS_SOLUTION + "\n\n\n" + TERM_SOLUTION + """


answer = (weights, term)
""", """
def weights(variance, beta, max_scaled_variance=0.99):
    ...  # your function of exercise 2


def term(task, state, t):
    ...  # your function of exercise 3


answer = None  # when both are ready: answer = (weights, term)
"""),
    code("""
recording = "results/closed_loop_yours.rrd"  # beside this notebook
loop_feedback = grade_closed_loop(answer, recording=recording)
loop_feedback"""),
    md(r"""
## Watch your run

Once the grader says ✔, the viewer below plays back the run your code drove: the right hand's
sweep, its weights falling to $(1 - 0.99)/\beta$ at the apex where the variance is highest, the
CoP held inside the feet. Outside Jupyter, the recording is `results/closed_loop_yours.rrd`
beside this notebook: `.venv/bin/rerun course/exercises/results/closed_loop_yours.rrd`.
"""),
    code("""
if loop_feedback.passed:
    viewer = notebook_viewer(recording)
else:
    viewer = "Solve the cell above to watch your run."
viewer"""),
]

NOTEBOOKS = {
    "01_kernel_and_variance": EX1,
    "02_variance_to_weights": EX2,
    "03_task_term": EX3,
    "04_friction_cone": EX4,
    "05_design_a_scenario": EX5,
    "06_effect_of_beta": EX6,
    "07_close_the_loop": EX7,
}


def notebook(cells: list[Cell], solution: bool) -> nbformat.NotebookNode:
    """The notebook of ``cells``: with the solutions, or with the stubs."""
    nb = nbformat.v4.new_notebook()
    nb.metadata = {"kernelspec": dict(KERNELSPEC), "language_info": {"name": "python"}}
    for i, cell in enumerate(cells):
        source = cell.source if solution or cell.stub is None else cell.stub
        make = nbformat.v4.new_markdown_cell if cell.kind == "markdown" else \
            nbformat.v4.new_code_cell
        nb.cells.append(make(source, id=f"cell-{i:02d}"))
    return nb


def build(execute: bool = True) -> None:
    """Write every exercise notebook, and every solution notebook (executed)."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    for folder in ("exercises", "solutions"):
        (COURSE / folder).mkdir(exist_ok=True)
    for name, cells in NOTEBOOKS.items():
        nbformat.write(notebook(cells, solution=False), COURSE / "exercises" / f"{name}.ipynb")
        solved = notebook(cells, solution=True)
        if execute:
            NotebookClient(solved, timeout=600, kernel_name="python3", record_timing=False,
                           resources={"metadata": {"path": str(COURSE / "solutions")}}).execute()
        nbformat.write(solved, COURSE / "solutions" / f"{name}.ipynb")
        print(f"wrote exercises/{name}.ipynb and solutions/{name}.ipynb")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-execute", action="store_true",
                        help="write the solutions without running them")
    build(execute=not parser.parse_args().no_execute)
