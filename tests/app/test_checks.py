"""hdtorque.app.checks: the warnings of ``hdtorque simulate``, computed once, never swallowed."""

import control

from hdtorque.analysis.loop_models import PlantCase
from hdtorque.app import scenario as app_scenario
from hdtorque.app.checks import scenario_speeds, scenario_warnings
from hdtorque.app.scenario import build_scenario
from hdtorque.config import load_config


def test_scenario_warnings_name_the_failing_condition_order_and_speed():
    assert scenario_warnings(load_config()) == []
    fast = load_config(overrides=["scenario.name=constant-speed", "scenario.initial_speed_rps=50"])
    (msg,) = scenario_warnings(fast)
    assert "order 2" in msg and "50 rps" in msg and "rho = 1.36" in msg
    var = load_config(overrides=["scenario.name=variable-speed",
                                 "scenario.initial_speed_rps=20"])
    msgs = scenario_warnings(var)  # 20 to 40 rps: fails above ~35 rps
    assert 1 <= len(msgs) <= 3 and all("order 2" in m for m in msgs)
    heavy = load_config(overrides=["scenario.name=constant-speed", "plant.motor_inertia=0.45"])
    assert any("condition (8) FAILS" in m for m in scenario_warnings(heavy))
    mem = load_config(overrides=["controller.name=dob-rlc-memory",
                                 "scenario.initial_speed_rps=30"])
    assert any("condition (9) fails at 30 rps" in m for m in scenario_warnings(mem))


def test_scenario_speeds_span_the_variable_speed_run():
    assert scenario_speeds(load_config()).tolist() == [11.4]
    v = scenario_speeds(load_config(overrides=["scenario.name=variable-speed"]))
    assert v.size == 11 and v[0] == 11.4 and v[-1] == 22.8


def test_scenario_warnings_of_a_built_scenario_do_not_design_again(monkeypatch):
    scn = build_scenario(load_config(overrides=["scenario.name=constant-speed",
                                                "scenario.initial_speed_rps=50"]))

    def no_design(*args):
        raise AssertionError("designed again")

    monkeypatch.setattr(app_scenario, "design_controller", no_design)
    assert len(scenario_warnings(scn)) == 1


def test_a_condition_that_cannot_be_evaluated_is_reported_not_swallowed():
    scn = build_scenario(load_config())
    vars(scn)["plant"] = PlantCase("zero", control.tf([0.0], [1.0, 1.0]))
    (msg,) = scenario_warnings(scn)
    assert msg.startswith("stability conditions not checked: ") and "zero gain" in msg


def test_dob_feedback_and_a_standing_motor_are_not_checked():
    assert scenario_warnings(load_config(overrides=["controller.name=dob-feedback",
                                                    "scenario.initial_speed_rps=80"])) == []
    assert scenario_warnings(load_config(overrides=["scenario.initial_speed_rps=0"])) == []
