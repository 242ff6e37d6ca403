"""Predict, then run: the scenario notebooks' questions, and their verdicts said from the runs."""

from __future__ import annotations

import pytest
from IPython.display import Markdown

from vmwbc.course import grade_prediction
from vmwbc.errors import VmwbcInputError
from vmwbc.views import verdicts as verdicts_module
from vmwbc.views.verdicts import Verdicts, degrees

CHOICES = {"left": "the left hand misses", "right": "the right hand misses",
           "both": "both hands miss", "neither": "both hands reach"}


@pytest.mark.parametrize("outcome", CHOICES)
def test_only_the_outcome_of_the_runs_is_accepted(outcome: str) -> None:
    why = f"because of {outcome}-specific numbers 1.23 cm"
    for choice in CHOICES:
        feedback = grade_prediction(choice, CHOICES, outcome, why)
        assert feedback.passed == (choice == outcome)
        assert CHOICES[outcome] in feedback.message and why in feedback.message
        if choice != outcome:  # the wrong prediction is named beside what happened
            assert f"you predicted {CHOICES[choice]}" in feedback.message


def test_case_and_spaces_do_not_matter() -> None:
    assert grade_prediction("  Right ", CHOICES, "right", "why").passed


@pytest.mark.parametrize("answer, named", [
    ("rigth", "'rigth'"), ("the right one", "'the right one'"), (1, "an int"),
    (["right"], "a list"), (True, "a bool")])
def test_an_answer_outside_the_choices_is_rejected_with_the_choices(answer: object,
                                                                     named: str) -> None:
    feedback = grade_prediction(answer, CHOICES, "right", "why")
    assert not feedback.passed and named in feedback.message
    assert all(f'"{choice}"' in feedback.message for choice in CHOICES)


def test_no_prediction_is_not_graded_but_shows_what_happened() -> None:
    feedback = grade_prediction(None, CHOICES, "both", "the compromise")
    assert not feedback.passed and feedback.message.startswith("not predicted")
    assert "both hands miss" in feedback.message and "the compromise" in feedback.message


def test_an_outcome_outside_the_choices_is_the_notebooks_bug() -> None:
    with pytest.raises(VmwbcInputError, match="'sideways'"):
        grade_prediction("left", CHOICES, "sideways", "why")


def test_a_verdict_is_said_from_holds_and_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    shown = []
    monkeypatch.setattr(verdicts_module, "display", shown.append)
    verdicts = Verdicts()
    verdicts.say("A1", True, instead="never shown")
    verdicts.say("B2", 0, instead="the lead printed above")
    assert verdicts == {"A1": True, "B2": False}
    assert all(isinstance(text, Markdown) for text in shown)
    assert "A1: on this robot this holds" in shown[0].data and "never shown" not in shown[0].data
    assert "B2: on this robot this does not hold" in shown[1].data
    assert "the lead printed above" in shown[1].data
    assert verdicts.summary() == "A1: holds\nB2: does NOT hold"


def test_degrees_never_prints_minus_zero() -> None:
    assert degrees(-0.001) == "0.00" and degrees(-1.234) == "-1.23"
