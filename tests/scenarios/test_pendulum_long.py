"""dob-rlc-pc on the paper's pendulum over the speed range (issue 13): the long checks.

Marked ``check_long`` (not run by ``make test``): ``make check-long`` or
``pytest -m check_long tests/scenarios/test_pendulum_long.py``.
"""

import math

import numpy as np
import pytest

from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

pytestmark = pytest.mark.check_long


def _order2(name, scenario, speed, *extra, first=None):
    run = run_scenario(load_config(overrides=[f'scenario.name="{scenario}"',
                                              f'controller.name="{name}"',
                                              f"scenario.initial_speed_rps={speed}", *extra]))
    m = run.revolutions
    return mean_order_amplitude(m, 2, len(m) - 10 if first is None else first)


@pytest.mark.parametrize("speed,db", [(s, -20.0) for s in range(5, 31)]
                         + [(s, -10.0) for s in range(31, 61, 2)]
                         + [(s, -20.0) for s in (6.5, 16.5, 23.5)])
def test_quasi_constant_pc_below_imc_at_every_speed(speed, db):
    extra = ("scenario.revolutions=30",)
    imc = _order2("imc", "quasi-constant", speed, *extra)
    pc = _order2("dob-rlc-pc", "quasi-constant", speed, *extra)
    assert 20 * math.log10(pc / imc) <= db


@pytest.mark.parametrize("speed", [8, 20, 30])
def test_variable_speed_pc_15db_below_imc(speed):
    imc = _order2("imc", "variable-speed", speed, first=2)
    pc = _order2("dob-rlc-pc", "variable-speed", speed, first=2)
    assert 20 * math.log10(pc / imc) <= -15.0


def test_default_pendulum_150_revolutions_stays_converged():
    run = run_scenario(load_config(overrides=['scenario.name="quasi-constant"',
                                              'controller.name="dob-rlc-pc"',
                                              "scenario.revolutions=150"]))
    a = np.array([m.order_amplitude_nm[2] for m in run.revolutions])
    assert len(a) == 150
    assert run.result.sim_time_s == pytest.approx(run.result.t[-1] + run.result.dt)
    assert a[5:].max() <= 0.5
