"""Compiled speed and torque schedule of the learned Fourier weights (``dob-rlc-pc``).

The ripple a harmonic drive makes is not one periodic signal: its order-m
component changes with the motor speed (the order's frequency moves along the
compliance and the drive's response) and with the transmitted torque (the
kinematic error modulates the gear ratio, so the torque it transmits). A
revolution's update ``w + K theta`` is the weight that would have cancelled
*that* revolution's ripple, at that revolution's speed and torque; used as it
is for the next revolution, it lags behind a changing operating point.

The schedule makes the weights affine in two features, the speed
``z_v = |v| / V`` and the torque ``z_x = r / T``, about an anchor ``a``:

``w(t) = w + b_v (z_v(t) - a_v) + b_x (z_x(t) - a_x)``

evaluated at every sample with the low-passed measured speed and the known
reference torque, so the compensation follows the operating point within
the revolution. After each revolution:

* the target is the revolution's mean applied weight plus ``K theta``, anchored
  at the revolution's mean features;
* the slopes ``b`` are the recursive least-squares fit (forgetting ``lam``,
  ridge ``eps``) of the targets' changes over the features' changes between
  successive revolutions;
* the live weights become the target, the anchor its features.

At a constant operating point the features do not move, and the update is
the plain phase-compensated ``w <- w + K theta`` of eq. (14) with K of
``phase_compensating_gain``: its convergence analysis holds unchanged.

Layout: the ``sched_*`` blocks of :mod:`hdtorque.controllers.schema`.
"""

import numba as nb

from .._jit import COLD
from .bound_kernel import bound_pair
from .layout import (
    I_NORD,
    P_DT,
    P_SCHED_FORGET,
    P_SCHED_RIDGE,
    P_SCHED_SPEED,
    P_SCHED_TORQUE,
    P_SPEED_ALPHA,
    S_ACC_LEN,
    S_ACC_R,
    S_ACC_V,
    S_ANCHOR_V,
    S_ANCHOR_X,
    S_PREV_X,
    S_PREV_ZV,
    S_R11,
    S_R12,
    S_R22,
    S_SCHED_HAVE,
    S_SCHED_SIGN,
    S_SPEED_EST,
    len_sched_torque_cross,
    off_sched_speed_cross,
    off_sched_speed_slopes,
    off_sched_targets,
    off_sched_torque_cross,
    off_sched_torque_slopes,
    off_weights,
)

__all__ = ["restart_schedule", "schedule_deviation", "schedule_shift_torque", "schedule_track",
           "schedule_update", "slope_offsets", "speed_feature", "speed_track", "torque_feature"]


@nb.njit(cache=True, inline="always")
def slope_offsets(pi):
    """Starts of the speed slopes and of the torque slopes (2M each) in the state array."""
    return off_sched_speed_slopes(pi), off_sched_torque_slopes(pi)


@nb.njit(cache=True, inline="always")
def torque_feature(pf, r):
    """z_x = r / T (0 without a torque feature)."""
    scale = pf[P_SCHED_TORQUE]
    return r / scale if scale > 0.0 else 0.0


@nb.njit(cache=True, inline="always")
def speed_feature(pf, speed):
    """z_v = |speed| / V (0 without a speed feature)."""
    scale = pf[P_SCHED_SPEED]
    return abs(speed) / scale if scale > 0.0 else 0.0


@nb.njit(cache=True, inline="always")
def schedule_deviation(pf, s, r):
    """Features of this sample minus the anchor: (dz_v, dz_x)."""
    return (speed_feature(pf, s[S_SPEED_EST]) - s[S_ANCHOR_V],
            torque_feature(pf, r) - s[S_ANCHOR_X])


@nb.njit(cache=True, inline="always")
def speed_track(pf, s, signed_dq):
    """Per sample: low-pass the motor speed (rad/s) from the angle step ``signed_dq``."""
    s[S_SPEED_EST] += pf[P_SPEED_ALPHA] * (signed_dq / pf[P_DT] - s[S_SPEED_EST])


@nb.njit(cache=True, inline="always")
def schedule_track(pf, s, r, dq, signed_dq):
    """Per sample: low-pass the speed, accumulate the revolution's mean features."""
    speed_track(pf, s, signed_dq)
    s[S_ACC_V] += abs(s[S_SPEED_EST]) * dq
    s[S_ACC_R] += r * dq


@nb.njit(cache=True, inline="always")
def schedule_shift_torque(pi, s, sign):
    """Live weights += sign x torque slopes x the anchor's torque feature.

    With ``sign = -1`` the weights hold for zero torque (as the speed map stores
    them); ``+1`` undoes it.
    """
    sx = off_sched_torque_slopes(pi)
    w = off_weights(pi)
    ax = sign * s[S_ANCHOR_X]
    for k in range(2 * pi[I_NORD]):
        s[w + k] += s[sx + k] * ax


@nb.njit(cache=True, inline="always")
def restart_schedule(pi, s):
    """Every order's schedule slopes and their fit restarted (the whole schedule block, the fit's
    sums): on a change of the direction of rotation, and after a supervisor's reset (slopes
    fitted on the weight changes of a learner that tripped)."""
    so = off_sched_speed_slopes(pi)
    for k in range(off_sched_torque_cross(pi) + len_sched_torque_cross(pi) - so):
        s[so + k] = 0.0
    s[S_SCHED_HAVE] = 0.0
    s[S_R11] = 0.0
    s[S_R12] = 0.0
    s[S_R22] = 0.0


@nb.njit(**COLD)  # per revolution
def schedule_update(pf, pi, s, speed):
    """After ``w += K theta`` of a complete revolution: targets, slopes, new anchor.

    ``speed`` is the revolution's signed mean speed; a reversal restarts the
    slopes (the sine weights change sign with the direction of rotation).
    """
    nord = pi[I_NORD]
    n2 = 2 * nord
    so, sx = slope_offsets(pi)
    tg = off_sched_targets(pi)
    cvo = off_sched_speed_cross(pi)
    cxo = off_sched_torque_cross(pi)
    w = off_weights(pi)
    length = s[S_ACC_LEN]
    zv = speed_feature(pf, s[S_ACC_V] / length)
    zx = torque_feature(pf, s[S_ACC_R] / length)
    sign = 1.0 if speed >= 0.0 else -1.0
    if s[S_SCHED_SIGN] != sign:
        restart_schedule(pi, s)
        s[S_SCHED_SIGN] = sign
    dv0 = zv - s[S_ANCHOR_V]
    dx0 = zx - s[S_ANCHOR_X]
    have = s[S_SCHED_HAVE] > 0.0
    lam = pf[P_SCHED_FORGET]
    dv = zv - s[S_PREV_ZV]
    dx = zx - s[S_PREV_X]
    if have:
        s[S_R11] = lam * s[S_R11] + dv * dv
        s[S_R12] = lam * s[S_R12] + dv * dx
        s[S_R22] = lam * s[S_R22] + dx * dx
    eps = pf[P_SCHED_RIDGE]
    r11 = s[S_R11] + eps
    r12 = s[S_R12]
    r22 = s[S_R22] + eps
    det = r11 * r22 - r12 * r12
    for k in range(n2):
        # the revolution ran with w + b (z(t) - a); its mean weight plus K theta:
        target = s[w + k] + s[so + k] * dv0 + s[sx + k] * dx0
        if have:
            change = target - s[tg + k]
            s[cvo + k] = lam * s[cvo + k] + dv * change
            s[cxo + k] = lam * s[cxo + k] + dx * change
            cv = s[cvo + k]
            cx = s[cxo + k]
            s[so + k] = (r22 * cv - r12 * cx) / det
            s[sx + k] = (r11 * cx - r12 * cv) / det
        s[tg + k] = target
        s[w + k] = target
    for j in range(nord):
        bound_pair(pf, s, w + 2 * j)
        bound_pair(pf, s, so + 2 * j)
        bound_pair(pf, s, sx + 2 * j)
    s[S_ANCHOR_V] = zv
    s[S_ANCHOR_X] = zx
    s[S_PREV_ZV] = zv
    s[S_PREV_X] = zx
    s[S_SCHED_HAVE] = 1.0
