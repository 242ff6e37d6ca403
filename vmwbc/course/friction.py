r"""Exercise 4: the linearised friction cone of one sole, as rows :math:`G w \le h`.

The student writes ``friction_rows(mu, f_min)`` that returns :math:`(G, h)` for one sole's
local wrench :math:`w = [f_x, f_y, f_z, m_x, m_y, m_z]` (the convention of
:func:`vmwbc.wbc.constraints.friction_cones`). The grader judges the rows by what they do, not by
their order or scale: they must accept wrenches well inside the cone and reject wrenches that
pull on the ground, press less than :math:`f_{min}`, or slide along any horizontal direction.
A pyramid inscribed in the cone is accepted as well as the library's circumscribed one.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from vmwbc.course.feedback import Failed, Feedback, as_array, call, describe_type, fmt, grade

EXERCISE = "Exercise 4"

#: (μ, f_min) of the checks.
CASES = ((0.5, 0.0), (1.0, 5.0), (0.3, 20.0))
#: The moments the inside wrenches carry: the cone must not depend on them.
MOMENTS = (np.zeros(3), np.array([4.0, -3.0, 1.5]), np.array([-20.0, 15.0, -8.0]))


def _show(w: np.ndarray) -> str:
    return f"f = {fmt(w[:3], 3)} N, m = {fmt(w[3:], 3)} N·m"


def inside_wrenches(mu: float, f_min: float) -> list[np.ndarray]:
    """Wrenches well inside the cone (``|f_xy|`` ≤ 0.6 μ f_z, f_z ≥ f_min + 1 N), any moment."""
    wrenches = []
    for fz in (f_min + 1.0, f_min + 50.0, 300.0):
        for angle in np.arange(8) * np.pi / 4.0:
            for radius in (0.0, 0.6):
                f = np.array([radius * mu * fz * np.cos(angle), radius * mu * fz * np.sin(angle),
                              fz])
                for moment in MOMENTS:
                    wrenches.append(np.concatenate([f, moment]))
    return wrenches


def outside_wrenches(mu: float, f_min: float) -> list[tuple[np.ndarray, str]]:
    """Wrenches outside the cone, each with what is wrong with it in words."""
    cases = [(np.array([0.0, 0.0, -10.0, 0.0, 0.0, 0.0]),
              "a sole that pulls on the ground (f_z = −10 N): contact is unilateral, f_z ≥ f_min")]
    if f_min > 0:
        cases.append((np.array([0.0, 0.0, 0.5 * f_min, 0.0, 0.0, 0.0]),
                      f"f_z = {0.5 * f_min:g} N, below f_min = {f_min:g} N: the unilateral row "
                      "is f_z ≥ f_min"))
    fz = f_min + 100.0
    for sign, axis, label in ((1, 0, "+x"), (-1, 0, "−x"), (1, 1, "+y"), (-1, 1, "−y")):
        f = np.zeros(6)
        f[2], f[axis] = fz, sign * 1.2 * mu * fz
        cases.append((f, f"a sole that slides along {label}: |f_{'xy'[axis]}| = 1.2 μ f_z "
                         f"with μ = {mu:g}"))
    return cases


def _accepts(g: np.ndarray, h: np.ndarray, w: np.ndarray) -> bool:
    return bool(np.all(g @ w <= h + 1e-9 * max(1.0, float(np.abs(w).max()))))


def _check_rows(friction_rows: Any) -> str:
    for mu, f_min in CASES:
        what = f"friction_rows(mu={mu:g}, f_min={f_min:g})"
        result = call(friction_rows, what, mu, f_min)
        if not isinstance(result, tuple | list) or len(result) != 2:
            raise Failed(f"{what} returned {describe_type(result)}, expected two values: G, h "
                         "(write `return G, h`)")
        g_raw, h_raw = result
        try:
            g_shape = np.shape(g_raw)
        except ValueError:
            g_shape = ()
        rows = g_shape[0] if len(g_shape) == 2 else 0
        if len(g_shape) != 2 or g_shape[1] != 6:
            raise Failed(f"G from {what} has shape {g_shape}, expected (k, 6): one column per "
                         "entry of the sole's wrench [f_x, f_y, f_z, m_x, m_y, m_z]")
        g = as_array(g_raw, f"G from {what}", (rows, 6), "one row per inequality")
        h = as_array(np.ravel(h_raw) if isinstance(h_raw, np.ndarray) else h_raw,
                     f"h from {what}", (rows,), "one bound per row of G")
        for w in inside_wrenches(mu, f_min):
            if not _accepts(g, h, w):
                no_moment = np.concatenate([w[:3], np.zeros(3)])
                hint = (" — because of its moment: the friction cone limits the force only, "
                        "leave the moment columns of G at zero" if _accepts(g, h, no_moment)
                        else " — check the signs: every row must read (something) ≤ h")
                raise Failed(f"with μ = {mu:g}, f_min = {f_min:g} your rows reject a wrench "
                             f"inside the cone: {_show(w)}{hint}")
        for w, why in outside_wrenches(mu, f_min):
            if _accepts(g, h, w):
                raise Failed(f"with μ = {mu:g}, f_min = {f_min:g} your rows accept {why} "
                             f"({_show(w)})")
    return ("your rows accept wrenches inside the cone, whatever their moment, and reject "
            "pulling, too light and sliding ones, for 3 values of μ and f_min")


def grade_friction_rows(answer: Any) -> Feedback:
    """Exercise 4: ``answer(mu, f_min)`` returns the rows (G, h) of one sole's friction cone."""
    return grade(EXERCISE, answer, "a function friction_rows(mu, f_min)", _check_rows)
