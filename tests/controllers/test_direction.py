"""The turn of dob-rlc-pc's per-direction weights: a ringing motor is not a reversal."""

import math

import numpy as np

from hdtorque.controllers import ControllerSettings, design_controller, kernels, layout


def _run(ctrl, q):
    for qk in q:  # (a y that changes: a bit-identical one is a stuck sensor)
        ctrl.step(10.0, 10.0 + 0.01 * math.sin(2.0 * qk), float(qk))
    assert ctrl.status()["invalid_samples"] == 0
    return float(ctrl.learned_state()[layout.S_TABLE_DIR])


def test_ringing_is_no_turn_and_a_reversal_is():
    """At 12 rev/s with a 40 Hz ringing of 1.4x the speed the motor travels back 0.12 rad per
    cycle (more than DIRW_TURN_RAD) while its low-passed speed keeps its sign: the weights
    keep their direction (|S_TABLE_DIR| 1); a reversal then exchanges them (2)."""
    design = design_controller(ControllerSettings(name="dob-rlc-pc"))
    dt = design.dt
    v = 2 * math.pi * 12.0
    w = 2 * math.pi * 40.0
    t = np.arange(int(round(2.0 / dt))) * dt
    q = -v * t + 1.4 * v / w * np.sin(w * t)
    back, most = 0.0, 0.0  # the angle travelled back, as the kernel counts it
    for dq in np.diff(q):
        back = max(back + dq, 0.0)
        most = max(most, back)
    assert kernels.DIRW_TURN_RAD < most < kernels.DIRW_TURN_LONG_RAD
    ctrl = design.controller()
    assert _run(ctrl, q) == -1.0
    back = q[-1] + v * t[:int(round(0.5 / dt))]  # the other way round
    assert _run(ctrl, back) == 2.0
