"""Compiled learning supervisor: catches a learner that grows (issue 12, item 3).

It watches each learned order of the Fourier kinds and the whole learned
signal of the table kinds (a *unit*). After every learning update, a unit's
revolution is **bad** when

* its compensation error (the order's |theta| of eq. (12), the DOB's order-m
  content over the revolution; for a table, the rms about its mean of the
  revolution's per-cell signal) grew by more than ``P_SUP_GROWTH`` over the last
  revolution's and exceeds ``P_SUP_FLOOR``, or
* its weights sit at their bound ``max_feedforward_nm``.

``supervisor_revolutions`` (``P_SUP_REVS``) consecutive bad revolutions
trip the unit; so does at once a revolution whose error grew and exceeds
``P_SUP_FAR`` (3) times the reference ``S_SUP_REF``: the rms over every unit
of the first learning update's errors, the disturbance before anything was
learned, taken again when the revolution's mean speed leaves the one it was
taken at by more than ``SUP_REF_DSPEED`` (10 %: the disturbance at another
speed is another; speed-steps from 10 to 30 rev/s tripped converging
learners). A learner that over-inverts (dob-rlc-pc at ``pc_gamma`` 3 or 2.2, or
with the inertias x0.7) grows 2-10x per revolution, its phase turning, and
diverges before three bad revolutions accumulate; converging learners' early
transients stay within 2.2x of it (measured on the constant-speed bench at
5-60 rev/s, the pendulum at 5-59 rev/s, the box's corners at 12 / 30 rev/s and
the demo's runs). A reset also restarts the schedule's slope fit of every
order (``dob-rlc-pc``: slopes fitted on a runaway's weight changes, times the
speed's ripple, feed the other orders: pc_gamma 3 ended +9.3 dB above IMC
with them, 0.0 dB without). Any trip: the first trip halves its learning gain ("halve"), the second
resets its learned feedforward to zero and freezes it ("reset"). Each event
is recorded as (revolution, unit, action) in the ``sup_events`` block; the
revolution is the 1-based index of the learning update.
"""

import math

import numba as nb

from .._jit import COLD
from .layout import (
    I_NMAP,
    I_NORD,
    I_NSUP,
    I_SCHED,
    P_SUP_FAR,
    P_SUP_FLOOR,
    P_SUP_GROWTH,
    P_SUP_JUMP,
    P_SUP_REVS,
    S_LAST_SPEED,
    S_N_EVENTS,
    S_N_TRIPS,
    S_NUPD,
    S_SUP_REF,
    S_SUP_REF_SPEED,
    len_table,
    off_map_weights,
    off_sched_speed_cross,
    off_sched_speed_slopes,
    off_sched_targets,
    off_sched_torque_cross,
    off_sched_torque_slopes,
    off_sup_count,
    off_sup_events,
    off_sup_gain,
    off_sup_prev,
    off_table,
    off_weights,
)
from .schedule_kernel import restart_schedule

__all__ = ["supervise", "sup_gain", "ACTION_HALVE", "ACTION_RESET"]

ACTION_HALVE = 1.0
ACTION_RESET = 2.0

#: The reference is taken again at the first update whose revolution's mean speed differs by
#: more than this fraction from the one it was taken at.
SUP_REF_DSPEED = 0.1


@nb.njit(cache=True, inline="always")
def sup_gain(pi, s, unit):
    """Factor on the learning gain of ``unit`` (1, then 1/2 after a trip, 0 when frozen)."""
    return s[off_sup_gain(pi) + unit]


@nb.njit(cache=True, inline="always")
def _zero_order_extras(pi, s, j):
    """Zero order j's schedule and its map entries."""
    if pi[I_SCHED]:
        for o in (off_sched_speed_slopes(pi), off_sched_torque_slopes(pi),
                  off_sched_targets(pi), off_sched_speed_cross(pi), off_sched_torque_cross(pi)):
            s[o + 2 * j] = 0.0
            s[o + 2 * j + 1] = 0.0
    nw = 2 * pi[I_NORD]
    mo = off_map_weights(pi)
    for b in range(pi[I_NMAP]):
        s[mo + b * nw + 2 * j] = 0.0
        s[mo + b * nw + 2 * j + 1] = 0.0


@nb.njit(**COLD)  # per revolution
def supervise(pf, pi, s, unit, error, at_bound, table, total, extras):
    """One unit after a learning update; returns 0, :data:`ACTION_HALVE` or :data:`ACTION_RESET`.

    ``total`` is the rms over every unit of this update's errors; the first
    update's is the reference ``S_SUP_REF``. ``extras`` None: a program with only
    the paper's stages (no table, schedule or map: their code is pruned, see
    :func:`~hdtorque.controllers.kernels.controller_update`), else any int.
    """
    if pf[P_SUP_REVS] <= 0.0 or unit >= pi[I_NSUP]:
        return 0.0
    ref = s[S_SUP_REF]
    speed = abs(s[S_LAST_SPEED])
    # the first update (or a state from before the reference), or one at another speed: the
    # disturbance there is another (a speed step from 10 to 30 rev/s triples it)
    if not ref > 0.0 or abs(speed - s[S_SUP_REF_SPEED]) > SUP_REF_DSPEED * s[S_SUP_REF_SPEED]:
        ref = total if total < math.inf else 0.0
        s[S_SUP_REF] = ref
        s[S_SUP_REF_SPEED] = speed
    g = off_sup_gain(pi) + unit
    if s[g] == 0.0:
        return 0.0
    p = off_sup_prev(pi) + unit
    c = off_sup_count(pi) + unit
    prev = s[p]
    grew = prev > 0.0 and error > pf[P_SUP_FLOOR] and error > prev * (1.0 + pf[P_SUP_GROWTH])
    s[p] = error
    if grew or at_bound:
        s[c] += 1.0
    else:
        s[c] = 0.0
    if grew and pf[P_SUP_JUMP] > 0.0 and error > prev * pf[P_SUP_JUMP]:
        s[c] = max(s[c], pf[P_SUP_REVS])  # a learner that runs away trips at once
    if grew and pf[P_SUP_FAR] > 0.0 and ref > 0.0 and error > pf[P_SUP_FAR] * ref:
        s[c] = max(s[c], pf[P_SUP_REVS])  # far beyond the disturbance it started from
    if s[c] < pf[P_SUP_REVS]:
        return 0.0
    s[c] = 0.0
    if s[g] == 1.0:
        s[g] = 0.5
        action = ACTION_HALVE
    else:
        s[g] = 0.0
        action = ACTION_RESET
        if extras is not None and table:
            t = off_table(pi)
            for k in range(len_table(pi)):
                s[t + k] = 0.0
        else:  # the unit's (cos, sin) weights, its schedule and its map entries
            w = off_weights(pi)
            s[w + 2 * unit] = 0.0
            s[w + 2 * unit + 1] = 0.0
            if extras is not None:
                _zero_order_extras(pi, s, unit)
        if extras is not None and pi[I_SCHED]:
            restart_schedule(pi, s)
    s[S_N_TRIPS] += 1.0
    n = int(s[S_N_EVENTS])
    if n < 2 * pi[I_NSUP]:
        e = off_sup_events(pi) + 3 * n
        s[e] = s[S_NUPD] + 1.0
        s[e + 1] = -1.0 if table else float(unit)
        s[e + 2] = action
        s[S_N_EVENTS] = n + 1.0
    return action
