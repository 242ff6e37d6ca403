"""The graders of the vmwbc course (``course/exercises/*.ipynb``).

Each grader takes a student's answer, a value or a function, and returns a
:class:`~vmwbc.course.feedback.Feedback` that says in plain words what is right or the first
thing that is wrong. A grader never raises: ``answer = None`` gives 'not solved', garbage gives a
message.
"""

from vmwbc.course.beta import grade_trade_off, grade_weight_bounds
from vmwbc.course.closed_loop import grade_closed_loop
from vmwbc.course.feedback import NOT_SOLVED, Feedback
from vmwbc.course.friction import grade_friction_rows
from vmwbc.course.gp import grade_kernel, grade_variance
from vmwbc.course.predictions import grade_prediction
from vmwbc.course.priorities import grade_cascade, grade_posture_prediction
from vmwbc.course.scenario_design import grade_scenario
from vmwbc.course.task_term import grade_task_term
from vmwbc.course.weights import grade_weights

__all__ = [
    "NOT_SOLVED",
    "Feedback",
    "grade_cascade",
    "grade_closed_loop",
    "grade_friction_rows",
    "grade_kernel",
    "grade_posture_prediction",
    "grade_prediction",
    "grade_scenario",
    "grade_task_term",
    "grade_trade_off",
    "grade_variance",
    "grade_weight_bounds",
    "grade_weights",
]
