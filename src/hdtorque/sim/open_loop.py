"""Open-loop runs of the physical actuator: a command sequence in, the sensed torque out.

This is the identification experiment of section 2.1 on the simulated
actuator: the command is held by the D/A converter for one sample period and
the torque sensor (noise, resolution) is read at every sample.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ..controllers.kernels import FASTMATH
from ..plant.physical_kernel import physical_advance, physical_measure
from .core import _quantize
from .layout import IO_DAC_BITS, IO_DAC_RANGE, IO_NOISE_STD, IO_RESOLUTION, IO_SEED

__all__ = ["run_open_loop", "open_loop_response"]


@nb.njit(cache=True, _nrt=False, fastmath=FASTMATH)
def run_open_loop(pp, px, io, u, dt, y):
    """Apply ``u`` sample by sample; write the sensed torque into ``y``."""
    np.random.seed(int(io[IO_SEED]))  # noqa: NPY002 (numba's per-thread generator)
    noise = io[IO_NOISE_STD]
    res = io[IO_RESOLUTION]
    bits = int(io[IO_DAC_BITS])
    full = io[IO_DAC_RANGE]
    for k in range(u.shape[0]):
        v = physical_measure(pp, px)
        if noise > 0.0:
            v += noise * np.random.standard_normal()  # noqa: NPY002
        if res > 0.0:
            v = np.floor(v / res + 0.5) * res
        y[k] = v
        physical_advance(pp, px, _quantize(u[k], bits, full), 0.0, dt, False)


def open_loop_response(actuator, u, dt: float) -> np.ndarray:
    """Sensed torque (Nm) of ``actuator`` driven open loop by the command ``u`` (Nm).

    Parameters
    ----------
    actuator : PhysicalActuator
        With the load it is to be identified against (``"clamped"`` or
        ``"constant-speed"``: a turning motor keeps Coulomb friction out of its
        sticking region, as on a test bench).
    u : array_like
        Command at the D/A converter, one value per sample, Nm.
    dt : float
        Sample period, s.
    """
    pp, px, io = actuator.sim_arrays(dt)
    u = np.ascontiguousarray(u, float)
    y = np.empty_like(u)
    run_open_loop(pp, px, io, u, float(dt), y)
    return y
