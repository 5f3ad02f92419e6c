"""Python front of the compiled core: :func:`simulate`."""

from __future__ import annotations

import contextlib
import math
import os
import sys
import time

import numpy as np

from .._memory import borrowed_scratch
from .._validate import positive
from ..controllers.kernels import has_extras
from ..controllers.layout import I_STORE, N_WORK, P_MAX_Y
from ..controllers.program import (
    ControllerProgram,
    controller_scratch,
    fault_counters,
    online_gain_status,
    supervisor_events,
)
from ..controllers.stages import STORE_NONE
from ..errors import ParameterError, SimulationTimeout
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
    L_ENDED,
    L_K,
    N_CH,
    N_LOOP,
    N_STOP,
    ST_MAX_REVS,
    ST_MODE,
    ST_N_WEIGHTS,
    ST_Q_SWITCH,
    ST_REVS,
    ST_SPEED0,
    ST_Y_LIMIT,
    STATUS_DONE,
    STATUS_ROWS_FULL,
    STATUS_TRACE_FULL,
    STATUS_WEIGHTS_FULL,
    STOP_REVOLUTIONS,
    STOP_STEPS,
    STOP_VARIABLE_SPEED,
)
from .limits import buffer_samples, check_samples, step_bound
from .reference import Reference
from .result import SimulationResult
from .revolutions import N_ROW_FIXED, metrics_state, rows_to_metrics
from .split_compile import (
    compile_callees,
    compile_jobs,
    pending,
    specialization,
    start_helper,
)

__all__ = ["simulate", "controller_arrays", "prepare_compile"]

#: Orders of the per-revolution metrics (1 to this).
N_ORDERS = 6
#: First trace length tried when the run's length is not known in advance, samples.
_TRACE_CHUNK = 1 << 16
#: Wall time per call of the compiled loop when the run has a wall-clock limit, s: the clock
#: is read between two calls, so the limit holds to about this. The first call runs
#: ``_FIRST_TIMED_CHUNK`` samples; the next ones as many as its pace says fit (a plant with
#: RK4 sub-steps costs several times the default's microsecond per sample).
_TIMED_CHUNK_S = 0.01
_FIRST_TIMED_CHUNK = 1 << 10
_MAX_TIMED_CHUNK = 1 << 20
#: Cold compilation of the first simulate on an empty cache, s, per specialization of the loop
#: (``learn``, ``extras`` of :func:`~hdtorque.sim.core.run_loop`): in one process and in two
#: (:mod:`hdtorque.sim.split_compile`). Measured as the whole first ``simulate
#: quasi-constant`` on the 2-core machine at load 1.0-1.3 (one process: sessions 7-11; two:
#: session 11): feedback-only (imc) 25-40 s and 21-23 s, the paper's learner (dob-rlc)
#: 37-50 s and 24-32 s, every stage (dob-rlc-memory) 57-74 s and 57 s; of that about 2-5 s
#: is the import and the design.
COMPILE_SECONDS = {"feedback": (30, 25), "paper": (45, 30), "generic": (75, 60)}


def controller_arrays(program: ControllerProgram) -> tuple:
    """Fresh ``(A, B, C, D, order, X, pf, pi, s, work, tmp)`` of a controller program."""
    cA, cB, cC, cD, corder = program.bank
    return (cA, cB, cC, cD, corder, np.zeros_like(cB), program.floats, program.ints,
            program.state0.copy(), np.zeros(N_WORK), controller_scratch(program))


_announced: set = set()


def _sig_specialization(sig) -> str:
    """The specialization of a signature of run_loop (its last two arguments' types)."""
    learn, extras = (None if str(t) == "none" else t for t in sig[-2:])
    return specialization(learn, extras)


def _cold(dispatcher, key: str) -> bool:
    """Whether the loop's specialization ``key`` is neither compiled nor in numba's cache."""
    if any(_sig_specialization(sig) == key for sig in dispatcher.signatures):
        return False
    cache_file = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    index = getattr(cache_file, "_index_path", None)  # numba's on-disk index of the kernel
    if index is not None and os.path.exists(index):
        try:  # the index maps (signature, target, ...) to the cached code
            if any(_sig_specialization(k[0]) == key for k in cache_file._load_index()):
                return False
        except Exception:  # noqa: BLE001 - another numba layout: an index is an entry
            return False
    return True


def _announce_compile(dispatcher, learn=None, extras=None) -> bool:
    """Say once per specialization of the loop on stderr that the kernels compile, when
    numba's cache has no entry for it yet; return whether it said so."""
    key = specialization(learn, extras)
    if key in _announced or not _cold(dispatcher, key):
        return False
    seconds = COMPILE_SECONDS[key][compile_jobs() > 1]  # (a bad HDTORQUE_COMPILE_JOBS: raises)
    _announced.add(key)
    print(f"hdtorque: compiling numba kernels (first run only, about {seconds} s)...",
          file=sys.stderr, flush=True)
    return True


def _program(controller) -> ControllerProgram:
    """The program of a design (anything with ``program()``) or the program itself."""
    return controller if isinstance(controller, ControllerProgram) else controller.program()


def _stages(program: ControllerProgram) -> tuple:
    """``run_loop``'s ``learn`` and ``extras`` for a program (its specialization)."""
    learn = None if int(program.ints[I_STORE]) == STORE_NONE else 1
    extras = 1 if learn is not None and has_extras(program.ints) else None
    return learn, extras


def prepare_compile(controller) -> bool:
    """Start a cold compile's second process now, ahead of :func:`simulate`.

    For a caller that builds for a while before it simulates (the command line's checks
    linearize the actuator): the helper of :mod:`hdtorque.sim.split_compile` then compiles
    the controller's kernels meanwhile. Does nothing when the loop of the controller's
    specialization is compiled or cached. The message that the kernels compile is
    :func:`simulate`'s, when it compiles. Returns whether a helper runs.
    """
    program = _program(controller)
    learn, extras = _stages(program)
    if not pending(learn, extras) and _cold(run_loop, specialization(learn, extras)):
        start_helper(controller_arrays(program), metrics_state(N_ORDERS),
                     np.empty((1, N_ROW_FIXED + N_ORDERS)), learn, extras)
    return pending(learn, extras)


def _next_chunk(wall_s: float, samples: int) -> int:
    """Samples for the next call of a run with a wall-clock limit: about
    :data:`_TIMED_CHUNK_S` at the pace of the last call (``samples`` in ``wall_s``)."""
    if samples <= 0 or wall_s <= 0.0:
        return _FIRST_TIMED_CHUNK
    return int(min(max(samples * _TIMED_CHUNK_S / wall_s, _FIRST_TIMED_CHUNK), _MAX_TIMED_CHUNK))


def _signals(out) -> dict:
    """The trace's channels (samples, ``CH_*``), each copied out contiguous."""
    o = out.T
    return dict(t=o[CH_T].copy(), q_m=o[CH_Q].copy(), speed=o[CH_SPEED].copy(),
                r=o[CH_R].copy(), y=o[CH_Y].copy(), u=o[CH_U].copy(), u_ff=o[CH_UFF].copy(),
                d_hat=o[CH_DHAT].copy(), y_true=o[CH_YTRUE].copy(),
                load_speed=o[CH_LOAD_SPEED].copy())


def simulate(plant, controller, reference: Reference | None = None, *,
             duration: float | None = None, revolutions: float | None = None,
             variable_speed_stop: tuple | None = None, max_revolutions: float = 1e9,
             ideal_tracking: bool = False, y_limit: float | None = None,
             trace: bool = True, time_limit_s: float | None = None) -> SimulationResult:
    """Simulate a controller on a plant in closed loop.

    Parameters
    ----------
    plant : LinearPlant, PhysicalActuator or PlantProgram
        The plant (anything with ``program(dt)``), or its program.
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
    y_limit : float, optional
        |y_true| above this (Nm) counts as divergence, as does a non-finite
        controller command before its limit (a non-finite state); default the
        controller's ``max_measurement_nm``.
    trace : bool
        Record the sampled signals (``t``, ``y``, ...). Without a trace the
        run's memory does not grow with its length: the per-revolution metrics
        (``revolutions``) and the learned weights are kept either way.
    time_limit_s : float, optional
        Wall-clock limit of the compiled loop, s (compilation excluded). The
        loop then runs in chunks of samples and reads the clock between them;
        a run in chunks equals one run.

    Returns
    -------
    SimulationResult

    Raises
    ------
    SimulationTimeout
        The run was not done after ``time_limit_s``.
    """
    program = _program(controller)
    dt = program.dt
    reference = reference or Reference()
    pprog = plant if hasattr(plant, "arrays") else plant.program(dt)
    if abs(pprog.dt - dt) > 1e-12 * dt:
        raise ParameterError(f"plant program dt must be the controller's {dt} s, got {pprog.dt}")
    speed0 = abs(pprog.initial_speed)
    stop = np.zeros(N_STOP)
    if y_limit is None:
        y_limit = float(program.floats[P_MAX_Y])
    stop[ST_Y_LIMIT] = positive("y_limit", y_limit, "Nm")
    stop[ST_N_WEIGHTS] = program.n_weights
    rev_per_sample = speed0 * dt / (2 * math.pi)
    if duration is not None:
        n_max = check_samples(round(positive("duration", duration, "s") / dt),
                              f"duration = {duration:g} s at dt = {dt:g} s")
        stop[ST_MODE] = STOP_STEPS
        n_trace = n_max
        n_revs = int(1.5 * n_max * rev_per_sample) + 4
    elif revolutions is not None:
        positive("revolutions", revolutions)
        if speed0 == 0:
            raise ParameterError("revolutions needs a non-zero speed, got speed 0 rev/s")
        stop[ST_MODE] = STOP_REVOLUTIONS
        stop[ST_REVS] = revolutions
        # a run whose speed is imposed to change (speed steps) is sized at its slowest speed
        slow = min(speed0, abs(getattr(pprog, "slowest_speed", None) or speed0))
        n_max = step_bound(revolutions, slow, dt)
        n_trace = check_samples(buffer_samples(revolutions, slow, dt),
                                f"revolutions = {revolutions:g} at dt = {dt:g} s")
        n_revs = int(revolutions) + 4
    elif variable_speed_stop is not None:
        stop[ST_MODE] = STOP_VARIABLE_SPEED
        stop[ST_SPEED0], stop[ST_Q_SWITCH] = variable_speed_stop
        stop[ST_MAX_REVS] = max_revolutions
        n_max = step_bound(max_revolutions, max(speed0, 1e-3), dt)
        check_samples(buffer_samples(max_revolutions, max(speed0, 1e-3), dt),
                      f"max_revolutions = {max_revolutions:g} at dt = {dt:g} s")
        n_trace = _TRACE_CHUNK
        n_revs = int(min(max_revolutions, 64)) + 4
    else:
        raise ParameterError("give one of duration, revolutions or variable_speed_stop")
    n_trace = min(n_trace, n_max) if trace else 0
    check_samples(n_trace, "the recorded trace", trace=True)
    rp = reference.array()
    # a program that learns nothing runs the loop's feedback-only specialization, the paper's
    # learner one without the other stages (run_loop)
    learn, extras = _stages(program)
    if time_limit_s is not None:
        positive("time_limit_s", time_limit_s, "s")
    deadline = None
    # the trace is scratch: lent (the spare of an earlier run: no zeroing), copied out
    with contextlib.ExitStack() as lent:
        while True:  # a buffer sized too small: grow it and run again (rare, deterministic)
            ctrl = controller_arrays(program)
            parr = pprog.arrays(ideal_tracking=ideal_tracking)
            out = lent.enter_context(borrowed_scratch((n_trace, N_CH)))
            weights = np.empty((n_revs + 2, max(1, program.n_weights)))
            rows = np.empty((n_revs, N_ROW_FIXED + N_ORDERS))
            macc = metrics_state(N_ORDERS)
            lp = np.zeros(N_LOOP)
            if _announce_compile(run_loop, learn, extras) or pending(learn, extras):
                compile_callees(ctrl, parr, macc, rows, lp, learn, extras)  # cold: 2 processes
            run_loop(0, dt, ctrl, parr, rp, stop, out, weights, rows, macc, lp, learn,
                     extras)  # compile/load
            if time_limit_s is not None and deadline is None:
                deadline = time.monotonic() + time_limit_s
            t0 = time.perf_counter()
            chunk = n_max if deadline is None else _FIRST_TIMED_CHUNK
            while True:
                k0, c0 = int(lp[L_K]), time.monotonic()
                n, n_upd, n_rows, div, status = run_loop(
                    min(n_max, k0 + chunk), dt, ctrl, parr, rp, stop, out, weights,
                    rows, macc, lp, learn, extras)
                if lp[L_ENDED] > 0.5 or n >= n_max:
                    break
                now = time.monotonic()
                if now > deadline:
                    raise SimulationTimeout(
                        f"simulation time_limit_s = {time_limit_s:g} s reached at sample {n} "
                        f"of at most {n_max} ({n * dt:.3g} s simulated)")
                chunk = _next_chunk(now - c0, int(lp[L_K]) - k0)
            wall = time.perf_counter() - t0
            if status == STATUS_DONE:
                break
            if status == STATUS_TRACE_FULL:
                n_trace = min(2 * n_trace, n_max)
            elif status in (STATUS_WEIGHTS_FULL, STATUS_ROWS_FULL):
                n_revs *= 2
        signals = _signals(out[:n]) if trace else {}
    return SimulationResult(
        **signals, weights=weights[:n_upd, : program.n_weights].copy(), dt=dt,
        controller=program.name, diverged_at=None if div < 0 else int(div), wall_s=wall,
        samples=int(n), revolutions=rows_to_metrics(rows[:n_rows]),
        faults=fault_counters(ctrl[8]), supervisor_events=supervisor_events(program, ctrl[8]),
        online_gain=online_gain_status(program, ctrl[8]))
