"""Ideal tracking on the physical actuator: the sensor reads the reference."""

import numpy as np

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.plant import PhysicalActuator
from hdtorque.sim import Reference, simulate


def test_ideal_tracking_senses_the_reference():
    res = simulate(PhysicalActuator(), design_controller(ControllerSettings(name="imc")),
                   Reference.quasi_constant(), revolutions=2, ideal_tracking=True)
    assert np.max(np.abs(res.y_true - res.r)) == 0.0
