"""The dynamometer's speed steps: the schedule in samples and the load speed it imposes."""

import math

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.errors import ParameterError
from hdtorque.plant.physical import PhysicalActuator
from hdtorque.plant.speed_steps import SpeedSteps
from hdtorque.sim.reference import Reference
from hdtorque.sim.run import simulate

DT = 1.024e-4


def test_schedule_ramps_with_constant_acceleration_and_counts_the_ramp_in_the_step():
    st = SpeedSteps(speeds_rps=(-10.0, -30.0, -10.0), revolutions=20, ramp_s=0.2)
    sch = st.schedule(DT, 100.0)
    n_ramp = round(0.2 / DT)
    assert sch.ramp_end.tolist() == [0, sch.step_end[0] + n_ramp, sch.step_end[1] + n_ramp]
    # step 0: 20 revolutions at 10 rps; step 1: 4 in the ramp, 16 at 30 rps
    assert sch.step_end[0] == round(2.0 / DT)
    assert (sch.step_end[1] - sch.ramp_end[1]) * DT == pytest.approx(16 / 30, abs=DT)
    acc = sch.segments[:, 1]
    assert acc[1] == pytest.approx(2 * math.pi * -20 / 100 / (n_ramp * DT))
    assert acc[0] == acc[2] == acc[4] == 0.0 and acc[3] == pytest.approx(-acc[1])
    assert sch.step_of(0) == 0 and sch.step_of(sch.step_end[0]) == 1
    assert sch.step_of(10**9) == 2


@pytest.mark.parametrize("kw, match", [
    ({"speeds_rps": ()}, "non-empty"),
    ({"speeds_rps": (10.0, -30.0)}, "one sign"),
    ({"speeds_rps": (10.0, 0.0)}, "non-zero"),
    ({"speeds_rps": (10.0, math.nan)}, "finite"),
    ({"speeds_rps": (10.0,), "revolutions": 0}, "integer >= 1"),
    ({"speeds_rps": (10.0,), "ramp_s": 0.0}, "ramp_s must be > 0"),
    ({"speeds_rps": (10.0, 50.0), "revolutions": 5}, "not fewer than the step's 5 revolutions"),
])
def test_bad_steps_are_refused(kw, match):
    with pytest.raises(ParameterError, match=match):
        SpeedSteps(**{"revolutions": 20, **kw})


def test_the_actuator_needs_the_dynamometer_and_the_first_speed():
    st = SpeedSteps(speeds_rps=(-10.0, -30.0), revolutions=20)
    with pytest.raises(ParameterError, match="constant-speed"):
        PhysicalActuator(initial_speed_rps=-10.0, load="pendulum", speed_steps=st)
    with pytest.raises(ParameterError, match="first step's speed"):
        PhysicalActuator(initial_speed_rps=-11.4, load="constant-speed", speed_steps=st)


def test_the_load_follows_the_steps_and_the_run_is_the_sum_of_the_steps():
    st = SpeedSteps(speeds_rps=(-10.0, -20.0, -5.0), revolutions=6, ramp_s=0.05)
    act = PhysicalActuator(initial_speed_rps=-10.0, load="constant-speed", speed_steps=st)
    design = design_controller(ControllerSettings(name="imc"))
    res = simulate(act, design, Reference(), revolutions=st.total_revolutions)
    assert len(res.revolutions) == 18 and not res.diverged
    sch = st.schedule(design.dt, 100.0)
    w = res.load_speed * 100 / (2 * math.pi)  # motor rev/s
    for i, v in enumerate(st.speeds_rps):
        hold = slice(sch.ramp_end[i] + 1, min(sch.step_end[i], w.size))
        assert np.allclose(w[hold], v, rtol=1e-9)
    ramp = w[sch.ramp_start[1]:sch.ramp_end[1] + 1]
    assert np.all(np.diff(ramp) < 0) and ramp[0] == pytest.approx(-10.0)
    speeds = [m.mean_speed_rps for m in res.revolutions]
    assert speeds[2] == pytest.approx(10.0, rel=5e-3) and speeds[10] == pytest.approx(20.0,
                                                                                     rel=5e-3)
    assert speeds[17] == pytest.approx(5.0, rel=5e-3)


def test_the_s_curve_ramp_stays_in_its_samples_without_an_acceleration_step():
    """``smooth``: the acceleration rises from about 0 to twice its mean and back inside the
    ramp's samples (no step at either end, as the linear ramp's), the speed reaches the next
    step at the ramp's end and the ramp turns the same revolutions as the linear one."""
    st = SpeedSteps(speeds_rps=(-10.0, -20.0), revolutions=6, ramp_s=0.05, smooth=True)
    act = PhysicalActuator(initial_speed_rps=-10.0, load="constant-speed", speed_steps=st)
    design = design_controller(ControllerSettings(name="imc"))
    res = simulate(act, design, Reference(), revolutions=st.total_revolutions)
    sch = st.schedule(design.dt, 100.0)
    a, b = int(sch.ramp_start[1]), int(sch.ramp_end[1])
    w = res.load_speed * 100 / (2 * math.pi)  # motor rev/s
    acc = np.diff(w) / design.dt
    mean = (w[b] - w[a]) / ((b - a) * design.dt)
    assert w[a] == pytest.approx(-10.0) and w[b] == pytest.approx(-20.0)
    assert np.allclose(w[b:sch.step_end[1]], -20.0, rtol=1e-9)
    assert np.all(acc[a - 5:a] == 0.0) and np.all(acc[b:b + 5] == 0.0)
    assert abs(acc[a]) < 1e-3 * abs(mean) and abs(acc[b - 1]) < 1e-3 * abs(mean)
    assert np.max(np.abs(np.diff(acc[a - 1:b + 1]))) < 0.02 * abs(mean)  # no step anywhere
    assert np.max(np.abs(acc[a:b])) == pytest.approx(2 * abs(mean), rel=1e-3)
    turned = 0.5 * np.sum(w[a:b] + w[a + 1:b + 1]) * design.dt
    assert turned == pytest.approx(-0.5 * (10.0 + 20.0) * (b - a) * design.dt, rel=1e-9)
