"""The speed map of learned weights (``dob-rlc-pc``): store, lookup, reversal, and in the loop."""

import math

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.controllers.layout import (
    P_MAP_LO,
    S_MAP_SIGN,
    off_map_flags,
    off_map_weights,
    off_weights,
)
from hdtorque.controllers.map_kernel import map_bin_width, map_lookup, map_store


def _program(bins=4):
    s = ControllerSettings(name="dob-rlc-pc", pc_orders=(2.0,), pc_map_bins=bins,
                           pc_speed_min_rps=1.0, pc_speed_max_rps=5.0, pc_speed_points=4,
                           pc_schedule_forgetting=0.0)
    return design_controller(s).program()


def _centre(pf, pi, b):
    return pf[P_MAP_LO] + (b + 0.5) * map_bin_width(pf, pi)


def test_store_fills_both_neighbouring_empty_bins_with_the_weights():
    p = _program()
    pf, pi, s = p.floats, p.ints, p.state0.copy()
    w = off_weights(pi)
    s[w:w + 2] = [1.0, -2.0]
    map_store(pf, pi, s, _centre(pf, pi, 1), w)
    flags = s[off_map_flags(pi):off_map_flags(pi) + 4]
    assert flags.tolist() == [0.0, 1.0, 1.0, 0.0]  # bins 1 and 2 around the speed
    mw = off_map_weights(pi)
    assert s[mw + 2:mw + 6].tolist() == [1.0, -2.0, 1.0, -2.0]
    assert s[S_MAP_SIGN] == 1.0


def test_store_averages_into_a_filled_bin_by_its_interpolation_weight():
    p = _program()
    pf, pi, s = p.floats, p.ints, p.state0.copy()
    w = off_weights(pi)
    mw = off_map_weights(pi)
    s[w:w + 2] = [1.0, 0.0]
    map_store(pf, pi, s, _centre(pf, pi, 1), w)  # bins 1 and 2 hold 1
    s[w:w + 2] = [3.0, 0.0]
    quarter = _centre(pf, pi, 1) + 0.25 * map_bin_width(pf, pi)
    map_store(pf, pi, s, quarter, w)
    assert s[mw + 2] == pytest.approx(1.0 + 0.75 * (3.0 - 1.0), rel=1e-14)  # bin 1 by 3/4
    assert s[mw + 4] == pytest.approx(1.0 + 0.25 * (3.0 - 1.0), rel=1e-14)  # bin 2 by 1/4


def test_lookup_interpolates_between_learned_bins_and_refuses_elsewhere():
    p = _program()
    pf, pi, s = p.floats, p.ints, p.state0.copy()
    w = off_weights(pi)
    s[w:w + 2] = [1.0, 2.0]
    map_store(pf, pi, s, _centre(pf, pi, 1), w)
    s[w:w + 2] = [3.0, 4.0]
    map_store(pf, pi, s, _centre(pf, pi, 2), w)
    s[w:w + 2] = 0.0
    mid = 0.5 * (_centre(pf, pi, 1) + _centre(pf, pi, 2))
    assert map_lookup(pf, pi, s, mid, w)
    assert np.allclose(s[w:w + 2], [2.0, 3.0])
    assert not map_lookup(pf, pi, s, _centre(pf, pi, 3) + 1.0, w)  # nothing learned above
    assert not map_lookup(pf, pi, s, -mid, w)                      # the other direction


def test_across_a_gap_the_lookup_interpolates_the_weights_over_the_speed_squared():
    """Between learned bins more than one empty bin apart the map gives w(v) = v^2 x the
    linear interpolation of w / c^2 (c the bins' centres): the clamped drive's feedforward
    against a kinematic error of fixed angle grows with the speed squared."""
    p = _program(bins=8)
    pf, pi, s = p.floats, p.ints, p.state0.copy()
    w, mw, mf = off_weights(pi), off_map_weights(pi), off_map_flags(pi)
    s[S_MAP_SIGN] = 1.0
    for b, wb in ((2, [1.0, 2.0]), (5, [9.0, -4.0])):  # bins 2 and 5 learned, 3-4 empty
        s[mw + 2 * b:mw + 2 * b + 2] = wb
        s[mf + b] = 1.0
    c2, c5 = _centre(pf, pi, 2), _centre(pf, pi, 5)
    v = 0.75 * c2 + 0.25 * c5
    assert map_lookup(pf, pi, s, v, w)
    expect = v ** 2 * (0.75 * np.array([1.0, 2.0]) / c2 ** 2
                       + 0.25 * np.array([9.0, -4.0]) / c5 ** 2)
    assert np.allclose(s[w:w + 2], expect, rtol=1e-12)
    s[mf + 4] = 1.0  # a learned bin next to bin 5: the plain linear interpolation there
    s[mw + 8:mw + 10] = [5.0, 0.0]
    v = 0.5 * (_centre(pf, pi, 4) + c5)
    assert map_lookup(pf, pi, s, v, w)
    assert np.allclose(s[w:w + 2], [7.0, -2.0], rtol=1e-12)
    assert not map_lookup(pf, pi, s, _centre(pf, pi, 6) + 1.0, w)  # nothing above bin 5


def test_a_reversal_clears_the_map():
    p = _program()
    pf, pi, s = p.floats, p.ints, p.state0.copy()
    w = off_weights(pi)
    s[w:w + 2] = [1.0, 2.0]
    map_store(pf, pi, s, _centre(pf, pi, 1), w)
    map_store(pf, pi, s, -_centre(pf, pi, 3), w)
    flags = s[off_map_flags(pi):off_map_flags(pi) + 4]
    assert flags.tolist() == [0.0, 0.0, 1.0, 1.0]  # bins 1 and 2 forgotten, 2 and 3 stored
    assert s[S_MAP_SIGN] == -1.0


def test_the_controller_stores_its_weights_in_the_map_each_revolution():
    prog = _program(bins=8)
    from hdtorque.controllers import Controller

    ctrl = Controller(prog)
    dt = prog.dt
    w = 2 * math.pi * 2.0
    for k in range(int(2.2 / dt)):
        q = w * k * dt
        ctrl.step(0.0, 0.3 * math.cos(2 * q), q)
    s = ctrl.learned_state()
    pi = prog.ints
    assert ctrl.revolutions_learned >= 3
    flags = s[off_map_flags(pi):off_map_flags(pi) + 8]
    assert flags.sum() >= 1.0
    b = int(np.argmax(flags))
    stored = s[off_map_weights(pi) + 2 * b:off_map_weights(pi) + 2 * b + 2]
    assert np.all(stored != 0.0)
    assert np.allclose(stored, s[off_weights(pi):off_weights(pi) + 2], rtol=0.5)


def _jump_run(prog, phases):
    """Step a controller through phases of (speed rev/s, revolutions); y = 0.3 cos(2 q).
    Returns the state after every sample and the phase boundaries (sample indices)."""
    from hdtorque.controllers import Controller

    ctrl = Controller(prog)
    dt = prog.dt
    q, states, bounds = 0.0, [], []
    for speed, revs in phases:
        bounds.append(len(states))
        for _ in range(int(round(revs / speed / dt))):
            ctrl.step(0.0, 0.3 * (1.0 + 0.2 * speed) * math.cos(2 * q), q)
            states.append(ctrl.learned_state())
            q -= 2 * math.pi * speed * dt
    return np.array(states), bounds


def test_back_at_a_learned_speed_the_map_is_read_from_the_first_sample_after_the_jump():
    from hdtorque.controllers.layout import S_MAP_JUMP, S_MAP_SPEED, S_SPEED_EST

    prog = _program(bins=8)  # bins 0.5 rps wide over 1-5 rps
    pf, pi = prog.floats, prog.ints
    st, (_, at_b, back) = _jump_run(prog, [(2.0, 4.0), (4.0, 4.0), (2.0, 2.0)])
    w = off_weights(pi)
    flags = st[-1, off_map_flags(pi):off_map_flags(pi) + 8]
    # 2 rps sits between bins 1 and 2, 4 rps between 5 and 6; the revolutions across the jumps
    # ran at no steady speed and stored nothing in between
    assert flags.tolist() == [0, 1, 1, 0, 0, 1, 1, 0]
    # nothing learned at 4 rps: going up the jump is marked, the map not read
    assert np.any(st[at_b:back, S_MAP_JUMP] == 1.0) and not np.any(st[:back, S_MAP_JUMP] == 2.0)
    k = back + int(np.argmax(st[back:, S_MAP_JUMP] == 2.0))
    assert st[k, S_MAP_JUMP] == 2.0 and st[k - 1, S_MAP_JUMP] < 2.0
    # the weights of sample k + 1 on are the map's at the speed estimate of sample k
    expect = st[k - 1].copy()
    assert map_lookup(pf, pi, expect, st[k, S_SPEED_EST], w)
    assert np.allclose(st[k, w:w + 2], expect[w:w + 2], rtol=1e-12)
    assert st[k, S_MAP_SPEED] == pytest.approx(abs(st[k, S_SPEED_EST]))
    # the first read is across the gap between the learned bins (2.25-3.75 rps), at once
    assert 2 * math.pi * 2.25 < abs(st[k, S_SPEED_EST]) < 2 * math.pi * 3.75
    assert k - back < 20
    # that revolution updates nothing: at its end the weights are read again, no K theta added
    end = k + int(np.argmax(st[k:, S_MAP_JUMP] != 2.0))
    again = st[end - 1].copy()
    assert map_lookup(pf, pi, again, st[end, S_SPEED_EST], w)
    assert np.allclose(st[end, w:w + 2], again[w:w + 2], rtol=1e-12)
