"""Plant programs: the frozen arrays a compiled loop runs a plant from.

Both plants (:class:`~hdtorque.plant.LinearPlant`, the
:class:`~hdtorque.plant.PhysicalActuator`) build the same
:class:`PlantProgram` with ``program(dt)``; the kernels in
:mod:`hdtorque.plant.kernel` branch on its kind flag only.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..lti.kernels import make_bank
from .layout import (
    IO_DAC_BITS,
    IO_DAC_LSB,
    IO_DAC_RANGE,
    IO_DELAY,
    IO_KIND,
    IO_NOISE_STD,
    IO_RESOLUTION,
    IO_SEED,
    N_IO,
    N_X,
    N_XS,
    PLANT_LINEAR,
    X_LA,
    X_QA,
    X_QSC,
)

__all__ = ["PlantProgram", "sensor_array"]


def sensor_array(kind: int, *, noise: float = 0.0, resolution: float = 0.0, dac_bits: int = 0,
                 dac_range: float = 1.0, delay: int = 0, seed: int = 0) -> np.ndarray:
    """The ``io`` array: sensor (rms noise Nm, resolution Nm), D/A (bits, +- range Nm),
    delay (samples), noise seed and the plant kind."""
    io = np.zeros(N_IO)
    io[IO_NOISE_STD] = noise
    io[IO_RESOLUTION] = resolution
    io[IO_DAC_BITS] = dac_bits
    io[IO_DAC_RANGE] = dac_range
    io[IO_DAC_LSB] = 2.0 * dac_range / 2.0 ** dac_bits if dac_bits > 0 else 0.0  # as quantize
    io[IO_DELAY] = delay
    io[IO_SEED] = seed
    io[IO_KIND] = kind
    return io


@dataclasses.dataclass(frozen=True, eq=False)
class PlantProgram:
    """A plant as the compiled loops see it (layout in :mod:`hdtorque.plant.layout`).

    Attributes
    ----------
    io : ndarray
        Sensor, D/A converter, delay, seed and the kind flag (``IO_*``).
    pf : ndarray
        Parameters: the physical actuator's (``PP_*``) or the linear plant's
        disturbance (``LP_*``).
    bank : tuple
        ``(A, B, C, D, order)``: the linear plant's discrete realization (a
        zero first-order bank for the physical actuator).
    x0 : ndarray
        Initial state ``x`` (physical state and the D/A's held command).
    dt : float
        Sample period, s.
    initial_speed : float
        Initial motor speed, rad/s (signed).
    slowest_speed : float, optional
        Lowest |motor speed| of the run, rad/s, when the speed is imposed to
        change (a dynamometer's speed steps); sizes a run of N revolutions.
    """

    io: np.ndarray
    pf: np.ndarray
    bank: tuple
    x0: np.ndarray
    dt: float
    initial_speed: float
    slowest_speed: float | None = None

    @property
    def kind(self) -> int:
        """``PLANT_LINEAR`` or ``PLANT_PHYSICAL``."""
        return int(self.io[IO_KIND])

    @property
    def linear(self) -> bool:
        """True for a linear plant."""
        return self.kind == PLANT_LINEAR

    def arrays(self, *, ideal_tracking: bool = False) -> tuple:
        """Fresh ``(io, pf, A, B, C, D, order, X, x, tmp)`` for one run (state at its start)."""
        from .layout import IO_IDEAL_TRACKING

        A, B, C, D, order = self.bank
        io = self.io.copy()
        io[IO_IDEAL_TRACKING] = 1.0 if ideal_tracking else 0.0
        return (io, self.pf, A, B, C, D, order, np.zeros_like(B), self.x0.copy(),
                np.zeros(A.shape[1]))


def zero_bank():
    """The first-order zero bank of a plant without a linear part."""
    return make_bank([])


def state(x_physical=None) -> np.ndarray:
    """A program state ``x`` from the physical state (zeros if None) and a zero held command."""
    x = np.zeros(N_XS)
    x[X_QSC] = np.nan  # no sin / cos of q_m cached yet
    x[X_QA] = np.nan  # no anchor of the rotated sin / cos yet (the first call sets one)
    x[X_LA] = np.nan
    if x_physical is not None:
        x[:N_X] = x_physical
    return x
