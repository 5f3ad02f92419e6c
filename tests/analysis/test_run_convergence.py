"""hdtorque.analysis.run_convergence and ripple_model: the run's prediction against runs."""

import math

import numpy as np
import pytest

from hdtorque.analysis.run_convergence import (
    VERDICTS,
    run_convergence,
    scenario_convergence,
    velocity_error_constant,
)
from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import DesignError, ParameterError
from hdtorque.plant.physical import ActuatorParams
from hdtorque.plant.ripple_model import ripple_response
from hdtorque.sim.reference import Reference

RLC = design_controller()
IMC = design_controller(ControllerSettings(name="imc"))
QC = Reference.quasi_constant()


def _run(scenario, name, speed, revs, *extra):
    cfg = load_config(overrides=[f'scenario.name="{scenario}"', f'controller.name="{name}"',
                                 f"scenario.initial_speed_rps={speed}",
                                 f"scenario.revolutions={revs}", *extra])
    return run_scenario(cfg, trace=False).revolutions


def test_ripple_model_predicts_imc_on_the_dynamometer():
    """No drift on the dynamometer: the kinematic error's order-2 ripple through the IMC loop
    at 23 rev/s (3.79 Nm simulated) and 27 rev/s (2.80 Nm)."""
    for speed in (23.0, 27.0):
        pred = run_convergence(IMC, ActuatorParams(), Reference(), speed_rps=speed,
                               revolutions=8, load="clamped")
        sim = np.mean([m.order_amplitude_nm[2] for m in _run("constant-speed", "imc",
                                                              speed, 8)[-4:]])
        assert pred.imc_amplitude_nm[-1] == pytest.approx(sim, rel=0.05)
        assert np.all(pred.imc_speeds_rps == speed)


def test_the_speed_drift_on_the_pendulum_is_imcs_lag():
    """quasi-constant from 11 rev/s: +3.0 rev/s over 24 revolutions simulated (IMC), the
    prediction within 0.6 rev/s; the lag alone accounts for it (4/wc)."""
    pred = run_convergence(IMC, ActuatorParams(), QC, speed_rps=11.0, revolutions=24)
    sim = _run("quasi-constant", "imc", 11.0, 24)
    assert pred.imc_speeds_rps[23] == pytest.approx(sim[-1].mean_speed_rps, abs=0.6)
    assert velocity_error_constant(IMC) == pytest.approx(4.0 / IMC.settings.wc, rel=1e-6)


def test_verdicts_and_json_over_speeds():
    conv = scenario_convergence(RLC, ActuatorParams(), QC, speeds_rps=[11.0, 41.0],
                                revolutions=24)
    a, b = conv.runs
    assert (a.verdict, b.verdict) == ("converges", "diverges")
    assert a.converges and not b.converges and a.ratio < 0.3 < 0.7 < b.ratio
    assert a.revolutions_needed is not None and a.revolutions_needed <= 24
    assert b.revolutions_needed is None and a.verdict in VERDICTS
    rows = conv.to_dict()["rows"]
    assert [r["speed_rps"] for r in rows] == [11.0, 41.0]
    for key in ("converges", "verdict", "ratio_to_imc", "revolutions_needed", "rho_first",
                "drift_floor_last", "speed_change_per_revolution_rps",
                "ripple_sensitivity_nm_per_rps", "amplitude_nm_last", "imc_amplitude_nm_last"):
        assert key in rows[0]
    assert len(rows[0]["amplitude_nm"]) == 24
    assert 0.05 < rows[0]["speed_change_per_revolution_rps"] < 0.2


def test_the_drift_term_is_the_residual_of_a_changing_target():
    """With K G -> small (a slow learner), the residual tracks the ripple's drift."""
    r = run_convergence(RLC, ActuatorParams(), QC, speed_rps=15.0, revolutions=24)
    assert np.all(r.drift_floor > 0) and math.isfinite(r.ripple_sensitivity_nm_per_rps)
    assert r.ripple_sensitivity_nm_per_rps > 0


def test_imc_has_no_learning_verdict():
    r = run_convergence(IMC, ActuatorParams(), QC, speed_rps=11.0, revolutions=12)
    assert r.verdict == "no learning" and not r.converges and r.order is None


def test_bad_arguments_are_refused():
    with pytest.raises(ParameterError, match="revolutions must be"):
        run_convergence(RLC, ActuatorParams(), QC, speed_rps=11.0, revolutions=0)
    with pytest.raises(ParameterError, match="window must be"):
        run_convergence(RLC, ActuatorParams(), QC, speed_rps=11.0, revolutions=3, window=4)
    with pytest.raises(ParameterError, match="target_ratio must be"):
        run_convergence(RLC, ActuatorParams(), QC, speed_rps=11.0, revolutions=8,
                        target_ratio=0.0)
    with pytest.raises(ParameterError, match="speeds_rps"):
        run_convergence(RLC, ActuatorParams(), QC, speed_rps=-1.0, revolutions=8)
    with pytest.raises(DesignError, match="Fourier-form"):
        run_convergence(design_controller(ControllerSettings(name="dob-rlc-memory")),
                        ActuatorParams(), QC, speed_rps=11.0, revolutions=8)


def test_ripple_response_is_affine_in_the_operating_torque():
    from hdtorque.plant.physical import PhysicalActuator

    act = PhysicalActuator(load="pendulum")
    plant = act.linearize(operating_torque=5.0)
    om = 2 * np.pi * np.array([20.0, 40.0])
    y = [ripple_response(plant, om, operating_torque=t, motor_speed=-1.0, params=act.params)
         for t in (0.0, 1.0, 3.0)]
    assert np.allclose(y[2] - y[0], 3 * (y[1] - y[0]))
