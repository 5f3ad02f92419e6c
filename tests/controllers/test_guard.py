"""Unit tests of the sample guard and the command limit (issue 12, items 1-2), every kind."""

import math

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller, layout, registry

DT = 1.024e-4


def _learned(name, n=6000, **kw):
    ctrl = design_controller(ControllerSettings(name=name, **kw)).controller()
    for k in range(n):
        q = -2 * math.pi * 11.4 * k * DT
        ctrl.step(5.0, 5.0 + 0.3 * math.cos(2 * q), q)
    return ctrl


@pytest.mark.parametrize("name", registry.names())
def test_an_invalid_sample_feeds_no_learner(name):
    ctrl = _learned(name)
    ints = ctrl.program.ints
    w = slice(layout.off_weights(ints), layout.off_weights(ints) + 2 * int(ints[layout.I_NORD]))
    weights = ctrl.learned_state()[w]
    other = type(ctrl)(ctrl.program)  # in the same state, fed other invalid values
    other.load_state(ctrl.learned_state())
    other._X[:] = ctrl._X
    q = ctrl.learned_state()[layout.S_VALID_Q]
    for (r, y, qq), (r2, y2, q2) in zip(
            ((5.0, math.nan, q), (math.inf, 5.0, q), (5.0, 5.0, math.nan),
             (5.0, 1e3, q), (5.0, 5.0, q + 1000.0)),
            ((5.0, -1e3, q), (math.nan, 5.0, q), (5.0, 5.0, math.inf),
             (5.0, -math.inf, q), (5.0, 5.0, q - 1000.0)), strict=True):
        u = ctrl.step(r, y, qq)
        assert math.isfinite(u)
        assert ctrl.status()["invalid"]
        assert other.step(r2, y2, q2) == u
    assert np.all(np.isfinite(ctrl._X))
    if registry.kind(name).stages.continuous:
        # adapted every sample: it goes on adapting on the prediction, never on the values
        assert np.array_equal(ctrl.learned_state()[w], other.learned_state()[w])
    else:
        assert np.array_equal(ctrl.learned_state()[w], weights)
    assert ctrl.status()["invalid_samples"] == 5
    assert ctrl.status()["fault_entries"] == 0


@pytest.mark.parametrize("name", registry.names())
def test_a_lasting_fault_ramps_the_command_to_zero_and_resumes(name):
    ctrl = _learned(name)
    n_fault = round(10e-3 / DT)
    u = [ctrl.step(5.0, math.nan, 0.0) for _ in range(n_fault + round(10e-3 / DT) + 5)]
    assert ctrl.status()["fault"] and ctrl.status()["fault_entries"] == 1
    assert u[-1] == 0.0
    limit = ctrl.program.floats[layout.P_MAX_U]
    for i, v in enumerate(u[n_fault + 1:]):  # within the ramp's envelope from the fault on
        assert abs(v) <= limit * max(0.0, 1.0 - (i - 1) * DT / 10e-3) + 1e-9
    q = ctrl.learned_state()[layout.S_VALID_Q]
    ctrl.step(5.0, 5.0, q - 0.01)
    assert not ctrl.status()["fault"]


@pytest.mark.parametrize("name", registry.names())
def test_every_command_is_limited(name):
    ctrl = design_controller(ControllerSettings(name=name, max_command_nm=7.0)).controller()
    u = [ctrl.step(100.0, 0.0 if k % 2 else 0.1, -0.007 * k) for k in range(3000)]
    assert max(abs(v) for v in u) <= 7.0
    assert ctrl.status()["limited_commands"] > 0
    assert ctrl.status()["limited"]


def test_a_stuck_measurement_is_invalid_after_stuck_ms():
    ctrl = _learned("dob-rlc")
    q0 = ctrl.learned_state()[layout.S_VALID_Q]
    n_stuck = round(20e-3 / DT)
    for k in range(n_stuck + 10):
        ctrl.step(5.0 + math.sin(k * 0.01), 4.0, q0 - 0.007 * (k + 1))
    assert ctrl.status()["invalid_samples"] >= 10
    # a measurement that does not move while the command does not either is valid
    still = design_controller(ControllerSettings(name="imc")).controller()
    for _ in range(5000):
        still.step(0.0, 0.0, 0.0)
    assert still.status()["invalid_samples"] == 0


def test_a_rehomed_encoder_reanchors_and_keeps_the_weights():
    ctrls = [_learned("dob-rlc", n=20000) for _ in range(2)]
    ints = ctrls[0].program.ints
    w = slice(layout.off_weights(ints), layout.off_weights(ints) + 2)
    q0 = ctrls[0].learned_state()[layout.S_VALID_Q]
    for ctrl, offset in zip(ctrls, (0.0, 160 * 2 * math.pi), strict=True):
        for k in range(1, 4000):
            q = q0 - 2 * math.pi * 11.4 * k * DT
            ctrl.step(5.0, 5.0 + 0.3 * math.cos(2 * q), q + offset)
    st = ctrls[1].status()
    assert st["rehomings"] == 1 and st["fault_entries"] == 0
    assert st["invalid_samples"] <= 30  # the offset is confirmed within 2.5 ms
    # the re-homed controller learns on as the one that saw no offset (one revolution lost)
    same, rehomed = (c.learned_state()[w] for c in ctrls)
    assert np.linalg.norm(rehomed - same) <= 0.1 * np.linalg.norm(same)
    assert ctrls[1].revolutions_learned >= ctrls[0].revolutions_learned - 1
