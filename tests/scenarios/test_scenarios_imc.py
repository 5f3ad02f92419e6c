"""IMC alone on the physical actuator: the paper's experiments (Figs. 5-6)."""

import numpy as np
import pytest

from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def quasi():
    return run_scenario(load_config(overrides=['controller.name="imc"']))


def test_quasi_constant_order_2_dominates(quasi):
    m = quasi.revolutions
    assert len(m) == 12
    a2 = mean_order_amplitude(m, 2, first=1)  # after the start-up revolution
    assert 0.5 <= a2 <= 3.0
    assert a2 > mean_order_amplitude(m, 1, first=1)
    assert a2 > mean_order_amplitude(m, 3, first=1)
    assert all(0.5 <= r.order_amplitude_nm[2] <= 3.0 for r in m[1:])


def test_quasi_constant_speed_is_the_papers(quasi):
    speeds = [r.mean_speed_rps for r in quasi.revolutions]
    assert speeds[0] == pytest.approx(11.4, rel=0.03)
    assert max(speeds) / min(speeds) < 1.25


def test_variable_speed_moves_the_ripple():
    run = run_scenario(load_config(overrides=['controller.name="imc"',
                                              'scenario.name="variable-speed"']))
    a2 = [r.order_amplitude_nm[2] for r in run.revolutions[1:]]
    speeds = [r.mean_speed_rps for r in run.revolutions]
    assert max(speeds) > 1.2 * speeds[0]
    assert max(a2) / min(a2) >= 1.5


def test_divergence_is_reported_without_nans():
    # an IMC that fails condition (8) on a heavy, soft actuator, with the command limit lifted
    # so that |y_true| grows past max_measurement_nm (the divergence rule of the safe runtime)
    run = run_scenario(load_config(overrides=[
        'scenario.name="constant-speed"', 'controller.name="imc"', "scenario.revolutions=20",
        "plant.motor_inertia=3", "plant.sensor_stiffness=2000", "plant.dac_range=1e6",
        "plant.dac_bits=0", "controller.max_command_nm=1e6"]))
    d = run.to_dict()
    assert d["diverged"] is True
    assert d["diverged_at_revolution"] == len(run.revolutions) + 1  # counted from 1, as the text
    assert np.all(np.isfinite(run.result.y[:-1]))
    import json

    json.dumps(d, allow_nan=False)
