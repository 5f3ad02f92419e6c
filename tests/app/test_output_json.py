"""Strict JSON (``hdtorque.app.output.to_json``): non-finite numbers are null at any depth."""

import json
import math

import numpy as np
import pytest

from hdtorque.app.output import to_json


@pytest.mark.parametrize("indent", [None, 1])
def test_finite_data_is_json_itself(indent):
    data = {"a": 1.5, "b": [1, 2.0, {"c": (3.0, np.float64(4.25))}], "d": None, "e": "x"}
    assert to_json(data, indent=indent) == json.dumps(data, indent=indent)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, np.float64("nan")])
def test_a_non_finite_number_anywhere_is_null(bad):
    data = {"rev": [{"order_amplitude_nm": {"2": bad, "1": 0.5}}], "t": (bad, 1.0), "x": bad}
    assert json.loads(to_json(data)) == {"rev": [{"order_amplitude_nm": {"2": None, "1": 0.5}}],
                                         "t": [None, 1.0], "x": None}
