"""A linear plant with an input disturbance, y = P (u + d), eq. (2)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import paper
from .._validate import finite, nonnegative
from ..errors import DesignError, ParameterError
from ..lti.kernels import make_bank
from ..lti.realize import METHODS, discretize
from .layout import PLANT_LINEAR
from .program import PlantProgram, sensor_array, state

__all__ = ["Harmonic", "LinearPlant"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class Harmonic:
    """One term ``amplitude * cos(order * q_m + phase)`` of an angle-periodic disturbance.

    Parameters
    ----------
    order : float
        Cycles per motor revolution (> 0).
    amplitude : float
        Nm.
    phase : float
        rad.
    """

    order: float
    amplitude: float
    phase: float = 0.0

    def __post_init__(self):
        from .._validate import positive

        positive("order", self.order)
        finite("amplitude", self.amplitude, "Nm")
        finite("phase", self.phase, "rad")


@dataclasses.dataclass(frozen=True, kw_only=True)
class LinearPlant:
    """Linear plant y = P (u + d) with q_m advancing at a constant speed.

    Parameters
    ----------
    sys : control system or (zeros, poles, gain), optional
        Continuous plant P(s); default the paper's P_n, eq. (1).
    method : {"zoh", "tustin", "matched"}
        Discretization of P; ``"zoh"`` is exact for a command held by a D/A.
    speed_rps : float
        Motor speed, revolutions per second (signed).
    q0 : float
        Motor angle at t = 0, rad.
    harmonics : tuple of Harmonic
        Angle-periodic input disturbance d(q_m).
    step : float
        Input-disturbance step, Nm, applied from ``step_time`` s on.
    step_time : float
        s.
    sinusoids : tuple of (amplitude Nm, frequency Hz, phase rad)
        Time-periodic input disturbance.
    """

    sys: object = None
    method: str = "zoh"
    speed_rps: float = paper.INITIAL_SPEED_RPS
    q0: float = 0.0
    harmonics: tuple = ()
    step: float = 0.0
    step_time: float = 0.0
    sinusoids: tuple = ()

    def __post_init__(self):
        if self.method not in METHODS:
            raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {self.method!r}")
        finite("speed_rps", self.speed_rps, "rev/s")
        finite("q0", self.q0, "rad")
        finite("step", self.step, "Nm")
        nonnegative("step_time", self.step_time, "s")
        for h in self.harmonics:
            if not isinstance(h, Harmonic):
                raise ParameterError(f"harmonics must be Harmonic objects, got {h!r}")
        for s in self.sinusoids:
            if len(s) != 3:
                raise ParameterError(f"sinusoids must be (amplitude, freq_hz, phase), got {s!r}")

    def realization(self, dt: float):
        """Discrete realization of P at ``dt``."""
        sys = paper.nominal_plant() if self.sys is None else self.sys
        r = discretize(sys, dt, method=self.method, name="P")
        if np.any(np.abs(r.poles()) >= 1.0):
            raise DesignError("the linear plant must be stable for simulation: "
                              f"discrete poles {r.poles()} reach the unit circle")
        return r

    def program(self, dt: float) -> PlantProgram:
        """The plant program of the compiled loops: P's bank and the disturbance ``LP_*``.

        The sensor and D/A converter are ideal (no noise, no quantization, no delay).
        """
        bank = make_bank([self.realization(dt)])
        lp = [self.q0, 2 * math.pi * self.speed_rps, self.step, self.step_time,
              len(self.harmonics)]
        for h in self.harmonics:
            lp += [h.order, h.amplitude, h.phase]
        lp.append(len(self.sinusoids))
        for a, f, p in self.sinusoids:
            lp += [float(a), float(f), float(p)]
        return PlantProgram(sensor_array(PLANT_LINEAR), np.asarray(lp, float), bank, state(),
                            float(dt), 2 * math.pi * self.speed_rps)

    def sim_arrays(self, dt: float) -> PlantProgram:
        """Alias of :meth:`program`."""
        return self.program(dt)
