"""What every controller kind module declares, and the parameters kinds share.

A kind module defines a :class:`ControllerKind`: its name, its parameter
record (a frozen keyword-only dataclass of :func:`~hdtorque.controllers.params.param`
fields), its runtime :class:`~hdtorque.controllers.stages.Stages` and its
design hooks. The shared records below hold the parameters several kinds
read (IMC loop, DOB, learning bounds); a kind's record subclasses the one it
extends, so each field is declared once.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np

from ... import paper
from ...lti.realize import METHODS
from ..imc import DEFAULT_WC, DT_RULES, WC_RULES
from ..params import (
    BelowNyquist,
    Integer,
    Interval,
    NonNegative,
    OneOf,
    Orders,
    Positive,
    param,
    validate,
)
from ..stages import Stages

__all__ = ["ControllerKind", "SafetyParams", "ImcLoopParams", "DobParams", "LearnerParams",
           "FourierParams", "TableParams", "alpha_of_order", "alpha_kernel"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class SafetyParams:
    """The runtime's guard, command limit and learning supervisor: one spec for every kind.

    Shared by every kind (issue 12): the compiled guard
    (:mod:`hdtorque.controllers.guard_kernel`) refuses impossible samples and
    faults, the command never leaves +-``max_command_nm``, and the supervisor
    (:mod:`hdtorque.controllers.supervisor_kernel`) halves, then resets, a
    learned order that grows.
    """

    max_command_nm: float = param(60.0, "Nm", "limit of every command (the built-in actuator's "
                                  "D/A range)", Positive(), kind="every kind")
    max_measurement_nm: float = param(120.0, "Nm", "largest valid |y|; beyond it a sample is "
                                      "invalid (and |r| is clipped to it)", Positive(),
                                      kind="every kind")
    max_speed_rps: float = param(120.0, "rev/s", "largest motor speed: a q_m step above "
                                 "max_speed x dt x 2 pi x 1.5 is impossible", Positive(),
                                 kind="every kind")
    fault_ms: float = param(10.0, "ms", "consecutive invalid samples that make a fault (the "
                            "command then ramps to zero within 10 ms)", Positive(),
                            kind="every kind")
    stuck_ms: float = param(20.0, "ms", "a y bit-identical this long while the command changes "
                            "is invalid", Positive(), kind="every kind")
    supervisor_revolutions: int = param(3, "-", "consecutive revolutions of a growing error (or "
                                        "of weights at their bound) that trip the supervisor "
                                        "(0: off)", Integer(0, 1000), kind="learning kinds")
    supervisor_jump: float = param(0.0, "-", "growth of the error in one revolution that trips "
                                   "the supervisor at once (0: off; 1.5 stops an over-inverting "
                                   "learner within a revolution, but also trips on some "
                                   "learners' first transient, e.g. dob-rlc-pc at constant "
                                   "speed 50 rev/s or on the pendulum at 45-59 rev/s)",
                                   NonNegative(), kind="learning kinds")

    __post_init__ = validate


@dataclasses.dataclass(frozen=True, kw_only=True)
class ImcLoopParams(SafetyParams):
    """The IMC real-time loop every kind runs (section 2.2)."""

    dt: float = param(paper.TS, "s", "sample period", *DT_RULES, source="paper: 0.1024 ms")
    wc: float = param(DEFAULT_WC, "rad/s", "IMC pole of Q_im = wc^4/(s+wc)^4, eq. (4)",
                      *WC_RULES)
    method: str = param("tustin", "-", "discretization of the controller: tustin, zoh, matched",
                        OneOf(METHODS))

    __post_init__ = validate


@dataclasses.dataclass(frozen=True, kw_only=True)
class DobParams(ImcLoopParams):
    """The disturbance observer Q_do, eq. (6)."""

    q_do_order: int = param(paper.Q_DO_ORDER, "-", "order of the Butterworth Q_do",
                            Integer(1, 12), source="paper: 4", kind="DOB kinds")
    q_do_cutoff_hz: float = param(paper.Q_DO_CUTOFF_HZ, "Hz", "cutoff of Q_do", BelowNyquist(),
                                  source="paper: 180 Hz", kind="DOB kinds")


@dataclasses.dataclass(frozen=True, kw_only=True)
class LearnerParams(DobParams):
    """Bounds of every learner."""

    leak: float = param(0.0, "-", "leakage of the learned state per revolution (0: none)",
                        Interval(0.0, 1.0, hi_open=True), kind="learning kinds")
    max_feedforward_nm: float = param(40.0, "Nm", "bound of each learned component (anti-windup "
                                      "for a stuck sensor or a broken loop)", Positive(),
                                      kind="learning kinds")


@dataclasses.dataclass(frozen=True, kw_only=True)
class FourierParams(LearnerParams):
    """Learners of cos/sin weights of given orders (dob-rlc, dob-afc)."""

    orders: tuple = param((2.0,), "cycles/rev", "learned orders of the Fourier forms", Orders(),
                          source="paper: [2]", kind="dob-rlc, dob-afc")


@dataclasses.dataclass(frozen=True, kw_only=True)
class TableParams(LearnerParams):
    """Learners of a table over the motor angle (dob-rlc-memory, rlc-error)."""

    memory_cells: int = param(64, "-", "table cells per motor revolution", Integer(8, 1 << 16),
                              kind="dob-rlc-memory, rlc-error")


@dataclasses.dataclass(frozen=True, kw_only=True)
class ControllerKind:
    """A registered controller kind.

    Attributes
    ----------
    name : str
        CLI name (``--set controller.name=...``).
    summary : str
        One line: what it is and where it comes from (paper section, reference).
    params : type
        Its parameter record (a subclass of :class:`ImcLoopParams`).
    stages : Stages
        What the compiled runtime runs for it.
    program : callable
        ``program(design) -> ControllerProgram``: the design's realizations
        and gains packed for the kernel.
    dob_cutoff_hz : callable
        ``(settings) -> Hz``: cutoff of the DOB filter the design realizes.
    orders : callable
        ``(settings) -> tuple``: learned orders (empty for none).
    gain_table : callable, optional
        ``(design, actuator) -> (speeds, gain)``: learning gain per (speed,
        order); default gain 1 (eq. (14)).
    alpha_response : callable, optional
        ``(settings, orders) -> ndarray``: alpha of a table learner at the orders.
    """

    name: str
    summary: str
    params: type
    stages: Stages
    program: Callable
    dob_cutoff_hz: Callable = lambda s: s.q_do_cutoff_hz
    orders: Callable = lambda s: ()
    gain_table: Callable | None = None
    alpha_response: Callable | None = None


def alpha_of_order(m, n_cells: int, a: float, m_c: float) -> np.ndarray:
    """Zero-phase alpha of the memory forms at order ``m`` (cycles per revolution).

    ``alpha(m) = [1 - 2a (1 - cos(2 pi m / n))] / (1 + (m / m_c)^4)``; the
    second factor is 1 when ``m_c = 0``. Orders above n/2 alias as on the grid.
    """
    m = np.abs(np.asarray(m, float))
    smooth = 1.0 - 2.0 * a * (1.0 - np.cos(2 * math.pi * m / n_cells))
    if m_c > 0:
        folded = np.minimum(np.mod(m, n_cells), n_cells - np.mod(m, n_cells))
        smooth = smooth / (1.0 + (folded / m_c) ** 4)
    return smooth


def alpha_kernel(n_cells: int, a: float, m_c: float) -> np.ndarray:
    """Circular convolution kernel (length n_cells) whose DFT is :func:`alpha_of_order`."""
    m = np.arange(n_cells)
    return np.real(np.fft.ifft(alpha_of_order(m, n_cells, a, m_c)))
