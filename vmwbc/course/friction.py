r"""Exercise 4: the linearised friction cone of one sole, as rows :math:`G w \le h`.

The student writes ``friction_rows(mu, f_min)`` that returns :math:`(G, h)` for one sole's
local wrench :math:`w = [f_x, f_y, f_z, m_x, m_y, m_z]` (the convention of
:func:`vmwbc.wbc.constraints.friction_cones`). The grader judges the rows by what they do, not by
their order or scale: they must accept wrenches well inside the cone and reject wrenches that
pull on the ground, press less than :math:`f_{min}` (just below it: the bound must be f_min
itself), and a tangential force no face stops (:func:`open_direction`). Every face must touch
the cone or cut into it (:func:`widest_face`), and in every direction the tangential force must
be let through at least as far as the inscribed pyramid's faces, μ/√2 f_z
(:func:`narrowest_reach`: a narrower pyramid forbids forces the cone allows), and at most as far
as the library's corners, √2 μ f_z (:func:`widest_reach`: a coarser one lets a sole slide far
outside the cone). The library's circumscribed pyramid, that pyramid turned about the normal,
an octagon whose faces touch the cone and the inscribed pyramid are all accepted; a triangle is
too coarse.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from vmwbc.course.feedback import Failed, Feedback, as_array, call, describe_type, grade
from vmwbc.wbc.constraints import friction_cones

EXERCISE = "Exercise 4"

#: (μ, f_min) of the checks: several f_min, so that a bound that is not f_min itself shows, and
#: a μ of two digits, so that μ rounded (to 0.5, say) shows too.
CASES = ((0.5, 0.0), (1.0, 5.0), (0.3, 20.0), (0.7, 2.5), (0.45, 1.0))
#: How near f_min the normal force is tested, on either side: relative and absolute (N).
NEAR_F_MIN = (1e-3, 2e-3)
#: The inscribed pyramid's reach, over μ f_z, in the direction of a face: the narrowest allowed.
INSCRIBED = 1.0 / np.sqrt(2.0)
#: The library's pyramid's reach, over μ f_z, at its corners: the widest allowed anywhere.
CIRCUMSCRIBED = np.sqrt(2.0)
#: The moments the inside wrenches carry: the cone must not depend on them, however large.
MOMENTS = (np.zeros(3), np.array([4.0, -3.0, 1.5]), np.array([-20.0, 15.0, -8.0]),
           np.array([1e4, -1e4, 5e3]))
#: The axes' names, for a direction (°) that lies along one.
AXES = {0: "+x", 90: "+y", 180: "−x", 270: "−y"}


def _numbers(values: np.ndarray) -> str:
    """Numbers to four significant digits, so that a small one still shows."""
    return "[" + ", ".join(f"{x + 0.0:.4g}" for x in values) + "]"


def _show(w: np.ndarray) -> str:
    return f"f = {_numbers(w[:3])} N, m = {_numbers(w[3:])} N·m"


def _towards(direction: float) -> str:
    """A direction of the sole's x–y plane in words, with its axis if it lies along one."""
    degrees = float(np.degrees(direction)) % 360.0
    axis = AXES.get(round(degrees), "") if abs(degrees - round(degrees)) < 1e-6 else ""
    return f"towards {degrees:.1f}°" + (f" (along {axis})" if axis else "")


def _just_above(f_min: float) -> float:
    relative, absolute = NEAR_F_MIN
    return f_min * (1.0 + relative) + absolute


def _just_below(f_min: float) -> float:
    relative, absolute = NEAR_F_MIN
    return f_min * (1.0 - relative) - absolute


def inside_wrenches(mu: float, f_min: float) -> list[np.ndarray]:
    """Wrenches well inside the cone (``|f_xy|`` ≤ 0.6 μ f_z), with f_z from just above f_min
    (:data:`NEAR_F_MIN`) to 100 kN (no cap on f_z belongs in the cone), any moment."""
    wrenches = []
    for fz in (_just_above(f_min), f_min + 50.0, 300.0, 1e5):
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
    below = _just_below(f_min)
    cases.append((np.array([0.0, 0.0, below, 0.0, 0.0, 0.0]),
                  f"f_z = {below:.6g} N, just below f_min = {f_min:g} N: the unilateral row "
                  "is f_z ≥ f_min, with f_min itself as the bound"))
    return cases


#: The horizontal directions in which the rows' reach is measured (every 0.25°).
DIRECTIONS = np.arange(1440) * 2.0 * np.pi / 1440
#: How far (relative) a face or a reach may pass its bound before the grader refuses it: room for
#: constants rounded to three digits, such as 0.707 for 1/√2 (a face 1.5e-4 outside the cone),
#: well below any pyramid meant to be wider (1 % and more).
FACE_TOLERANCE = 1e-3


def _accepts(g: np.ndarray, h: np.ndarray, w: np.ndarray) -> bool:
    """Whether ``g @ w <= h``, each row measured on its own scale: rows scaled by any factor
    describe the same pyramid."""
    scale = np.maximum(np.abs(g).max(axis=1), np.abs(h))
    scale[scale == 0.0] = 1.0
    return bool(np.all((g @ w - h) / scale <= 1e-9 * max(1.0, float(np.abs(w).max()))))


def _limits(g: np.ndarray, h: np.ndarray, fz: float) -> np.ndarray:
    """(rows, directions): how far each row lets the tangential force go in each of
    :data:`DIRECTIONS` at normal force ``fz`` and no moment, inf where the row does not stop it
    (a row that leans that way by less than 1e-9 of its length does not)."""
    along = g[:, :2] @ np.vstack([np.cos(DIRECTIONS), np.sin(DIRECTIONS)])   # (rows, θ)
    stops = along > 1e-9 * np.hypot(g[:, 0], g[:, 1])[:, None]
    room = (h - g[:, 2] * fz)[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(stops, room / along, np.inf)


def reach(g: np.ndarray, h: np.ndarray, fz: float) -> np.ndarray:
    """How far the rows let the tangential force go in each of :data:`DIRECTIONS`, at normal
    force ``fz`` and no moment (inf where nothing stops it): the boundary of the pyramid's
    section, the largest r with ``g @ [r cos θ, r sin θ, fz, 0, 0, 0] <= h``."""
    return _limits(g, h, fz).min(axis=0)


def open_direction(g: np.ndarray, h: np.ndarray, fz: float) -> float | None:
    """A direction (rad) in which no row stops the tangential force, or None: a missing face."""
    unstopped = ~np.isfinite(reach(g, h, fz))
    return float(DIRECTIONS[np.flatnonzero(unstopped)[0]]) if unstopped.any() else None


def _distinct_side_rows(g: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rows with a tangential part, each scaled to a unit tangential normal, written once: a
    face written twice (or scaled) is still one face."""
    length = np.hypot(g[:, 0], g[:, 1])
    side = length > 0.0
    rows = np.column_stack([g[side], h[side]]) / length[side, None]
    rows = np.unique(np.round(rows, 12), axis=0)
    return rows[:, :-1], rows[:, -1]


def widest_face(g: np.ndarray, h: np.ndarray, mu: float, fz: float) -> tuple[float, float]:
    """The normal's direction (rad) of the face farthest from the normal axis, and that
    distance over μ f_z.

    A face is a row that alone bounds the pyramid's section in some direction (a row that only
    ever ties with others, such as one through the corners, is not one). Its distance from the
    axis, (h − g_z f_z)/‖(g_x, g_y)‖, is what it lets the tangential force reach along its own
    normal: μ f_z for a face that touches the cone, as the library's four do, less for one that
    cuts into it, more for one outside the cone (whether or not another face cuts that part off).
    """
    g, h = _distinct_side_rows(g, h)
    limits = _limits(g, h, fz)
    nearest = limits.min(axis=0)
    ties = limits <= nearest + 1e-9 * np.maximum(1.0, np.abs(nearest))        # (rows, θ)
    alone = np.isfinite(nearest) & (ties.sum(axis=0) == 1)
    faces = np.unique(np.argmax(ties[:, alone], axis=0))
    if faces.size == 0:
        return 0.0, 0.0
    normals = g[faces, :2]
    distance = (h[faces] - g[faces, 2] * fz) / np.hypot(normals[:, 0], normals[:, 1]) / (mu * fz)
    k = int(np.argmax(distance))
    return float(np.arctan2(normals[k, 1], normals[k, 0])), float(distance[k])


def widest_reach(g: np.ndarray, h: np.ndarray, mu: float, fz: float) -> tuple[float, float]:
    """The direction (rad) and the reach, over μ f_z, where the rows let the tangential force go
    farthest: at most :data:`CIRCUMSCRIBED`, the library's pyramid at its corners."""
    r = reach(g, h, fz) / (mu * fz)
    k = int(np.argmax(r))
    return float(DIRECTIONS[k]), float(r[k])


def narrowest_reach(g: np.ndarray, h: np.ndarray, mu: float, fz: float) -> tuple[float, float]:
    """The direction (rad) and the reach, over μ f_z, where the rows stop the tangential force
    nearest the normal axis: at least :data:`INSCRIBED` for a pyramid no narrower than the
    inscribed one."""
    r = reach(g, h, fz) / (mu * fz)
    k = int(np.argmin(r))
    return float(DIRECTIONS[k]), float(r[k])


def _inside_hint(g: np.ndarray, h: np.ndarray, mu: float, f_min: float, w: np.ndarray) -> str:
    """What a rejected wrench inside the cone says of the rows, in words."""
    insides = inside_wrenches(mu, f_min)
    no_moment = np.concatenate([w[:3], np.zeros(3)])
    if _accepts(g, h, no_moment) and not _accepts(g, h, w):
        return (" — because of its moment: the friction cone limits the force only, leave the "
                "moment columns of G at zero")
    if all(_accepts(-g, -h, inside) for inside in insides):
        return " — check the signs: every row must read (something) ≤ h"
    pressing = np.array([0.0, 0.0, f_min + 50.0, 0.0, 0.0, 0.0])
    if not np.any(w[:2]) and w[2] < f_min + 50.0 and _accepts(g, h, pressing):
        return (f" — it presses with f_z = {w[2]:.6g} N, just above f_min = {f_min:g} N, and your "
                "rows ask for more: the unilateral row is f_z ≥ f_min with the argument f_min "
                "itself as its bound (−f_z ≤ −f_min), not a fixed number nor f_min plus a margin")
    if not np.any(w[:2]) and w[2] > f_min + 50.0 and _accepts(g, h, pressing):
        return (f" — it presses with f_z = {w[2]:.6g} N, and your rows refuse so hard a push "
                "though they accept a lighter one: no upper bound on the normal force belongs in "
                "the friction cone")
    normal = np.all(g[:, [0, 1, 3, 4, 5]] == 0.0, axis=1) & (g[:, 2] != 0.0)
    flip = np.where(normal, -1.0, 1.0)
    if normal.any() and all(_accepts(flip[:, None] * g, flip * h, inside) for inside in insides):
        return (" — check the sign of the normal-force row: f_z ≥ f_min reads −f_z ≤ −f_min, "
                "a row [0, 0, −1, 0, 0, 0] with bound −f_min")
    side = np.any(g[:, :2] != 0.0, axis=1)
    if side.any() and np.all(g[side, 2] == 0.0):
        return (" — your rows bound f_x and f_y by a constant, not by μ f_z: friction grows with "
                "the normal force, so each side row needs −μ in the f_z column, with bound 0 "
                "(|f_x| ≤ μ f_z reads f_x − μ f_z ≤ 0), not the bound μ f_min")
    flipped_mu = g.copy()
    flipped_mu[side, 2] *= -1.0
    if side.any() and all(_accepts(flipped_mu, h, inside) for inside in insides):
        return (" — check the sign of the μ f_z entries in the rows of f_x and f_y: pressing "
                "harder on the ground must allow more friction, not less")
    for axis, name in ((0, "f_x"), (1, "f_y")):
        turned = [np.concatenate([np.roll(inside[:3], axis + 1), inside[3:]])
                  for inside in insides]
        if all(_accepts(g, h, inside) for inside in turned):
            return (f" — your cone's normal is {name}: in the sole's frame the normal force is "
                    "f_z, the third entry of the wrench, and the rows bound f_x and f_y by μ f_z")
    misplaced = side & (g[:, 2] == 0.0)
    if misplaced.any():
        k = int(np.flatnonzero(misplaced)[0])
        return (f" — your row {k}, {_numbers(g[k, :3])} on the forces with bound "
                f"{h[k]:.4g}, bounds a tangential force by a number: the unilateral row acts on "
                "f_z, the third entry of the wrench (−f_z ≤ −f_min), and a friction row has −μ in "
                "the f_z column with bound 0")
    tangential = float(np.hypot(w[0], w[1]))
    if tangential > 0 and _accepts(g, h, np.concatenate([[0.0, 0.0], w[2:]])):
        reached = reach(g, h, w[2])[np.argmin(np.abs(DIRECTIONS - np.arctan2(w[1], w[0])
                                                     % (2.0 * np.pi)))]
        return (f" — your cone is too narrow: it stops the tangential force at "
                f"{reached / w[2]:.3g} f_z in that direction, where μ = {mu:g} allows "
                f"{mu:g} f_z (the inscribed pyramid reaches at least {mu * INSCRIBED:.3g} f_z,"
                " the nearest reach accepted)")
    return ""


def _integer_cast(rows: tuple[Any, Any]) -> str:
    """Names G or h built as integers, where μ and f_min are truncated (0.5 becomes 0)."""
    names = [name for name, value in zip(("G", "h"), rows, strict=True)
             if np.issubdtype(np.asarray(value).dtype, np.integer)]
    if not names:
        return ""
    kind = "is an integer array" if len(names) == 1 else "are integer arrays"
    return (f" — your {' and '.join(names)} {kind}: storing μ or f_min in it truncates them "
            "(0.5 becomes 0); build it with floats (np.zeros((5, 6)), not "
            "np.zeros((5, 6), dtype=int))")


def _check_rows(friction_rows: Any) -> str:
    for mu, f_min in CASES:
        what = f"friction_rows(mu={mu:g}, f_min={f_min:g})"
        result = call(friction_rows, what, mu, f_min)
        try:
            _check_case(result, what, mu, f_min)
        except Failed as failed:
            if isinstance(result, tuple | list) and len(result) == 2:
                raise Failed(f"{failed}{_integer_cast(result)}") from None
            raise
    return ("your rows accept wrenches inside the cone, whatever their moment, and reject "
            f"pulling and too light (even just below f_min) ones, for {len(CASES)} pairs of μ and "
            "f_min; a row stops the tangential force in every direction, no face of your "
            "pyramid lies outside the cone, and in every "
            "direction it lets the tangential force reach at least μ/√2 f_z, as far as the "
            "inscribed pyramid's faces, and at most √2 μ f_z, as far as the library's corners")


def _check_case(result: Any, what: str, mu: float, f_min: float) -> None:
    """Raises :class:`Failed` if the rows ``result`` returned for (μ, f_min) are not a cone's."""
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
    h = as_array(h_raw, f"h from {what}", (rows,),
                 "a flat vector, one bound per row of G: a column (k, 1) compared with G @ w "
                 "broadcasts to a (k, k) table — return h.ravel()")
    for w in inside_wrenches(mu, f_min):
        if not _accepts(g, h, w):
            raise Failed(f"with μ = {mu:g}, f_min = {f_min:g} your rows reject a wrench "
                         f"inside the cone: {_show(w)}{_inside_hint(g, h, mu, f_min, w)}")
    for w, why in outside_wrenches(mu, f_min):
        if _accepts(g, h, w):
            raise Failed(f"with μ = {mu:g}, f_min = {f_min:g} your rows accept {why} "
                         f"({_show(w)})")
    for fz in (f_min + 1.0, 300.0):
        unstopped = open_direction(g, h, fz)
        if unstopped is not None:
            raise Failed(
                f"with μ = {mu:g}, f_min = {f_min:g} and f_z = {fz:g} N no row of yours stops "
                f"the tangential force {_towards(unstopped)} in the sole's x–y plane, so a sole "
                "slides there however hard it presses: a face of the pyramid is missing")
        direction, widest = widest_face(g, h, mu, fz)
        if widest > 1.0 + FACE_TOLERANCE:
            raise Failed(
                f"with μ = {mu:g}, f_min = {f_min:g} and f_z = {fz:g} N a face of your "
                f"pyramid lies outside the cone: its normal points {_towards(direction)} in the "
                f"sole's x–y plane and it stands {widest:.5g} μ f_z from the normal axis, where "
                "the cone's edge is at μ f_z — each face must touch the cone (as the library's "
                "four do, |f_x| ≤ μ f_z and |f_y| ≤ μ f_z) or cut into it")
        direction, widest = widest_reach(g, h, mu, fz)
        if widest > CIRCUMSCRIBED * (1.0 + FACE_TOLERANCE):
            raise Failed(
                f"with μ = {mu:g}, f_min = {f_min:g} and f_z = {fz:g} N your pyramid is too "
                f"coarse: {_towards(direction)} in the sole's x–y plane your rows let the "
                f"tangential force reach {widest:.5g} μ f_z, beyond the {CIRCUMSCRIBED:.4g} μ f_z "
                "the library's pyramid allows at its corners, so a sole slides far outside the "
                "cone there — use four faces or more, each touching the cone or cutting into it")
        direction, narrowest = narrowest_reach(g, h, mu, fz)
        if narrowest < INSCRIBED * (1.0 - FACE_TOLERANCE):
            raise Failed(
                f"with μ = {mu:g}, f_min = {f_min:g} and f_z = {fz:.6g} N your pyramid is too "
                f"narrow: {_towards(direction)} in the sole's x–y plane your rows "
                f"stop the tangential force at {narrowest:.5g} μ f_z, where the inscribed pyramid "
                f"(μ/√2 in place of μ) reaches at least {INSCRIBED:.4g} μ f_z in every direction"
                " — the nearest reach accepted")


def grade_friction_rows(answer: Any) -> Feedback:
    """Exercise 4: ``answer(mu, f_min)`` returns the rows (G, h) of one sole's friction cone."""
    return grade(EXERCISE, answer, "a function friction_rows(mu, f_min)", _check_rows,
                 library=(friction_cones,))
