"""§IV sentence by sentence in a notebook: each verdict is said from the run, when it runs.

The scenario notebooks quote a sentence of §IV, compute from the runs whether it holds on this
robot, and call :meth:`Verdicts.say` with the result: the verdict shown under the cell is written
then, from ``holds``, never fixed in the notebook's text beforehand. Where a sentence does not
hold, the verdict says where in the printed values to look for what happens instead.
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
