"""Why the box learns slowly at 12 rps with the robust IMC bandwidth (issue 14, the box).

At ``controller.wc = 162.54`` (the robust wc of ``hdtorque design imc`` on the box) the
order-2 frequency at 12 rps (150.8 rad/s) sits on the softest, heaviest corner's clamped
resonance, and over the design's 9 box plants G_d of order 2 spans 0.62-3.98 in magnitude
and -14 to -88 deg in phase (rho* = 0.84). The exact per-revolution factor with the loop's
transients (:func:`~hdtorque.analysis.learning_factor.learning_factor`) of the gains
dob-rlc-pc uses there is the steady-state ``|1 - K G_d|`` of condition (15): the slow
corner (stiffness x1.2 / inertias x0.7) is slow because the robust gain
``gamma (1 - rho*) K*`` is a quarter of the minimax gain, not because a ringing loop carries
its transient into the next revolution. A fixed gain chosen on the exact factor over the same
9 plants contracts faster on every one of them; on K* itself the transients diverge.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from hdtorque.analysis.learning_factor import learning_factor
from hdtorque.analysis.loop_models import discrete_plant
from hdtorque.app.scenario import build_design, scenario_load
from hdtorque.config import load_config
from hdtorque.controllers.loops import learning_gain_discrete
from hdtorque.controllers.pc_loop_gain import SLOW_CONTRACTION, _minimax, loop_plants

WC = 162.54
SPEED = 12.0
ROBUST = ["controller.pc_robust_stiffness=0.2", "controller.pc_robust_inertia=0.3",
          "controller.pc_gamma=1.5"]


def _config(ks=1.0, js=1.0):
    return load_config(overrides=['scenario.name="constant-speed"',
                                  f"scenario.initial_speed_rps={SPEED}",
                                  "scenario.revolutions=30", f"controller.wc={WC}",
                                  'controller.name="dob-rlc-pc"', f"plant.stiffness_scale={ks}",
                                  f"plant.inertia_scale={js}", *ROBUST])


@pytest.fixture(scope="module")
def box():
    cfg = _config()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the box's gain leaves some orders out elsewhere
        design = build_design(cfg)
    ops = scenario_load(cfg)
    plants = loop_plants(cfg.plant, ops, stiffness=0.2, inertia=0.3, box_points=3)
    return design, ops, plants


def _gain(design, j):
    w = 2 * math.pi * SPEED
    return (np.interp(w, design.gain_speeds, design.gain[:, j].real)
            + 1j * np.interp(w, design.gain_speeds, design.gain[:, j].imag))


def _with_gain(design, j, k):
    gain = np.zeros((1, len(design.orders)), complex)
    gain[0, j] = k
    return dataclasses.replace(design, gain_speeds=np.array([2 * math.pi * SPEED]), gain=gain)


def _factor(design, plant, j):
    return abs(learning_factor(design, discrete_plant(plant, design.dt, "zoh"), [SPEED],
                               order_index=j)[0])


def test_the_slow_corner_is_slow_in_steady_state_not_through_the_transient(box):
    design, ops, _ = box
    j = design.orders.index(2.0)
    plant = loop_plants(_config(1.2, 0.7).plant, ops)[0]
    k = _gain(design, j)
    steady = abs(1 - k * learning_gain_discrete(design, plant, np.array([2 * 2 * math.pi
                                                                          * SPEED]))[0])
    exact = _factor(design, plant, j)
    assert exact > 0.95                     # -9.5 dB in 30 revolutions (simulated ratio 0.953)
    assert abs(exact - steady) < 0.005      # the loop's transient adds nothing here


def test_a_gain_chosen_on_the_exact_factor_contracts_faster_on_the_whole_box(box):
    design, _, plants = box
    j = design.orders.index(2.0)
    om = np.array([2 * 2 * math.pi * SPEED])
    g = np.array([learning_gain_discrete(design, p, om)[0] for p in plants])
    k_star, rho = _minimax(g)
    current = max(_factor(design, p, j) for p in plants)

    def worst(k):
        d = _with_gain(design, j, k)
        return max(_factor(d, p, j) for p in plants)

    assert worst(k_star) > 1.0              # the steady-state minimax rings into divergence
    cands = [k_star * c * np.exp(1j * math.radians(ph))
             for c in (0.5, 0.7, 0.9) for ph in (0.0, 15.0, 30.0)]
    best = min(worst(k) for k in cands)
    assert rho < best < current - 0.02


def _exact_minimax(design, plants, j, k_star):
    """The fixed gain of order index j at SPEED minimising the box's worst exact factor
    (a grid of 0.05-1.5 x |K*| and +-90 deg about K*); 0 (not learned) where that worst
    factor is above the design's SLOW_CONTRACTION (at 30 rps order 1 at 0.951 diverges the
    1.2 / 0.7 corner: the per-order factor omits the orders' coupling)."""
    cands = [k_star * c * np.exp(1j * math.radians(ph))
             for c in np.geomspace(0.05, 1.5, 15) for ph in np.linspace(-90.0, 90.0, 19)]
    worst = [max(_factor(_with_gain(design, j, k), p, j) for p in plants) for k in cands]
    best = int(np.argmin(worst))
    return cands[best] if worst[best] <= SLOW_CONTRACTION else 0j


@pytest.mark.check_long
def test_gains_chosen_on_the_exact_factor_bring_the_12_rps_corners_within_the_bound(box):
    """The route this measures (not in the design yet): per order, the gain that minimises
    the worst exact factor over the design's 9 box plants, put into the design at 12 rps only.
    Measured, session 5 (finer grid, 30 x 37): order 2 over revolutions 21-30 against IMC,
    0.8/0.7 -29.6, 0.8/1.3 -23.7, 1.2/0.7 -16.4, 1.2/1.3 -32.2 dB (the design's gains:
    -13.8, -23.1, -9.5, -17.6 dB). At 30 rps the same rule keeps the corners (-38.4 / -40.3 /
    -35.9 / -22.9 dB against the design's -39.6 / -41.6 / -38.7 / -23.1 dB)."""
    from hdtorque.app.scenario import run_scenario

    design, _, plants = box
    gains = []
    for j, m in enumerate(design.orders):
        om = np.array([m * 2 * math.pi * SPEED])
        k_star, _ = _minimax(np.array([learning_gain_discrete(design, p, om)[0]
                                       for p in plants]))
        gains.append(_exact_minimax(design, plants, j, k_star))
    exact = dataclasses.replace(design, gain=np.tile(np.array(gains), (design.gain.shape[0], 1)))
    for ks, js in [(k, j) for k in (0.8, 1.2) for j in (0.7, 1.3)]:
        cfg = _config(ks, js)
        imc = run_scenario(load_config(overrides=[
            'scenario.name="constant-speed"', f"scenario.initial_speed_rps={SPEED}",
            "scenario.revolutions=30", f"controller.wc={WC}", 'controller.name="imc"',
            f"plant.stiffness_scale={ks}", f"plant.inertia_scale={js}"]), trace=False)
        run = run_scenario(cfg, design=exact, trace=False)
        assert not run.result.diverged and len(run.revolutions) == 30
        pc = np.mean([r.order_amplitude_nm[2] for r in run.revolutions[20:30]])
        ref = np.mean([r.order_amplitude_nm[2] for r in imc.revolutions[20:30]])
        assert 20 * math.log10(pc / ref) <= -15.0, (ks, js)


def test_explicit_gains_give_the_tables_factor(box):
    design, ops, _ = box
    plant = discrete_plant(loop_plants(_config(1.2, 0.7).plant, ops)[0], design.dt, "zoh")
    j = design.orders.index(2.0)
    table = learning_factor(design, plant, [SPEED], order_index=j)
    given = learning_factor(design, plant, [SPEED, SPEED], order_index=j,
                            gains=[_gain(design, j), 0.5 * _gain(design, j)])
    assert given[0] == pytest.approx(table[0])
    assert abs(given[1]) != pytest.approx(abs(table[0]), abs=1e-3)


def test_the_exact_factor_design_contracts_faster_on_every_plant_of_the_box(box):
    design, _, plants = box
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        exact = build_design(load_config(overrides=[
            'scenario.name="constant-speed"', f"scenario.initial_speed_rps={SPEED}",
            "scenario.revolutions=30", f"controller.wc={WC}", 'controller.name="dob-rlc-pc"',
            "controller.pc_exact_factor=true", *ROBUST]))
    j = design.orders.index(2.0)
    before = max(_factor(design, p, j) for p in plants)
    after = max(_factor(exact, p, j) for p in plants)
    assert after < before - 0.02 and after < SLOW_CONTRACTION
    far = np.abs(exact.gain_speeds / (2 * math.pi) - SPEED) > 1.5
    assert np.array_equal(exact.gain[far], design.gain[far])   # only around the run's speed


def test_the_exact_factor_design_keeps_the_table_where_condition_8_fails_on_the_box():
    """The paper's wc: the IMC loop is unstable on the softest, heaviest corner."""
    items = ['scenario.name="constant-speed"', "scenario.initial_speed_rps=11.4",
             "scenario.revolutions=30", 'controller.name="dob-rlc-pc"', *ROBUST]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        table = build_design(load_config(overrides=items))
        exact = build_design(load_config(overrides=[*items, "controller.pc_exact_factor=true"]))
    assert np.array_equal(exact.gain, table.gain)
