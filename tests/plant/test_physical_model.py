import dataclasses
import math
import re

import numpy as np
import pytest

from hdtorque import paper
from hdtorque.controllers import design_imc
from hdtorque.controllers.loops import zpk_response
from hdtorque.errors import ParameterError
from hdtorque.plant import ActuatorParams, PhysicalActuator
from hdtorque.sim import Reference, simulate


def test_linearization_matches_pn_within_2db_15deg():
    lin = PhysicalActuator().linearize()
    f = np.logspace(np.log10(2), np.log10(300), 300)
    s = 2j * np.pi * f
    ratio = np.array([lin(x) for x in s]) / zpk_response(paper.nominal_plant_zpk(), s)
    assert np.max(np.abs(20 * np.log10(np.abs(ratio)))) < 2.0
    assert np.max(np.abs(np.angle(ratio, deg=True))) < 15.0


def test_linearization_poles_are_pn_poles():
    poles = np.sort_complex(PhysicalActuator().linearize().poles())
    assert np.allclose(poles, np.sort_complex(paper.nominal_plant().poles()), rtol=1e-6)


def test_motor_inertia_moves_the_resonance():
    base = PhysicalActuator().linearize().poles()
    heavier = PhysicalActuator(dataclasses.replace(ActuatorParams(), motor_inertia=0.6))
    w = np.min(np.abs(heavier.linearize().poles()))
    assert w == pytest.approx(np.min(np.abs(base)) / math.sqrt(2), rel=1e-3)


def test_ideal_tracking_keeps_load_speed_constant():
    act = PhysicalActuator()
    res = simulate(act, design_imc(), Reference.quasi_constant(), revolutions=12,
                   ideal_tracking=True)
    speed = res.load_speed
    assert np.ptp(speed) / abs(speed[0]) < 1e-3
    assert abs(res.q_m[-1]) >= 12 * 2 * math.pi


def test_ideal_tracking_with_wrong_sign_would_not():
    act = PhysicalActuator()
    ref = dataclasses.replace(Reference.quasi_constant(),
                              amp_q=+paper.RIPPLE_AMPLITUDE_REFERENCE_NM)
    res = simulate(act, design_imc(), ref, revolutions=12, ideal_tracking=True)
    assert np.ptp(res.load_speed) / abs(res.load_speed[0]) > 0.05


def _smooth_params(substeps, integrator="rk4"):
    # below the first stiffness breakpoint all the time, no noise nor quantization
    return dataclasses.replace(ActuatorParams(), substeps=substeps, integrator=integrator,
                               sensor_noise=0.0,
                               sensor_resolution=0.0, dac_bits=0, gear_t1=60.0, gear_t2=80.0)


def test_rk4_convergence_order():
    ref = Reference(amp_t=3.0, freq_t_hz=4.0)
    runs = {n: simulate(PhysicalActuator(_smooth_params(n)), design_imc(), ref, duration=0.2)
            for n in (1, 2, 4, 32)}
    errs = [np.max(np.abs(runs[n].y - runs[32].y)) for n in (1, 2, 4)]
    orders = [math.log2(errs[i] / errs[i + 1]) for i in range(2)]
    assert all(3.5 < o < 4.5 for o in orders), (errs, orders)


@pytest.mark.parametrize("field,value,msg", [
    ("motor_inertia", 0.0, "motor_inertia must be > 0 kg m^2, got 0.0"),
    ("load_inertia", -1.0, "load_inertia must be > 0"),
    ("gear_k1", 0.0, "gear_k1 must be > 0 Nm/rad"),
    ("sensor_stiffness", -5.0, "sensor_stiffness must be > 0"),
    ("viscous_friction", -0.1, "viscous_friction must be >= 0 Nm s/rad, got -0.1"),
    ("coulomb_friction", float("nan"), "coulomb_friction must be a finite number"),
    ("gear_t2", 10.0, "gear_t2 must be > gear_t1"),
    ("ke_amplitudes", (1e-4,), "equal lengths"),
    ("dac_bits", 2.5, "dac_bits must be an integer"),
    ("delay_samples", 2, "delay_samples must be in"),
])
def test_bad_parameters(field, value, msg):
    with pytest.raises(ParameterError, match=re.escape(msg)):
        dataclasses.replace(ActuatorParams(), **{field: value})


def test_bad_load():
    with pytest.raises(ParameterError, match="load must be one of"):
        PhysicalActuator(load="free")


def test_the_linearization_leaves_out_the_kinematic_error():
    """P_n's comparison model has no ripple: the kinematic error is a disturbance, not a dynamic
    (the dense harmonic table must be switched off with the harmonics)."""
    with_ke = PhysicalActuator(ActuatorParams()).linearize(load_angle=0.3)
    without = PhysicalActuator(ActuatorParams(ke_scale=0.0)).linearize(load_angle=0.3)
    for a, b in ((with_ke.A, without.A), (with_ke.B, without.B), (with_ke.C, without.C)):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=0)
