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
# # Exercise 4 — The friction-cone rows of one sole
#
# *§II-A, eq. 4 ($G\mathbb{X} \preceq \mathbf{h}$). Lesson: `notebooks/03a_floating_base_and_contacts` §4.*
#
# A sole in contact exerts a wrench $w = [f_x, f_y, f_z, m_x, m_y, m_z]$ on the robot, in the
# sole's own frame ($z$ is the normal). The ground can only **push** ($f_z \ge f_{min}$, with
# $f_{min} \ge 0$) and friction holds only inside the cone $\lVert (f_x, f_y) \rVert \le \mu f_z$,
# with $\mu$ the friction coefficient. A QP takes linear inequalities only, so the cone is
# replaced by a **pyramid**:
#
# $$f_z \ge f_{min}, \qquad |f_x| \le \mu f_z, \qquad |f_y| \le \mu f_z.$$
#
# This pyramid's faces touch the cone; the grader also accepts others, such as the
# **inscribed** one, whose corners lie on the cone ($\mu$ replaced by $\mu/\sqrt 2$). Both are
# drawn at the end, where the section "Pyramid or cone?" says exactly which pyramids pass.
#
# Write these as rows $G w \le h$: every row reads *(something linear in $w$) ≤ (a number)*, so
# $f_z \ge f_{min}$ becomes $-f_z \le -f_{min}$, and $|f_x| \le \mu f_z$ is two rows. The grader
# judges your rows by what they do, on a set of test wrenches: accept those well inside the cone,
# whatever their moment, and reject those that pull, press too lightly (even just below
# $f_{min}$: the bound is $f_{min}$ itself) or slide. Row order and scale are yours.
#
# The library builds these rows too (`vmwbc.wbc.constraints.friction_cones`). The grader refuses
# that function itself, but a function of yours that only calls it would pass: it would teach
# you nothing, so write the rows out.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

from vmwbc.course import grade_friction_rows
from vmwbc.wbc import constraints

np.set_printoptions(precision=4, suppress=True)


# %% tags=["solution"]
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


# %% tags=["exercise"]
def friction_rows(mu, f_min):
    # return G (k, 6) and h (k,) such that G @ w <= h exactly for the wrenches w in the pyramid
    ...


answer = None  # when your function is ready: answer = friction_rows

# %%
friction_feedback = grade_friction_rows(answer)
friction_feedback

# %% [markdown]
# ## The library's rows
#
# `vmwbc.wbc.constraints.friction_cones(n_soles, mu, f_min)` gives the rows the QP uses, for all soles
# at once: one block of five rows per sole, on that sole's 6 wrench entries (`np.kron` puts the
# blocks on the diagonal). Once your rows pass, the cell below shows the library's (μ = 0.5,
# f_min = 5 N) and counts, on many random wrenches, those that one set of rows accepts and the
# other refuses. Rows that describe the same pyramid as the library's, in another order or
# scale, give 0 and 0. They need not: the grader also accepts a pyramid narrower than the
# library's, such as the *inscribed* one of the next section (its corners on the cone, μ
# replaced by $\mu/\sqrt 2$); the cell counts its wrenches the same way.

# %%
if friction_feedback.passed:
    library = constraints.friction_cones(1, 0.5, 5.0)
    print("library G:")
    print(library.blocks["wrench"])
    print("library h:", library.bound)
    g, h = answer(0.5, 5.0)
    rng = np.random.default_rng(0)
    wrenches = rng.normal(size=(2000, 6)) * [40.0, 40.0, 60.0, 5.0, 5.0, 5.0] + [0, 0, 50, 0, 0, 0]
    yours = np.all(wrenches @ np.asarray(g).T <= np.asarray(h) + 1e-9, axis=1)
    theirs = np.all(wrenches @ library.blocks["wrench"].T <= library.bound + 1e-9, axis=1)
    print(f"of {len(wrenches)} random wrenches, {theirs.sum()} are inside the library's pyramid "
          f"and {yours.sum()} inside yours: the library's accepts {np.sum(theirs & ~yours)} that "
          f"yours refuses, yours accepts {np.sum(yours & ~theirs)} that the library's refuses")
    narrow = constraints.friction_cones(1, 0.5 / np.sqrt(2.0), 5.0)
    inscribed = np.all(wrenches @ narrow.blocks["wrench"].T <= narrow.bound + 1e-9, axis=1)
    print(f"the inscribed pyramid (μ/√2) holds {inscribed.sum()}: the library's accepts "
          f"{np.sum(theirs & ~inscribed)} that it refuses, it accepts "
          f"{np.sum(inscribed & ~theirs)} that the library's refuses")
else:
    print("Solve the exercise above to compare your rows with the library's.")

# %% [markdown]
# ## Pyramid or cone?
#
# The library's pyramid is **circumscribed** about the cone: each of its faces touches the cone,
# along the x and y axes, and the cone lies inside it. Diagonally it lets through more than the
# cone; the cell below prints how much. A pyramid **inscribed** in the cone (its corners on the
# cone: $\mu$ replaced by $\mu/\sqrt 2$) lies inside the cone, safe but letting through less.
#
# The grader accepts both, and any pyramid whose faces touch the cone or cut into it, as long as
# in every direction it lets the tangential force reach at least $(\mu/\sqrt 2) f_z$, as far as the
# inscribed pyramid reaches at its faces, and at most $\sqrt 2\,\mu f_z$, as far as the library's
# reaches at its corners. Turned about the normal, or with more faces, it is still accepted; a
# triangle is too coarse. It refuses one with a face outside the cone, one with a face missing,
# and one that reaches short of $(\mu/\sqrt 2) f_z$ or beyond $\sqrt 2\,\mu f_z$ in some
# direction (the solution notebook grades a few such pyramids). Seen from above at $f_z = 1$:

# %%
mu = 0.5
angle = np.linspace(0.0, 2.0 * np.pi, 200)
fig, ax = plt.subplots(figsize=(6.5, 4))
ax.plot(mu * np.cos(angle), mu * np.sin(angle), label="cone  ‖f_xy‖ ≤ μ f_z")
ax.plot([mu, -mu, -mu, mu, mu], [mu, mu, -mu, -mu, mu], label="circumscribed pyramid (the library's)")
inner = mu / np.sqrt(2.0)
ax.plot([inner, -inner, -inner, inner, inner], [inner, inner, -inner, -inner, inner], "--",
        label="inscribed pyramid")
ax.set(xlabel="f_x / f_z", ylabel="f_y / f_z", aspect="equal", title="μ = 0.5")
ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))   # off the corners
plt.show()
print(f"along the diagonal the circumscribed pyramid reaches {np.hypot(mu, mu) / mu:.3f} μ f_z, "
      f"{100 * (np.hypot(mu, mu) / mu - 1):.0f} % beyond the cone; the inscribed one reaches "
      f"{inner / mu:.3f} μ f_z along the axes")

# %% tags=["solution"]
def faces(degrees, distance=1.0):
    # rows with f_z ≥ f_min and one face towards each angle (°), at `distance` μ f_z from the
    # normal axis: 1 touches the cone, less cuts into it, more lies outside it
    def rows(mu, f_min):
        a = np.radians(degrees)
        sides = np.column_stack([np.cos(a), np.sin(a), np.full(len(a), -distance * mu),
                                 np.zeros((len(a), 3))])
        return (np.vstack([[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], sides]),
                np.concatenate([[-f_min], np.zeros(len(a))]))
    return rows


square = [0, 90, 180, 270]
for name, rows in (("the library's square turned by 45°", faces([45, 135, 225, 315])),
                   ("an octagon touching the cone", faces(np.arange(0, 360, 45))),
                   ("the inscribed square", faces(square, 1 / np.sqrt(2))),
                   ("a square at μ/2", faces(square, 0.5)),
                   ("a square 20 % wider than the cone", faces(square, 1.2)),
                   ("the square without its −y face", faces(square[:3])),
                   ("a triangle touching the cone", faces([0, 120, 240]))):
    verdict = grade_friction_rows(rows)
    print(f"{name}:", "accepted" if verdict.passed else f"refused, {verdict.message}")
