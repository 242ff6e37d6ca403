r"""The weighted whole-body QP of eq. 4, formulated once in cvxpy and solved at every control step.

.. math::

    \underset{\mathbb{X}}{\operatorname{argmin}}\ \frac12 \sum_{i=1}^{n_T} T_i + w_0 T_0
    \quad\text{subject to}\quad G\mathbb{X} \preceq h,\quad A\mathbb{X} = b

over :math:`\mathbb{X} = [\ddot q, w_e, \tau]`, where each :math:`T_i` is a task's weighted term
(:mod:`vmwbc.wbc.tasks`, eqs. 2–3, its weights :math:`W_i` inside it) and the rows of
:math:`A, b, G, h`
come from the constraints of :mod:`vmwbc.wbc.constraints` (:func:`standing_constraints` by
default). The problem is built once with ``cp.Parameter`` s and obeys
cvxpy's DPP rules, so that each step only assigns new parameter values (the state's matrices and
the tasks' new weights) and re-solves; it is never rebuilt inside the loop.

DPP forbids multiplying two parameters, so a task's weights are folded into its matrices before
they are assigned: :math:`(A x - b)^T W (A x - b) = \lVert W^{1/2} A x - W^{1/2} b \rVert^2`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import cvxpy as cp
import numpy as np
import pinocchio as pin

from vmwbc.errors import VmwbcInputError, check_non_negative, check_positive
from vmwbc.frames import SOLES, WAIST
from vmwbc.model.dynamics import DynamicsState, compute_dynamics
from vmwbc.model.robot import Robot
from vmwbc.wbc import dense_qp
from vmwbc.wbc.constraints import (
    Constraint,
    ConstraintRows,
    EquationsOfMotion,
    FrictionCones,
    JointLimits,
    RigidContacts,
    SoleCoPLimits,
    TorqueLimits,
)
from vmwbc.wbc.layout import BLOCKS, VariableLayout
from vmwbc.wbc.tasks import Regularization, Task, TaskTerm

QP_PATHS = ("dense", "cvxpy")


@dataclass
class ControllerSettings:
    """The controller's parameters that are not tasks.

    Attributes:
        friction: the friction coefficient μ of the linearised friction cone.
        cop_limits: keep each sole's CoP inside the sole (hard constraints). On by default; off
            in the balance-perturbation scenario, where balance is a task
            (docs/conventions.md#balance).
        contact_damping: K_c of the rigid-contact rows, 1/s.
        limit_horizon: T of the joint-limit acceleration bounds, s.
        min_normal_force: f_min, the least normal force of a sole in contact, N.
        regularization: the weights of T₀.
        qp: which path solves the QP: 'dense' (the fast path, :mod:`vmwbc.wbc.dense_qp`) or
            'cvxpy' (the reference formulation of this module).
        solver: the solver cvxpy calls on the 'cvxpy' path. DAQP, an active-set method, solves
            to machine precision; an interior-point solver such as Clarabel stops within ~1e-9
            of the optimal cost, which along the directions that only T₀ (weights ~1e-9)
            decides leaves τ wrong by about 1 %.
    """

    friction: float = 0.7
    cop_limits: bool = True
    contact_damping: float = 10.0
    limit_horizon: float = 0.05
    min_normal_force: float = 1.0
    regularization: Regularization = field(default_factory=Regularization)
    qp: str = "dense"
    solver: str = "DAQP"

    def __post_init__(self) -> None:
        if self.qp not in QP_PATHS:
            raise VmwbcInputError(f"qp: got {self.qp!r}, expected one of {', '.join(QP_PATHS)}")
        check_positive("friction", self.friction)
        check_non_negative("contact_damping", self.contact_damping)
        check_positive("limit_horizon", self.limit_horizon)
        check_non_negative("min_normal_force", self.min_normal_force)


def standing_constraints(robot: Robot, settings: ControllerSettings,
                         soles: tuple[str, ...] = SOLES) -> list[Constraint]:
    """The constraints of a robot standing on ``soles``: the equations of motion, the soles'
    rigid contact, the joint limits, the friction cones, the torque limits and, with
    ``settings.cop_limits``, each sole's CoP inside it (in this order, the order of the rows)."""
    listed: list[Constraint] = [
        EquationsOfMotion(soles, robot.na),
        RigidContacts(soles, settings.contact_damping),
        JointLimits(robot.position_lower, robot.position_upper, settings.limit_horizon),
        FrictionCones(len(soles), settings.friction, settings.min_normal_force),
        TorqueLimits(robot.effort_limit),
    ]
    if settings.cop_limits:
        listed.append(SoleCoPLimits(tuple(robot.sole_corners[s] for s in soles)))
    return listed


@dataclass(frozen=True)
class QPSolution:
    """What one control step computed.

    Attributes:
        qdd, wrench, tau: the blocks of 𝕏 (the fallback's τ when the solver failed).
        status: the solver's status ('optimal' on success).
        success: whether the QP was solved; if not, ``tau`` is the fallback.
        assembly_time_s: wall time spent building the QP's data (task terms, constraint rows and
            the dense matrices, or cvxpy's parameter values).
        solve_time_s: wall time of the solver call (on the cvxpy path it includes cvxpy's
            canonicalisation, which is most of it).
        solver_time_s: the solver's own time inside that call, as it reports it (DAQP's setup
            and solve on either path, from cvxpy's ``solver_stats`` on the reference path; NaN when
            the solver reports no time): the floor under ``solve_time_s``.
    """

    qdd: np.ndarray
    wrench: np.ndarray
    tau: np.ndarray
    status: str
    success: bool
    assembly_time_s: float
    solve_time_s: float
    solver_time_s: float


class WholeBodyQP:
    """The QP of eq. 4 over 𝕏 = [q̈, w_e, τ], for a robot standing on both soles.

    Args:
        robot: the iCub model.
        tasks: the tasks T_i, each of a fixed size; a task of weight 0 contributes nothing.
        settings: friction, CoP limits, limit horizon, regularisation, solver.
        soles: the frames in rigid contact with the ground, for the whole run.
        constraints: the rows of ``A X = b`` and ``G X ⪯ h``, each a
            :class:`~vmwbc.wbc.constraints.Constraint` of a fixed size; by default
            :func:`standing_constraints` of ``settings``. They must include the equations of
            motion (named ``dynamics``), which the fast path solves for τ.

    If the solver fails or the problem is infeasible, :meth:`solve` does not raise: it returns
    the last successful torques (before any success, the joint part of h(q, v), which would hold
    the robot still were its base fixed), marks the step as failed and counts it in
    :attr:`failures`.
    """

    def __init__(
        self,
        robot: Robot,
        tasks: Sequence[Task],
        settings: ControllerSettings | None = None,
        soles: tuple[str, ...] = SOLES,
        constraints: Sequence[Constraint] | None = None,
    ) -> None:
        self.robot = robot
        self.tasks = list(tasks)
        named = [(task.name, getattr(task, "frame", None)) for task in self.tasks]
        for owner, frame in [*named, *(("soles", sole) for sole in soles)]:
            if frame is not None and frame not in robot.frame_ids:
                known = ", ".join(robot.frame_ids)
                raise VmwbcInputError(f"{owner}: got frame {frame!r}, expected one of {known}")
        self.settings = settings or ControllerSettings()
        self.soles = soles
        self.layout = VariableLayout(nv=robot.nv, n_wrench=6 * len(soles), na=robot.na)
        # The frames the model update computes: the soles, the waist, the tasks' frames.
        self.frames = tuple(dict.fromkeys([*soles, WAIST, *(f for _, f in named if f)]))
        self.failures = 0
        self._last_tau: np.ndarray | None = None
        self._dense_solver = dense_qp.DenseSolver()
        self._assembler: dense_qp.DenseAssembler | None = None
        self.constraints = (standing_constraints(robot, self.settings, soles)
                            if constraints is None else list(constraints))
        sizes = {b: self.layout.block_size(b) for b in BLOCKS}
        self._regularization_terms = self.settings.regularization.terms(sizes)
        self._problem: cp.Problem | None = None

    @property
    def problem(self) -> cp.Problem:
        """The cvxpy formulation of eq. 4 (built on first use: the fast path does not need it)."""
        if self._problem is None:
            neutral = self.dynamics(pin.neutral(self.robot.model), np.zeros(self.robot.nv))
            self._build(*self.terms(neutral, 0.0))
        return self._problem

    def dynamics(self, q: np.ndarray, v: np.ndarray) -> DynamicsState:
        """The model update: M, h and the kinematics of every frame the tasks and soles use."""
        return compute_dynamics(self.robot.model, self.robot.data, q, v, self.robot.frame_ids,
                                self.frames)

    def terms(
        self, state: DynamicsState, t: float
    ) -> tuple[list[TaskTerm], list[ConstraintRows]]:
        """Every cost term and every constraint's rows at ``state``, time ``t``: the QP's data."""
        costs = [task.term(state, t) for task in self.tasks] + self._regularization_terms
        return costs, [constraint.rows(state) for constraint in self.constraints]

    def _build(
        self, costs: list[TaskTerm], rows: list[ConstraintRows]
    ) -> None:
        """Formulate eq. 4 once, with a Parameter for every matrix and vector."""
        self.x = {b: cp.Variable(self.layout.block_size(b), name=b) for b in BLOCKS}
        self._cost_parameters = []
        objective = 0
        for term in costs:
            a = cp.Parameter(term.matrix.shape)
            b = cp.Parameter(term.target.shape)
            self._cost_parameters.append((a, b))
            objective += 0.5 * cp.sum_squares(a @ self.x[term.block] - b)
        self._row_parameters = []
        constraint_list = []
        for row in rows:
            blocks = {name: cp.Parameter(matrix.shape) for name, matrix in row.blocks.items()}
            bound = cp.Parameter(row.bound.shape)
            self._row_parameters.append((blocks, bound))
            lhs = sum(blocks[name] @ self.x[name] for name in blocks)
            constraint_list.append(lhs == bound if row.equality else lhs <= bound)
        self._problem = cp.Problem(cp.Minimize(objective), constraint_list)

    def _assign(self, costs: list[TaskTerm], rows: list[ConstraintRows]) -> None:
        """Give the parameters this step's values, the weights folded in (√W A, √W b)."""
        assign_parameters(self._cost_parameters, self._row_parameters, costs, rows)

    def solve(self, state: DynamicsState, t: float) -> QPSolution:
        """Solve eq. 4 at ``state``, time ``t``; on failure return the fallback (never raise)."""
        start = time.perf_counter()
        costs, rows = self.terms(state, t)
        if self.settings.qp == "cvxpy":
            problem = self.problem
            self._assign(costs, rows)
            assembled = time.perf_counter()
            blocks, status, solver_time = self._solve_cvxpy(problem)
        else:
            if self._assembler is None:
                self._assembler = dense_qp.DenseAssembler(self.layout, costs, rows)
            problem, torques = self._assembler.assemble(costs, rows)
            assembled = time.perf_counter()
            blocks, status, solver_time = self._solve_dense(problem, torques)
        timings = (assembled - start, time.perf_counter() - assembled, solver_time)
        if blocks is not None:
            self._last_tau = blocks["tau"]
            return QPSolution(blocks["qdd"], blocks["wrench"], blocks["tau"], status, True,
                              *timings)
        self.failures += 1
        return QPSolution(np.full(self.layout.nv, np.nan), np.full(self.layout.n_wrench, np.nan),
                          self.fallback_torques(state), status, False, *timings)

    def _solve_cvxpy(
        self, problem: cp.Problem
    ) -> tuple[dict[str, np.ndarray] | None, str, float]:
        """The reference path: cvxpy solves the problem with the parameters assigned."""
        try:
            problem.solve(solver=self.settings.solver, warm_start=True)
        except cp.error.SolverError as error:
            return None, f"solver error: {error}".splitlines()[0], math.nan
        stats = problem.solver_stats  # the solver's own setup and solve times, if it reports them
        solver_time = sum((stats.setup_time or 0.0, stats.solve_time or math.nan))
        if problem.status != cp.OPTIMAL:
            return None, str(problem.status), solver_time
        return {b: self.x[b].value.copy() for b in BLOCKS}, problem.status, solver_time

    def _solve_dense(
        self, problem: dense_qp.DenseQP, torques: dense_qp.TorqueMap
    ) -> tuple[dict[str, np.ndarray] | None, str, float]:
        """The fast path: the same terms as dense matrices, τ eliminated, solved by DAQP."""
        y, status, solver_time = self._dense_solver.solve(problem)
        if y is None:
            return None, status, solver_time
        return {"qdd": y[self.layout.block("qdd")], "wrench": y[self.layout.block("wrench")],
                "tau": torques.torques(y)}, status, solver_time

    def fallback_torques(self, state: DynamicsState) -> np.ndarray:
        """The last successful torques, or the joint part of h(q, v) before any success."""
        if self._last_tau is not None:
            return self._last_tau.copy()
        return state.nonlinear_effects[-self.robot.na:].copy()


def assign_parameters(
    cost_parameters: list[tuple[cp.Parameter, cp.Parameter]],
    row_parameters: list[tuple[dict[str, cp.Parameter], cp.Parameter]],
    costs: list[TaskTerm], rows: list[ConstraintRows],
) -> None:
    """Give each term's (√W A, √W b) and each row's blocks and bound this step's values."""
    for (a, b), term in zip(cost_parameters, costs, strict=True):
        root = np.sqrt(term.weights)
        a.value = root[:, None] * term.matrix
        b.value = root * term.target
    for (blocks, bound), row in zip(row_parameters, rows, strict=True):
        for name, parameter in blocks.items():
            parameter.value = row.blocks[name]
        bound.value = row.bound


def check_control_rate(control_rate: float, physics_rate: float) -> int:
    """The number of physics steps per control step; the control rate must divide the physics'."""
    control_rate = check_positive("control_rate", control_rate)
    ratio = physics_rate / control_rate
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise VmwbcInputError(
            f"control_rate: got {control_rate:g} Hz, expected a rate that divides the physics "
            f"rate of {physics_rate:g} Hz (for example {physics_rate:g}, {physics_rate / 2:g}, "
            f"{physics_rate / 10:g})"
        )
    return round(ratio)
