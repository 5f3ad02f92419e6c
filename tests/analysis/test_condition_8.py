"""Condition (8): roots and discrete poles against python-control, offending roots."""

import math

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis.stability import (
    condition_8,
    condition_15,
)
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.lti import discretize
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator

TWO_PI = 2 * math.pi


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc"))


def clamped(jm=0.3, speed_rps=20.0):
    act = PhysicalActuator(ActuatorParams(motor_inertia=jm), initial_speed_rps=-speed_rps,
                           load="constant-speed")
    return act.linearize(load="clamped")


def mirrored_pair(w0, zeta=0.3):
    """P_n times an all-pass-like factor with an unstable pole pair at w0 rad/s."""
    return paper.nominal_plant() * control.tf([1, 2 * zeta * w0, w0**2],
                                              [1, -2 * zeta * w0, w0**2])


@pytest.mark.parametrize("plant", [1.3 * paper.nominal_plant(), clamped(0.2), mirrored_pair(2.0)])
def test_condition_8_roots_are_the_imc_loop_poles(design, plant):
    """Roots of eq. (8) = poles of P in unity feedback with C = Q_im P_n^-1 / (1 - Q_im),
    built here independently: 1 - wc^4/(s + wc)^4 vanishes at s = wc (j^k - 1)."""
    c8 = condition_8(design, plant)
    wc = design.settings.wc
    zn, pn, kn = paper.nominal_plant_zpk()
    c = control.zpk(pn, [0.0, -wc + 1j * wc, -wc - 1j * wc, -2 * wc], wc**4 / kn)
    ref = np.sort_complex(control.feedback(plant * c, 1).poles())
    assert len(c8.roots) == len(ref) == 4 + len(control.poles(plant))
    for r in ref:
        assert np.min(np.abs(c8.roots - r)) < 1e-6 * max(1.0, abs(r))


def test_condition_8_with_p_equal_p_n_keeps_the_cancelled_modes(design):
    """With P = P_n the loop's poles are Q_im's and P_n's (IMC cancels, but they remain)."""
    c8 = condition_8(design, paper.nominal_plant())
    expected = np.concatenate([np.full(4, -design.settings.wc), paper.nominal_plant_zpk()[1]])
    for e in expected:  # the four-fold pole splits by ~eps^(1/4) wc, as it must
        assert np.min(np.abs(c8.roots - e)) < 1e-3 * abs(e)
    assert c8.holds and c8.holds_discrete


@pytest.mark.parametrize("plant", [1.3 * paper.nominal_plant(), clamped(0.45)])
def test_discrete_poles_match_python_control(design, plant):
    k, m = design.imc.k.to_control(), design.imc.model.to_control()
    pd = discretize(plant, design.dt, method="zoh").to_control()
    loop = control.feedback(pd * control.feedback(k, m, sign=+1), 1)
    ref = np.max(np.abs(loop.poles()))
    c8 = condition_8(design, plant)
    assert c8.max_pole_radius == pytest.approx(ref, abs=1e-7)


def test_design_violating_8_reports_the_offending_roots(design):
    """A heavier motor (0.45 kg m^2) lowers the resonance to 26.5 Hz; IMC then goes unstable."""
    c8 = condition_8(design, clamped(0.45))
    assert not c8.holds and not c8.holds_discrete
    bad = c8.offending_roots
    assert len(bad) == 2 and np.all(bad.real > 0)
    assert bad.real[0] == pytest.approx(1.163, abs=0.01)
    assert abs(bad.imag[0]) == pytest.approx(159.0, abs=0.5)
    msg = c8.message()
    assert "FAILS" in msg and "1.16" in msg and "159j" in msg
    d = c8.to_dict()
    assert d["holds"] is False and d["offending_roots"][0][0] == pytest.approx(1.163, abs=0.01)


def test_unstable_plant_that_imc_stabilizes(design):
    """An unstable pole pair at 2 rad/s: (8) holds, and (15) and H are evaluated on j omega."""
    p = mirrored_pair(2.0)
    assert np.any(control.poles(p).real > 0)
    c8 = condition_8(design, p)
    assert c8.holds and c8.holds_discrete
    c15 = condition_15(design, p, speeds_rps=[11.4])
    assert 0.3 < c15.rho[0, 0] < 0.4
    assert not condition_8(design, mirrored_pair(50.0)).holds


def test_imc_design_object_works_for_condition_8():
    from hdtorque.controllers import ImcParams, design_imc

    c8 = condition_8(design_imc(ImcParams()), 1.3 * paper.nominal_plant())
    assert c8.holds and c8.holds_discrete
