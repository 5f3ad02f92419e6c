"""Benchmark: hdtorque's compiled closed loop against the same loop in python-control.

``make bench`` runs this script. The loop is IMC (default design) on the
physical actuator (deterministic: no sensor noise, no quantization) tracking
the quasi-constant reference r = -35.4 sin(q_m/N) from -11.4 rps:

(a) hdtorque: :func:`hdtorque.simulate` (compiled core, compilation excluded);
(b) python-control: two discrete ``control.nlsys`` blocks with the plant in
    plain Python, ``control.interconnect`` and ``control.input_output_response``
    (see ``benchmarks/pycontrol_loop.py``).

Checks that the two trajectories of the measured torque agree to 1e-9
(max |y_a - y_b| / max |y_b|), then reports the wall time of each path over the
same simulated time, the speed-up (python-control / hdtorque) and hdtorque's
real-time factor on a longer run. Writes ``out/bench.json``; exits with 1 when
the trajectories disagree (missed speed targets are reported, not fatal).

Usage::

    .venv/bin/python benchmarks/run.py [--duration 2.0] [--long 20.0]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import sys
import time
from pathlib import Path

import control
import numba
import numpy as np
import pycontrol_loop

import hdtorque
from hdtorque.controllers import ImcParams, design_imc
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator
from hdtorque.sim import Reference, simulate

TOLERANCE = 1e-9
TARGET_REAL_TIME = 400.0
TARGET_SPEEDUP = 500.0
OUT = Path(__file__).resolve().parents[1] / "out" / "bench.json"


def _setup():
    params = dataclasses.replace(ActuatorParams(), sensor_noise=0.0, sensor_resolution=0.0,
                                 dac_bits=0)
    return PhysicalActuator(params), design_imc(ImcParams()), Reference.quasi_constant()


def _best_hdtorque(act, design, ref, duration, repeats, *, trace=True):
    """Best-of-``repeats`` run of :func:`simulate` (its ``wall_s`` excludes compilation)."""
    best = None
    for _ in range(repeats):
        res = simulate(act, design, ref, duration=duration, trace=trace)
        if best is None or res.wall_s < best.wall_s:
            best = res
    return best


def _best_pycontrol(act, design, ref, n_samples, repeats):
    loop, x0 = pycontrol_loop.closed_loop(act, design, ref)
    best_wall, resp = np.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        resp = pycontrol_loop.run(loop, x0, n_samples, design.dt)
        best_wall = min(best_wall, time.perf_counter() - t0)
    return resp, best_wall


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=2.0,
                    help="simulated time of the comparison run, s (>= 0.5; default 2)")
    ap.add_argument("--long", type=float, default=20.0,
                    help="simulated time of hdtorque's real-time-factor run, s (default 20)")
    ap.add_argument("--repeats", type=int, default=10,
                    help="hdtorque repeats of the comparison run, best taken (default 10)")
    ap.add_argument("--long-repeats", type=int, default=10,
                    help="repeats of the long run, best taken (default 10: 0.5 s of loop)")
    ap.add_argument("--pc-repeats", type=int, default=2, help="python-control repeats")
    ap.add_argument("--out", type=Path, default=OUT, help=f"JSON output (default {OUT})")
    args = ap.parse_args(argv)
    if args.duration < 0.5:
        ap.error(f"--duration must be >= 0.5 s, got {args.duration}")

    act, design, ref = _setup()
    dt = design.dt

    # (a) hdtorque, the comparison run
    res = _best_hdtorque(act, design, ref, args.duration, args.repeats)
    n = res.y.size
    sim_s = n * dt

    # (b) python-control over the same samples
    resp, pc_wall = _best_pycontrol(act, design, ref, n, args.pc_repeats)
    y_pc, u_pc, r_pc = resp.outputs[0], resp.outputs[1], resp.outputs[2]

    scale = float(np.max(np.abs(y_pc)))
    err_y = float(np.max(np.abs(res.y - y_pc))) / scale
    err_u = float(np.max(np.abs(res.u - u_pc))) / float(np.max(np.abs(u_pc)))
    err_r = float(np.max(np.abs(res.r - r_pc))) / float(np.max(np.abs(r_pc)))
    agree = bool(y_pc.shape == res.y.shape and np.all(np.isfinite(y_pc)) and err_y <= TOLERANCE)

    # hdtorque's real-time factor on a longer run (no trace: per-revolution metrics only)
    long = _best_hdtorque(act, design, ref, args.long, args.long_repeats, trace=False)

    speedup = pc_wall / res.wall_s
    rtf_long = long.real_time_factor
    summary = {
        "scenario": {"controller": "imc", "plant": "physical (no noise, no quantization)",
                     "reference": "quasi_constant", "initial_speed_rps": act.initial_speed_rps,
                     "dt_s": dt, "integrator": act.params.integrator,
                     "substeps": act.params.substeps},
        "agreement": {"samples": int(n), "sim_time_s": sim_s, "max_abs_y_nm": scale,
                      "rel_err_y": err_y,
                      "rel_err_u": err_u, "rel_err_r": err_r, "tolerance": TOLERANCE,
                      "pass": agree},
        "hdtorque": {"wall_s": res.wall_s, "repeats": args.repeats,
                     "real_time_factor": res.real_time_factor},
        "python_control": {"wall_s": pc_wall, "repeats": args.pc_repeats,
                           "real_time_factor": sim_s / pc_wall,
                           "us_per_sample": pc_wall / n * 1e6},
        "speedup": speedup,
        "long_run": {"sim_time_s": long.sim_time_s, "wall_s": long.wall_s,
                     "repeats": args.long_repeats, "real_time_factor": rtf_long,
                     "ns_per_sample": long.wall_s / long.samples * 1e9},
        "targets": {"real_time_factor": TARGET_REAL_TIME, "speedup": TARGET_SPEEDUP,
                    "real_time_met": bool(min(rtf_long, res.real_time_factor)
                                          >= TARGET_REAL_TIME),
                    "speedup_met": bool(speedup >= TARGET_SPEEDUP)},
        "environment": {"python": platform.python_version(), "numpy": np.__version__,
                        "numba": numba.__version__, "control": control.__version__,
                        "hdtorque": getattr(hdtorque, "__version__", "?"),
                        "machine": platform.machine(), "cpus": os.cpu_count()},
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(summary, indent=2) + "\n")

    def met(ok):
        return "met" if ok else "MISSED"

    print(f"IMC on the physical actuator, dt = {dt * 1e3:.4f} ms, {n} samples "
          f"({sim_s:.3f} s simulated)")
    print(f"  agreement  max|y_hd - y_pc| / max|y_pc| = {err_y:.2e} "
          f"(max|y| {scale:.1f} Nm; u {err_u:.1e}, r {err_r:.1e}), tolerance {TOLERANCE:.0e}: "
          f"{'PASS' if agree else 'FAIL'}")
    print(f"  hdtorque        {res.wall_s * 1e3:10.2f} ms  (best of {args.repeats}, "
          f"{res.real_time_factor:,.0f}x real time, target >= {TARGET_REAL_TIME:.0f}x: "
          f"{met(res.real_time_factor >= TARGET_REAL_TIME)})")
    print(f"  python-control  {pc_wall * 1e3:10.2f} ms  (best of {args.pc_repeats}, "
          f"{sim_s / pc_wall:.2f}x real time, {pc_wall / n * 1e6:.0f} us/sample)")
    print(f"  speed-up        {speedup:10,.0f}x   (target >= {TARGET_SPEEDUP:.0f}x: "
          f"{met(speedup >= TARGET_SPEEDUP)})")
    print(f"  real time       {rtf_long:10,.0f}x   ({long.sim_time_s:.1f} s simulated in "
          f"{long.wall_s * 1e3:.1f} ms, best of {args.long_repeats}; "
          f"target >= {TARGET_REAL_TIME:.0f}x: {met(rtf_long >= TARGET_REAL_TIME)})")
    print(f"  wrote {args.out}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
