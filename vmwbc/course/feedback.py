"""What a grader returns: a verdict in plain words, never an exception.

Every grader of the course takes the student's ``answer`` (a value or a function) and returns a
:class:`Feedback`. A notebook shows it as one line: a tick and ``correct: …``, or a cross and
``not solved: …`` (the ``answer = None`` stub is still there) or ``not yet: …`` (the first check
that failed, and what was expected).
"""

from __future__ import annotations

import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

Case = TypeVar("Case")

#: The message for an answer still at its stub.
NOT_SOLVED = "not solved: replace `answer = None` with your code"


@dataclass(frozen=True)
class Feedback:
    """A grader's verdict.

    Attributes:
        passed: whether every check passed.
        message: what was checked, or the first check that failed, in plain words.
        exercise: the exercise's label, such as 'Exercise 1a', shown before the message.
    """

    passed: bool
    message: str
    exercise: str = ""

    @property
    def solved(self) -> bool:
        """Whether the answer is no longer the ``answer = None`` stub."""
        return not self.message.startswith("not solved")

    def __bool__(self) -> bool:
        return self.passed

    def __str__(self) -> str:
        mark = "✔" if self.passed else "✘"
        label = f"{self.exercise} " if self.exercise else ""
        return f"{label}{mark} {self.message}"

    def __repr__(self) -> str:
        return str(self)

    def _repr_markdown_(self) -> str:
        mark = "✔" if self.passed else "✘"
        label = f"**{self.exercise}** " if self.exercise else ""
        return f"{label}{mark} {self.message}"


class Failed(Exception):  # noqa: N818 — a check's verdict, caught inside the graders
    """Raised by a check inside a grader, turned into a failing :class:`Feedback` by it."""


def correct(exercise: str, message: str) -> Feedback:
    """A passing verdict."""
    return Feedback(True, f"correct: {message}", exercise)


def not_yet(exercise: str, message: str) -> Feedback:
    """A failing verdict on an answer that is there but wrong."""
    return Feedback(False, f"not yet: {message}", exercise)


def not_solved(exercise: str) -> Feedback:
    """The verdict on the ``answer = None`` stub."""
    return Feedback(False, NOT_SOLVED, exercise)


def fmt(value: Any, digits: int = 4) -> str:
    """A number or an array, rounded, in one short line."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return repr(value)[:60]
    if array.ndim == 0:
        return f"{float(array):.{digits}g}"
    text = np.array2string(np.round(array, digits) + 0.0, threshold=8, edgeitems=2,
                           separator=", ")
    return " ".join(text.split())


#: Below this relative error two numbers are shown with all their digits, so that they differ.
CLOSE = 1e-2


def versus(value: float, expected: float) -> str:
    """"<value>, expected <expected>" rounded as :func:`fmt`, or, when the two are within
    :data:`CLOSE` of each other, with ten digits and their relative error (else both would read
    alike)."""
    error = abs(value - expected) / max(abs(expected), 1e-300)
    if error >= CLOSE:
        return f"{fmt(value)}, expected {fmt(expected)}"
    return f"{value:.10g}, expected {expected:.10g} (relative error {error:.2g})"


def describe_type(value: Any) -> str:
    """'a str', 'a list', 'a function', 'None'… for a message."""
    if value is None:
        return "None"
    if callable(value):
        return "a function"
    name = type(value).__name__
    return f"an {name}" if name[0] in "aeiou" else f"a {name}"


def call(function: Any, what: str, *args: Any, **kwargs: Any) -> Any:
    """``function(*args, **kwargs)``, with any exception turned into a plain-words failure.

    ``what`` says how it was called, for the message: ``"kernel(m, centers, 0.5, 0.4)"``.
    """
    try:
        return function(*args, **kwargs)
    except Exception as error:  # a student's code may raise anything: report it, never re-raise
        frames = traceback.extract_tb(error.__traceback__)
        where = f" (line {frames[-1].lineno})" if len(frames) > 1 else ""
        raise Failed(f"your function raised {type(error).__name__}{where}: {error} "
                     f"— when called as {what}") from None


def call_on_copies(function: Any, what: str, arguments: dict[str, Any]) -> tuple[Any, list[str]]:
    """:func:`call` on copies of the array ``arguments`` (by name, in order), and the names of
    those the function changed in place: the grader's own arrays stay as they are, and the
    grader can say which input the student's code wrote into."""
    copies = {name: value.copy() if isinstance(value, np.ndarray) else value
              for name, value in arguments.items()}
    result = call(function, what, *copies.values())
    changed = [name for name, value in arguments.items() if isinstance(value, np.ndarray)
               and (copies[name].shape != value.shape or not np.array_equal(copies[name], value))]
    return result, changed


def as_array(value: Any, what: str, shape: tuple[int, ...], rows: str = "") -> np.ndarray:
    """``value`` as a finite float array of ``shape``, or a :class:`Failed` saying why not.

    ``rows`` explains the expected shape in words, e.g. "one row per input m, one column per
    centre"; a transposed answer is named as such.
    """
    if value is None:
        raise Failed(f"{what} is None: did you forget a `return`?")
    if isinstance(value, str | bytes | dict | set):
        raise Failed(f"{what} is {describe_type(value)}, expected an array of numbers")
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise Failed(f"{what} is {describe_type(value)}, expected an array of numbers") from None
    explain = f" ({rows})" if rows else ""
    if array.shape != shape:
        if array.ndim == 2 and array.shape == shape[::-1] and shape[0] != shape[1]:
            raise Failed(f"{what} has shape {array.shape}, expected {shape}{explain}: "
                         "it looks transposed")
        raise Failed(f"{what} has the wrong shape: {array.shape}, expected {shape}{explain}")
    if not np.all(np.isfinite(array)):
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
        where = f" at index {bad}" if bad else ""
        raise Failed(f"{what} contains NaN or inf{where}: every entry must be a finite number")
    return array


def named_slip(got: Sequence[Any], cases: Sequence[Case],
               slips: Mapping[str, Callable[[Case], Any]], rtol: float = 1e-6,
               atol: float = 1e-9) -> str:
    """" — <hint>" for the first of ``slips`` that explains the student's answer, "" if none.

    A slip is a typical wrong formula, ``slip(case)`` its value on one checked case. It is named
    only when it gives the student's value on *every* case (``got[k]`` for ``cases[k]``), so that
    two slips that agree on one case are told apart by the others; a None (no answer) matches
    only a None.
    """
    def same(value: Any, expected: Any) -> bool:
        if value is None or expected is None:  # a slip with no answer on a case: None, as a
            return value is expected           # solver that finds the problem infeasible
        return bool(np.shape(value) == np.shape(expected)
                    and np.allclose(value, expected, rtol=rtol, atol=atol))

    for hint, slip in slips.items():
        try:
            if all(same(value, slip(case)) for value, case in zip(got, cases, strict=True)):
                return f" — {hint}"
        except (TypeError, ValueError, ZeroDivisionError, FloatingPointError):
            continue
    return ""


def as_function(answer: Any, exercise: str, expected: str) -> Feedback | None:
    """None if ``answer`` is callable, else the verdict that says it should be."""
    if answer is None:
        return not_solved(exercise)
    if not callable(answer):
        return not_yet(exercise, f"`answer` is {describe_type(answer)}, expected {expected} "
                                 "(write `answer = your_function`, without parentheses)")
    return None


def is_library(answer: Any, library: Callable[..., Any]) -> bool:
    """Whether ``answer`` is the library's function ``library`` itself, or runs its very code
    (a method of it bound to an object, say)."""
    code = getattr(getattr(answer, "__func__", answer), "__code__", None)
    return answer is library or (code is not None and code is getattr(library, "__code__", None))


def grade(exercise: str, answer: Any, expected: str, checks: Callable[[Any], str],
          library: Sequence[Callable[..., Any]] = ()) -> Feedback:
    """Run ``checks(answer)`` on a function answer: its return is the success message.

    None gives 'not solved', a non-function 'not yet: … expected a function', the library's own
    function (one of ``library``) 'not yet: … the exercise is to write it', and a
    :class:`Failed` (or any other exception in the checks) 'not yet: <its message>'.
    """
    verdict = as_function(answer, exercise, expected)
    if verdict is not None:
        return verdict
    for function in library:
        if is_library(answer, function):
            return not_yet(exercise, f"`answer` is the library's own "
                                     f"`{function.__qualname__}`: the exercise is to write it "
                                     "yourself (the library's code, or a wrapper around it, "
                                     "passes the checks and teaches nothing)")
    try:
        return correct(exercise, checks(answer))
    except Failed as failure:
        return not_yet(exercise, str(failure))
    except Exception as error:  # the grader's own bug must still not break the notebook
        return not_yet(exercise, f"the grader could not check this answer "
                                 f"({type(error).__name__}: {error})")
