"""Fault injection on the physical actuator: a closed loop driven through ``Controller.step``.

The actuator turns on the constant-speed dynamometer at 11.4 rev/s with
r = 10 Nm; the controller learns until its learned state has converged
(:data:`CONVERGED`), then one fault is injected into what it receives (r, y or
q_m) while the plant keeps running on the true command.
:func:`run_fault` measures what issue 12 asks: non-finite commands, commands
beyond the limit, the tracking-error rms (r - y_true) of the second
revolution after the fault against the one before it, and the learned
weights then against before.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from hdtorque.controllers import ControllerSettings, design_controller, registry
from hdtorque.controllers.layout import S_TABLE_DIR
from hdtorque.plant import ActuatorParams, PhysicalActuator
from hdtorque.plant.layout import X_WL
from hdtorque.plant.physical_kernel import physical_advance, physical_measure, physical_motion

SPEED_RPS = 11.4
TORQUE = 10.0
TWO_PI = 2 * math.pi


@dataclasses.dataclass(frozen=True)
class Fault:
    """A fault: ``channel`` ("y", "r", "q", "reversal"), how, for ``samples`` samples."""

    name: str
    channel: str
    mode: str  # "set": replace by value; "add": add value; "stuck": hold; "lasting": add for ever
    value: float = 0.0
    samples: int = 1


FAULTS = (
    Fault("y-nan", "y", "set", math.nan),
    Fault("y-inf", "y", "set", math.inf),
    Fault("y-minus-inf", "y", "set", -math.inf),
    Fault("y-nan-burst", "y", "set", math.nan, 50),
    Fault("y-inf-burst-fault", "y", "set", math.inf, 400),
    Fault("r-nan", "r", "set", math.nan),
    Fault("r-inf-burst", "r", "set", math.inf, 50),
    Fault("r-nan-burst-fault", "r", "set", math.nan, 400),
    Fault("q-nan-100", "q", "set", math.nan, 100),
    Fault("y-spike-1e6", "y", "set", 1e6),
    Fault("y-spike-burst", "y", "set", -1e6, 20),
    Fault("y-stuck-1s", "y", "stuck", 0.0, int(round(1.0 / 1.024e-4))),
    Fault("q-jump-plus-1000", "q", "add", 1000.0),
    Fault("q-jump-minus-1000", "q", "add", -1000.0),
    Fault("q-rehome-160-turns", "q", "lasting", 160 * TWO_PI),
    Fault("reversal", "reversal", "ramp", 0.0, int(round(0.4 / 1.024e-4))),
)


@dataclasses.dataclass
class FaultOutcome:
    """What one fault run measured."""

    steps: int
    non_finite_commands: int
    beyond_limit: int
    rms_before: float
    rms_after: float
    weight_change: float  # ||w_after - w_before|| / ||w_before|| (0 for non-learners)
    status: dict
    errors: np.ndarray | None = None  # r - y_true of every sample
    start: int = 0  # the fault's first sample
    commands: np.ndarray | None = None  # u of every sample


def _setup(name, speed_rps=SPEED_RPS, **settings):
    design = design_controller(ControllerSettings(name=name, **settings))
    params = dataclasses.replace(ActuatorParams(), sensor_noise=0.0)
    act = PhysicalActuator(params, initial_speed_rps=-speed_rps, load="constant-speed")
    return design, act.parameter_array(), np.array(act.initial_state(), float)


def _weight_block(ctrl, direction=0.0):
    """The learned weights (or the table); for a store per direction of rotation, the one of
    ``direction`` (+1, -1).

    A table store keeps one table per direction of rotation (``table`` for the
    direction of ``S_TABLE_DIR``, ``table_other``), and so do the Fourier weights of
    a kind with ``I_DIRW`` (``weights``, ``weights_other``): ``direction`` 0 gives
    the one in use.
    """
    from hdtorque.controllers import layout

    s = ctrl.learned_state()
    ints = ctrl.program.ints
    other = direction * s[layout.S_TABLE_DIR] < 0.0
    if registry.kind(ctrl.program.name).stages.store == "table":
        name = "table_other" if other else "table"
        off = getattr(layout, f"off_{name}")(ints)
        return s[off:off + layout.len_table(ints)].copy()
    name = "weights_other" if other and ints[layout.I_DIRW] else "weights"
    off = getattr(layout, f"off_{name}")(ints)
    return s[off:off + layout.len_weights(ints)].copy()


#: A learner is given time to converge before the fault: at least ``warm_revolutions``, then
#: until its learned state moved by less than this fraction of its norm over the last
#: :data:`CONVERGED_REVOLUTIONS` revolutions.
CONVERGED = 0.03
CONVERGED_REVOLUTIONS = 3
#: ... or at most this many revolutions.
MAX_WARM_REVOLUTIONS = 100


def _continuous(ctrl) -> bool:
    return bool(registry.kind(ctrl.program.name).stages.continuous)


def run_fault(name, fault: Fault, *, warm_revolutions=20, after_revolutions=3,
              converged=CONVERGED, max_warm_revolutions=MAX_WARM_REVOLUTIONS, offset=0,
              speed_rps=SPEED_RPS, **settings):
    """Learn until converged (at least ``warm_revolutions``), inject ``fault``, run
    ``after_revolutions`` more, at ``speed_rps`` (turning back first).

    The learned state compared is the weights (or the table) at the fault's
    start and at the end; for a learner that adapts every sample (``dob-afc``)
    it is the weights' mean over the revolution before the fault and over the
    last revolution (within a revolution its weights wobble with the residual
    they follow). A table kind, dob-rlc-pc and dob-afc keep their store per direction
    of rotation: the one compared at the end is that of the direction before the fault
    (for dob-afc its mean over the last steady revolution in that direction).

    ``offset`` delays the fault by that many samples after the revolution boundary
    at which the learner was found converged (the fault instant within the revolution);
    ``speed_rps`` is the dynamometer's speed (a revolution's samples follow it).
    """
    design, pp, x = _setup(name, speed_rps, **settings)
    ctrl = design.controller()
    limit = design.settings.max_command_nm
    dt = design.dt
    rev = int(round(1.0 / speed_rps / dt))
    n_fault = fault.samples
    n_after = after_revolutions * rev
    continuous = _continuous(ctrl)
    n_warm = None
    err = []
    us = []
    bad = 0
    beyond = 0
    stuck_y = 0.0
    w_load = x[X_WL]
    w_sum = 0.0
    w_tail = 0.0
    w_revs = []  # learned state after each revolution (mean or snapshot)
    w_before = None
    k = 0
    while n_warm is None or k < n_warm + n_fault + n_after:
        if k % rev == 0 and k > 0:
            w_now = w_sum / rev if continuous else _weight_block(ctrl)
            w_sum = 0.0
            w_revs.append(w_now)
            if n_warm is None and k >= warm_revolutions * rev:
                moved = (_relative(w_now, w_revs[-1 - CONVERGED_REVOLUTIONS])
                         if len(w_revs) > CONVERGED_REVOLUTIONS else math.inf)
                if moved <= converged or k >= max_warm_revolutions * rev:
                    n_warm = k + offset
                    w_before = w_now
                    direction = float(ctrl.learned_state()[S_TABLE_DIR])
        q, _, _ = physical_motion(pp, x)
        y = physical_measure(pp, x)
        r = TORQUE
        err.append(r - y)
        rr, yy, qq = r, y, q
        in_fault = n_warm is not None and n_warm <= k < n_warm + n_fault
        if k == n_warm:
            stuck_y = y
        if fault.channel == "reversal" and in_fault:
            x[X_WL] = w_load * math.cos(math.pi * (k - n_warm + 1) / n_fault)
        elif fault.mode == "lasting" and n_warm is not None and k >= n_warm:
            qq = q + fault.value
        elif in_fault:
            if fault.mode == "stuck":
                yy = stuck_y
            elif fault.mode == "set":
                if fault.channel == "y":
                    yy = fault.value
                elif fault.channel == "r":
                    rr = fault.value
                else:
                    qq = fault.value
            elif fault.mode == "add":
                qq = q + fault.value
        u = ctrl.step(rr, yy, qq)
        us.append(u)
        if not math.isfinite(u):
            bad += 1
            u = 0.0
        if abs(u) > limit:
            beyond += 1
        physical_advance(pp, x, u, r, dt, False)
        if continuous:
            block = _weight_block(ctrl)
            w_sum = w_sum + block
            if n_warm is not None and k >= n_warm + n_fault + n_after - rev:
                w_tail = w_tail + block
        k += 1
    err = np.asarray(err)
    before = float(np.sqrt(np.mean(err[n_warm - rev:n_warm] ** 2)))
    a = n_warm + n_fault + rev
    after = float(np.sqrt(np.mean(err[a:a + rev] ** 2)))
    # after a reversal a store per direction keeps the direction's (for dob-afc: its mean)
    flipped = direction * float(ctrl.learned_state()[S_TABLE_DIR]) < 0.0
    w_after = w_tail / rev if continuous and not flipped else _weight_block(ctrl, direction)
    change = _relative(w_after, w_before)
    return FaultOutcome(k, bad, beyond, before, after, change, ctrl.status(), err, n_warm,
                        np.asarray(us))


def _relative(w, ref) -> float:
    """||w - ref|| / ||ref|| (0 when ref is zero: nothing learned)."""
    norm = float(np.linalg.norm(ref))
    return float(np.linalg.norm(w - ref) / norm) if norm > 0 else 0.0


def run_second_reversal(name, *, warm_revolutions=30, between_revolutions=30,
                        after_revolutions=3, speed_rps=SPEED_RPS, **settings):
    """Two reversals (the :data:`FAULTS` one, then back) ``between_revolutions`` apart.

    At the second the learner has met both directions. Returns ``(rms_before,
    rms_after, weight_change)`` of the second reversal, as :func:`run_fault`
    measures them: the revolution before it, the second revolution after its
    end, and the table (or weights; dob-afc: their mean over the revolution before
    it) of the direction that ran before it, at its start and at the end.
    """
    design, pp, x = _setup(name, speed_rps, **settings)
    ctrl = design.controller()
    dt = design.dt
    rev = int(round(1.0 / speed_rps / dt))
    n_fault = next(f for f in FAULTS if f.channel == "reversal").samples
    k1 = warm_revolutions * rev
    k2 = k1 + n_fault + between_revolutions * rev
    n = k2 + n_fault + after_revolutions * rev
    w_load = x[X_WL]
    err = np.empty(n)
    continuous = _continuous(ctrl)
    w_before = 0.0
    for k in range(n):
        if k2 - rev <= k < k2 and continuous:  # dob-afc: the weights' mean over a revolution
            w_before = w_before + _weight_block(ctrl) / rev
        if k == k2:
            direction = float(ctrl.learned_state()[S_TABLE_DIR])
            if not continuous:
                w_before = _weight_block(ctrl)
        q, _, _ = physical_motion(pp, x)
        y = physical_measure(pp, x)
        if k1 <= k < k1 + n_fault:
            x[X_WL] = w_load * math.cos(math.pi * (k - k1 + 1) / n_fault)
        elif k2 <= k < k2 + n_fault:
            x[X_WL] = -w_load * math.cos(math.pi * (k - k2 + 1) / n_fault)
        err[k] = TORQUE - y
        physical_advance(pp, x, ctrl.step(TORQUE, y, q), TORQUE, dt, False)
    before = float(np.sqrt(np.mean(err[k2 - rev:k2] ** 2)))
    a = k2 + n_fault + rev
    after = float(np.sqrt(np.mean(err[a:a + rev] ** 2)))
    return before, after, _relative(_weight_block(ctrl, direction), w_before)
