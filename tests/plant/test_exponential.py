"""The physical plant's exponential integrator (plant.integrator = "exponential")."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

from hdtorque.controllers import design_imc
from hdtorque.errors import ParameterError
from hdtorque.plant import ActuatorParams, PhysicalActuator
from hdtorque.plant.exponential import linear_part
from hdtorque.plant.layout import EXP_HISTORY, N_X, PP_EXP, X_HN
from hdtorque.plant.physical_kernel import physical_advance
from hdtorque.sim import Reference, simulate

DT = 1.024e-4


def _quiet(**kw):
    return dataclasses.replace(ActuatorParams(), sensor_noise=0.0, sensor_resolution=0.0,
                               dac_bits=0, **kw)


def test_integrator_must_be_known():
    with pytest.raises(ParameterError, match="integrator must be one of exponential, rk4, "
                                             "got 'euler'"):
        ActuatorParams(integrator="euler")


def test_rk4_program_has_no_tables():
    assert PhysicalActuator(_quiet(integrator="rk4")).program(DT).pf[PP_EXP] == 0.0
    assert PhysicalActuator(_quiet()).program(DT).pf[PP_EXP] > 0.0


@pytest.mark.parametrize("load", ["pendulum", "clamped"])
def test_linear_actuator_is_exact(load):
    # no kinematic error, no Coulomb friction, no gravity, one stiffness: the nonlinear
    # accelerations are zero and the step is the exact zero-order hold of the linear part
    p = _quiet(ke_orders=(), ke_amplitudes=(), ke_phases=(), coulomb_friction=0.0,
               gravity_torque=0.0, gear_t1=1e4, gear_t2=2e4)
    act = PhysicalActuator(p, load=load)
    prog = act.program(DT)
    x = prog.x0.copy()
    u = 3.0
    for _ in range(EXP_HISTORY):  # RK4 while the history fills
        physical_advance(prog.pf, x, u, 0.0, DT, False)
    assert x[X_HN] == EXP_HISTORY
    A, b = linear_part(prog.pf, act.params.stiffness_segments()[0][0], act.clamped)
    M = np.zeros((7, 7))
    M[:6, :6], M[:6, 6] = A * DT, b * DT
    ed = scipy.linalg.expm(M)
    want = x[:N_X].copy()
    for _ in range(200):
        physical_advance(prog.pf, x, u, 0.0, DT, False)
        want = ed[:6, :6] @ want + ed[:6, 6] * u
    scale = np.abs(want) + 1e-3 * np.max(np.abs(want))
    assert np.max(np.abs(x[:N_X] - want) / scale) < 1e-9


def test_bare_state_and_other_step_use_rk4():
    act = PhysicalActuator(_quiet())
    pf = act.program(DT).pf
    pf_rk4 = PhysicalActuator(_quiet(integrator="rk4")).program(DT).pf
    bare, bare_rk4 = act.initial_state(), act.initial_state()
    prog, prog_rk4 = act.program(DT).x0.copy(), act.program(DT).x0.copy()
    for _ in range(10):
        physical_advance(pf, bare, 1.0, 0.0, DT, False)
        physical_advance(pf_rk4, bare_rk4, 1.0, 0.0, DT, False)
        physical_advance(pf, prog, 1.0, 0.0, 2 * DT, False)  # not the tables' step
        physical_advance(pf_rk4, prog_rk4, 1.0, 0.0, 2 * DT, False)
    assert np.array_equal(bare, bare_rk4)
    assert np.array_equal(prog[:N_X], prog_rk4[:N_X])


def _runs(**kw):
    ref = Reference(amp_t=3.0, freq_t_hz=4.0)
    return {(integ, n): simulate(PhysicalActuator(_quiet(substeps=n, integrator=integ, **kw)),
                                 design_imc(), ref, duration=0.2)
            for integ, n in (("rk4", 1), ("rk4", 32), ("exponential", 1), ("exponential", 2))}


def test_exponential_order_and_accuracy_against_rk4():
    # below the first stiffness breakpoint: smooth, the order shows; as accurate as RK4
    runs = _runs(gear_t1=60.0, gear_t2=80.0)
    ref = runs["rk4", 32].y
    err = {k: float(np.max(np.abs(r.y - ref))) for k, r in runs.items() if k != ("rk4", 32)}
    assert err["exponential", 1] <= err["rk4", 1], err
    assert math.log2(err["exponential", 1] / err["exponential", 2]) > 3.5, err
