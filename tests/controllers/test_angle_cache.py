"""The Fourier angle cache in the controller's scratch: the same commands, bit for bit,
with and without it (controllers.kernels._angle_cache)."""

import math

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.controllers.kernels import scratch_length
from hdtorque.controllers.layout import I_NORD
from hdtorque.controllers.program import controller_scratch

DT = 1.024e-4


def _inputs(n=int(1.2 / DT)):
    """y and q_m of 8 revolutions at 8 rev/s then a stop, with invalid samples."""
    t = np.arange(n) * DT
    q = 2 * math.pi * 8.0 * np.minimum(t, 1.0)
    q[6000:6004] = q[5999]  # the angle held for a few samples (the cache keeps its values)
    y = 0.4 * np.cos(2 * q + 0.3) + 0.05 * np.sin(4 * q) + 0.02
    y[1500] = math.nan  # an invalid sample: the command from the predicted angle
    q[2200] = math.nan
    return y, q


@pytest.mark.parametrize("name", ["dob-rlc", "dob-afc", "dob-rlc-pc", "rlc-error"])
def test_commands_with_and_without_the_cache_are_the_same_bits(name):
    design = design_controller(ControllerSettings(name=name))
    cached, bare = design.controller(), design.controller()
    program = cached.program
    n_states = program.bank[1].shape[1]
    assert cached._tmp.size == scratch_length(n_states, int(program.ints[I_NORD]))
    bare._tmp = np.zeros(n_states)  # room for the bank only: every sine computed
    y, q = _inputs()
    u_cached = np.array([cached.step(0.1, y[k], q[k]) for k in range(y.size)])
    u_bare = np.array([bare.step(0.1, y[k], q[k]) for k in range(y.size)])
    assert cached.revolutions_learned >= 2  # the accumulations were learned from
    np.testing.assert_array_equal(u_cached, u_bare)
    np.testing.assert_array_equal(cached.learned_state(), bare.learned_state())
    assert np.any(cached.learned_state() != 0.0)


def test_a_fresh_scratch_holds_no_angle():
    program = design_controller(ControllerSettings(name="dob-rlc")).program()
    tmp = controller_scratch(program)
    nord = int(program.ints[I_NORD])
    assert tmp.size == program.bank[1].shape[1] + 1 + 2 * nord
    assert math.isnan(tmp[-1 - 2 * nord]) and np.all(tmp[-2 * nord:] == 0.0)
    ctrl = design_controller(ControllerSettings(name="dob-rlc")).controller()
    ctrl.step(0.0, 0.1, 0.0)
    assert ctrl._tmp[-1 - 2 * nord] == 0.0 and ctrl._tmp[-2 * nord] == 1.0  # cos(0) at q = 0
    ctrl.reset()
    assert math.isnan(ctrl._tmp[-1 - 2 * nord])
