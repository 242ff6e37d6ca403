# ---
# jupyter:
#   jupytext:
#     formats: py:percent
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
# # Exercise 7 — Close the loop: your weights and your term drive the iCub
#
# *§III-C and §IV-C. Exercises 2 and 3 first; lesson: `notebooks/06_balance_perturbation`.*
#
# Your `weights` of exercise 2 (eqs. 5–6) and your `term` of exercise 3 (eqs. 2–3) have passed
# their graders on made-up inputs. Here they replace the library's own code inside the controller
# (`run_scenario(..., weight_map=weights, hand_term=term)`) and drive the simulated iCub through
# the balance perturbation of §III-C: a wide sweep of the right hand beside a CoP balancing task
# ten times more important (β = 10), with variable weights. The grader runs it twice, once with the
# library's code and once with yours, and compares four numbers of the two runs: how the run
# ended (`completed`, or `fell`), when the hand reached its goal (to 10 ms), its closest approach
# to the goal (to 1 mm) and the largest foot tilt (to 0.1°). A correct pair gives the same
# numbers; the ✔ message prints those of your run. Then you watch your run in the viewer: Rerun,
# an open-source viewer of time series and 3-D scenes, which the grader's run records into a
# `.rrd` file (Rerun's recording format).

# %%
import numpy as np

from vmwbc import hand_tasks, load_posture, load_robot, show_recordings
from vmwbc.course import grade_closed_loop
from vmwbc.runs.scenario import load_scenario

np.set_printoptions(precision=4, suppress=True)
perturbation = load_scenario("balance_perturbation")
print(f"the balance perturbation simulates {perturbation.duration:g} s")


# %% [markdown]
# ## Your two functions
#
# Paste your `weights` from exercise 2 and your `term` from exercise 3, then set
# `answer = (weights, term)`, in that order. The grader then runs the balance perturbation twice,
# for the simulated time printed above.

# %% tags=["solution"]
def weights(variance, beta, max_scaled_variance=0.99):
    variance = np.asarray(variance, dtype=float)
    largest = variance.max()                      # one scalar over all DoF and times (eq. 5)
    if largest == 0.0:                            # never varies: every weight at its maximum
        return np.full_like(variance, 1.0 / beta)
    scaled = np.minimum(variance / largest, max_scaled_variance)
    return (1.0 - scaled) / beta                  # eq. 6: β divides




def term(task, state, t):
    frame = state.frames[task.frame]
    desired = task.reference(t)
    error = desired.position - frame.placement.translation           # ε
    error_rate = desired.velocity - frame.velocity_world[:3]         # ε̇
    xi_star = desired.acceleration + task.kp * error + task.kd * error_rate   # eq. 3
    jacobian = frame.jacobian_world[:3]                              # A = J_p: the linear rows
    target = xi_star - frame.drift_world[:3]                         # b = ξ* − J̇q̇ (eq. 2)
    diagonal = task.weights(t)                                       # the diagonal of W, once
    return jacobian, target, diagonal



answer = (weights, term)


# %% tags=["exercise"]
def weights(variance, beta, max_scaled_variance=0.99):
    ...  # your function of exercise 2


def term(task, state, t):
    ...  # your function of exercise 3


answer = None  # when both are ready: answer = (weights, term)

# %%
recording = "results/closed_loop_yours.rrd"  # beside this notebook
loop_feedback = grade_closed_loop(answer, recording=recording)
loop_feedback

# %% [markdown]
# ## Watch your run
#
# Once the grader says ✔, the viewer below plays back the run your code drove: the right hand's
# sweep and its three weights (x, y, z) over time. Which of them falls, how far (compare with
# $(1 - 0.99)/\beta$) and when? The recording is `results/closed_loop_yours.rrd` beside this
# notebook; under the viewer, the cell prints the command that replays it outside Jupyter, and
# then each weight's range and when it is at its smallest, computed with your own `weights` on the
# scenario's trajectory, to check what you read off the picture.

# %%
if loop_feedback.passed:
    show_recordings(recording)
    icub = load_robot()
    standing = icub.standing_configuration(load_posture())
    times = np.arange(0.0, perturbation.duration, 0.01)
    your_weights, _ = answer
    for hand in hand_tasks(perturbation, icub, standing, "variable", weight_map=your_weights):
        w = np.array([hand.weights(t) for t in times])
        for k, name in enumerate("xyz"):
            lowest = times[w[:, k] <= w[:, k].min() + 1e-9]
            print(f"{hand.name} {name}: weight from {w[:, k].max():.4f} down to "
                  f"{w[:, k].min():.4f}, there first at t = {lowest[0]:.2f} s and last at "
                  f"t = {lowest[-1]:.2f} s")
else:
    print("Solve the cell above to watch your run.")
