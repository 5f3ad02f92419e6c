"""Every bad command-line input: one line on stderr, exit 2, no traceback, no partial output,
found before the long work starts (issue 12, item 6); a diverged run exits with 3."""

import functools
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from hdtorque.cli import main
from hdtorque.errors import HdtorqueError


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def assert_one_line_error(code, out, err, fragment):
    assert code == 2, (code, out, err)
    assert out == ""  # no partial output
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("hdtorque: error: ") and "Traceback" not in err
    assert fragment in lines[0], lines[0]


class LongWork(AssertionError):
    pass


@pytest.fixture
def no_long_work(monkeypatch):
    """Any simulation, experiment, analysis or data read fails the test: inputs are checked
    before them."""
    import hdtorque.app.identify as identify
    import hdtorque.app.scenario as scenarios
    import hdtorque.app.stability as stability
    from hdtorque.plant.physical import PhysicalActuator

    def boom(*_a, **_k):
        raise LongWork("the long work started before the inputs were checked")

    monkeypatch.setattr(scenarios, "run_scenario", boom)
    monkeypatch.setattr(scenarios, "simulate", boom)
    monkeypatch.setattr(identify, "identify_simulated", boom)
    monkeypatch.setattr(stability, "stability_report", boom)
    monkeypatch.setattr(PhysicalActuator, "linearize", boom)


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("x")
    for d in ("res/result.json", "plt/quasi-constant-dob-rlc.png", "stab/stability.json",
              "rep/report.md", "fig/fig7-spectra.png", "adir", "bode/plant-bode.png"):
        (tmp_path / d).mkdir(parents=True)
    (tmp_path / "data.csv").write_text("freq_hz,re,im\n" + "".join(
        f"{f},{1.0 / f},{-0.5 / f}\n" for f in range(1, 40)))
    (tmp_path / "big.csv").write_text("t,u,y\n0,1,2\n0.001,1e300,2\n0.002,1,2\n")
    (tmp_path / "nan.csv").write_text("t,u,y\n0,1,2\n0.001,1,2\n0.002,1,nan\n")
    (tmp_path / "db.csv").write_text("freq_hz,mag_db,phase_deg\n1,0,0\n2,1e300,0\n3,0,0\n")
    return tmp_path


CASES = {
    # write failures: a file where a folder is expected and back, a missing parent
    "simulate --out file": (["simulate", "quasi-constant", "--out", "afile"],
                            "--out must be a folder"),
    "simulate --out under a file": (["simulate", "quasi-constant", "--out", "afile/sub"],
                                    "cannot create the folder"),
    "simulate result.json a folder": (["simulate", "quasi-constant", "--out", "res"],
                                      "must be a file"),
    "simulate plot a folder": (["simulate", "quasi-constant", "--plot", "--out", "plt"],
                               "must be a file"),
    "stability --out file": (["stability", "--out", "afile"], "--out must be a folder"),
    "stability json a folder": (["stability", "--out", "stab"], "must be a file"),
    "identify --out folder": (["identify", "--simulate", "--out", "adir"],
                              "--out must be a file"),
    "identify --out missing parent": (["identify", "--simulate", "--out", "nowhere/m.toml"],
                                      "does not exist"),
    "identify --out under a file": (["identify", "--simulate", "--out", "afile/m.toml"],
                                    "is a file"),
    "identify --plot-dir file": (["identify", "--simulate", "--plot", "--plot-dir", "afile"],
                                 "--plot-dir must be a folder"),
    "plant bode --out file": (["plant", "bode", "--out", "afile"], "--out must be a folder"),
    "plant bode png a folder": (["plant", "bode", "--out", "bode"], "must be a file"),
    "demo --out file": (["demo", "--out", "afile"], "--out must be a folder"),
    "demo report a folder": (["demo", "--out", "rep"], "must be a file"),
    "demo figure a folder": (["demo", "--out", "fig"], "must be a file"),
    "demo unknown controller": (["demo", "--controllers", "imc,foo"], "'foo'"),
    # sizes, before allocating
    "revolutions 1e9": (["simulate", "quasi-constant", "--set", "scenario.revolutions=1e9"],
                        "scenario.revolutions = 1e+09"),
    "dt 1e-9": (["simulate", "quasi-constant", "--set", "controller.dt=1e-9"],
                "controller.dt = 1e-09"),
    "max_revolutions 1e9": (["simulate", "variable-speed", "--set",
                             "scenario.max_revolutions=1000000000"],
                            "scenario.max_revolutions = 1e+09"),
    "demo revolutions 1e9": (["demo", "--set", "scenario.revolutions=1e9"], "more than"),
    "vary grid 1e9": (["stability", "--speed-rps", "10", "--vary",
                       "plant.motor_inertia=0.2:0.4:1000000000"], "1e+09 plants"),
    # identification inputs
    "identify --order 0": (["identify", "data.csv", "--order", "0"],
                           "order must be an integer >= 1, got 0"),
    "identify --simulate --order 0": (["identify", "--simulate", "--order", "0"],
                                      "order must be an integer >= 1, got 0"),
    "identify --num-order > order": (["identify", "data.csv", "--order", "2", "--num-order",
                                      "3"], "num_order must be <= order"),
    "csv 1e300": (["identify", "big.csv"], "big.csv: line 3: u must be within"),
    "csv nan": (["identify", "nan.csv"], "nan.csv: line 4: y must be finite"),
    "csv mag_db overflow": (["identify", "db.csv"], "db.csv: line 3: mag_db must be within"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input_is_one_line_and_exit_2(case, workdir, no_long_work, capsys):
    args, fragment = CASES[case]
    code, out, err = run(capsys, *args)
    assert_one_line_error(code, out, err, fragment)
    assert not [p for p in os.listdir(workdir) if p.endswith(".tmp")]


def test_order_is_checked_before_the_data_are_read(workdir, monkeypatch, capsys):
    import hdtorque.ident as ident

    monkeypatch.setattr(ident, "read_csv", lambda *a, **k: (_ for _ in ()).throw(LongWork()))
    assert_one_line_error(*run(capsys, "identify", "data.csv", "--order", "0"), "order")


def _unprivileged() -> list[str]:
    """Command prefix dropping root, which writes into read-only folders."""
    if os.geteuid() != 0:
        return []
    setpriv = shutil.which("setpriv")
    if setpriv is None:
        pytest.skip("running as root without setpriv: a read-only folder cannot be tested")
    return [setpriv, "--reuid=65534", "--regid=65534", "--clear-groups"]


READ_ONLY = [
    ["simulate", "quasi-constant", "--out", "ro"],
    ["simulate", "quasi-constant", "--plot"],  # the default out/ is read-only here
    ["stability", "--out", "ro"],
    ["stability", "--plot", "--out", "ro"],
    ["identify", "--simulate", "--out", "ro/model.toml"],
    ["identify", "--simulate", "--plot", "--plot-dir", "ro"],
    ["identify", "data.csv", "--plot"],  # the default plot folder is the (read-only) cwd
    ["plant", "bode", "--out", "ro"],
    ["demo", "--out", "ro"],
]


@pytest.fixture
def open_tmp():
    """A temporary folder the unprivileged user can enter (pytest's tmp_path is 0700)."""
    path = Path(tempfile.mkdtemp(prefix="hdtorque-ro-"))
    path.chmod(0o755)
    yield path
    for p in path.rglob("*"):
        if p.is_dir():
            p.chmod(0o755)
    shutil.rmtree(path)


_CHILD = """
import contextlib, io, json, os, sys
from hdtorque.cli import main
results = []
for args in json.loads(sys.argv[1]):
    if args[0] == "identify" and "--plot-dir" not in args and "--out" not in args:
        os.chdir("ro")  # the default plot folder is the cwd
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(args)
    os.chdir(os.environ["WORK"])
    results.append([code, out.getvalue(), err.getvalue()])
print(json.dumps(results))
"""


def test_read_only_folder(open_tmp):
    """Every command refuses a read-only output folder up front (run as an unprivileged
    user in one child process: root writes anywhere)."""
    work = open_tmp / "w"
    work.mkdir()
    (work / "data.csv").write_text("freq_hz,re,im\n" + "".join(
        f"{f},{1.0 / f},{-0.5 / f}\n" for f in range(1, 40)))
    (work / "ro" / "data.csv").parent.mkdir()
    (work / "ro" / "data.csv").write_text((work / "data.csv").read_text())
    cache = open_tmp / "cache"
    cache.mkdir()
    cache.chmod(0o777)
    for d in ("ro", "out"):
        (work / d).mkdir(exist_ok=True)
        (work / d).chmod(0o555)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "MPLCONFIGDIR": str(cache),
           "HOME": str(cache), "WORK": str(work)}
    prefix = _unprivileged()
    probe = subprocess.run([*prefix, sys.executable, "-c", "import hdtorque"], cwd=work,
                           env=env, capture_output=True, text=True, timeout=120)
    if probe.returncode != 0:  # e.g. a checkout inside a 0700 folder the user cannot enter
        pytest.skip("the unprivileged user cannot import hdtorque from this checkout: "
                    + (probe.stderr.strip().splitlines() or ["?"])[-1])
    proc = subprocess.run([*prefix, sys.executable, "-c", _CHILD, json.dumps(READ_ONLY)],
                          cwd=work, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    results = json.loads(proc.stdout)
    for args, (code, out, err) in zip(READ_ONLY, results, strict=True):
        assert_one_line_error(code, out, err, "Permission denied")
        assert "ro" in err or "out" in err or "'.'" in err, (args, err)
    assert sorted(os.listdir(work / "ro")) == ["data.csv"] and os.listdir(work / "out") == []


def test_hdtorque_alone_prints_help(capsys):
    code, out, err = run(capsys)
    assert code == 0 and "Usage" in out and "simulate" in out and err == ""
    code, out, err = run(capsys, "plant")
    assert code == 0 and "bode" in out and err == ""


def test_order_above_nyquist_is_a_warning(workdir, monkeypatch, capsys):
    import hdtorque.app.scenario as scenarios

    def stop(*_a, **_k):
        raise HdtorqueError("stopped before the simulation")

    monkeypatch.setattr(scenarios, "run_scenario", stop)
    code, out, err = run(capsys, "simulate", "quasi-constant", "--set",
                         "controller.orders=[2, 500]")
    assert code == 2 and out == ""
    warning, error = err.strip().splitlines()
    assert warning.startswith("hdtorque: warning: order 500 at 11.4 rps is 5700 Hz, above the "
                              "Nyquist frequency 4883 Hz")
    assert "stopped before" in error
    code, out, err = run(capsys, "simulate", "quasi-constant", "--set", "controller.orders=[2]")
    assert "Nyquist" not in err


UNSTABLE = ["constant-speed", "-c", "imc", "--set", "scenario.revolutions=20",
            "--set", "plant.motor_inertia=3", "--set", "plant.sensor_stiffness=2000",
            "--set", "plant.dac_range=1e6", "--set", "plant.dac_bits=0"]


@pytest.fixture
def tight_limit(monkeypatch):
    """The simulator's divergence limit lowered to 100 Nm, for an IMC that fails (8) here
    (its |y| grows from 6 to 1000 Nm rms over 25 revolutions)."""
    import hdtorque.app.scenario as scenarios
    from hdtorque.sim.run import simulate

    monkeypatch.setattr(scenarios, "simulate", functools.partial(simulate, y_limit=100.0))


def test_diverged_simulation_exits_3_and_counts_revolutions_from_1(tight_limit, capsys):
    code, out, err = run(capsys, "simulate", *UNSTABLE, "--json")
    assert code == 3
    d = json.loads(out)
    n = d["diverged_at_revolution"]
    assert d["diverged"] and n > 2
    assert [r["revolution"] for r in d["revolutions"]] == list(range(1, n))
    assert err.strip().splitlines()[-1] == (
        f"hdtorque: error: the simulation diverged in revolution {n} (|y| or |u| beyond the "
        f"simulator's limit) (exit code 3)")
    code, out, err = run(capsys, "simulate", *UNSTABLE)
    assert code == 3
    lines = out.strip().splitlines()
    assert f"DIVERGED in revolution {n}" in lines[0]
    assert int(lines[-1].split()[0]) == n - 1  # the table counts complete revolutions from 1
    assert f"diverged in revolution {n}" in err
