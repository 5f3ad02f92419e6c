"""The supervisor's rules on one unit, called directly (issue 12, item 3).

The far rule: an error that grew beyond ``P_SUP_FAR`` (3) times the rms of
the first update's errors over every unit trips at once; below it, three
growing revolutions are needed. A reset restarts dob-rlc-pc's schedule fit.
"""

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller, layout
from hdtorque.controllers.supervisor_kernel import ACTION_HALVE, ACTION_RESET, supervise


@pytest.fixture(scope="module")
def program():
    return design_controller(ControllerSettings(name="dob-rlc-pc")).program()


def _run(program, errors, total0=1.0, far=None):
    """supervise() of unit 0 over ``errors`` (the first with ``total0``); returns the actions
    and the state."""
    pf = program.floats.copy()
    if far is not None:
        pf[layout.P_SUP_FAR] = far
    s = program.state0.copy()
    actions = []
    for i, e in enumerate(errors):
        actions.append(supervise(pf, program.ints, s, 0, e, False, False,
                                 total0 if i == 0 else e))
        s[layout.S_NUPD] += 1.0
    return actions, s


def test_reference_is_the_first_updates_total(program):
    _, s = _run(program, [0.9], total0=1.25)
    assert s[layout.S_SUP_REF] == 1.25


def test_an_error_that_grew_beyond_three_times_the_reference_trips_at_once(program):
    assert program.floats[layout.P_SUP_FAR] == 3.0
    floor = program.floats[layout.P_SUP_FLOOR]
    assert floor < 1.0  # the errors below are above the floor
    actions, _ = _run(program, [1.0, 3.5])
    assert actions == [0.0, ACTION_HALVE]
    # the same growth below 3x: one bad revolution of three
    actions, _ = _run(program, [1.0, 2.9])
    assert actions == [0.0, 0.0]
    # above 3x but shrinking: no trip (a halved learner's transient may decay)
    actions, _ = _run(program, [1.0, 5.0, 4.0])
    assert actions == [0.0, ACTION_HALVE, 0.0]
    # off
    actions, _ = _run(program, [1.0, 3.5], far=0.0)
    assert actions == [0.0, 0.0]


def test_a_second_far_trip_resets_and_restarts_the_schedule(program):
    pi = program.ints
    assert pi[layout.I_SCHED]
    pf = program.floats
    s = program.state0.copy()
    so = layout.off_sched_speed_slopes(pi)
    n = layout.off_sched_torque_cross(pi) + layout.len_sched_torque_cross(pi) - so
    s[so:so + n] = 0.3
    s[layout.S_SCHED_HAVE] = 1.0
    s[layout.S_R11] = 2.0
    out = [supervise(pf, pi, s, 0, e, False, False, 1.0 if i == 0 else e)
           for i, e in enumerate([1.0, 3.5, 4.0])]
    assert out == [0.0, ACTION_HALVE, ACTION_RESET]
    assert np.all(s[so:so + n] == 0.0)
    assert s[layout.S_SCHED_HAVE] == 0.0 and s[layout.S_R11] == 0.0
    w = layout.off_weights(pi)
    assert s[w] == 0.0 and s[w + 1] == 0.0
