"""hdtorque.app.stability: ``hdtorque stability`` as a function of a Config."""

import numpy as np

from hdtorque.app.stability import scenario_stability
from hdtorque.config import load_config


def test_stability_of_the_configured_design_on_the_scenarios_actuator():
    res = scenario_stability(load_config(overrides=["scenario.name=constant-speed"]),
                             speeds_rps=[11.4, 20.0])
    assert res.data["scenario"] == "constant-speed" and "note" not in res.data
    assert res.report.plants[0].label == "linearized actuator (constant-speed)"
    assert [r["speed_rps"] for r in res.data["condition_15"]] == [11.4, 20.0]
    assert res.lifted is None


def test_the_free_pendulum_gets_the_rigid_body_note():
    res = scenario_stability(load_config(overrides=["controller.name=imc"]), speeds_rps=[11.4])
    assert not res.report.worst_8.holds
    assert "sqrt(G/J_L)" in res.data["note"]


def test_a_plant_set_varies_the_configured_actuator_and_lifted_adds_rho_lifted():
    cfg = load_config(overrides=["scenario.name=constant-speed", "plant.load_inertia=2.5"])
    res = scenario_stability(cfg, speeds_rps=[12.0], vary={"motor_inertia": (0.2, 0.3, 2)},
                             lifted=True)
    assert [p.varied for p in res.report.plants] == [{"motor_inertia": 0.2},
                                                     {"motor_inertia": 0.3}]
    assert res.lifted.shape == (1, 1) and np.isfinite(res.lifted).all()
    assert res.data["condition_15"][0]["rho_lifted"] == float(res.lifted[0, 0])
