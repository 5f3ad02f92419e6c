"""Real components: a `dask scheduler` and a `dask worker` process reached by address, and a
sweep process killed mid-run then resumed by the same command."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

from hdtorque.sweep import run_sweep

BIN = Path(sys.executable).parent


def _wait(pred, timeout, what, poll=0.05):
    t0 = time.monotonic()
    while not pred():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(poll)


def test_scheduler_and_worker_processes(tmp_path):
    import json

    sched_file = tmp_path / "scheduler.json"
    sched = subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port",
                              "0", "--no-dashboard", "--scheduler-file", str(sched_file)],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = None
    try:
        _wait(sched_file.exists, 120, "the scheduler file")
        time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        worker = subprocess.Popen([str(BIN / "dask"), "worker", address, "--nthreads", "1",
                                   "--no-dashboard", "--no-nanny"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        df = run_sweep("constant-speed", controllers="dob-rlc", n=2, last=1,
                       overrides=["scenario.revolutions=2"], scheduler=address)
        assert len(df) == 4 and df["error"].isna().all()
        assert df.loc[df["controller"] == "imc", "order2_nm"].nunique() == 2  # two noise seeds
    finally:
        for p in (worker, sched):
            if p is not None:
                p.terminate()
        for p in (worker, sched):
            if p is not None:
                try:
                    p.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


def _worker_pids(address):
    from distributed import Client

    with Client(address, timeout="30s") as client:
        return list(client.run(os.getpid).values())


def test_kill_and_resume(tmp_path, address):
    out = tmp_path / "kr"
    parts_dir = out / "results.parquet"
    cmd = [str(BIN / "hdtorque"), "sweep", "constant-speed", "-c", "dob-rlc", "--n", "20",
           "--sample", "plant.stiffness_scale=uniform:0.9:1.1", "--last", "1",
           "--set", "scenario.revolutions=4", "--scheduler", address, "--out", str(out)]
    # At the first part file the workers are frozen (SIGSTOP) before the sweep is killed, so
    # that no chunk can finish in between: the first chunk holds a quarter of the cases, and
    # the other chunks need several times the 10 ms poll. (Without the freeze, a sweep whose
    # chunks all finished within one poll wrote every part before the kill.)
    workers = _worker_pids(address)
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        _wait(lambda: any(parts_dir.glob("part-*.parquet")), 300, "a part file", poll=0.01)
        for pid in workers:
            os.kill(pid, signal.SIGSTOP)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        for pid in workers:
            os.kill(pid, signal.SIGCONT)
    first = {p.name for p in parts_dir.glob("part-*.parquet")}
    done = pd.concat([pd.read_parquet(parts_dir / p) for p in first])
    assert 0 < done["case"].nunique() < 20, "the sweep must be killed mid-run"
    res = subprocess.run(cmd + ["--json"], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    parts = {p.name for p in parts_dir.glob("part-*.parquet")}
    assert first <= parts  # what was done is kept
    again = pd.concat([pd.read_parquet(parts_dir / p) for p in parts - first])
    assert set(again["case"]).isdisjoint(done["case"])  # only the missing cases ran
    rows = pd.read_parquet(parts_dir)
    assert len(rows) == 40 and not rows.duplicated(["case", "controller"]).any()
    assert sorted(rows["case"].unique()) == list(range(20))
    assert not list(parts_dir.glob(".*"))  # no temporary file left behind


def test_an_interrupted_sweep_says_how_to_resume(tmp_path):
    out = tmp_path / "int"
    parts_dir = out / "results.parquet"
    cmd = [str(BIN / "hdtorque"), "sweep", "constant-speed", "-c", "dob-rlc", "--n", "400",
           "--sample", "plant.stiffness_scale=uniform:0.9:1.1", "--last", "1",
           "--set", "scenario.revolutions=4", "--workers", "1", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        _wait(lambda: any(parts_dir.glob("part-*.parquet")) or proc.poll() is not None, 300,
              "a part file", poll=0.01)
        proc.send_signal(signal.SIGINT)  # as Ctrl-C does
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert f"sweep interrupted; the finished chunks are in {parts_dir}: the same command " \
           "resumes" in err
    done = pd.read_parquet(parts_dir)
    assert 0 < done["case"].nunique() < 400 and not done.duplicated(["case", "controller"]).any()
