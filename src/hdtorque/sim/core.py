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

from ..controllers.kernels import FASTMATH, controller_output, controller_update
from ..controllers.layout import N_FIXED_STATES, W_DHAT, W_EVENT, W_UFF
from ..lti.kernels import bank_output, bank_update
from ..plant.physical_kernel import physical_advance, physical_measure, physical_motion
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
    IO_DAC_BITS,
    IO_DAC_RANGE,
    IO_DELAY,
    IO_IDEAL_TRACKING,
    IO_NOISE_STD,
    IO_RESOLUTION,
    IO_SEED,
    PLANT_LINEAR,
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
    ST_Q_SWITCH,
    ST_REVS,
    ST_SPEED0,
    ST_Y_LIMIT,
    STOP_REVOLUTIONS,
    STOP_VARIABLE_SPEED,
)

__all__ = ["reference", "run_loop", "linear_disturbance"]

TWO_PI = 2.0 * math.pi


@nb.njit(cache=True)
def reference(rp, t, q):
    """r(t, q_m), Nm: the paper's references (section 3.3, eq. (18)) and time sinusoids."""
    if rp[R_CYCLES] > 1.0 and rp[R_Q_SWITCH] < 0.0 and q <= 0.0:
        seg = math.floor(q / rp[R_Q_SWITCH])  # segments of |q_switch| travelled
        hi = seg % 2 == 0 and seg < 2.0 * rp[R_CYCLES]
        r = rp[R_OFF_HI] if hi else rp[R_OFF_LO]
    else:
        r = rp[R_OFF_HI] if q >= rp[R_Q_SWITCH] else rp[R_OFF_LO]
    r += rp[R_CONST]
    if rp[R_AMP_Q] != 0.0:
        r += rp[R_AMP_Q] * math.sin(q / rp[R_GEAR])
    if rp[R_AMP_T] != 0.0:
        r += rp[R_AMP_T] * math.sin(TWO_PI * rp[R_FREQ_T] * t + rp[R_PHASE_T])
    return r


@nb.njit(cache=True)
def linear_disturbance(lp, t, q):
    """Input disturbance of the linear plant, Nm.

    ``lp`` = [q0, speed, step, t_step, n_harm, (order, amp, phase) * n_harm,
    n_sin, (amp, freq_hz, phase) * n_sin].
    """
    d = lp[2] if t >= lp[3] else 0.0
    nh = int(lp[4])
    o = 5
    for i in range(nh):
        d += lp[o + 3 * i + 1] * math.cos(lp[o + 3 * i] * q + lp[o + 3 * i + 2])
    o += 3 * nh
    ns = int(lp[o])
    o += 1
    for i in range(ns):
        d += lp[o + 3 * i] * math.sin(TWO_PI * lp[o + 3 * i + 1] * t + lp[o + 3 * i + 2])
    return d


@nb.njit(cache=True)
def _quantize(u, bits, full_scale):
    if bits <= 0:
        return u
    lsb = 2.0 * full_scale / (2.0 ** bits)
    if u > full_scale - lsb:
        u = full_scale - lsb
    elif u < -full_scale:
        u = -full_scale
    return math.floor(u / lsb + 0.5) * lsb


# _nrt=False: no reference counting of the many array arguments in the hot
# loop (it cost ~5x); the loop therefore allocates nothing (scratch is passed in).
@nb.njit(cache=True, _nrt=False, fastmath=FASTMATH)
def run_loop(n_max, dt, plant_kind, pA, pB, pC, pD, porder, pX, lp, pp, px,
             cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, n_weights,
             rp, io, stop, out, weights_out, ctmp, ptmp):
    """Run the closed loop for at most ``n_max`` samples (``ctmp``, ``ptmp``: scratch).

    Returns
    -------
    n_done : int
        Samples recorded.
    n_updates : int
        Learning updates recorded in ``weights_out``.
    diverged_at : int
        Sample at which the run diverged, or -1.
    """
    np.random.seed(int(io[IO_SEED]))  # noqa: NPY002 (numba's per-thread generator)
    noise = io[IO_NOISE_STD]
    res = io[IO_RESOLUTION]
    bits = int(io[IO_DAC_BITS])
    full = io[IO_DAC_RANGE]
    delay = int(io[IO_DELAY])
    ideal = io[IO_IDEAL_TRACKING] > 0.5
    mode = int(stop[ST_MODE])
    y_limit = stop[ST_Y_LIMIT]
    u_held = 0.0
    n_upd = 0
    diverged = -1
    q_start = 0.0
    passed_switch = False
    k = 0
    while k < n_max:
        t = k * dt
        if plant_kind == PLANT_LINEAR:
            q = lp[0] + lp[1] * t
            speed = lp[1]
            load_speed = 0.0
            d = linear_disturbance(lp, t, q)
            y_free = bank_output(pA, pB, pC, pD, porder, pX, 0, 0.0)
        else:
            q, speed, load_speed = physical_motion(pp, px)
            d = 0.0
            y_free = physical_measure(pp, px)
        if ideal:  # the sensed torque is imposed equal to the reference
            y_free = reference(rp, t, q)
        if k == 0:
            q_start = q
        r = reference(rp, t, q)
        n_y = noise * np.random.standard_normal() if noise > 0.0 else 0.0  # noqa: NPY002
        if plant_kind == PLANT_LINEAR and pD[0] != 0.0:
            # direct feedthrough: y = y_free + D (u + d), u affine in y -> solve exactly
            u0 = controller_output(cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, r, 0.0, q)
            u1 = controller_output(cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, r, 1.0, q)
            g = u1 - u0
            y_true = (y_free + pD[0] * (u0 + d)) / (1.0 - pD[0] * g)
        else:
            y_true = y_free
        y = y_true + n_y
        if res > 0.0:
            y = math.floor(y / res + 0.5) * res
        u = controller_output(cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, r, y, q)
        controller_update(cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, r, y, q, ctmp)
        if cwork[W_EVENT] > 0.5 and n_upd < weights_out.shape[0]:
            for j in range(n_weights):
                weights_out[n_upd, j] = cs[N_FIXED_STATES + j]
            n_upd += 1
        u_q = _quantize(u, bits, full)
        u_apply = u_held if delay > 0 else u_q
        u_held = u_q
        out[CH_T, k] = t
        out[CH_Q, k] = q
        out[CH_SPEED, k] = speed
        out[CH_R, k] = r
        out[CH_Y, k] = y
        out[CH_U, k] = u_apply
        out[CH_UFF, k] = cwork[W_UFF]
        out[CH_DHAT, k] = cwork[W_DHAT]
        out[CH_YTRUE, k] = y_true
        out[CH_LOAD_SPEED, k] = load_speed
        if not (abs(y_true) < y_limit and abs(u) < y_limit):
            diverged = k
            k += 1
            break
        if plant_kind == PLANT_LINEAR:
            bank_update(pA, pB, pC, pD, porder, pX, 0, u_apply + d, ptmp)
        else:
            physical_advance(pp, px, u_apply, r, dt, ideal)
        k += 1
        travelled = abs(q - q_start)
        if mode == STOP_REVOLUTIONS:
            if travelled >= stop[ST_REVS] * TWO_PI + TWO_PI * _first_boundary_gap(q_start, q):
                break
        elif mode == STOP_VARIABLE_SPEED:
            if q < stop[ST_Q_SWITCH]:
                passed_switch = True
            smooth = speed if plant_kind == PLANT_LINEAR else load_speed * pp[0]
            if passed_switch and abs(smooth) < stop[ST_SPEED0]:
                break
            if travelled >= stop[ST_MAX_REVS] * TWO_PI:
                break
    return k, n_upd, diverged


@nb.njit(cache=True)
def _first_boundary_gap(q_start, q):
    """Fraction of a revolution between the start and the first boundary in the direction of q."""
    c = q_start / TWO_PI
    if q < q_start:
        return c - math.floor(c)
    return math.floor(c) + 1.0 - c  # cells are [k, k+1): moving up, the next boundary is above
