"""The compiled controller kernel's revolution logic: complete revolutions only, both ways."""

import math

import numpy as np
import pytest

from hdtorque.analysis import revolution_bounds
from hdtorque.controllers import ControllerSettings, design_controller, registry
from hdtorque.controllers.kernels import has_extras
from hdtorque.controllers.layout import I_STORE
from hdtorque.plant import Harmonic, LinearPlant
from hdtorque.sim import simulate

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


@pytest.mark.parametrize("speed", [11.4, -11.4])
def test_revolution_stop_counts_complete_revolutions_both_ways(speed):
    plant = LinearPlant(speed_rps=speed, harmonics=(Harmonic(order=2, amplitude=0.3),))
    res = simulate(plant, design_controller(ControllerSettings(name="dob-rlc")), revolutions=5)
    assert len(revolution_bounds(res.q_m)) == 5


def test_multi_cell_jump_sets_the_right_entry_boundary():
    two_pi = 2 * math.pi
    # up through cells 0, 1, a jump back down from cell 2 to cell 0, then up again
    q = two_pi * np.array([0.1, 0.5, 1.2, 2.1, 0.5, 1.5, 2.5, 3.5])
    bounds = revolution_bounds(q)
    # complete: cell 1 (entered at 1, left at 2); after the jump, cell 0 is entered from its
    # upper boundary 1 and left through 1 again: no revolution; then cells 1 and 2
    assert bounds == [(2, 3), (5, 6), (6, 7)]


@pytest.mark.parametrize("name", registry.names())
def test_only_the_papers_learner_runs_without_the_extra_stages(name):
    """``extras`` None (the pruned specialization) only for Fourier weights updated per
    revolution without map, schedule, per-direction weights or online estimate."""
    program = design_controller(ControllerSettings(name=name)).program()
    learns = program.ints[I_STORE] != 0
    assert (learns and not has_extras(program.ints)) == (name == "dob-rlc")
    online = design_controller(ControllerSettings(name="dob-rlc-pc", pc_online_gain=True))
    assert has_extras(online.program().ints)
