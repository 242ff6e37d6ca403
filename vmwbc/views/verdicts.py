"""§IV sentence by sentence in a notebook: each verdict is said from the run, when it runs.

The scenario notebooks quote a sentence of §IV, compute from the runs whether it holds on this
robot, and call :meth:`Verdicts.say` with the result: the verdict shown under the cell is written
then, from ``holds``, never fixed in the notebook's text beforehand. Where a sentence does not
hold, the verdict says where in the printed values to look for what happens instead.

The lessons' own explanations are held to the same standard by :class:`Reasons`: a sentence that
says *why* ("the right hand wins because…") is written from the quantity it rests on, and
:meth:`Reasons.say` shows it only if that quantity bears it out. If a change of the scenario, the
controller or the simulator flips the quantity, the cell raises :class:`UnfoundedReasonError`, so
recording the lesson (and nbval, which compares with the recording) fails instead of leaving a
wrong explanation beside the numbers.
"""

from __future__ import annotations

from IPython.display import Markdown, display


def degrees(value: float, digits: int = 2) -> str:
    """An angle in degrees to ``digits`` decimals; a joint a hair past its limit shows 0.00,
    not -0.00."""
    return f"{round(value, digits) + 0.0:.{digits}f}"


class Verdicts(dict[str, bool]):
    """The verdicts of a notebook's sentences, by key (``A1``…), in the order they were said."""

    def say(self, key: str, holds: bool, instead: str) -> None:
        """Note whether sentence ``key`` holds, and show it as Markdown under the cell.

        Args:
            key: the sentence's short id.
            holds: what the cell computed from the runs.
            instead: where the printed values show what happens when the sentence does not
                hold (Markdown, shown only then).
        """
        self[key] = bool(holds)
        if holds:
            display(Markdown(f"**{key}: on this robot this holds.**"))
        else:
            display(Markdown(f"**{key}: on this robot this does not hold.** The printed values "
                             f"show what happens instead: {instead}"))

    def summary(self) -> str:
        """One line per sentence: its key and whether it holds."""
        return "\n".join(f"{key}: {'holds' if holds else 'does NOT hold'}"
                         for key, holds in self.items())


class UnfoundedReasonError(AssertionError):
    """A lesson's causal sentence that its run no longer supports: rewrite it or remove it."""


class Reasons(dict[str, str]):
    """The causal sentences of a lesson, by key, each checked against the run when it is said.

    Unlike a verdict, which reports either way whether the paper's sentence holds, a reason is the
    lesson's own explanation: it is shown only when it is true of the run, and is an error
    otherwise.
    """

    def check(self, key: str, sentence: str, holds: bool) -> str:
        """Keep and return ``sentence`` if ``holds``, which the cell computed from the quantity
        the sentence rests on.

        Raises:
            UnfoundedReasonError: ``holds`` is false: the sentence is not true of this run.
        """
        if not holds:
            raise UnfoundedReasonError(f"{key}: the run no longer bears out this explanation, "
                                    f"rewrite it from the printed values: {sentence}")
        self[key] = sentence
        return sentence

    def say(self, key: str, sentence: str, holds: bool) -> None:
        """:meth:`check` the sentence, then show it as Markdown under the cell."""
        display(Markdown(f"**Why ({key}).** {self.check(key, sentence, holds)}"))

    def summary(self) -> str:
        """How many explanations were checked against the run, and their keys."""
        return f"explanations checked against the run: {len(self)} ({', '.join(self) or 'none'})"
