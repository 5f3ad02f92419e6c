"""``hdtorque stability`` and the condition-(15) warnings of ``hdtorque simulate``."""

import json

import pytest

from hdtorque.cli import main


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_parses_with_the_documented_keys(capsys):
    code, out, err = run(capsys, "stability", "--json", "--speed-rps", "10:40:10",
                         "--set", "scenario.name=constant-speed")
    assert code == 0, err
    d = json.loads(out)
    c8 = d["condition_8"]
    assert c8["holds"] is True and all(len(r) == 2 for r in c8["roots"])
    assert set(d["condition_9"]) >= {"holds", "max", "at_hz"}
    rows = d["condition_15"]
    assert [r["speed_rps"] for r in rows] == [10.0, 20.0, 30.0, 40.0]
    for r in rows:
        assert set(r) >= {"speed_rps", "order", "frequency_hz", "rho", "holds"}
        assert r["order"] == 2 and r["frequency_hz"] == 2 * r["speed_rps"]
    assert [r["holds"] for r in rows] == [True, True, True, False]
    (lo, hi), = d["converging_speed_range_rps"]["2"]
    assert lo == 10.0 and 35.0 < hi < 36.5


def test_one_speed_and_a_plant_set(capsys):
    code, out, _ = run(capsys, "stability", "--json", "--speed-rps", "20:20:1",
                       "--set", "scenario.name=constant-speed",
                       "--vary", "plant.motor_inertia=0.2:0.3:2")
    assert code == 0
    d = json.loads(out)
    assert len(d["plants"]) == 2 and len(d["condition_15"]) == 1
    assert d["condition_15"][0]["rho"] == pytest.approx(2.526, abs=0.01)  # the 0.2 plant
    assert d["converging_speed_range_rps"]["2"] == []


def test_text_table_and_lifted_column(capsys):
    code, out, _ = run(capsys, "stability", "--speed-rps", "10:30:10", "--lifted",
                       "--set", "scenario.name=constant-speed")
    assert code == 0
    assert "condition (8) holds" in out and "condition (15)" in out
    assert "rho_lifted" in out and "converging speed range, order 2: 10-30 rps" in out
    c15, _, within = out.partition("within the run")
    for part in (c15, within):  # condition (15)'s rows, then the run's prediction's
        assert len([ln for ln in part.splitlines() if ln.strip().startswith(
            ("10.000", "20.000", "30.000"))]) == 3


def test_pendulum_note(capsys):
    code, out, _ = run(capsys, "stability", "--speed-rps", "11.4:11.4:1")
    assert code == 0
    assert "condition (8) FAILS" in out and "sqrt(G/J_L)" in out


def test_plot_and_out(tmp_path, capsys):
    code, out, _ = run(capsys, "stability", "--speed-rps", "5:40:5", "--plot", "--out",
                       str(tmp_path), "--set", "scenario.name=constant-speed")
    assert code == 0
    assert (tmp_path / "stability-dob-rlc.png").stat().st_size > 10000
    assert json.loads((tmp_path / "stability.json").read_text())["controller"] == "dob-rlc"


def test_memory_form(capsys):
    code, out, _ = run(capsys, "stability", "-c", "dob-rlc-memory", "--json", "--speed-rps",
                       "5:30:25", "--set", "scenario.name=constant-speed")
    assert code == 0
    d = json.loads(out)
    assert d["condition_9"]["holds"] is False and d["condition_9"]["speed_rps"] == 30.0
    assert d["condition_15"] == []


@pytest.mark.parametrize("args,needle", [
    (["--speed-rps", "12:10:1"], "speed range is reversed"),
    (["--speed-rps", "10:20:0"], "step must be > 0"),
    (["--speed-rps", "fast"], "--speed-rps expects LO:HI:STEP"),
    (["--vary", "plant.bogus=1:2:3"], "unknown ActuatorParams field"),
    (["--vary", "motor_inertia=0.2:0.4:3"], "--vary expects plant.FIELD=LO:HI:N"),
    (["--vary", "plant.motor_inertia=0.4:0.2:3"], "reversed"),
    (["--controller", "dob-feedback"], "dob-feedback has its DOB inside"),
    (["--set", "plant.motor_inertia=-1"], "plant.motor_inertia must be > 0"),
])
def test_errors_are_one_line_exit_2(capsys, args, needle):
    code, out, err = run(capsys, "stability", *args)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hdtorque: error: ")
    assert needle in lines[0]


def test_simulate_warns_when_condition_15_fails(capsys):
    code, out, err = run(capsys, "simulate", "constant-speed", "--set",
                         "scenario.initial_speed_rps=50", "--set", "scenario.revolutions=2")
    assert code == 0
    assert ("hdtorque: warning: condition (15) fails for order 2 at 50 rps: rho = 1.36"
            in err)
    code, out, err = run(capsys, "simulate", "constant-speed", "--set", "scenario.revolutions=2")
    assert code == 0 and "warning" not in err


def test_quasi_constant_predicts_per_speed_whether_the_learner_converges_in_the_run(capsys):
    args = ("stability", "-c", "dob-rlc", "--speed-rps", "11:41:30", "--set",
            "scenario.name=quasi-constant", "--set", "scenario.revolutions=24")
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    conv = json.loads(out)["run_convergence"]
    assert conv["load"] == "pendulum"
    assert [(r["speed_rps"], r["verdict"]) for r in conv["rows"]] == [
        (11.0, "converges"), (41.0, "diverges")]
    assert all(r["revolutions"] == 24 and r["window"] == 4 for r in conv["rows"])
    code, out, err = run(capsys, *args[:4], "11:11:1", *args[5:])  # the text, one speed
    assert code == 0, err
    assert "within the run (24 revolutions, the last 4" in out
    assert "converges" in out
