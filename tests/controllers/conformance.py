"""Checks every registered controller kind must pass (as scikit-learn's estimator checks).

Each check takes a kind's name; :data:`CHECKS` lists them. ``test_conformance``
runs them over the registry, so a new kind is tested without writing a test;
``test_registry`` runs them on a kind registered inside the test.
"""

import dataclasses
import math

import numpy as np

from hdtorque.analysis import revolution_bounds
from hdtorque.controllers import ControllerSettings, design_controller, layout, registry
from hdtorque.controllers.kernels import controller_run
from hdtorque.controllers.layout import N_WORK
from hdtorque.plant import ActuatorParams, Harmonic, LinearPlant, PhysicalActuator
from hdtorque.sim import Reference, simulate

DT = 1.024e-4


def _trajectory(n=9000):
    """q_m: 1.3 revolutions backwards, a reversal, then forwards at 10 rev/s; y a ripple."""
    t = np.arange(n) * DT
    w = 2 * math.pi * 10.0
    q = np.where(t < 0.13, -w * t, -w * 0.13 + w * (t - 0.13))
    y = 0.4 * np.cos(2 * q + 0.3) + 0.05 * np.sin(q)
    r = 0.2 + 0.1 * np.sin(2 * math.pi * 3.0 * t)
    return r, y, q


def _design(name, **kw):
    return design_controller(ControllerSettings(name=name, **kw))


def check_step_equals_simulator(name):
    """``Controller.step`` computes the simulator's commands bit for bit."""
    params = dataclasses.replace(ActuatorParams(), dac_bits=0)
    design = _design(name)
    res = simulate(PhysicalActuator(params), design, Reference.quasi_constant(), revolutions=3)
    ctrl = design.controller()
    u = np.array([ctrl.step(r, y, q) for r, y, q in zip(res.r, res.y, res.q_m, strict=True)])
    assert np.array_equal(u, res.u)
    if registry.kind(name).stages.learns:
        assert ctrl.revolutions_learned >= 2


def check_reset(name):
    """``reset()`` returns to the initial state: the same inputs give the same commands."""
    r, y, q = _trajectory()
    ctrl = _design(name).controller()
    first = np.array([ctrl.step(r[k], y[k], q[k]) for k in range(r.size)])
    ctrl.reset()
    assert np.array_equal(ctrl.learned_state(), ctrl.program.state0)
    again = np.array([ctrl.step(r[k], y[k], q[k]) for k in range(r.size)])
    assert np.array_equal(first, again)


def check_chunked_equals_whole(name):
    """``controller_run`` over chunks equals one run over the whole record, and ``step()``."""
    r, y, q = _trajectory()
    prog = _design(name).program()
    A, B, C, D, order = prog.bank

    def run(bounds):
        X = np.zeros_like(B)
        s = prog.state0.copy()
        work = np.zeros(N_WORK)
        tmp = np.zeros(B.shape[1])
        u = np.empty(r.size)
        uff = np.empty(r.size)
        for a, b in zip(bounds[:-1], bounds[1:], strict=True):
            controller_run(A, B, C, D, order, X, prog.floats, prog.ints, s, work, r[a:b],
                           y[a:b], q[a:b], u[a:b], uff[a:b], tmp)
        return u, uff, s

    whole = run([0, r.size])
    chunks = run([0, 1, 137, 2048, 2049, 6000, r.size])
    for a, b in zip(whole, chunks, strict=True):
        assert np.array_equal(a, b)
    ctrl = _design(name).controller()
    stepped = np.array([ctrl.step(r[k], y[k], q[k]) for k in range(r.size)])
    assert np.array_equal(stepped, whole[0])
    assert np.array_equal(ctrl.learned_state(), whole[2])


def check_save_load(name, tmp_path):
    """A saved learned state, loaded into a fresh controller, gives the same next commands."""
    r, y, q = _trajectory()
    design = _design(name)
    ctrl = design.controller()
    for k in range(r.size):
        ctrl.step(r[k], y[k], q[k])
    path = tmp_path / f"{name}.npz"
    ctrl.save(path)
    other = design.controller()
    other.load(path)
    assert np.array_equal(other.learned_state(), ctrl.learned_state())
    if registry.kind(name).stages.learns:
        assert np.any(ctrl.learned_state() != ctrl.program.state0)
    ctrl.step(0.0, 0.0, q[-1] + 0.1)
    other.step(0.0, 0.0, q[-1] + 0.1)
    # the filters start at rest in ``other``: the learned feedforward is what must agree
    assert other.u_ff == ctrl.u_ff
    assert (other.u_ff != 0.0) == registry.kind(name).stages.learns


def check_stuck_sensor_bounded(name):
    """The sensor reads 0 while 10 Nm are asked: the learned feedforward stays within its bound."""
    ctrl = _design(name, max_feedforward_nm=5.0).controller()
    w = 2 * math.pi * 20.0
    n = int(2.0 / DT)
    u_ff = []
    for k in range(n):
        ctrl.step(10.0, 0.0, -w * k * DT)
        if k > n - 2000:
            u_ff.append(ctrl.u_ff)
    assert np.all(np.isfinite(u_ff))
    bound = 5.0 * (len(ctrl.program.orders) or 1)
    assert np.max(np.abs(u_ff)) <= bound * (1 + 1e-12)
    assert np.all(np.isfinite(ctrl.learned_state()))


def check_non_finite_angle_ignored(name):
    """A NaN or infinite motor angle (encoder fault) is never learned from.

    A kind that adapts every sample (``dob-afc``) goes on adapting on the prediction through
    invalid samples: its learned state must not depend on the invalid values (a twin fed
    others ends in the same state).
    """
    ctrl = _design(name).controller()
    for k in range(3000):
        ctrl.step(0.0, 0.1, -0.007 * k)
    learned = _learned_block(ctrl)
    before = ctrl.learned_state()
    twin = type(ctrl)(ctrl.program)
    twin.load_state(before)
    twin._X[:] = ctrl._X
    invalid = ctrl.status()["invalid_samples"]
    for bad, other in zip((math.nan, math.inf, -math.inf), (-math.inf, math.nan, math.inf),
                          strict=True):
        ctrl.step(0.0, 0.1, bad)
        twin.step(0.0, 0.1, other)
    if registry.kind(name).stages.continuous:
        assert np.array_equal(twin.learned_state()[learned], ctrl.learned_state()[learned])
    else:
        assert np.array_equal(before[learned], ctrl.learned_state()[learned])
    assert ctrl.status()["invalid_samples"] == invalid + 3


def _learned_block(ctrl):
    """Slice of the state from the weights to the end of the learning blocks."""
    ints = ctrl.program.ints
    return slice(layout.off_weights(ints), layout.off_sup_prev(ints))


def check_converges_on_nominal(name):
    """Where the kind learns: on P_n with an order-2 ripple the order-2 error shrinks."""
    if not registry.kind(name).stages.learns:
        return
    plant = LinearPlant(speed_rps=11.4, harmonics=(Harmonic(order=2, amplitude=0.5),))
    res = simulate(plant, _design(name), revolutions=25)
    bounds = revolution_bounds(res.q_m)
    amp = []
    for a, b in (bounds[0], bounds[-1]):
        q, e = res.q_m[a:b], res.e[a:b]
        amp.append(abs(np.sum(e * np.exp(-2j * q) * np.abs(np.gradient(q)))) / np.pi)
    assert amp[0] > 0.05  # the ripple is there before learning
    assert amp[1] < 0.5 * amp[0], f"order-2 error {amp[0]:.3g} -> {amp[1]:.3g} Nm"


CHECKS = [check_step_equals_simulator, check_reset, check_chunked_equals_whole, check_save_load,
          check_stuck_sensor_bounded, check_non_finite_angle_ignored, check_converges_on_nominal]
