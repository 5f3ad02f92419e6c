"""The supervisor's rules on one unit, called directly (issue 12, item 3).

The far rule: an error that grew beyond ``P_SUP_FAR`` (3) times the rms of
the first update's errors over every unit trips at once; below it, three
growing revolutions are needed. The reference is taken again at another speed.
A reset restarts dob-rlc-pc's schedule fit.
"""

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller, layout
from hdtorque.controllers.supervisor_kernel import ACTION_HALVE, ACTION_RESET, supervise


@pytest.fixture(scope="module")
def program():
    return design_controller(ControllerSettings(name="dob-rlc-pc")).program()


def _run(program, errors, total0=1.0, far=None, speeds=None):
    """supervise() of unit 0 over ``errors`` (the first with ``total0``) at the revolutions'
    mean ``speeds`` (rad/s; default 10 rev/s throughout); returns the actions and the state."""
    pf = program.floats.copy()
    if far is not None:
        pf[layout.P_SUP_FAR] = far
    s = program.state0.copy()
    actions = []
    for i, e in enumerate(errors):
        s[layout.S_LAST_SPEED] = 20.0 * np.pi if speeds is None else speeds[i]
        actions.append(supervise(pf, program.ints, s, 0, e, False, False,
                                 total0 if i == 0 else e, 1))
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


def test_the_reference_is_taken_again_at_another_speed(program):
    """A step from 10 to 30 rev/s brings another disturbance (speed-steps tripped converging
    learners on it): the first update there is the new reference; within 10 % it is kept."""
    ten, thirty = 20.0 * np.pi, 60.0 * np.pi
    actions, s = _run(program, [1.0, 3.5], speeds=[ten, thirty])
    assert actions == [0.0, 0.0]
    assert s[layout.S_SUP_REF] == 3.5 and s[layout.S_SUP_REF_SPEED] == thirty
    actions, s = _run(program, [1.0, 3.5], speeds=[ten, 1.09 * ten])
    assert actions == [0.0, ACTION_HALVE] and s[layout.S_SUP_REF] == 1.0
    # a learner that then runs away at the new speed still trips at once
    actions, _ = _run(program, [1.0, 3.5, 11.0], speeds=[ten, thirty, thirty])
    assert actions == [0.0, 0.0, ACTION_HALVE]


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
    s[layout.S_LAST_SPEED] = 20.0 * np.pi
    out = [supervise(pf, pi, s, 0, e, False, False, 1.0 if i == 0 else e, 1)
           for i, e in enumerate([1.0, 3.5, 4.0])]
    assert out == [0.0, ACTION_HALVE, ACTION_RESET]
    assert np.all(s[so:so + n] == 0.0)
    assert s[layout.S_SCHED_HAVE] == 0.0 and s[layout.S_R11] == 0.0
    w = layout.off_weights(pi)
    assert s[w] == 0.0 and s[w + 1] == 0.0
