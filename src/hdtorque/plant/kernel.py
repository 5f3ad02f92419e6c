"""Compiled plant programs: one signature for the linear and the physical plant.

A plant program is the tuple ``(io, pf, A, B, C, D, order, X, x, tmp)`` (see
:class:`hdtorque.plant.program.PlantProgram`): ``io`` the sensor, the D/A
converter and the kind flag; ``pf`` the parameters; ``A .. order`` the linear
plant's filter bank (a zero bank for the physical actuator); ``X`` the bank's
state; ``x`` the physical state and the D/A's held command; ``tmp`` scratch.
Every loop (closed, open, the bench) calls the same four kernels:

* :func:`plant_read`: motor angle and speed, load speed, input disturbance and
  the transmitted torque before the sensor;
* :func:`sensor_read`: the torque sensor (noise, resolution);
* :func:`dac_write`: the D/A converter (quantization, one-sample delay);
* :func:`plant_advance`: one sample period with the command held.

The sensor noise is a ziggurat (:func:`hdtorque.plant.normal_kernel.standard_normal`)
over numba's generator (MT19937 in the compiled thread), seeded by
:func:`sensor_seed` from ``io[IO_SEED]``: a closed-loop run, an open-loop run
and a bench with the same seed see the same noise sequence.
"""

import math

import numba as nb
import numpy as np

from .._jit import ERROR_MODEL, FASTMATH
from ..lti.kernels import bank_output, bank_update
from .layout import (
    IO_DAC_LSB,
    IO_DAC_RANGE,
    IO_DELAY,
    IO_KIND,
    IO_NOISE_STD,
    IO_RESOLUTION,
    IO_SEED,
    LP_NHARM,
    LP_Q0,
    LP_SPEED,
    LP_STEP,
    LP_T_STEP,
    PLANT_LINEAR,
    PP_GEAR,
    X_HELD,
)
from .normal_kernel import random_state, standard_normal_at
from .physical_kernel import physical_advance, physical_measure_cached, physical_motion

__all__ = ["FASTMATH", "TWO_PI", "quantize", "quantize_step", "linear_disturbance", "sensor_seed",
           "sensor_read", "dac_write", "plant_read", "plant_advance", "plant_mean_speed",
           "bench_read", "bench_apply", "run_open_loop"]

TWO_PI = 2.0 * math.pi


# no fast math: as the D/A rounds
@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, forceinline=True)
def quantize(u, bits, full_scale):
    """D/A quantization of ``u`` (Nm) to ``bits`` over +- ``full_scale`` (0 bits: ideal)."""
    if bits <= 0:
        return u
    return quantize_step(u, 2.0 * full_scale / (2.0 ** bits), full_scale)


# no fast math: as the D/A rounds
@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, forceinline=True)
def quantize_step(u, lsb, full_scale):
    """:func:`quantize` given its step ``lsb`` = 2 ``full_scale`` / 2^bits (> 0), Nm."""
    if u > full_scale - lsb:
        u = full_scale - lsb
    elif u < -full_scale:
        u = -full_scale
    return math.floor(u / lsb + 0.5) * lsb


@nb.njit(cache=True, error_model=ERROR_MODEL)
def linear_disturbance(lp, t, q):
    """Input disturbance of the linear plant, Nm (layout ``LP_*``)."""
    d = lp[LP_STEP] if t >= lp[LP_T_STEP] else 0.0
    nh = int(lp[LP_NHARM])
    o = LP_NHARM + 1
    for i in range(nh):
        d += lp[o + 3 * i + 1] * math.cos(lp[o + 3 * i] * q + lp[o + 3 * i + 2])
    o += 3 * nh
    ns = int(lp[o])
    o += 1
    for i in range(ns):
        d += lp[o + 3 * i] * math.sin(TWO_PI * lp[o + 3 * i + 1] * t + lp[o + 3 * i + 2])
    return d


@nb.njit(cache=True, error_model=ERROR_MODEL)
def sensor_seed(io):
    """Seed the sensor-noise generator from ``io[IO_SEED]``."""
    np.random.seed(int(io[IO_SEED]))  # noqa: NPY002 (numba's per-thread generator)


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH, forceinline=True)
def sensor_read(io, y_true, rng=None):
    """Torque sensor: ``y_true`` plus noise, rounded to the resolution, Nm.

    One standard-normal draw per call when the noise is on (std ``io[IO_NOISE_STD]``,
    Nm), none otherwise, from the generator ``rng``
    (:func:`~.normal_kernel.random_state`, taken once per loop; None: this thread's).
    """
    y = y_true
    if io[IO_NOISE_STD] > 0.0:
        y += io[IO_NOISE_STD] * standard_normal_at(random_state() if rng is None else rng)
    res = io[IO_RESOLUTION]
    if res > 0.0:
        y = math.floor(y / res + 0.5) * res
    return y


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH, forceinline=True)
def dac_write(io, x, u):
    """D/A converter: quantize ``u`` and return the command applied over the next period.

    With a one-sample computation delay the command applied is the one
    written at the previous sample (held in ``x[X_HELD]``).
    """
    lsb = io[IO_DAC_LSB]  # (the step computed once, in sensor_array)
    u_q = quantize_step(u, lsb, io[IO_DAC_RANGE]) if lsb > 0.0 else u
    u_apply = x[X_HELD] if io[IO_DELAY] > 0.5 else u_q
    x[X_HELD] = u_q
    return u_apply


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH, forceinline=True)
def plant_read(io, pf, A, B, C, D, order, X, x, t):
    """What the plant gives at time ``t`` before the sensor.

    Returns
    -------
    q, speed, load_speed, d, y_free
        Motor angle (rad), motor speed (rad/s), load speed (rad/s; 0 for the
        linear plant), input disturbance (Nm; 0 for the physical actuator,
        whose ripple is internal) and the transmitted torque without the
        direct feedthrough of the current command (Nm).
    """
    if io[IO_KIND] == PLANT_LINEAR:
        q = pf[LP_Q0] + pf[LP_SPEED] * t
        return q, pf[LP_SPEED], 0.0, linear_disturbance(pf, t, q), bank_output(
            A, B, C, D, order, X, np.int64(0), 0.0)
    q, speed, load_speed = physical_motion(pf, x)
    return q, speed, load_speed, 0.0, physical_measure_cached(pf, x)


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH, forceinline=True)
def plant_advance(io, pf, A, B, C, D, order, X, x, tmp, u, d, r, dt, ideal):
    """Advance the plant over one period with ``u`` (Nm) held and the disturbance ``d``."""
    if io[IO_KIND] == PLANT_LINEAR:
        bank_update(A, B, C, D, order, X, np.int64(0), u + d, tmp)
    else:
        physical_advance(pf, x, u, r, dt, ideal)


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH)
def bench_read(plant, t):
    """Sensed torque (Nm) and motor angle (rad) of a plant program at time ``t``."""
    io, pf, A, B, C, D, order, X, x, tmp = plant
    q, _, _, _, y_free = plant_read(io, pf, A, B, C, D, order, X, x, t)
    return sensor_read(io, y_free, random_state()), q


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH)
def bench_apply(plant, u, dt):
    """Write ``u`` (Nm) to the D/A converter and advance one period."""
    io, pf, A, B, C, D, order, X, x, tmp = plant
    u_apply = dac_write(io, x, u)
    plant_advance(io, pf, A, B, C, D, order, X, x, tmp, u_apply, 0.0, 0.0, dt, False)


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH)
def run_open_loop(plant, u, dt, y):
    """Apply ``u`` sample by sample through the D/A; write the sensed torque into ``y``.

    The sensor is seeded first, so that a run is reproducible.
    """
    io, pf, A, B, C, D, order, X, x, tmp = plant
    sensor_seed(io)
    rng = random_state()
    for k in range(u.shape[0]):
        t = k * dt
        q, _, _, d, y_free = plant_read(io, pf, A, B, C, D, order, X, x, t)
        u_apply = dac_write(io, x, u[k])
        y_true = y_free
        if D[0] != 0.0:
            y_true += D[0] * (u_apply + d)
        y[k] = sensor_read(io, y_true, rng)
        plant_advance(io, pf, A, B, C, D, order, X, x, tmp, u_apply, d, 0.0, dt, False)


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=FASTMATH, forceinline=True)
def plant_mean_speed(io, pf, speed, load_speed):
    """Motor speed without the kinematic error's ripple, rad/s (load speed x N when physical)."""
    if io[IO_KIND] == PLANT_LINEAR:
        return speed
    return load_speed * pf[PP_GEAR]
