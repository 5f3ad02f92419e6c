"""dob-rlc-pc on the free pendulum away from 11.4 rps (issue 13), lean: see test_pendulum_long."""

import math

import pytest

from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("speed", [20])
def test_pc_learns_next_to_the_free_loads_resonance(speed):
    """20 rps: order 2 at 40 Hz, where the free load's resonance sits once the torque passes
    the gear's 14 Nm breakpoint; the clamped inverse gain made it 14 dB worse than IMC."""
    runs = {}
    for name in ("imc", "dob-rlc-pc"):
        runs[name] = run_scenario(load_config(overrides=[
            'scenario.name="quasi-constant"', f'controller.name="{name}"',
            f"scenario.initial_speed_rps={speed}", "scenario.revolutions=30"]))
    a = {k: mean_order_amplitude(r.revolutions, 2, 20) for k, r in runs.items()}
    assert len(runs["dob-rlc-pc"].revolutions) == 30
    assert 20 * math.log10(a["dob-rlc-pc"] / a["imc"]) <= -20.0
