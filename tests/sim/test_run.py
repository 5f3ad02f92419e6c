"""simulate(): per-revolution metrics as the run goes, traces on demand, sized buffers."""

import dataclasses
import importlib

import numpy as np
import pytest

from hdtorque.analysis.orders import revolution_metrics
from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.errors import DataError, ParameterError, SimulationTimeout
from hdtorque.plant import PhysicalActuator
from hdtorque.plant.physical import ActuatorParams
from hdtorque.sim import Reference, simulate
from hdtorque.sim.open_loop import ActuatorBench


@pytest.fixture(scope="module")
def dob_rlc():
    return design_controller(ControllerSettings(name="dob-rlc"))


@pytest.fixture(scope="module")
def traced(dob_rlc):
    return simulate(PhysicalActuator(), dob_rlc, Reference.quasi_constant(), revolutions=5)


def test_online_revolution_metrics_equal_those_of_the_trace(traced):
    ref = revolution_metrics(traced.t, traced.q_m, traced.e)
    got = traced.revolutions
    assert len(got) == len(ref) == 5
    for a, b in zip(got, ref, strict=True):
        assert (a.index, a.start, a.stop) == (b.index, b.start, b.stop)
        assert a.mean_speed_rps == pytest.approx(b.mean_speed_rps, rel=1e-12)
        assert a.rms_error_nm == pytest.approx(b.rms_error_nm, rel=1e-12)
        for m in range(1, 7):
            assert a.order_amplitude_nm[m] == pytest.approx(b.order_amplitude_nm[m], rel=1e-9,
                                                            abs=1e-13)


def test_a_run_without_trace_keeps_metrics_and_weights(dob_rlc, traced):
    bare = simulate(PhysicalActuator(), dob_rlc, Reference.quasi_constant(), revolutions=5,
                    trace=False)
    assert not bare.has_trace and traced.has_trace
    assert bare.t is None and bare.e is None
    assert bare.samples == traced.samples == traced.t.size
    assert bare.revolutions == traced.revolutions
    assert np.array_equal(bare.weights, traced.weights)
    assert bare.weights.shape[0] == 5
    assert bare.sim_time_s == traced.sim_time_s
    with pytest.raises(DataError, match="trace"):
        bare.to_dict(signals=True)


def test_a_trace_buffer_too_short_grows_and_gives_the_same_run(dob_rlc, monkeypatch):
    act = PhysicalActuator()
    ref = Reference.variable_speed(act.params.gear_ratio)
    stop = dict(variable_speed_stop=(abs(act.initial_speed), -10 * np.pi), max_revolutions=6)
    whole = simulate(act, dob_rlc, ref, **stop)
    monkeypatch.setattr(importlib.import_module("hdtorque.sim.run"), "_TRACE_CHUNK", 700)
    grown = simulate(act, dob_rlc, ref, **stop)
    assert whole.samples > 4 * 700
    assert np.array_equal(whole.y, grown.y)
    assert grown.revolutions == whole.revolutions


def test_bench_driven_by_step_equals_the_simulator_bit_for_bit(dob_rlc):
    params = dataclasses.replace(ActuatorParams(), delay_samples=1, seed=11)
    act = PhysicalActuator(params, load="constant-speed")
    ref = Reference(const=5.0, gear_ratio=params.gear_ratio)
    res = simulate(act, dob_rlc, ref, duration=0.2)
    ctrl = dob_rlc.controller()
    bench = ActuatorBench(act, ctrl.dt)
    ys, us = [], []
    for _ in range(res.samples):
        y, q = bench.read()
        u = ctrl.step(5.0, y, q)
        bench.apply(u)
        ys.append(y)
        us.append(u)
    assert np.array_equal(ys, res.y)
    assert np.std(ys) > 0.005  # noise and ripple were there to be matched


def test_a_run_in_chunks_with_a_time_limit_equals_one_run(dob_rlc, traced, monkeypatch):
    run_module = importlib.import_module("hdtorque.sim.run")
    monkeypatch.setattr(run_module, "_FIRST_TIMED_CHUNK", 333)
    monkeypatch.setattr(run_module, "_MAX_TIMED_CHUNK", 333)
    chunked = simulate(PhysicalActuator(), dob_rlc, Reference.quasi_constant(), revolutions=5,
                       time_limit_s=1e6)
    assert traced.samples > 10 * 333
    assert np.array_equal(chunked.y, traced.y)  # the sensor noise goes on across the chunks
    assert np.array_equal(chunked.weights, traced.weights)
    assert chunked.revolutions == traced.revolutions
    assert chunked.samples == traced.samples


def test_a_slow_run_shorter_than_a_chunk_of_the_default_still_stops():
    # RK4 at 64 sub-steps: about 15 us per sample, so 12 revolutions (9544 samples) take
    # about 0.14 s, in what used to be one chunk of 32768 samples that no clock read
    design = design_controller(ControllerSettings(name="imc"))
    slow = PhysicalActuator(ActuatorParams(integrator="rk4", substeps=64))
    simulate(slow, design, Reference.quasi_constant(), revolutions=1, trace=False)  # compile
    with pytest.raises(SimulationTimeout, match=r"time_limit_s = 0\.01 s reached at sample"):
        simulate(slow, design, Reference.quasi_constant(), revolutions=12, trace=False,
                 time_limit_s=0.01)


def test_the_chunks_follow_the_pace():
    run_module = importlib.import_module("hdtorque.sim.run")
    first, top = run_module._FIRST_TIMED_CHUNK, run_module._MAX_TIMED_CHUNK
    assert run_module._next_chunk(0.001, 1024) == int(1024 * run_module._TIMED_CHUNK_S / 0.001)
    assert run_module._next_chunk(1.0, 1024) == first  # slower than 10 ms: never below the first
    assert run_module._next_chunk(1e-9, 1024) == top
    assert run_module._next_chunk(0.0, 0) == first


def test_a_run_longer_than_its_time_limit_stops():
    design = design_controller(ControllerSettings(name="imc"))
    with pytest.raises(SimulationTimeout, match=r"time_limit_s = 0\.2 s reached at sample"):
        simulate(PhysicalActuator(), design, Reference.quasi_constant(), revolutions=1e5,
                 trace=False, time_limit_s=0.2)
    with pytest.raises(ParameterError, match="time_limit_s must be > 0 s, got 0"):
        simulate(PhysicalActuator(), design, revolutions=1, time_limit_s=0)


def test_runs_that_share_the_lent_trace_buffer_keep_their_own_signals(dob_rlc, traced):
    y, u = traced.y.copy(), traced.u.copy()
    # the next runs are lent the same scratch (tests/test_memory.py): a shorter one first
    short = simulate(PhysicalActuator(), dob_rlc, Reference(const=3.0), duration=0.6)
    again = simulate(PhysicalActuator(), dob_rlc, Reference.quasi_constant(), revolutions=5)
    assert np.array_equal(traced.y, y) and np.array_equal(traced.u, u)
    assert np.array_equal(again.y, traced.y) and again.revolutions == traced.revolutions
    assert short.y.size == short.samples and not np.shares_memory(short.y, again.y)
