"""Every public parameter class refuses bad values with a message naming the rule."""

import math
import re

import pytest

from hdtorque.config import NominalSettings, ScenarioSettings
from hdtorque.controllers import ControllerSettings
from hdtorque.errors import ParameterError
from hdtorque.plant import Harmonic, LinearPlant
from hdtorque.sim import Reference


@pytest.mark.parametrize("kw,msg", [
    ({"name": "pid"}, "controller.name must be one of"),
    ({"wc": -1.0}, "wc must be > 0 rad/s, got -1.0"),
    ({"dt": 0.0}, "dt must be > 0 s, got 0.0"),
    ({"method": "euler"}, "method must be one of"),
    ({"q_do_order": 0}, "q_do_order must be in [1, 12], got 0"),
    ({"q_do_order": 2.5}, "q_do_order must be an integer, got 2.5"),
    ({"q_do_cutoff_hz": 5000.0}, "q_do_cutoff_hz must be below the Nyquist frequency"),
    ({"q_do_cutoff_hz": math.nan}, "q_do_cutoff_hz must be a finite number"),
    ({"orders": ()}, "orders must be a non-empty list of orders"),
    ({"orders": (2.0, -1.0)}, "orders must be > 0 cycles/rev, got -1.0"),
    ({"memory_cells": 4}, "memory_cells must be in [8, 65536], got 4"),
    ({"memory_alpha": 0.3}, "memory_alpha must be in [0, 0.25]"),
    ({"memory_alpha_order": -1.0}, "memory_alpha_order must be >= 0"),
    ({"leak": 1.0}, "leak must be in [0, 1)"),
    ({"rlc_gain": 0.0}, "rlc_gain must be > 0"),
    ({"rlc_lead_cells": 64}, "rlc_lead_cells must be in [0, 63], got 64"),
    ({"afc_gain": -1.0}, "afc_gain must be >= 0 1/s"),
    ({"dob_feedback_cutoff_hz": 0.0}, "dob_feedback_cutoff_hz must be > 0 Hz"),
    ({"max_feedforward_nm": 0.0}, "max_feedforward_nm must be > 0 Nm"),
    ({"pc_gamma": 0.0}, "pc_gamma must be in (0, 4]"),
    ({"pc_gamma": 4.5}, "pc_gamma must be in (0, 4]"),
    ({"max_command_nm": 0.0}, "max_command_nm must be > 0 Nm"),
    ({"max_measurement_nm": -1.0}, "max_measurement_nm must be > 0 Nm"),
    ({"max_speed_rps": math.nan}, "max_speed_rps must be"),
    ({"fault_ms": 0.0}, "fault_ms must be > 0 ms"),
    ({"stuck_ms": -2.0}, "stuck_ms must be > 0 ms"),
    ({"supervisor_revolutions": 1.5}, "supervisor_revolutions must be an integer"),
    ({"supervisor_revolutions": -1}, "supervisor_revolutions must be in"),
    ({"pc_speed_max_rps": 0.5}, "pc_speed_max_rps must be > pc_speed_min_rps"),
    ({"pc_speed_points": 1}, "pc_speed_points must be in [2, 10000]"),
    ({"pc_map_bins": -1}, "pc_map_bins must be in [0, 10000]"),
    ({"pc_resonance_uncertainty": -0.1}, "pc_resonance_uncertainty must be in [0, 2]"),
])
def test_controller_settings(kw, msg):
    with pytest.raises(ParameterError, match=re.escape(msg)):
        ControllerSettings(**kw)


@pytest.mark.parametrize("kw,msg", [
    ({"name": "fast"}, "name must be one of"),
    ({"initial_speed_rps": -1.0}, "initial_speed_rps must be >= 0 rev/s"),
    ({"revolutions": 0}, "revolutions must be an integer >= 1, got 0"),
    ({"max_revolutions": 2.5}, "max_revolutions must be an integer >= 1"),
    ({"torque_nm": math.inf}, "torque_nm must be a finite number"),
])
def test_scenario_settings(kw, msg):
    with pytest.raises(ParameterError, match=re.escape(msg)):
        ScenarioSettings(**kw)


@pytest.mark.parametrize("kw,msg", [
    ({"gear_ratio": 0.0}, "gear_ratio must be > 0"),
    ({"amp_q": math.nan}, "amp_q must be a finite number"),
    ({"freq_t_hz": math.inf}, "freq_t_hz must be a finite number"),
])
def test_reference(kw, msg):
    with pytest.raises(ParameterError, match=re.escape(msg)):
        Reference(**kw)


@pytest.mark.parametrize("kw,msg", [
    ({"method": "euler"}, "method must be one of"),
    ({"speed_rps": math.nan}, "speed_rps must be a finite number"),
    ({"step_time": -1.0}, "step_time must be >= 0 s"),
    ({"harmonics": (1.0,)}, "harmonics must be Harmonic objects"),
    ({"sinusoids": ((1.0, 2.0),)}, "sinusoids must be (amplitude, freq_hz, phase)"),
])
def test_linear_plant(kw, msg):
    with pytest.raises(ParameterError, match=re.escape(msg)):
        LinearPlant(**kw)


def test_harmonic():
    with pytest.raises(ParameterError, match=re.escape("order must be > 0, got 0.0")):
        Harmonic(order=0.0, amplitude=1.0)
    with pytest.raises(ParameterError, match="amplitude must be a finite number"):
        Harmonic(order=2.0, amplitude=math.nan)


def test_nominal_settings_default_is_paper():
    assert NominalSettings().model_file == ""


def test_nan_map_range_is_refused():
    with pytest.raises(ParameterError, match="pc_speed_max_rps must be a finite number"):
        ControllerSettings(name="dob-rlc-pc", pc_speed_max_rps=math.nan)
