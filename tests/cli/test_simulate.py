import json
import tomllib

import pytest

from hdtorque.cli import main


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_simulate_json(capsys):
    code, out, err = run(capsys, "simulate", "quasi-constant", "--controller", "imc", "--json",
                         "--set", "scenario.revolutions=3")
    assert code == 0
    d = json.loads(out)
    for key in ("scenario", "controller", "revolutions", "diverged", "diverged_at_revolution",
                "sim_time_s", "wall_s", "real_time_factor"):
        assert key in d
    rev = d["revolutions"][0]
    assert rev["index"] == 0
    assert set(rev["order_amplitude_nm"]) == {"1", "2", "3", "4", "5", "6"}
    assert rev["mean_speed_rps"] > 0 and rev["rms_error_nm"] > 0
    assert len(d["revolutions"]) == 3


def test_simulate_json_learned_weights(capsys):
    code, out, _ = run(capsys, "simulate", "quasi-constant", "--json",
                       "--set", "scenario.revolutions=3")
    d = json.loads(out)
    assert d["controller"] == "dob-rlc"
    assert len(d["learned_weights"]["2"]) >= 2
    assert set(d["learned_weights"]["2"][0]) == {"cos", "sin"}


def test_simulate_plot(tmp_path, capsys):
    code, out, _ = run(capsys, "simulate", "quasi-constant", "-c", "imc", "--plot",
                       "--out", str(tmp_path), "--set", "scenario.revolutions=2")
    assert code == 0
    assert (tmp_path / "quasi-constant-imc.png").stat().st_size > 10000
    assert (tmp_path / "result.json").exists()


@pytest.mark.parametrize("args,needle", [
    (["--set", "plant.motor_inertia=-1"], "plant.motor_inertia must be > 0 kg m^2, got -1.0"),
    (["--set", "plant.gear_k2=0"], "plant.gear_k2 must be > 0"),
    (["--set", "plant.viscous_friction=-2"], "plant.viscous_friction must be >= 0"),
    (["--set", "plant.coulomb_friction=nan"], "plant.coulomb_friction must be a finite number"),
    (["--set", "plant.bogus=1"], "unknown key plant.bogus"),
    (["--set", "nosection=1"], "--set expects section.key=value"),
    (["--set", "scenario.initial_speed_rps=0"], "never completes a motor revolution"),
    (["--controller", "pid"], "error: controller.name must be one of"),
    (["--set", "plant.inertia_scale=-1"], "plant.inertia_scale must be > 0, got -1.0"),
])
def test_bad_input_is_one_line(capsys, args, needle):
    code, out, err = run(capsys, "simulate", "quasi-constant", *args)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], err
    assert "Traceback" not in err


def test_malformed_toml(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text("[plant\nmotor_inertia = ")
    code, _, err = run(capsys, "simulate", "quasi-constant", "--config", str(f))
    assert code == 2 and "is not valid TOML" in err and len(err.strip().splitlines()) == 1


def test_unknown_scenario(capsys):
    code, _, err = run(capsys, "simulate", "fast")
    assert code == 2 and "scenario.name must be one of" in err


def test_config_show_is_complete_toml(capsys):
    code, out, _ = run(capsys, "config", "show")
    assert code == 0
    data = tomllib.loads(out)
    assert data["plant"]["gear_ratio"] == 100.0
    assert "motor_inertia" in data["plant"] and "load_inertia" in data["plant"]
    assert data["controller"]["q_do_cutoff_hz"] == 180.0
    keys = [line for line in out.splitlines() if "=" in line and not line.startswith("#")]
    comments = [line for line in out.splitlines() if line.startswith("# ")]
    assert len(comments) >= len(keys)
    assert "[kg m^2]" in out and "[rad/s]" in out


def test_config_file_roundtrip(tmp_path, capsys):
    run(capsys, "config", "show")
    code, out, _ = run(capsys, "config", "show")
    f = tmp_path / "c.toml"
    f.write_text(out.replace('name = "dob-rlc"', 'name = "imc"'))
    code, out, _ = run(capsys, "simulate", "quasi-constant", "--config", str(f), "--json",
                       "--set", "scenario.revolutions=2")
    assert code == 0 and json.loads(out)["controller"] == "imc"


def test_plant_bode(tmp_path, capsys):
    code, out, _ = run(capsys, "plant", "bode", "--out", str(tmp_path))
    assert code == 0 and (tmp_path / "plant-bode.png").exists()
    assert "max |error|" in out


@pytest.mark.parametrize("name", ["dob-rlc-memory", "rlc-error", "dob-afc", "dob-rlc-pc"])
def test_every_learning_controller_reports_its_weights(capsys, name):
    code, out, _ = run(capsys, "simulate", "quasi-constant", "-c", name, "--json",
                       "--set", "scenario.revolutions=3")
    weights = json.loads(out)["learned_weights"]
    assert "2" in weights and len(weights["2"]) >= 2
    last = weights["2"][-1]
    assert abs(last["cos"]) + abs(last["sin"]) > 0.05  # it learned something at order 2


def test_memory_table_coefficients_match_the_feedforward(capsys):
    """The reported order-2 weights of the memory form reproduce its u_ff's order 2."""
    from hdtorque.analysis import order_amplitudes, revolution_bounds
    from hdtorque.app.scenario import learned_weights, run_scenario
    from hdtorque.config import load_config

    run = run_scenario(load_config(overrides=['controller.name="dob-rlc-memory"',
                                              "scenario.revolutions=4"]))
    last = learned_weights(run)["2"][-2]  # the weights applied during the last revolution
    a, b = revolution_bounds(run.result.q_m)[-1]
    amp = order_amplitudes(run.result.q_m[a:b + 1], run.result.u_ff[a:b + 1], [2])[0]
    assert amp == pytest.approx((last["cos"] ** 2 + last["sin"] ** 2) ** 0.5, rel=0.05)


def test_a_loop_held_at_the_command_limit_is_reported(capsys):
    # imc at wc = 20000 fails condition (8); the safe runtime holds it at +-max_command_nm
    # (|y_true| stays below max_measurement_nm: not diverged by the rule), and says so
    code, out, err = run(capsys, "simulate", "quasi-constant", "--controller", "imc", "--json",
                         "--set", "scenario.revolutions=6", "--set", "controller.wc=20000")
    assert code == 0
    d = json.loads(out)
    assert d["diverged"] is False
    samples = round(d["sim_time_s"] / 1.024e-4)
    assert d["faults"]["limited_commands"] > 0.5 * samples  # at the limit nearly always
    assert any("at its limit" in w for w in d["warnings"])
    assert "warning: the command was at its limit" in err
    code, out, err = run(capsys, "simulate", "quasi-constant", "--controller", "imc", "--json",
                         "--set", "scenario.revolutions=3")
    assert json.loads(out)["warnings"] == [] and "at its limit" not in err
