"""Arbitrary floats into ``step()``: every command finite and within the limit (issue 12)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hdtorque.controllers import ControllerSettings, design_controller, registry

_CTRL = {}

#: None: a nominal sample (r = 5 Nm, a measured ripple, q_m turning at 11 rev/s)
ANY = st.one_of(st.none(), st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True),
                st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, 0.0]))
SAMPLES = st.lists(st.tuples(ANY, ANY, ANY), min_size=1, max_size=300)


def _controller(name):
    if name not in _CTRL:
        _CTRL[name] = design_controller(ControllerSettings(name=name)).controller()
    ctrl = _CTRL[name]
    ctrl.reset()
    return ctrl


@pytest.mark.parametrize("name", registry.names())
@settings(max_examples=60, deadline=None)
@given(samples=SAMPLES)
def test_any_float_gives_a_finite_limited_command(name, samples):
    ctrl = _controller(name)
    limit = ControllerSettings().max_command_nm
    for k, (r, y, q) in enumerate(samples * 4):
        q_nom = -0.0075 * k
        u = ctrl.step(5.0 if r is None else r, 5.0 + 0.3 * math.cos(2 * q_nom) if y is None else y,
                      q_nom if q is None else q)
        assert math.isfinite(u) and abs(u) <= limit
    assert np.all(np.isfinite(ctrl.learned_state()))  # a saved state must load
    assert np.all(np.isfinite(ctrl._X))
