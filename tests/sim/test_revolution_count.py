"""Revolution records consistent with the motion, for a pendulum that turns back (issue 13)."""

import math

import numpy as np
import pytest

from hdtorque.analysis.orders import revolution_metrics
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.plant.physical import PhysicalActuator
from hdtorque.sim.reference import Reference
from hdtorque.sim.run import simulate

ASKED = 20


@pytest.fixture(scope="module")
def swing():
    """No torque held (r = 0): the pendulum, started at its lowest point at 20 rev/s of the
    motor, swings about it (+-0.37 rad of the load, +-5.8 motor revolutions), so the motor
    turns back every ~0.9 s; asked for 20 complete revolutions, a run must turn back twice."""
    act = PhysicalActuator(initial_speed_rps=-20.0, q0=math.pi * 100.0)
    imc = design_controller(ControllerSettings(name="imc"))
    return simulate(act, imc, Reference(), revolutions=ASKED)


def test_the_setup_really_turns_back(swing):
    assert np.any(swing.speed > 1.0) and np.any(swing.speed < -1.0)
    assert np.count_nonzero(np.diff(np.sign(swing.speed[np.abs(swing.speed) > 1.0]))) >= 2


def test_a_pendulum_that_turns_back_gives_as_many_records_as_asked(swing):
    recs = swing.revolutions
    assert len(recs) == ASKED
    assert recs[-1].stop == len(swing.t) - 1              # the run ends with the last record
    assert swing.sim_time_s == pytest.approx(swing.t[-1] + swing.dt, abs=1e-12)
    assert swing.samples == len(swing.t)


def test_each_record_is_one_completed_revolution_of_the_trace(swing):
    recs = swing.revolutions
    q, t = swing.q_m, swing.t
    for a, b in zip(recs, recs[1:], strict=False):
        assert b.start >= a.stop                          # no overlap, in time order
    step = np.max(np.abs(np.diff(q)))
    for r in recs:
        assert abs(abs(q[r.stop] - q[r.start]) - 2 * math.pi) <= 2 * step
        assert r.mean_speed_rps == pytest.approx(
            abs(q[r.stop] - q[r.start]) / (2 * math.pi) / (t[r.stop] - t[r.start]), rel=1e-9)
    # the records computed as the run went are those of the recorded trace
    trace = revolution_metrics(t, q, swing.e)
    assert [(r.start, r.stop) for r in trace] == [(r.start, r.stop) for r in recs]
    for x, y in zip(trace, recs, strict=True):
        assert x.order_amplitude_nm[2] == pytest.approx(y.order_amplitude_nm[2], rel=1e-6,
                                                        abs=1e-9)
    # revolutions in both directions
    signs = {np.sign(q[r.stop] - q[r.start]) for r in recs}
    assert signs == {-1.0, 1.0}


def test_the_run_without_a_trace_has_the_same_records(swing):
    act = PhysicalActuator(initial_speed_rps=-20.0, q0=math.pi * 100.0)
    imc = design_controller(ControllerSettings(name="imc"))
    res = simulate(act, imc, Reference(), revolutions=ASKED, trace=False)
    assert res.samples == swing.samples
    assert [(r.start, r.stop, r.mean_speed_rps) for r in res.revolutions] == \
        [(r.start, r.stop, r.mean_speed_rps) for r in swing.revolutions]
