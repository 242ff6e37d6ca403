"""The control loop: read the simulator's state, solve the QP, apply its torques, step physics."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import NamedTuple

from vmwbc.model.dynamics import DynamicsState
from vmwbc.sim.world import AppliedTorques, World
from vmwbc.wbc.controller import QPSolution, WholeBodyQP, check_control_rate


class ControlStep(NamedTuple):
    """One control step: the time, the model's state, the QP's solution, the torques applied.

    ``model_time_s`` is the wall time of reading the state and updating the model,
    ``physics_time_s`` that of the physics steps until the next control step.
    """

    t: float
    state: DynamicsState
    solution: QPSolution
    applied: AppliedTorques
    model_time_s: float
    physics_time_s: float


def run_controller(
    world: World,
    qp: WholeBodyQP,
    duration: float,
    control_rate: float = 1000.0,
    on_step: Callable[[ControlStep], bool | None] | None = None,
    before_physics: Callable[[], None] | None = None,
) -> int:
    """Run ``qp`` on ``world`` for ``duration`` seconds of simulated time.

    At each control step (``control_rate`` Hz, which must divide the physics rate) the state
    (q, v) is read from the simulator, the model is updated, eq. 4 is solved and its torques are
    applied for the physics steps until the next control step. ``on_step`` sees every control
    step, after its physics steps; returning ``False`` stops the run early (a fall, say).
    ``before_physics`` is called before every physics step (to push the robot, say).

    Returns:
        The number of control steps run.
    """
    physics_per_control = check_control_rate(control_rate, 1.0 / world.time_step)
    n_steps = round(duration * control_rate)
    for step in range(n_steps):
        t = world.time
        start = time.perf_counter()
        state = qp.dynamics(*world.state())
        model_time = time.perf_counter() - start
        solution = qp.solve(state, t)
        start = time.perf_counter()
        applied = world.apply_torques(solution.tau)  # held for the physics steps that follow
        for _ in range(physics_per_control):
            if before_physics is not None:
                before_physics()
            world.step()
        step_record = ControlStep(t, state, solution, applied, model_time,
                                  time.perf_counter() - start)
        if on_step is not None and on_step(step_record) is False:
            return step + 1
    return n_steps
