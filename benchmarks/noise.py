"""Benchmark: the sensor noise's standard-normal draw, alone and in the simulator (issue 16).

1. ns per draw in a compiled loop (the sum of ``--draws`` draws) of
   (a) ``np.random.standard_normal()`` (numba's polar Box-Muller, the sensor's
       generator before the ziggurat),
   (b) :func:`hdtorque.plant.normal_kernel.standard_normal` (the ziggurat, the
       sensor's generator now),
   (c) ``np.random.random()`` alone (the uniform the ziggurat takes its bits from);
2. ns per sample of :func:`hdtorque.simulate` (no trace, 2 s simulated) for IMC
   (default design) on the default :class:`~hdtorque.plant.physical.PhysicalActuator`
   tracking the quasi-constant reference, with its sensor noise (0.01 Nm) on and
   with ``sensor_noise=0`` (the difference is the noise's cost per sample).

Every variant runs in turns, ``--repeats`` rounds; the best thread CPU time of
each is printed (compilation excluded).

Usage::

    .venv/bin/python benchmarks/noise.py [--repeats 15] [--draws 10000000]
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import time

import numba as nb
import numpy as np

from hdtorque.controllers import ImcParams, design_imc
from hdtorque.plant.normal_kernel import standard_normal
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator
from hdtorque.sim import Reference, simulate


# not cached: numba would not see a change of the kernels they inline
@nb.njit
def _sum_polar(n):
    acc = 0.0
    for _ in range(n):
        acc += np.random.standard_normal()  # noqa: NPY002 (numba's generator)
    return acc


@nb.njit
def _sum_ziggurat(n):
    acc = 0.0
    for _ in range(n):
        acc += standard_normal()
    return acc


@nb.njit
def _sum_uniform(n):
    acc = 0.0
    for _ in range(n):
        acc += np.random.random()  # noqa: NPY002
    return acc


def _best(loops: dict, repeats: int) -> dict:
    for f in loops.values():
        f()  # compile or load
    best = collections.defaultdict(lambda: np.inf)
    for _ in range(repeats):
        for name, f in loops.items():
            t0 = time.thread_time()
            f()
            best[name] = min(best[name], time.thread_time() - t0)
    return best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=15, help="rounds (default 15)")
    ap.add_argument("--draws", type=int, default=10_000_000, help="draws per loop (default 1e7)")
    args = ap.parse_args(argv)
    n = args.draws
    draws = {
        "np.random.standard_normal (old)": lambda: _sum_polar(n),
        "ziggurat standard_normal (new)": lambda: _sum_ziggurat(n),
        "np.random.random alone": lambda: _sum_uniform(n),
    }
    best = _best(draws, args.repeats)
    print(f"ns per draw (best thread CPU time of {args.repeats}, {n} draws):")
    for name in draws:
        print(f"  {name:34s} {best[name] / n * 1e9:7.2f}")

    params = ActuatorParams()
    acts = {f"noise on ({params.sensor_noise:g} Nm)": PhysicalActuator(params),
            "noise off (sensor_noise=0)": PhysicalActuator(
                dataclasses.replace(params, sensor_noise=0.0))}
    design, ref, duration = design_imc(ImcParams()), Reference.quasi_constant(), 2.0
    n_samples = round(duration / design.dt)
    runs = {name: (lambda a=a: simulate(a, design, ref, duration=duration, trace=False))
            for name, a in acts.items()}
    best = _best(runs, args.repeats)
    print(f"simulate, IMC, quasi-constant, default PhysicalActuator: ns per sample "
          f"(best thread CPU time of {args.repeats}, {n_samples} samples):")
    for name in runs:
        print(f"  {name:34s} {best[name] / n_samples * 1e9:7.1f}")
    on, off = (best[name] / n_samples * 1e9 for name in runs)
    print(f"  {'noise cost':34s} {on - off:7.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
