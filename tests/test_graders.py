"""Every grader of the course against a catalogue of typical wrong answers.

Each wrong answer must be rejected, and where the slip is recognisable the message must name it;
each grader varies every parameter of the student's function (an answer that ignores one is
rejected), and correct variants (another but equivalent formula, lists instead of arrays) pass.
"""

from __future__ import annotations

import cvxpy as cp
import matplotlib.pyplot as plt
import numpy as np
import pytest
from scipy.linalg import null_space

from vmwbc.course import (
    grade_cascade,
    grade_friction_rows,
    grade_kernel,
    grade_posture_prediction,
    grade_scenario,
    grade_task_term,
    grade_trade_off,
    grade_variance,
    grade_weight_bounds,
    grade_weights,
)
from vmwbc.course.beta import reference_bounds, reference_trade_off
from vmwbc.course.priorities import CASES, SLIPS, TOLERANCE, TOY, reference_cascade
from vmwbc.course.scenario_design import PAPER_SETTINGS, TEMPLATE, Run
from vmwbc.method.variance import squared_exponential, waypoint_variance
from vmwbc.method.weights import variance_to_weights
from vmwbc.runs.monitor import RunSeries
from vmwbc.views.figures import static_vs_variable_figure
from vmwbc.wbc.constraints import friction_cones
from vmwbc.wbc.tasks import HandPositionTask

# --- Exercise 1a: the kernel -----------------------------------------------------------------


def kernel(m, c, s2, ell):
    return s2 * np.exp(-(np.asarray(m)[:, None] - np.asarray(c)[None, :]) ** 2 / (2 * ell**2))


def _d2(m, c):
    return (m[:, None] - c) ** 2


KERNEL_RIGHT = {
    "the formula": kernel,
    "lists": lambda m, c, s2, ell: kernel(m, c, s2, ell).tolist(),
    "a loop": lambda m, c, s2, ell: np.array([[s2 * np.exp(-(x - y) ** 2 / 2 / ell / ell)
                                               for y in c] for x in m]),
}
def _scaling_in_place(m, c, s2, ell):
    # divides the arrays it is given by l_k in place, then takes the kernel of unit length
    m, c = np.asarray(m, float), np.asarray(c, float)
    m /= ell
    c /= ell
    return s2 * np.exp(-_d2(m, c) / 2.0)


KERNEL_WRONG = {
    "the inputs scaled in place": (_scaling_in_place, "changed the m and centers it was given",
                                   "kernel(centers, centers"),
    "/l²": (lambda m, c, s2, ell: s2 * np.exp(-_d2(m, c) / ell**2), "2 l_k², not l_k²"),
    "/2*l² (precedence)": (lambda m, c, s2, ell: s2 * np.exp(-_d2(m, c) / 2 * ell**2),
                           "operator precedence", "/ (2 * l**2)"),
    "/(2l)": (lambda m, c, s2, ell: s2 * np.exp(-_d2(m, c) / (2 * ell)), "(l_k squared)"),
    "/(2l)²": (lambda m, c, s2, ell: s2 * np.exp(-_d2(m, c) / (2 * ell) ** 2), "not (2 l_k)²"),
    "/l": (lambda m, c, s2, ell: s2 * np.exp(-_d2(m, c) / ell), "2 l_k², not l_k"),
    "no σ²": (lambda m, c, s2, ell: kernel(m, c, 1.0, ell), "multiplied by σ_k²"),
    "√σ²": (lambda m, c, s2, ell: kernel(m, c, np.sqrt(s2), ell), "not σ_k"),
    "σ² squared": (lambda m, c, s2, ell: kernel(m, c, s2**2, ell), "do not square it again"),
    "positive exponent": (lambda m, c, s2, ell: s2 * np.exp(_d2(m, c) / (2 * ell**2)),
                          "must be negative"),
    "|m − c|": (lambda m, c, s2, ell: s2 * np.exp(-np.sqrt(_d2(m, c)) / (2 * ell**2)),
                "must be squared"),
    "σ² ignored": (lambda m, c, s2, ell: kernel(m, c, 0.5, ell), "use the sigma2 argument"),
    "l ignored": (lambda m, c, s2, ell: kernel(m, c, s2, 0.4), "use the length argument"),
    "l left out": (lambda m, c, s2, ell: s2 * np.exp(-_d2(m, c) / 2), "leaves l_k out"),
    "l⁴": (lambda m, c, s2, ell: kernel(m, c, s2, ell**2), "not 2 l_k⁴"),
    "centres shifted by 1": (lambda m, c, s2, ell: kernel(m, np.asarray(c) + 1.0, s2, ell),
                             "shifted by +1"),
    "transposed": (lambda m, c, s2, ell: kernel(m, c, s2, ell).T, "looks transposed"),
    "a column dropped": (lambda m, c, s2, ell: kernel(m, c, s2, ell)[:, 1:], "wrong shape"),
}

# --- Exercise 1b: the variance ---------------------------------------------------------------


def variance(path, samples, alpha_l=10.0, ddof=1, length_of=None, unit=False, first_centre=1.0,
             m_of=None, jitter=0.0):
    path = np.asarray(path, dtype=float)
    n_r, n = path.shape[0], len(samples)
    centers = np.arange(first_centre, first_centre + n)
    m = np.interp(np.arange(n_r), samples, np.arange(1.0, n + 1.0)) if m_of is None else \
        m_of(n_r, n)
    length = n / alpha_l if length_of is None else length_of(n, alpha_l)
    gram, k_star = kernel(centers, centers, 1.0, length), kernel(m, centers, 1.0, length)
    gram = gram + jitter * np.eye(n)
    explained = np.sum(k_star * np.linalg.solve(gram, k_star.T).T, axis=1)
    sigma2 = np.ones(path.shape[1]) if unit else np.var(path, axis=0, ddof=ddof)
    return np.maximum(1.0 - explained, 0.0)[:, None] * sigma2[None, :]


def _centring_in_place(path, samples, alpha_l):
    # the right variance, but the caller's path is centred in place first
    path = np.asarray(path)
    path -= path.mean(axis=0)
    return variance(path, samples, alpha_l)


def _samples_shifted_in_place(path, samples, alpha_l):
    # the right variance, but the caller's waypoint_samples are shifted in place and back
    samples = np.asarray(samples)
    samples -= samples[0]
    samples += 1
    return variance(path, samples - 1, alpha_l)


def _variance_without_half(path, samples, alpha_l):
    # the right variance but for the kernel exp(−d² / l²), written out as a student would
    path = np.asarray(path, dtype=float)
    n = len(samples)
    centers, length = np.arange(1.0, n + 1.0), n / alpha_l
    m = np.interp(np.arange(len(path)), samples, centers)

    def k(x, y):
        return np.exp(-(x[:, None] - y[None, :]) ** 2 / length**2)

    k_star = k(m, centers)
    explained = np.sum(k_star * np.linalg.solve(k(centers, centers), k_star.T).T, axis=1)
    return np.maximum(1.0 - explained, 0.0)[:, None] * np.var(path, axis=0, ddof=1)[None, :]


VARIANCE_RIGHT = {
    "the formula": variance,
    "lists": lambda p, s, a=10.0: variance(p, s, a).tolist(),
    "centres and inputs both from 0": lambda p, s, a=10.0: variance(
        p, s, a, first_centre=0.0, m_of=lambda n_r, n: np.interp(np.arange(n_r), s,
                                                                 np.arange(0.0, n))),
}
VARIANCE_WRONG = {
    "α_l ignored": (lambda p, s, a=10.0: variance(p, s, 10.0), "use the alpha_l argument"),
    "N_r denominator": (lambda p, s, a=10.0: variance(p, s, a, ddof=0), "N_r − 1 denominator"),
    "l = α/N": (lambda p, s, a=10.0: variance(p, s, a, length_of=lambda n, a: a / n),
                "l_k = N_λ / α_l"),
    "l = N_r/α": (lambda p, s, a=10.0: variance(p, s, a, length_of=lambda n, al: len(p) / al),
                  "l_k = N_λ / α_l", "not N_r the number of path samples"),
    "l = (N − 1)/α": (lambda p, s, a=10.0: variance(p, s, a, length_of=lambda n, a: (n - 1) / a),
                      "not N_λ − 1"),
    "one σ² for every DoF": (lambda p, s, a=10.0: variance(p, s, a, unit=True)
                             * np.var(p, ddof=1), "its own σ_k²", "not one σ² over every DoF"),
    "no ½ in the variance's kernel": (lambda p, s, a=10.0: _variance_without_half(p, s, a),
                                      "the ½ is missing"),
    "unit kernel only": (lambda p, s, a=10.0: variance(p, s, a, unit=True),
                         "multiply the unit-kernel"),
    "centres off by one": (lambda p, s, a=10.0: variance(p, s, a, first_centre=0.0),
                           "expected 0", "c_j = j"),
    "the prior alone": (lambda p, s, a=10.0: np.tile(np.var(p, axis=0, ddof=1), (len(p), 1)),
                        "at waypoint 1", "expected 0"),
    "inputs spread evenly": (lambda p, s, a=10.0: variance(
        p, s, a, m_of=lambda n_r, n: np.linspace(1.0, n, n_r)), "uneven segments",
        "expected 0"),
    "negative": (lambda p, s, a=10.0: -variance(p, s, a) - 1.0, "never negative"),
    "the standard deviation": (lambda p, s, a=10.0: np.sqrt(variance(p, s, a)),
                               "standard deviation", "without a square root"),
    "the path centred in place": (lambda p, s, a=10.0: _centring_in_place(p, s, a),
                                  "changed the path", "path -= path.mean"),
    "the waypoint samples changed in place": (
        lambda p, s, a=10.0: _samples_shifted_in_place(p, s, a),
        "changed the waypoint_samples", "ws -= ws[0]"),
    "K** missing": (lambda p, s, a=10.0: variance(p, s, a) - np.var(p, axis=0, ddof=1),
                    "never negative", "K** is missing"),
    "a jitter 1e-3 on K": (lambda p, s, a=10.0: variance(p, s, a, jitter=1e-3),
                           "small but not zero", "jitter"),
    "eq. 8's sign flipped, K** + K* K⁻¹ K*ᵀ": (
        lambda p, s, a=10.0: 2 * np.var(p, axis=0, ddof=1) - variance(p, s, a),
        "expected 0", "check the sign in eq. 8"),
    "the inputs 5 samples ahead": (lambda p, s, a=10.0: variance(
        p, s, a, m_of=lambda n_r, n: np.interp(np.arange(n_r) + 5, s, np.arange(1.0, n + 1.0))),
        "vanishes 5 samples before each waypoint"),
    "the inputs 1 sample ahead": (lambda p, s, a=10.0: variance(
        p, s, a, m_of=lambda n_r, n: np.interp(np.arange(n_r) + 1, s, np.arange(1.0, n + 1.0))),
        "vanishes 1 sample before each waypoint"),
    "the inputs 1 sample behind": (lambda p, s, a=10.0: variance(
        p, s, a, m_of=lambda n_r, n: np.interp(np.arange(n_r) - 1, s, np.arange(1.0, n + 1.0))),
        "vanishes 1 sample after each waypoint"),
    "the output rolled by 1": (lambda p, s, a=10.0: np.roll(variance(p, s, a), 1, axis=0),
                               "vanishes 1 sample after each waypoint"),
    "waypoint_samples + 1": (lambda p, s, a=10.0: variance(p, np.asarray(s) + 1, a),
                             "vanishes 1 sample after each waypoint"),
    "√ of the unit variance, times σ²": (lambda p, s, a=10.0: np.sqrt(variance(p, s, a, unit=True))
                                         * np.var(p, axis=0, ddof=1), "take no square root"),
    "K** = 1.05 σ²": (lambda p, s, a=10.0: variance(p, s, a) + 0.05 * np.var(p, axis=0, ddof=1),
                      "expected 0", "off by the same", "as if K** were", "K** = k(m, m) = σ_k²"),
    "K** = 1, the explained part times σ²": (
        lambda p, s, a=10.0: 1.0 + variance(p, s, a) - np.var(p, axis=0, ddof=1),
        "off by the same", "as if K** were 1", "K** = k(m, m) = σ_k²"),
    "K** = σ², the explained part unscaled": (
        lambda p, s, a=10.0: np.var(p, axis=0, ddof=1) - (1.0 - variance(p, s, a, unit=True)),
        "never negative", "the explained part", "scaled by σ_k² too"),
    "N_λ fixed at 4": (lambda p, s, a=10.0: variance(p, s, a, length_of=lambda n, a: 4 / a),
                       "uneven segments", "not a fixed 4"),
}

# --- Exercise 2: the weights -----------------------------------------------------------------


def _scaled(v, c, normalizer=None):
    v = np.asarray(v, dtype=float)
    top = v.max() if normalizer is None else normalizer
    return np.minimum(v / top, c) if v.max() > 0 else v


def weights(v, b, c=0.99):
    return (1.0 - _scaled(v, c)) / b


def _two_dimensional(v, b, c=0.99):
    v = np.asarray(v)
    n_samples, n_dof = v.shape   # a (samples, DoF) profile only
    top = max(v[i, k] for i in range(n_samples) for k in range(n_dof))
    return (1 - (np.minimum(v / top, c) if top > 0 else v)) / b


def _first_two_axes(v, b, c=0.99):
    v = np.asarray(v)
    top = v.max(axis=(0, 1)) if v.ndim > 1 else v.max()   # per DoF on a stack of profiles
    return (1 - np.minimum(v / np.maximum(top, 1e-300), c)) / b


def _in_place(v, b, c=0.99):
    # right weights, but the caller's variance is scaled and clamped in place
    v = np.asarray(v)
    if v.max() > 0:
        v /= v.max()
    np.minimum(v, c, out=v)
    return (1 - v) / b


def _unguarded(formula):
    # a formula of the normalised variance v / max(v) with no test for max(V) = 0
    return lambda v, b, c=0.99: formula(np.asarray(v, dtype=float) / np.max(v), b, c)


def _per(v, axis):
    v = np.asarray(v, dtype=float)
    return np.maximum(v.max(axis=axis, keepdims=True), 1e-300)


WEIGHTS_RIGHT = {
    "the formula": weights,
    "lists": lambda v, b, c=0.99: weights(v, b, c).tolist(),
    "1/β − V̄/β": lambda v, b, c=0.99: 1.0 / b - _scaled(v, c) / b,
    "max(V) + 1e-12, which also covers max(V) = 0": lambda v, b, c=0.99: (
        1 - np.minimum(np.asarray(v) / (np.max(v) + 1e-12), c)) / b,
}
WEIGHTS_WRONG = {
    "β multiplies": (lambda v, b, c=0.99: (1 - _scaled(v, c)) * b, "β must divide"),
    "squared": (lambda v, b, c=0.99: (1 - _scaled(v, c)) ** 2 / b, "do not square"),
    "square root": (lambda v, b, c=0.99: np.sqrt(1 - _scaled(v, c)) / b, "square root"),
    "V̄/β": (lambda v, b, c=0.99: _scaled(v, c) / b, "must fall as the variance grows"),
    "per DoF": (lambda v, b, c=0.99: (1 - np.minimum(v / _per(v, 0), c)) / b,
                "each DoF seems normalised", "one scalar"),
    "per instant": (lambda v, b, c=0.99: (1 - np.minimum(v / _per(v, 1), c)) / b,
                    "each instant seems normalised", "one scalar"),
    "β ignored": (lambda v, b, c=0.99: weights(v, 1.0, c), "use the beta argument"),
    "the clamp ignored": (lambda v, b, c=0.99: weights(v, b, 0.99),
                          "the clamp is the max_scaled_variance argument"),
    "no clamp": (lambda v, b, c=0.99: (1 - _scaled(v, np.inf)) / b, "clamp the scaled variance"),
    "the floor not divided by β": (lambda v, b, c=0.99: np.maximum(
        (1 - _scaled(v, np.inf)) / b, 1 - c), "(1 − clamp)/β, not 1 − clamp"),
    "not normalised": (lambda v, b, c=0.99: (1 - np.minimum(v, c)) / b, "normalise the variance"),
    "NaN without variance": (lambda v, b, c=0.99: (1 - np.minimum(v / v.max(), c)) / b,
                             "never varies"),
    "flattened": (lambda v, b, c=0.99: weights(v, b, c).ravel(), "wrong shape"),
    "a constant variance mapped to the clamp": (
        lambda v, b, c=0.99: weights(v, b, c) if np.max(v) > 0 else np.full(np.shape(v),
                                                                             (1 - c) / b),
        "zero everywhere", "every weight is 1/β"),
    "the input overwritten": (lambda v, b, c=0.99: _in_place(v, b, c),
                              "changed the variance it was given"),
    "two dimensions unpacked": (lambda v, b, c=0.99: _two_dimensional(v, b, c), "shape (3,)",
                                "assumes two dimensions"),
    "the maximum over the first two axes": (lambda v, b, c=0.99: _first_two_axes(v, b, c),
                                            "(2, N, 3)", "assumes two dimensions"),
    "β multiplies, no max(V) = 0 guard": (
        _unguarded(lambda s, b, c: (1 - np.minimum(s, c)) * b), "β must divide"),
    "the clamp with np.maximum": (
        _unguarded(lambda s, b, c: (1 - np.maximum(s, c)) / b), "np.maximum lifts"),
    "normalised by the sum": (
        lambda v, b, c=0.99: (1 - np.minimum(np.asarray(v) / max(np.sum(v), 1e-300), c)) / b,
        "not by the sum"),
    "no 1 −, no guard": (_unguarded(lambda s, b, c: np.minimum(s, c) / b),
                         "must fall as the variance grows"),
    "zeros without variance": (
        lambda v, b, c=0.99: weights(v, b, c) if np.max(v) > 0 else np.zeros(np.shape(v)),
        "zero everywhere", "every weight is then 1/β"),
    "ε = 1e-6 added to max(V)": (
        lambda v, b, c=0.99: (1 - np.minimum(np.asarray(v) / (np.max(v) + 1e-6), c)) / b,
        "relative error", "close but not equal", "small ε"),
    "one sample late": (lambda v, b, c=0.99: np.roll(weights(v, b, c), 1, axis=0),
                        "one sample late"),
    "one sample early": (lambda v, b, c=0.99: np.roll(weights(v, b, c), -1, axis=0),
                         "one sample early"),
    "V̄ clamped at 1 − c": (lambda v, b, c=0.99: (1 - _scaled(v, 1 - c)) / b,
                           "not at 1 − max_scaled_variance"),
    "the weights capped at 1 − c": (
        lambda v, b, c=0.99: np.minimum((1 - _scaled(v, np.inf)) / b, 1 - c),
        "floors the weights, it does not cap them"),
    "min(1 − V̄, 1 − c)": (lambda v, b, c=0.99: np.minimum(1 - _scaled(v, np.inf), 1 - c) / b,
                          "np.maximum lifts", "np.minimum(1 − V̄, 1 − clamp), the same formula"),
}

# --- Exercise 3: the task term ---------------------------------------------------------------


def term(task, state, t, *, late=0.0, weights_late=None, gains=None,
         change=lambda parts: None):
    frame = state.frames[task.frame]
    desired = task.reference(t + late)
    kp, kd = (task.kp, task.kd) if gains is None else gains(task)
    parts = {"ff": desired.acceleration, "e": desired.position - frame.placement.translation,
             "de": desired.velocity - frame.velocity_world[:3], "drift": frame.drift_world[:3],
             "J": frame.jacobian_world[:3], "kp": kp, "kd": kd,
             "w": task.weights(t + (late if weights_late is None else weights_late))}
    change(parts)
    xi = parts["ff"] + parts["kp"] * parts["e"] + parts["kd"] * parts["de"]
    return parts["J"], xi - parts["drift"], parts["w"]


def _set(**values):
    def change(parts):
        for key, value in values.items():
            parts[key] = value(parts)
    return change


def _zeroing_the_jacobian(task, state, t):
    # right term, then the state's Jacobian overwritten
    result = tuple(np.array(x, copy=True) for x in term(task, state, t))
    state.frames[task.frame].jacobian_world[:] = 0.0
    return result


TERM_RIGHT = {
    "the formula": term,
    "lists": lambda task, state, t: tuple(np.asarray(x).tolist() for x in term(task, state, t)),
    "float32": lambda task, state, t: tuple(np.asarray(x, dtype=np.float32)
                                            for x in term(task, state, t)),
}
TERM_WRONG = {
    "no drift": (lambda k, s, t: term(k, s, t, change=_set(drift=lambda p: 0 * p["drift"])),
                 "subtract the drift"),
    "drift added": (lambda k, s, t: term(k, s, t, change=_set(drift=lambda p: -p["drift"])),
                    "not ξ* + J̇q̇"),
    "p − r_des": (lambda k, s, t: term(k, s, t, change=_set(e=lambda p: -p["e"],
                                                            de=lambda p: -p["de"])),
                  "ε = r_des − p"),
    "no feedforward": (lambda k, s, t: term(k, s, t, change=_set(ff=lambda p: 0 * p["ff"])),
                       "feedforward"),
    "no damping": (lambda k, s, t: term(k, s, t, change=_set(kd=lambda p: 0.0)),
                   "damping term"),
    "gains swapped": (lambda k, s, t: term(k, s, t, gains=lambda k: (k.kd, k.kp)),
                      "other way round"),
    "the gains hard-coded": (lambda k, s, t: term(k, s, t, gains=lambda k: (40.0, 12.6)),
                             "the task's own gains", "K_p = 40, K_d = 12.6"),
    "K_p fixed": (lambda k, s, t: term(k, s, t, gains=lambda k: (100.0, k.kd)),
                  "the task's own gains", "K_p = 100"),
    "K_d fixed": (lambda k, s, t: term(k, s, t, gains=lambda k: (k.kp, 12.6)),
                  "the task's own gains", "K_d = 12.6"),
    "K_d = 2√K_p": (lambda k, s, t: term(k, s, t, gains=lambda k: (k.kp, 2 * np.sqrt(k.kp))),
                    "critical damping", "task.kd = 12.6"),
    "the sign of ε flipped": (lambda k, s, t: term(k, s, t, change=_set(e=lambda p: -p["e"])),
                              "the sign of ε is flipped"),
    "one step late": (lambda k, s, t: term(k, s, t, late=0.005), "at t itself", "t + 5 ms"),
    "one step early": (lambda k, s, t: term(k, s, t, late=-0.005), "at t itself", "t − 5 ms"),
    "the reference 10 ms late": (lambda k, s, t: term(k, s, t, late=0.01, weights_late=0.0),
                                 "task.reference(t)", "10 ms later, at t + 10 ms"),
    "the reference 10 ms early": (lambda k, s, t: term(k, s, t, late=-0.01, weights_late=0.0),
                                  "task.reference(t)", "10 ms earlier, at t − 10 ms"),
    "the feedforward one step ahead": (
        lambda k, s, t: term(k, s, t, change=_set(ff=lambda p: k.reference(t + 0.005)
                                                  .acceleration)),
        "your feedforward r̈_des is taken 5 ms later, at t + 5 ms", "ξ_des(t + δt)"),
    "the feedforward 1 ms ahead": (
        lambda k, s, t: term(k, s, t, change=_set(ff=lambda p: k.reference(t + 0.001)
                                                  .acceleration)),
        "your feedforward r̈_des is taken 1 ms later, at t + 1 ms"),
    "the feedforward 10 ms ahead": (
        lambda k, s, t: term(k, s, t, change=_set(ff=lambda p: k.reference(t + 0.01)
                                                  .acceleration)),
        "your feedforward r̈_des is taken 10 ms later, at t + 10 ms"),
    "the feedforward 10 ms behind": (
        lambda k, s, t: term(k, s, t, change=_set(ff=lambda p: k.reference(t - 0.01)
                                                  .acceleration)),
        "your feedforward r̈_des is taken 10 ms earlier, at t − 10 ms"),
    "the weights 10 ms late": (lambda k, s, t: term(k, s, t, weights_late=0.01),
                               "task.weights(t)", "10 ms later, at t + 10 ms"),
    "weights squared": (lambda k, s, t: term(k, s, t, change=_set(w=lambda p: p["w"] ** 2)),
                        "enter once"),
    "static weights": (lambda k, s, t: term(k, s, t, change=_set(
        w=lambda p: np.full(3, 1.0 / k.weighting.beta))), "static weights"),
    "angular rows": (lambda k, s, t: (s.frames[k.frame].jacobian_world[3:],
                                      *term(k, s, t)[1:]), "linear rows"),
    "the whole Jacobian": (lambda k, s, t: (s.frames[k.frame].jacobian_world,
                                            *term(k, s, t)[1:]), "wrong shape"),
    "two values": (lambda k, s, t: term(k, s, t)[:2], "expected three"),
    "the drift's angular rows": (
        lambda k, s, t: term(k, s, t, change=_set(drift=lambda p: s.frames[k.frame]
                                                  .drift_world[3:])), "drift_world[:3]"),
    "the velocity's angular rows": (
        lambda k, s, t: term(k, s, t, change=_set(de=lambda p: k.reference(t).velocity
                                                  - s.frames[k.frame].velocity_world[3:])),
        "velocity_world[:3]"),
    "the state's Jacobian zeroed": (_zeroing_the_jacobian, "changed frame.jacobian_world",
                                    "of the state"),
}

# --- Exercise 4: the friction rows -----------------------------------------------------------


def _faces(mu, f_min, angles):
    # f_z ≥ f_min and one face touching the cone towards each of the angles
    faces = np.column_stack([np.cos(angles), np.sin(angles), np.full(len(angles), -mu),
                             np.zeros((len(angles), 3))])
    return (np.vstack([[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], faces]),
            np.concatenate([[-f_min], np.zeros(len(angles))]))


def _octagon(mu, f_min):
    # eight faces, each touching the cone: a finer pyramid than the library's, wider nowhere
    return _faces(mu, f_min, np.arange(8) * np.pi / 4.0)


def _turned(mu, f_min):
    # the library's square pyramid turned by 45° about the normal: its corners lie on the x and y
    # axes, where it lets through √2 μ f_z, as the library's does along the diagonals
    return _faces(mu, f_min, np.pi / 4.0 + np.arange(4) * np.pi / 2.0)


def _cut_face(mu, f_min):
    # the library's pyramid with its +x face moved out to 1.2 μ f_z and a face at −30° that cuts
    # off that face's nearest point: the face is outside the cone where nothing reaches it
    g, h = _faces(mu, f_min, np.radians([90.0, 180.0, 270.0, -30.0]))
    return np.vstack([g, [1.0, 0.0, -1.2 * mu, 0.0, 0.0, 0.0]]), np.append(h, 0.0)


def _through_corners(mu, f_min):
    # |f_x| + |f_y| ≤ 2 μ f_z, which meets the library's pyramid only at its corners, listed before
    # the library's rows: the same pyramid, whatever the order
    g, h = friction_rows(mu, f_min)
    corners = np.array([[sx, sy, -2.0 * mu, 0.0, 0.0, 0.0] for sx in (1, -1) for sy in (1, -1)])
    return np.vstack([corners, g]), np.concatenate([np.zeros(4), h])


def _twice(rows):
    # every row written twice, the copy scaled by 2: the same pyramid
    g, h = rows
    return np.vstack([g, 2.0 * g]), np.concatenate([h, 2.0 * h])


def _rounded(rows):
    # G's entries rounded to three digits, as a student writes 0.707 for 1/√2
    g, h = rows
    return np.round(g, 3), h


def _unilateral_on_x(rows):
    # f_x ≥ f_min in place of f_z ≥ f_min: the unilateral row in the wrong column
    g, h = rows
    g = g.copy()
    g[0] = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    return g, h


def _moments_bounded(rows, limit):
    # the cone, plus |m_i| ≤ limit for each moment: rows a friction cone does not have
    g, h = rows
    bounds = np.kron(np.eye(3), [[1.0], [-1.0]])
    extra = np.hstack([np.zeros((6, 3)), bounds])
    return np.vstack([g, extra]), np.concatenate([h, np.full(6, limit)])


def _widen_x(rows, mu, factor):
    # the library's pyramid with its two f_x faces moved out to |f_x| <= factor μ f_z
    g, h = rows
    g = g.copy()
    g[1:3, 2] = -factor * mu
    return g, h


def _flip_normal_row(rows):
    # f_z ≤ −f_min instead of f_z ≥ f_min: the row of f_z alone multiplied by −1, not its bound
    g, h = rows
    g = g.copy()
    normal = np.flatnonzero(np.all(g[:, [0, 1, 3, 4, 5]] == 0, axis=1))
    g[normal] *= -1
    return g, h


def _mu_sign_flipped(rows):
    # the library's pyramid with +μ in the rows of f_x and f_y: f_x + μ f_z ≤ 0
    g, h = rows
    g = g.copy()
    g[np.any(g[:, :2] != 0, axis=1), 2] *= -1
    return g, h


def friction_rows(mu, f_min):
    rows = friction_cones(1, mu, f_min)
    return rows.blocks["wrench"], rows.bound


def _bound(f_min_of):
    # the library's pyramid with the unilateral row's bound f_min replaced by f_min_of(f_min)
    return lambda mu, f: friction_rows(mu, f_min_of(f))


FRICTION_RIGHT = {
    "the library's pyramid": friction_rows,
    "reordered and scaled": lambda mu, f: (3.0 * friction_rows(mu, f)[0][::-1],
                                           3.0 * friction_rows(mu, f)[1][::-1]),
    "inscribed": lambda mu, f: friction_rows(mu / np.sqrt(2.0), f),
    "lists": lambda mu, f: tuple(np.asarray(x).tolist() for x in friction_rows(mu, f)),
    "a circumscribed octagon": lambda mu, f: _octagon(mu, f),
    "the square pyramid turned by 45°": lambda mu, f: _turned(mu, f),
    "redundant rows through the corners, listed first": lambda mu, f: _through_corners(mu, f),
    "every row written twice": lambda mu, f: _twice(friction_rows(mu, f)),
    "rows scaled by 1e-7": lambda mu, f: tuple(1e-7 * x for x in friction_rows(mu, f)),
    "the turned square with 0.707 for 1/√2": lambda mu, f: _rounded(_turned(mu, f)),
    "a redundant row": lambda mu, f: (
        np.vstack([friction_rows(mu, f)[0], [1.0, 0.0, -100.0 * mu, 0.0, 0.0, 0.0]]),
        np.append(friction_rows(mu, f)[1], 0.0)),
}
def _constant_friction(mu, f_min):
    # |f_x|, |f_y| ≤ μ f_min: the side rows' bound a number, with no f_z column
    g, h = friction_rows(mu, f_min)
    side = np.any(g[:, :2] != 0.0, axis=1)
    g, h = g.copy(), h.astype(float).copy()
    g[side, 2], h[side] = 0.0, mu * f_min
    return g, h


FRICTION_WRONG = {
    "signs flipped": (lambda mu, f: tuple(-x for x in friction_rows(mu, f)), "check the signs"),
    "no y rows": (lambda mu, f: (friction_rows(mu, f)[0][:3], friction_rows(mu, f)[1][:3]),
                  "towards 90.0° (along +y)", "a face of the pyramid is missing"),
    "one face missing": (lambda mu, f: (friction_rows(mu, f)[0][:4], friction_rows(mu, f)[1][:4]),
                         "(along −y)", "a face of the pyramid is missing"),
    "f_min ignored": (lambda mu, f: friction_rows(mu, 0.0), "below f_min"),
    "μ ignored": (lambda mu, f: friction_rows(0.5, f), "μ = 1, f_min = 5"),
    "a moment column": (lambda mu, f: (friction_rows(mu, f)[0] + [0, 0, 0, 0.1, 0, 0],
                                       friction_rows(mu, f)[1]), "because of its moment"),
    "no unilateral row": (lambda mu, f: (friction_rows(mu, f)[0][1:], friction_rows(mu, f)[1][1:]),
                          "the unilateral row is f_z ≥ f_min"),
    "three columns": (lambda mu, f: (friction_rows(mu, f)[0][:, :3], friction_rows(mu, f)[1]),
                      "expected (k, 6)"),
    "G alone": (lambda mu, f: friction_rows(mu, f)[0], "expected two values"),
    "the normal-force row flipped": (lambda mu, f: _flip_normal_row(friction_rows(mu, f)),
                                     "the sign of the normal-force row"),
    "h a column": (lambda mu, f: (friction_rows(mu, f)[0], friction_rows(mu, f)[1][:, None]),
                   "h from", "(5, 1), expected (5,)", "h.ravel()"),
    "too strict (μ/4)": (lambda mu, f: friction_rows(mu / 4.0, f), "too narrow", "0.125 f_z"),
    "the normal along x": (lambda mu, f: (friction_rows(mu, f)[0][:, [2, 0, 1, 3, 4, 5]],
                                          friction_rows(mu, f)[1]), "normal is f_x"),
    "slightly wider than the cone": (lambda mu, f: friction_rows(1.05 * mu, f),
                                     "outside the cone", "1.05 μ f_z"),
    "wider along x only": (lambda mu, f: _widen_x(friction_rows(mu, f), mu, 1.1),
                           "outside the cone", "towards 180.0° (along −x)", "1.1 μ f_z"),
    "a face outside the cone, cut short by another": (lambda mu, f: _cut_face(mu, f),
                                                      "outside the cone", "1.2 μ f_z"),
    "the unilateral row on f_x": (lambda mu, f: _unilateral_on_x(friction_rows(mu, f)),
                                  "bounds a tangential force by a number",
                                  "the third entry of the wrench"),
    "moments bounded too": (lambda mu, f: _moments_bounded(friction_rows(mu, f), 25.0),
                            "because of its moment"),
    "μ rounded to one digit": (lambda mu, f: friction_rows(round(mu, 1), f), "μ = 0.45"),
    "f_z capped at 300 N": (lambda mu, f: (np.vstack([friction_rows(mu, f)[0],
                                                      [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]]),
                                           np.append(friction_rows(mu, f)[1], 300.0)),
                            "reject a wrench inside the cone", "1e+05",
                            "no upper bound on the normal force"),
    "a triangle whose faces touch the cone": (
        lambda mu, f: _faces(mu, f, np.radians([0, 120, 240])),
        "too coarse", "2 μ f_z", "four faces or more"),
    "a slender triangle": (lambda mu, f: _faces(mu, f, np.radians([0, 170, 190])),
                           "too coarse", "11.47"),
    "an octagon outside the cone, every face written twice": (lambda mu, f: _twice(_faces(
        mu / np.cos(np.pi / 8), f, np.arange(8) * np.pi / 4)), "outside the cone", "1.0824 μ f_z"),
    "f_min − 2 N": (_bound(lambda f: f - 2.0), "just below f_min = 5"),
    "0.55 f_min": (_bound(lambda f: 0.55 * f), "just below f_min = 5"),
    "f_min + 0.99 N": (_bound(lambda f: f + 0.99), "reject a wrench inside the cone",
                       "0.002] N", "f_min itself as its bound"),
    "f_min + 0.01 N": (_bound(lambda f: f + 0.01), "reject a wrench inside the cone",
                       "just above f_min = 0", "f_min itself as its bound"),
    "f_min fixed at 5 N": (_bound(lambda f: 5.0), "f_min itself as its bound"),
    "narrower than the inscribed pyramid (0.6 μ)": (lambda mu, f: friction_rows(0.6 * mu, f),
                                                    "too narrow", "0.6 μ f_z", "0.7071 μ f_z"),
    "μ's sign flipped in the side rows": (lambda mu, f: _mu_sign_flipped(friction_rows(mu, f)),
                                          "inside the cone", "the sign of the μ f_z entries"),
    "bounded by μ f_min": (lambda mu, f: _constant_friction(mu, f), "by a constant, not by μ f_z",
                           "not the bound μ f_min"),
    "integer G and h": (lambda mu, f: tuple(x.astype(int) for x in friction_rows(mu, f)),
                        "integer array", "truncates"),
}

# --- Exercise 6a and 6b: β ---------------------------------------------------------------------


def trade_off(beta, a, b, w):
    return (a / beta + w * b) / (1.0 / beta + w)


def _lstsq(beta, a, b, w):
    # the handout's way, whose natural result is x of shape (1,), not a float
    root = np.sqrt([1.0 / beta, w])
    return np.linalg.lstsq(root[:, None] * np.ones((2, 1)), root * [a, b], rcond=None)[0]


BOUNDS_RIGHT = {
    "the formula": lambda b, c=0.99: ((1 - c) / b, 1 / b),
    "a list": lambda b, c=0.99: [(1 - c) / b, 1 / b],
    "an array": lambda b, c=0.99: np.array([1 - c, 1.0]) / b,
}
BOUNDS_WRONG = {
    "swapped": (lambda b, c=0.99: (1 / b, (1 - c) / b), "smallest weight comes first"),
    "β multiplies": (lambda b, c=0.99: ((1 - c) * b, b), "β divides"),
    "no clamp": (lambda b, c=0.99: (0.0, 1 / b), "never reaches 0"),
    "the clamp ignored": (lambda b, c=0.99: (0.01 / b, 1 / b), "whatever clamp"),
    "β ignored (fixed at 10)": (lambda b, c=0.99: ((1 - c) / 10, 0.1), "use the beta argument"),
    "the floor not divided by β": (lambda b, c=0.99: (1 - c, 1 / b), "the smallest one too"),
    "clamp/β": (lambda b, c=0.99: (c / b, 1 / b), "falls as the variance grows"),
    "the sign flipped, (clamp − 1)/β": (lambda b, c=0.99: ((c - 1) / b, 1 / b),
                                        "never negative"),
    "one number": (lambda b, c=0.99: 1 / b, "expected two numbers"),
    "a (2, 1) array": (lambda b, c=0.99: np.array([[(1 - c) / b], [1 / b]]), "shape (2, 1)",
                       "a pair of shape (2,)"),
    "largest = 1": (lambda b, c=0.99: ((1 - c) / b, 1.0), "the largest weight too"),
    "1 − clamp/β": (lambda b, c=0.99: (1 - c / b, 1 / b), "divides the clamp alone by β"),
    "1/β − clamp": (lambda b, c=0.99: (1 / b - c, 1 / b), "subtracts the clamp from the largest"),
}
TRADE_RIGHT = {
    "the formula": trade_off,
    "the share": lambda beta, a, b, w: b + (a - b) / (1.0 + beta * w),
    "a 1-element array": lambda beta, a, b, w: np.array([trade_off(beta, a, b, w)]),
    "np.linalg.lstsq(...)[0], shape (1,)": lambda beta, a, b, w: _lstsq(beta, a, b, w),
    "a nested list [[x*]]": lambda beta, a, b, w: [[trade_off(beta, a, b, w)]],
}
TRADE_WRONG = {
    "β multiplies": (lambda beta, a, b, w: trade_off(1 / beta, a, b, w), "β must divide"),
    "squared weights": (lambda beta, a, b, w: trade_off(beta**2, a, b, w**2), "enter once"),
    "the mean": (lambda beta, a, b, w: (a + b) / 2, "plain mean"),
    "the share": (lambda beta, a, b, w: 1 / (1 + beta * w), "not the hand's share"),
    "a − x*": (lambda beta, a, b, w: a - trade_off(beta, a, b, w),
               "not its distance from the hand's target"),
    "x* − b": (lambda beta, a, b, w: trade_off(beta, a, b, w) - b,
               "not its distance from the balance target"),
    "w_b ignored": (lambda beta, a, b, w: trade_off(beta, a, b, 1.0),
                    "use the balance_weight argument"),
    "weights swapped": (lambda beta, a, b, w: (w * a + b / beta) / (1 / beta + w),
                        "its own task's weight"),
    "two numbers": (lambda beta, a, b, w: np.array([1.0, 2.0]), "expected one number"),
    "denominator 1 + w_b": (lambda beta, a, b, w: (a / beta + w * b) / (1 + w),
                            "the hand's weight is 1/β, not 1"),
    "a sign flipped": (lambda beta, a, b, w: (a / beta - w * b) / (1 / beta + w),
                       "check the signs"),
    "a tiny ridge": (lambda beta, a, b, w: (a / beta + w * b) / (1 / beta + w + 1e-6),
                     "relative error"),
    "1/β missing from the denominator": (lambda beta, a, b, w: (a / beta + w * b) / w,
                                         "divide by the sum of both weights", "1/β too"),
    "w_b missing from the denominator": (lambda beta, a, b, w: (a / beta + w * b) * beta,
                                         "divide by the sum of both weights", "w_b too"),
    "no denominator": (lambda beta, a, b, w: a / beta + w * b, "(x* − b)/(a − b)",
                       "not between the two targets"),
}

# --- Exercise 8: the two-level cascade -----------------------------------------------------


def cascade(a1, b1, a2, b2, w2, c, d, keep="equality", hard=True, weights=np.sqrt):
    """Two cvxpy problems, as the solution; ``keep``, ``hard`` and ``weights`` make the slips
    (``hard="level 2"``: C x ≤ d in level 2's solve only)."""
    x = cp.Variable(2)
    limits = [c @ x <= d] if hard else []
    level_1 = cp.Problem(cp.Minimize(cp.sum_squares(a1 @ x - b1)),
                         [] if hard == "level 2" else limits)
    level_1.solve()
    r1 = a1 @ x.value - b1
    kept = {"equality": [a1 @ x == a1 @ x.value], "inequality": [a1 @ x <= a1 @ x.value],
            "nothing": [], "residual's sign flipped": [a1 @ x - b1 == -r1],
            "b1's sign flipped": [a1 @ x + b1 == r1],
            "squared error bounded": [cp.sum_squares(a1 @ x - b1) <= level_1.value + 1e-9],
            "loosely bounded": [cp.sum_squares(a1 @ x - b1) <= level_1.value + 1e-3],
            "b1 exactly": [a1 @ x == b1]}[keep]
    cost = cp.sum_squares(cp.multiply(weights(np.asarray(w2, dtype=float)), a2 @ x - b2))
    cp.Problem(cp.Minimize(cost), [*limits, *kept]).solve()
    return x.value


def _null_space_cascade(a1, b1, a2, b2, w2, c, d, null_of="a1"):
    """numpy: each level moves x along an orthonormal basis of the null space left above it,
    first without the inequality, then, if C x ≤ d is broken, on C x = d (one row: the answer
    then lies on its boundary)."""
    root = np.sqrt(w2)
    levels = ((a1, b1), (root[:, None] * a2, root * b2))

    def solve(e_rows, e):
        x = np.linalg.lstsq(e_rows, e, rcond=None)[0] if len(e_rows) else np.zeros(2)
        z = null_space(e_rows) if len(e_rows) else np.eye(2)
        for a, b in levels:
            x = x + z @ np.linalg.lstsq(a @ z, b - a @ x, rcond=None)[0]
            z = z @ null_space((a if null_of == "a1" else levels[1][0]) @ z)
        return x

    x = solve(np.zeros((0, 2)), np.zeros(0))
    return x if np.all(c @ x <= d + 1e-12) else solve(c, d)


def _clipped_cascade(a1, b1, a2, b2, w2, c, d):
    """numpy: the null-space projection without C x ≤ d, then the arm clipped to its limit."""
    x = _null_space_cascade(a1, b1, a2, b2, w2, np.zeros((1, 2)), np.ones(1))
    broken = c @ x > d
    return x - np.linalg.pinv(c[broken]) @ (c[broken] @ x - d[broken]) if broken.any() else x


def _weighted_sum(a1, b1, a2, b2, w2, c, d):
    x = cp.Variable(2)
    cost = cp.sum_squares(a1 @ x - b1) + cp.sum_squares(cp.multiply(np.sqrt(w2), a2 @ x - b2))
    cp.Problem(cp.Minimize(cost), [c @ x <= d]).solve()
    return x.value


def _heavy_level_1(a1, b1, a2, b2, w2, c, d):
    """One QP, level 1 weighted 1e4: a soft hierarchy, not a strict one."""
    x = cp.Variable(2)
    cost = 1e4 * cp.sum_squares(a1 @ x - b1) + cp.sum_squares(
        cp.multiply(np.sqrt(w2), a2 @ x - b2))
    cp.Problem(cp.Minimize(cost), [c @ x <= d]).solve()
    return x.value


def _w2_in_place(a1, b1, a2, b2, w2, c, d):
    """The right cascade, but w2 scaled in place (w2 **= 0.5) and then used as the roots."""
    w2 **= 0.5
    return cascade(a1, b1, a2, b2, w2, c, d, weights=lambda w: w)


def _pinv_of_a2_n1(a1, b1, a2, b2, w2, c, d):
    """numpy with N1 = I − A1⁺A1 and pinv(A2 @ N1), which inverts N1's rounding errors where
    level 1 fixes x; the inequality handled as _null_space_cascade does."""
    root = np.sqrt(w2)
    x1, n1 = np.linalg.pinv(a1) @ b1, np.eye(2) - np.linalg.pinv(a1) @ a1
    x = x1 + n1 @ np.linalg.pinv(root[:, None] * a2 @ n1) @ (root * (b2 - a2 @ x1))
    return x if np.all(c @ x <= d + 1e-12) else _null_space_cascade(a1, b1, a2, b2, w2, c, d)


def _swapped(a1, b1, a2, b2, w2, c, d):
    root = np.sqrt(w2)
    return cascade(root[:, None] * a2, root * b2, a1, b1, np.ones(len(b1)), c, d)


def _residual_kept(a1, b1, a2, b2, w2, c, d):
    # level 1's residual itself kept, A1 x − b1 == r1*, with the residual squared as a quad form
    x = cp.Variable(2)
    level_1 = cp.Problem(cp.Minimize(cp.sum_squares(a1 @ x - b1)), [c @ x <= d])
    level_1.solve()
    r1 = a1 @ x.value - b1
    cp.Problem(cp.Minimize(cp.quad_form(a2 @ x - b2, np.diag(w2))),
               [c @ x <= d, a1 @ x - b1 == r1]).solve()
    return x.value


CASCADE_RIGHT = {
    "two cvxpy problems": cascade,
    "numpy, null-space projection, the inequality's row made active if broken":
        _null_space_cascade,
    "the residual kept as A1 x − b1 == r1*, a quad_form cost": _residual_kept,
    "a list": lambda *args: cascade(*args).tolist(),
}
CASCADE_WRONG = {
    "a plain weighted sum": (_weighted_sum, "level 1's error", "one weighted sum of both levels"),
    "kept as an inequality": (lambda *a: cascade(*a, keep="inequality"),
                              "kept as an inequality only"),
    "level 1 not kept at all": (lambda *a: cascade(*a, keep="nothing"), "level 1's error",
                                "level 1 must keep its optimum", "level 1 were dropped"),
    "levels swapped": (_swapped, "as if the levels were swapped"),
    "w2 dropped": (lambda *a: cascade(*a, weights=np.ones_like), "level 2's weights w2 are "
                   "dropped", "level 1 is at its optimum, but level 2's weighted error"),
    "w2 squared": (lambda *a: cascade(*a, weights=lambda w: w), "the weights enter once"),
    "the null space from a2": (lambda *a: _null_space_cascade(*a, null_of="a2"),
                               "level 2 moved nothing", "N₁ = I − A₁⁺A₁"),
    "the toy's w2 hard-coded": (lambda a1, b1, a2, b2, w2, c, d: cascade(
        a1, b1, a2, b2, np.array([1.0, 0.01]), c, d), "use the w2 argument"),
    "the toy's limit hard-coded": (lambda a1, b1, a2, b2, w2, c, d: cascade(
        a1, b1, a2, b2, w2, c, np.array([0.4])), "use the d argument"),
    "b1 ignored": (lambda a1, b1, a2, b2, w2, c, d: cascade(a1, np.zeros_like(b1), a2, b2, w2, c,
                                                           d), "use the b1 argument"),
    "the toy's C and d hard-coded": (lambda a1, b1, a2, b2, w2, c, d: cascade(
        a1, b1, a2, b2, w2, np.array([[0.0, 1.0]]), np.array([0.4])),
        "use the C and d arguments: your x is the cascade's with C fixed at the toy's value "
        "[[0., 1.]] and d fixed at the toy's value [0.4]"),
    "the toy's A1 hard-coded, b1 ignored": (lambda a1, b1, a2, b2, w2, c, d: cascade(
        np.array([[1.0, 0.3]]), np.zeros(1), a2, b2, w2, c, d),
        "use the A1 and b1 arguments", "b1 fixed at zero (the toy's value)", "its optimum 0:"),
    "the toy's w2 and d hard-coded": (lambda a1, b1, a2, b2, w2, c, d: cascade(
        a1, b1, a2, b2, np.array([1.0, 0.01]), c, np.array([0.4])),
        "use the w2 and d arguments"),
    "the kept residual's sign flipped": (lambda *a: cascade(*a, keep="residual's sign flipped"),
                                         "returned None", "reported level 2 infeasible",
                                         "its sign first", "A₁x − b₁ = −r₁*"),
    "b1's sign flipped in the kept equation": (
        lambda *a: cascade(*a, keep="b1's sign flipped"), "b₁'s sign is flipped"),
    "projected, then clipped onto the limit": (_clipped_cascade, "then moved onto C x = d"),
    "kept as ‖A1x − b1‖² ≤ optimum + 1e-9": (
        lambda *a: cascade(*a, keep="squared error bounded"), "they differ by up to"),
    "a column": (lambda *a: cascade(*a)[:, None], "wrong shape", "(2, 1), expected (2,)"),
    "the inequality ignored": (lambda *a: cascade(*a, hard=False), "breaks the hard constraint",
                               "the inequality C x ≤ d is ignored"),
    "x off by 1e-4": (lambda *a: cascade(*a) + 1e-4, "breaks the hard constraint C x ≤ d by "
                      "0.0001"),
    "C x ≤ d in level 2 only": (lambda *a: cascade(*a, hard="level 2"), "returned None",
                                "which x₁ meets only if level 1 was solved under it",
                                "C x ≤ d is left out of level 1", "The kept equation is right"),
    "A1 x = b1 kept exactly": (lambda *a: cascade(*a, keep="b1 exactly"), "returned None",
                               "kept as A₁x = b₁", "Solve level 1 first"),
    "one QP, level 1 weighted 1e4": (_heavy_level_1, "held only nearly",
                                     "a weighted sum with a large weight is not a strict level"),
    "kept as ‖A1x − b1‖² ≤ optimum + 1e-3": (
        lambda *a: cascade(*a, keep="loosely bounded"), "level 1's error", "is 0.001 there",
        "A bound such as ‖A₁x − b₁‖² ≤ its optimum + ε"),
    "numpy, pinv(A2 @ N1)": (_pinv_of_a2_n1, "CASES[3]", "level 1 fixes x: its null space is "
                             "empty", "pinv(A2 @ N1)"),
    "w2 changed in place": (_w2_in_place, "changes its arguments in place", "w2 differ"),
}


def test_the_cascade_reference_is_two_cvxpy_problems_and_the_tolerance_has_room():
    """The exact reference against the solution's two cvxpy problems (the form of
    vmwbc/wbc/cascade.py) and the numpy variant, with the margins that TOLERANCE claims: both
    within TOLERANCE / 10 of it (cvxpy's default solver: 2.4e-8), every slip 6e-3 or more off on
    some case."""
    for case in CASES:
        for right in (cascade, _null_space_cascade):
            assert np.abs(right(*case[1:]) - reference_cascade(case)).max() < TOLERANCE / 10, (
                case.name)
    for hint, slip in SLIPS.items():
        off = []
        for case in CASES:
            try:
                x = slip(case)  # None: no x meets the slipped equations (a solver: infeasible)
                off.append(np.inf if x is None else np.abs(x - reference_cascade(case)).max())
            except ValueError:  # an argument of the toy's shape that does not fit this case
                off.append(np.inf)
        assert max(off) >= 6e-3 > 1e3 * TOLERANCE, hint


def test_the_cascade_cases_hold_every_kind_of_solution():
    """A line of optima or x fixed by level 1, a rank-deficient A1, level 2 met or not, the
    inequality inactive, binding at level 1, binding at level 2 only; every argument varied."""
    kinds = set()
    for case in CASES:
        x, rank = reference_cascade(case), np.linalg.matrix_rank(case.A1)
        binding = bool(np.isclose(case.C @ x, case.d).any())
        free = reference_cascade(case._replace(d=case.d + 10.0))
        level_1_needs_it = not np.isclose(np.sum((case.A1 @ free - case.b1) ** 2),
                                          np.sum((case.A1 @ x - case.b1) ** 2))
        root = np.sqrt(case.w2)
        kinds |= {f"rank {rank}", "rank-deficient" if rank < min(case.A1.shape) else "",
                  "level 2 met" if np.allclose(root * (case.A2 @ x - case.b2), 0) else
                  "level 2 unmet", "level 1 unmet" if not np.allclose(case.A1 @ x, case.b1)
                  else "", ("binds at level 1" if level_1_needs_it else "binds at level 2")
                  if binding else "inactive"}
    assert kinds - {""} == {"rank 1", "rank 2", "rank-deficient", "level 2 met", "level 2 unmet",
                            "level 1 unmet", "binds at level 1", "binds at level 2", "inactive"}
    for name in ("A1", "b1", "A2", "b2", "w2", "C", "d"):
        assert len({getattr(case, name).tobytes() for case in CASES}) >= 3, name


def test_a_cascade_case_shows_a_sign_slip_in_the_kept_equation_as_a_different_x():
    """b1 ≠ 0 and r1* ≠ 0 on some case where A1 x + b1 = r1* still has a solution, so that slip
    changes x instead of only making level 2 infeasible (A1 x − b1 = −r1* never has one where
    r1* ≠ 0: 2b1 − A1x1 is b1 mirrored away from the set that level 1 can reach)."""
    flipped = SLIPS[next(hint for hint in SLIPS if hint.startswith("b₁'s sign"))]
    shown = []
    for case in CASES:
        r1 = case.A1 @ reference_cascade(case) - case.b1
        x = flipped(case)
        if case.b1.any() and np.abs(r1).max() > 1e-3 and x is not None:
            shown.append(np.abs(x - reference_cascade(case)).max())
    assert shown and max(shown) > 1e3 * TOLERANCE, shown


def test_a_cascade_that_changes_its_arguments_is_called_on_copies_and_told_so():
    """w2 **= 0.5 inside the function: named as such, not as a wrong scaling, and neither the
    checked cases nor the toy that the notebook's later cells use are changed."""
    before = [case.w2.copy() for case in CASES]
    feedback = grade_cascade(_w2_in_place)
    assert "changes its arguments in place" in feedback.message, feedback
    assert "√w2" not in feedback.message, feedback
    assert all(np.array_equal(case.w2, w2) for case, w2 in zip(CASES, before, strict=True))
    assert TOY.w2.tolist() == [1.0, 0.01] and not TOY.w2.flags.writeable
    assert grade_cascade(cascade).passed   # the next grading sees the cases unchanged


def test_the_cascade_prediction_is_explained_only_from_a_cascade_that_passes_8a():
    """A cascade that fails 8a (one that ignores C x ≤ d at level 1, a hard-coded x) gets no
    outcome and no explanation of 8c, only the advice to solve 8a first."""
    for wrong in (lambda *a: cascade(*a, hard="level 2"),
                  lambda *a: np.array([-0.12, 0.4])):
        feedback = grade_posture_prediction("same", wrong)
        assert not feedback.passed and "does not pass 8a yet" in feedback.message, feedback
        assert "Why:" not in feedback.message and "Without the joint limit" not in (
            feedback.message), feedback
    assert grade_posture_prediction("same", cascade).passed


def test_a_cascade_slip_is_named_with_the_case_that_shows_it():
    feedback = grade_cascade(_weighted_sum)
    assert TOY.name in feedback.message and "CASES[0]" in feedback.message, feedback


CATALOGUE = {
    grade_cascade: (CASCADE_RIGHT, CASCADE_WRONG),
    grade_kernel: (KERNEL_RIGHT, KERNEL_WRONG),
    grade_variance: (VARIANCE_RIGHT, VARIANCE_WRONG),
    grade_weights: (WEIGHTS_RIGHT, WEIGHTS_WRONG),
    grade_task_term: (TERM_RIGHT, TERM_WRONG),
    grade_friction_rows: (FRICTION_RIGHT, FRICTION_WRONG),
    grade_weight_bounds: (BOUNDS_RIGHT, BOUNDS_WRONG),
    grade_trade_off: (TRADE_RIGHT, TRADE_WRONG),
}


#: Each grader's library function, which the student is to write: passing it is refused.
LIBRARY = {grade_kernel: squared_exponential, grade_variance: waypoint_variance,
           grade_weights: variance_to_weights, grade_task_term: HandPositionTask.term,
           grade_friction_rows: friction_cones, grade_weight_bounds: reference_bounds,
           grade_trade_off: reference_trade_off, grade_cascade: reference_cascade}


@pytest.mark.parametrize("grader", list(LIBRARY), ids=lambda g: g.__name__)
def test_a_grader_refuses_the_librarys_own_function(grader):
    feedback = grader(LIBRARY[grader])
    assert not feedback.passed and "the exercise is to write it yourself" in (
        feedback.message), feedback
    assert LIBRARY[grader].__qualname__ in feedback.message, feedback


@pytest.mark.parametrize("name", ["the inputs 1 sample ahead", "the inputs 1 sample behind",
                                  "the output rolled by 1", "waypoint_samples + 1"])
def test_a_one_sample_offset_of_the_variance_is_not_blamed_on_a_jitter(name):
    feedback = grade_variance(VARIANCE_WRONG[name][0])
    assert "jitter" not in feedback.message, feedback


def test_the_variance_messages_say_the_trajectory_is_the_graders_shorter_copy():
    feedback = grade_variance(VARIANCE_WRONG["the prior alone"][0])
    assert "the grader's Fig. 1-like trajectory (a shorter copy" in feedback.message, feedback


def test_the_weight_bounds_messages_never_print_the_formula():
    for answer, *_ in BOUNDS_WRONG.values():
        message = grade_weight_bounds(answer).message
        assert "/β" not in message and "1 − c" not in message, message


def test_a_named_trade_off_slip_is_not_also_read_as_a_share_of_the_conflict():
    feedback = grade_trade_off(TRADE_WRONG["the share"][0])
    assert "not the hand's share" in str(feedback)
    assert "of the conflict, expected" not in str(feedback)


def _cases(which: int):
    return [pytest.param(grader, name, answer, id=f"{grader.__name__}: {name}")
            for grader, catalogue in CATALOGUE.items()
            for name, answer in catalogue[which].items()]


@pytest.mark.parametrize(("grader", "name", "answer"), _cases(0))
def test_a_correct_variant_passes(grader, name, answer):
    feedback = grader(answer)
    assert feedback.passed, feedback


@pytest.mark.parametrize(("grader", "name", "wrong"), _cases(1))
def test_a_typical_wrong_answer_is_rejected_and_named(grader, name, wrong):
    answer, *fragments = wrong
    with np.errstate(all="ignore"):
        feedback = grader(answer)
    assert not feedback.passed and feedback.message.startswith("not yet: "), feedback
    for fragment in fragments:
        assert fragment in feedback.message, feedback


@pytest.mark.parametrize("grader", list(CATALOGUE), ids=lambda g: g.__name__)
def test_every_grader_has_a_catalogue_of_at_least_six_wrong_answers(grader):
    assert len(CATALOGUE[grader][1]) >= 6


# --- Exercise 5: the scenario ----------------------------------------------------------------

GOAL_MARGIN = PAPER_SETTINGS["goal_margin"]


def _run(closest, closest_at, peak, peak_at, tilt=0.4, margin=0.012, lost=False, start=0.16):
    """A stand-in run of the right hand alone, at 200 Hz for 2.5 s (up to the fall if ``lost``):
    the distance to the goal falls from ``start`` to ``closest`` at ``closest_at`` and rises
    again, the task error peaks at ``peak`` at ``peak_at``; its metrics are those the monitor
    keeps of these series."""
    t = np.arange(round((2.0 if lost else 2.5) * 200)) / 200
    slope = (start - closest) / closest_at if closest_at > 0 else 0.05
    distance = closest + slope * np.abs(t - closest_at)
    error = peak * np.exp(-((t - peak_at) / 0.3) ** 2)
    margin_series = margin + 0.02 * np.abs(t - 1.0)
    tilt_series = tilt * t / t[-1]
    series = RunSeries(t, {"right_hand": distance}, {"right_hand": error}, margin_series,
                       tilt_series)
    inside = np.flatnonzero(distance <= GOAL_MARGIN)
    reached_at = float(t[inside[0]]) if inside.size else None
    metrics = {"sim_time_s": len(t) / 200,
               "tasks": {"right_hand": {"goal_reached": reached_at is not None,
                                        "reached_at_s": reached_at,
                                        "min_goal_distance_m": float(distance.min())}},
               "balance": {"lost": lost, "cop_outside_support": bool(margin_series.min() < 0),
                           "max_foot_tilt_deg": float(tilt_series.max()),
                           "min_cop_margin_m": float(margin_series.min())}}
    return Run(metrics, series)


def _runner(**runs):
    calls = []

    def run(scenario, weights):
        calls.append(weights)
        if isinstance(runs[weights], Exception):
            raise runs[weights]
        return runs[weights]
    return run, calls


def _never(scenario, weights):
    raise AssertionError("the grader should refuse this design before running it")


@pytest.mark.parametrize(("key", "value"), [("goal_margin", "0.5"),
                                            ("max_scaled_variance", "0.5"),
                                            ("control_rate", "100.0")])
def test_the_scenario_grader_keeps_the_papers_settings(key, value):
    line = next(line for line in TEMPLATE.splitlines() if line.startswith(f"{key} ="))
    feedback = grade_scenario(TEMPLATE.replace(line, f"{key} = {value}"), run=_never)
    assert not feedback.passed and f"keep the paper's {key}" in feedback.message, feedback


def test_the_unknown_key_message_names_every_key_a_hand_accepts():
    hand = "kd = 12.6\n"
    feedback = grade_scenario(TEMPLATE.replace(hand, f"{hand}gain = 3.0\n"), run=_never)
    assert not feedback.passed, feedback
    assert ("tasks.right_hand.gain: got an unknown key, expected one of alpha_l (optional), beta, "
            "kd, kp, profile (optional), times, via (optional), waypoints") in feedback.message, \
        feedback


@pytest.mark.parametrize(("line", "value"), [("kd = 12.6\n", 'profile = "stop"'),
                                             ("kd = 12.6\n", "alpha_l = 5.0"),
                                             ("kd = 12.6\n", "via = [[0.3, -0.3, 0.65]]"),
                                             ("posture_kp = 10.0\n", "torso_weight = 0.5")])
def test_every_optional_key_the_message_names_is_read(line, value):
    feedback = grade_scenario(TEMPLATE.replace(line, f"{line}{value}\n"),
                              run=_runner(static=_run(0.2, 1.0, 0.1, 1.0),
                                          variable=_run(0.01, 1.2, 0.1, 1.0))[0])
    assert feedback.passed, feedback


def test_a_goal_reached_at_the_start_is_no_reach():
    run, _ = _runner(static=_run(0.2, 1.0, 0.1, 1.0), variable=_run(0.01, 0.0, 0.1, 1.0))
    feedback = grade_scenario(TEMPLATE, run=run)
    assert not feedback.passed and "from the start" in feedback.message, feedback
    variable = _run(0.01, 1.2, 0.1, 1.0)
    run, _ = _runner(static=_run(0.2, 1.0, 0.1, 1.0), variable=variable)
    feedback = grade_scenario(TEMPLATE, run=run)
    reached_at = variable.metrics["tasks"]["right_hand"]["reached_at_s"]
    assert feedback.passed and f"reached its goal at {reached_at:.1f} s (closest 1.0 cm at " \
        "1.2 s" in feedback.message, feedback


def test_a_goal_near_the_start_is_no_reach():
    static, variable = _run(0.2, 1.0, 0.1, 1.0, start=0.3), _run(0.01, 1.2, 0.1, 1.0, start=0.06)
    feedback = grade_scenario(TEMPLATE, run=_runner(static=static, variable=variable)[0])
    assert not feedback.passed and "goal is 6.0 cm from the start" in feedback.message, feedback
    assert "at least 10 cm" in feedback.message and "- variable weights: " in feedback.message


def test_the_scenario_grader_judges_the_balance():
    run, _ = _runner(static=_run(0.2, 1.0, 0.1, 1.0), variable=_run(0.01, 1.2, 0.1, 1.0,
                                                                    margin=-0.004))
    feedback = grade_scenario(TEMPLATE, run=run)
    assert not feedback.passed and "variable weights fail too" in feedback.message, feedback
    assert "the CoP left the polygon of support" in feedback.message
    run, _ = _runner(static=_run(0.01, 1.2, 0.1, 1.0, lost=True),
                     variable=_run(0.01, 1.2, 0.1, 1.0))
    feedback = grade_scenario(TEMPLATE, run=run)
    assert feedback.passed and "balance lost: the robot fell" in feedback.message, feedback


def _numbers(run):
    """What the feedback must say of a stand-in run, read off its series with numpy."""
    series = run.series
    distance, error = series.distance_to_goal["right_hand"], series.task_error["right_hand"]
    fragments = [f"closest {100 * distance.min():.1f} cm at {series.t[distance.argmin()]:.1f} s",
                 f"peak task error {100 * error.max():.1f} cm at "
                 f"{series.t[error.argmax()]:.1f} s",
                 f"largest foot tilt {series.foot_tilt_deg.max():.1f}°",
                 f"smallest CoP margin {100 * series.cop_margin_m.min():.1f} cm"]
    if run.metrics["balance"]["lost"]:
        fragments.append(f"the robot fell at {series.t[-1] + 1 / 200:.1f} s")
    return fragments


#: Stand-in numbers: (closest, closest_at, peak, peak_at, tilt, margin), two sets for each run,
#: so that no fixed text passes.
NUMBERS = {"static": [(0.012, 1.35, 0.071, 0.85, 0.3, 0.018), (0.25, 0.9, 0.43, 1.65, 3.1, 0.004)],
           "variable": [(0.004, 2.05, 0.19, 1.2, 0.7, 0.026), (0.021, 1.6, 0.33, 0.55, 1.9, 0.009)]}
#: Each branch of the verdict: whether static and variable succeed (reach, no fall), the words.
BRANCHES = {"static already succeeds": (True, True, "static weights already succeed",
                                        "the tasks do not conflict"),
            "static succeeds, variable fails": (True, False, "static weights succeed but "
                                                "variable weights fail", "the opposite of the "
                                                "paper's claim"),
            "both fail": (False, False, "variable weights fail too",
                          "must stay reachable"),
            "static fails, variable succeeds": (False, True, "correct: static weights fail; "
                                                "variable weights succeed")}


def _stand_in(numbers, succeeds, falls):
    closest, closest_at, peak, peak_at, tilt, margin = numbers
    if not succeeds and not falls:
        closest = max(closest, 0.1)  # a miss: never within the goal margin
    if succeeds:
        closest = min(closest, 0.02)
    return _run(closest, closest_at, peak, peak_at, tilt, margin, lost=falls)


@pytest.mark.parametrize("branch", list(BRANCHES))
@pytest.mark.parametrize("k", [0, 1])
def test_the_scenario_feedback_gives_both_runs_numbers_in_each_branch(branch, k):
    static_succeeds, variable_succeeds, *words = BRANCHES[branch]
    runs = {"static": _stand_in(NUMBERS["static"][k], static_succeeds,
                                falls=not static_succeeds and k == 1),
            "variable": _stand_in(NUMBERS["variable"][k], variable_succeeds, falls=False)}
    run, calls = _runner(**runs)
    feedback = grade_scenario(TEMPLATE, run=run)
    assert calls == ["static", "variable"]          # both runs, whatever the first says
    assert feedback.passed == (not static_succeeds and variable_succeeds), feedback
    assert set(feedback.runs) == {"static", "variable"}
    for fragment in words:
        assert fragment in feedback.message, feedback
    for weights, stand_in in runs.items():
        line = next(line for line in feedback.message.splitlines()
                    if line.startswith(f"- {weights} weights: "))
        for fragment in _numbers(stand_in):
            assert fragment in line, (fragment, line)
        assert ("reached its goal at" in line) == stand_in.metrics["tasks"]["right_hand"][
            "goal_reached"], line


def test_a_variable_run_that_falls_where_static_succeeds_is_told_so():
    run, _ = _runner(static=_run(0.01, 1.2, 0.1, 1.0), variable=_run(0.2, 1.0, 0.1, 1.0,
                                                                     lost=True))
    feedback = grade_scenario(TEMPLATE, run=run)
    assert not feedback.passed and "already succeed" not in feedback.message, feedback
    assert ("variable weights fail (the right hand did not reach its goal and the tasks "
            "conflict enough to cost it its balance)") in feedback.message, feedback


def test_the_scenario_grader_names_the_run_that_failed():
    run, _ = _runner(static=_run(0.2, 1.0, 0.1, 1.0), variable=RuntimeError("QP exploded"))
    feedback = grade_scenario(TEMPLATE, run=run)
    assert not feedback.passed and "the variable run failed" in feedback.message, feedback
    assert "QP exploded" in feedback.message


def test_the_scenario_grader_refuses_a_run_without_a_control_step():
    short = TEMPLATE.replace("[0.0, 2.0]", "[0.0, 0.001]").replace("extra_time = 0.5 ",
                                                                    "extra_time = 0.0 ")
    feedback = grade_scenario(short)  # a real run: it makes no step at all
    assert not feedback.passed and "shorter than one control step" in feedback.message, feedback


def test_the_scenario_figure_draws_the_series_it_is_given():
    runs = {"static": _run(0.2, 1.1, 0.3, 0.7, lost=True).series,
            "variable": _run(0.01, 1.6, 0.2, 1.3).series}
    figure = static_vs_variable_figure(runs, GOAL_MARGIN)
    ax_d, ax_e, ax_c, ax_f = figure.axes
    drawn = {(ax, line.get_label()): line for ax in figure.axes for line in ax.lines}
    for weights, series in runs.items():
        expected = {(ax_d, f"{weights}, right hand"): series.distance_to_goal["right_hand"] * 100,
                    (ax_e, f"{weights}, right hand"): series.task_error["right_hand"] * 100,
                    (ax_c, weights): series.cop_margin_m * 100,
                    (ax_f, weights): series.foot_tilt_deg}
        for key, values in expected.items():
            np.testing.assert_allclose(drawn[key].get_xdata(), series.t)
            np.testing.assert_allclose(drawn[key].get_ydata(), values)
    assert drawn[(ax_d, "goal margin")].get_ydata()[0] == 100 * GOAL_MARGIN
    plt.close(figure)


def test_the_closed_loop_refuses_weights_that_overwrite_their_input_before_it_runs():
    from vmwbc.course import grade_closed_loop

    feedback = grade_closed_loop((_in_place, term))   # refused by exercise 2's checks: no run
    assert not feedback.passed and "changed the variance it was given" in feedback.message, \
        feedback


def test_the_closed_loop_names_the_half_of_the_pair_that_is_not_a_function():
    from vmwbc.course import grade_closed_loop

    feedback = grade_closed_loop((weights, None))
    assert not feedback.passed and "the pair's term is None" in feedback.message, feedback
    feedback = grade_closed_loop((3, term))
    assert "the pair's weights is an int" in feedback.message, feedback


def test_the_closed_loop_names_a_pair_the_wrong_way_round():
    from vmwbc.course import grade_closed_loop

    feedback = grade_closed_loop((term, weights))   # refused before any run
    assert not feedback.passed and "the pair is the wrong way round" in feedback.message, feedback
    assert "answer = (weights, term)" in feedback.message and "Error" not in feedback.message
