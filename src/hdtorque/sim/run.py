"""Python front of the compiled core: :func:`simulate`."""

from __future__ import annotations

import math
import time

import numpy as np

from .._validate import positive
from ..controllers.program import ControllerProgram
from ..errors import ParameterError
from ..lti.kernels import make_bank
from ..plant.linear import LinearPlant
from .core import run_loop
from .layout import (
    CH_DHAT,
    CH_LOAD_SPEED,
    CH_Q,
    CH_R,
    CH_SPEED,
    CH_T,
    CH_U,
    CH_UFF,
    CH_Y,
    CH_YTRUE,
    IO_IDEAL_TRACKING,
    N_CH,
    N_IO,
    N_STOP,
    PLANT_LINEAR,
    PLANT_PHYSICAL,
    ST_MAX_REVS,
    ST_MODE,
    ST_Q_SWITCH,
    ST_REVS,
    ST_SPEED0,
    ST_Y_LIMIT,
    STOP_REVOLUTIONS,
    STOP_STEPS,
    STOP_VARIABLE_SPEED,
)
from .limits import buffer_samples, check_samples
from .reference import Reference
from .result import SimulationResult

__all__ = ["simulate"]


def simulate(plant, controller, reference: Reference | None = None, *,
             duration: float | None = None, revolutions: float | None = None,
             variable_speed_stop: tuple | None = None, max_revolutions: float = 1e9,
             ideal_tracking: bool = False, y_limit: float = 1e4) -> SimulationResult:
    """Simulate a controller on a plant in closed loop.

    Parameters
    ----------
    plant : LinearPlant or PhysicalActuator
        The plant (its ``sim_arrays`` give the compiled core its numbers).
    controller : design object or ControllerProgram
        Anything with a ``program()`` method (IMC, DOB-RLC, ...), or a program.
    reference : Reference, optional
        Default: r = 0.
    duration : float, optional
        Simulated time, s.
    revolutions : float, optional
        Stop after this many complete motor revolutions (counted from the first
        revolution boundary).
    variable_speed_stop : (speed0 rad/s, q_switch rad), optional
        Stop when, after q_m passed q_switch, |speed| falls below speed0 (eq. (18)
        scenario), or after ``max_revolutions``.
    max_revolutions : float
        Bound for ``variable_speed_stop``.
    ideal_tracking : bool
        Physical plant only: impose y = r on a rigid transmission.
    y_limit : float
        |y| or |u| above this (Nm) counts as divergence.

    Returns
    -------
    SimulationResult
    """
    program = controller if isinstance(controller, ControllerProgram) else controller.program()
    dt = program.dt
    reference = reference or Reference()
    if isinstance(plant, LinearPlant):
        kind = PLANT_LINEAR
        pbank, lp = plant.sim_arrays(dt)
        pp = np.zeros(1)
        px = np.zeros(1)
        io = np.zeros(N_IO)
        speed0 = abs(2 * math.pi * plant.speed_rps)
    else:
        kind = PLANT_PHYSICAL
        pbank = make_bank([])
        lp = np.zeros(8)
        pp, px, io = plant.sim_arrays(dt)
        speed0 = abs(plant.initial_speed)
    io[IO_IDEAL_TRACKING] = 1.0 if ideal_tracking else 0.0
    stop = np.zeros(N_STOP)
    stop[ST_Y_LIMIT] = positive("y_limit", y_limit, "Nm")
    if duration is not None:
        n_max = check_samples(round(positive("duration", duration, "s") / dt),
                              f"duration = {duration:g} s at dt = {dt:g} s")
        stop[ST_MODE] = STOP_STEPS
    elif revolutions is not None:
        positive("revolutions", revolutions)
        if speed0 == 0:
            raise ParameterError("revolutions needs a non-zero speed, got speed 0 rev/s")
        stop[ST_MODE] = STOP_REVOLUTIONS
        stop[ST_REVS] = revolutions
        n_max = check_samples(buffer_samples(revolutions, speed0, dt),
                              f"revolutions = {revolutions:g} at dt = {dt:g} s")
    elif variable_speed_stop is not None:
        stop[ST_MODE] = STOP_VARIABLE_SPEED
        stop[ST_SPEED0], stop[ST_Q_SWITCH] = variable_speed_stop
        stop[ST_MAX_REVS] = max_revolutions
        n_max = check_samples(buffer_samples(max_revolutions, max(speed0, 1e-3), dt),
                              f"max_revolutions = {max_revolutions:g} at dt = {dt:g} s")
    else:
        raise ParameterError("give one of duration, revolutions or variable_speed_stop")
    out = np.zeros((N_CH, n_max))
    max_upd = int(min(n_max, 10 * (revolutions or max_revolutions or 1) + 1e4))
    max_upd = min(max_upd, 100000)
    weights = np.zeros((max_upd, max(1, program.n_weights)))
    cA, cB, cC, cD, corder = program.bank
    cX = np.zeros_like(cB)
    cs = program.state0.copy()
    cwork = np.zeros(8)
    pX = np.zeros_like(pbank[1])
    args = (n_max, dt, kind, *pbank, pX, lp, pp, px, cA, cB, cC, cD, corder, cX,
            program.floats, program.ints, cs, cwork, program.n_weights, reference.array(), io,
            stop, out, weights, np.zeros(cA.shape[1]), np.zeros(pbank[0].shape[1]))
    # compile (or load from cache) and touch every code path outside the timing
    warm = [a.copy() if isinstance(a, np.ndarray) else a for a in args]
    warm[0] = min(n_max, 64)
    run_loop(*warm)
    t0 = time.perf_counter()
    n, n_upd, div = run_loop(*args)
    wall = time.perf_counter() - t0
    o = out[:, :n]
    return SimulationResult(
        t=o[CH_T].copy(), q_m=o[CH_Q].copy(), speed=o[CH_SPEED].copy(), r=o[CH_R].copy(),
        y=o[CH_Y].copy(), u=o[CH_U].copy(), u_ff=o[CH_UFF].copy(), d_hat=o[CH_DHAT].copy(),
        y_true=o[CH_YTRUE].copy(), load_speed=o[CH_LOAD_SPEED].copy(),
        weights=weights[:n_upd, : program.n_weights].copy(), dt=dt, controller=program.name,
        diverged_at=None if div < 0 else int(div), wall_s=wall)

