"""Condition (9): the memory form's |alpha - Q_do H| and its table factor."""

import math

import pytest

from hdtorque import paper
from hdtorque.analysis.stability import (
    condition_9,
)
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import ParameterError

TWO_PI = 2 * math.pi


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc"))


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
