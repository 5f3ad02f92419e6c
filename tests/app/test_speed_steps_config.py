"""The ``speed-steps`` keys: validated at load, mapped to the dynamometer by the app layer."""

import pytest

from hdtorque.app.preflight import check_scenario_size, scenario_speeds_rps
from hdtorque.app.scenario import build_actuator, scenario_load, scenario_revolutions
from hdtorque.config import load_config
from hdtorque.errors import ConfigError


@pytest.mark.parametrize("item, match", [
    ("scenario.step_speeds_rps=[]", "non-empty list of speeds > 0"),
    ("scenario.step_speeds_rps=[10, -30]", "non-empty list of speeds > 0"),
    ("scenario.step_speeds_rps=[10, 0]", "non-empty list of speeds > 0"),
    ('scenario.step_speeds_rps="fast"', "list of numbers"),
    ("scenario.step_revolutions=0", "integer >= 1"),
    ("scenario.step_revolutions=2.5", "integer"),
    ("scenario.step_ramp_s=0", "step_ramp_s must be > 0"),
    ("scenario.step_ramp_s=1.0", "scenario.step_ramp_s = 1 s from 10 to 30 rps turns 20"),
    ('scenario.step_ramp_shape="cubic"', "step_ramp_shape must be one of linear, s-curve"),
])
def test_bad_step_keys_are_one_clear_error(item, match):
    with pytest.raises(ConfigError, match=match):
        load_config(overrides=['scenario.name="speed-steps"', item])


def test_the_steps_become_the_dynamometer_in_the_scenarios_direction():
    cfg = load_config(overrides=['scenario.name="speed-steps"', "scenario.step_speeds_rps=[5, 8]",
                                 "scenario.step_revolutions=7", "scenario.initial_speed_rps=50"])
    act = build_actuator(cfg)
    assert act.load == "constant-speed" and act.initial_speed_rps == -5.0
    assert act.speed_steps.speeds_rps == (-5.0, -8.0) and act.speed_steps.revolutions == 7
    assert act.speed_steps.smooth  # the S-curve by default
    assert scenario_revolutions(cfg) == 14
    assert scenario_speeds_rps(cfg) == (5.0, 8.0)
    ops = scenario_load(cfg)
    assert ops.load == "clamped" and ops.speed_range_rps == (5.0, 8.0) and ops.speed_steps
    constant = scenario_load(load_config(overrides=['scenario.name="constant-speed"']))
    assert constant.load == "clamped" and not constant.speed_steps
    assert check_scenario_size(cfg) > 7 / 5 / cfg.controller.dt


def test_the_linear_ramp_reaches_the_dynamometer():
    cfg = load_config(overrides=['scenario.name="speed-steps"',
                                 'scenario.step_ramp_shape="linear"'])
    assert not build_actuator(cfg).speed_steps.smooth
