"""The declarative parameter engine: constraints from field metadata, one rule each."""

import dataclasses

import pytest

from hdtorque.controllers.params import (
    Above,
    BelowNyquist,
    Integer,
    Interval,
    OneOf,
    Orders,
    Positive,
    constraint_text,
    param,
    validate,
)
from hdtorque.errors import ParameterError


@dataclasses.dataclass(frozen=True, kw_only=True)
class Example:
    dt: float = param(1e-3, "s", "sample period", Positive())
    f_hz: float = param(10.0, "Hz", "a frequency", BelowNyquist())
    n: int = param(4, "-", "cells", Integer(2, 8))
    lead: int = param(1, "cells", "a lead", Integer(0, "n", 1))
    a: float = param(0.1, "-", "a fraction", Interval(0.0, 1.0, lo_open=True), kind="test-kind")
    orders: tuple = param((2.0,), "cycles/rev", "orders", Orders())
    lo: float = param(1.0, "rev/s", "low", Positive())
    hi: float = param(2.0, "rev/s", "high", Positive(), Above("lo"))
    how: str = param("x", "-", "a choice", OneOf(("x", "y")))

    __post_init__ = validate


@pytest.mark.parametrize("kw,msg", [
    ({"dt": 0.0}, "dt must be > 0 s, got 0.0"),
    ({"f_hz": 600.0}, "f_hz must be below the Nyquist frequency 500 Hz"),
    ({"n": 2.5}, "n must be an integer, got 2.5"),
    ({"n": 9}, "n must be in [2, 8], got 9"),
    ({"lead": 4}, "lead must be in [0, 3], got 4"),
    ({"a": 0.0}, "a must be in (0, 1], got 0.0"),
    ({"orders": []}, "orders must be a non-empty list of orders"),
    ({"orders": [1.0, 0.0]}, "orders must be > 0 cycles/rev, got 0.0"),
    ({"hi": 0.5}, "hi must be > lo = 1.0 rev/s, got 0.5"),
    ({"how": "z"}, "how must be one of x, y, got 'z'"),
])
def test_each_constraint_refuses_with_its_rule(kw, msg):
    with pytest.raises(ParameterError) as err:
        Example(**kw)
    assert msg in str(err.value)


def test_values_are_normalized_and_documented():
    e = Example(orders=[1, 2])
    assert e.orders == (1.0, 2.0)
    f = {f.name: f for f in dataclasses.fields(Example)}
    assert f["a"].metadata["doc"] == "test-kind: a fraction"
    assert constraint_text(f["a"]) == "in (0, 1]"
    assert constraint_text(f["lead"]) == "integer in [0, n - 1]"
