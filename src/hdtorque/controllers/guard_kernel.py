"""Compiled sample guard: what the controller accepts as a measurement, faults, the limit.

One rule set for every kind (issue 12, items 1-2). A sample (r, y, q_m) is
**invalid** when

* r, y or q_m is not finite (or |q_m| >= 1e12 rad, where a double no longer
  resolves one sample's motion);
* |y| > ``max_measurement_nm`` (``P_MAX_Y``);
* q_m moved more than physically possible since the last valid sample:
  ``(gap + 1) x max_speed x dt x 2 pi x 1.5`` (``P_MAX_DQ`` per sample);
* y stayed bit-identical for ``stuck_ms`` (``P_STUCK_N`` samples) while the
  command changed (by more than ``P_STUCK_DU``).

An invalid sample is fed to no filter and no learner. The command is computed
from the last valid values: the reference, the disturbance estimate
d = y - y_model of the IMC (held; the measurement the filters then see is the
internal model's prediction y_model + d, so the internal model, which is
driven by the command actually applied, and the DOB stay consistent with the
plant) and the angle predicted at the last valid speed (the learned
feedforward keeps its phase). No revolution is learned from that contains an
invalid sample or one of the ``4 x fault_ms`` after it (the filters'
transient). A learner that adapts every sample (``dob-afc``) goes on adapting
on an invalid sample, on the DOB's estimate from the prediction y_m + d (the
held disturbance: the estimate's mean, without the invalid value and without
the ripple) at the predicted angle: its weights circle by about +-2 Nm within a
revolution in steady state (driven by that mean), and frozen for 10 ms they
left the order's compensation off by as much (1.56-1.70x the pre-fault rms in
the second revolution after the fault; going on, 1.00-1.09x, measured in
tests/controllers/test_fault_injection.py). A stuck y is adapted on until it
is detected (``stuck_ms``): its estimate holds the same mean.
After ``fault_ms`` of consecutive invalid samples the controller is in
**fault**: the command ramps to zero within 10 ms. The first valid sample ends
the fault, bumplessly: the IMC controller's state is scaled by the command's
scale reached, so u_fb continues from the command applied and returns to the
full command through K's own step response (which cancels the actuator's
resonance instead of exciting it, as a ramp would); the learned feedforward
ramps back in along a raised cosine over two periods of P_n's least-damped
pole pair (:func:`~.program.resume_ramp_s`: 61.6 ms on the built-in actuator's
32.5 Hz pair, where the ramp's spectrum has a zero); the learned weights are
kept, and no revolution is learned from until the ramp is done and
``SETTLE_S`` more have passed (``P_SETTLE_N``). Throughout the fault and the
ramp back in, the internal model is driven by the applied command less the
learned feedforward at full scale (:func:`guard_command`): the feedforward
missing is then the IMC's own command, not a disturbance it answers through
the plant's lightly damped poles (measured: the second revolution after a fault
of a converged dob-rlc-memory, 4.2-6.8x its pre-fault rms before, 2.3-2.6x).

A q_m offset that lasts (``P_REHOME_N`` samples moving consistently among
themselves, e.g. an encoder re-homed by a whole number of turns) is taken as
the new angle: the revolution counting re-anchors on it, the weights are kept.
A reference beyond ``max_measurement_nm`` is clipped to it (no measurement can
show it tracked).

The command is limited to +-``max_command_nm`` (``P_MAX_U``); the internal
model and the DOB are driven by the part of the *applied* command that is
feedback (``W_UIN``), so nothing winds up.
"""

import math

import numba as nb

from .._branch import likely, unlikely
from .._jit import ONCE
from .bound_kernel import clamp
from .layout import (
    P_FAULT_N,
    P_MAX_DQ,
    P_MAX_U,
    P_MAX_Y,
    P_RAMP_IN_STEP,
    P_RAMP_STEP,
    P_REHOME_N,
    P_SETTLE_N,
    P_STUCK_DU,
    P_STUCK_N,
    S_ENTRY_VALID,
    S_FAULT,
    S_GAP,
    S_HAVE_VALID,
    S_HOLD_D,
    S_INIT,
    S_INVALID,
    S_LIMITED,
    S_N_FAULTS,
    S_N_INVALID,
    S_N_LIMITED,
    S_N_REHOMED,
    S_Q_RAW,
    S_RAMP,
    S_REHOME_N,
    S_SETTLE,
    S_STUCK_N,
    S_STUCK_UHI,
    S_STUCK_ULO,
    S_VALID_DQ,
    S_VALID_Q,
    S_VALID_R,
    S_VALID_Y,
    S_Y_RAW,
    W_Q,
    W_R,
    W_U,
    W_UFF,
    W_UIN,
    W_URAW,
    W_VALID,
    W_Y,
    W_YM,
)

__all__ = ["guard_inputs", "guard_command", "guard_update", "resume_shape", "Q_LIMIT", "VALID",
           "REHOMED"]

#: |q_m| at and beyond which an angle is refused, rad.
Q_LIMIT = 1e12
#: ``W_VALID`` of a valid sample, and of a valid sample that re-anchors the angle.
VALID = 1.0
REHOMED = 2.0


@nb.njit(**ONCE)
def guard_inputs(pf, s, work, r, y, q):
    """Classify the sample and choose the values the controller uses (no state change).

    Writes ``W_VALID`` (0, :data:`VALID` or :data:`REHOMED`) and ``W_R``,
    ``W_Y``, ``W_Q``; returns them.
    """
    have = s[S_HAVE_VALID] != 0.0
    valid = abs(y) <= pf[P_MAX_Y] and abs(r) < math.inf and abs(q) < Q_LIMIT
    flag = VALID
    if likely(valid and have):
        if unlikely(not abs(q - s[S_VALID_Q]) <= pf[P_MAX_DQ] * (s[S_GAP] + 1.0)):
            # impossible from the last valid angle; a lasting offset is a re-homing
            valid = (s[S_REHOME_N] + 1.0 >= pf[P_REHOME_N]
                     and abs(q - s[S_Q_RAW]) <= pf[P_MAX_DQ])
            flag = REHOMED
        if unlikely(y == s[S_Y_RAW] and s[S_STUCK_N] + 1.0 >= pf[P_STUCK_N]
                    and s[S_STUCK_UHI] - s[S_STUCK_ULO] > pf[P_STUCK_DU]):
            valid = False
    if likely(valid):
        work[W_VALID] = flag
        rr = clamp(r, pf[P_MAX_Y])
        yy = y
        qq = q
    else:
        work[W_VALID] = 0.0
        rr = s[S_VALID_R]
        yy = s[S_VALID_Y]
        qq = s[S_VALID_Q]
        qq += (s[S_GAP] + 1.0) * s[S_VALID_DQ]  # the angle predicted at the last speed
    work[W_R] = rr
    work[W_Y] = yy
    work[W_Q] = qq
    return rr, yy, qq


@nb.njit(cache=True, inline="always")
def resume_shape(phase):
    """Scale of the learned feedforward at ``phase`` in [0, 1] of its resume: a raised cosine."""
    return 0.5 - 0.5 * math.cos(math.pi * phase)


@nb.njit(**ONCE)
def guard_command(pf, s, work, u_raw, u_fb):
    """Limit and ramp the command; ``W_UIN`` drives the internal model (no state change).

    ``W_UIN`` is the applied command less the learned feedforward ``W_UFF`` at full scale
    and less the in-loop DOB's share (``dob-feedback``) at the scale applied: in a fault and
    while the feedforward ramps back in, the internal model sees the missing feedforward as
    its own command, so the IMC's disturbance estimate does not follow the ramps (it would
    answer them through the plant's poles, which the IMC keeps: the 33 Hz ringing).
    """
    work[W_URAW] = u_raw
    ff = work[W_UFF]
    ramp = s[S_RAMP]
    if unlikely(ramp < 1.0 and s[S_FAULT] == 0.0):
        # resuming: the feedback continues from its (scaled) state, the feedforward ramps in
        sc = resume_shape(ramp)
        v = u_fb + sc * (u_raw - u_fb)
        u = clamp(v, pf[P_MAX_U])
        work[W_UIN] = u - clamp(ff + sc * (u_raw - u_fb - ff), pf[P_MAX_U])
        work[W_U] = u
        return u
    u = clamp(u_raw, pf[P_MAX_U])
    if likely(u == u_raw and ramp == 1.0):
        work[W_UIN] = u_fb
    else:
        u *= ramp
        work[W_UIN] = u - clamp(ff + ramp * (u_raw - u_fb - ff), pf[P_MAX_U])
    work[W_U] = u
    return u


@nb.njit(**ONCE)
def guard_update(pf, s, work, y, q):
    """Counters, flags, stuck and re-homing tracking, the fault and its ramp.

    Returns ``(valid, resumed, gap)``: whether the sample may be fed to the
    filters and learners, whether it ends a fault (the caller then
    re-initializes the filters), and the invalid samples just before it.
    """
    flag = work[W_VALID]
    u = work[W_U]
    if unlikely(not (abs(work[W_URAW]) <= pf[P_MAX_U])):
        s[S_N_LIMITED] += 1.0
        s[S_LIMITED] = 1.0
    else:
        s[S_LIMITED] = 0.0
    # a y that does not move (bit for bit) while the command does
    if unlikely(y == s[S_Y_RAW]):
        s[S_STUCK_N] += 1.0
        s[S_STUCK_ULO] = min(s[S_STUCK_ULO], u)
        s[S_STUCK_UHI] = max(s[S_STUCK_UHI], u)
    else:
        s[S_STUCK_N] = 0.0
        s[S_STUCK_ULO] = u
        s[S_STUCK_UHI] = u
    if abs(y) < math.inf:  # the state stays finite (a saved state must load)
        s[S_Y_RAW] = y
    # raw angles that move consistently among themselves, away from the last valid one
    if unlikely(abs(q) < Q_LIMIT and abs(q - s[S_Q_RAW]) <= pf[P_MAX_DQ]
                and not abs(q - s[S_VALID_Q]) <= pf[P_MAX_DQ] * (s[S_GAP] + 1.0)):
        s[S_REHOME_N] += 1.0
    else:
        s[S_REHOME_N] = 0.0
    if abs(q) < Q_LIMIT:
        s[S_Q_RAW] = q
    resumed = False
    if unlikely(flag == 0.0):
        s[S_N_INVALID] += 1.0
        s[S_INVALID] = 1.0
        s[S_GAP] += 1.0
        s[S_ENTRY_VALID] = 0.0  # the current revolution is not learned from
        s[S_SETTLE] = 4.0 * pf[P_FAULT_N]
        if s[S_FAULT] == 0.0 and s[S_GAP] >= pf[P_FAULT_N]:
            s[S_FAULT] = 1.0
            s[S_N_FAULTS] += 1.0
            if s[S_RAMP] < 1.0:  # a fault within a resume: from the resume's phase to its scale
                s[S_RAMP] = resume_shape(s[S_RAMP])
        if s[S_FAULT] != 0.0:
            s[S_RAMP] = max(s[S_RAMP] - pf[P_RAMP_STEP], 0.0)
        return False, False, 0.0
    if unlikely(flag == REHOMED):
        s[S_INIT] = 0.0  # the revolution counting re-anchors on this angle
        s[S_ENTRY_VALID] = 0.0
        s[S_N_REHOMED] += 1.0
        s[S_REHOME_N] = 0.0
    if unlikely(s[S_FAULT] != 0.0):
        s[S_FAULT] = 0.0
        resumed = True
        # from the command's scale reached to the phase of the resume's raised cosine there
        s[S_RAMP] = math.acos(1.0 - 2.0 * s[S_RAMP]) / math.pi
        s[S_SETTLE] = max(s[S_SETTLE], (1.0 - s[S_RAMP]) / pf[P_RAMP_IN_STEP] + pf[P_SETTLE_N])
    if unlikely(s[S_RAMP] < 1.0):  # the resume's ramp (K's input and the learned feedforward)
        s[S_RAMP] = min(s[S_RAMP] + pf[P_RAMP_IN_STEP], 1.0)
    if unlikely(s[S_SETTLE] > 0.0):
        s[S_SETTLE] -= 1.0
        s[S_ENTRY_VALID] = 0.0
    gap = s[S_GAP]
    s[S_GAP] = 0.0
    s[S_INVALID] = 0.0
    if s[S_HAVE_VALID] != 0.0 and flag != REHOMED:
        dq = work[W_Q] - s[S_VALID_Q]
        s[S_VALID_DQ] = dq / (gap + 1.0) if gap != 0.0 else dq  # (no division per sample)
    else:
        s[S_VALID_DQ] = 0.0
    s[S_HAVE_VALID] = 1.0
    s[S_VALID_R] = work[W_R]
    s[S_VALID_Y] = work[W_Y]
    s[S_VALID_Q] = work[W_Q]
    s[S_HOLD_D] = work[W_Y] - work[W_YM]
    return True, resumed, gap
