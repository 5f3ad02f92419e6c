"""Loop models: plant specifications to plant cases, learning gains, singular plants."""

import math

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis.stability import (
    condition_8,
    condition_9,
    condition_15,
    plant_cases,
)
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.loops import learning_gain, learning_gain_discrete
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import DesignError
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator

TWO_PI = 2 * math.pi


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc"))


def clamped(jm=0.3, speed_rps=20.0):
    act = PhysicalActuator(ActuatorParams(motor_inertia=jm), initial_speed_rps=-speed_rps,
                           load="constant-speed")
    return act.linearize(load="clamped")


def test_learning_gains_match_loops_module(design):
    p = clamped(0.2)
    w = TWO_PI * np.array([3.0, 22.8, 40.0, 170.0, 900.0])
    c15 = condition_15(design, p, speeds_rps=w / TWO_PI / 2)
    assert np.allclose(c15.rho[:, 0], np.abs(1 - learning_gain_discrete(design, p, w)), atol=1e-12)
    assert np.allclose(c15.rho_continuous[:, 0], np.abs(1 - learning_gain(design, p, w)),
                       atol=1e-12)


def test_plant_ranges():
    cases = plant_cases({"plant.motor_inertia": (0.2, 0.4, 3), "load_inertia": (2.0, 3.0, 2)})
    assert len(cases) == 6
    assert cases[0].varied == {"motor_inertia": 0.2, "load_inertia": 2.0}
    assert plant_cases([paper.nominal_plant(), 1.2 * paper.nominal_plant()])[1].label == "P1"


def test_singular_plant_is_a_clear_error(design):
    zero = control.tf([0.0], [1.0, 1.0])
    for call in (lambda: condition_15(design, zero, speeds_rps=[10.0]),
                 lambda: condition_9(design, zero),
                 lambda: condition_8(design, zero)):
        with pytest.raises(DesignError, match="zero gain"):
            call()
