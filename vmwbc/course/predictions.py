"""Predict, then run: a question answered in a variable before the cells that run a scenario.

A scenario notebook asks a question about the runs to come ("under static weights, which hand
misses its goal?") and the student writes an answer, one of a few choices, into ``prediction``
*before* running. Once the runs are there, :func:`grade_prediction` compares the answer with the
outcome that the notebook computed from the runs, and shows the explanation whatever the answer.
Until an answer is given it shows neither the outcome nor the explanation, so that a notebook
saved unanswered gives nothing away; the runs stay in the kernel, so grading again after
answering simulates nothing.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from vmwbc.course.feedback import Feedback, correct, describe_type, not_yet
from vmwbc.errors import VmwbcInputError

PREDICTION = "Prediction"


def _choices(choices: Mapping[str, str]) -> str:
    return ", ".join(f'"{choice}" ({meaning})' for choice, meaning in choices.items())


#: What an unanswered prediction says after "make your prediction", in a scenario notebook.
AFTER_THE_RUNS = ("then run the cells below: set `prediction` to one of {choices}. If the runs "
                  "are made already, run the prediction's cell and this one again: the runs stay "
                  "in the kernel, nothing is simulated again.")


def grade_prediction(prediction: Any, choices: Mapping[str, str], outcome: str,
                     why: str, unanswered: str = AFTER_THE_RUNS,
                     told_by: str = "the runs say") -> Feedback:
    """Grade ``prediction`` against the ``outcome`` of the runs.

    Args:
        prediction: the student's answer, one of ``choices`` (case and surrounding spaces do not
            matter), or None if not given yet: then nothing of the outcome is shown.
        choices: each answer the student may write, and what it means in words.
        outcome: the choice that the runs bore out, computed from them.
        why: the explanation of the outcome, shown with every verdict.
        unanswered: what to do next, shown after "make your prediction, " while ``prediction``
            is None; ``{choices}`` in it lists the choices.
        told_by: what computed the outcome, before it in the verdict.
    """
    if outcome not in choices:
        raise VmwbcInputError(f"grade_prediction: got the outcome {outcome!r}, expected one of "
                         f"{', '.join(map(repr, choices))}")
    happened = f"{told_by}: {choices[outcome]}. Why: {why}"
    if prediction is None:
        return Feedback(False, "make your prediction, "
                        + unanswered.format(choices=_choices(choices)), PREDICTION)
    if not isinstance(prediction, str):
        return not_yet(PREDICTION, f"`prediction` is {describe_type(prediction)}, expected one "
                                   f"of {_choices(choices)}")
    answer = prediction.strip().lower()
    if answer not in choices:
        return not_yet(PREDICTION, f"`prediction` is {prediction!r}, expected one of "
                                   f"{_choices(choices)}")
    if answer != outcome:
        return not_yet(PREDICTION, f"you predicted {choices[answer]}; {happened}")
    return correct(PREDICTION, f"you predicted it; {happened}")
