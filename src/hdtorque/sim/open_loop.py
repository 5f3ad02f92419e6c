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

__all__ = ["run_open_loop", "open_loop_response", "ActuatorBench"]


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


class ActuatorBench:
    """The simulated actuator stepped one sample at a time, as hardware would be.

    ``read()`` returns what the sensors give now (torque with noise and
    resolution, Nm; motor angle, rad); ``apply(u)`` holds the command (through
    the D/A converter) for one sample period.

    Examples
    --------
    >>> from hdtorque.plant import PhysicalActuator
    >>> bench = ActuatorBench(PhysicalActuator(load="constant-speed"), dt=1.024e-4)
    >>> y, q_m = bench.read()
    >>> bench.apply(1.0)
    """

    def __init__(self, actuator, dt: float):
        from ..plant.physical_kernel import physical_motion

        self._motion = physical_motion
        self.dt = float(dt)
        self._pp, self._x, self._io = actuator.sim_arrays(self.dt)
        self._rng = np.random.default_rng(int(self._io[IO_SEED]))

    def read(self) -> tuple[float, float]:
        """Sensed torque (Nm) and motor angle (rad) at this sample."""
        y = physical_measure(self._pp, self._x)
        if self._io[IO_NOISE_STD] > 0:
            y += self._io[IO_NOISE_STD] * self._rng.standard_normal()
        res = self._io[IO_RESOLUTION]
        if res > 0:
            y = np.floor(y / res + 0.5) * res
        q, _, _ = self._motion(self._pp, self._x)
        return float(y), float(q)

    def apply(self, u: float) -> None:
        """Hold the command ``u`` (Nm) for one sample period."""
        u_q = _quantize(float(u), int(self._io[IO_DAC_BITS]), self._io[IO_DAC_RANGE])
        physical_advance(self._pp, self._x, u_q, 0.0, self.dt, False)
