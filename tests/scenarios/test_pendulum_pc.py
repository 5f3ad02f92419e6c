"""dob-rlc-pc on the free pendulum away from 11.4 rps (issue 13), lean: see test_pendulum_long."""

import math

import pytest

from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("speed,db", [(8, -20.0), (16, -20.0), (20, -20.0), (41, -10.0)])
def test_pc_learns_on_the_free_load_at_short_sweep_speeds(speed, db):
    """The short version of test_pendulum_long's sweep. 8 rps: order 4 at the free load's
    resonance (it accelerated the pendulum to 15 rps once); 16 rps: order 2 drifts over the
    resonance (32-38 Hz), the last speed that missed 20 dB; 20 rps: order 2 at 40 Hz, where
    the clamped inverse gain made it 14 dB worse than IMC; 41 rps: order 1 at 41 Hz, where
    the full gain on order 1 drove the three orders to within 2.5 dB of IMC."""
    runs = {}
    for name in ("imc", "dob-rlc-pc"):
        runs[name] = run_scenario(load_config(overrides=[
            'scenario.name="quasi-constant"', f'controller.name="{name}"',
            f"scenario.initial_speed_rps={speed}", "scenario.revolutions=30"]), trace=False)
    a = {k: mean_order_amplitude(r.revolutions, 2, 20) for k, r in runs.items()}
    assert len(runs["dob-rlc-pc"].revolutions) == 30
    assert 20 * math.log10(a["dob-rlc-pc"] / a["imc"]) <= db
