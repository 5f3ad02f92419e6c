"""Benchmark: each speed target of issue 16, measured from outside in fresh processes.

1. Marginal real-time factor from the command line: (simulated time of
   ``hdtorque simulate quasi-constant -c imc --set scenario.revolutions=240``
   minus that of the same at 12 revolutions) / (wall time of the first minus
   wall time of the second); medians over ``--repeats`` alternating runs.
   The same ratio on CPU time (user + sys of the process) is printed beside:
   it depends less on what else the machine runs. The difference is taken
   within each round (the runs of one round follow each other, so the
   machine's drift between rounds cancels): the factor is that of the
   median paired difference, with a 95 % bootstrap interval of that median;
   when the median difference is not positive, it is inside the startup's
   noise and the factor is nan, not a large number. The startup's noise is
   several tenths of a second against the 240 revolutions' fraction of a
   second, so it takes tens of rounds (``--repeats 30``). The 240-revolution loop
   takes a fraction of a second against several seconds of startup, so the
   same ratio at ``--long-revolutions`` (2400) and the loop's own factor
   (``simulate --json``) are reported with it. (Pairs of the two commands
   started at the same instant, one per core, were tried and dropped: over
   150 rounds their difference spread more, standard deviation 272-298 ms
   against 187-229 ms in turns, and its median, 158-167 ms, lay above the
   50-100 ms that the 240 revolutions' ``simulate`` call takes.)
2. ``make bench``'s loop (IMC on the physical actuator without noise or
   quantization, ``benchmarks/run.py``'s setup): real-time factor of the
   compiled loop over 2 s (with a trace) and 20 s (without), best of
   ``--bench-repeats``, and its nanoseconds per sample.
3. The first ``hdtorque simulate quasi-constant`` on an empty ``NUMBA_CACHE_DIR``
   with the default controller (dob-rlc, the must-show) and with ``-c imc``:
   wall and CPU time (the numba kernels compile), and whether stderr said so. The
   default command runs in turns with itself compiled in one process
   (``HDTORQUE_COMPILE_JOBS=1``; by default the compile is split over two,
   ``hdtorque.sim.split_compile``), and the paired ratio is reported.
4. Peak resident memory of a 1000-revolution ``simulate`` (``ru_maxrss``).

Every number runs the hdtorque that this interpreter imports (``PYTHONPATH``
picks the tree). Its modules are compiled to bytecode first (``compileall``), as
an installed package's are: where the environment sets ``PYTHONDONTWRITEBYTECODE``
(this machine does), every command line would otherwise compile some hundred
modules from source (0.2 s); ``--no-bytecode`` measures without. Writes
``out/bench_targets.json``.

Usage::

    .venv/bin/python benchmarks/targets.py [--repeats 5] [--skip-cold]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "out" / "bench_targets.json"
TARGETS = {"marginal_rtf": 250.0, "bench_rtf": 400.0, "cold_s": 40.0, "rss_mb": 400.0}
SIMULATE = [sys.executable, "-m", "hdtorque", "simulate", "quasi-constant", "-c", "imc",
            "--set"]

_BENCH = """
import json, sys
sys.path.insert(0, {bench_dir!r})
import run as bench
act, design, ref = bench._setup()
out = {{}}
for dur, trace in ((2.0, True), (20.0, False)):
    res = bench._best_hdtorque(act, design, ref, dur, {repeats}, trace=trace)
    out[f"{{dur:g}}"] = {{"rtf": res.real_time_factor,
                         "ns_per_sample": res.wall_s / res.samples * 1e9}}
print(json.dumps(out))
"""


def _run(args, env=None) -> dict:
    """Run a command; its wall time, CPU time (user + sys), peak RSS and output."""
    with tempfile.TemporaryFile("w+") as fo, tempfile.TemporaryFile("w+") as fe:
        t0 = time.perf_counter()
        proc = subprocess.Popen(args, stdout=fo, stderr=fe, env=env, text=True)
        _, status, ru = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0)
        fe.seek(0)
        out, err = fo.read(), fe.read()
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed ({proc.returncode}):\n{err}")
    return {"wall_s": wall, "cpu_s": ru.ru_utime + ru.ru_stime, "rss_mb": ru.ru_maxrss / 1024,
            "stdout": out, "stderr": err}


def marginal(repeats: int, long: int = 2400) -> dict:
    """Marginal real-time factor of 240 (and ``long``) against 12 revolutions.

    Medians of alternating runs (12, 240, ``long``, ...), wall and CPU. The
    240-revolution difference is a fraction of a second against a startup of
    several seconds, so it is reported beside the ``long``-revolution one (whose
    difference is ten times larger: the startup's noise weighs ten times less)
    and beside the loop's own factor, which ``simulate --json`` reports
    (``real_time_factor``: the compiled loop's wall time, no startup).
    """
    lengths = (12, 240, long)
    sim = {}
    loop_rtf = {n: [] for n in lengths}
    runs = {n: [] for n in lengths}
    for _ in range(repeats):
        for n in lengths:
            r = _run(SIMULATE + [f"scenario.revolutions={n}", "--json"])
            data = json.loads(r["stdout"])
            sim[n] = data["sim_time_s"]
            loop_rtf[n].append(data["real_time_factor"])
            runs[n].append(r)
    med = {n: {k: statistics.median(r[k] for r in runs[n]) for k in ("wall_s", "cpu_s")}
           for n in runs}
    spread = {n: {k: [min(r[k] for r in runs[n]), max(r[k] for r in runs[n])]
                  for k in ("wall_s", "cpu_s")} for n in runs}
    paired = {n: {k: [a[k] - b[k] for a, b in zip(runs[n], runs[12], strict=True)]
                  for k in ("wall_s", "cpu_s")} for n in lengths[1:]}

    def factor(n, key):
        # the median of the paired differences (robust to the startup's outliers); not
        # positive: inside the startup's noise, no factor (rather than one that says "met")
        d = statistics.median(paired[n][key])
        return (sim[n] - sim[12]) / d if d > 0.0 else math.nan

    def factor_range(n, key):
        return _bootstrap_factors(sim[n] - sim[12], paired[n][key])

    return {"sim_time_s": sim, "median": med, "min_max": spread, "paired_difference_s": paired,
            "repeats": repeats, "long": long,
            "rtf_wall": factor(240, "wall_s"), "rtf_cpu": factor(240, "cpu_s"),
            "rtf_wall_range": factor_range(240, "wall_s"),
            "rtf_cpu_range": factor_range(240, "cpu_s"),
            "rtf_wall_long": factor(long, "wall_s"), "rtf_cpu_long": factor(long, "cpu_s"),
            "loop_rtf_median": {n: statistics.median(v) for n, v in loop_rtf.items()}}


def _bootstrap_factors(sim_diff: float, d: list) -> list:
    """95 % bootstrap interval of the median of the differences ``d``, as factors
    ``sim_diff / difference`` (nan where a bound is not positive)."""
    rng = random.Random(0)
    meds = sorted(statistics.median(rng.choices(d, k=len(d))) for _ in range(2000))
    lo, hi = meds[int(0.025 * len(meds))], meds[int(0.975 * len(meds)) - 1]
    return [sim_diff / hi if hi > 0.0 else math.nan, sim_diff / lo if lo > 0.0 else math.nan]


def bench(repeats: int) -> dict:
    """``make bench``'s loop: real-time factor over 2 s and 20 s simulated."""
    code = _BENCH.format(bench_dir=str(Path(__file__).resolve().parent), repeats=repeats)
    return json.loads(_run([sys.executable, "-c", code])["stdout"])


def cold(repeats: int = 1) -> dict:
    """The first ``simulate`` on an empty numba cache (12 revolutions).

    The default controller (the must-show's command) ``repeats`` times, each on its own empty
    cache, in turns with the same command compiled in one process
    (``HDTORQUE_COMPILE_JOBS=1``; the default splits the compile over two,
    :mod:`hdtorque.sim.split_compile`): medians reported, every run listed. Then ``-c imc``
    once on its own.
    """
    default = [a for a in SIMULATE if a not in ("-c", "imc")]
    plan = [("default", default, {}), ("one_process", default, {"HDTORQUE_COMPILE_JOBS": "1"})]
    runs = {"default": [], "one_process": [], "imc": []}
    for _ in range(repeats):
        for label, cmd, extra in plan:
            runs[label].append(_cold_run(cmd, extra))
    runs["imc"].append(_cold_run(SIMULATE, {}))
    out = {}
    for label, rs in runs.items():
        med = {k: statistics.median(r[k] for r in rs)
               for k in ("wall_s", "cpu_s", "warm_wall_s", "warm_cpu_s")}
        out[label] = {**med, "announced": all(r["announced"] for r in rs), "runs": rs}
    pairs = [o["wall_s"] / d["wall_s"]
             for d, o in zip(runs["default"], runs["one_process"], strict=True)]
    return {**out["default"], "one_process": out["one_process"], "imc": out["imc"],
            "one_over_two": statistics.median(pairs)}


def _cold_run(cmd, extra_env) -> dict:
    """One cold run and the warm run after it, on an empty cache of their own."""
    with tempfile.TemporaryDirectory(prefix="hdtorque-numba-") as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d, **extra_env)
        r = _run(cmd + ["scenario.revolutions=12"], env=env)
        warm = _run(cmd + ["scenario.revolutions=12"], env=env)
    return {"wall_s": r["wall_s"], "cpu_s": r["cpu_s"],
            "announced": "compiling numba kernels" in r["stderr"],
            "warm_wall_s": warm["wall_s"], "warm_cpu_s": warm["cpu_s"]}


def rss() -> dict:
    """Peak RSS of a 1000-revolution run."""
    r = _run(SIMULATE + ["scenario.revolutions=1000"])
    return {"rss_mb": r["rss_mb"], "wall_s": r["wall_s"]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5,
                    help="alternating command-line runs per length (default 5)")
    ap.add_argument("--long-revolutions", type=int, default=2400,
                    help="the long run of the marginal factor, revolutions (default 2400)")
    ap.add_argument("--bench-repeats", type=int, default=5,
                    help="best-of repeats of the bench loop (default 5)")
    ap.add_argument("--skip-cold", action="store_true",
                    help="skip the cold compile (about 40-80 s of CPU)")
    ap.add_argument("--cold-repeats", type=int, default=1,
                    help="rounds of cold compiles of the default controller, split and in one "
                         "process in turns, medians taken (default 1)")
    ap.add_argument("--no-bytecode", action="store_true",
                    help="do not compile the package's modules to bytecode first")
    ap.add_argument("--out", type=Path, default=OUT, help=f"JSON output (default {OUT})")
    args = ap.parse_args(argv)
    import hdtorque

    if not args.no_bytecode:
        subprocess.run([sys.executable, "-m", "compileall", "-q",
                        str(Path(hdtorque.__file__).parent)], check=True)
    res = {"hdtorque": hdtorque.__file__, "bytecode": not args.no_bytecode,
           "loadavg_before": os.getloadavg()}
    if not args.skip_cold:
        # first: the other measurements then find the cache warm
        res["cold"] = cold(args.cold_repeats)
    _run(SIMULATE + ["scenario.revolutions=1"])  # warm this tree's own cache
    res["marginal"] = marginal(args.repeats, args.long_revolutions)
    res["bench"] = bench(args.bench_repeats)
    res["rss_1000_revolutions"] = rss()
    res["loadavg_after"] = os.getloadavg()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(res, indent=1) + "\n")

    def met(ok):
        return "met" if ok else "MISSED"

    m, goal = res["marginal"], TARGETS["marginal_rtf"]
    print(f"hdtorque {res['hdtorque']}, load average {res['loadavg_before'][0]:.1f} -> "
          f"{res['loadavg_after'][0]:.1f} on {os.cpu_count()} cores")
    lo, hi = m["rtf_wall_range"]
    print(f"marginal real-time factor (240 - 12 revolutions, median of {m['repeats']} paired "
          f"rounds): {m['rtf_wall']:.0f}x wall (95 % interval {lo:.0f}-{hi:.0f}x), "
          f"{m['rtf_cpu']:.0f}x CPU "
          f"(target >= {goal:.0f}: {met(m['rtf_wall'] >= goal)}; nan: the median difference "
          f"is not positive, inside the startup's noise); walls "
          f"{m['median'][12]['wall_s']:.2f} s and {m['median'][240]['wall_s']:.2f} s")
    print(f"  {m['long']} - 12 revolutions: {m['rtf_wall_long']:.0f}x wall, "
          f"{m['rtf_cpu_long']:.0f}x CPU (walls {m['median'][m['long']]['wall_s']:.2f} s); "
          f"the loop alone (simulate --json real_time_factor, medians): "
          + ", ".join(f"{n} rev {v:.0f}x" for n, v in m["loop_rtf_median"].items()))
    for dur, b in res["bench"].items():
        print(f"bench loop {dur} s simulated: {b['rtf']:.0f}x real time, "
              f"{b['ns_per_sample']:.0f} ns/sample "
              f"(target >= {TARGETS['bench_rtf']:.0f}x: {met(b['rtf'] >= TARGETS['bench_rtf'])})")
    if "cold" in res:
        c = res["cold"]
        runs = ", ".join(f"{r['wall_s']:.1f}" for r in c["runs"])
        print(f"first simulate (default controller) on an empty NUMBA_CACHE_DIR "
              f"(median of {len(c['runs'])}: {runs} s): {c['wall_s']:.1f} s wall, "
              f"{c['cpu_s']:.1f} s CPU (target <= "
              f"{TARGETS['cold_s']:.0f} s: {met(c['wall_s'] <= TARGETS['cold_s'])}), message on "
              f"stderr: {'yes' if c['announced'] else 'NO'}; then {c['warm_wall_s']:.1f} s warm; "
              f"-c imc: {c['imc']['wall_s']:.1f} s wall, {c['imc']['cpu_s']:.1f} s CPU")
        one = c["one_process"]
        one_runs = ", ".join(f"{r['wall_s']:.1f}" for r in one["runs"])
        print(f"  the same compiled in one process (in turns): median {one['wall_s']:.1f} s wall "
              f"({one_runs} s), {one['cpu_s']:.1f} s CPU; one / two processes, paired: "
              f"{c['one_over_two']:.2f}x")
    r = res["rss_1000_revolutions"]
    print(f"peak RSS of 1000 revolutions: {r['rss_mb']:.0f} MB "
          f"(target <= {TARGETS['rss_mb']:.0f}: {met(r['rss_mb'] <= TARGETS['rss_mb'])})")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
