"""Benchmark: a Monte-Carlo sweep on 1 and on 2 local Dask workers.

``make bench`` runs this script after ``benchmarks/run.py``. The sweep is the
one of ``make check-long`` made shorter: ``--cases`` plants with stiffness and
inertia scales uniform in +-10 %, the quasi-constant scenario (12
revolutions), dob-rlc and IMC on each, the same cases on 1 and on 2 workers.

Both arms are measured alike: for each sweep a new LocalCluster is started
(:func:`hdtorque.sweep.engine.connect`, as ``hdtorque sweep`` does) and every
worker runs one case first (kernels loaded, designs built); timed is
:func:`~hdtorque.sweep.engine.run_chunks` alone (the wall time with the
cluster's start is reported beside). ``--rounds R`` (default 3) runs R pairs
of sweeps, alternating the order (1, 2 | 2, 1 | 1, 2 ...), so that a load that
changes during the run weighs on both arms; reported are each arm's fastest
and median sweep, the 2-vs-1 speed-up of the fastest sweeps (the target) and
the median of the R paired speed-ups.

Next to the wall times, the CPU seconds of each process and thread over each
sweep (psutil; less sensitive than wall time to other work on the machine),
per case: the cases themselves (the workers' task threads), the rest of the
workers (Dask's event loop: messages, serialization, heartbeats), and this
process (scheduler, nannies and client). On a machine whose cores all run
workers, everything but the cases is taken from them. The machine's load
average is reported too: on a shared machine the speed-up is bounded by the
free cores. ``--bound`` adds, in each round, the same cases without Dask: run
by one plain process, then split over two (each warm, started together): what
the machine itself gives 2 processes against 1. Writes
``out/bench_sweep.json``.

Usage::

    .venv/bin/python benchmarks/sweep.py [--cases 120] [--rounds 3] [--bound]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import statistics
import threading
import time
from pathlib import Path

import psutil

from hdtorque.sweep.case import run_case
from hdtorque.sweep.engine import connect, run_chunks
from hdtorque.sweep.run import make_spec

TARGET_SPEEDUP = 1.6
OUT = Path(__file__).resolve().parents[1] / "out" / "bench_sweep.json"


def _warm(spec):
    """One case in this worker: the kernels loaded, the designs built."""
    run_case(spec, spec.case(0))


def _thread_cpu() -> dict:
    """CPU seconds (user + system) of this process's threads: {"task": s, "other": s}.

    Dask runs a worker's tasks in threads named ``...Dask-Default-Threads...``.
    """
    names = {t.native_id: t.name for t in threading.enumerate()}
    out = {"task": 0.0, "other": 0.0}
    for th in psutil.Process().threads():
        kind = "task" if "Dask-Default-Threads" in names.get(th.id, "") else "other"
        out[kind] += th.user_time + th.system_time
    return out


def _cpu(client) -> dict:
    """CPU seconds so far: the workers' task threads, the workers' rest, this process."""
    per_worker = client.run(_thread_cpu)
    t = psutil.Process().cpu_times()
    return {"task": sum(w["task"] for w in per_worker.values()),
            "worker_rest": sum(w["other"] for w in per_worker.values()),
            "client_scheduler": t.user + t.system}


def _one(spec, workers: int) -> dict:
    rows = []
    t0 = time.perf_counter()
    with connect(workers=workers) as client:
        client.run(_warm, spec)  # on every worker
        c0 = _cpu(client)
        t1 = time.perf_counter()
        n = run_chunks(client, spec, range(spec.cases_total), rows.extend)
        t2 = time.perf_counter()
        c1 = _cpu(client)
    t3 = time.perf_counter()
    assert n == spec.cases_total and len(rows) == 2 * n
    cpu_ms = {k: 1e3 * (c1[k] - c0[k]) / n for k in c0}
    return {"workers": workers, "cases": n, "sweep_s": t2 - t1, "total_s": t3 - t0,
            "cases_per_s": n / (t2 - t1), "cpu_ms_per_case": cpu_ms,
            "errors": sum(r["error"] is not None for r in rows),
            "loadavg_1min": os.getloadavg()[0]}


def _plain_worker(spec, indices, barrier, queue):
    """A process without Dask: warm, wait for the others, run its cases."""
    import warnings

    from hdtorque.sweep.case import run_chunk

    for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[k] = "1"  # as a Dask nanny sets for its workers
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _warm(spec)
    barrier.wait()
    c0 = time.process_time()
    run_chunk(spec, indices)
    queue.put((time.perf_counter(), time.process_time() - c0))


def _plain(spec, processes: int) -> dict:
    """The cases split over ``processes`` plain processes; the wall time from their common start."""
    ctx = multiprocessing.get_context("spawn")
    barrier, queue = ctx.Barrier(processes + 1), ctx.Queue()
    cases = list(range(spec.cases_total))
    procs = [ctx.Process(target=_plain_worker, args=(spec, cases[i::processes], barrier, queue))
             for i in range(processes)]
    for p in procs:
        p.start()
    barrier.wait()
    t0 = time.perf_counter()
    done = [queue.get() for _ in procs]
    for p in procs:
        p.join()
    return {"processes": processes, "sweep_s": max(t for t, _ in done) - t0,
            "cpu_ms_per_case": 1e3 * sum(c for _, c in done) / len(cases)}


def _cpu_line(r) -> str:
    c = r["cpu_ms_per_case"]
    rest = c["worker_rest"] + c["client_scheduler"]
    share = rest / (rest + c["task"]) if rest + c["task"] > 0 else float("nan")
    return (f"CPU per case {c['task']:.1f} ms in the cases, {c['worker_rest']:.1f} ms in the "
            f"rest of the worker(s), {c['client_scheduler']:.1f} ms in client + scheduler "
            f"({100 * share:.0f} % outside the cases)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=120, help="plants per sweep (default 120)")
    ap.add_argument("--rounds", type=int, default=3,
                    help="pairs of sweeps, 1 and 2 workers in alternating order (default 3)")
    ap.add_argument("--bound", action="store_true",
                    help="also the same cases in 1 and 2 plain processes (no Dask)")
    args = ap.parse_args(argv)
    spec = make_spec("quasi-constant", controllers="dob-rlc", n=args.cases, seed=1,
                     sample=["plant.stiffness_scale=uniform:0.9:1.1",
                             "plant.inertia_scale=uniform:0.9:1.1"])
    load0 = os.getloadavg()
    rounds = max(1, args.rounds)
    order = [w for r in range(rounds) for w in ((1, 2) if r % 2 == 0 else (2, 1))]
    runs = {1: [], 2: []}
    plain = {1: [], 2: []}
    for w in order:
        runs[w].append(_one(spec, w))
        if args.bound:
            plain[w].append(_plain(spec, w))
    load1 = os.getloadavg()
    one, two = (min(runs[w], key=lambda r: r["sweep_s"]) for w in (1, 2))
    speedup = one["sweep_s"] / two["sweep_s"]
    paired = [a["sweep_s"] / b["sweep_s"] for a, b in zip(runs[1], runs[2], strict=True)]
    median = {w: statistics.median(r["sweep_s"] for r in runs[w]) for w in (1, 2)}
    res = {"one_worker": one, "two_workers": two, "speedup_sweep": speedup,
           "speedup_paired": paired, "speedup_paired_median": statistics.median(paired),
           "median_sweep_s": median, "all_runs": runs, "order": order,
           "speedup_total": one["total_s"] / two["total_s"], "target_speedup": TARGET_SPEEDUP,
           "cpu_count": os.cpu_count(), "loadavg_before": load0, "loadavg_after": load1}
    if args.bound:
        best = {w: min(r["sweep_s"] for r in plain[w]) for w in (1, 2)}
        res["no_dask"] = {"runs": plain, "speedup": best[1] / best[2],
                          "speedup_paired": [a["sweep_s"] / b["sweep_s"]
                                             for a, b in zip(plain[1], plain[2], strict=True)]}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(res, indent=1))
    for r in (one, two):
        print(f"sweep of {r['cases']} plants (quasi-constant, 12 rev, imc + dob-rlc) on "
              f"{r['workers']} worker(s): {r['sweep_s']:.2f} s ({r['cases_per_s']:.1f} cases/s; "
              f"median of {len(runs[r['workers']])}: {median[r['workers']]:.2f} s), "
              f"{r['total_s']:.1f} s with the cluster's start")
        print(f"  {_cpu_line(r)}")
    if args.bound:
        nd = res["no_dask"]
        print(f"without Dask (plain processes, the same cases): 1 process "
              f"{min(r['sweep_s'] for r in plain[1]):.2f} s, 2 processes "
              f"{min(r['sweep_s'] for r in plain[2]):.2f} s: {nd['speedup']:.2f}x (paired "
              f"{', '.join(f'{p:.2f}' for p in nd['speedup_paired'])})")
    ok = speedup >= TARGET_SPEEDUP
    print(f"2 vs 1 workers (the same {spec.cases_total} cases, fastest of {rounds} sweeps "
          f"each): {speedup:.2f}x (target >= {TARGET_SPEEDUP}: {'met' if ok else 'MISSED'}); "
          f"paired rounds {', '.join(f'{p:.2f}' for p in paired)} (median "
          f"{statistics.median(paired):.2f}x); load average {load0[0]:.1f} -> {load1[0]:.1f} "
          f"on {os.cpu_count()} cores; wrote {OUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
