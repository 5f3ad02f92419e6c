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
from ..lti.kernels import make_bank
from . import kind_table, layout, schema
from .kernels import controller_step
from .layout import (
    I_KIND,
    I_LEAD,
    I_NGRID,
    I_NMAP,
    I_NORD,
    I_NSPEED,
    I_SCHED,
    I_STORE,
    N_FIXED_FLOATS,
    N_INTS,
    N_WORK,
    P_DT,
    P_GAIN,
    P_LEAK,
    P_MAP_HI,
    P_MAP_LO,
    P_SCHED_FORGET,
    P_SCHED_RIDGE,
    P_SCHED_SPEED,
    P_SCHED_TORQUE,
    P_SPEED_ALPHA,
    P_WMAX,
    S_NUPD,
    W_DHAT,
    W_UFB,
    W_UFF,
    floats_size,
    state_size,
)
from .stages import STORE_TABLE

__all__ = ["ControllerProgram", "Controller", "Schedule", "build_program"]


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


def build_program(name: str, realizations, dt: float, *, orders=(), gain_speeds=(0.0,),
                  gain_re=None, gain_im=None, n_grid: int = 0, lead_cells: int = 0,
                  gain: float = 0.0, alpha_kernel=None, leak: float = 0.0,
                  map_bins: int = 0, map_range=(0.0, 0.0), bound: float = 1e9,
                  schedule: Schedule | None = None) -> ControllerProgram:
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
    fixed = np.zeros(N_FIXED_FLOATS)
    fixed[P_DT] = dt
    fixed[P_GAIN] = gain
    fixed[P_LEAK] = leak
    fixed[P_WMAX] = bound
    fixed[P_MAP_LO], fixed[P_MAP_HI] = map_range
    if schedule is not None:
        fixed[P_SCHED_FORGET] = schedule.forgetting
        fixed[P_SCHED_RIDGE] = schedule.ridge
        fixed[P_SCHED_SPEED] = schedule.speed_scale
        fixed[P_SCHED_TORQUE] = schedule.torque_scale
        tau = schedule.speed_filter_s
        fixed[P_SPEED_ALPHA] = min(dt / tau, 1.0) if tau > 0 else 1.0
    if alpha_kernel is None:
        alpha_kernel = np.zeros(n_grid)
        if n_grid:
            alpha_kernel[0] = 1.0
    alpha_kernel = np.asarray(alpha_kernel, float)
    if alpha_kernel.shape != (n_grid,):
        raise ValueError(f"alpha_kernel must have length n_grid = {n_grid}")
    blocks = {"orders": np.asarray(orders, float), "gain_speeds": speeds, "gain_re": kre.ravel(),
              "gain_im": kim.ravel(), "alpha": alpha_kernel}
    floats = np.zeros(floats_size(ints))
    floats[:N_FIXED_FLOATS] = fixed
    for b in schema.BLOCKS:
        if b.array == "floats":
            start = getattr(layout, "off_" + b.name)(ints)
            floats[start:start + schema.block_length(b, ints)] = blocks[b.name]
    n_state = state_size(ints)
    bank = make_bank(list(realizations))
    return ControllerProgram(name, bank, ints, floats, np.zeros(n_state), dt, orders)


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
        self._tmp = np.zeros(program.bank[1].shape[1])

    @property
    def dt(self) -> float:
        """Sample period the controller was designed for, s."""
        return self.program.dt

    def reset(self) -> None:
        """Return to the initial state (filters at rest, nothing learned)."""
        self._X[:] = 0.0
        self._s[:] = self.program.state0
        self._work[:] = 0.0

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
