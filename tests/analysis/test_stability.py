"""Stability report over plant sets, the free pendulum and its rigid-body note."""

import math

import control
import numpy as np
import pytest

from hdtorque.analysis.stability import (
    condition_8,
    condition_15,
    linearized_plant,
    rigid_body_note,
    speed_grid,
    stability_report,
)
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator

TWO_PI = 2 * math.pi


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc"))


def clamped(jm=0.3, speed_rps=20.0):
    act = PhysicalActuator(ActuatorParams(motor_inertia=jm), initial_speed_rps=-speed_rps,
                           load="constant-speed")
    return act.linearize(load="clamped")


def test_free_pendulum_root_sits_at_the_gravity_zero(design):
    """On the free pendulum no torque loop holds the load: a root near +sqrt(G/J_L)."""
    act = PhysicalActuator()
    p = linearized_plant(act)
    assert np.sum(control.poles(p).real > 0) == 1  # the rigid-body pole
    c8 = condition_8(design, p)
    z = math.sqrt(act.params.gravity_torque / act.params.load_inertia)
    assert not c8.holds
    assert len(c8.offending_roots) == 1 and 0.9 * z < c8.offending_roots[0].real < z
    assert "sqrt(G/J_L)" in rigid_body_note(act)
    assert rigid_body_note(PhysicalActuator(load="constant-speed")) is None
    # the learning frequencies see the pendulum almost as the clamped plant
    c15 = condition_15(design, p, speeds_rps=[11.4, 30.0])
    c15c = condition_15(design, clamped(0.3, 11.4), speeds_rps=[11.4, 30.0])
    assert np.allclose(c15.rho, c15c.rho, atol=0.05)


def test_report_worst_case_over_a_plant_set(design):
    dyno = PhysicalActuator(load="constant-speed")
    rep = stability_report(design, {"motor_inertia": (0.2, 0.4, 3)}, actuator=dyno,
                           speeds_rps=speed_grid(5, 40, 5))
    rho, _ = rep.worst_rho()
    assert np.allclose(rho, np.max([c.rho for c in rep.condition_15], axis=0))
    worst = rep.worst_ranges()[2.0]
    first_end = min(c.converging_speed_ranges[2.0][0][1] for c in rep.condition_15)
    assert worst[0] == (5.0, first_end)
    assert rep.condition_15[0].converging_speed_ranges[2.0][0][1] == pytest.approx(17.26, abs=0.01)
    d = rep.to_dict()
    assert len(d["per_plant"]) == 3 and d["condition_8"]["holds"] is True
