"""``hdtorque sweep``: bad input is one line and exit 2; JSON, summary and plots; lean simulate."""

import json
import subprocess
import sys

import pytest

from hdtorque.cli import main


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("args,needle", [
    (["--vary", "plant.bogus=1:2:2"], "unknown key plant.bogus"),
    (["--vary", "controller.orders=1:2:2"], "controller.orders is a list, not a number"),
    (["--sample", "plant.inertia_scale=beta:0.9:1.1"],
     "distribution of plant.inertia_scale must be one of uniform, normal, got 'beta'"),
    (["--n", "0"], "--n must be an integer >= 1, got 0"),
    (["--vary", "plant.inertia_scale=0.9:1.1:1000", "--n", "1000"], "at most 100000 cases"),
    (["--scheduler", "tcp://127.0.0.1:9"], "cannot reach the scheduler at 'tcp://127.0.0.1:9'"),
    (["--workers", "0"], "--workers must be an integer >= 1, got 0"),
    (["--case-timeout", "0"], "--case-timeout must be a number of seconds > 0, got 0.0"),
    (["-c", "pid"], "controller.name must be one of imc, "),
    (["--set", "plant.motor_inertia=-1"], "plant.motor_inertia must be > 0"),
    (["--vary", "plant.ke_scale=1:2:2", "--set", "plant.ke_scale=2"],
     "plant.ke_scale is both swept and set (--set)"),
])
def test_bad_input_is_one_line(capsys, tmp_path, args, needle):
    code, out, err = run(capsys, "sweep", "quasi-constant", "--out", str(tmp_path / "s"), *args)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hdtorque: error: "), err
    assert needle in lines[0]
    assert out == ""
    # a sweep that never started leaves no sweep of its own in --out (another may run there)
    assert not (tmp_path / "s" / "sweep.json").exists()
    assert not (tmp_path / "s" / "results.parquet").exists()


def test_json_summary_and_files(capsys, tmp_path, address):
    out = tmp_path / "grid"
    code, stdout, _ = run(capsys, "sweep", "constant-speed", "-c", "dob-rlc", "--json",
                          "--vary", "plant.stiffness_scale=0.9:1.1:2",
                          "--vary", "plant.ke_scale=0.5:1:2", "--last", "1",
                          "--set", "scenario.revolutions=2", "--scheduler", address,
                          "--out", str(out))
    assert code == 0
    d = json.loads(stdout)
    assert d["cases"] == 4
    pc = d["per_controller"]
    assert set(pc) == {"imc", "dob-rlc"}
    for s in pc.values():
        assert s["cases"] == 4 and 0 <= s["converged_fraction"] <= 1
        assert set(s["reduction_db_percentiles"]) == {"5", "50", "95"}
        assert len(s["worst"]) == 4
        assert s["worst"][0]["command"].startswith("hdtorque simulate constant-speed -c ")
    p = pc["dob-rlc"]["reduction_db_percentiles"]
    assert p["5"] <= p["50"] <= p["95"] < 0
    for name in ("summary.md", "reduction_hist.png", "heatmap.png"):
        assert (out / name).stat().st_size > 500
    assert "| dob-rlc | 4 |" in (out / "summary.md").read_text()
    # the table on stdout, and a rerun that resumes with nothing to do
    code, stdout, _ = run(capsys, "sweep", "constant-speed", "-c", "dob-rlc",
                          "--vary", "plant.stiffness_scale=0.9:1.1:2",
                          "--vary", "plant.ke_scale=0.5:1:2", "--last", "1",
                          "--set", "scenario.revolutions=2", "--scheduler", address,
                          "--out", str(out))
    assert code == 0 and "worst cases of dob-rlc" in stdout and "heatmap.png" in stdout


def test_simulate_imports_no_sweep_dependency():
    code = ("import sys\nfrom hdtorque.cli import main\n"
            "assert main(['simulate', 'quasi-constant', '-c', 'imc', '--json', '--set', "
            "'scenario.revolutions=1']) == 0\n"
            "print(sorted(m for m in ('pandas', 'pyarrow', 'dask', 'distributed') "
            "if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=600, check=True)
    assert res.stdout.strip().splitlines()[-1] == "[]"
