"""The compiled C export closed in the loop with the simulated physical actuator.

A Python loop over samples, as :func:`hdtorque.sim.core.run_loop` does it: the
plant's compiled steps (:mod:`hdtorque.plant.physical_kernel`) and the
reference of the simulator, the controller the C library through ctypes.
Sensor noise (numpy's generator, seeded), sensor quantization, the D/A
converter's quantization and the computation delay follow the actuator's
parameters.
"""

from __future__ import annotations

import math

import numpy as np

from hdtorque.plant.physical_kernel import physical_advance, physical_measure, physical_motion
from hdtorque.sim.core import reference

TWO_PI = 2.0 * math.pi


def _quantize(u, bits, full_scale):
    if bits <= 0:
        return u
    lsb = 2.0 * full_scale / (2.0 ** bits)
    u = min(max(u, -full_scale), full_scale - lsb)
    return math.floor(u / lsb + 0.5) * lsb


def run_closed_loop(ctrl, actuator, ref, n: int, dt: float, *, wrapped: bool):
    """Run ``n`` samples; returns (t, q_m, e) as arrays.

    ``wrapped``: pass q_m reduced to [0, 2 pi) (computed in double precision, as an
    encoder's single-turn reading), the turns counted inside the controller.
    """
    prog = actuator.program(dt)
    pp, x = prog.pf, prog.x0.copy()
    p = actuator.params
    rng = np.random.default_rng(p.seed)
    rp = ref.array()
    t_out, q_out, e_out = np.zeros(n), np.zeros(n), np.zeros(n)
    u_held = 0.0
    for k in range(n):
        t = k * dt
        q, _, _ = physical_motion(pp, x)
        y = physical_measure(pp, x)
        if p.sensor_noise > 0:
            y += p.sensor_noise * rng.standard_normal()
        if p.sensor_resolution > 0:
            y = math.floor(y / p.sensor_resolution + 0.5) * p.sensor_resolution
        r = reference(rp, t, q)
        qc = q - TWO_PI * math.floor(q / TWO_PI) if wrapped else q
        u = _quantize(float(ctrl.step(r, y, qc)), p.dac_bits, p.dac_range)
        u_apply = u_held if p.delay_samples > 0 else u
        u_held = u
        t_out[k], q_out[k], e_out[k] = t, q, r - y
        physical_advance(pp, x, u_apply, r, dt, False)
    return t_out, q_out, e_out
