"""The paper's experiments with DOB-RLC and the baselines (section 3.3, Figs. 5-7)."""

import math

import pytest

from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

pytestmark = pytest.mark.slow
BASELINES = ["imc", "dob-rlc", "dob-rlc-memory", "rlc-error", "dob-feedback", "dob-afc"]


def _run(scenario, name, *extra):
    return run_scenario(load_config(overrides=[f'scenario.name="{scenario}"',
                                               f'controller.name="{name}"', *extra]))


@pytest.fixture(scope="module")
def quasi():
    return {name: _run("quasi-constant", name) for name in ("imc", "dob-rlc")}


def db(a, b):
    return 20 * math.log10(a / b)


def test_quasi_constant_order_2_reduced_20db(quasi):
    imc = mean_order_amplitude(quasi["imc"].revolutions, 2, first=4)
    rlc = mean_order_amplitude(quasi["dob-rlc"].revolutions, 2, first=4)
    assert rlc <= 0.1 * imc, db(rlc, imc)


@pytest.mark.parametrize("order", [1, 3, 4])
def test_quasi_constant_other_orders_unchanged(quasi, order):
    imc = mean_order_amplitude(quasi["imc"].revolutions, order, first=4)
    rlc = mean_order_amplitude(quasi["dob-rlc"].revolutions, order, first=4)
    assert abs(db(rlc, imc)) <= 1.5 or abs(rlc - imc) <= 0.02


def test_first_revolution_is_imc(quasi):
    a = quasi["imc"].revolutions[0].order_amplitude_nm
    b = quasi["dob-rlc"].revolutions[0].order_amplitude_nm
    for m in range(1, 7):
        assert b[m] == pytest.approx(a[m], rel=0.01)


def test_variable_speed_order_2_reduced_12db():
    imc = mean_order_amplitude(_run("variable-speed", "imc").revolutions, 2, first=2)
    rlc = mean_order_amplitude(_run("variable-speed", "dob-rlc").revolutions, 2, first=2)
    assert db(rlc, imc) <= -12.0


def test_fourier_and_memory_forms_agree():
    """At constant speed, where the cycle is truly periodic, the reductions are within 3 dB.

    (Under the drifting speed of the quasi-constant run the memory form also
    learns the non-periodic part of the error as a sawtooth and ends about 5 dB
    short of the Fourier form: the paper's argument for the Fourier form.)
    """
    runs = {n: _run("constant-speed", n, "scenario.revolutions=20")
            for n in ("imc", "dob-rlc", "dob-rlc-memory")}
    base = mean_order_amplitude(runs["imc"].revolutions, 2, first=4)
    fourier = db(mean_order_amplitude(runs["dob-rlc"].revolutions, 2, first=4), base)
    memory = db(mean_order_amplitude(runs["dob-rlc-memory"].revolutions, 2, first=4), base)
    assert fourier < -20 and memory < -20
    assert abs(fourier - memory) <= 3.0, (fourier, memory)


@pytest.mark.parametrize("scenario", ["quasi-constant", "variable-speed"])
@pytest.mark.parametrize("name", BASELINES)
def test_every_baseline_runs_on_both_scenarios(scenario, name):
    run = _run(scenario, name)
    assert not run.result.diverged
    assert len(run.revolutions) >= 10
    a2 = mean_order_amplitude(run.revolutions, 2, first=2)
    assert 0.0 < a2 < 10.0
