"""dob-rlc-pc, beyond the paper: speed sweep and several orders at once."""

import math

import pytest

from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

pytestmark = pytest.mark.slow


def _reduction(scenario, name, *extra, first=4):
    base = run_scenario(load_config(overrides=[f'scenario.name="{scenario}"',
                                               'controller.name="imc"', *extra]))
    run = run_scenario(load_config(overrides=[f'scenario.name="{scenario}"',
                                              f'controller.name="{name}"', *extra]))
    return {m: 20 * math.log10(mean_order_amplitude(run.revolutions, m, first)
                               / mean_order_amplitude(base.revolutions, m, first))
            for m in (1, 2, 4)}


@pytest.mark.parametrize("speed", [5, 10, 20, 30, 40, 50, 60])
def test_constant_speed_sweep_pc_reduces_order_2_by_20db(speed):
    revs = int(max(16, 1.2 * speed))
    extra = [f"scenario.initial_speed_rps={speed}", f"scenario.revolutions={revs}"]
    assert _reduction("constant-speed", "dob-rlc-pc", *extra, first=revs // 2)[2] <= -20.0


@pytest.mark.parametrize("speed,converges", [(20, True), (25, True), (40, False), (50, False)])
def test_paper_learning_stops_converging_at_high_speed(speed, converges):
    # the learning law itself, without the supervisor that stops it (tests/scenarios/
    # test_supervisor.py shows the supervised run)
    revs = int(max(16, 1.2 * speed))
    extra = [f"scenario.initial_speed_rps={speed}", f"scenario.revolutions={revs}",
             "controller.supervisor_revolutions=0"]
    red = _reduction("constant-speed", "dob-rlc", *extra, first=revs // 2)[2]
    assert (red <= -20.0) if converges else (red > 0.0)


def test_orders_1_and_4_reduced_with_order_2_kept():
    """Learning orders 1 and 4 as well costs order 2 about 1 dB at its -30 dB depth: measured
    over plant.seed 1-10 (session 8), +0.36 to +1.71 dB (mean +1.04) against the order-2-only
    design, order 2 itself at -29.9 to -30.6 dB. (A 0.5 dB bound held for 3 of 14 seeds on
    the sensor's former noise generator: it passed on the luck of seed 1.)"""
    pc = _reduction("quasi-constant", "dob-rlc-pc")
    only2 = _reduction("quasi-constant", "dob-rlc-pc", "controller.pc_orders=[2]")
    assert pc[1] <= -10.0 and pc[4] <= -10.0
    assert pc[2] <= only2[2] + 2.0
    assert pc[2] <= -29.0


def test_variable_speed_reduces_order_2_by_20db_from_revolution_3():
    # the demo's run (-24.1 dB before issue 13; -18.7 dB when every order was slowed on the
    # free load, -24.7 dB now that only the orders coupling through the speed are)
    assert _reduction("variable-speed", "dob-rlc-pc", first=2)[2] <= -20.0


def test_quasi_constant_demo_run_within_1db_of_the_clamped_design():
    # the demo's 12 revolutions, revolutions 5-12: -30.3 dB before issue 13 (-26.4 dB with
    # every order slowed and no torque slope on the free load)
    assert _reduction("quasi-constant", "dob-rlc-pc", first=4)[2] <= -29.3


def test_second_cycle_of_a_repeated_eq_18_reduced_by_20db_from_its_first_revolution():
    extra = ("scenario.cycles=2", "scenario.max_revolutions=20")
    assert _reduction("variable-speed", "dob-rlc-pc", *extra, first=10)[2] <= -20.0


def test_schedule_is_what_carries_the_variable_speed_run():
    on = _reduction("variable-speed", "dob-rlc-pc", first=2)[2]
    off = _reduction("variable-speed", "dob-rlc-pc", "controller.pc_schedule_forgetting=0",
                     first=2)[2]
    assert on <= off - 3.0
