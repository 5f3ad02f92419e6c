"""Torque references r(t, q_m) of the paper's experiments (section 3.3)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import paper
from .._validate import finite, positive
from .layout import (
    N_REF,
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
)

__all__ = ["Reference"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class Reference:
    """r = amp_q sin(q_m/N) + offset(q_m) + amp_t sin(2 pi f t + phase_t) + const, Nm.

    ``offset`` is ``offset_hi`` while q_m >= ``q_switch`` and ``offset_lo`` below;
    with ``cycles`` > 1 (and q_switch < 0) it alternates every |q_switch| of
    travel, hi-lo-hi-lo..., ``cycles`` times, then stays ``offset_lo``: eq. (18)
    repeated.

    Examples
    --------
    >>> Reference.quasi_constant().value(0.0, -math.pi * 100 / 2)
    35.4
    """

    amp_q: float = 0.0
    gear_ratio: float = paper.GEAR_RATIO
    offset_hi: float = 0.0
    offset_lo: float = 0.0
    q_switch: float = -math.inf
    amp_t: float = 0.0
    freq_t_hz: float = 0.0
    phase_t: float = 0.0
    const: float = 0.0
    cycles: int = 1

    def __post_init__(self):
        positive("gear_ratio", self.gear_ratio)
        for f in ("amp_q", "offset_hi", "offset_lo", "amp_t", "freq_t_hz", "phase_t", "const"):
            finite(f, getattr(self, f))
        if math.isnan(self.q_switch):
            finite("q_switch", self.q_switch, "rad")
        c = self.cycles
        if (isinstance(c, bool) or not isinstance(c, int | float) or not math.isfinite(c)
                or int(c) != c or c < 1):
            from ..errors import ParameterError

            raise ParameterError(f"cycles must be an integer >= 1, got {self.cycles!r}")

    @classmethod
    def quasi_constant(cls, gear_ratio: float = paper.GEAR_RATIO) -> Reference:
        """r = -35.4 sin(q_m/N) (section 3.3, Fig. 5)."""
        return cls(amp_q=-paper.RIPPLE_AMPLITUDE_REFERENCE_NM, gear_ratio=gear_ratio)

    @classmethod
    def variable_speed(cls, gear_ratio: float = paper.GEAR_RATIO, cycles: int = 1) -> Reference:
        """Eq. (18) (Fig. 6); ``cycles`` > 1 repeats its acceleration and deceleration."""
        return cls(amp_q=-paper.RIPPLE_AMPLITUDE_REFERENCE_NM, gear_ratio=gear_ratio,
                   offset_hi=-paper.VARIABLE_SPEED_OFFSET_NM,
                   offset_lo=paper.VARIABLE_SPEED_OFFSET_NM,
                   q_switch=paper.VARIABLE_SPEED_SWITCH_RAD, cycles=cycles)

    def array(self) -> np.ndarray:
        """Parameters for the compiled core."""
        a = np.zeros(N_REF)
        a[R_AMP_Q] = self.amp_q
        a[R_GEAR] = self.gear_ratio
        a[R_OFF_HI] = self.offset_hi
        a[R_OFF_LO] = self.offset_lo
        a[R_Q_SWITCH] = max(self.q_switch, -1e300)
        a[R_AMP_T] = self.amp_t
        a[R_FREQ_T] = self.freq_t_hz
        a[R_PHASE_T] = self.phase_t
        a[R_CONST] = self.const
        a[R_CYCLES] = self.cycles
        return a

    def value(self, t, q_m):
        """r at time t (s) and motor angle q_m (rad), vectorized."""
        q = np.asarray(q_m, float)
        if self.cycles > 1 and self.q_switch < 0:
            seg = np.floor(np.where(q <= 0, q / self.q_switch, 0.0))
            hi = (seg % 2 == 0) & (seg < 2 * self.cycles)
            off = np.where(q <= 0, np.where(hi, self.offset_hi, self.offset_lo),
                           np.where(q >= self.q_switch, self.offset_hi, self.offset_lo))
        else:
            off = np.where(q >= self.q_switch, self.offset_hi, self.offset_lo)
        r = (self.amp_q * np.sin(q / self.gear_ratio) + off
             + self.amp_t * np.sin(2 * math.pi * self.freq_t_hz * np.asarray(t) + self.phase_t)
             + self.const)
        return float(r) if np.ndim(r) == 0 else r
