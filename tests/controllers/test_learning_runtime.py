"""Runtime behaviour of the learning controllers: boundaries, reversals, bounds, step()."""

import dataclasses
import math

import numpy as np
import pytest

from hdtorque.analysis import revolution_bounds
from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.errors import DataError
from hdtorque.plant import ActuatorParams, PhysicalActuator
from hdtorque.sim import Reference, simulate

LEARNING = ["dob-rlc", "dob-rlc-memory", "rlc-error", "dob-afc", "dob-rlc-pc"]
DT = 1.024e-4


def _trajectory():
    """q_m: 2.5 revolutions negative, reversal, 4 revolutions positive, stop."""
    t = np.arange(int(1.2 / DT)) * DT
    w = 2 * math.pi * 10.0
    q = np.where(t < 0.25, -w * t, -w * 0.25 + w * (t - 0.25))
    q = np.where(t > 0.9, -w * 0.25 + w * 0.65, q)
    return t, q


@pytest.mark.parametrize("name", ["dob-rlc", "dob-rlc-memory", "rlc-error", "dob-rlc-pc"])
def test_updates_only_on_complete_revolutions_through_reversals(name):
    t, q = _trajectory()
    ctrl = design_controller(ControllerSettings(name=name)).controller()
    y = 0.3 * np.cos(2 * q) + 0.1
    updates = []
    for k in range(t.size):
        ctrl.step(0.1, y[k], q[k])
        updates.append(ctrl.revolutions_learned)
    expected = len(revolution_bounds(q))
    assert expected == 8  # 2 before the reversal, 6 after it (-2.5 -> +4 revolutions)
    assert ctrl.revolutions_learned == expected
    state = ctrl.learned_state()
    assert np.all(np.isfinite(state))
    # standing still: nothing more is learned
    assert updates[-1] == updates[int(0.95 / DT)]


@pytest.mark.parametrize("name", LEARNING)
def test_learned_state_stays_bounded_with_a_stuck_sensor(name):
    settings = ControllerSettings(name=name, max_feedforward_nm=5.0)
    ctrl = design_controller(settings).controller()
    w = 2 * math.pi * 20.0
    n = int(3.0 / DT)
    for k in range(n):  # the sensor reads 0 while the reference asks 10 Nm
        ctrl.step(10.0, 0.0, -w * k * DT)
    u_ff = []
    for k in range(n, n + 2000):
        ctrl.step(10.0, 0.0, -w * k * DT)
        u_ff.append(ctrl.u_ff)
    assert np.all(np.isfinite(u_ff))
    bound = 5.0 * (len(ctrl.program.orders) or 1)
    assert np.max(np.abs(u_ff)) <= bound * (1 + 1e-12)


def test_reset_and_chunks_give_identical_commands():
    design = design_controller(ControllerSettings(name="dob-rlc"))
    t, q = _trajectory()
    y = 0.5 * np.sin(2 * q + 0.3)
    ctrl = design.controller()
    first = np.array([ctrl.step(0.2, y[k], q[k]) for k in range(t.size)])
    ctrl.reset()
    again = np.array([ctrl.step(0.2, y[k], q[k]) for k in range(t.size)])
    assert np.array_equal(first, again)


def test_save_and_load_learned_state(tmp_path):
    design = design_controller(ControllerSettings(name="dob-rlc"))
    t, q = _trajectory()
    ctrl = design.controller()
    for k in range(t.size):
        ctrl.step(0.0, 0.4 * np.cos(2 * q[k]), q[k])
    ctrl.save(tmp_path / "learned.npz")
    other = design.controller()
    other.load(tmp_path / "learned.npz")
    assert np.array_equal(other.learned_state(), ctrl.learned_state())
    other.step(0.0, 0.0, 1.0)
    ctrl.step(0.0, 0.0, 1.0)
    assert other.u_ff == ctrl.u_ff != 0.0
    with pytest.raises(DataError, match="not of 'imc'"):
        design_controller(ControllerSettings(name="imc")).controller().load(
            tmp_path / "learned.npz")
    (tmp_path / "junk.npz").write_text("no")
    with pytest.raises(DataError, match="cannot read"):
        other.load(tmp_path / "junk.npz")


@pytest.mark.parametrize("name", ["dob-rlc", "dob-rlc-memory", "dob-feedback", "dob-afc"])
def test_step_from_python_equals_simulator(name):
    params = dataclasses.replace(ActuatorParams(), dac_bits=0)
    design = design_controller(ControllerSettings(name=name))
    res = simulate(PhysicalActuator(params), design, Reference.quasi_constant(), revolutions=3)
    ctrl = design.controller()
    u = np.array([ctrl.step(r, y, q) for r, y, q in zip(res.r, res.y, res.q_m, strict=True)])
    assert np.array_equal(u, res.u)
    assert res.weights.shape[0] >= (2 if name != "dob-feedback" else 0)
