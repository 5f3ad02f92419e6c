"""Open-loop runs of a plant: a command sequence in, the sensed torque out.

This is the identification experiment of section 2.1 on the simulated
actuator: the command goes through the D/A converter (quantization, delay)
and is held for one sample period; the torque sensor (noise, resolution) is
read at every sample. The closed loop, :func:`open_loop_response` and
:class:`ActuatorBench` share one plant program and one sensor / D-A kernel
(:mod:`hdtorque.plant.kernel`), and one noise generator.
"""

from __future__ import annotations

import numpy as np

from ..plant.kernel import bench_apply, bench_read, run_open_loop, sensor_seed

__all__ = ["run_open_loop", "open_loop_response", "ActuatorBench"]


def _program(plant, dt):
    return plant if hasattr(plant, "arrays") else plant.program(float(dt))


def open_loop_response(actuator, u, dt: float) -> np.ndarray:
    """Sensed torque (Nm) of ``actuator`` driven open loop by the command ``u`` (Nm).

    Parameters
    ----------
    actuator : PhysicalActuator, LinearPlant or PlantProgram
        With the load it is to be identified against (``"clamped"`` or
        ``"constant-speed"``: a turning motor keeps Coulomb friction out of its
        sticking region, as on a test bench).
    u : array_like
        Command at the D/A converter, one value per sample, Nm.
    dt : float
        Sample period, s.
    """
    plant = _program(actuator, dt).arrays()
    u = np.ascontiguousarray(u, float)
    y = np.empty_like(u)
    run_open_loop(plant, u, float(dt), y)
    return y


class ActuatorBench:
    """The simulated actuator stepped one sample at a time, as hardware would be.

    ``read()`` returns what the sensors give now (torque with noise and
    resolution, Nm; motor angle, rad); ``apply(u)`` writes the command to the
    D/A converter and holds it for one sample period. Sensor and D/A are the
    simulator's compiled kernels: a bench driven by ``Controller.step`` gives
    the same samples as :func:`hdtorque.simulate` with the same seed (the noise
    comes from numba's generator of the calling thread, seeded when the bench
    is made; do not interleave another simulation in that thread).

    Examples
    --------
    >>> from hdtorque.plant import PhysicalActuator
    >>> bench = ActuatorBench(PhysicalActuator(load="constant-speed"), dt=1.024e-4)
    >>> y, q_m = bench.read()
    >>> bench.apply(1.0)
    """

    def __init__(self, actuator, dt: float):
        self.dt = float(dt)
        self._plant = _program(actuator, self.dt).arrays()
        self._k = 0
        sensor_seed(self._plant[0])

    def read(self) -> tuple[float, float]:
        """Sensed torque (Nm) and motor angle (rad) at this sample."""
        y, q = bench_read(self._plant, self._k * self.dt)
        return float(y), float(q)

    def apply(self, u: float) -> None:
        """Write the command ``u`` (Nm) to the D/A converter and advance one sample period."""
        bench_apply(self._plant, float(u), self.dt)
        self._k += 1
