import json
import subprocess
import sys

from hdtorque.cli import main


def test_demo_reproduces_the_experiments(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "quasi-constant" in out and "variable-speed" in out
    for name in ("imc", "dob-rlc", "dob-rlc-memory", "rlc-error", "dob-feedback", "dob-afc"):
        assert name in out
    report = (tmp_path / "report.md").read_text()
    assert "| `dob-rlc` |" in report
    for fig in ("fig5-quasi-constant.png", "fig6-variable-speed.png", "fig7-spectra.png"):
        assert (tmp_path / fig).stat().st_size > 20000
        assert fig in report
    data = json.loads((tmp_path / "demo.json").read_text())
    rows = {r["controller"]: r for r in data["quasi-constant"]}
    assert rows["imc"]["reduction_db"] == 0.0
    assert rows["dob-rlc"]["reduction_db"] <= -20.0


def test_bad_value_is_one_line_exit_2(capsys):
    assert main(["demo", "--set", "controller.wc=-3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["hdtorque: error: controller.wc must be > 0 rad/s, got -3.0"]


def test_console_script_no_traceback():
    p = subprocess.run([sys.executable, "-m", "hdtorque", "demo", "--set", "controller.wc=-1"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr
    assert p.stderr.count("\n") == 1
