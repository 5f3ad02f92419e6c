"""Plant programs: one signature for both plants, one sensor / D-A kernel."""

import dataclasses

import numpy as np
import pytest

from hdtorque.controllers.kernels import FASTMATH as CONTROLLER_FASTMATH
from hdtorque.plant import Harmonic, LinearPlant, PhysicalActuator
from hdtorque.plant.kernel import FASTMATH, dac_write, quantize, sensor_read, sensor_seed
from hdtorque.plant.layout import IO_KIND, N_XS, PLANT_LINEAR, PLANT_PHYSICAL, X_HELD
from hdtorque.plant.physical import ActuatorParams
from hdtorque.plant.program import PlantProgram, sensor_array
from hdtorque.sim.open_loop import ActuatorBench, open_loop_response

DT = 1.024e-4


def test_both_plants_build_the_same_program_type():
    lin = LinearPlant(harmonics=(Harmonic(order=2, amplitude=1.0),)).program(DT)
    phy = PhysicalActuator().program(DT)
    for p, kind in ((lin, PLANT_LINEAR), (phy, PLANT_PHYSICAL)):
        assert isinstance(p, PlantProgram)
        assert p.io[IO_KIND] == kind
        arrays = p.arrays()
        assert len(arrays) == 10
        assert arrays[8].shape == (N_XS,)
    # same array types and ranks: one compiled specialization serves both
    ta = [(a.dtype, a.ndim) for a in lin.arrays()]
    tb = [(a.dtype, a.ndim) for a in phy.arrays()]
    assert ta == tb


def test_plant_kernels_use_the_controllers_fast_math_flags():
    assert FASTMATH == CONTROLLER_FASTMATH


def test_quantize_rounds_to_the_lsb_and_saturates():
    lsb = 2 * 60.0 / 2**12
    assert quantize(0.4 * lsb, 12, 60.0) == 0.0
    assert quantize(0.6 * lsb, 12, 60.0) == lsb
    assert quantize(1e3, 12, 60.0) == 60.0 - lsb
    assert quantize(-1e3, 12, 60.0) == -60.0
    assert quantize(0.123, 0, 60.0) == 0.123


def test_dac_delay_holds_the_previous_command():
    x = np.zeros(N_XS)
    io = sensor_array(PLANT_PHYSICAL, delay=1)
    assert dac_write(io, x, 1.0) == 0.0
    assert dac_write(io, x, 2.0) == 1.0
    assert x[X_HELD] == 2.0
    io0 = sensor_array(PLANT_PHYSICAL, delay=0)
    assert dac_write(io0, x, 3.0) == 3.0


def test_sensor_noise_is_seeded_and_resolution_applied():
    io = sensor_array(PLANT_PHYSICAL, noise=0.1, resolution=0.01, seed=7)
    sensor_seed(io)
    a = [sensor_read(io, 1.0) for _ in range(50)]
    sensor_seed(io)
    b = [sensor_read(io, 1.0) for _ in range(50)]
    assert a == b
    assert np.std(a) > 0.03
    assert np.allclose(np.round(np.array(a) / 0.01) * 0.01, a, atol=1e-12)


def test_open_loop_equals_the_bench_sample_for_sample():
    act = PhysicalActuator(dataclasses.replace(ActuatorParams(), delay_samples=1, seed=3),
                           load="clamped")
    u = 5.0 * np.sin(np.arange(3000) * 0.02)
    y = open_loop_response(act, u, DT)
    bench = ActuatorBench(act, DT)
    yb = []
    for uk in u:
        yb.append(bench.read()[0])
        bench.apply(uk)
    assert np.array_equal(y, yb)


def test_delay_shifts_the_open_loop_response_by_one_sample():
    p = dataclasses.replace(ActuatorParams(), sensor_noise=0.0, sensor_resolution=0.0)
    u = np.zeros(400)
    u[10:] = 3.0
    y0 = open_loop_response(PhysicalActuator(p, load="clamped"), u, DT)
    y1 = open_loop_response(PhysicalActuator(dataclasses.replace(p, delay_samples=1),
                                             load="clamped"), u, DT)
    assert np.array_equal(y1[1:], y0[:-1])
    assert np.max(np.abs(y0)) > 0.1


def test_linear_plant_open_loop_has_its_feedthrough():
    import control

    lp = LinearPlant(sys=control.tf([1.0, 2.0], [1.0, 5.0]), speed_rps=1.0)
    u = np.ones(2000)
    y = open_loop_response(lp, u, 1e-3)
    assert y[0] == pytest.approx(1.0, rel=1e-9)   # D = 1 at the first sample
    assert y[-1] == pytest.approx(0.4, rel=1e-3)  # DC gain 2/5


def test_rotated_sin_cos_are_libm_to_rounding_and_re_anchor_every_0_05_rad():
    from hdtorque.plant.physical_kernel import sincos_anchored

    rng = np.random.default_rng(5)
    xs = 1e3 + np.cumsum(rng.uniform(-0.004, 0.008, 5000))  # a motor angle's samples
    a = np.full(3, np.nan)
    anchors = set()
    err = 0.0
    for x in xs:
        s, c = sincos_anchored(x, a, 0)
        err = max(err, abs(s - np.sin(x)), abs(c - np.cos(x)))
        anchors.add(a[0])
        assert abs(x - a[0]) < 0.05
    assert err < 5e-16  # a few ulp of numbers <= 1 (one rotation from libm's values)
    assert 0.02 * len(xs) < len(anchors) < 0.05 * len(xs)  # libm: about once per 0.05 rad
    zeroed = np.zeros(3)  # a zeroed anchor is none: (sin, cos) = (0, 0) is no angle's
    assert sincos_anchored(0.01, zeroed, 0) == (np.sin(0.01), np.cos(0.01))
