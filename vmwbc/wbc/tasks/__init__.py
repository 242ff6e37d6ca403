r"""The tasks of the whole-body QP: each gives its least-squares term of eq. 2 at the current state.

A task :math:`i` asks some linear function of the decision variable
:math:`\mathbb{X} = [\ddot q, w_e, \tau]` to equal a reference. Its term of the cost of eq. 4 is

.. math::  T_i = (A_i \mathbb{X} - b_i)^T W_i (A_i \mathbb{X} - b_i)

For a motion task (eq. 2), :math:`A_i \mathbb{X} = J_i \ddot q` and
:math:`b_i = \xi_i^* - \dot J_i \dot q`, with the reference acceleration of eq. 3

.. math::  \xi_i^* = \xi_{des_i} + K_p \epsilon_i + K_d \dot\epsilon_i

(feedforward acceleration of the trajectory plus a PD on the error). :math:`W_i` is diagonal: per
DoF weights from the trajectory's variance (eqs. 5–6), or static ones. The weights enter once
(:math:`W_i`, not :math:`W_i^2`). A task that is deactivated has :math:`W_i = 0` from then on.
Every task returns its term; the controller only assembles them.
"""

from vmwbc.wbc.tasks.cop import CoPTask, sole_wrench_to_world
from vmwbc.wbc.tasks.hand_position import HandPositionTask
from vmwbc.wbc.tasks.posture import PostureTask
from vmwbc.wbc.tasks.regularization import Regularization
from vmwbc.wbc.tasks.term import Task, TaskTerm
from vmwbc.wbc.tasks.upright import UprightTask
from vmwbc.wbc.tasks.waist_height import WaistHeightTask

__all__ = ["CoPTask", "HandPositionTask", "PostureTask", "Regularization", "Task", "TaskTerm",
           "UprightTask", "WaistHeightTask", "sole_wrench_to_world"]
