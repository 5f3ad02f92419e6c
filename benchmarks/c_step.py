"""Benchmark: one ``hdt_step`` of the exported C controller, timed in C (``make bench``).

Exports dob-rlc and dob-rlc-pc (default designs, double precision) into
``out/bench-c/<kind>``, compiles ``benchmarks/c_step.c`` with them (``-O2``) and
runs it: 1e6 calls, each timed with ``clock_gettime`` (its own overhead, ~30 ns,
is included and reported), revolution-boundary learning updates among them.
The machine is shared, so each binary runs ``--repeat`` times and the run with
the lowest median is reported (its p99.9), with the maximum over all runs.
The revolution-boundary updates' median and maximum are reported on their own.
Beside it: Python's ``Controller.step`` per call (1e5 calls, perf_counter_ns).
Writes ``out/bench_c.json``; exits 1 when a median misses 0.2 us.

Usage::

    .venv/bin/python benchmarks/c_step.py [--calls 1000000] [--repeat 5]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.export import write_c
from hdtorque.export.build import find_compiler

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out"
TARGET_MEDIAN_NS = 200.0
KINDS = ("dob-rlc", "dob-rlc-pc")


def c_timing(kind: str, calls: int, repeat: int) -> dict:
    d = OUT / "bench-c" / kind
    d.mkdir(parents=True, exist_ok=True)
    program = design_controller(ControllerSettings(name=kind)).program()
    write_c(program, d)
    exe = d / "c_step"
    subprocess.run([find_compiler(), "-std=c99", "-O2", "-Wall", "-Wextra", "-I", str(d),
                    str(ROOT / "benchmarks" / "c_step.c"), str(d / "hdtorque_controller.c"),
                    str(d / "hdtorque_params.c"), "-lm", "-o", str(exe)], check=True)
    runs = [json.loads(subprocess.run([str(exe), str(calls)], capture_output=True, text=True,
                                      check=True).stdout) for _ in range(repeat)]
    best = min(runs, key=lambda x: x["median_ns"])
    best["max_ns_all_runs"] = max(x["max_ns"] for x in runs)
    best["medians_ns"] = [x["median_ns"] for x in runs]
    return best


def python_timing(kind: str, calls: int) -> dict:
    ctrl = design_controller(ControllerSettings(name=kind)).controller()
    dt = ctrl.dt
    ctrl.step(0.0, 0.0, 0.0)  # compile outside the timing
    ns = np.zeros(calls, np.int64)
    clock = time.perf_counter_ns
    for i in range(calls):
        q = -71.6 * i * dt
        r = -35.4 * np.sin(q / 50.0)
        t0 = clock()
        ctrl.step(r, r + 0.5, q)
        ns[i] = clock() - t0
    return {"median_ns": float(np.median(ns)), "p999_ns": float(np.quantile(ns, 0.999)),
            "max_ns": int(ns.max())}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--python-calls", type=int, default=100_000)
    args = ap.parse_args(argv)
    report = {}
    ok = True
    for kind in KINDS:
        c = c_timing(kind, args.calls, args.repeat)
        py = python_timing(kind, args.python_calls)
        report[kind] = {"c": c, "python": py}
        hit = c["median_ns"] <= TARGET_MEDIAN_NS
        ok &= hit
        print(f"{kind:11s} C hdt_step: median {c['median_ns'] / 1e3:.3f} us "
              f"(best of {args.repeat}: {c['medians_ns']} ns), p99.9 {c['p999_ns'] / 1e3:.3f} us, "
              f"max {c['max_ns_all_runs'] / 1e3:.1f} us over {c['calls']} calls with "
              f"{c['revolution_updates']} revolution updates "
              f"(median {c['update_median_ns'] / 1e3:.2f} us, "
              f"max {c['update_max_ns'] / 1e3:.1f} us; clock {c['clock_median_ns']} ns); "
              f"Python step(): median {py['median_ns'] / 1e3:.3f} us, p99.9 "
              f"{py['p999_ns'] / 1e3:.3f} us, max {py['max_ns'] / 1e3:.1f} us"
              + ("" if hit else f"  [MISSED median <= {TARGET_MEDIAN_NS / 1e3} us]"))
    OUT.mkdir(exist_ok=True)
    (OUT / "bench_c.json").write_text(json.dumps(report, indent=1))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
