"""Identification on the actuator simulator, and designs built on the fitted model (issue 5).

The experiment runs on the physical actuator model turning against a dynamometer at the
paper's 11.4 rps; the fitted model replaces P_n through ``nominal.model_file``.
"""

import dataclasses
import importlib.util
import json
import math

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import run_scenario
from hdtorque.cli import main
from hdtorque.config import load_config
from hdtorque.controllers import design_controller
from hdtorque.controllers.loops import learning_gain_discrete
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import ParameterError
from hdtorque.ident import (
    DEFAULT_ACTUATOR_MULTISINE,
    identify_actuator,
    load_model,
    save_model,
    shaped_multisine,
)
from hdtorque.lti import discretize
from hdtorque.plant import ActuatorParams, PhysicalActuator

SPEED_RPS = paper.INITIAL_SPEED_RPS  # 11.4
ORDER_2_RAD_S = 2 * 2 * math.pi * SPEED_RPS
HAS_STABILITY = (importlib.util.find_spec("hdtorque.analysis.stability") is not None
                 and importlib.util.find_spec("hdtorque.cli.stability") is not None)


@pytest.fixture(scope="module")
def experiment():
    act = PhysicalActuator(ActuatorParams(), initial_speed_rps=-SPEED_RPS, load="constant-speed")
    return identify_actuator(act)


@pytest.fixture(scope="module")
def model_file(experiment, tmp_path_factory):
    return save_model(tmp_path_factory.mktemp("model") / "fitted.toml", experiment.fit)


@pytest.fixture(scope="module")
def plants():
    act = PhysicalActuator(ActuatorParams(), initial_speed_rps=-SPEED_RPS)
    return {"clamped": act.linearize(load="clamped"), "pendulum": act.linearize(load="pendulum")}


def _poles_error(poles, reference) -> float:
    return max(np.min(np.abs(np.asarray(poles) - p)) / abs(p) for p in reference)


def _imc_loop_poles(design, plant):
    """Condition (8) on the runtime: poles of K, M and the ZOH-sampled P in the IMC loop."""
    k = design.imc.k.to_control()
    m = design.imc.model.to_control()
    c = control.feedback(k, m, sign=1)  # C = K / (1 - K M), every state of K and M kept
    pd = discretize(plant, design.dt, method="zoh").to_control()
    return control.poles(control.feedback(pd * c, 1))


def _rho_2(design, plant) -> float:
    """Condition (15) at order 2 and 11.4 rps: |1 - G_d| with the discrete realizations."""
    return float(abs(1.0 - learning_gain_discrete(design, plant, [ORDER_2_RAD_S])[0]))


# --------------------------------------------------------------------------- the experiment


def test_shaped_multisine_is_flat_then_rises_with_the_roll_off():
    ex = shaped_multisine(DEFAULT_ACTUATOR_MULTISINE)
    n = ex.period_samples
    a = np.abs(np.fft.rfft(ex.u[:n]))[ex.lines]
    f = ex.freq_hz
    assert float(np.max(np.abs(ex.u))) == pytest.approx(20.0)
    low = a[f < 30]
    assert np.ptp(low) < 1e-9 * low.max()  # flat through the resonance
    assert a[-1] / a[0] == pytest.approx(10.0)  # boosted 10x where |P_n| has fallen 20 dB
    with pytest.raises(ParameterError, match="boost must be >= 1, got 0.5"):
        shaped_multisine(DEFAULT_ACTUATOR_MULTISINE, boost=0.5)


def test_fit_within_2db_of_the_measured_frf_2_to_300_hz(experiment):
    f, err_db = experiment.error_db(2.0, 300.0)
    assert np.max(np.abs(err_db)) <= 2.0  # measured: 0.018 dB
    assert experiment.max_error_db() == pytest.approx(np.max(np.abs(err_db)))
    # the coherent lines cover the band: 2.4 Hz .. 283 Hz of 41 lines in 2-300 Hz
    assert f[0] < 2.5 and f[-1] > 250
    band = (experiment.frf.freq_hz >= 2) & (experiment.frf.freq_hz <= 300)
    assert f.size >= np.sum(band) - 3
    # the order-2 ripple (2 x the motor speed) makes its neighbour line non-coherent
    excluded = experiment.excluded_freq_hz
    assert any(abs(x - 2 * SPEED_RPS) < 1.5 for x in excluded)
    assert np.all(experiment.frf.coherence[~experiment.coherent] < 0.8)
    # the measurement itself stays in the gear's first (linear) stiffness segment
    lo, hi = experiment.output_range_nm
    assert -14.0 < lo and hi < 14.0


def test_fitted_model_matches_the_actuator_and_p_n(experiment, plants):
    fit = experiment.fit
    assert fit.order == 4 and fit.num_order == 1  # the structural-damping zero near 1.6 kHz
    assert np.all(fit.zeros.real < 0) and np.all(fit.poles.real < 0)
    lin = plants["clamped"]
    assert _poles_error(fit.poles, control.poles(lin)) < 0.01  # measured: 0.08 %
    assert _poles_error(fit.poles, paper.nominal_plant_zpk()[1]) < 0.01
    assert fit.dc_gain == pytest.approx(float(lin.dcgain()), rel=0.01)
    assert abs(fit.zeros[0] - control.zeros(lin)[0]) < 0.05 * abs(control.zeros(lin)[0])


def test_experiment_rejects_a_command_beyond_the_dac():
    act = PhysicalActuator(ActuatorParams(), initial_speed_rps=-SPEED_RPS, load="constant-speed")
    params = dataclasses.replace(DEFAULT_ACTUATOR_MULTISINE, amplitude=70.0)
    with pytest.raises(ParameterError, match=r"exceeds the D/A range \+-60 Nm"):
        identify_actuator(act, params)


# ------------------------------------------------------------------ designs on the fitted model


def test_imc_dob_rlc_on_the_fit_passes_conditions_8_and_15(experiment, plants):
    fitted = design_controller(ControllerSettings(name="dob-rlc"), nominal=experiment.fit.sys)
    ours = design_controller(ControllerSettings(name="dob-rlc"))
    # (8): the torque loop on the held output (the plant the FRF was measured on)
    z = _imc_loop_poles(fitted, plants["clamped"])
    assert np.max(np.abs(z)) < 1.0  # measured: 0.99858, the paper's design 0.99858
    # on the free pendulum one root stays outside for ANY torque controller (the load's
    # rigid-body zero +sqrt(G/J_L)); the fitted design has exactly the paper design's roots
    radii = np.sort(np.abs(_imc_loop_poles(fitted, plants["pendulum"])))[::-1]
    paper_radii = np.sort(np.abs(_imc_loop_poles(ours, plants["pendulum"])))[::-1]
    assert np.sum(radii >= 1.0) == np.sum(paper_radii >= 1.0) == 1
    assert radii[0] == pytest.approx(paper_radii[0], abs=1e-6)
    # (15) at order 2, 11.4 rps, on the actual plant (pendulum) and with the output held
    for name in ("pendulum", "clamped"):
        rho = _rho_2(fitted, plants[name])
        assert rho < 1.0, name  # measured: 0.372 (pendulum), 0.340 (clamped)
        assert rho == pytest.approx(_rho_2(ours, plants[name]), abs=0.05)  # paper: 0.361, 0.321


def _order_2(*overrides, controller):
    run = run_scenario(load_config(overrides=["scenario.name=quasi-constant",
                                              f"controller.name={controller}", *overrides]))
    assert not run.result.diverged
    return mean_order_amplitude(run.revolutions, 2, first=4)


def test_quasi_constant_with_the_model_file_reduces_order_2(model_file):
    use = f"nominal.model_file={json.dumps(str(model_file))}"
    reduction = 20 * math.log10(_order_2(use, controller="dob-rlc")
                                / _order_2(use, controller="imc"))
    paper_design = 20 * math.log10(_order_2(controller="dob-rlc") / _order_2(controller="imc"))
    assert reduction <= -20.0  # measured: -21.3 dB
    assert abs(reduction - paper_design) <= 3.0  # the paper's design on P_n: -21.3 dB


def test_simulate_command_uses_the_model_file(model_file, capsys):
    assert main(["simulate", "quasi-constant", "--set", f"nominal.model_file={model_file}",
                 "--json"]) == 0
    revs = json.loads(capsys.readouterr().out)["revolutions"]
    cli = np.mean([r["order_amplitude_nm"]["2"] for r in revs[4:]])
    use = f"nominal.model_file={json.dumps(str(model_file))}"
    assert cli == pytest.approx(_order_2(use, controller="dob-rlc"), rel=1e-12)
    assert cli != _order_2(controller="dob-rlc")  # not the design on P_n


@pytest.mark.skipif(not HAS_STABILITY, reason="the stability command is not there yet")
def test_stability_command_uses_the_model_file(model_file, capsys):
    argv = ["stability", "--speed-rps", "11.4", "--json"]
    assert main([*argv, "--set", f"nominal.model_file={model_file}"]) == 0
    rows = json.loads(capsys.readouterr().out)["condition_15"]
    assert main(argv) == 0
    paper_rows = json.loads(capsys.readouterr().out)["condition_15"]
    assert rows[0]["order"] == 2 and rows[0]["holds"]
    assert rows[0]["rho"] != paper_rows[0]["rho"]


@pytest.mark.parametrize("command", [["simulate", "quasi-constant"], ["stability"]])
@pytest.mark.parametrize(("text", "message"), [
    ("num = [1.0\n", "not a valid TOML file"),
    ("num = [1.0]\n", "missing key 'den'"),
    ("num = [1.0, 2.0, 3.0]\nden = [1.0, 1.0]\n", "the model must be proper"),
])
def test_bad_model_file_is_one_line_exit_2(tmp_path, capsys, command, text, message):
    if command[0] == "stability" and not HAS_STABILITY:
        pytest.skip("the stability command is not there yet")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    assert main([*command, "--set", f"nominal.model_file={bad}", "--json"]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert captured.out == "" and len(err) == 1
    assert err[0].startswith(f"hdtorque: error: {bad}") and message in err[0]


def test_non_minimum_phase_model_file_is_one_line_exit_2(tmp_path, capsys):
    bad = save_model(tmp_path / "nmp.toml", control.tf([-1.0, 100.0], [1.0, 20.0, 10000.0]))
    assert main(["simulate", "quasi-constant", "--set", f"nominal.model_file={bad}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "non-minimum-phase" in err[0]


# ------------------------------------------------------------------------------------ the CLI


def test_identify_simulate_runs_on_the_actuator(tmp_path, capsys):
    model = tmp_path / "m.toml"
    assert main(["identify", "--simulate", "--json", "--out", str(model)]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["source"]["plant"].startswith("physical actuator")
    assert res["source"]["dynamometer_speed_rps"] == -SPEED_RPS
    ex = res["experiment"]
    assert ex["max_error_db_2_300_hz"] <= 2.0
    assert ex["lines_used"] + len(ex["excluded"]) == ex["excitation"]["lines"] == 48
    assert all(x["coherence"] < 0.8 for x in ex["excluded"])
    assert res["linearization"]["max_pole_error_pct"] < 1.0
    assert res["reference"]["max_pole_error_pct"] < 1.0  # against P_n
    assert np.allclose(load_model(model).den[0][0], res["den"])
    assert main(["identify", "--simulate"]) == 0
    text = capsys.readouterr().out
    assert "simulated actuator on a dynamometer at -11.4 rps" in text
    assert "excluded" in text and "23.2" in text


def test_identify_simulate_follows_the_configured_actuator(capsys):
    argv = ["identify", "--simulate", "--json", "--set", "plant.motor_inertia=0.4"]
    assert main(argv) == 0
    res = json.loads(capsys.readouterr().out)
    lin = PhysicalActuator(ActuatorParams(motor_inertia=0.4)).linearize(load="clamped")
    poles = [complex(*p) for p in res["poles"]]
    assert _poles_error(poles, control.poles(lin)) < 0.01
    assert res["reference"]["max_pole_error_pct"] > 5.0  # no longer P_n's resonance


@pytest.mark.parametrize(("argv", "message"), [
    (["--plant", "rigid"], "--plant must be one of actuator, nominal, got 'rigid'"),
    (["--amplitude", "70"], "the command's peak"),
    (["--min-coherence", "1.5"], "min_coherence must be in [0, 1)"),
    (["--set", "plant.motor_inertia=-1"], "plant.motor_inertia must be > 0"),
])
def test_identify_simulate_errors_are_one_line_exit_2(capsys, argv, message):
    assert main(["identify", "--simulate", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("hdtorque: error: ") and message in err[0]
