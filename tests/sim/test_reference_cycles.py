"""Reference parameters: the number of cycles."""

import math

import pytest

from hdtorque.errors import ParameterError
from hdtorque.sim import Reference


def test_reference_cycles_must_be_an_integer():
    for bad in (math.inf, math.nan, 0, 1.5):
        with pytest.raises(ParameterError, match="cycles must be an integer >= 1"):
            Reference(cycles=bad)
