"""Benchmark: accuracy of the physical plant's integrators against RK4 with 32 sub-steps.

Closed loop with IMC (default design), no sensor noise nor quantization, on
(a) the bench's run (pendulum, quasi-constant reference, 11.4 rps, 2 s);
(b) the pendulum at 5, 11.4, 20, 35 and 60 rps (6 revolutions);
(c) the clamped load (10 Nm + 3 Nm at 4 Hz, 0.5 s) and the dynamometer at
11.4 rps and 10 Nm; (d) the dynamometer at 14, 30 and 47 Nm (the spring's
breakpoints at 14 and 48 Nm: crossings under the ripple, and a segment
between them). For ``plant.integrator`` rk4 and exponential (one step per
sample each) it prints max |y - y_ref| (Nm) and the largest difference of the
error's order-1, 2 and 4 amplitudes (Nm) over the last three revolutions.

Usage::

    .venv/bin/python benchmarks/plant_accuracy.py
"""

from __future__ import annotations

import dataclasses

import numpy as np

from hdtorque.controllers import design_imc
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator
from hdtorque.sim import Reference, simulate

BASE = dataclasses.replace(ActuatorParams(), sensor_noise=0.0, sensor_resolution=0.0, dac_bits=0)
ORDERS = (1, 2, 4)


def _run(design, integrator, substeps, load, rps, ref, **kw):
    p = dataclasses.replace(BASE, integrator=integrator, substeps=substeps)
    return simulate(PhysicalActuator(p, initial_speed_rps=-rps, load=load), design, ref, **kw)


def _amplitudes(res):
    return np.array([[rv.order_amplitude_nm[m] for m in ORDERS] for rv in res.revolutions[-3:]])


def case(design, label, load, rps, ref, **kw):
    """Print one scenario's line."""
    fine = _run(design, "rk4", 32, load, rps, ref, **kw)
    line = f"{label:34s}"
    for integrator in ("rk4", "exponential"):
        res = _run(design, integrator, 1, load, rps, ref, **kw)
        line += f" | {integrator[:3]}: max|dy| {np.max(np.abs(res.y - fine.y)):.2e}"
        if fine.revolutions:
            da = np.max(np.abs(_amplitudes(res) - _amplitudes(fine)), axis=0)
            line += "".join(f" dA{m} {v:.1e}" for m, v in zip(ORDERS, da, strict=True))
    print(line, flush=True)


def main() -> int:
    design = design_imc()
    qc = Reference.quasi_constant()
    case(design, "bench (pendulum 11.4 rps, 2 s)", "pendulum", 11.4, qc, duration=2.0)
    for rps in (5, 11.4, 20, 35, 60):
        case(design, f"pendulum {rps} rps, 6 rev", "pendulum", rps, qc, revolutions=6)
    case(design, "clamped, 10 Nm + 3 Nm at 4 Hz", "clamped", 0.0,
         Reference(const=10.0, amp_t=3.0, freq_t_hz=4.0), duration=0.5)
    for torque in (10.0, 14.0, 30.0, 47.0):
        case(design, f"constant-speed 11.4 rps, {torque:g} Nm", "constant-speed", 11.4,
             Reference(const=torque), revolutions=6)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
