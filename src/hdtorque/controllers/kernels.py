"""Compiled controller steps: one implementation for the simulator and ``step()``.

Each sample is split in two phases so that a plant with direct feedthrough can
be solved with the controller in the loop:

* :func:`controller_output` computes the command from the state, r, y and q_m
  and writes intermediate values to ``work``; it changes no state.
* :func:`controller_update` advances filters and learning with the same inputs.

Notes
-----
IMC (Fig. 2, eqs. (3)-(4)): ``u_fb = K [r - (y - y_m)]``, ``y_m = M u_fb`` with
K = Q_im P_n^-1 and M = P_n. With direct feedthroughs D_K and D_M the loop
``u_fb = C_K x_K + D_K (r - y + C_M x_M + D_M u_fb)`` is solved exactly.

DOB estimate of the compensation error, eq. (6):
``d_hat = Q_do u_fb - Q_do P_n^-1 y``.

Learning in the motor-angle domain (section 3.3): one cycle is one motor
revolution, between two multiples of 2 pi. A revolution is complete when it
is left through the boundary opposite to the one it was entered by; only then
is the learning updated, so reversals and stops never update on partial data.

Safety (issue 12): every sample passes the guard of :mod:`.guard_kernel`
(invalid samples feed no filter and no learner, a fault ramps the command to
zero, the command is limited) and every learning update the supervisor of
:mod:`.supervisor_kernel`.
"""

import math

import numba as nb
import numpy as np

from .._branch import likely, unlikely
from .._jit import COLD, ERROR_MODEL, FASTMATH, HOT, ONCE
from ..lti.kernels import bank_output, bank_update
from .bound_kernel import bound_pair, clamp
from .gain_est_kernel import (
    est_consistent,
    est_dither,
    est_done,
    est_gain,
    est_max_step,
    est_observe,
)
from .grid_kernel import bracket
from .guard_kernel import guard_command, guard_inputs, guard_update
from .layout import (
    F_K,
    F_MODEL,
    F_QU,
    F_QY,
    I_CONTINUOUS,
    I_DIRW,
    I_DOB,
    I_LEAD,
    I_NGRID,
    I_NMAP,
    I_NORD,
    I_NREV,
    I_NSPEED,
    I_NSUP,
    I_ONLINE,
    I_SCHED,
    I_SIGNAL,
    I_STORE,
    P_DT,
    P_GAIN,
    P_LEAK,
    P_RAMP_IN_STEP,
    P_WMAX,
    S_ACC_LEN,
    S_ACC_R,
    S_ACC_V,
    S_ANCHOR_V,
    S_ANCHOR_X,
    S_CELL,
    S_ENTRY,
    S_ENTRY_VALID,
    S_EST_HAVE,
    S_HALF_N,
    S_HOLD_D,
    S_INIT,
    S_LAST_SPEED,
    S_MAP_JUMP,
    S_MAP_SPEED,
    S_NSAMP,
    S_NUPD,
    S_PREV_SPEED,
    S_QPREV,
    S_RAMP,
    S_SCHED_HAVE,
    S_SCHED_SIGN,
    S_SPEED_EST,
    S_STEADY_SPEED,
    S_TABLE_BLEND,
    S_TABLE_DIR,
    S_TABLE_SETTLE,
    S_TABLE_TURN,
    W_DHAT,
    W_E,
    W_EVENT,
    W_Q,
    W_R,
    W_U,
    W_UFB,
    W_UFF,
    W_UIN,
    W_VALID,
    W_Y,
    W_YM,
    len_weights_mean_acc,
    off_alpha,
    off_gain_im,
    off_gain_re,
    off_gain_speeds,
    off_orders,
    off_table,
    off_table_angle,
    off_table_other,
    off_table_scratch,
    off_table_signal,
    off_table_steady,
    off_weight_acc,
    off_weights,
    off_weights_mean_acc,
    off_weights_other,
    off_weights_steady,
)
from .map_kernel import map_bin_width, map_lookup, map_store
from .reversal_kernel import predict_table, predict_weights
from .schedule_kernel import (
    restart_schedule,
    schedule_deviation,
    schedule_shift_torque,
    schedule_track,
    schedule_update,
    slope_offsets,
    speed_feature,
    speed_track,
)
from .stages import (
    DOB_IN_LOOP,
    DOB_OBSERVER,
    SIGNAL_DHAT,
    SIGNAL_ERROR,
    STORE_FOURIER,
    STORE_NONE,
    STORE_TABLE,
)
from .supervisor_kernel import sup_gain, supervise

__all__ = ["scratch_length", "new_scratch", "controller_output", "controller_update",
           "controller_step", "controller_run", "feedback_output", "feedback_update",
           "has_extras"]

TWO_PI = 2.0 * math.pi


def has_extras(ints) -> bool:
    """Whether a learning program runs any stage beyond the paper's learner (``extras`` of
    :func:`controller_update` not None): a table, continuous adaptation, a speed map, a
    schedule, per-direction weights or the online gain estimate."""
    return bool(ints[I_STORE] != STORE_FOURIER or ints[I_CONTINUOUS] or ints[I_NMAP]
                or ints[I_SCHED] or ints[I_DIRW] or ints[I_ONLINE])


def scratch_length(n_states: int, n_orders: int) -> int:
    """Length of a controller's scratch ``tmp``: the filter bank's ``n_states`` for
    :func:`~hdtorque.lti.kernels.bank_update`, then the sample's Fourier angle cache
    (:func:`_angle_cache`: q_m, then cos and sin of each of the ``n_orders`` orders)."""
    return n_states + 1 + 2 * n_orders


def new_scratch(n_states: int, n_orders: int) -> np.ndarray:
    """A fresh scratch of :func:`scratch_length`, its angle cache empty (the angle NaN)."""
    tmp = np.zeros(scratch_length(n_states, n_orders))
    tmp[n_states] = np.nan
    return tmp


@nb.njit(cache=True, inline="always")
def _angle_cache(A, pi, tmp):
    """Offset in ``tmp`` of the Fourier angle cache (:func:`scratch_length`), -1 when ``tmp``
    has no room for it (a scratch sized for the bank alone: every sin and cos computed).

    The synthesis writes cos(m q), sin(m q) of each order there with q last, and the
    accumulation and the continuous adaptation of the same sample (the same guarded q)
    read them instead of calling libm's sin and cos again: the same values, bit for bit,
    whichever sample wrote them, since they depend on q and the orders only.
    """
    fc = tmp.shape[0] - 1 - 2 * pi[I_NORD]
    return fc if fc >= A.shape[1] else -1


@nb.njit(cache=True, inline="always")
def _cached_angle(tmp, fc, q):
    """Whether the angle cache at ``fc`` (:func:`_angle_cache`) holds this ``q``."""
    return fc >= 0 and tmp[fc] == q


@nb.njit(cache=True, inline="always")
def _order_cos_sin(pf, mo, j, q, tmp, fc, cached):
    """cos(m q), sin(m q) of order ``j`` (``m = pf[mo + j]``): from the angle cache at ``fc``
    when it holds q (``cached``, :func:`_cached_angle`), else from libm."""
    if cached:
        return tmp[fc + 1 + 2 * j], tmp[fc + 2 + 2 * j]
    m = pf[mo + j]
    return math.cos(m * q), math.sin(m * q)


# The filters' indices are passed as np.int64(F_*): a literal int argument would compile one
# specialization of bank_output / bank_update per filter.
@nb.njit(**ONCE)
def _imc_output(A, B, C, D, order, X, r, y, work, hold, d_held):
    """u_fb of eqs. (3)-(4); returns it and the y the filters are fed.

    On an invalid sample (``hold``) the disturbance estimate y - y_m is held
    at its last valid value ``d_held`` and the measurement is the model's
    prediction y_m + d_held: the IMC, the internal model and the DOB stay
    consistent with the command actually applied (a fault's ramp included).
    """
    ymx = bank_output(A, B, C, D, order, X, np.int64(F_MODEL), 0.0)
    kx = bank_output(A, B, C, D, order, X, np.int64(F_K), 0.0)
    dk = D[F_K]
    dm = D[F_MODEL]
    if unlikely(hold):
        u_fb = kx + dk * (r - d_held)
        y_m = ymx + dm * u_fb
        y = y_m + d_held
    else:
        u_fb = (kx + dk * (r - y + ymx)) / (1.0 - dk * dm)
        y_m = ymx + dm * u_fb
    work[W_UFB] = u_fb
    work[W_YM] = y_m
    work[W_E] = r - y + y_m
    work[W_Y] = y
    return u_fb, y


@nb.njit(**ONCE)
def _fourier_synthesis(pf, pi, s, q, r, extras, tmp, fc):
    """CTFS: u_ff = sum_m w_a cos(m q) + w_b sin(m q), eqs. (13), (16).

    Scheduled weights (``dob-rlc-pc``) add their speed and torque slopes times
    this sample's features' deviation from the anchor (:mod:`.schedule_kernel`);
    ``extras`` None: no schedule (see :func:`controller_update`). The cosines and
    sines go to the angle cache at ``fc`` (:func:`_angle_cache`; -1: none).
    """
    nord = pi[I_NORD]
    mo = off_orders(pi)
    w = off_weights(pi)
    u = 0.0
    dv = 0.0
    dx = 0.0
    sv = w
    sx = w
    if extras is not None and pi[I_SCHED]:
        dv, dx = schedule_deviation(pf, s, r)
        sv, sx = slope_offsets(pi)
    for j in range(nord):
        m = pf[mo + j]
        wa = s[w + 2 * j]
        wb = s[w + 2 * j + 1]
        if extras is not None and pi[I_SCHED]:
            wa += s[sv + 2 * j] * dv + s[sx + 2 * j] * dx
            wb += s[sv + 2 * j + 1] * dv + s[sx + 2 * j + 1] * dx
        c = math.cos(m * q)
        sn = math.sin(m * q)
        if fc >= 0:
            tmp[fc + 1 + 2 * j] = c
            tmp[fc + 2 + 2 * j] = sn
        u += wa * c + wb * sn
    if fc >= 0:
        tmp[fc] = q
    return u


@nb.njit(**HOT)
def _table_readout(pi, s, q, off):
    """Periodic linear interpolation of the memory table at ``off`` between cell centres."""
    n = pi[I_NGRID]
    x = (q / TWO_PI - math.floor(q / TWO_PI)) * n - 0.5
    j0 = int(math.floor(x))
    frac = x - j0
    j0 = j0 % n
    j1 = (j0 + 1) % n
    return (1.0 - frac) * s[off + j0] + frac * s[off + j1]


@nb.njit(**ONCE)
def _feedback_output(A, B, C, D, order, X, pf, pi, s, work, r, y, q):
    """The guard, the IMC and the DOB in the loop of :func:`controller_output`.

    Returns the guarded ``r, y, q``, ``u_fb``, the command before the
    feedforward and whether the DOB is in the loop (then no feedforward adds).
    """
    r, y, q = guard_inputs(pf, s, work, r, y, q)
    hold = work[W_VALID] == 0.0
    u_fb, y = _imc_output(A, B, C, D, order, X, r, y, work, hold, s[S_HOLD_D])
    u = u_fb
    in_loop = pi[I_DOB] == DOB_IN_LOOP
    if in_loop:
        qyx = bank_output(A, B, C, D, order, X, np.int64(F_QY), y)
        qux = bank_output(A, B, C, D, order, X, np.int64(F_QU), 0.0)
        u = (u_fb - qyx + qux) / (1.0 - D[F_QU])
        work[W_DHAT] = qux + D[F_QU] * u - qyx  # the sign of eq. (6): Q u - Q P_n^-1 y
    return r, y, q, u_fb, u, in_loop


@nb.njit(**HOT)
def controller_output(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp, learn, extras):
    """Command u for this sample (no state change). See the module notes.

    r, y, q are the raw inputs; the guard (:func:`.guard_kernel.guard_inputs`)
    substitutes the last valid ones on an invalid sample, and the command
    leaves limited (:func:`.guard_kernel.guard_command`). ``tmp``: the scratch
    of :func:`controller_update` (:func:`scratch_length`; the synthesis leaves its
    sines there for the update). ``learn``, ``extras``: the stages compiled, as for
    :func:`controller_update`.
    """
    store = pi[I_STORE]
    r, y, q, u_fb, u, in_loop = _feedback_output(A, B, C, D, order, X, pf, pi, s, work, r, y, q)
    u_ff = 0.0
    if learn is None:
        pass
    elif in_loop:
        pass
    elif store == STORE_FOURIER:
        # the schedule's slope terms included, u_ff stays within max_feedforward_nm
        u_ff = clamp(_fourier_synthesis(pf, pi, s, q, r, extras, tmp, _angle_cache(A, pi, tmp)),
                     pf[P_WMAX])
        u = u_fb + u_ff
    elif extras is not None and store == STORE_TABLE:
        u_ff = _table_readout(pi, s, q, off_table(pi))
        if s[S_TABLE_BLEND] > 0.0:  # after a change of direction: from the other table to this
            c = 0.5 + 0.5 * math.cos(math.pi * s[S_TABLE_BLEND])
            u_ff = c * u_ff + (1.0 - c) * _table_readout(pi, s, q, off_table_other(pi))
        u = u_fb + u_ff
    work[W_UFF] = u_ff
    return guard_command(pf, s, work, u, u_fb)


@nb.njit(**HOT)
def feedback_output(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp):
    """:func:`controller_output` of a program that learns nothing (``STORE_NONE``): its
    specialization without the learning stages (``learn`` None)."""
    return controller_output(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp, None, None)


@nb.njit(cache=True, inline="always")
def _fourier_offsets(pi):
    return pi[I_NORD], off_weights(pi), off_weight_acc(pi)


@nb.njit(cache=True, inline="always")
def _gain_at_speed(pf, pi, j, speed):
    """Complex learning gain of order j at |speed| (rad/s), interpolated in the table."""
    nord = pi[I_NORD]
    ns = pi[I_NSPEED]
    ro = off_gain_re(pi)
    io = off_gain_im(pi)
    if ns == 1:
        return pf[ro + j], pf[io + j]
    k, k1, frac = bracket(pf, off_gain_speeds(pi), ns, abs(speed))
    kre = (1 - frac) * pf[ro + k * nord + j] + frac * pf[ro + k1 * nord + j]
    kim = (1 - frac) * pf[io + k * nord + j] + frac * pf[io + k1 * nord + j]
    return kre, kim


@nb.njit(**ONCE)
def _fourier_accumulate(pf, pi, s, sig, q, dq, tmp, fc):
    """CTFA over the angle: accumulate sig cos(mq) |dq| and sig sin(mq) |dq|, eq. (12)
    (the cosines and sines from the synthesis's angle cache at ``fc`` when it holds q)."""
    nord, _, acc = _fourier_offsets(pi)
    mo = off_orders(pi)
    cached = _cached_angle(tmp, fc, q)
    for j in range(nord):
        c, sn = _order_cos_sin(pf, mo, j, q, tmp, fc, cached)
        s[acc + 2 * j] += sig * c * dq
        s[acc + 2 * j + 1] += sig * sn * dq


@nb.njit(**COLD)  # per revolution
def _fourier_update(pf, pi, s, speed, extras):
    """w <- (1 - leak) w + K theta per order, eqs. (14), (17); K = 1 in the paper.

    With the online loop-gain estimate (:mod:`.gain_est_kernel`) each order's
    pair of revolutions feeds its estimate first, and K is the estimate's
    phase-compensated inverse once it is confident; ``extras`` None: no online
    estimate (see :func:`controller_update`).
    """
    nord, w, acc = _fourier_offsets(pi)
    scale = 2.0 / s[S_ACC_LEN]
    leak = pf[P_LEAK]
    online = pi[I_ONLINE] != 0
    total = _theta_rms(pi, s, scale)
    paired = False
    max_step = 0.0
    if extras is not None and online:
        paired = est_consistent(pf, pi, s, speed)
        max_step = est_max_step(pi, s, speed)
    for j in range(nord):
        a = s[acc + 2 * j] * scale
        b = s[acc + 2 * j + 1] * scale
        kre, kim = _gain_at_speed(pf, pi, j, speed)
        if extras is not None and online:
            est_observe(pf, pi, s, j, speed, a, b, kre, kim, paired, max_step)
            kre, kim = est_gain(pf, pi, s, j, speed, kre, kim)
        if speed < 0.0:
            kim = -kim  # e^{j m q} turns the other way when q_m decreases
        g = sup_gain(pi, s, j)
        da = g * (kre * a + kim * b)
        db = g * (kre * b - kim * a)
        s[w + 2 * j] = (1.0 - leak) * s[w + 2 * j] + da
        s[w + 2 * j + 1] = (1.0 - leak) * s[w + 2 * j + 1] + db
        if extras is not None and online and g > 0.0:
            est_dither(pf, pi, s, j, da, db)
        bound_pair(pf, s, w + 2 * j)
        supervise(pf, pi, s, j, math.sqrt(a * a + b * b), _at_bound(pf, s, w + 2 * j),
                  pi[I_STORE] == STORE_TABLE, total, extras)  # False, as a runtime value (below)
    if extras is not None and online:
        est_done(s, speed)


@nb.njit(cache=True, inline="always")
def _theta_rms(pi, s, scale):
    """rms over the orders of |theta| of the revolution accumulated (the supervisor's total)."""
    nord, _, acc = _fourier_offsets(pi)
    tot = 0.0
    for j in range(nord):
        a = s[acc + 2 * j] * scale
        b = s[acc + 2 * j + 1] * scale
        tot += a * a + b * b
    return math.sqrt(tot)


@nb.njit(cache=True, inline="always")
def _at_bound(pf, s, i):
    """True when the (cos, sin) pair at s[i] sits at the bound max_feedforward_nm."""
    return s[i] * s[i] + s[i + 1] * s[i + 1] >= (pf[P_WMAX] * (1.0 - 1e-9)) ** 2


@nb.njit(**COLD)  # per revolution
def _supervise_continuous(pf, pi, s):
    """dob-afc after a complete revolution: its orders' |theta| over the revolution."""
    nord, w, acc = _fourier_offsets(pi)
    scale = 2.0 / s[S_ACC_LEN]
    total = _theta_rms(pi, s, scale)
    for j in range(nord):
        a = s[acc + 2 * j] * scale
        b = s[acc + 2 * j + 1] * scale
        supervise(pf, pi, s, j, math.sqrt(a * a + b * b), _at_bound(pf, s, w + 2 * j),
                  pi[I_STORE] == STORE_TABLE, total, np.int64(1))  # False, a runtime value


@nb.njit(**COLD)  # on a speed jump
def _map_read(pf, pi, s, speed):
    """Live weights from the map at ``speed`` (rad/s), anchored there; False where the map
    has not learned both bins around it (the weights are then left as they are)."""
    nord, w, _ = _fourier_offsets(pi)
    if not map_lookup(pf, pi, s, speed, w):
        return False
    for j in range(nord):
        bound_pair(pf, s, w + 2 * j)
    if pi[I_SCHED]:  # the map holds weights for zero torque, at its own speed
        s[S_ANCHOR_X] = 0.0
        s[S_ANCHOR_V] = speed_feature(pf, speed)
    s[S_MAP_SPEED] = abs(speed)
    return True


@nb.njit(**HOT)
def _map_follow(pf, pi, s):
    """Every sample (``dob-rlc-pc``): when the low-passed speed is more than one bin from
    the speed the live weights hold for (a jump the schedule cannot follow), load the map's
    weights at that speed, from the next sample on, where the map has learned it
    (``S_MAP_JUMP`` 2); where it has not, only mark the jump (1)."""
    v = s[S_SPEED_EST]
    if abs(abs(v) - s[S_MAP_SPEED]) > map_bin_width(pf, pi):
        if _map_read(pf, pi, s, v):
            s[S_MAP_JUMP] = 2.0
        elif s[S_MAP_JUMP] < 0.5:
            s[S_MAP_JUMP] = 1.0


@nb.njit(**COLD)  # per revolution
def _map_jumped(pf, pi, s):
    """End of a revolution whose weights came from the map: it ran on two sets of weights
    and at changing speed, so it updates neither the weights nor the map; the map is read
    again at the speed reached, and the schedule's slopes are held (its pairs of revolutions
    restart, so no slope is fitted across the jump)."""
    s[S_MAP_JUMP] = 0.0
    _map_read(pf, pi, s, s[S_SPEED_EST])
    if pi[I_SCHED]:
        s[S_SCHED_HAVE] = 0.0


@nb.njit(**COLD)  # per revolution
def _map_step(pf, pi, s, speed):
    """After the update (``dob-rlc-pc``): store the weights at this revolution's speed when it
    ran at a steady speed (no jump in it, within one bin of the revolution before, same
    direction), so that ramps and jumps never write the map; the weights now hold for this
    speed."""
    if pi[I_NMAP] == 0:
        return
    prev = s[S_PREV_SPEED]
    if (s[S_MAP_JUMP] < 0.5 and prev * speed > 0.0
            and abs(abs(speed) - abs(prev)) <= map_bin_width(pf, pi)):
        # scheduled weights are stored for zero torque (the torque slope is not speed-indexed)
        sched = pi[I_SCHED] != 0
        if sched:
            schedule_shift_torque(pi, s, -1.0)
        map_store(pf, pi, s, speed, off_weights(pi))
        if sched:
            schedule_shift_torque(pi, s, 1.0)
    s[S_MAP_SPEED] = abs(speed)
    s[S_MAP_JUMP] = 0.0


@nb.njit(cache=True, inline="always")
def _fourier_reset_acc(pi, s):
    nord, _, acc = _fourier_offsets(pi)
    for j in range(2 * nord):
        s[acc + j] = 0.0
    macc = off_weights_mean_acc(pi)
    for j in range(len_weights_mean_acc(pi)):  # dob-afc's weights' integral (DIRW)
        s[macc + j] = 0.0


@nb.njit(**HOT)
def _table_accumulate(pi, s, sig, q, dq):
    n = pi[I_NGRID]
    j = int((q / TWO_PI - math.floor(q / TWO_PI)) * n)
    if j < 0 or j >= n:  # q exactly on the period's end (or not finite: never stored)
        j = n - 1
    s[off_table_signal(pi) + j] += sig * dq
    s[off_table_angle(pi) + j] += dq


@nb.njit(**COLD)  # per revolution
def _table_update(pf, pi, s, gain, lead):
    """u_ff^{i+1} = alpha u_ff^i + gain * signal^i (shifted by lead cells), eqs. (5)-(6).

    alpha is a zero-phase low-pass along the stored cycle: a circular
    convolution with the kernel stored in ``pf`` (see ``alpha_kernel``).
    """
    n = pi[I_NGRID]
    off = off_table(pi)
    sig = off_table_signal(pi)
    ang = off_table_angle(pi)
    tmp = off_table_scratch(pi)
    ko = off_alpha(pi)
    leak = pf[P_LEAK]
    wmax = pf[P_WMAX]
    gain *= sup_gain(pi, s, 0)
    for j in range(n):
        acc = 0.0
        for k in range(n):
            acc += pf[ko + k] * s[off + (j - k) % n]
        s[tmp + j] = acc
    err1 = 0.0
    err2 = 0.0
    at_bound = wmax < 0.0  # False, as a runtime value (see the supervise call below)
    for j in range(n):
        k = (j + lead) % n
        length = s[ang + k]
        inc = s[sig + k] / length if length > 0.0 else 0.0
        err1 += inc
        err2 += inc * inc
        v = clamp((1.0 - leak) * s[tmp + j] + gain * inc, wmax)
        at_bound = at_bound or abs(v) >= wmax * (1.0 - 1e-9)
        s[off + j] = v
    _table_reset_acc(pi, s)
    # the supervisor watches the ripple: the rms about the revolution's mean (the DC part
    # follows the load torque)
    # the table is the supervisor's one unit (0); unit and flag passed as runtime values, as a
    # literal argument would compile a specialization of supervise of its own
    err = math.sqrt(max(err2 / n - (err1 / n) ** 2, 0.0))
    supervise(pf, pi, s, pi[I_NSUP] - 1, err, at_bound, pi[I_STORE] == STORE_TABLE, err,
              np.int64(1))


#: table store: a revolution whose mean speed is within this fraction of the one before (in
#: the same direction) is steady; the table after it is kept (``table_steady``)
TABLE_MAX_DSPEED = 0.05


@nb.njit(**COLD)  # per revolution
def _table_steady(pi, s, speed, prev):
    """After a revolution's update: ``table_steady`` <- ``table`` when the revolution was at a
    steady speed (:func:`_kept_steady`; the first one too; ``S_TABLE_DIR`` is set then).

    A rotation that reverses slows down first: the revolutions then learn the
    acceleration's torque the DOB sees, which is not a function of the angle.
    On the reversal the direction's table kept is this snapshot.
    """
    if not _kept_steady(s, speed, prev):
        return
    n = pi[I_NGRID]
    off = off_table(pi)
    st = off_table_steady(pi)
    for j in range(n):
        s[st + j] = s[off + j]


@nb.njit(**HOT)
def _table_direction(pf, pi, s, signed):
    """One table per direction of rotation, exchanged when the rotation reverses.

    Through the DOB the table learns the disturbance as a function of the
    angle plus its mean, which holds the friction and so changes sign with the
    rotation. The present direction's table is ``table``, the other's
    ``table_other``. The rotation has reversed when the motor angle came back
    one table cell from the furthest it reached along the table's direction
    (``S_TABLE_TURN``, from the signed angle step ``signed``): the other's
    table comes into use, this direction's last steady one (``table_steady``,
    see :func:`_table_steady`) is kept, the revolution in progress and those
    until one at a steady speed (``S_TABLE_SETTLE``) are not learned, and the
    feedforward passes from the other table to this one
    along the resume's raised cosine (``S_TABLE_BLEND``, ``P_RAMP_IN_STEP``: a
    step of twice the friction rings the actuator's resonance). The first
    time (``|S_TABLE_DIR|`` 1: the other table never learned) the other table
    is the steady one with its mean negated (the friction reversed) and, with
    a reversal model (``I_NREV``, :func:`.reversal_kernel.predict_table`), its
    orders 1..``NRORD`` times the model's ratios (the loop's response to the
    kinematic error the other way round); without one, the same ripple.
    """
    have = s[S_TABLE_DIR]
    if have == 0.0:
        return
    n = pi[I_NGRID]
    back = max(s[S_TABLE_TURN] - signed if have > 0.0 else s[S_TABLE_TURN] + signed, 0.0)
    s[S_TABLE_TURN] = back
    if not back > TWO_PI / n:
        return
    off = off_table(pi)
    oth = off_table_other(pi)
    st = off_table_steady(pi)
    if abs(have) < 1.5 and pi[I_NREV] > 0:  # the other direction never learned: predicted
        predict_table(pf, pi, s, st, oth, have > 0.0)
    elif abs(have) < 1.5:  # (no reversal model: the mirrored mean)
        mean = 0.0
        for j in range(n):
            mean += s[st + j]
        mean /= n
        wmax = pf[P_WMAX]
        for j in range(n):
            s[oth + j] = clamp(s[st + j] - 2.0 * mean, wmax)
    for j in range(n):  # this direction's steady table kept, the other's in use
        s[off + j] = s[oth + j]
        s[oth + j] = s[st + j]
        s[st + j] = s[off + j]
    s[S_TABLE_DIR] = -2.0 if have > 0.0 else 2.0
    s[S_TABLE_TURN] = 0.0
    s[S_TABLE_BLEND] = 1.0
    s[S_TABLE_SETTLE] = 1.0  # nor those until the speed is steady again
    s[S_ENTRY_VALID] = 0.0  # the revolution in progress is not learned


@nb.njit(cache=True, inline="always")
def _steady(speed, prev):
    """True when a revolution at ``speed`` ran at a steady speed: within
    :data:`TABLE_MAX_DSPEED` of the one before (``prev``), in the same direction."""
    return prev * speed > 0.0 and abs(speed - prev) <= TABLE_MAX_DSPEED * abs(prev)


#: table store and DIRW weights: a revolution whose table (weights) is kept as its direction's
#: is within this fraction (or two samples) of the one before, in the same direction (the first
#: revolution of a 0.4 s reversal from 20 rev/s is 3 % slower than the one before it, and has
#: learned the deceleration's torque)
TABLE_KEEP_DSPEED = 0.01


@nb.njit(cache=True, inline="always")
def _kept_steady(s, speed, prev):
    """True when the revolution just completed (at ``speed``) is kept as its direction's:
    the first one (its direction becomes ``S_TABLE_DIR``), then one within
    :data:`TABLE_KEEP_DSPEED` (or two of its samples) of the one before (``prev``)."""
    if s[S_TABLE_DIR] == 0.0:
        s[S_TABLE_DIR] = 1.0 if speed > 0.0 else -1.0
        s[S_TABLE_TURN] = 0.0
        s[S_STEADY_SPEED] = abs(speed)
        return True
    tol = max(TABLE_KEEP_DSPEED, 2.0 / s[S_NSAMP])
    kept = prev * speed > 0.0 and abs(speed - prev) <= tol * abs(prev)
    if kept:
        s[S_STEADY_SPEED] = abs(speed)
    return kept


@nb.njit(cache=True, inline="always")
def _settled(s, speed, prev):
    """After a change of direction: True when the revolution just completed ran at a steady
    speed, :func:`_steady` or its two halves within :data:`TABLE_MAX_DSPEED` of each other
    (``S_HALF_N``: the first revolution at the new speed after the acceleration, which the
    one before it does not match, is learned)."""
    n = s[S_NSAMP]
    half = s[S_HALF_N]
    return _steady(speed, prev) or (half > 0.0
                                    and abs(n - 2.0 * half) <= 0.5 * TABLE_MAX_DSPEED * n)


#: per-direction Fourier weights (``I_DIRW``): motor angle travelled back against the
#: weights' direction that is a change of direction, rad, when the low-passed speed
#: (``S_SPEED_EST``) has changed sign too (a motor ringing against the gear's compliance on
#: the constant-speed bench at 12 rev/s with the stiffness x0.8 travels back by up to 0.27 rad
#: while its low-passed speed stays below -0.37 rev/s)...
DIRW_TURN_RAD = TWO_PI / 64.0
#: ... and without that (no speed estimate): an eighth of a revolution. Until the turn is
#: seen the schedule's slopes fitted on the slowing revolutions act (the sooner the better:
#: 1.03x on the first reversal's criterion at 11.4 rev/s, 1.49x with this bound alone)
DIRW_TURN_LONG_RAD = TWO_PI / 8.0


@nb.njit(**COLD)  # per revolution
def _weights_steady(pi, s, speed, prev):
    """After a revolution's update (``I_DIRW``): ``weights_steady`` <- ``weights`` when the
    revolution was at a steady speed (:func:`_kept_steady`; the first one too;
    ``S_TABLE_DIR`` is set then), as :func:`_table_steady` does for a table."""
    if not _kept_steady(s, speed, prev):
        return
    w = off_weights(pi)
    st = off_weights_steady(pi)
    for k in range(2 * pi[I_NORD]):
        s[st + k] = s[w + k]


@nb.njit(**COLD)  # per revolution
def _weights_mean_steady(pi, s, speed, prev):
    """``dob-afc`` after a complete revolution (``I_DIRW``): ``weights_steady`` <- the
    weights' mean over it (their integral over the angle / its length) when it was at a
    steady speed (:func:`_kept_steady`; the first one too; ``S_TABLE_DIR`` is set then)."""
    if not _kept_steady(s, speed, prev):
        return
    st = off_weights_steady(pi)
    macc = off_weights_mean_acc(pi)
    length = s[S_ACC_LEN]
    for k in range(2 * pi[I_NORD]):
        s[st + k] = s[macc + k] / length


@nb.njit(**HOT)
def _weights_direction(pf, pi, s, signed):
    """One set of Fourier weights per direction of rotation (``I_DIRW``: ``dob-rlc-pc``;
    ``dob-afc``: their mean over a revolution).

    The drive's response to the angle-periodic ripple differs with the
    direction (its phase and the damping's part change sign with the speed): the
    converged weights of the two directions differ (by 17 % at 11.4 rev/s on the
    built-in actuator). As for the tables (:func:`_table_direction`): when the
    motor angle came back :data:`DIRW_TURN_RAD` from the furthest it reached
    along the weights' direction (with the low-passed speed's sign changed, or
    :data:`DIRW_TURN_LONG_RAD`), the other direction's weights come into use
    (the first time: this direction's times the reversal model's ratio per order,
    :func:`.reversal_kernel.predict_weights`; without a model, or for dob-afc, the
    same ones: the same angle-periodic disturbance), this
    direction's last steady ones (``weights_steady``: the revolutions that
    slowed down before the turn learned the deceleration's torque) are kept in
    ``weights_other``, the schedule's slopes restart (fitted across the
    slowing revolutions they would scale the weights through zero speed) and
    the revolution in progress and those until one at a steady speed
    (``S_TABLE_SETTLE``) are not learned; the speed map stays as it is (it
    belongs to one direction and is cleared by its first write in the other).
    """
    have = s[S_TABLE_DIR]
    if have == 0.0:
        return
    back = max(s[S_TABLE_TURN] - signed if have > 0.0 else s[S_TABLE_TURN] + signed, 0.0)
    s[S_TABLE_TURN] = back
    if not (back > DIRW_TURN_LONG_RAD or (back > DIRW_TURN_RAD and s[S_SPEED_EST] * have < 0.0)):
        return
    n2 = 2 * pi[I_NORD]
    w = off_weights(pi)
    oth = off_weights_other(pi)
    st = off_weights_steady(pi)
    if abs(have) < 1.5 and pi[I_NREV] > 0:  # the other direction never learned: predicted
        predict_weights(pf, pi, s, have > 0.0)
    elif abs(have) < 1.5:  # (no reversal model: this one's weights)
        for k in range(n2):
            s[oth + k] = s[st + k]
    if pi[I_CONTINUOUS]:
        # dob-afc: the weights' mean moves from this direction's (its last steady one) to the
        # other's; their motion within the revolution goes on
        for k in range(n2):
            m = s[oth + k]
            s[w + k] += m - s[st + k]
            s[oth + k] = s[st + k]
            s[st + k] = m
        for j in range(pi[I_NORD]):
            bound_pair(pf, s, w + 2 * j)
    else:
        for k in range(n2):  # this direction's steady weights kept, the other's in use
            s[w + k] = s[oth + k]
            s[oth + k] = s[st + k]
            s[st + k] = s[w + k]
    if pi[I_SCHED]:  # the slopes restart (as schedule_update does on a change of sign)
        restart_schedule(pi, s)
        s[S_SCHED_SIGN] = 0.0
    s[S_EST_HAVE] = 0.0  # the online estimate pairs no revolution across the turn
    s[S_TABLE_DIR] = -2.0 if have > 0.0 else 2.0
    s[S_TABLE_TURN] = 0.0
    # nor those until the speed is steady again (dob-afc adapts on: it holds no revolution)
    s[S_TABLE_SETTLE] = 0.0 if pi[I_CONTINUOUS] else 1.0
    s[S_ENTRY_VALID] = 0.0  # the revolution in progress is not learned


@nb.njit(cache=True, inline="always")
def _table_reset_acc(pi, s):
    n = pi[I_NGRID]
    sig = off_table_signal(pi)
    ang = off_table_angle(pi)
    for j in range(n):
        s[sig + j] = 0.0
        s[ang + j] = 0.0


@nb.njit(**HOT)
def _afc_hold(pf, pi, s, d_hat, q):
    """dob-afc on an invalid sample: its weights go on adapting on the DOB's estimate from the
    IMC's prediction of y (the held disturbance: the estimate's mean, without the ripple), at
    the predicted angle, so that their motion within a revolution goes on (frozen, they would
    leave the order's compensation off by that motion when the data returns)."""
    nord, w, _ = _fourier_offsets(pi)
    mo = off_orders(pi)
    g = pf[P_GAIN] * pf[P_DT]
    for j in range(nord):
        m = pf[mo + j]
        gj = g * sup_gain(pi, s, j)
        s[w + 2 * j] += gj * d_hat * math.cos(m * q)
        s[w + 2 * j + 1] += gj * d_hat * math.sin(m * q)
        bound_pair(pf, s, w + 2 * j)


@nb.njit(**COLD)  # once per fault
def _resume_filters(X, ramp):
    """After a fault: the IMC controller's state scaled by the command's scale reached.

    The internal model and the DOB were fed the applied command and the model's
    prediction of y throughout, so they are consistent with the plant; K's
    state times ``ramp`` makes u_fb continue from the applied command, and its
    return to the full command is K's own (resonance-cancelling) step response.
    """
    for i in range(X.shape[1]):
        X[F_K, i] *= ramp


@nb.njit(**ONCE)
def _feedback_update(A, B, C, D, order, X, pf, pi, s, work, y, q, tmp):
    """The guard's update and the IMC's and the DOB's filters of :func:`controller_update`.

    Returns ``valid, gap`` of the guard, the values the filters advanced on
    (``r, y, q``: the last valid ones on an invalid sample) and the DOB
    observer's estimate (0 without it).
    """
    work[W_EVENT] = 0.0
    ramp = s[S_RAMP]
    valid, resumed, gap = guard_update(pf, s, work, y, q)
    # the filters advance on the values the command used (the last valid ones on an invalid
    # sample); an invalid sample is never learned from
    r = work[W_R]
    y = work[W_Y]
    q = work[W_Q]
    dob = pi[I_DOB]
    if unlikely(resumed):
        _resume_filters(X, ramp)
    u_fb = work[W_UIN]  # the feedback part of the applied (limited) command
    bank_update(A, B, C, D, order, X, np.int64(F_K), work[W_E], tmp)
    bank_update(A, B, C, D, order, X, np.int64(F_MODEL), u_fb, tmp)
    if dob == DOB_IN_LOOP:
        bank_update(A, B, C, D, order, X, np.int64(F_QU), work[W_U], tmp)
        bank_update(A, B, C, D, order, X, np.int64(F_QY), y, tmp)
    d_hat = 0.0
    if dob == DOB_OBSERVER:
        d_hat = (bank_output(A, B, C, D, order, X, np.int64(F_QU), u_fb)
                 - bank_output(A, B, C, D, order, X, np.int64(F_QY), y))
        bank_update(A, B, C, D, order, X, np.int64(F_QU), u_fb, tmp)
        bank_update(A, B, C, D, order, X, np.int64(F_QY), y, tmp)
        work[W_DHAT] = d_hat
    return valid, gap, r, y, q, d_hat


@nb.njit(**HOT)
def feedback_update(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp):
    """:func:`controller_update` of a program that learns nothing (``STORE_NONE``): its
    filters only (``learn`` None); returns 0 (no revolution is ever learned)."""
    return controller_update(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp, None, None)


@nb.njit(**HOT)
def controller_update(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp, learn, extras):
    """Advance the controller's filters and learning after :func:`controller_output`.

    The stages run are the program's flags (:mod:`hdtorque.controllers.stages`):
    the DOB, what is learned from, where it is stored, map and schedule.
    Returns 1 when this sample completed a motor revolution and the learning
    was updated, else 0.

    ``learn`` and ``extras`` choose the stages compiled (numba prunes a branch
    that tests a None argument before typing it, so a cold compile skips it):
    ``learn`` None for a program that learns nothing (``STORE_NONE``: the
    guard and the filters only); ``extras`` None for a program with only the
    paper's learning stages (:func:`has_extras` False: ``dob-rlc``), whose
    other stages' branches (tables, continuous adaptation, map, schedule,
    per-direction weights, the online gain estimate) test it first. Any int:
    every stage. The stages left out never run for such a program either way.
    """
    store = pi[I_STORE]
    valid, gap, r, y, q, d_hat = _feedback_update(A, B, C, D, order, X, pf, pi, s, work, y, q,
                                                  tmp)
    if learn is None:
        return 0
    if extras is not None and not valid and pi[I_CONTINUOUS] and store == STORE_FOURIER:
        _afc_hold(pf, pi, s, d_hat, q)
    if store == STORE_NONE or not valid:
        return 0
    if unlikely(s[S_INIT] == 0.0):
        s[S_INIT] = 1.0
        s[S_QPREV] = q
        s[S_CELL] = math.floor(q / TWO_PI)
        return 0
    if extras is None:
        pass
    elif store == STORE_TABLE:
        if s[S_TABLE_BLEND] > 0.0:  # the resume's ramp time
            s[S_TABLE_BLEND] = max(s[S_TABLE_BLEND] - pf[P_RAMP_IN_STEP], 0.0)
        _table_direction(pf, pi, s, q - s[S_QPREV])
    elif pi[I_DIRW]:
        _weights_direction(pf, pi, s, q - s[S_QPREV])
    dq = abs(q - s[S_QPREV])
    dt = pf[P_DT]
    steps = gap + 1.0  # samples since the last valid one
    sig = d_hat if pi[I_SIGNAL] == SIGNAL_DHAT else (r - y if pi[I_SIGNAL] == SIGNAL_ERROR
                                                      else 0.0)
    per_revolution = pi[I_CONTINUOUS] == 0
    if extras is None:
        pass
    elif pi[I_SCHED]:
        schedule_track(pf, s, r, dq, (q - s[S_QPREV]) / steps)
    elif pi[I_NMAP]:
        speed_track(pf, s, (q - s[S_QPREV]) / steps)
    if extras is not None and pi[I_NMAP] and store == STORE_FOURIER and per_revolution:
        _map_follow(pf, pi, s)
    if extras is not None and store == STORE_FOURIER and not per_revolution:
        # Lu and Lin [5]: weights adapted continuously from the signal
        nord, w, _ = _fourier_offsets(pi)
        mo = off_orders(pi)
        acc = off_weight_acc(pi)
        # (not frozen while the filters settle: its weights move within a revolution as part of
        # the compensation, frozen they would be stale; on invalid data see _afc_hold)
        g = pf[P_GAIN] * dt
        fc = _angle_cache(A, pi, tmp)
        cached = _cached_angle(tmp, fc, q)
        for j in range(nord):
            c, sn = _order_cos_sin(pf, mo, j, q, tmp, fc, cached)
            gj = g * sup_gain(pi, s, j)
            s[w + 2 * j] += gj * sig * c
            s[w + 2 * j + 1] += gj * sig * sn
            bound_pair(pf, s, w + 2 * j)
            s[acc + 2 * j] += sig * c * dq  # for the supervisor
            s[acc + 2 * j + 1] += sig * sn * dq
        if pi[I_DIRW]:  # the weights' mean over the revolution, kept per direction
            macc = off_weights_mean_acc(pi)
            for k in range(2 * nord):
                s[macc + k] += s[w + k] * dq
    elif extras is None or store == STORE_FOURIER:
        _fourier_accumulate(pf, pi, s, sig, q, dq, tmp, _angle_cache(A, pi, tmp))
    else:
        _table_accumulate(pi, s, sig, q, dq)
    s[S_ACC_LEN] += dq
    s[S_NSAMP] += steps
    if s[S_HALF_N] == 0.0 and s[S_ACC_LEN] >= math.pi:
        s[S_HALF_N] = s[S_NSAMP]
    signed = q - s[S_QPREV]
    s[S_QPREV] = q
    cell = math.floor(q / TWO_PI)
    if likely(cell == s[S_CELL]):
        return 0
    boundary = cell if cell > s[S_CELL] else cell + 1.0  # the last boundary crossed
    complete = (s[S_ENTRY_VALID] == 1.0 and s[S_ENTRY] != boundary
                and abs(cell - s[S_CELL]) == 1.0)
    event = 0
    if complete:
        speed = math.copysign(s[S_ACC_LEN] / (s[S_NSAMP] * dt), signed)
        s[S_PREV_SPEED] = s[S_LAST_SPEED]
        s[S_LAST_SPEED] = speed
        if extras is not None and store == STORE_FOURIER and per_revolution and (
                s[S_MAP_JUMP] > 1.5):
            _map_jumped(pf, pi, s)
        elif store == STORE_FOURIER and per_revolution and not (
                pi[I_DIRW] and s[S_TABLE_SETTLE] != 0.0 and not _settled(s, speed,
                                                                         s[S_PREV_SPEED])):
            s[S_TABLE_SETTLE] = 0.0
            _fourier_update(pf, pi, s, speed, extras)
            if extras is not None and pi[I_SCHED]:
                schedule_update(pf, pi, s, speed)
            if extras is not None:
                _map_step(pf, pi, s, speed)
            if extras is not None and pi[I_DIRW]:
                _weights_steady(pi, s, speed, s[S_PREV_SPEED])
        elif store == STORE_FOURIER and per_revolution:
            # after a reversal, not learned until the speed is steady again (the DOB's signal
            # holds the acceleration's torque); the weights hold for this speed
            s[S_MAP_SPEED] = abs(speed)
            s[S_MAP_JUMP] = 0.0
        elif extras is None:
            pass
        elif store == STORE_TABLE:
            # the lead looks ahead along the direction of rotation
            lead = pi[I_LEAD] if speed > 0.0 else -pi[I_LEAD]
            prev = s[S_PREV_SPEED]
            # after a reversal, not learned until the speed is steady again (the DOB's signal
            # holds the acceleration's torque, not a function of the angle)
            if s[S_TABLE_SETTLE] == 0.0 or _settled(s, speed, prev):
                s[S_TABLE_SETTLE] = 0.0
                _table_update(pf, pi, s, pf[P_GAIN], lead)
                _table_steady(pi, s, speed, prev)
        else:
            _supervise_continuous(pf, pi, s)
            if pi[I_DIRW]:
                _weights_mean_steady(pi, s, speed, s[S_PREV_SPEED])
        s[S_NUPD] += 1.0
        event = 1
    if store == STORE_FOURIER:
        _fourier_reset_acc(pi, s)
    elif extras is not None and store == STORE_TABLE:
        _table_reset_acc(pi, s)
    s[S_ENTRY] = boundary
    s[S_ENTRY_VALID] = 1.0
    s[S_CELL] = cell
    s[S_ACC_LEN] = 0.0
    s[S_ACC_V] = 0.0
    s[S_ACC_R] = 0.0
    s[S_NSAMP] = 0.0
    s[S_HALF_N] = 0.0
    work[W_EVENT] = float(event)
    return event


# Same flags as hdtorque.sim.core.run_loop, so that step() and the simulator
# compute bit-identical commands.
@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH)
def controller_step(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp):
    """Output then update: the call a hardware loop makes once per sample."""
    # every stage compiled (runtime ints: a literal would compile a specialization of its own)
    u = controller_output(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp, np.int64(1),
                          np.int64(1))
    controller_update(A, B, C, D, order, X, pf, pi, s, work, r, y, q, tmp, np.int64(1),
                      np.int64(1))
    return u


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH)
def controller_run(A, B, C, D, order, X, pf, pi, s, work, r, y, q, u_out, uff_out, tmp):
    """Step over recorded arrays (open loop in y): for replay and tests."""
    for k in range(r.shape[0]):
        u_out[k] = controller_step(A, B, C, D, order, X, pf, pi, s, work, r[k], y[k], q[k], tmp)
        uff_out[k] = work[W_UFF]
