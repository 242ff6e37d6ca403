r"""The constraints of the whole-body QP (eq. 4): each gives its rows over the blocks of 𝕏.

Equalities :math:`A\mathbb{X} = b`: the equations of motion and the rigid contact of each sole.
Inequalities :math:`G\mathbb{X} \preceq h`: unilateral contact, a linearised friction cone, the
CoP inside each sole (optional), torque limits, and joint position limits as acceleration bounds.
A sole's wrench :math:`w = [f; m]` is expressed in the sole frame at its origin (z is the normal).

One module per family: :mod:`~vmwbc.wbc.constraints.dynamics`,
:mod:`~vmwbc.wbc.constraints.contacts` (rigid contact, friction),
:mod:`~vmwbc.wbc.constraints.cop` and :mod:`~vmwbc.wbc.constraints.limits` (torques, joints).
Each gives a function of the rows (the mathematics, which the lessons call) and a small object
that holds the function's parameters and gives the rows at a state (:class:`Constraint`): the
controller takes a list of those, beside its list of tasks.
"""

from vmwbc.wbc.constraints.contacts import (
    FrictionCones,
    RigidContacts,
    friction_cones,
    rigid_contacts,
)
from vmwbc.wbc.constraints.cop import SoleCoPLimits, sole_cop_limits
from vmwbc.wbc.constraints.dynamics import EquationsOfMotion, equations_of_motion
from vmwbc.wbc.constraints.limits import JointLimits, TorqueLimits, joint_limits, torque_limits
from vmwbc.wbc.constraints.rows import Constraint, ConstraintRows

__all__ = ["Constraint", "ConstraintRows", "EquationsOfMotion", "FrictionCones", "JointLimits",
           "RigidContacts", "SoleCoPLimits", "TorqueLimits", "equations_of_motion",
           "friction_cones", "joint_limits", "rigid_contacts", "sole_cop_limits",
           "torque_limits"]
