"""Controller programs (frozen arrays) and the runtime :class:`Controller`.

A design object turns itself into a :class:`ControllerProgram`; the simulator
copies the program's initial state and runs the compiled kernels on it, and
:class:`Controller` wraps the very same kernels for a user's hardware loop.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._validate import in_range, nonnegative, positive
from ..errors import ParameterError
from ..lti.kernels import make_bank, transition_matrix
from . import kind_table, schema
from . import layout as _compiled_layout
from .kernels import controller_step, new_scratch
from .layout import (
    I_KIND,
    I_LEAD,
    I_NEST,
    I_NGRID,
    I_NMAP,
    I_NORD,
    I_NSPEED,
    I_NSUP,
    I_NX,
    I_ONLINE,
    I_SCHED,
    I_STORE,
    N_FIXED_FLOATS,
    N_INTS,
    N_WORK,
    P_DT,
    P_EST_CONF,
    P_EST_DITHER,
    P_EST_DSPEED,
    P_EST_FORGET,
    P_EST_HI,
    P_EST_LO,
    P_EST_MIN_DW,
    P_EST_P0,
    P_EST_PHASE,
    P_FAULT_N,
    P_GAIN,
    P_LEAK,
    P_MAP_HI,
    P_MAP_LO,
    P_MAX_DQ,
    P_MAX_U,
    P_MAX_Y,
    P_RAMP_IN_STEP,
    P_RAMP_STEP,
    P_REHOME_N,
    P_SCHED_FORGET,
    P_SCHED_RIDGE,
    P_SCHED_SPEED,
    P_SCHED_TORQUE,
    P_SETTLE_N,
    P_SPEED_ALPHA,
    P_STUCK_DU,
    P_STUCK_N,
    P_SUP_FAR,
    P_SUP_FLOOR,
    P_SUP_GROWTH,
    P_SUP_JUMP,
    P_SUP_REVS,
    P_WMAX,
    S_NUPD,
    S_RAMP,
    W_DHAT,
    W_UFB,
    W_UFF,
)
from .stages import STORE_TABLE


class _PythonLayout:
    """The layout's offset functions as Python: this module calls them on arrays from
    Python, where each compiled one would compile on a cold cache (about 0.3 s apiece)."""

    def __getattr__(self, name):
        f = getattr(_compiled_layout, name)
        return getattr(f, "py_func", f)


layout = _PythonLayout()
floats_size = layout.floats_size
state_size = layout.state_size

__all__ = ["ControllerProgram", "Controller", "Schedule", "Safety", "OnlineGain",
           "build_program", "controller_scratch", "runtime_status", "fault_counters",
           "online_gain_status",
           "SUPERVISOR_GROWTH", "SUPERVISOR_FLOOR", "SUPERVISOR_FLOOR_TABLE",
           "SUPERVISOR_JUMP", "SUPERVISOR_FAR", "RAMP_S", "RAMP_IN_S", "RESUME_PERIODS",
           "RESUME_DAMPING", "SETTLE_S", "resume_ramp_s"]

#: Supervisor: relative growth of a revolution's compensation error over the last one's that
#: makes the revolution bad.
SUPERVISOR_GROWTH = 0.05
#: Supervisor: errors below this fraction of ``max_feedforward_nm`` never count as growing
#: (orders of a Fourier learner; the whole signal of a table learner, which carries every order).
SUPERVISOR_FLOOR = 0.02
SUPERVISOR_FLOOR_TABLE = 0.1
#: Supervisor: a growth of the error in one revolution that trips at once, where one is wanted
#: (``controller.supervisor_jump``; off by default). An over-inverting learner grows 2-10x per
#: revolution and diverges before three bad revolutions (dob-rlc-pc at pc_gamma 2.2 and 3, or
#: with the inertias x0.7): 1.5 stops it; but converging learners' first transients grow as much
#: (dob-rlc-pc at constant speed 50 rev/s: 3.7, 4.3, 9.65 Nm, then 0.05 Nm without a trip).
SUPERVISOR_JUMP = 1.5
#: Supervisor: a revolution whose error grew and exceeds this many times the rms over the units
#: of the first update's errors trips at once (P_SUP_FAR; measured: the over-inverting learners
#: reach 3.7-5.7x in their third or fourth revolution, converging ones stay within 2.2x).
SUPERVISOR_FAR = 3.0
#: Periods of P_n's least-damped pole pair that the learned feedforward's raised-cosine ramp
#: back in after a fault lasts (:func:`resume_ramp_s`): the ramp's spectrum has a zero there,
#: so it leaves little of the actuator's resonance ringing (measured in
#: tests/controllers/test_fault_injection.py: 40 ms linear left 4.2-6.8x the pre-fault rms of a
#: converged dob-rlc-memory in the second revolution after a fault; 61.6 ms on the built-in
#: actuator's 32.5 Hz pair).
RESUME_PERIODS = 2
#: Damping ratio below which a pole pair of P_n counts as a resonance for the resume's ramp.
RESUME_DAMPING = 0.5
#: Duration of the resume's ramp when P_n has no pole pair damped below ``RESUME_DAMPING``, s.
RAMP_IN_S = 0.040
#: Learning held after the resume's ramp, s (the filters' transient).
SETTLE_S = 0.040
#: Duration of the command's ramp to zero in a fault, s.
RAMP_S = 0.010


@dataclasses.dataclass(frozen=True, eq=False)
class ControllerProgram:
    """Everything a controller kernel needs, as frozen arrays.

    Attributes
    ----------
    name : str
        CLI name of the controller (``"imc"``, ``"dob-rlc"``, ...).
    bank : tuple of ndarray
        ``(A, B, C, D, order)`` of the filter bank (see :mod:`hdtorque.lti.kernels`).
    ints, floats : ndarray
        Integer and float parameters (offsets in :mod:`hdtorque.controllers.layout`).
    state0 : ndarray
        Initial learning state.
    dt : float
        Sample period, s.
    orders : tuple of float
        Learned orders (cycles per motor revolution), empty for IMC.
    """

    name: str
    bank: tuple
    ints: np.ndarray
    floats: np.ndarray
    state0: np.ndarray
    dt: float
    orders: tuple = ()

    @property
    def n_weights(self) -> int:
        """Length of the learned-state block recorded after each revolution."""
        if self.ints[I_STORE] == STORE_TABLE:
            return int(self.ints[I_NGRID])
        return 2 * int(self.ints[I_NORD])


def controller_scratch(program: ControllerProgram) -> np.ndarray:
    """A fresh scratch ``tmp`` for the controller kernels: the bank's states, then the
    Fourier angle cache (:func:`~.kernels.new_scratch`), empty."""
    return new_scratch(program.bank[1].shape[1], int(program.ints[I_NORD]))


def build_program(name: str, realizations, dt: float, *, orders=(), gain_speeds=(0.0,),
                  gain_re=None, gain_im=None, n_grid: int = 0, lead_cells: int = 0,
                  gain: float = 0.0, alpha_kernel=None, leak: float = 0.0,
                  map_bins: int = 0, map_range=(0.0, 0.0), bound: float = 1e9,
                  schedule: Schedule | None = None, speed_filter_s: float = 0.005,
                  safety: Safety | None = None,
                  online: OnlineGain | None = None, reversal=None) -> ControllerProgram:
    """Pack a controller's realizations and parameters into a :class:`ControllerProgram`.

    Parameters
    ----------
    name : str
        Controller kind, one of :func:`hdtorque.controllers.registry.names`; its
        stage flags (:mod:`hdtorque.controllers.stages`) go into the ints.
    realizations : sequence of DiscreteLTI
        In bank order: K, P_n model, then (DOB kinds) Q_do and Q_do P_n^-1.
    dt : float
        Sample period, s.
    orders : sequence of float
        Learned orders (Fourier forms).
    gain_speeds, gain_re, gain_im : sequences
        Learning-gain table: |motor speed| grid (rad/s) and the complex gain per
        (speed, order). Default: gain 1 (the paper's eq. (14)).
    n_grid : int
        Memory-table cells per revolution (memory forms).
    lead_cells : int
        Phase lead of the error-based repetitive controller, cells.
    gain : float
        Learning gain (rlc-error, dimensionless; dob-afc, 1/s).
    alpha_kernel : array_like, optional
        Memory forms: circular convolution kernel (length ``n_grid``) of the
        alpha low-pass along the stored cycle; default the identity (alpha = 1).
    leak : float
        Leakage of the learned state per update.
    bound : float
        Largest magnitude of a learned component (a cos/sin pair, a table
        cell), Nm: anti-windup when the measurement is stuck or the loop is
        broken.
    map_bins, map_range : int, (float, float)
        Speed-indexed map of learned weights (number of bins, |speed| range rad/s).
    schedule : Schedule, optional
        Speed and torque schedule of the Fourier weights (``dob-rlc-pc``).
    speed_filter_s : float
        Time constant of the low-passed speed the map follows when there is no
        schedule (with one: ``schedule.speed_filter_s``), s.
    safety : Safety, optional
        Guard, command limit and supervisor (default :class:`Safety` ()).
    online : OnlineGain, optional
        Online estimate of the learning-loop gain per (speed bin, order)
        (``dob-rlc-pc``, :mod:`.gain_est_kernel`); its bins span ``map_range``.
    reversal : (speeds, model), optional
        The reversal model (:func:`.reversal_model.reversal_model`: |speed| grid, rad/s,
        increasing, and per (speed, order) ``a0, a1, b0, b1``, finite) of a store kept
        per direction of
        rotation, updated per revolution: at a first reversal the other direction's
        store is predicted from it. Default: none (that store starts as the mirror).
    """
    if name not in kind_table.KINDS:
        raise ParameterError(f"name must be one of {', '.join(kind_table.KINDS)}, got {name!r}")
    stages = kind_table.lookup(name).stages
    orders = tuple(float(m) for m in orders)
    _check_program(name, stages, orders, gain_speeds, n_grid, map_bins, map_range, dt)
    if schedule is not None and not stages.schedule:
        raise ParameterError(f"{name} does not schedule its weights (Stages.schedule)")
    nord = len(orders)
    speeds = np.asarray(gain_speeds, float)
    ns = speeds.size
    kre = np.ones((ns, nord)) if gain_re is None else np.asarray(gain_re, float).reshape(ns, nord)
    kim = np.zeros((ns, nord)) if gain_im is None else np.asarray(gain_im, float).reshape(ns, nord)
    ints = np.zeros(N_INTS, np.int64)
    ints[I_KIND] = kind_table.position(name)
    for flag, value in stages.flags().items():
        ints[getattr(layout, "I_" + flag)] = value
    ints[I_NORD] = nord
    ints[I_NSPEED] = ns
    ints[I_NGRID] = n_grid
    ints[I_LEAD] = lead_cells
    ints[I_NMAP] = map_bins
    ints[I_SCHED] = schedule is not None
    ints[I_NSUP] = nord if stages.store == "fourier" else int(stages.store == "table")
    bank = make_bank(list(realizations))
    ints[I_NX] = bank[1].shape[1]
    prior = np.zeros((0, nord), complex)
    if online is not None:
        prior = np.asarray(online.prior, complex).reshape(-1, nord)
        if stages.store != "fourier" or stages.continuous or not prior.size:
            raise ParameterError(f"{name} cannot estimate its loop gain online (it needs "
                                 "Fourier weights updated per revolution and a prior per "
                                 "(bin, order))")
        ints[I_ONLINE] = 1
        ints[I_NEST] = prior.shape[0]
    rev_speeds, rev_model = np.zeros(0), np.zeros((0, 0, 4), complex)
    if reversal is not None:
        rev_speeds = np.asarray(reversal[0], float)
        rev_model = np.asarray(reversal[1], complex)
        n_orders = nord if stages.store == "fourier" else (
            rev_model.shape[1] if rev_model.ndim == 3 else -1)
        if (not stages.per_direction or stages.continuous or rev_speeds.ndim != 1
                or rev_model.shape != (rev_speeds.size, n_orders, 4)
                or (stages.store == "table" and 2 * (n_orders + 1) > n_grid)):
            raise ParameterError(f"reversal must be a model of a per-direction store updated "
                                 f"per revolution, (speeds, model of shape (speeds, orders, 4)), "
                                 f"got {rev_speeds.shape} and {rev_model.shape} for {name}")
        if not (np.all(np.isfinite(rev_speeds)) and np.all(rev_speeds > 0.0)
                and np.all(np.diff(rev_speeds) > 0.0)):
            raise ParameterError(f"reversal speeds must be finite, > 0 and increasing, got "
                                 f"{rev_speeds}")
        if not np.all(np.isfinite(rev_model)):
            raise ParameterError(f"reversal model must be finite, got "
                                 f"{np.count_nonzero(~np.isfinite(rev_model))} non-finite values")
        ints[layout.I_NREV] = rev_speeds.size
        ints[layout.I_NRORD] = rev_model.shape[1]
    fixed = np.zeros(N_FIXED_FLOATS)
    fixed[P_DT] = dt
    fixed[P_GAIN] = gain
    fixed[P_LEAK] = leak
    fixed[P_WMAX] = bound
    fixed[P_MAP_LO], fixed[P_MAP_HI] = map_range
    model = realizations[1] if len(realizations) > 1 else None
    (safety or Safety()).pack(fixed, dt, bound, resume_ramp_s(model))
    if stages.store == "table":
        fixed[P_SUP_FLOOR] = SUPERVISOR_FLOOR_TABLE * bound
    if schedule is not None:
        fixed[P_SCHED_FORGET] = schedule.forgetting
        fixed[P_SCHED_RIDGE] = schedule.ridge
        fixed[P_SCHED_SPEED] = schedule.speed_scale
        fixed[P_SCHED_TORQUE] = schedule.torque_scale
    if schedule is not None or map_bins:
        tau = schedule.speed_filter_s if schedule is not None else speed_filter_s
        fixed[P_SPEED_ALPHA] = min(dt / tau, 1.0) if tau > 0 else 1.0
    if online is not None:
        online.pack(fixed)
    if alpha_kernel is None:
        alpha_kernel = np.zeros(n_grid)
        if n_grid:
            alpha_kernel[0] = 1.0
    alpha_kernel = np.asarray(alpha_kernel, float)
    if alpha_kernel.shape != (n_grid,):
        raise ValueError(f"alpha_kernel must have length n_grid = {n_grid}")
    blocks = {"orders": np.asarray(orders, float), "gain_speeds": speeds, "gain_re": kre.ravel(),
              "gain_im": kim.ravel(), "alpha": alpha_kernel, "bank_dc": _bank_dc(bank),
              "est_prior": np.column_stack([prior.real.ravel(), prior.imag.ravel()]).ravel(),
              "rev_speeds": rev_speeds,
              "rev_model": np.stack([rev_model.real, rev_model.imag], axis=-1).ravel()}
    floats = np.zeros(floats_size(ints))
    floats[:N_FIXED_FLOATS] = fixed
    for b in schema.BLOCKS:
        if b.array == "floats":
            start = getattr(layout, "off_" + b.name)(ints)
            floats[start:start + schema.block_length(b, ints)] = blocks[b.name]
    state0 = np.zeros(state_size(ints))
    state0[S_RAMP] = 1.0
    gains = layout.off_sup_gain(ints)
    state0[gains:gains + layout.len_sup_gain(ints)] = 1.0
    if online is not None:
        start = layout.off_est_gain(ints)
        state0[start:start + layout.len_est_gain(ints)] = blocks["est_prior"]
        start = layout.off_est_cov(ints)
        state0[start:start + layout.len_est_cov(ints)] = online.prior_covariance
    return ControllerProgram(name, bank, ints, floats, state0, dt, orders)


def resume_ramp_s(model) -> float:
    """Duration of the learned feedforward's ramp back in after a fault, s.

    ``RESUME_PERIODS`` periods of the damped oscillation of the least-damped
    pole pair of the internal model P_n (eq. (1), or the identified model),
    found from the discrete realization's eigenvalues; ``RAMP_IN_S`` when no
    pair is damped below ``RESUME_DAMPING``.

    Parameters
    ----------
    model : DiscreteLTI or None
        The internal model's realization (the bank's second entry); None: no model.
    """
    if model is None:
        return RAMP_IN_S
    z = np.linalg.eigvals(np.asarray(model.A, float)).astype(complex)
    z = z[(z.imag > 0) & (np.abs(z) > 0)]
    if not z.size:
        return RAMP_IN_S
    s = np.log(z) / model.dt
    zeta = -s.real / np.abs(s)
    k = int(np.argmin(zeta))
    if zeta[k] >= RESUME_DAMPING:
        return RAMP_IN_S
    return RESUME_PERIODS * 2 * np.pi / float(s[k].imag)


def fault_counters(state) -> dict:
    """The ``faults`` counters of ``simulate --json`` from a controller state array."""
    return {"invalid_samples": int(state[layout.S_N_INVALID]),
            "fault_entries": int(state[layout.S_N_FAULTS]),
            "limited_commands": int(state[layout.S_N_LIMITED]),
            "supervisor_trips": int(state[layout.S_N_TRIPS])}


def supervisor_events(program: ControllerProgram, state) -> list:
    """The supervisor's events recorded in ``state``: [{revolution, order, action}]."""
    ints = program.ints
    off = layout.off_sup_events(ints)
    out = []
    for k in range(int(state[layout.S_N_EVENTS])):
        rev, unit, action = state[off + 3 * k:off + 3 * k + 3]
        order = None if unit < 0 else program.orders[int(unit)]
        out.append({"revolution": int(rev), "order": order,
                    "action": "halve" if action == 1.0 else "reset"})
    return out


def runtime_status(program: ControllerProgram, state) -> dict:
    """:meth:`Controller.status` of a program's state array."""
    return {"invalid": bool(state[layout.S_INVALID]), "fault": bool(state[layout.S_FAULT]),
            "limited": bool(state[layout.S_LIMITED]), **fault_counters(state),
            "rehomings": int(state[layout.S_N_REHOMED]),
            "supervisor_events": supervisor_events(program, state),
            **({"online_gain": online_gain_status(program, state)}
               if program.ints[I_ONLINE] else {})}


def _bank_dc(bank) -> np.ndarray:
    """(I - A)^-1 B of each filter, padded to the ``bank_dc`` block (zeros where singular)."""
    A, B, _, _, order = bank
    nx = B.shape[1]
    out = np.zeros(4 * nx)
    for f in range(min(A.shape[0], 4)):
        n = int(order[f])
        if n == 0:
            continue
        try:
            x = np.linalg.solve(np.eye(n) - transition_matrix(A, order, f), B[f, :n])
        except np.linalg.LinAlgError:
            continue
        if np.all(np.isfinite(x)):
            out[f * nx:f * nx + n] = x
    return out


@dataclasses.dataclass(frozen=True)
class Safety:
    """Guard, command limit and supervisor of a program (:class:`~.kinds.base.SafetyParams`).

    Attributes
    ----------
    max_command_nm, max_measurement_nm : float
        Command limit and largest valid |y|, Nm.
    max_speed_rps : float
        Largest motor speed, rev/s.
    fault_ms, stuck_ms : float
        Invalid time that makes a fault; bit-identical y time that is invalid, ms.
    supervisor_revolutions : int
        Bad revolutions that trip the supervisor (0: off).
    supervisor_jump : float
        Growth of the error in one revolution that trips it at once (0: off).
    """

    max_command_nm: float = 60.0
    max_measurement_nm: float = 120.0
    max_speed_rps: float = 120.0
    fault_ms: float = 10.0
    stuck_ms: float = 20.0
    supervisor_revolutions: int = 3
    supervisor_jump: float = 0.0

    @classmethod
    def from_settings(cls, settings) -> Safety:
        """The safety fields of a :class:`~.settings.ControllerSettings` (or a kind's params)."""
        return cls(**{f.name: getattr(settings, f.name) for f in dataclasses.fields(cls)})

    def pack(self, fixed: np.ndarray, dt: float, bound: float,
             ramp_in_s: float = RAMP_IN_S) -> None:
        """Write the guard's and the supervisor's entries of the fixed floats.

        ``ramp_in_s`` is the resume's ramp duration, s (:func:`resume_ramp_s`).
        """
        fixed[P_MAX_U] = self.max_command_nm
        fixed[P_MAX_Y] = self.max_measurement_nm
        fixed[P_MAX_DQ] = self.max_speed_rps * dt * 2 * np.pi * 1.5
        fault_n = max(1.0, round(self.fault_ms * 1e-3 / dt))
        fixed[P_FAULT_N] = fault_n
        fixed[P_STUCK_N] = max(1.0, round(self.stuck_ms * 1e-3 / dt))
        fixed[P_STUCK_DU] = self.max_command_nm * 2.0 ** -15  # one LSB of a 16-bit D/A
        fixed[P_RAMP_STEP] = min(dt / RAMP_S, 1.0)
        fixed[P_REHOME_N] = max(2.0, fault_n // 4)
        fixed[P_SUP_REVS] = self.supervisor_revolutions
        fixed[P_SUP_GROWTH] = SUPERVISOR_GROWTH
        fixed[P_SUP_FLOOR] = SUPERVISOR_FLOOR * bound
        fixed[P_SUP_JUMP] = self.supervisor_jump
        fixed[P_SUP_FAR] = SUPERVISOR_FAR
        fixed[P_RAMP_IN_STEP] = min(dt / ramp_in_s, 1.0)
        fixed[P_SETTLE_N] = round(SETTLE_S / dt)


@dataclasses.dataclass(frozen=True)
class Schedule:
    """Speed and torque schedule of the learned weights (:mod:`.schedule_kernel`).

    Attributes
    ----------
    forgetting : float
        Forgetting factor of the slopes' least squares, per revolution, in (0, 1].
    ridge : float
        Ridge of the slopes' least squares, > 0 (feature units squared).
    speed_scale : float
        Speed feature scale V, rad/s (0: no speed feature).
    torque_scale : float
        Torque feature scale T, Nm (0: no torque feature).
    speed_filter_s : float
        Time constant of the low-passed speed, s (0: the raw angle difference).
    """

    forgetting: float = 0.8
    ridge: float = 3e-4
    speed_scale: float = 2 * np.pi * 10.0
    torque_scale: float = 10.0
    speed_filter_s: float = 0.005

    def __post_init__(self):
        in_range("forgetting", self.forgetting, 0.0, 1.0, lo_open=True)
        positive("ridge", self.ridge)
        nonnegative("speed_scale", self.speed_scale, "rad/s")
        nonnegative("torque_scale", self.torque_scale, "Nm")
        nonnegative("speed_filter_s", self.speed_filter_s, "s")


@dataclasses.dataclass(frozen=True, eq=False)
class OnlineGain:
    """Online estimate of the learning-loop gain L = K G_d per (speed bin, order).

    See :mod:`.gain_est_kernel` for the rules.

    Attributes
    ----------
    prior : ndarray
        Complex prior L0 = K G_d,n per (bin, order), shape (bins, orders);
        the bins split the map's speed range into equal parts.
    forgetting : float
        Forgetting factor of the RLS per informative revolution, in (0, 1].
    prior_covariance : float
        Prior covariance of the estimate, 1/Nm^2 (its inverse weighs as one
        revolution with a weight change of that many Nm squared).
    confidence : float
        Covariance, as a fraction of the prior's, below which a bin is confident.
    min_step_nm : float
        Smallest weight change per revolution that counts as excitation, Nm.
    ratio_lo, ratio_hi : float
        Bounds of |estimate| / |prior|.
    phase_step_rad : float
        Largest change of the estimate's phase per revolution, rad.
    dither_nm : float
        Probing kick on a converged order's weights, Nm (0: none).
    speed_tolerance : float
        Largest relative speed change between two revolutions it pairs.
    """

    prior: np.ndarray
    forgetting: float = 0.8
    prior_covariance: float = 4.0
    confidence: float = 0.1
    min_step_nm: float = 0.01
    ratio_lo: float = 0.05
    ratio_hi: float = 20.0
    phase_step_rad: float = np.pi / 3
    dither_nm: float = 0.0
    speed_tolerance: float = 0.05

    def __post_init__(self):
        in_range("forgetting", self.forgetting, 0.0, 1.0, lo_open=True)
        positive("prior_covariance", self.prior_covariance, "1/Nm^2")
        in_range("confidence", self.confidence, 0.0, 1.0, lo_open=True, hi_open=True)
        positive("min_step_nm", self.min_step_nm, "Nm")
        in_range("ratio_lo", self.ratio_lo, 0.0, 1.0, lo_open=True)
        in_range("ratio_hi", self.ratio_hi, 1.0, 1e6)
        in_range("phase_step_rad", self.phase_step_rad, 0.0, np.pi, lo_open=True)
        nonnegative("dither_nm", self.dither_nm, "Nm")
        in_range("speed_tolerance", self.speed_tolerance, 0.0, 1.0)
        if not np.all(np.isfinite(np.asarray(self.prior, complex))):
            raise ParameterError("prior must be finite, got non-finite values")

    def pack(self, fixed: np.ndarray) -> None:
        """Write the estimator's entries of the fixed floats."""
        fixed[P_EST_FORGET] = self.forgetting
        fixed[P_EST_P0] = self.prior_covariance
        fixed[P_EST_CONF] = self.confidence
        fixed[P_EST_MIN_DW] = self.min_step_nm
        fixed[P_EST_LO] = self.ratio_lo
        fixed[P_EST_HI] = self.ratio_hi
        fixed[P_EST_PHASE] = self.phase_step_rad
        fixed[P_EST_DITHER] = self.dither_nm
        fixed[P_EST_DSPEED] = self.speed_tolerance


def _table_gain(program: ControllerProgram, speed: float) -> np.ndarray:
    """The design's complex gain per order at |speed| (the kernel's interpolation)."""
    ints, pf = program.ints, program.floats
    nord, ns = int(ints[I_NORD]), int(ints[I_NSPEED])
    sp = pf[layout.off_gain_speeds(ints):][:ns]
    re = pf[layout.off_gain_re(ints):][:ns * nord].reshape(ns, nord)
    im = pf[layout.off_gain_im(ints):][:ns * nord].reshape(ns, nord)
    v = abs(speed)
    return np.array([np.interp(v, sp, re[:, j]) + 1j * np.interp(v, sp, im[:, j])
                     for j in range(nord)])


def online_gain_status(program: ControllerProgram, state) -> list:
    """The online loop-gain estimate at the last revolution's speed, per order.

    Returns
    -------
    list of dict
        Empty without the estimate. Per order: ``order``, ``speed_rps`` (the
        last revolution's |speed|), ``bin``, ``confident``, ``covariance``,
        and, as ``{"re", "im"}``: ``loop_gain`` (the estimate of L = K G_d),
        ``prior_loop_gain`` (L0 = K G_d,n), ``gain`` (the estimated G_d = L / K
        at that speed, the convention ``d_hat = -G_d u_ff`` of
        :func:`.loops.learning_gain_discrete`) and ``nominal_gain`` (L0 / K).
    """
    ints, pf = program.ints, program.floats
    if not ints[I_ONLINE]:
        return []
    nord, nest = int(ints[I_NORD]), int(ints[I_NEST])
    speed = float(state[layout.S_LAST_SPEED])
    lo, hi = pf[P_MAP_LO], pf[P_MAP_HI]
    x = (abs(speed) - lo) / ((hi - lo) / nest) - 0.5 if nest > 1 else 0.0
    b = 0 if not x > 0 else min(int(x + 0.5), nest - 1)
    k_tab = _table_gain(program, speed)
    g = state[layout.off_est_gain(ints):][:2 * nest * nord].reshape(nest, nord, 2)
    p0 = pf[layout.off_est_prior(ints):][:2 * nest * nord].reshape(nest, nord, 2)
    cov = state[layout.off_est_cov(ints):][:nest * nord].reshape(nest, nord)
    conf = state[layout.off_est_conf(ints):][:nest * nord].reshape(nest, nord)

    def cx(z):
        return {"re": float(np.real(z)), "im": float(np.imag(z))}

    out = []
    for j, m in enumerate(program.orders):
        est = complex(g[b, j, 0], g[b, j, 1])
        pri = complex(p0[b, j, 0], p0[b, j, 1])
        k = k_tab[j]
        out.append({"order": m, "speed_rps": abs(speed) / (2 * np.pi), "bin": b,
                    "confident": bool(conf[b, j]), "covariance": float(cov[b, j]),
                    "loop_gain": cx(est), "prior_loop_gain": cx(pri),
                    "gain": cx(est / k if k != 0 else np.nan),
                    "nominal_gain": cx(pri / k if k != 0 else np.nan)})
    return out


def _check_program(name, stages, orders, gain_speeds, n_grid, map_bins, map_range, dt):
    """Refuse arrays the kernels cannot run on (they are compiled without bounds checks)."""
    positive("dt", dt, "s")
    speeds = np.asarray(gain_speeds, float)
    if speeds.ndim != 1 or speeds.size == 0 or not np.all(np.isfinite(speeds)):
        raise ParameterError(f"gain_speeds must be a non-empty list of finite speeds, "
                             f"got {gain_speeds!r}")
    if np.any(np.diff(speeds) <= 0):
        raise ParameterError("gain_speeds must be increasing")
    if stages.store == "fourier" and not orders:
        raise ParameterError(f"{name} needs at least one order, got none")
    if any(not (m > 0 and np.isfinite(m)) for m in orders):
        raise ParameterError(f"orders must be finite and > 0, got {orders!r}")
    if stages.store == "table" and n_grid < 1:
        raise ParameterError(f"{name} needs n_grid >= 1 cells, got {n_grid!r}")
    if map_bins:
        lo, hi = map_range
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi):
            raise ParameterError(f"map_range must be finite with 0 <= lo < hi rad/s, "
                                 f"got {map_range!r}")


class Controller:
    """A controller for a hardware loop: ``u = ctrl.step(r, y, q_m)`` once per sample.

    It runs the compiled kernel the simulator runs, on its own copy of the
    program's state.

    Parameters
    ----------
    program : ControllerProgram
        From a design's ``program()`` method.

    Examples
    --------
    >>> from hdtorque.controllers import ImcParams, design_imc
    >>> ctrl = design_imc(ImcParams()).controller()
    >>> u = ctrl.step(1.0, 0.0)
    >>> ctrl.reset(); u == ctrl.step(1.0, 0.0)
    True
    """

    def __init__(self, program: ControllerProgram):
        self.program = program
        self._X = np.zeros_like(program.bank[1])
        self._s = program.state0.copy()
        self._work = np.zeros(N_WORK)
        self._tmp = controller_scratch(program)

    @property
    def dt(self) -> float:
        """Sample period the controller was designed for, s."""
        return self.program.dt

    def reset(self) -> None:
        """Return to the initial state (filters at rest, nothing learned)."""
        self._X[:] = 0.0
        self._s[:] = self.program.state0
        self._work[:] = 0.0
        self._tmp[:] = controller_scratch(self.program)

    def step(self, r: float, y: float, q_m: float = 0.0) -> float:
        """One sample: reference r (Nm), measured torque y (Nm), motor angle q_m (rad) -> u (Nm)."""
        A, B, C, D, order = self.program.bank
        return controller_step(A, B, C, D, order, self._X, self.program.floats,
                               self.program.ints, self._s, self._work, float(r), float(y),
                               float(q_m), self._tmp)

    @property
    def u_fb(self) -> float:
        """IMC feedback command of the last sample, Nm."""
        return float(self._work[W_UFB])

    @property
    def u_ff(self) -> float:
        """Learned feedforward of the last sample, Nm."""
        return float(self._work[W_UFF])

    @property
    def d_hat(self) -> float:
        """DOB estimate of the compensation error of the last sample (eq. (6)), Nm."""
        return float(self._work[W_DHAT])

    @property
    def revolutions_learned(self) -> int:
        """Number of learning updates so far."""
        return int(self._s[S_NUPD])

    def status(self) -> dict:
        """Flags, counters and supervisor events of the guard and the supervisor (issue 12).

        Returns
        -------
        dict
            ``invalid`` (the last sample was invalid), ``fault`` (in fault),
            ``limited`` (the last command was limited), the counters
            ``invalid_samples``, ``fault_entries``, ``limited_commands``,
            ``supervisor_trips``, ``rehomings``, and ``supervisor_events``, a
            list of ``{"revolution", "order", "action"}`` (order None for a
            table learner; action "halve" or "reset"). With ``dob-rlc-pc``'s
            online loop-gain estimate also ``online_gain``
            (:func:`online_gain_status`).
        """
        return runtime_status(self.program, self._s)

    def learned_state(self) -> np.ndarray:
        """Copy of the full learning state (weights, tables, map)."""
        return self._s.copy()

    def save(self, path):
        """Write the learned state atomically, with the design's fingerprint.

        See :mod:`hdtorque.controllers.learned_state`; ``.npz`` is appended
        to ``path`` when missing (as :meth:`load` does). Returns the file.
        """
        from . import learned_state

        return learned_state.save(self, path)

    def load(self, path) -> None:
        """Restore a learned state written by :meth:`save` for the same design.

        Raises :class:`~hdtorque.errors.DataError` naming the file and the field
        for any bad file; the controller is then unchanged.
        """
        from . import learned_state

        learned_state.load(self, path)

    def learned_blob(self) -> np.ndarray:
        """What was learned, as the flat array the C export's ``hdt_get_learned`` gives.

        It starts with the design's fingerprint (:mod:`hdtorque.controllers.learned`).
        """
        from .learned import get_blob

        return get_blob(self.program, self._s)

    def set_learned_blob(self, a) -> None:
        """Take a blob of :meth:`learned_blob` or ``hdt_get_learned``; filters restart.

        Raises
        ------
        ParameterError
            When the blob belongs to another design (fingerprint) or has the wrong length.
        """
        from .learned import state_from_blob

        s = state_from_blob(self.program, a)
        self.reset()
        self._s[:] = s

    def load_state(self, state) -> None:
        """Restore a state saved with :meth:`learned_state`."""
        state = np.asarray(state, float)
        if state.shape != self._s.shape:
            from ..errors import ParameterError

            raise ParameterError(f"state must have shape {self._s.shape}, got {state.shape}")
        self._s[:] = state
