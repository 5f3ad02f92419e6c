"""Condition (15): rho per order and speed, converging ranges, gain tables."""

import dataclasses
import math

import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis.stability import (
    condition_9,
    condition_15,
    convergence_limit_rps,
    revolutions_for_reduction,
    speed_grid,
    stability_report,
)
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import DesignError

TWO_PI = 2 * math.pi


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc"))


def test_nominal_plant_reduces_to_q_do(design):
    """P = P_n: H = 1, so rho_m = |1 - Q_do(j omega_m)| (paper, after eq. (9))."""
    v = np.array([2.0, 11.4, 30.0, 60.0])
    c15 = condition_15(design, paper.nominal_plant(), speeds_rps=v)
    q = paper.q_do()
    expected = [abs(1 - q(2j * TWO_PI * x)) for x in v]
    assert np.allclose(c15.rho_continuous[:, 0], expected, rtol=1e-9)
    assert np.max(np.abs(c15.rho - c15.rho_continuous)) < 0.03  # discrete vs continuous


def test_converging_ranges_and_limit(design):
    c15 = condition_15(design, paper.nominal_plant(), speeds_rps=speed_grid(1, 60, 1))
    (lo, hi), = c15.converging_speed_ranges[2.0]
    assert lo == 1.0 and hi == pytest.approx(34.52, abs=0.01)
    rho = condition_15(design, paper.nominal_plant(), speeds_rps=[hi]).rho[0, 0]
    assert rho == pytest.approx(1.0, abs=1e-6)
    assert convergence_limit_rps(design, paper.nominal_plant()) == pytest.approx(hi, abs=1e-3)
    (lo_c, hi_c), = c15.converging_speed_ranges_continuous[2.0]
    assert hi_c > hi  # the continuous prediction is optimistic by ~0.6 rps
    rows = c15.rows()
    assert rows[0]["revolutions_20db"] == revolutions_for_reduction(rows[0]["rho"])
    assert c15.failures()[0][:2] == (2.0, 35.0)


def test_phase_compensated_gain_table(design):
    """dob-rlc-pc's K = gamma / G_d,n makes rho = 1 - gamma on P = P_n at the table's speeds
    (1, 2, ..., 80 rev/s), for each of its orders: the gain table is read as the kernel does."""
    d = design_controller(ControllerSettings(name="dob-rlc-pc", pc_gamma=0.5,
                                             pc_resonance_uncertainty=0.0))
    v = np.array([2.0, 11.0, 30.0, 70.0])
    assert np.all(np.isin(2 * math.pi * v, d.gain_speeds))
    c15 = condition_15(d, paper.nominal_plant(), speeds_rps=v)
    assert c15.rho.shape == (4, 3)
    assert np.allclose(c15.rho, 0.5, atol=1e-9)
    between = condition_15(d, paper.nominal_plant(), speeds_rps=[11.5]).rho
    assert np.allclose(between, 0.5, atol=0.01)  # linear interpolation between table speeds


def test_non_fourier_design_has_no_condition_15():
    with pytest.raises(DesignError, match="Fourier-form"):
        condition_15(design_controller(ControllerSettings(name="imc")), paper.nominal_plant(),
                     speeds_rps=[10.0])
    with pytest.raises(DesignError, match="dob-feedback"):
        stability_report(design_controller(ControllerSettings(name="dob-feedback")),
                         paper.nominal_plant())


def test_results_are_frozen_with_to_dict(design):
    c15 = condition_15(design, paper.nominal_plant(), speeds_rps=[10.0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        c15.plant = "x"
    d = c15.to_dict()
    assert d["rows"][0]["order"] == 2 and d["converging_speed_range_rps"]["2"] == [[10.0, 10.0]]
    assert condition_9(design, paper.nominal_plant()).to_dict(curves=True)["frequency_hz"]
