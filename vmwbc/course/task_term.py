r"""Exercise 3: the cost term of one hand task (eqs. 2–3).

The student writes ``term(task, state, t)`` that returns :math:`(A, b, w)` of the task's term
:math:`(A\ddot q - b)^T \mathrm{diag}(w) (A\ddot q - b)`, with :math:`A = J_p`,
:math:`b = \xi^* - \dot J_p \dot q` and :math:`\xi^*` of eq. 3. The grader compares it with
:meth:`vmwbc.wbc.tasks.HandPositionTask.term` on made-up states (random Jacobians and velocities,
fixed seed: no robot needed) at instants where the weights differ.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

from vmwbc.course.feedback import Failed, Feedback, as_array, call, describe_type, fmt, grade
from vmwbc.method.trajectory import WaypointTrajectory
from vmwbc.method.weights import VarianceWeights
from vmwbc.model.dynamics import DynamicsState, FrameKinematics
from vmwbc.wbc.tasks import HandPositionTask

EXERCISE = "Exercise 3"
FRAME = "left_hand"


def example_task(beta: float = 1.0, kp: float = 40.0, kd: float = 12.6) -> HandPositionTask:
    """A left-hand task through three waypoints, variable weights."""
    trajectory = WaypointTrajectory(
        np.array([[0.10, 0.15, 0.60], [0.25, 0.20, 0.70], [0.35, 0.10, 0.65]]),
        np.array([0.0, 1.5, 3.0]))
    return HandPositionTask(FRAME, FRAME, trajectory, VarianceWeights(trajectory, beta),
                            kp=kp, kd=kd)


def example_state(seed: int = 0, nv: int = 9) -> DynamicsState:
    """A made-up state: the hand frame somewhere, random Jacobian, velocity and drift."""
    rng = np.random.default_rng(seed)
    rotation = pin.exp3(rng.normal(size=3))
    placement = pin.SE3(rotation, np.array([0.2, 0.15, 0.6]) + 0.05 * rng.normal(size=3))
    jacobian = rng.normal(size=(6, nv))
    v = rng.normal(size=nv)
    frame = FrameKinematics(
        placement=placement,
        velocity_world=jacobian @ v,
        jacobian_world=jacobian,
        drift_world=rng.normal(size=6),
        jacobian_local=rng.normal(size=(6, nv)),
        drift_local=rng.normal(size=6),
    )
    return DynamicsState(q=rng.normal(size=nv + 1), v=v, mass_matrix=np.eye(nv),
                         nonlinear_effects=np.zeros(nv), frames={FRAME: frame},
                         com=np.zeros(3), com_velocity=np.zeros(3))


#: (task parameters β, K_p, K_d; state seed; t) of the checks: three tasks, whose gains all
#: differ (a gain fixed to any constant is caught), at instants during a segment, at the middle
#: waypoint and in the second segment.
CASES = (((1.0, 40.0, 12.6), 0, 0.6), ((1.0, 40.0, 12.6), 1, 1.5),
         ((2.5, 25.0, 7.0), 2, 2.2), ((2.5, 25.0, 7.0), 3, 0.9), ((0.5, 60.0, 9.0), 4, 1.2))
#: The time offsets, s, at which a reference or weights sampled away from ``t`` are looked for
#: and named: every whole millisecond up to 0.2 s either side (a control period is 5 ms).
OFFSETS = np.array([k for k in range(-200, 201) if k != 0]) * 1e-3


def off_by(offset: float) -> str:
    """An offset from ``t`` in words: '10 ms later, at t + 10 ms'."""
    ms = round(abs(offset) * 1e3)
    return f"{ms} ms later, at t + {ms} ms" if offset > 0 else f"{ms} ms earlier, at t − {ms} ms"


def time_offset(got: np.ndarray, at: Callable[[float], np.ndarray], t: float) -> float | None:
    """The first of :data:`OFFSETS` d at which ``at(t + d)`` is ``got``, None if none is."""
    for offset in OFFSETS:
        if np.allclose(got, at(t + offset), rtol=1e-6, atol=1e-9):
            return float(offset)
    return None


def _split(result: Any, what: str) -> tuple[Any, Any, Any]:
    """(A, b, w) from a tuple of 3, or from a TaskTerm (block, A, b, w)."""
    if isinstance(result, tuple | list) and len(result) == 4 and isinstance(result[0], str):
        result = result[1:]
    if not isinstance(result, tuple | list) or len(result) != 3:
        kind = f"{len(result)} values" if isinstance(result, tuple | list) else \
            describe_type(result)
        raise Failed(f"{what} returned {kind}, expected three: A, b, w "
                     "(write `return A, b, w`)")
    return result[0], result[1], result[2]


def _target_diagnosis(got: np.ndarray, task: HandPositionTask, state: DynamicsState,
                      t: float) -> str:
    frame = state.frames[task.frame]
    desired = task.reference(t)
    error = desired.position - frame.placement.translation
    error_rate = desired.velocity - frame.velocity_world[:3]
    drift = frame.drift_world[:3]
    kp, kd, ff = task.kp, task.kd, desired.acceleration
    slips = {
        "b must subtract the drift J̇q̇ (frame.drift_world[:3]): b = ξ* − J̇q̇":
            ff + kp * error + kd * error_rate,
        "b = ξ* − J̇q̇, not ξ* + J̇q̇": ff + kp * error + kd * error_rate + drift,
        "the error is ε = r_des − p (desired minus measured), not p − r_des":
            ff - kp * error - kd * error_rate - drift,
        "ξ* starts with the trajectory's acceleration (the feedforward ξ_des of eq. 3)":
            kp * error + kd * error_rate - drift,
        "ξ* has a damping term K_d ε̇, with ε̇ = ṙ_des − J_p q̇ (frame.velocity_world[:3])":
            ff + kp * error - drift,
        "ε̇ = ṙ_des − J_p q̇: the hand's velocity is frame.velocity_world[:3]":
            ff + kp * error + kd * desired.velocity - drift,
        "K_p multiplies the position error and K_d its rate, not the other way round":
            ff + kd * error + kp * error_rate - drift,
        "the sign of ε is flipped: ε = r_des − p (desired minus measured), like ε̇ = ṙ_des − J_p q̇":
            ff - kp * error + kd * error_rate - drift,
        "the drift of a position task is the linear part, frame.drift_world[:3]; rows 3 to 5 "
        "are the angular part":
            ff + kp * error + kd * error_rate - frame.drift_world[3:],
        "the hand's velocity is the linear part, frame.velocity_world[:3]; rows 3 to 5 are its "
        "angular velocity":
            ff + kp * error + kd * (desired.velocity - frame.velocity_world[3:]) - drift,
    }
    for hint, value in slips.items():
        if np.allclose(got, value, rtol=1e-6, atol=1e-9):
            return f" — {hint}"

    def target_at(when: float) -> np.ndarray:
        off = task.reference(when)
        return (off.acceleration + kp * (off.position - frame.placement.translation)
                + kd * (off.velocity - frame.velocity_world[:3]) - drift)

    offset = time_offset(got, target_at, t)
    if offset is not None:
        return f" — sample the reference at t itself (task.reference(t)), not {off_by(offset)}"

    def feedforward_at(when: float) -> np.ndarray:
        return task.reference(when).acceleration + kp * error + kd * error_rate - drift

    offset = time_offset(got, feedforward_at, t)
    if offset is not None:
        return (f" — your feedforward r̈_des is taken {off_by(offset)}, the rest of ξ* at t: "
                "eq. 3 writes ξ_des(t + δt), but this package takes the whole reference at t "
                "itself, task.reference(t).acceleration included")
    return _gain_diagnosis(got - ff + drift, error, error_rate, kp, kd)


def _gain_diagnosis(feedback: np.ndarray, error: np.ndarray, error_rate: np.ndarray, kp: float,
                    kd: float) -> str:
    """The gains the student's feedback ``K_p ε + K_d ε̇`` acts with, if it is of that form with
    other gains than the task's (three equations, two unknowns: a fit is no accident)."""
    basis = np.column_stack([error, error_rate])
    (kp_used, kd_used), *_ = np.linalg.lstsq(basis, feedback, rcond=None)
    if not np.allclose(basis @ [kp_used, kd_used], feedback, rtol=1e-6, atol=1e-9):
        return ""
    own = f"use the task's own gains task.kp = {kp:g} and task.kd = {kd:g}"
    if np.isclose(kp_used, kp) and np.isclose(kd_used, 2.0 * np.sqrt(kp)):
        return (f" — K_d = 2√K_p is critical damping, but the task has its own: {own} (yours "
                f"acts with K_d = {kd_used:.4g})")
    return f" — {own} (yours acts with K_p = {kp_used:.4g}, K_d = {kd_used:.4g})"


def _state_arrays(state: DynamicsState) -> dict[str, np.ndarray]:
    """Copies of the state's arrays a term reads, by the name a student writes them with."""
    frame = state.frames[FRAME]
    arrays = {"state.q": state.q, "state.v": state.v,
              "frame.placement.translation": frame.placement.translation,
              "frame.placement.rotation": frame.placement.rotation}
    for name in ("jacobian_world", "velocity_world", "drift_world", "jacobian_local",
                 "drift_local"):
        arrays[f"frame.{name}"] = getattr(frame, name)
    return {name: np.array(value, copy=True) for name, value in arrays.items()}


def _float_tolerance(raw: Any, rtol: float) -> float:
    """``rtol``, or the precision of ``raw``'s float type if that is coarser (float32: 1e-6)."""
    dtype = np.asarray(raw).dtype
    if np.issubdtype(dtype, np.floating):
        return max(rtol, 16.0 * float(np.finfo(dtype).eps))
    return rtol


def _check_term(term: Any) -> str:
    for parameters, seed, t in CASES:
        task = example_task(*parameters)
        state = example_state(seed)
        nv = state.v.size
        what = f"term(task, state, t={t:g})"
        before = _state_arrays(state)
        a, b, w = _split(call(term, what, task, state, t), what)
        changed = [name for name, value in _state_arrays(state).items()
                   if not np.array_equal(value, before[name])]
        if changed:
            raise Failed(f"at t = {t:g} s your function changed {', '.join(changed)} of the state "
                         "it was given: the QP's other terms read the same state, leave it as it "
                         "is — copy an array before writing into it (`J = frame.jacobian_world"
                         "[:3].copy()`)")
        reference = task.term(state, t)
        w_rtol = _float_tolerance(w, 1e-9)
        b_rtol = _float_tolerance(b, 1e-6)
        a = as_array(a, f"A at t = {t:g} s", (3, nv),
                     f"3 rows, x y z of the hand; one column per entry of q̈ (n_v = {nv})")
        b = as_array(b, f"b at t = {t:g} s", (3,), "one target per DoF x, y, z")
        w = as_array(w, f"w at t = {t:g} s", (3,), "the diagonal of W, one weight per DoF")
        jacobian = state.frames[FRAME].jacobian_world
        if not np.allclose(a, reference.matrix):
            hint = (" — the position task uses the linear rows of the Jacobian, "
                    "jacobian_world[:3]; rows 3 to 5 are the angular part"
                    if np.allclose(a, jacobian[3:]) else
                    " — A is the hand's position Jacobian in world axes, "
                    "frame.jacobian_world[:3]")
            raise Failed(f"at t = {t:g} s, A is not J_p{hint}")
        expected_w = reference.weights
        if not np.allclose(w, expected_w, rtol=w_rtol, atol=1e-12):
            hint = ""
            if np.allclose(w, expected_w**2):
                hint = " — the weights enter once (W, not W²)"
            elif np.allclose(w, np.sqrt(expected_w)):
                hint = " — w is the diagonal of W itself, not its square root"
            elif np.allclose(w, np.full(3, 1.0 / task.weighting.beta)):
                hint = " — these are the static weights 1/β: use the variable ones, task.weights(t)"
            offset = None if hint else time_offset(w, task.weights, t)
            if offset is not None:
                hint = f" — take the weights at t itself, task.weights(t), not {off_by(offset)}"
            raise Failed(f"at t = {t:g} s the weights are {fmt(w)}, expected task.weights(t) = "
                         f"{fmt(expected_w)}{hint}")
        if not np.allclose(b, reference.target, rtol=b_rtol, atol=1e-9):
            raise Failed(f"at t = {t:g} s the target b is {fmt(b)}, expected "
                         f"{fmt(reference.target)}" + _target_diagnosis(b, task, state, t))
    return ("A = J_p, b = ξ* − J̇q̇ with ξ* = r̈_des + K_p ε + K_d ε̇, w = task.weights(t), "
            "reference and weights taken at the control instant t itself: the same "
            f"term as HandPositionTask.term on {len(CASES)} states of "
            f"{len({parameters for parameters, _, _ in CASES})} tasks")


def grade_task_term(answer: Any) -> Feedback:
    """Exercise 3: ``answer(task, state, t)`` returns (A, b, w) of the hand task's term."""
    return grade(EXERCISE, answer, "a function term(task, state, t)", _check_term,
                 library=(HandPositionTask.term,))
