"""Condition (15) and the exact revolution map against simulation on linear plants P != P_n.

Each case runs the paper's dob-rlc design (learned order 2, K = 1) on
``LinearPlant(sys=P, speed_rps=v, harmonics=(order 2, 1 Nm))`` with r = 0 and
measures the per-revolution factor of the order-2 error (``revolution_metrics``):
exp of the least-squares slope of log(amplitude) over revolutions 3 to 23, a
geometric mean robust to the beating of the loop's modes. The learned-weight
bound is lifted (1e6 Nm) so that diverging cases keep growing geometrically.

Findings (measured with this file):

* the revolution map of :mod:`hdtorque.analysis.revolution_map` (the runtime's
  discrete realizations, weight jumps and their transients included) predicts
  the measured factor within 1.2 % in all 14 cases, rho from 0.11 to 1.41;
* condition (15)'s steady-state factor |1 - G_d| is within 10 % when rho_15 is
  above about 0.45 and the revolution is long against the loop's slow modes,
  but underestimates small factors (0.058 predicted, 0.112 measured at
  2 rev/s on P_n: the weight jump's transient, ~Q_do's 2.3 ms group delay per
  revolution, sets a floor ~ sqrt(tau v)); and with the resonance damping of P
  halved, rho_15 = 0.16 at 15 rev/s although the learning diverges (1.13 per
  revolution): the IMC loop's 32 Hz mode rings from one revolution into the
  next, which (15) does not see. Condition (15) is therefore not sufficient
  when the loop has modes slower than a revolution.
"""

import math

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis.orders import revolution_metrics
from hdtorque.analysis.revolution_map import learning_loop_ss, revolution_map
from hdtorque.analysis.stability import condition_8
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.lti import discretize
from hdtorque.plant.linear import Harmonic, LinearPlant
from hdtorque.sim.run import simulate

#: the theory is linear: no command limit, no measurement bound, no supervisor
UNGUARDED = {"max_command_nm": 1e9, "max_measurement_nm": 1e12, "supervisor_revolutions": 0}

_, _PN_POLES, _PN_K = paper.nominal_plant_zpk()
_MECH = _PN_POLES[np.argmin(np.abs(_PN_POLES))]
_ELEC = _PN_POLES[np.argmax(np.abs(_PN_POLES))]


def _pair(wn, zeta):
    p = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    return [p, p.conjugate()]


def mismatch(*, freq=1.0, damping=1.0, gain=1.0, extra_pole_hz=None):
    """P_n with its 32.6 Hz pair's frequency and damping scaled, its gain scaled, and
    optionally an extra real pole (a delay-like lag); DC gain = gain x P_n's."""
    wn, zeta = abs(_MECH), -_MECH.real / abs(_MECH)
    poles = _pair(wn * freq, zeta * damping) + _pair(abs(_ELEC), -_ELEC.real / abs(_ELEC))
    k = _PN_K / np.prod(np.abs(_PN_POLES)) * np.prod(np.abs(poles)) * gain
    if extra_pole_hz:
        a = 2 * math.pi * extra_pole_hz
        poles.append(-a)
        k *= a
    return control.zpk([], poles, k)


#: (label, plant keywords, speed rev/s)
CASES = [
    ("P_n", {}, 2.0),
    ("P_n", {}, 3.5),
    ("P_n", {}, 11.4),
    ("gain 1.3", {"gain": 1.3}, 11.4),
    ("P_n", {}, 25.0),
    ("gain 0.7", {"gain": 0.7}, 30.0),
    ("pole 150 Hz", {"extra_pole_hz": 150.0}, 20.0),
    ("P_n", {}, 33.0),
    ("pole 300 Hz", {"extra_pole_hz": 300.0}, 30.0),
    ("damping 0.5", {"damping": 0.5}, 15.0),
    ("P_n", {}, 40.0),
    ("freq 0.85, gain 1.2", {"freq": 0.85, "gain": 1.2}, 45.0),
    ("freq 1.1", {"freq": 1.1}, 38.0),
    ("P_n", {}, 50.0),
]


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc", max_feedforward_nm=1e6,
                                                **UNGUARDED))


def measured_factor(design, plant, speed_rps, *, first=3, n=21):
    lp = LinearPlant(sys=plant, speed_rps=speed_rps, harmonics=(Harmonic(order=2, amplitude=1.0),))
    res = simulate(lp, design, revolutions=first + n + 1, y_limit=1e12)
    a = np.array([m.order_amplitude_nm[2] for m in revolution_metrics(res.t, res.q_m, res.e,
                                                                      orders=[2])])
    k = [i for i in range(first, min(len(a), first + n)) if 1e-10 * a[0] < a[i] < 1e8 * a[0]]
    assert len(k) >= 6
    x = np.asarray(k, float)
    slope = np.linalg.lstsq(np.c_[x, np.ones_like(x)], np.log(a[k]), rcond=None)[0][0]
    return math.exp(slope), a


@pytest.fixture(scope="module")
def results(design):
    out = []
    for label, kw, v in CASES:
        p = mismatch(**kw)
        assert condition_8(design, p).holds  # every case keeps the IMC loop stable
        rm = revolution_map(design, p, speeds_rps=[v])
        meas, amps = measured_factor(design, p, v)
        out.append({"label": label, "speed": v, "rho_15": float(rm.rho_15[0, 0]),
                    "rho_map": float(rm.rho[0]), "measured": meas, "amps": amps})
    return out


def test_learning_loop_ss_is_minus_g_d(design):
    from hdtorque.controllers.loops import learning_gain_discrete

    p = mismatch(gain=1.3)
    a, b, c, d = learning_loop_ss(design, discretize(p, design.dt, method="zoh"))
    w = 2 * math.pi * np.array([5.0, 40.0, 300.0])
    z = np.exp(1j * w * design.dt)
    h = np.array([c @ np.linalg.solve(x * np.eye(a.shape[0]) - a, b) + d for x in z])
    assert np.allclose(h, -learning_gain_discrete(design, p, w), atol=1e-12)


def test_cases_span_the_range(results):
    rho = [r["rho_map"] for r in results]
    assert len(results) >= 10 and min(rho) < 0.12 and max(rho) > 1.4


def test_revolution_map_predicts_the_simulated_factor(results):
    for r in results:
        assert r["measured"] == pytest.approx(r["rho_map"], rel=0.03), r


def test_condition_15_predicts_the_factor_where_transients_are_short(results):
    """(15) with the discrete G_d: within 10 % on the 10 cases with rho_15 >= 0.45
    whose loop has no mode slower than a revolution."""
    ok = [r for r in results if r["rho_15"] >= 0.45 and r["label"] != "damping 0.5"]
    assert len(ok) == 10
    assert min(r["rho_15"] for r in ok) < 0.5 and max(r["rho_15"] for r in ok) > 1.4
    for r in ok:
        assert r["measured"] == pytest.approx(r["rho_15"], rel=0.10), r


def test_condition_15_underestimates_small_factors(results):
    """At 2 and 3.5 rev/s on P_n the weight jumps' transients dominate: +50 % and more."""
    small = [r for r in results if r["label"] == "P_n" and r["speed"] <= 3.5]
    assert len(small) == 2
    for r in small:
        assert r["measured"] > 1.5 * r["rho_15"], r


def test_divergence_and_convergence_follow_the_prediction(results):
    for r in results:
        a = r["amps"]
        grows = a[-1] > 2 * a[3]
        shrinks = a[-1] < 0.5 * a[3]
        if r["rho_map"] > 1.1:
            assert grows, r
        if r["rho_map"] < 0.9:
            assert shrinks, r
        if r["label"] == "damping 0.5":  # (15) says 0.16; the loop's ringing makes it diverge
            assert r["rho_15"] < 0.2 and grows
        elif r["rho_15"] > 1.1:
            assert grows, r
        elif r["rho_15"] < 0.9:
            assert shrinks, r
