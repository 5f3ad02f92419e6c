"""Benchmark: where ``make bench``'s loop spends its time, in ns per sample (issue 16).

Loops over the bench's setup (``benchmarks/run.py``: IMC on the physical
actuator without noise or quantization, 2 s simulated), each adding one part
of the closed loop to the one before, compiled here from the package's own
kernels (inlined as in the simulator):

A. the plant alone (``plant.kernel.run_open_loop`` under a constant command);
B. the plant in closed loop with u = -0.001 y (a feedback of no cost);
C. the plant and the IMC controller kernel (``feedback_output`` / ``_update``);
D. C with the reference r = -35.4 sin(q_m / N) (``sim.core._reference_sq``);
E. D with the per-revolution metrics (``sim.revolutions.revolution_record``, as the simulator);
F. the simulator's loop (``hdtorque.simulate``, no trace).

The loops run in turns, ``--repeats`` rounds; the best thread CPU time of
each is printed (CPU time depends less than wall time on what else the
machine runs). The parts do not add up: the loop is mostly bound by the
latency of the plant's RK4 stages, and what runs beside it overlaps in part.

Usage::

    .venv/bin/python benchmarks/breakdown.py [--repeats 15]
"""

from __future__ import annotations

import argparse
import collections
import time

import numba as nb
import numpy as np
import run as bench

from hdtorque.controllers.kernels import feedback_output, feedback_update
from hdtorque.plant.kernel import dac_write, plant_advance, plant_read, run_open_loop, sensor_read
from hdtorque.plant.physical_kernel import sincos_anchored
from hdtorque.sim import simulate
from hdtorque.sim.core import _reference_sq
from hdtorque.sim.revolutions import metrics_state, revolution_record
from hdtorque.sim.run import controller_arrays


@nb.njit(cache=True, _nrt=False)
def _closed(plant, ctrl, n, dt, rp, lp, part, macc, rows):
    """Closed loop with the parts up to ``part`` (1: trivial feedback ... 4: metrics)."""
    io, pf, A, B, C, D, order, X, x, tmp = plant
    cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, ctmp = ctrl
    acc = 0.0
    n_rows = 0
    for k in range(n):
        t = k * dt
        q, _, _, d, y_free = plant_read(io, pf, A, B, C, D, order, X, x, t)
        r = 0.0
        if part >= 3:
            sq, _ = sincos_anchored(q / rp[1], lp, np.int64(0))
            r = _reference_sq(rp, t, q, sq)
        y = sensor_read(io, y_free)
        if part >= 2:
            u = feedback_output(cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, r, y, q, ctmp)
            feedback_update(cA, cB, cC, cD, corder, cX, cf, ci, cs, cwork, r, y, q, ctmp)
        else:
            u = -0.001 * y
        if part >= 4:
            n_rows = revolution_record(macc, rows, n_rows, k, q, r - y, dt)
        acc += y
        plant_advance(io, pf, A, B, C, D, order, X, x, tmp, dac_write(io, x, u), d, r, dt,
                      False)
    return acc


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=15, help="rounds (default 15)")
    args = ap.parse_args(argv)
    act, design, ref = bench._setup()
    dt = design.dt
    program, pprog, rp = design.program(), act.program(dt), ref.array()
    n = round(2.0 / dt)
    u, y = np.full(n, 1.0), np.empty(n)

    def closed(part):
        return lambda: _closed(pprog.arrays(), controller_arrays(program), n, dt, rp,
                               np.full(3, np.nan), part, metrics_state(6),
                               np.empty((64, 10)))

    loops = {
        "A plant alone": lambda: run_open_loop(pprog.arrays(), u, dt, y),
        "B + trivial feedback": closed(1),
        "C + IMC kernel": closed(2),
        "D + reference": closed(3),
        "E + revolution metrics": closed(4),
        "F simulate (no trace)": lambda: simulate(act, design, ref, duration=2.0, trace=False),
    }
    for f in loops.values():
        f()  # compile or load
    best = collections.defaultdict(lambda: np.inf)
    for _ in range(args.repeats):
        for name, f in loops.items():
            t0 = time.thread_time()
            f()
            best[name] = min(best[name], time.thread_time() - t0)
    print(f"ns per sample (best thread CPU time of {args.repeats}, {n} samples):")
    for name in loops:
        print(f"  {name:24s} {best[name] / n * 1e9:7.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
