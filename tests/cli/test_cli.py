import subprocess
import sys

from hdtorque.cli import main


def test_demo_prints_order_2(capsys):
    assert main(["demo", "--revolutions", "5"]) == 0
    out = capsys.readouterr().out
    assert "order-2 error amplitude" in out


def test_bad_value_is_one_line_exit_2(capsys):
    assert main(["demo", "--wc", "-3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["hdtorque: error: wc must be > 0 rad/s, got -3.0"]


def test_console_script_no_traceback():
    p = subprocess.run([sys.executable, "-m", "hdtorque", "demo", "--wc", "-1"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr
    assert p.stderr.count("\n") == 1
