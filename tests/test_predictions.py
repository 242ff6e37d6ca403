"""Predict, then run: the scenario notebooks' questions, and their verdicts said from the runs."""

from __future__ import annotations

import pytest
from IPython.display import Markdown

from vmwbc.course import grade_prediction
from vmwbc.errors import VmwbcInputError
from vmwbc.views import verdicts as verdicts_module
from vmwbc.views.verdicts import Reasons, UnfoundedReasonError, Verdicts, degrees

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


@pytest.mark.parametrize("outcome", CHOICES)
def test_no_prediction_is_not_graded_and_gives_nothing_away(outcome: str) -> None:
    feedback = grade_prediction(None, CHOICES, outcome, "the compromise")
    assert not feedback.passed
    assert "make your prediction, then run the cells below" in feedback.message
    assert "the compromise" not in feedback.message and "the runs say" not in feedback.message
    # every choice is listed, so the outcome's meaning appears once for each choice: no more
    assert all(feedback.message.count(meaning) == 1 for meaning in CHOICES.values())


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


def test_a_reason_is_shown_only_while_its_quantity_bears_it_out(
        monkeypatch: pytest.MonkeyPatch) -> None:
    shown = []
    monkeypatch.setattr(verdicts_module, "display", shown.append)
    reasons = Reasons()
    w_y = {"left_hand": 0.355, "right_hand": 0.550}   # the mean y weights over the conflict

    def say_why() -> None:
        winner = max(w_y, key=w_y.get)
        reasons.say("W", f"the {winner} has the larger mean y weight",
                    holds=winner == "right_hand")

    say_why()
    assert reasons == {"W": "the right_hand has the larger mean y weight"}
    assert "Why (W)." in shown[0].data and "right_hand" in shown[0].data
    w_y["left_hand"] = 0.6                          # the quantity flips: the cell must fail
    with pytest.raises(UnfoundedReasonError, match="W: the run no longer bears out"):
        say_why()
    assert len(shown) == 1 and reasons["W"].startswith("the right_hand")
    assert reasons.check("X", "kept, not shown", True) == "kept, not shown" and len(shown) == 1
    assert reasons.summary() == "explanations checked against the run: 2 (W, X)"


def test_a_flipped_reason_fails_as_an_assertion() -> None:
    # nbval and the recording report an AssertionError in a cell as that cell's failure
    assert issubclass(UnfoundedReasonError, AssertionError)
    with pytest.raises(AssertionError):
        Reasons().check("K", "anything", holds=False)
