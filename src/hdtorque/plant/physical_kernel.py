"""Compiled dynamics of the physical harmonic-drive actuator (load-side quantities).

State x = [tau_m, dtau_m, theta_m, omega_m, theta_L, omega_L] with
theta_m = q_m / N. Equations::

    tau_m'' = w_e^2 (u - tau_m) - 2 z_e w_e tau_m'                  drive electronics
    delta   = theta_m + theta_ke(q_m) - theta_L                         twist
    tau_s   = f(delta) + c delta'                                       transmitted torque
    J_m omega_m' = tau_m - (1 + d theta_ke/d theta_m) tau_s
                   - b_m omega_m - tau_c sigma(omega_m / w_s)
    J_L omega_L' = tau_s + G sin(theta_L)                              pendulum
    omega_L' = a(k)                                  clamped or driven by the dynamometer

sigma(v) = v / sqrt(1 + v^2) smooths Coulomb friction through zero (as tanh
does, at a fraction of the cost). f is the piecewise-linear stiffening of the
gear in series with the sensor; theta_ke(q_m) = sum_i a_i sin(m_i q_m + phi_i)
is the kinematic error. The pendulum's angle is measured from its upper
position, so that a sensed torque r = -G sin(q_m/N) holds the load at constant speed (section 3.3).
The dynamometer's acceleration a(k) is 0 (a constant speed) unless the
parameters carry a speed schedule (:mod:`hdtorque.plant.speed_steps`): then it
is the schedule's acceleration at sample k, constant within the sample.
"""

import math

import numba as nb
import numpy as np

from .._branch import likely, unlikely
from .._jit import HOT, NONNEG
from .._simd import add2, add4, load2, mul2, mul4, mul_add4, store4, sub2, swap2
from .layout import (
    EXP_BA,
    EXP_BAND,
    EXP_BU,
    EXP_E,
    EXP_HISTORY,
    EXP_SLIDING,
    EXP_STRIDE,
    EXP_W,
    N_PP_FIXED,
    N_XS,
    PP_2ZW,
    PP_BM,
    PP_C,
    PP_CLAMP,
    PP_D1,
    PP_D2,
    PP_EXP,
    PP_EXP_H,
    PP_G,
    PP_GEAR,
    PP_INV_JL,
    PP_INV_JM,
    PP_INV_WS,
    PP_JL,
    PP_K1,
    PP_K2,
    PP_K3,
    PP_KE_INTEGER,
    PP_KE_MMAX,
    PP_KE_TRIG,
    PP_NKE,
    PP_NSEG,
    PP_NSUB,
    PP_SEG,
    PP_T1,
    PP_T2,
    PP_TC,
    PP_WE2,
    X_CQ,
    X_DGEAR,
    X_HGL,
    X_HGM,
    X_HN,
    X_HSEG,
    X_LA,
    X_MEASURED,
    X_QA,
    X_QSC,
    X_SAMPLE,
    X_SQ,
    X_THL,
    X_THM,
    X_TM,
    X_TS,
    X_WL,
    X_WM,
)

__all__ = ["INV_FACTORIAL", "sincos_near", "sincos_anchored", "spring_torque", "kinematic_error",
           "kinematic_error_sc", "load_acceleration",
           "transmitted_torque_sc", "physical_derivative_sc", "transmitted_torque",
           "physical_measure", "physical_measure_cached", "physical_motion", "physical_advance",
           "physical_derivative"]


@nb.njit(**HOT)
def spring_torque(pp, delta):
    """Piecewise-linear series stiffness f(delta), Nm (odd in delta)."""
    a = abs(delta)
    if a <= pp[PP_D1]:
        f = pp[PP_K1] * a
    elif a <= pp[PP_D2]:
        f = pp[PP_T1] + pp[PP_K2] * (a - pp[PP_D1])
    else:
        f = pp[PP_T2] + pp[PP_K3] * (a - pp[PP_D2])
    return f if delta >= 0.0 else -f


#: 1 / n!, n = 0..16, for the series of sin and cos (products: without fast-math a division
#: by a constant stays a division, 14 cycles on the divider where a product takes one); a
#: global tuple, so numba folds ``INV_FACTORIAL[n]`` into a constant
INV_FACTORIAL = tuple(1.0 / math.factorial(n) for n in range(17))
_F = INV_FACTORIAL


@nb.njit(cache=True, inline="always")
def _rotated(sc0, d):
    """(sin, cos) of x0 + d from the pair ``sc0`` = (sin x0, cos x0), |d| < 0.05 rad.

    sin d and cos d by their series to d^7 and d^8 (the first term left out is below
    5e-18: exact to rounding), both series' Horner steps on one pair each
    (:mod:`.._simd`), then the rotation ``(s0 cd + c0 sd, c0 cd + s0 (-sd))``: lane by lane
    the products and sums of ``d (1 - d2 (F3 - d2 (F5 - d2 F7)))``,
    ``1 - d2 (0.5 - d2 (F4 - d2 (F6 - d2 F8)))`` and ``s0 cd + c0 sd, c0 cd - s0 sd``, so
    their bits.
    """
    d2 = d * d
    dd = (d2, d2)
    v = sub2(_SERIES_TOP, mul2(dd, _SERIES_END))  # (F5 - d2 F7, F6 - d2 F8)
    v = sub2(_SERIES_MID, mul2(dd, v))  # (F3 - d2 (.), F4 - d2 (.))
    v = sub2(_SERIES_LOW, mul2(dd, v))  # (1 - d2 (.), 0.5 - d2 (.))
    sd = d * v[0]
    cd = 1.0 - d2 * v[1]
    return add2(mul2(sc0, (cd, cd)), mul2(swap2(sc0), (sd, -sd)))


#: constant pairs of :func:`_rotated` (lane 0 the sine's series, lane 1 the cosine's)
_SERIES_END = (_F[7], _F[8])
_SERIES_TOP = (_F[5], _F[6])
_SERIES_MID = (_F[3], _F[4])
_SERIES_LOW = (1.0, 0.5)


# sincos_near and sincos_anchored are HOT (typed once, inlined by LLVM), not numba-inlined (each
# of their call sites was typed anew); the anchor's index is passed as np.int64: a literal int
# argument would compile a specialization per index
@nb.njit(**HOT)
def sincos_near(x, x0, s0, c0):
    """sin(x), cos(x) from sin(x0), cos(x0) by rotation when x is near x0.

    For |x - x0| < 0.05 rad the 7th-order series of the rotation is exact to
    rounding; farther away it calls sin and cos.
    """
    d = x - x0
    if likely(abs(d) < 0.05):
        return _rotated((s0, c0), d)
    return math.sin(x), math.cos(x)


@nb.njit(**HOT)
def sincos_anchored(x, a, i):
    """sin(x), cos(x) rotated from the anchor ``a[i:i+3] = (x0, sin x0, cos x0)``.

    Within 0.05 rad of the anchor the rotation of :func:`sincos_near` (exact to
    rounding: every value is one rotation from libm's sin and cos, so errors do
    not accumulate); farther away (or with no anchor yet: NaN or zeros) sin and
    cos are called and become the new anchor. An angle that moves by less than 0.05 rad per call
    calls them once every 0.05 rad.
    """
    d = x - a[i]
    c0 = a[i + 2]
    if likely(abs(d) < 0.05 and c0 != 0.0):  # cos of a double is never 0: a zeroed anchor is none
        return _rotated(load2(a, (i + 1) & NONNEG), d)
    s = math.sin(x)
    c = math.cos(x)
    a[i] = x
    a[i + 1] = s
    a[i + 2] = c
    return s, c


@nb.njit(**HOT)
def kinematic_error(pp, q):
    """Kinematic error theta_ke(q_m) (rad, load side) and d theta_ke / d q_m."""
    return kinematic_error_sc(pp, q, math.sin(q), math.cos(q))


@nb.njit(**HOT)
def kinematic_error_sc(pp, q, s1, c1):
    """:func:`kinematic_error` given sin(q_m) and cos(q_m).

    Integer orders use the angle-addition recurrence from that one pair: up to
    order ``KE_DENSE_MAX`` over the dense table (order by order, no branch),
    beyond it harmonic by harmonic.
    """
    n = int(pp[PP_NKE])
    e = 0.0
    de = 0.0
    mmax = int(pp[PP_KE_MMAX])
    if mmax >= 0 and n > 0:  # (no harmonic: no kinematic error, whatever the table holds)
        o = N_PP_FIXED + 3 * n
        # order 0 (sin 0 = 0, cos 0 = 1: its terms without the products), then from m = 1; the
        # pair (e, de) and the pair (sin m q, cos m q) in one register each (:mod:`.._simd`):
        #   e  += sin(mq) a cos(phi)   + cos(mq) a sin(phi)         (a sin(m q + phi))
        #   de += cos(mq) a m cos(phi) + sin(mq) (-a m sin(phi))    (its m-fold derivative)
        # (a sum with a negated product is the difference, bit for bit)
        acc = (pp[o + 2], pp[o + 1])
        o += 4
        sc = (s1, c1)  # (sin m q, cos m q)
        c11 = (c1, c1)
        rot = (s1, -s1)
        for _ in range(mmax):
            t = o & NONNEG  # (no negative-index code on the two reads)
            acc = add2(acc, add2(mul2(sc, load2(pp, t)), mul2(swap2(sc), load2(pp, t + 2))))
            # sin((m+1) q) = sin(mq) c1 + cos(mq) s1, cos((m+1) q) = cos(mq) c1 - sin(mq) s1
            sc = add2(mul2(sc, c11), mul2(swap2(sc), rot))
            o += 4
        return acc[0], acc[1]
    if pp[PP_KE_INTEGER] > 0.5:
        sk, ck = 0.0, 1.0
        m = 0
        for i in range(n):
            o = N_PP_FIXED + 3 * i
            target = int(pp[o])
            while m < target:
                sk, ck = sk * c1 + ck * s1, ck * c1 - sk * s1
                m += 1
            # sin(m q + phi) = sin(mq) cos(phi) + cos(mq) sin(phi)
            cp = pp[PP_KE_TRIG + 2 * i]
            sp = pp[PP_KE_TRIG + 2 * i + 1]
            e += pp[o + 1] * (sk * cp + ck * sp)
            de += pp[o + 1] * pp[o] * (ck * cp - sk * sp)
        return e, de
    for i in range(n):
        o = N_PP_FIXED + 3 * i
        arg = pp[o] * q + pp[o + 2]
        e += pp[o + 1] * math.sin(arg)
        de += pp[o + 1] * pp[o] * math.cos(arg)
    return e, de


@nb.njit(**HOT)
def transmitted_torque(pp, tm, wm, thl, wl, thm):
    """Torque through the gear and sensor, Nm, and the reaction factor on the motor."""
    q = pp[PP_GEAR] * thm
    return transmitted_torque_sc(pp, wm, thl, wl, thm, math.sin(q), math.cos(q))


@nb.njit(**HOT)
def transmitted_torque_sc(pp, wm, thl, wl, thm, sq, cq):
    """:func:`transmitted_torque` given sin(q_m) and cos(q_m)."""
    q = pp[PP_GEAR] * thm
    e, de = kinematic_error_sc(pp, q, sq, cq)
    dgear = 1.0 + pp[PP_GEAR] * de
    delta = thm + e - thl
    ddelta = dgear * wm - wl
    return spring_torque(pp, delta) + pp[PP_C] * ddelta, dgear


@nb.njit(**HOT)
def physical_measure(pp, x):
    """Transmitted torque the sensor sees, Nm."""
    ts, _ = transmitted_torque(pp, x[X_TM], x[X_WM], x[X_THL], x[X_WL], x[X_THM])
    return ts


@nb.njit(cache=True, inline="always")
def physical_measure_cached(pp, x):
    """:func:`physical_measure` of a program state, keeping sin and cos of q_m for the step.

    ``x`` is a plant program's state (``N_XS`` long): ``x[X_SQ], x[X_CQ]`` are
    set to sin(q_m), cos(q_m) at ``x[X_QSC] = theta_m`` (rotated from the anchor
    ``x[X_QA]``, :func:`sincos_anchored`) and ``x[X_TS], x[X_DGEAR]`` to the
    transmitted torque and reaction factor, which the first RK4 stage of
    :func:`physical_advance` reuses (the same values it would compute).
    """
    thm = x[X_THM]
    q = pp[PP_GEAR] * thm
    sq, cq = sincos_anchored(q, x, np.int64(X_QA))
    x[X_SQ] = sq
    x[X_CQ] = cq
    x[X_QSC] = thm
    ts, dgear = transmitted_torque_sc(pp, x[X_WM], x[X_THL], x[X_WL], thm, sq, cq)
    x[X_TS] = ts
    x[X_DGEAR] = dgear
    x[X_MEASURED] = 1.0
    return ts


@nb.njit(cache=True, inline="always")
def physical_motion(pp, x):
    """Motor angle q_m (rad), motor speed (rad/s, motor side) and load speed (rad/s)."""
    n = pp[PP_GEAR]
    return n * x[X_THM], n * x[X_WM], x[X_WL]


@nb.njit(**HOT)
def physical_derivative(pp, u, tm, dtm, thm, wm, thl, wl):
    """Right-hand side of the actuator's equations (see the module notes)."""
    q = pp[PP_GEAR] * thm
    return physical_derivative_sc(pp, u, tm, dtm, thm, wm, thl, wl, math.sin(q), math.cos(q),
                                  math.sin(thl), 0.0)


@nb.njit(**HOT)
def physical_derivative_sc(pp, u, tm, dtm, thm, wm, thl, wl, sq, cq, sl, acc):
    """:func:`physical_derivative` given sin(q_m), cos(q_m), sin(theta_L) and the
    dynamometer's load acceleration ``acc`` (rad/s^2; used when the load is imposed)."""
    ts, dgear = transmitted_torque_sc(pp, wm, thl, wl, thm, sq, cq)
    return _derivative_ts(pp, u, tm, dtm, wm, wl, ts, dgear, sl, acc)


@nb.njit(**HOT)
def _derivative_ts(pp, u, tm, dtm, wm, wl, ts, dgear, sl, acc):
    """:func:`physical_derivative` given the transmitted torque and reaction factor."""
    ddtm = pp[PP_WE2] * (u - tm) - pp[PP_2ZW] * dtm
    v = wm * pp[PP_INV_WS]
    fric = pp[PP_BM] * wm + pp[PP_TC] * v / math.sqrt(1.0 + v * v)
    dwm = (tm - dgear * ts - fric) * pp[PP_INV_JM]
    if pp[PP_CLAMP] > 0.5:  # load held (clamped) or driven by the dynamometer
        dwl = acc
        dthl = wl
    else:
        dwl = (ts + pp[PP_G] * sl) * pp[PP_INV_JL]
        dthl = wl
    return dtm, ddtm, wm, dwm, dthl, dwl


@nb.njit(cache=True, inline="always")
def load_acceleration(pp, x):
    """The dynamometer's load acceleration over this sample, rad/s^2 (0 without a schedule).

    ``PP_NSEG`` triples (end sample, mean acceleration, shape) from ``PP_SEG``,
    each segment starting where the one before ended; shape 0 holds the
    acceleration constant, shape 1 makes it the raised cosine
    ``2 a sin^2(pi (k - start + 1/2) / n)`` over the segment's n samples (same
    mean, no step in it); after the last segment, 0. The sample count is
    ``x[X_SAMPLE]``.
    """
    n = int(pp[PP_NSEG])
    if likely(n == 0 or x.shape[0] <= X_SAMPLE):
        return 0.0
    o = int(pp[PP_SEG])
    k = x[X_SAMPLE]
    start = 0.0
    for i in range(n):
        end = pp[o + 3 * i]
        if k < end:
            a = pp[o + 3 * i + 1]
            if pp[o + 3 * i + 2] > 0.5:
                sn = math.sin(math.pi * (k - start + 0.5) / (end - start))
                return 2.0 * a * sn * sn
            return a
        start = end
    return 0.0


@nb.njit(cache=True, inline="always")
def physical_advance(pp, x, u, r, dt, ideal):
    """Advance the state over one sample with the command ``u`` held (zero-order hold).

    ``PP_NSUB`` steps of ``dt / PP_NSUB``: exponential Adams-Bashforth steps
    (:func:`_exponential_step`) when the parameters carry the exponential
    integrator's tables for that step and ``x`` is a program state (RK4 while
    its history fills and near the spring's breakpoints); classical RK4 steps
    otherwise (a bare 6-state ``x`` too).

    With ``ideal`` the output torque is imposed equal to ``r`` on a rigid
    transmission (theta_L = q_m / N): the check of the pendulum's signs.
    """
    nsub = int(pp[PP_NSUB])
    h = dt / nsub
    if unlikely(ideal):
        for _ in range(nsub):
            th, w = x[X_THL], x[X_WL]
            jl = pp[PP_JL]
            g = pp[PP_G]
            k1t, k1w = w, (r + g * math.sin(th)) / jl
            k2t, k2w = w + 0.5 * h * k1w, (r + g * math.sin(th + 0.5 * h * k1t)) / jl
            k3t, k3w = w + 0.5 * h * k2w, (r + g * math.sin(th + 0.5 * h * k2t)) / jl
            k4t, k4w = w + h * k3w, (r + g * math.sin(th + h * k3t)) / jl
            x[X_THL] = th + h / 6.0 * (k1t + 2 * k2t + 2 * k3t + k4t)
            x[X_WL] = w + h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w)
            x[X_THM] = x[X_THL]
            x[X_WM] = x[X_WL]
        if x.shape[0] >= N_XS:
            x[X_MEASURED] = 0.0
        return
    n = pp[PP_GEAR]
    program = x.shape[0] >= N_XS  # a program state: caches and anchors (else a bare state)
    measured = program and x[X_MEASURED] == 1.0 and x[X_QSC] == x[X_THM]
    acc = load_acceleration(pp, x)
    # the exponential integrator: a program state and tables built for this step
    exponential = program and pp[PP_EXP] > 0.0 and pp[PP_EXP_H] == h
    if program:
        x[X_SAMPLE] += 1.0
    for sub in range(nsub):
        x2, x3, x4, x5 = x[2], x[3], x[4], x[5]
        q0 = n * x2
        if unlikely(not program):
            s0, c0 = math.sin(q0), math.cos(q0)
            sl0, cl0 = math.sin(x4), math.cos(x4)
        else:
            if measured and sub == 0:  # computed by the sensor read
                s0, c0 = x[X_SQ], x[X_CQ]
            else:
                s0, c0 = sincos_anchored(q0, x, np.int64(X_QA))
            sl0, cl0 = sincos_anchored(x4, x, np.int64(X_LA))
        if measured and sub == 0:  # the sensor read's torque at this very state
            ts, dgear = x[X_TS], x[X_DGEAR]
        else:
            ts, dgear = transmitted_torque_sc(pp, x3, x4, x5, x2, s0, c0)
        if likely(exponential and _exponential_step(pp, x, u, acc, h, ts, dgear, sl0)):
            continue
        _rk4_step(pp, x, u, h, acc, ts, dgear, q0, s0, c0, sl0, cl0)
    if program:
        x[X_MEASURED] = 0.0


@nb.njit(**HOT)
def _rk4_step(pp, x, u, h, acc, ts, dgear, q0, s0, c0, sl0, cl0):
    """One classical RK4 step of length ``h`` from ``x`` (its first stage's transmitted
    torque, reaction factor and sines given)."""
    n = pp[PP_GEAR]
    x0, x1, x2, x3, x4, x5 = x[0], x[1], x[2], x[3], x[4], x[5]
    k0, k1, k2, k3, k4, k5 = _derivative_ts(pp, u, x0, x1, x3, x5, ts, dgear, sl0, acc)
    # stages 2-4 in one loop (one copy of the right-hand side to compile): the stage
    # input x + f k and the sum k1 + 2 k2 + 2 k3 + k4 in the order written out by hand
    t0, t1, t2, t3, t4, t5 = k0, k1, k2, k3, k4, k5
    for stage in range(3):
        f = 0.5 * h if stage < 2 else h
        y2, y4 = x2 + f * k2, x4 + f * k4
        sq, cq = sincos_near(n * y2, q0, s0, c0)
        sl, _ = sincos_near(y4, x4, sl0, cl0)
        k0, k1, k2, k3, k4, k5 = physical_derivative_sc(
            pp, u, x0 + f * k0, x1 + f * k1, y2, x3 + f * k3, y4, x5 + f * k5, sq, cq, sl,
            acc)
        if stage < 2:
            t0, t1, t2, t3, t4, t5 = (t0 + 2 * k0, t1 + 2 * k1, t2 + 2 * k2, t3 + 2 * k3,
                                      t4 + 2 * k4, t5 + 2 * k5)
        else:
            t0, t1, t2, t3, t4, t5 = t0 + k0, t1 + k1, t2 + k2, t3 + k3, t4 + k4, t5 + k5
    s = h / 6.0
    x[0] = x0 + s * t0
    x[1] = x1 + s * t1
    x[2] = x2 + s * t2
    x[3] = x3 + s * t3
    x[4] = x4 + s * t4
    x[5] = x5 + s * t5


@nb.njit(**HOT)
def _mechanics_rows(pp, o, x0, x1, x2, x3, x4, x5, u, acc, gm, gl, m1, m2, m3, m4, l1, l2,
                    l3, l4):
    """Components 2 to 5 (the mechanics) of the next state from the segment's tables at ``o``,
    as one four-lane vector (:mod:`hdtorque._simd`; each lane rounds as the scalar sums
    ``(e^{hA} x) + (W g history) + (W_0 g_m + W_0 g_L) + (b u + e a)`` would): the terms
    known at the step's start first, those of the current accelerations ``gm, gl`` and of the
    command (which wait for the sensor read and the controller) last."""
    e = o + EXP_E + 2  # e^{hA} by columns: rows 2..5 of column j at e + 6 j
    w = o + EXP_W + 2
    ex = mul_add4(mul_add4(mul_add4(mul_add4(mul_add4(mul4(
        pp, e, x0), pp, e + 6, x1), pp, e + 12, x2), pp, e + 18, x3), pp, e + 24, x4),
        pp, e + 30, x5)
    hist = mul_add4(mul_add4(mul_add4(mul_add4(mul_add4(mul_add4(mul_add4(mul4(
        pp, w + 12, m1), pp, w + 18, l1), pp, w + 24, m2), pp, w + 30, l2), pp, w + 36, m3),
        pp, w + 42, l3), pp, w + 48, m4), pp, w + 54, l4)
    now = mul_add4(mul4(pp, w, gm), pp, w + 6, gl)
    drive = mul_add4(mul4(pp, o + EXP_BU + 2, u), pp, o + EXP_BA + 2, acc)
    return add4(add4(add4(ex, hist), now), drive)


@nb.njit(**HOT)
def _segment(pp, f):
    """Stiffness segment (0, 1, 2) of the spring's torque ``f`` (Nm)."""
    a = abs(f)
    return 0 if a <= pp[PP_T1] else (1 if a <= pp[PP_T2] else 2)


@nb.njit(**HOT)
def _exponential_step(pp, x, u, acc, h, ts, dgear, sl):
    """One exponential Adams-Bashforth step (:mod:`hdtorque.plant.exponential`, order
    ``EXP_ORDER`` = 5: four points of history) of a program state; False (the state left as
    it is, the history extended) when the caller must take an RK4 step instead.

    The split's stiffness segment is the spring's at the step before (``x[X_HSEG]``: known at
    the step's start, so that the linear part's products start before the sensor read ends).
    A polynomial through the kink of the spring would be wrong for several steps, so near a
    breakpoint the steps are RK4 (one-step, as accurate as RK4 is there): while the spring's
    torque is within what it moves by in two steps (and ``EXP_BAND``) of a breakpoint, and,
    when the spring has changed segment, the ``EXP_HISTORY`` steps after, while the history
    restarts in the new split from the current point (moved to it: g' = g + (A_s - A_s') x).
    Likewise while the motor turns slower than ``EXP_SLIDING`` times the Coulomb smoothing
    speed, where Coulomb friction's steep sigmoid is the kink (a clamped load).
    Every input is read before the first store (the tables and the state are one memory to
    the compiler).
    """
    x0, x1, x2, x3, x4, x5 = x[0], x[1], x[2], x[3], x[4], x[5]
    m1, m2, m3, m4 = x[X_HGM], x[X_HGM + 1], x[X_HGM + 2], x[X_HGM + 3]
    l1, l2, l3, l4 = x[X_HGL], x[X_HGL + 1], x[X_HGL + 2], x[X_HGL + 3]
    seg = int(x[X_HSEG])
    k = pp[PP_K1 + seg]
    d = x2 - x4
    tlin = k * d + pp[PP_C] * (x3 - x5)
    v = x3 * pp[PP_INV_WS]
    gm = (tlin - pp[PP_TC] * v / math.sqrt(1.0 + v * v) - dgear * ts) * pp[PP_INV_JM]
    clamped = pp[PP_CLAMP] > 0.5
    gl = 0.0 if clamped else (pp[PP_G] * sl - tlin + ts) * pp[PP_INV_JL]
    rate = dgear * x3 - x5  # the twist's rate
    fs = ts - pp[PP_C] * rate  # the spring's torque f(delta)
    new = _segment(pp, fs)
    a = abs(fs)
    band = 2.0 * h * abs(k * rate) + EXP_BAND  # what f moves by in two steps, and a margin
    sliding = abs(v) < EXP_SLIDING and pp[PP_TC] > 0.0
    ready = (x[X_HN] >= EXP_HISTORY and new == seg and not sliding
             and abs(a - pp[PP_T1]) > band and abs(a - pp[PP_T2]) > band)
    if likely(ready):
        o = (int(pp[PP_EXP]) + seg * EXP_STRIDE) & NONNEG  # (no negative-index code per read)
        # the drive electronics: decoupled, no nonlinear term
        r0 = pp[o] * x0 + pp[o + 6] * x1 + pp[o + EXP_BU] * u  # (e^{hA} by columns)
        r1 = pp[o + 1] * x0 + pp[o + 7] * x1 + pp[o + EXP_BU + 1] * u
        mech = _mechanics_rows(pp, o, x0, x1, x2, x3, x4, x5, u, acc, gm, gl, m1, m2, m3, m4,
                               l1, l2, l3, l4)
        x[0] = r0
        x[1] = r1
        store4(x, np.int64(2), mech)
    elif new != seg:  # the history restarts from this point, in the new split
        dk = pp[PP_K1 + new] - k
        gm += dk * d * pp[PP_INV_JM]
        if not clamped:
            gl -= dk * d * pp[PP_INV_JL]
        x[X_HSEG] = new
        x[X_HN] = 1.0
    else:
        x[X_HN] += 1.0
    # the history, the most recent first
    x[X_HGM], x[X_HGM + 1], x[X_HGM + 2], x[X_HGM + 3] = gm, m1, m2, m3
    x[X_HGL], x[X_HGL + 1], x[X_HGL + 2], x[X_HGL + 3] = gl, l1, l2, l3
    return ready
