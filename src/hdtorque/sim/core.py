"""Compiled closed-loop simulation core.

Every sample k: read q_m and the measured torque y, evaluate r(t, q_m), call
the controller kernel (:mod:`hdtorque.controllers.kernels`), quantize the
command (D/A), hold it (zero-order hold, optional one-sample delay) and
advance the plant over one period. The controller kernel is the one behind
``Controller.step``: the simulator does not have its own copy.
"""

import math

import numba as nb
import numpy as np

from .._branch import unlikely
from .._jit import ERROR_MODEL, FASTMATH, NONNEG
from ..controllers.kernels import controller_output, controller_update
from ..controllers.layout import N_FIXED_STATES, W_DHAT, W_EVENT, W_UFF, W_URAW
from ..plant.kernel import (
    dac_write,
    linear_disturbance,
    plant_advance,
    plant_mean_speed,
    plant_read,
    sensor_read,
    sensor_seed,
)
from ..plant.kernel import quantize as _quantize  # noqa: F401 (re-exported)
from ..plant.layout import IO_IDEAL_TRACKING
from ..plant.normal_kernel import random_state
from ..plant.physical_kernel import sincos_anchored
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
    L_NROWS,
    L_NUPD,
    L_PASSED,
    L_QSTART,
    L_RA,
    R_AMP_Q,
    R_AMP_T,
    R_CONST,
    R_CYCLES,
    R_FREQ_T,
    R_GEAR,
    R_OFF_HI,
    R_OFF_LO,
    R_PHASE_T,
    R_Q_SWITCH,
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
    STOP_VARIABLE_SPEED,
)
from .revolutions import revolution_record

__all__ = ["reference", "run_loop", "linear_disturbance"]  # linear_disturbance: re-exported

TWO_PI = 2.0 * math.pi


@nb.njit(cache=True, error_model=ERROR_MODEL)
def reference(rp, t, q):
    """r(t, q_m), Nm: the paper's references (section 3.3, eq. (18)) and time sinusoids."""
    return _reference_sq(rp, t, q, math.sin(q / rp[R_GEAR]) if rp[R_AMP_Q] != 0.0 else 0.0)


@nb.njit(cache=True, inline="always")
def _reference_sq(rp, t, q, sq):
    """:func:`reference` given ``sq`` = sin(q_m / N) (unused when its amplitude is 0)."""
    if rp[R_CYCLES] > 1.0 and rp[R_Q_SWITCH] < 0.0 and q <= 0.0:
        seg = math.floor(q / rp[R_Q_SWITCH])  # segments of |q_switch| travelled
        hi = seg % 2 == 0 and seg < 2.0 * rp[R_CYCLES]
        r = rp[R_OFF_HI] if hi else rp[R_OFF_LO]
    else:
        r = rp[R_OFF_HI] if q >= rp[R_Q_SWITCH] else rp[R_OFF_LO]
    r += rp[R_CONST]
    if rp[R_AMP_Q] != 0.0:
        r += rp[R_AMP_Q] * sq
    if rp[R_AMP_T] != 0.0:
        r += rp[R_AMP_T] * math.sin(TWO_PI * rp[R_FREQ_T] * t + rp[R_PHASE_T])
    return r


# _nrt=False: no reference counting of the array arguments in the hot loop
# (it cost ~5x); the loop therefore allocates nothing (scratch is passed in).
@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH)
def run_loop(n_max, dt, ctrl, plant, rp, stop, out, weights_out, rows, macc, lp, learn,
             extras):
    """Run the closed loop up to sample ``n_max`` (from where ``lp`` says it stands).

    Parameters
    ----------
    n_max : int
        Samples at most.
    dt : float
        Sample period, s.
    ctrl : tuple
        The controller program and its state ``(A, B, C, D, order, X, pf, pi, s,
        work, tmp)`` (:mod:`hdtorque.controllers.kernels`).
    plant : tuple
        The plant program and its state ``(io, pf, A, B, C, D, order, X, x, tmp)``
        (:mod:`hdtorque.plant.kernel`).
    rp, stop : ndarray
        Reference and stop rule (:mod:`hdtorque.sim.layout`).
    out : ndarray
        Trace (samples, channels ``CH_*``: a sample's channels side by side, one cache line
        written per sample); zero rows: no trace.
    weights_out : ndarray
        Learned state after each revolution (updates, n_weights).
    rows, macc : ndarray
        Per-revolution metrics and their accumulator (:mod:`hdtorque.sim.revolutions`).
    lp : ndarray
        Where the run stands (``L_*`` of :mod:`hdtorque.sim.layout`; zeros: at the
        start). A run continued call after call with a larger ``n_max`` equals one
        run: the sensor is seeded at sample 0 only.
    learn, extras : None or int
        The controller kernels' stages compiled into this specialization
        (``learn``, ``extras`` of
        :func:`~hdtorque.controllers.kernels.controller_update`: numba prunes
        the branches of the stages a None leaves out before typing them, so a
        cold compile skips them): ``learn`` None (and ``extras`` None) for a
        program that learns nothing (``STORE_NONE``); ``extras`` None for one
        with only the paper's learning stages
        (:func:`~hdtorque.controllers.kernels.has_extras` False: ``dob-rlc``);
        ints: every stage.

    Returns
    -------
    n_done : int
        Samples run (since sample 0).
    n_updates : int
        Learning updates recorded in ``weights_out``.
    n_rows : int
        Revolutions recorded in ``rows``.
    diverged_at : int
        Sample at which the run diverged, or -1.
    status : int
        ``STATUS_DONE``, or which buffer filled up first (the run is then incomplete).
    """
    cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, ctmp = ctrl
    io, pf, pA, pB, pC, pD, porder, pX, px, ptmp = plant
    k = int(lp[L_K])
    if k == 0:
        sensor_seed(io)
        lp[L_RA] = math.nan  # no anchor yet
    rng = random_state()  # the sensor noise's generator (seeded above at sample 0)
    amp_q = rp[R_AMP_Q] != 0.0
    ideal = io[IO_IDEAL_TRACKING] > 0.5
    mode = int(stop[ST_MODE])
    y_limit = stop[ST_Y_LIMIT]
    n_weights = int(stop[ST_N_WEIGHTS])
    n_trace = out.shape[0]
    feedthrough = pD[0]
    n_upd = int(lp[L_NUPD])
    n_rows = int(lp[L_NROWS])
    diverged = -1
    status = STATUS_DONE
    q_start = lp[L_QSTART]
    passed_switch = lp[L_PASSED] > 0.5
    ended = lp[L_ENDED] > 0.5
    while k < n_max and not ended:
        t = k * dt
        q, speed, load_speed, d, y_free = plant_read(io, pf, pA, pB, pC, pD, porder, pX, px, t)
        sq = 0.0
        if amp_q:  # sin(q_m / N) rotated on from an anchor (libm's sin every 0.05 rad)
            sq, _ = sincos_anchored(q / rp[R_GEAR], lp, np.int64(L_RA))
        r = _reference_sq(rp, t, q, sq)
        if ideal:  # the sensed torque is imposed equal to the reference
            y_free = r
        if unlikely(k == 0):
            q_start = q
        # With a direct feedthrough y = y_free + D (u + d) and u affine in y: solve
        # exactly from the outputs at y = 0 and y = 1. One call site of the
        # (inlined) controller output serves the three evaluations.
        u0 = 0.0
        u1 = 0.0
        y_true = y_free
        y = 0.0
        j = 0 if feedthrough != 0.0 else 2
        while True:
            if j == 2:
                if feedthrough != 0.0:
                    y_true = (y_free + feedthrough * (u0 + d)) / (1.0 - feedthrough * (u1 - u0))
                y = sensor_read(io, y_true, rng)
                y_in = y
            else:
                y_in = float(j)
            u = controller_output(cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, r, y_in, q,
                                  ctmp, learn, extras)
            if j == 2:
                break
            if j == 0:
                u0 = u
            else:
                u1 = u
            j += 1
        controller_update(cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, r, y, q, ctmp, learn,
                          extras)
        if unlikely(cwork[W_EVENT] > 0.5):
            if unlikely(n_upd >= weights_out.shape[0]):
                status = STATUS_WEIGHTS_FULL
                k += 1
                ended = True
                break
            for j in range(n_weights):
                weights_out[n_upd, j] = cs[N_FIXED_STATES + j]
            n_upd += 1
        u_apply = dac_write(io, px, u)
        if n_trace > 0:
            if unlikely(k >= n_trace):
                status = STATUS_TRACE_FULL
                k += 1
                ended = True
                break
            kt = k & NONNEG  # (no negative-index code on the ten writes)
            out[kt, CH_T] = t
            out[kt, CH_Q] = q
            out[kt, CH_SPEED] = speed
            out[kt, CH_R] = r
            out[kt, CH_Y] = y
            out[kt, CH_U] = u_apply
            out[kt, CH_UFF] = cwork[W_UFF]
            out[kt, CH_DHAT] = cwork[W_DHAT]
            out[kt, CH_YTRUE] = y_true
            out[kt, CH_LOAD_SPEED] = load_speed
        n_rows = revolution_record(macc, rows, n_rows, k, q, r - y, dt)
        if unlikely(n_rows < 0):
            status = STATUS_ROWS_FULL
            k += 1
            ended = True
            break
        # divergence: |y_true| beyond the limit or a non-finite state (the command is limited,
        # so its value before the limit shows it)
        if unlikely(not (abs(y_true) < y_limit and abs(cwork[W_URAW]) < math.inf)):
            diverged = k
            k += 1
            ended = True
            break
        plant_advance(io, pf, pA, pB, pC, pD, porder, pX, px, ptmp, u_apply, d, r, dt, ideal)
        k += 1
        travelled = abs(q - q_start)
        if mode == STOP_REVOLUTIONS:
            # complete revolutions as the records count them: a pendulum that stalls or turns
            # back completes none while it does, so a run asked for N has N records
            if unlikely(n_rows >= stop[ST_REVS]):
                ended = True
                break
        elif mode == STOP_VARIABLE_SPEED:
            if q < stop[ST_Q_SWITCH]:
                passed_switch = True
            smooth = plant_mean_speed(io, pf, speed, load_speed)
            if unlikely(passed_switch and abs(smooth) < stop[ST_SPEED0]):
                ended = True
                break
            if unlikely(travelled >= stop[ST_MAX_REVS] * TWO_PI):
                ended = True
                break
    lp[L_K] = k
    lp[L_NUPD] = n_upd
    lp[L_NROWS] = n_rows
    lp[L_QSTART] = q_start
    lp[L_PASSED] = 1.0 if passed_switch else 0.0
    lp[L_ENDED] = 1.0 if ended else 0.0
    return k, n_upd, n_rows, diverged, status
