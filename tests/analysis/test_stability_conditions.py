"""Conditions (8), (9), (15): numerics against python-control, special cases, errors."""

import dataclasses
import math

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis.stability import (
    condition_8,
    condition_9,
    condition_15,
    convergence_limit_rps,
    plant_cases,
    revolutions_for_reduction,
    rigid_body_note,
    scenario_plant,
    scenario_warnings,
    speed_grid,
    stability_report,
)
from hdtorque.config import load_config
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.loops import learning_gain, learning_gain_discrete
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import DesignError, ParameterError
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


def test_free_pendulum_root_sits_at_the_gravity_zero(design):
    """On the free pendulum no torque loop holds the load: a root near +sqrt(G/J_L)."""
    cfg = load_config()
    p = scenario_plant(cfg)
    assert np.sum(control.poles(p).real > 0) == 1  # the rigid-body pole
    c8 = condition_8(design, p)
    z = math.sqrt(cfg.plant.gravity_torque / cfg.plant.load_inertia)
    assert not c8.holds
    assert len(c8.offending_roots) == 1 and 0.9 * z < c8.offending_roots[0].real < z
    assert "sqrt(G/J_L)" in rigid_body_note(cfg)
    assert rigid_body_note(load_config(overrides=["scenario.name=constant-speed"])) is None
    # the learning frequencies see the pendulum almost as the clamped plant
    c15 = condition_15(design, p, speeds_rps=[11.4, 30.0])
    c15c = condition_15(design, clamped(0.3, 11.4), speeds_rps=[11.4, 30.0])
    assert np.allclose(c15.rho, c15c.rho, atol=0.05)


def test_learning_gains_match_loops_module(design):
    p = clamped(0.2)
    w = TWO_PI * np.array([3.0, 22.8, 40.0, 170.0, 900.0])
    c15 = condition_15(design, p, speeds_rps=w / TWO_PI / 2)
    assert np.allclose(c15.rho[:, 0], np.abs(1 - learning_gain_discrete(design, p, w)), atol=1e-12)
    assert np.allclose(c15.rho_continuous[:, 0], np.abs(1 - learning_gain(design, p, w)),
                       atol=1e-12)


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


def test_revolutions_for_reduction():
    assert revolutions_for_reduction(0.1) == 1
    assert revolutions_for_reduction(0.5) == 4
    assert revolutions_for_reduction(0.9) == 22
    assert revolutions_for_reduction(1.0) is None
    assert revolutions_for_reduction(0.0) == 1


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


def test_condition_9_memory_form(design):
    d = design_controller(ControllerSettings(name="dob-rlc-memory"))
    c9 = condition_9(d, paper.nominal_plant(), speed_rps=11.4)
    assert c9.holds and c9.max < 1
    assert c9.frequency_hz[-1] <= 0.5 * d.settings.memory_cells * 11.4 * (1 + 1e-9)
    c9_fast = condition_9(d, paper.nominal_plant(), speed_rps=30.0)
    assert not c9_fast.holds and c9_fast.max > 1.5
    # alpha = 1 (no filter): (9) fails where Q_do H lags by more than 90 degrees
    c9_one = condition_9(design, paper.nominal_plant())
    assert not c9_one.holds and 140 < c9_one.at_hz < 170
    with pytest.raises(ParameterError, match="speed_rps"):
        condition_9(d, paper.nominal_plant())


def test_plant_ranges():
    cases = plant_cases({"plant.motor_inertia": (0.2, 0.4, 3), "load_inertia": (2.0, 3.0, 2)})
    assert len(cases) == 6
    assert cases[0].varied == {"motor_inertia": 0.2, "load_inertia": 2.0}
    assert plant_cases([paper.nominal_plant(), 1.2 * paper.nominal_plant()])[1].label == "P1"


def test_report_worst_case_over_a_plant_set(design):
    cfg = load_config(overrides=["scenario.name=constant-speed"])
    rep = stability_report(design, {"motor_inertia": (0.2, 0.4, 3)}, config=cfg,
                           speeds_rps=speed_grid(5, 40, 5))
    rho, _ = rep.worst_rho()
    assert np.allclose(rho, np.max([c.rho for c in rep.condition_15], axis=0))
    worst = rep.worst_ranges()[2.0]
    first_end = min(c.converging_speed_ranges[2.0][0][1] for c in rep.condition_15)
    assert worst[0] == (5.0, first_end)
    assert rep.condition_15[0].converging_speed_ranges[2.0][0][1] == pytest.approx(17.26, abs=0.01)
    d = rep.to_dict()
    assert len(d["per_plant"]) == 3 and d["condition_8"]["holds"] is True


@pytest.mark.parametrize("call,msg", [
    (lambda: speed_grid(12, 10, 1), "reversed"),
    (lambda: speed_grid(10, 20, 0), "step must be > 0"),
    (lambda: speed_grid(10, 20), "needs a step"),
    (lambda: speed_grid(0, 20, 1), "lo must be > 0"),
    (lambda: speed_grid(math.nan, 20, 1), "finite"),
    (lambda: condition_15(design_controller(), paper.nominal_plant(), speeds_rps=[]),
     "non-empty"),
    (lambda: condition_15(design_controller(), paper.nominal_plant(), speeds_rps=[20, 10]),
     "increase"),
    (lambda: condition_15(design_controller(), paper.nominal_plant(), speeds_rps=[-1.0]),
     "> 0"),
    (lambda: plant_cases({"motor_inertia": (0.4, 0.2, 3)}), "reversed"),
    (lambda: plant_cases({"bogus": (0.2, 0.4, 3)}), "unknown ActuatorParams field"),
    (lambda: plant_cases({"motor_inertia": (0.2, 0.4, 0)}), "integer >= 1"),
    (lambda: plant_cases([]), "at least one plant"),
])
def test_bad_ranges_are_parameter_errors(call, msg):
    with pytest.raises(ParameterError, match=msg):
        call()


def test_singular_plant_is_a_clear_error(design):
    zero = control.tf([0.0], [1.0, 1.0])
    for call in (lambda: condition_15(design, zero, speeds_rps=[10.0]),
                 lambda: condition_9(design, zero),
                 lambda: condition_8(design, zero)):
        with pytest.raises(DesignError, match="zero gain"):
            call()


def test_non_fourier_design_has_no_condition_15():
    with pytest.raises(DesignError, match="Fourier-form"):
        condition_15(design_controller(ControllerSettings(name="imc")), paper.nominal_plant(),
                     speeds_rps=[10.0])
    with pytest.raises(DesignError, match="dob-feedback"):
        stability_report(design_controller(ControllerSettings(name="dob-feedback")),
                         paper.nominal_plant())


def test_imc_design_object_works_for_condition_8():
    from hdtorque.controllers import ImcParams, design_imc

    c8 = condition_8(design_imc(ImcParams()), 1.3 * paper.nominal_plant())
    assert c8.holds and c8.holds_discrete


def test_scenario_warnings():
    assert scenario_warnings(load_config()) == []
    fast = load_config(overrides=["scenario.name=constant-speed", "scenario.initial_speed_rps=50"])
    (msg,) = scenario_warnings(fast)
    assert "order 2" in msg and "50 rps" in msg and "rho = 1.36" in msg
    var = load_config(overrides=["scenario.name=variable-speed",
                                 "scenario.initial_speed_rps=20"])
    msgs = scenario_warnings(var)  # 20 to 40 rps: fails above ~35 rps
    assert 1 <= len(msgs) <= 3 and all("order 2" in m for m in msgs)
    heavy = load_config(overrides=["scenario.name=constant-speed", "plant.motor_inertia=0.45"])
    assert any("condition (8) FAILS" in m for m in scenario_warnings(heavy))
    mem = load_config(overrides=["controller.name=dob-rlc-memory",
                                 "scenario.initial_speed_rps=30"])
    assert any("condition (9) fails at 30 rps" in m for m in scenario_warnings(mem))


def test_results_are_frozen_with_to_dict(design):
    c15 = condition_15(design, paper.nominal_plant(), speeds_rps=[10.0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        c15.plant = "x"
    d = c15.to_dict()
    assert d["rows"][0]["order"] == 2 and d["converging_speed_range_rps"]["2"] == [[10.0, 10.0]]
    assert condition_9(design, paper.nominal_plant()).to_dict(curves=True)["frequency_hz"]
