"""hdtorque.app.scenario: a Config mapped to actuator, reference, plant, design, nominal model."""

import warnings

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.app import scenario as app_scenario
from hdtorque.app.scenario import (
    Scenario,
    build_actuator,
    build_design,
    build_reference,
    build_scenario,
    nominal_model,
    run_scenario,
    scenario_plant,
)
from hdtorque.config import load_config
from hdtorque.errors import ConfigError
from hdtorque.ident import save_model


def test_nominal_model_is_none_without_a_model_file():
    assert nominal_model(load_config()) is None


def test_nominal_model_reads_the_configured_model_file(tmp_path):
    path = save_model(tmp_path / "pn.toml", 1.1 * paper.nominal_plant())
    cfg = load_config(overrides=[f"nominal.model_file={str(path)!r}"])
    pn = nominal_model(cfg)
    assert np.isclose(float(np.real(pn.dcgain())), 1.1 * float(paper.nominal_plant().dcgain()))
    design = build_design(cfg)
    assert np.isclose(design.imc.nominal[2], 1.1 * paper.nominal_plant_zpk()[2])


@pytest.mark.parametrize("name, load", [("quasi-constant", "pendulum"),
                                        ("variable-speed", "pendulum"),
                                        ("constant-speed", "constant-speed")])
def test_build_actuator_takes_the_scenarios_load_and_negative_initial_speed(name, load):
    cfg = load_config(overrides=[f"scenario.name={name}", "scenario.initial_speed_rps=7.5",
                                 "plant.motor_inertia=0.25"])
    act = build_actuator(cfg)
    assert act.load == load
    assert act.initial_speed_rps == -7.5
    assert act.params.motor_inertia == 0.25


def test_build_reference_per_scenario():
    quasi = build_reference(load_config())
    assert quasi == build_reference(load_config(overrides=["scenario.name=quasi-constant"]))
    const = build_reference(load_config(overrides=["scenario.name=constant-speed",
                                                   "scenario.torque_nm=3.0"]))
    assert const.const == 3.0
    var = build_reference(load_config(overrides=["scenario.name=variable-speed",
                                                 "scenario.cycles=2"]))
    assert var != quasi and var != const


def test_scenario_plant_is_the_free_pendulum_or_the_clamped_actuator():
    free = scenario_plant(load_config())
    assert free.label == "linearized actuator (quasi-constant)"
    assert np.sum(control.poles(free.sys).real > 0) == 1  # the rigid-body pole
    dyno = scenario_plant(load_config(overrides=["scenario.name=constant-speed"]))
    assert dyno.label == "linearized actuator (constant-speed)"
    assert np.all(control.poles(dyno.sys).real < 0)
    assert np.isclose(float(dyno.sys.dcgain()), 1.0, atol=1e-6)


def test_build_scenario_designs_once_and_keeps_its_plant(monkeypatch):
    calls = []
    real = app_scenario.design_controller

    def counting(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(app_scenario, "design_controller", counting)
    scn = build_scenario(load_config(overrides=["scenario.name=constant-speed"]))
    assert isinstance(scn, Scenario) and len(calls) == 1
    assert scn.plant is scn.plant  # linearized once
    assert scn.design.name == "dob-rlc"


def test_build_scenario_rejects_a_scenario_that_never_turns():
    with pytest.raises(ConfigError, match="never completes a motor revolution"):
        build_scenario(load_config(overrides=["scenario.initial_speed_rps=0"]))


def test_run_scenario_of_a_built_scenario_equals_run_scenario_of_its_config():
    cfg = load_config(overrides=["scenario.name=constant-speed", "scenario.revolutions=2",
                                 "scenario.initial_speed_rps=20", "controller.name=imc"])
    a = run_scenario(build_scenario(cfg))
    b = run_scenario(cfg)
    assert len(a.revolutions) == 2
    assert np.array_equal(a.result.e, b.result.e)


def test_sim_scenarios_names_are_deprecated_aliases_of_the_app_layer():
    import hdtorque.sim.scenarios as old

    with pytest.warns(DeprecationWarning, match="hdtorque.app.scenario.run_scenario"):
        assert old.run_scenario is run_scenario
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(AttributeError):
            old.no_such_name  # noqa: B018
