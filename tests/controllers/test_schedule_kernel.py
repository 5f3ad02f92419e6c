"""The speed/torque schedule of the learned weights: slopes by least squares, in the loop."""

import math

import numpy as np

from hdtorque.controllers import Controller, ControllerSettings, design_controller
from hdtorque.controllers.layout import (
    P_SCHED_TORQUE,
    S_ACC_LEN,
    S_ACC_R,
    S_ACC_V,
    S_ANCHOR_X,
    S_SCHED_HAVE,
    off_sched_speed_slopes,
    off_sched_targets,
    off_sched_torque_slopes,
    off_weights,
)
from hdtorque.controllers.schedule_kernel import schedule_deviation, schedule_update


def _program(**kw):
    s = ControllerSettings(name="dob-rlc-pc", pc_orders=(2.0,), pc_map_bins=0,
                           pc_schedule_ridge=1e-9, pc_schedule_forgetting=1.0, **kw)
    return design_controller(s).program()


def _revolution(pf, pi, s, torque, weights):
    """End a revolution of mean torque ``torque`` (speed feature 0), updated to ``weights``."""
    w = off_weights(pi)
    s[w:w + 2] = weights
    s[S_ACC_LEN] = 2 * math.pi
    s[S_ACC_V] = 0.0
    s[S_ACC_R] = torque * 2 * math.pi
    schedule_update(pf, pi, s, 10.0)


def test_first_revolution_stores_the_target_and_anchors_the_features():
    p = _program(pc_schedule_speed_rps=0.0)
    pf, pi, s = p.floats, p.ints, p.state0.copy()
    _revolution(pf, pi, s, 5.0, [1.0, 2.0])
    t = off_sched_targets(pi)
    assert s[t:t + 2].tolist() == [1.0, 2.0]
    assert s[S_ANCHOR_X] == 5.0 / pf[P_SCHED_TORQUE]
    assert s[S_SCHED_HAVE] == 1.0


def test_torque_slopes_are_the_weights_change_over_the_torque_feature_change():
    p = _program(pc_schedule_speed_rps=0.0)
    pf, pi, s = p.floats, p.ints, p.state0.copy()
    _revolution(pf, pi, s, 0.0, [1.0, 2.0])
    _revolution(pf, pi, s, 10.0, [1.5, 1.0])  # the weights of one torque unit more
    sx = off_sched_torque_slopes(pi)
    assert np.allclose(s[sx:sx + 2], [0.5, -1.0], rtol=1e-6)
    sv = off_sched_speed_slopes(pi)
    assert s[sv:sv + 2].tolist() == [0.0, 0.0]  # no speed feature, no speed slope
    dv, dx = schedule_deviation(pf, s, 20.0)
    assert dx == 1.0 and dv == 0.0


def test_the_controller_learns_torque_slopes_when_the_torque_changes():
    prog = _program(pc_schedule_speed_rps=10.0)
    ctrl = Controller(prog)
    dt = prog.dt
    w = 2 * math.pi * 10.0
    for k in range(int(0.8 / dt)):
        q = w * k * dt
        torque = 10.0 * math.floor(q / (2 * math.pi))  # a new torque every revolution
        ctrl.step(torque, torque + 0.3 * (1 + torque / 20) * math.cos(2 * q), q)
    s = ctrl.learned_state()
    pi = prog.ints
    assert s[S_SCHED_HAVE] == 1.0
    sx = off_sched_torque_slopes(pi)
    assert np.any(np.abs(s[sx:sx + 2]) > 1e-3)
