"""dob-rlc-pc's online loop-gain estimate on plants of the box (issue 14, item 1).

The box: every stiffness x 0.8-1.2, both inertias x 0.7-1.3, on the
``constant-speed`` bench. At stiffness x0.8 / inertias x1.3 the clamped
resonance sits on order 2 at 12 rps and the nominal gain's update diverges.
``WC`` is an IMC bandwidth for which condition (8) holds on the whole box.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

pytestmark = pytest.mark.slow

#: IMC bandwidth of these runs, rad/s (condition (8) holds on the box up to 162.5 rad/s
#: with a pole-radius margin of 0.001; there order 2 at 12 rps sits on the binding corner's
#: resonance and the box's robust gain contracts only 0.958 per revolution on 1.2 / 0.7).
WC = 125.0


def _order2(name, ks, js, speed, revs, *extra):
    items = ['scenario.name="constant-speed"', f"scenario.initial_speed_rps={speed}",
             f"scenario.revolutions={revs}", f"controller.wc={WC}", f'controller.name="{name}"',
             f"plant.stiffness_scale={ks}", f"plant.inertia_scale={js}", *extra]
    run = run_scenario(load_config(overrides=items), trace=False)
    return [m.order_amplitude_nm[2] for m in run.revolutions], run


#: The estimator alone (the supervisor is on in the test below).
NO_SUPERVISOR = "controller.supervisor_revolutions=0"


def test_a_wrong_gain_diverges_without_the_estimate_and_converges_with_it():
    imc, _ = _order2("imc", 0.8, 1.3, 12, 16)
    off, run_off = _order2("dob-rlc-pc", 0.8, 1.3, 12, 16, "controller.pc_online_gain=false",
                           NO_SUPERVISOR)
    on, run_on = _order2("dob-rlc-pc", 0.8, 1.3, 12, 16, "controller.pc_online_gain=true",
                         NO_SUPERVISOR)
    base = np.mean(imc[12:16])
    assert run_off.result.diverged or np.mean(off[12:16]) > base
    assert not run_on.result.diverged and len(on) == 16
    assert 20 * math.log10(np.mean(on[12:16]) / base) <= -12.0
    order2 = [e for e in run_on.result.online_gain if e["order"] == 2.0][0]
    assert order2["confident"]


def test_the_estimate_converges_with_the_supervisor_on():
    imc, _ = _order2("imc", 0.8, 1.3, 12, 16)
    on, run_on = _order2("dob-rlc-pc", 0.8, 1.3, 12, 16, "controller.pc_online_gain=true")
    assert 20 * math.log10(np.mean(on[12:16]) / np.mean(imc[12:16])) <= -12.0


def _box(n_random=20, seed=14):
    corners = [(k, j) for k in (0.8, 1.2) for j in (0.7, 1.3)]
    rng = np.random.default_rng(seed)
    return corners + [(float(rng.uniform(0.8, 1.2)), float(rng.uniform(0.7, 1.3)))
                      for _ in range(n_random)]


#: The box as the design knows it: the robust-box gain of ``pc_robust_*`` (precedence of the
#: issue: the confident online estimate, then this gain, then the nominal one), at 1.5x (the
#: minimax is over the clamped and the free load's linearizations of 9 plants, slower than
#: the bench needs; measured, session 5, gamma 1 / 1.5: worst of the 48 cases -16.1 / -22.3 dB).
ROBUST = ["controller.pc_robust_stiffness=0.2", "controller.pc_robust_inertia=0.3",
          "controller.pc_gamma=1.5"]

#: The box's minimax gain learns no order 1 at 30-41 rps, no order 2 at 15-20 and no order 4
#: at 8-10 rps (no gain contracts on every plant there): the design says so, as it should.
ROBUST_WARNS = pytest.mark.filterwarnings(
    "ignore:dob-rlc-pc. order:hdtorque.errors.LearningWarning")


@ROBUST_WARNS
def test_the_robust_box_gain_holds_the_corner_the_nominal_prior_diverges_on():
    """30 rps, stiffness x1.2 / inertias x0.7: the nominal gain's order-2 loop gain is 2.7x
    the design's (phase +3 deg: |1 - L| = 1.7 per revolution), the online estimate is not
    confident before the run diverges (the learning law: supervisor off; the default
    supervisor's far rule stops it, measured +3.8 dB vs IMC over revolutions 21-30); the
    robust-box gain contracts there."""
    imc, _ = _order2("imc", 1.2, 0.7, 30, 30)
    nominal, run_nom = _order2("dob-rlc-pc", 1.2, 0.7, 30, 30, "controller.pc_online_gain=true",
                               NO_SUPERVISOR)
    assert run_nom.result.diverged
    for online in ("false", "true"):
        pc, run = _order2("dob-rlc-pc", 1.2, 0.7, 30, 30, f"controller.pc_online_gain={online}",
                          *ROBUST)
        assert not run.result.diverged and len(pc) == 30
        assert 20 * math.log10(np.mean(pc[20:30]) / np.mean(imc[20:30])) <= -15.0


def _cases():
    return [pytest.param((ks, js), speed, online, id=f"k{ks:.3f}-j{js:.3f}-{speed}rps-{online}")
            for speed in (12, 30) for ks, js in _box() for online in ("true", "false")]


@ROBUST_WARNS
@pytest.mark.check_long
@pytest.mark.parametrize("plant,speed,online", _cases())
def test_box_converges_15db_below_imc(plant, speed, online):
    """The issue's must-show: order 2 over revolutions 21-30 >= 15 dB below IMC's, with the
    robust-box gain (measured, session 5: corners worst -23.7 dB with the estimate on, -25.4
    off, the random plants -22.3 / -24.0 dB; with the nominal gain and the estimate on 3 of 48
    missed, 2 diverged). At the robust wc of ``hdtorque design imc`` (162.5 rad/s) instead of
    ``WC`` the 30 rps corners hold (-21.2 dB worst) but at 12 rps only 2 of 4 do (-9.5 dB at
    1.2/0.7): the robust gain's steady-state contraction there is 0.958 per revolution, and the
    exact factor with the loop's transients is the same (tests/analysis/
    test_box_learning_factor.py): the gain, scaled by gamma (1 - rho*), is small."""
    ks, js = plant
    imc, _ = _order2("imc", ks, js, speed, 30)
    pc, run = _order2("dob-rlc-pc", ks, js, speed, 30, f"controller.pc_online_gain={online}",
                      *ROBUST)
    assert not run.result.diverged and len(pc) == 30
    assert 20 * math.log10(np.mean(pc[20:30]) / np.mean(imc[20:30])) <= -15.0


#: The robust wc of ``hdtorque design imc`` on the box (rad/s).
ROBUST_WC = 162.54


@ROBUST_WARNS
@pytest.mark.check_long
@pytest.mark.parametrize("plant,speed,online", _cases())
def test_box_at_the_robust_wc_with_gains_on_the_exact_factor(plant, speed, online):
    """The must-show at the robust wc: with ``pc_exact_factor`` the gains around the run's
    speed minimise the box's worst exact per-revolution factor (measured, session 5: worst of
    the 48 -17.3 dB with the estimate off, -20.1 dB on, both at 1.2 / 0.7, 12 rps; without it
    2 of the 4 corners at 12 rps miss, -9.5 dB at 1.2 / 0.7)."""
    ks, js = plant
    wc = [f"controller.wc={ROBUST_WC}"]
    imc, _ = _order2("imc", ks, js, speed, 30, *wc)
    pc, run = _order2("dob-rlc-pc", ks, js, speed, 30, f"controller.pc_online_gain={online}",
                      "controller.pc_exact_factor=true", *ROBUST, *wc)
    assert not run.result.diverged and len(pc) == 30
    assert 20 * math.log10(np.mean(pc[20:30]) / np.mean(imc[20:30])) <= -15.0


#: The issue's three plants at 11.4 rps with the paper's wc (stiffness, inertia scales).
THREE = [(1.0, 0.7), (1.0, 1.3), (1.2, 0.7)]


@ROBUST_WARNS
@pytest.mark.parametrize("plant", THREE, ids=[f"k{k}-j{j}" for k, j in THREE])
def test_the_robust_learner_is_at_least_as_good_as_dob_rlc_on_the_three_plants(plant):
    """Order 2 over the last 5 of 30 revolutions at 11.4 rps, the paper's wc (measured, session
    5, dob-rlc / dob-rlc-pc: 0.0655 / 0.0241, 3.99 / 0.0340, 0.168 / 0.123 Nm; with the nominal
    gain dob-rlc-pc diverges on the first and the last)."""
    ks, js = plant

    def last5(name, *extra):
        items = ['scenario.name="constant-speed"', "scenario.initial_speed_rps=11.4",
                 "scenario.revolutions=30", f'controller.name="{name}"',
                 f"plant.stiffness_scale={ks}", f"plant.inertia_scale={js}", *extra]
        run = run_scenario(load_config(overrides=items), trace=False)
        assert not run.result.diverged and len(run.revolutions) == 30
        return np.mean([m.order_amplitude_nm[2] for m in run.revolutions[25:30]])

    assert last5("dob-rlc-pc", *ROBUST) <= last5("dob-rlc")
