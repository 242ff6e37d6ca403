r"""Exercise 8: strict priorities, the two-level cascade on a 2-DoF toy.

The student writes ``cascade(A1, b1, A2, b2, w2, C, d)`` that returns the :math:`x \in
\mathbb{R}^2` of a two-level lexicographic least-squares problem, the cascade of
:mod:`vmwbc.wbc.cascade` (Escande, Mansard, Wieber, IJRR 2014) cut down to two levels and one
hard inequality:

.. math::

    r_1^* = A_1 x_1 - b_1,\quad
    x_1 \in \arg\min_x \lVert A_1 x - b_1\rVert^2 \ \text{s.t.}\ C x \le d, \\
    x^* = \arg\min_x\ (A_2 x - b_2)^T W_2 (A_2 x - b_2)
    \ \text{s.t.}\ C x \le d,\ A_1 x - b_1 = r_1^*,

with :math:`W_2 = \mathrm{diag}(w_2)`, a diagonal of per-row weights as in eq. 6: level 1 keeps
its optimum, its residual, as an equality below it, and the hard constraint holds at every level.
In the toy, level 1 is balance (the CoM over the foot), level 2 the hand and the arm's posture,
the inequality the arm's joint limit: balance strictly above the hand, as in the package's
default hierarchy.

The reference, :func:`lexicographic`, is exact: a problem this small is solved by trying every
set of active inequality rows. The grader checks the student's x on :data:`CASES`: hand-made ones
(every argument varied: a level 1 that leaves a line of optima or fixes x, a rank-deficient
:math:`A_1`, a level 2 met or not, the inequality inactive, active at level 1 or at level 2 only),
then problems generated with a fixed seed. On the first that differs it says which level is off
(the inequality broken, level 1 above its optimum, level 2 above its best on level 1's optima) and
names the slip that explains every case.

One idea, exercise 8's grader, in about 470 lines: the exact reference, the cases, the catalogue
of slips a message can name and the prediction of 8c all read the same cases, so they stay
together.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from itertools import combinations
from typing import Any, NamedTuple

import numpy as np
from scipy.linalg import null_space

from vmwbc.course.feedback import (
    Failed,
    Feedback,
    as_array,
    call_on_copies,
    fmt,
    grade,
    named_slip,
    not_yet,
)
from vmwbc.course.predictions import PREDICTION, grade_prediction
from vmwbc.errors import VmwbcInputError

EXERCISE = "Exercise 8a"

#: The arguments of the student's function, in order.
ARGUMENTS = ("A1", "b1", "A2", "b2", "w2", "C", "d")
#: Below this an equation or an inequality counts as met: the reference is exact to ~1e-15.
EXACT = 1e-10
#: How close the student's x must be to the reference (m): the solution's two cvxpy problems
#: (Clarabel, cvxpy's default here, at its default tolerances) land within 2.4e-8 of it on every
#: case, and each slip moves x by 6e-3 or more on some case (tests/test_graders.py checks both).
TOLERANCE = 1e-6
#: The relative tolerance with which a slip is named, on top of TOLERANCE: a slip can take x far
#: from the toy's scale (b1 at zero puts generated problem 12's x 15 m away), where a solver's
#: accuracy is relative (cvxpy lands 1e-5 off there); slips differ by 6e-3 or more.
SLIP_RTOL = 1e-5


class CascadeCase(NamedTuple):
    """One call of the student's function: the two levels and the hard inequality."""

    name: str
    A1: np.ndarray
    b1: np.ndarray
    A2: np.ndarray
    b2: np.ndarray
    w2: np.ndarray
    C: np.ndarray
    d: np.ndarray


def _frozen(value: Any) -> np.ndarray:
    """``value`` as a float array that cannot be written to: a student's function that changes
    its arguments in place must not change a case, nor the toy that the notebook's cells use."""
    array = np.array(value, dtype=float)
    array.flags.writeable = False
    return array


def _case(name: str, a1: Any, b1: Any, a2: Any, b2: Any, w2: Any, c: Any, d: Any) -> CascadeCase:
    return CascadeCase(name, *(_frozen(value) for value in (a1, b1, a2, b2, w2, c, d)))


#: The toy of the notebook: x = (s, a), the torso's forward shift and the arm's extension (m).
#: Level 1, balance: the CoM c = s + 0.3 a over the foot, c = 0. Level 2: the hand h = s + a at
#: its goal 0.5 m (weight 1) and the arm at home, a = 0 (weight 0.01). The joint limit a ≤ 0.4.
TOY = _case("the toy: the hand's goal 0.5 m ahead",
            [[1.0, 0.3]], [0.0], [[1.0, 1.0], [0.0, 1.0]], [0.5, 0.0], [1.0, 0.01],
            [[0.0, 1.0]], [0.4])

#: The hand-made cases of the checks: each argument takes several values, each kind of solution
#: appears; the first that differs is the one a message names, so they come first.
HANDMADE = (
    TOY,
    TOY._replace(name="the toy with the goal 0.2 m ahead", b2=_frozen([0.2, 0.0])),
    _case("the goal 0.3 m behind, other weights, a torso limit s ≥ −0.05 that binds",
          [[1.0, 0.3]], [0.02], [[1.0, 1.0], [0.0, 1.0]], [-0.3, 0.0], [2.0, 0.5],
          [[-1.0, 0.0]], [0.05]),
    _case("level 1 fixes x: the CoM and the torso's shift both prescribed",
          [[1.0, 0.3], [1.0, 0.0]], [0.0, 0.05], [[1.0, 1.0], [0.0, 1.0]], [0.5, 0.0],
          [1.0, 0.01], [[0.0, 1.0]], [0.4]),
    _case("a rank-deficient A1 whose two rows disagree: level 1 unmet, a line of optima",
          [[1.0, 0.3], [2.0, 0.6]], [0.1, 0.0], [[1.0, 1.0], [0.0, 1.0]], [0.4, 0.1],
          [1.0, 0.1], [[0.0, 1.0]], [0.5]),
    _case("level 1 unmet because of the limit: the arm asked 0.6 m, held at 0.4 m",
          [[0.0, 1.0]], [0.6], [[1.0, 1.0], [1.0, 0.0]], [0.5, 0.1], [2.0, 0.5],
          [[0.0, 1.0]], [0.4]),
    _case("the limit on s + a binds at level 1, which then fixes x",
          [[1.0, 0.0], [0.0, 1.0]], [0.3, 0.3], [[1.0, -1.0], [0.0, 1.0]], [0.0, 0.2],
          [1.0, 1.0], [[1.0, 1.0]], [0.4]),
    _case("level 2 met: the hand and the arm both reach their targets on level 1's line",
          [[1.0, 0.3]], [0.05], [[1.0, 1.0], [0.0, 1.0]], [0.26, 0.3], [1.0, 3.0],
          [[0.0, 1.0]], [0.6]),
    _case("a level 2 that pulls the CoM back, another CoM row, the limit far",
          [[1.0, 0.5]], [0.0], [[1.0, 1.0], [1.0, -1.0]], [-0.4, 0.2], [0.3, 1.5],
          [[0.0, 1.0]], [1.0]),
)


Level = tuple[np.ndarray, np.ndarray]


def _best(a: np.ndarray, b: np.ndarray, m: np.ndarray, r: np.ndarray,
          g: np.ndarray, h: np.ndarray) -> np.ndarray | None:
    r"""The minimum-norm minimiser of ‖a x − b‖² on :math:`\{m x = r\}`, moved along an
    orthonormal basis Z of m's null space, if that set is not empty and the point meets
    g x ≤ h; else None."""
    x0 = np.linalg.lstsq(m, r, rcond=None)[0] if len(m) else np.zeros(m.shape[1])
    if np.abs(m @ x0 - r).max(initial=0.0) > EXACT:
        return None  # the equations disagree: the set is empty
    z = null_space(m) if len(m) else np.eye(m.shape[1])
    x = x0 + z @ np.linalg.lstsq(a @ z, b - a @ x0, rcond=None)[0]
    return x if np.all(g @ x <= h + EXACT) else None


def _solve_level(a: np.ndarray, b: np.ndarray, m: np.ndarray, r: np.ndarray, g: np.ndarray,
                 h: np.ndarray) -> np.ndarray:
    """argmin ‖a x − b‖² s.t. m x = r, g x ≤ h, by every set of active rows of g (fewest first,
    so that a tie keeps the point with the fewest rows active)."""
    best, cost = None, np.inf
    for size in range(len(g) + 1):
        for active in combinations(range(len(g)), size):
            rows = list(active)
            x = _best(a, b, np.vstack([m, g[rows]]), np.concatenate([r, h[rows]]), g, h)
            if x is not None and (value := float(np.sum((a @ x - b) ** 2))) < cost - EXACT:
                best, cost = x, value
    if best is None:
        raise VmwbcInputError("lexicographic: the hard constraints g x ≤ h have no solution")
    return best


def lexicographic(levels: Sequence[Level], g: np.ndarray | None = None,
                  h: np.ndarray | None = None, keep_as_inequality: bool = False) -> np.ndarray:
    """The strict-priority solution of ``levels`` [(A, b), highest first] under g x ≤ h.

    Each level minimises ‖A x − b‖² with the residuals of the levels above kept as equalities
    (their optimal set), the hard inequality at every level. ``keep_as_inequality`` keeps them
    as A x − b ≤ r* instead: one of the slips, not the cascade.
    """
    n = levels[0][0].shape[1]
    g = np.zeros((0, n)) if g is None else g
    h = np.zeros(0) if h is None else h
    m, r = np.zeros((0, n)), np.zeros(0)
    x = np.zeros(n)
    for a, b in levels:
        x = _solve_level(a, b, m, r, g, h)
        if keep_as_inequality:
            g, h = np.vstack([g, a]), np.concatenate([h, a @ x])
        else:
            m, r = np.vstack([m, a]), np.concatenate([r, a @ x])
    return x


def _weighted(case: CascadeCase, weights: np.ndarray | None = None) -> Level:
    """Level 2 as least-squares rows: √w₂ A₂ and √w₂ b₂, so that w₂ enters the cost once."""
    root = np.sqrt(case.w2 if weights is None else weights)
    return root[:, None] * case.A2, root * case.b2


def reference_cascade(case: CascadeCase) -> np.ndarray:
    """The cascade's x for one case: balance (level 1) ≻ level 2, C x ≤ d at both."""
    return lexicographic([(case.A1, case.b1), _weighted(case)], case.C, case.d)


def generated_cases(count: int = 12, seed: int = 8) -> tuple[CascadeCase, ...]:
    """``count`` random problems, the same at every call (numpy's generator, ``seed``): A1 of one
    row, two or two parallel ones, a well-conditioned A2 (level 2 has one optimum), w2 in
    [0.05, 2], one inequality row whose bound d lies up to 0.2 m on either side of the
    cascade's x without it (within 2 m of 0), so that it binds about half the time."""
    rng = np.random.default_rng(seed)
    cases: list[CascadeCase] = []
    while len(cases) < count:
        kind = len(cases) % 3                  # 0: one row, 1: two rows, 2: two parallel rows
        a1 = rng.uniform(-1.0, 1.0, (1 if kind == 0 else 2, 2))
        if kind == 2:
            a1[1] = rng.uniform(0.5, 2.0) * a1[0]
        a2 = rng.uniform(-1.0, 1.0, (2, 2))
        if np.linalg.cond(a2) > 20.0 or (kind == 1 and np.linalg.cond(a1) > 20.0):
            continue                           # an ill-conditioned draw: draw again
        c = rng.normal(size=(1, 2))
        case = _case(f"generated problem {len(cases) + 1} of {count} (numpy seed {seed})", a1,
                     rng.uniform(-0.5, 0.5, len(a1)), a2, rng.uniform(-0.5, 0.5, 2),
                     rng.uniform(0.05, 2.0, 2), c / np.linalg.norm(c), [0.0])
        free = reference_cascade(case._replace(d=np.array([1e3])))
        if np.abs(free).max() > 2.0:
            continue                           # far from the toy's scale (m): draw again
        cases.append(case._replace(d=_frozen(case.C @ free + rng.uniform(-0.2, 0.2))))
    return tuple(cases)


#: Every case of the checks: the hand-made ones, then the generated ones.
CASES = (*HANDMADE, *generated_cases())


def level_errors(case: CascadeCase, x: np.ndarray) -> tuple[float, float]:
    """‖A₁x − b₁‖² and (A₂x − b₂)ᵀ W₂ (A₂x − b₂) at x."""
    a2, b2 = _weighted(case)
    return float(np.sum((case.A1 @ x - case.b1) ** 2)), float(np.sum((a2 @ x - b2) ** 2))


def _with_toy(*names: str) -> Callable[[CascadeCase], np.ndarray]:
    """The slip of arguments fixed at the toy's values; b1, zero in the toy, is then zeros, one
    per row of the A1 in use, the case's or the toy's (b1 ignored)."""
    def slip(case: CascadeCase) -> np.ndarray:
        fixed = case._replace(**{name: getattr(TOY, name) for name in names})
        if "b1" in names and not TOY.b1.any():
            fixed = fixed._replace(b1=np.zeros(len(fixed.A1)))
        return reference_cascade(fixed)
    return slip


def _fixed_at(name: str) -> str:
    toy = getattr(TOY, name)
    return f"the toy's value {fmt(toy)}" if toy.any() else "zero (the toy's value)"


def _fixed_hint(names: tuple[str, ...]) -> str:
    """The hint for arguments fixed at the toy's values: 'use the C and d arguments: …'."""
    arguments = f"the {names[0]} argument" if len(names) == 1 else \
        f"the {' and '.join(names)} arguments"
    fixed = " and ".join(f"{name} fixed at {_fixed_at(name)}" for name in names)
    return f"use {arguments}: your x is the cascade's with {fixed}"


#: One argument fixed at the toy's value, then two at once: those a hint names.
FIXED = (*((name,) for name in ARGUMENTS), *combinations(ARGUMENTS, 2))


def _level_1(case: CascadeCase) -> np.ndarray:
    """x₁, level 1's solution under C x ≤ d."""
    return _solve_level(case.A1, case.b1, np.zeros((0, 2)), np.zeros(0), case.C, case.d)


def _kept_at(case: CascadeCase, target: Callable[[np.ndarray], np.ndarray],
             x1: np.ndarray | None = None) -> np.ndarray | None:
    """Level 2 solved with A₁x = target(A₁x₁) kept (a sign slip if target is not the identity),
    None when no x meets it and C x ≤ d (a solver then reports the problem infeasible). ``x1``
    is level 1's solution, under C x ≤ d unless given (a slip that leaves C x ≤ d out)."""
    x1 = _level_1(case) if x1 is None else x1
    try:
        return _solve_level(*_weighted(case), case.A1, target(case.A1 @ x1), case.C, case.d)
    except VmwbcInputError:
        return None


def _clipped(case: CascadeCase) -> np.ndarray:
    """The cascade without C x ≤ d, then moved onto the boundary of the rows it breaks."""
    x = lexicographic([(case.A1, case.b1), _weighted(case)])
    broken = case.C @ x > case.d
    rows = case.C[broken]
    return x - np.linalg.pinv(rows) @ (rows @ x - case.d[broken]) if broken.any() else x


def _weighted_sum(case: CascadeCase, inequality: bool) -> np.ndarray:
    a2, b2 = _weighted(case)
    stacked = (np.vstack([case.A1, a2]), np.concatenate([case.b1, b2]))
    return lexicographic([stacked], *((case.C, case.d) if inequality else ()))


#: The usual slips, each as the x it gives on a case.
SLIPS: dict[str, Callable[[CascadeCase], np.ndarray]] = {
    "level 1's optimum is not kept: this is one weighted sum of both levels, eq. 4's "
    "compromise. Solve level 1 first, then level 2 with level 1's residual kept as an equality, "
    "A₁x − b₁ = r₁*": lambda c: _weighted_sum(c, inequality=True),
    "level 1's optimum is not kept and the inequality is ignored: this is one weighted sum of "
    "both levels, without C x ≤ d. Solve level 1 first (under C x ≤ d), then level 2 with "
    "A₁x − b₁ = r₁* and C x ≤ d": lambda c: _weighted_sum(c, inequality=False),
    "level 1's optimum is kept as an inequality only, A₁x − b₁ ≤ r₁*: level 2 then pushes level "
    "1's residual below r₁*, away from its optimum. Keep it as an equality, A₁x − b₁ = r₁*":
        lambda c: lexicographic([(c.A1, c.b1), _weighted(c)], c.C, c.d,
                                keep_as_inequality=True),
    "x is level 2's own optimum, as if the levels were swapped or level 1 were dropped: level 1 "
    "(A1, b1, balance) comes first, and level 2 (A2, b2, w2) is solved only among level 1's "
    "optima":
        lambda c: lexicographic([_weighted(c), (c.A1, c.b1)], c.C, c.d),
    "level 2's weights w2 are dropped: its cost is (A₂x − b₂)ᵀ W₂ (A₂x − b₂) with W₂ = "
    "diag(w2); as least squares, scale its rows by √w2":
        lambda c: lexicographic([(c.A1, c.b1), (c.A2, c.b2)], c.C, c.d),
    "the weights enter once: scale level 2's rows by √w2, not by w2 (that squares them)":
        lambda c: lexicographic([(c.A1, c.b1), _weighted(c, c.w2 ** 2)], c.C, c.d),
    "the inequality C x ≤ d is ignored: it is a hard constraint, kept at both levels":
        lambda c: lexicographic([(c.A1, c.b1), _weighted(c)]),
    "level 2 moved nothing: x is level 1's minimum-norm solution. Level 2 is solved in level 1's "
    "null space, N₁ = I − A₁⁺A₁ (from A1: I − A₂⁺A₂ is level 2's own, and A₂N₂ = 0 leaves it no "
    "room)": lambda c: lexicographic([(c.A1, c.b1)], c.C, c.d),
    "level 1's optimum is kept as A₁x = b₁ (as if level 1 were always met; this also happens "
    "when level 1 is skipped), or with its residual's sign flipped, A₁x − b₁ = −r₁* (that is "
    "A₁x = 2b₁ − A₁x₁): where level 1 is unmet no x meets either, and both give the same x "
    "elsewhere. Solve level 1 first and keep A₁x − b₁ = r₁*, with r₁* = A₁x₁ − b₁ (x = x₁ "
    "always meets it)": lambda c: _kept_at(c, lambda a1x1: 2 * c.b1 - a1x1),
    "b₁'s sign is flipped in the kept equation, A₁x + b₁ = r₁* (that is A₁x = A₁x₁ − 2b₁): "
    "keep A₁x − b₁ = r₁*, with r₁* = A₁x₁ − b₁ (x = x₁ always meets it)":
        lambda c: _kept_at(c, lambda a1x1: a1x1 - 2 * c.b1),
    "C x ≤ d is left out of level 1 (it is only in level 2): level 1's x₁ may then break it, "
    "and where it does no x meets both C x ≤ d and the kept A₁x = A₁x₁ (a solver reports level "
    "2 infeasible). The kept equation is right; put C x ≤ d into level 1's solve too":
        lambda c: _kept_at(c, lambda a1x1: a1x1, x1=lexicographic([(c.A1, c.b1)])),
    "C x ≤ d is not in the solves: x is the cascade without it, then moved onto C x = d. That "
    "moves level 1 off its optimum; put C x ≤ d into both solves (with it, level 1's optimum "
    "is found among the x that meet it)": _clipped,
    **{_fixed_hint(names): _with_toy(*names) for names in FIXED},
}


def _call(case: CascadeCase) -> str:
    return "cascade(" + ", ".join(f"{name}={fmt(getattr(case, name))}"
                                  for name in ARGUMENTS) + ")"


#: Two ways of holding level 1 only nearly, which a level's error alone does not tell apart.
LOOSE = ("A bound such as ‖A₁x − b₁‖² ≤ its optimum + ε lets x move by about √ε, and one QP "
         "with a large weight on level 1 still trades some of it for level 2: a weighted sum "
         "with a large weight is not a strict level.")


def _fixed(case: CascadeCase) -> str:
    """The numpy trap where level 1 fixes x, if it does on ``case``."""
    if null_space(case.A1).shape[1]:
        return ""
    return (" Here level 1 fixes x: its null space is empty, N₁ = I − A₁⁺A₁ holds only "
            "rounding errors, and pinv(A2 @ N1), whose cut-off is relative to that matrix's "
            "own largest singular value, inverts them; move along Z = "
            "scipy.linalg.null_space(A1), which has no column here.")


def _error(value: float) -> str:
    """A level's error for a message: 0 below :data:`EXACT`, not its rounding noise (1e-35)."""
    return fmt(value if value > EXACT else 0.0)


def _diagnosis(case: CascadeCase, x: np.ndarray) -> str:
    """Which level the student's x gets wrong, in words."""
    excess = case.C @ x - case.d
    if np.any(excess > TOLERANCE):
        return (f"it breaks the hard constraint C x ≤ d by {fmt(excess.max())} (C x = "
                f"{fmt(case.C @ x)}, d = {fmt(case.d)}), which holds at both levels")
    error_1, error_2 = level_errors(case, x)
    best_1, best_2 = level_errors(case, reference_cascade(case))
    if error_1 > best_1 + TOLERANCE:
        return (f"level 1's error ‖A₁x − b₁‖² is {_error(error_1)} there, its optimum "
                f"{_error(best_1)}: level 1 must keep its optimum whatever level 2 asks, as the "
                f"equality A₁x − b₁ = r₁*. {LOOSE}{_fixed(case)}")
    if error_2 > best_2 + TOLERANCE:
        return (f"level 1 is at its optimum, but level 2's weighted error is {_error(error_2)}, "
                f"its best on level 1's optima {_error(best_2)}")
    return ("both levels' errors are right to within 1e-6 but x is not the cascade's: level 1 "
            f"is held only nearly. {LOOSE}")


def _infeasible(case: CascadeCase) -> str:
    """Why a solver may have reported level 2 infeasible on ``case``: the kept equation."""
    r1 = case.A1 @ _level_1(case) - case.b1
    return ("if your solver reported level 2 infeasible (cvxpy then leaves x.value at None), "
            "check the two things that x = x₁ must meet there: the equation that keeps level "
            f"1's optimum, A₁x − b₁ = r₁* with r₁* = A₁x₁ − b₁ (here {fmt(r1)}), its sign first; "
            "and C x ≤ d, which x₁ meets only if level 1 was solved under it. Else, did you "
            "forget a `return`?")


def _digits(x: np.ndarray) -> str:
    return "[" + ", ".join(f"{value:.10g}" for value in x) + "]"


def _versus(x: np.ndarray, expected: np.ndarray) -> str:
    """"x = …, expected …", with ten digits and the difference when rounding hides it."""
    if fmt(x) != fmt(expected):
        return f"x = {fmt(x)}, expected {fmt(expected)}"
    return (f"x = {_digits(x)}, expected {_digits(expected)} (they differ by up to "
            f"{fmt(np.abs(x - expected).max(), 2)})")


def _on_copies(cascade: Any, case: CascadeCase) -> Any:
    """The student's function called on copies of the case's arguments; a :class:`Failed` if it
    changed any of them (the next call, or the notebook's next cell, would see the change)."""
    x, changed = call_on_copies(cascade, _call(case), dict(zip(ARGUMENTS, case[1:], strict=True)))
    if changed:
        raise Failed(f"on {case.name}, {_call(case)} changes its arguments in place: "
                     f"{', '.join(changed)} differ after the call. Compute new arrays "
                     "(w2 = np.sqrt(w2) or root = np.sqrt(w2), not w2 **= 0.5 or w2[:] = …)")
    return x


def _check(cascade: Any) -> str:
    raw = [_on_copies(cascade, case) for case in CASES]
    got = [None if x is None else as_array(x, f"the result of {_call(case)}", (2,),
                                           "x, one entry per DoF: (s, a)")
           for case, x in zip(CASES, raw, strict=True)]
    for k, (case, x) in enumerate(zip(CASES, got, strict=True)):
        where = f"on {case.name} (vmwbc.course.priorities.CASES[{k}]), {_call(case)} returned"
        expected = reference_cascade(case)
        if x is None:
            what = f"None: {_infeasible(case)}"
        elif not np.allclose(x, expected, rtol=0.0, atol=TOLERANCE):
            what = f"{_versus(x, expected)}: {_diagnosis(case, x)}"
        else:
            continue
        raise Failed(f"{where} {what}"
                     + named_slip(got, CASES, SLIPS, rtol=SLIP_RTOL, atol=TOLERANCE))
    return (f"on {len(CASES)} problems level 1 keeps its optimum, level 2 does its best on level "
            "1's optima, and C x ≤ d holds at both")


def grade_cascade(answer: Any) -> Feedback:
    """Exercise 8a: ``answer(A1, b1, A2, b2, w2, C, d)`` returns the cascade's x."""
    return grade(EXERCISE, answer, "a function cascade(A1, b1, A2, b2, w2, C, d)", _check,
                 library=(reference_cascade,))


#: Exercise 8c's question: the posture's weight raised tenfold, where does the hand end?
RAISED_W2 = _frozen([TOY.w2[0], 10.0 * TOY.w2[1]])
#: The answers to 8c, and what each means.
HAND_CHOICES = {"closer": "the hand ends closer to its goal",
                "farther": "the hand ends farther from its goal",
                "same": "the hand ends at the same place"}
#: 8c's advice before a prediction: the grader's cell itself solves the toy, nothing else runs.
PREDICT_FIRST = ("then run this cell again: set `prediction` in the cell above to one of "
                 "{choices}. This cell then solves the toy with your cascade at both weights.")


def grade_posture_prediction(prediction: Any, cascade: Callable[..., Any]) -> Feedback:
    """Exercise 8c: the prediction against what the student's ``cascade`` does on the toy when
    the posture's weight grows from ``TOY.w2`` to :data:`RAISED_W2`.

    The outcome and its explanation are computed here, from the student's cascade, so that no
    cell above the question shows them: the hand's end at both weights, the arm the cascade
    would choose without the joint limit (d = 10 m), and the CoM, which level 1 holds. Only a
    cascade that passes 8a is asked: a wrong one would explain a wrong outcome.
    """
    checked = grade_cascade(cascade)
    if not checked.passed:
        return not_yet(PREDICTION, "the outcome and its explanation are computed from your "
                                   "cascade, and it does not pass 8a yet: solve 8a first ("
                                   f"{checked.message})")

    def solve(w2: np.ndarray, d: np.ndarray) -> np.ndarray:
        return np.asarray(_on_copies(cascade, TOY._replace(w2=w2, d=d)), dtype=float)

    weights = (TOY.w2, RAISED_W2)
    try:
        held = [solve(w2, TOY.d) for w2 in weights]
        free = [solve(w2, _frozen([10.0]))[1] for w2 in weights]   # the arm without its limit
    except Failed as failure:
        return not_yet(PREDICTION, str(failure))
    hands = [x.sum() for x in held]
    change = abs(hands[1] - TOY.b2[0]) - abs(hands[0] - TOY.b2[0])
    outcome = "same" if abs(change) < 1e-6 else ("closer" if change < 0 else "farther")
    com = np.round(TOY.A1[0] @ held[1], 6) + 0.0   # rounded so that −1e-17 prints as 0
    at_limit = all(abs(x[1] - TOY.d[0]) < 1e-6 for x in held)
    arm = (f"Without the joint limit level 2 would extend the arm to {free[0]:.4f} m and "
           f"{free[1]:.4f} m; with it the arm ends at {held[0][1]:.4f} m and {held[1][1]:.4f} m "
           f"(limit {TOY.d[0]} m)")
    why = (f"the hand ends at {hands[0]:.4f} m with the posture's weight {TOY.w2[1]:g} and at "
           f"{hands[1]:.4f} m with {RAISED_W2[1]:g} (goal {TOY.b2[0]} m). {arm}. "
           + (f"The arm is held at its limit both times, and the torso cannot help: level 1 "
              f"keeps the CoM s + 0.3 a at {com:+.4f} m, so s = −0.3 a = "
              f"{held[1][0]:+.4f} m. A weight moves the solution only within the room the levels "
              "above and the hard constraints leave." if at_limit else
              "The arm leaves its limit, so level 2's weights trade the hand against the "
              "posture along level 1's line of optima."))
    return grade_prediction(prediction, HAND_CHOICES, outcome, why, unanswered=PREDICT_FIRST,
                            told_by="your cascade says")
