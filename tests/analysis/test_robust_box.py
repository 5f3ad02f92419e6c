"""dob-rlc-pc over a stiffness/inertia box: what the robust gains buy, and the IMC's limit."""

import numpy as np

from hdtorque.analysis.stability import stability_report
from hdtorque.controllers.design import actuator_family, design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator

BOX = {"stiffness_scale": (0.8, 1.2, 3), "inertia_scale": (0.7, 1.3, 3)}
SPEEDS = np.arange(11.0, 14.01, 0.5)


def _worst_rho(settings, load):
    rep = stability_report(design_controller(settings), BOX, speeds_rps=SPEEDS,
                           actuator=PhysicalActuator(load=load))
    return rep.worst_rho()[0].max()


def test_scaled_parameters_scale_every_stiffness_and_both_inertias():
    p = ActuatorParams()
    s = p.scaled(stiffness=1.2, inertia=0.7)
    assert np.isclose(s.gear_k2, 1.2 * p.gear_k2) and np.isclose(s.sensor_stiffness,
                                                                 1.2 * p.sensor_stiffness)
    assert np.isclose(s.motor_inertia, 0.7 * p.motor_inertia)
    assert len(actuator_family(None, 0.2, 0.3, 3)) == 18  # 9 plants, clamped and free


def test_robust_gains_satisfy_condition_15_over_the_box_where_the_nominal_gains_fail():
    nominal = ControllerSettings(name="dob-rlc-pc")
    robust = ControllerSettings(name="dob-rlc-pc", pc_robust_stiffness=0.2,
                                pc_robust_inertia=0.3, pc_speed_points=160)
    assert _worst_rho(nominal, "pendulum") > 2.0
    assert _worst_rho(robust, "pendulum") < 1.0


def test_the_papers_imc_is_unstable_on_the_clamped_softest_heaviest_corner():
    rep = stability_report(design_controller(ControllerSettings(name="imc")),
                           {"stiffness_scale": (0.8, 0.8, 1), "inertia_scale": (1.3, 1.3, 1)},
                           speeds_rps=[12.0],
                           actuator=PhysicalActuator(load="constant-speed"))
    c8 = rep.condition_8[0]
    assert not c8.holds
    assert np.any(np.isclose(np.abs(np.imag(c8.offending_roots)), 151.5, atol=1.0))
