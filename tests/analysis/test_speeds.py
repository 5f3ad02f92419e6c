"""Speed grids, speed checks and revolutions for a reduction: the rules and their messages."""

import math

import pytest

from hdtorque import paper
from hdtorque.analysis.stability import (
    condition_15,
    plant_cases,
    revolutions_for_reduction,
    speed_grid,
)
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import ParameterError

TWO_PI = 2 * math.pi


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc"))


def test_revolutions_for_reduction():
    assert revolutions_for_reduction(0.1) == 1
    assert revolutions_for_reduction(0.5) == 4
    assert revolutions_for_reduction(0.9) == 22
    assert revolutions_for_reduction(1.0) is None
    assert revolutions_for_reduction(0.0) == 1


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
