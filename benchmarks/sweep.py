"""Benchmark: a Monte-Carlo sweep on 1 and on 2 local Dask workers.

``make bench`` runs this script after ``benchmarks/run.py``. The sweep is the
one of ``make check-long`` made shorter: ``--cases`` plants with stiffness and
inertia scales uniform in +-10 %, the quasi-constant scenario (12
revolutions), dob-rlc and IMC on each, the same cases on 1 and on 2 workers.
For each worker count a new LocalCluster is started and every worker runs one
case first (kernels loaded, designs built); reported are the wall time of the
sweep alone and with the cluster's start, the cases per second, and the
2-vs-1 speed-up of the sweep. ``--rounds 2`` (default) alternates 1, 2, 2, 1
workers and takes each count's faster sweep, so that a load that changes
during the run weighs on both. Writes ``out/bench_sweep.json``. The machine's
load average is reported beside: on a shared machine the speed-up is bounded
by the free cores.

Usage::

    .venv/bin/python benchmarks/sweep.py [--cases 120] [--rounds 2]
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from hdtorque.sweep.case import run_case
from hdtorque.sweep.engine import connect, run_chunks
from hdtorque.sweep.run import make_spec

TARGET_SPEEDUP = 1.6
OUT = Path(__file__).resolve().parents[1] / "out" / "bench_sweep.json"


def _warm(spec):
    """One case in this worker: the kernels loaded, the designs built."""
    run_case(spec, spec.case(0))


def _one(spec, workers: int) -> dict:
    rows = []
    t0 = time.perf_counter()
    with connect(workers=workers) as client:
        client.run(_warm, spec)  # on every worker
        t1 = time.perf_counter()
        n = run_chunks(client, spec, range(spec.cases_total), rows.extend)
        t2 = time.perf_counter()
    t3 = time.perf_counter()
    assert n == spec.cases_total and len(rows) == 2 * n
    return {"workers": workers, "cases": n, "sweep_s": t2 - t1, "total_s": t3 - t0,
            "cases_per_s": n / (t2 - t1), "errors": sum(r["error"] is not None for r in rows)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=120, help="plants per sweep (default 120)")
    ap.add_argument("--rounds", type=int, default=2,
                    help="1: one sweep per worker count; 2: 1, 2, 2, 1 workers (default 2)")
    args = ap.parse_args(argv)
    spec = make_spec("quasi-constant", controllers="dob-rlc", n=args.cases, seed=1,
                     sample=["plant.stiffness_scale=uniform:0.9:1.1",
                             "plant.inertia_scale=uniform:0.9:1.1"])
    load0 = os.getloadavg()
    order = [1, 2] if args.rounds < 2 else [1, 2, 2, 1]
    runs = {1: [], 2: []}
    for w in order:
        runs[w].append(_one(spec, w))
    load1 = os.getloadavg()
    one, two = (min(runs[w], key=lambda r: r["sweep_s"]) for w in (1, 2))
    speedup = one["sweep_s"] / two["sweep_s"]
    res = {"one_worker": one, "two_workers": two, "speedup_sweep": speedup,
           "all_runs": runs, "order": order,
           "speedup_total": one["total_s"] / two["total_s"], "target_speedup": TARGET_SPEEDUP,
           "cpu_count": os.cpu_count(), "loadavg_before": load0, "loadavg_after": load1}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(res, indent=1))
    for r in (one, two):
        print(f"sweep of {r['cases']} plants (quasi-constant, 12 rev, imc + dob-rlc) on "
              f"{r['workers']} worker(s): {r['sweep_s']:.1f} s ({r['cases_per_s']:.2f} cases/s), "
              f"{r['total_s']:.1f} s with the cluster's start")
    ok = speedup >= TARGET_SPEEDUP
    print(f"2 vs 1 workers (the same {spec.cases_total} cases, faster of "
          f"{len(runs[1])} sweep(s) each): {speedup:.2f}x (target >= {TARGET_SPEEDUP}: "
          f"{'met' if ok else 'MISSED'}); load average {load0[0]:.1f} -> {load1[0]:.1f} on "
          f"{os.cpu_count()} cores; wrote {OUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
