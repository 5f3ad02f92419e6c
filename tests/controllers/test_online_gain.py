"""dob-rlc-pc's online estimate of the learning-loop gain (issue 14, item 1)."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.controllers import layout as L
from hdtorque.controllers.gain_est_kernel import (
    est_bin,
    est_consistent,
    est_done,
    est_gain,
    est_observe,
)
from hdtorque.controllers.kernels import _gain_at_speed
from hdtorque.errors import ParameterError

SPEED = 2 * math.pi * 12.0  # rad/s
ORDER = 1  # index of order 2 in (1, 2, 4)


@pytest.fixture(scope="module")
def program():
    s = ControllerSettings(name="dob-rlc-pc", pc_online_gain=True)
    return design_controller(s).program()


def _entries(prog, s, speed=SPEED, j=ORDER):
    k = est_bin(prog.floats, prog.ints, speed) * int(prog.ints[L.I_NORD]) + j
    g = L.off_est_gain(prog.ints) + 2 * k
    p = L.off_est_prior(prog.ints) + 2 * k
    return (complex(s[g], s[g + 1]), complex(prog.floats[p], prog.floats[p + 1]),
            s[L.off_est_cov(prog.ints) + k], s[L.off_est_conf(prog.ints) + k])


def _learn(prog, g_true, lam, revolutions, *, noise=0.0, seed=0, j=ORDER, speed=SPEED):
    """The per-revolution learning of one order on a plant theta = -G W + lambda.

    Runs the kernel's own functions in the order ``_fourier_update`` does;
    returns the state and the weights (complex, W = w_a - j w_b) per revolution.
    """
    pf, pi = prog.floats, prog.ints
    s = prog.state0.copy()
    rng = np.random.default_rng(seed)
    w = L.off_weights(pi) + 2 * j
    kre, kim = _gain_at_speed(pf, pi, j, speed)
    ws = []
    for _ in range(revolutions):
        weight = complex(s[w], -s[w + 1])
        theta = -g_true * weight + lam + noise * complex(*rng.standard_normal(2))
        a, b = theta.real, -theta.imag
        est_observe(pf, pi, s, j, speed, a, b, kre, kim, est_consistent(pf, pi, s, speed), 0.0)
        kr, ki = est_gain(pf, pi, s, j, speed, kre, kim)
        dw = complex(kr, ki) * theta
        s[w] += dw.real
        s[w + 1] -= dw.imag
        est_done(s, speed)
        ws.append(complex(s[w], -s[w + 1]))
    return s, ws, complex(kre, kim)


def test_the_prior_is_the_design_loop_gain(program):
    """On the nominal inverse the prior loop gain L0 = K G_d,n is gamma (= 1)."""
    _, l0, cov, conf = _entries(program, program.state0)
    assert abs(l0 - 1.0) < 0.02
    assert cov == pytest.approx(0.1 ** -2) and conf == 0.0


def test_rls_finds_a_known_complex_gain_and_the_update_then_converges(program):
    """G = 3 G_n at +100 deg: the nominal gain diverges (|1 - 3 e^{j100}| > 1), the estimate
    finds L = K G within 1 % and the learning converges to W* = lambda / G."""
    k = complex(*_gain_at_speed(program.floats, program.ints, ORDER, SPEED))
    g_true = 3.0 * cmath.exp(1j * math.radians(100)) / k  # L = K G = 3 e^{j 100 deg}
    lam = 1.5 - 0.7j
    s, ws, _ = _learn(program, g_true, lam, 25, noise=1e-4)
    est, l0, _, conf = _entries(program, s)
    assert conf == 1.0
    assert abs(est / (k * g_true) - 1) < 0.01
    assert abs(ws[-1] - lam / g_true) < 1e-3 * abs(lam / g_true)
    # without the estimate the same gain diverges on this plant
    assert abs(1 - k * g_true) > 1.5


def test_the_phase_moves_at_most_its_step_per_revolution(program):
    k = complex(*_gain_at_speed(program.floats, program.ints, ORDER, SPEED))
    g_true = cmath.exp(1j * math.radians(150)) / k
    pf, pi = program.floats, program.ints
    s = program.state0.copy()
    prev = _entries(program, s)[0]
    w = L.off_weights(pi) + 2 * ORDER
    kre, kim = k.real, k.imag
    steps = []
    for i in range(6):
        weight = complex(0.5 * (i % 2), 0.3 * i)  # an excitation of its own
        s[w], s[w + 1] = weight.real, -weight.imag
        theta = -g_true * weight + 1.0
        est_observe(pf, pi, s, ORDER, SPEED, theta.real, -theta.imag, kre, kim,
                    est_consistent(pf, pi, s, SPEED), 0.0)
        est_done(s, SPEED)
        cur = _entries(program, s)[0]
        steps.append(abs(math.degrees(cmath.phase(cur / prev))))
        prev = cur
    assert max(steps) <= 60.0 + 1e-9
    assert max(steps) > 59.0  # the bound was reached (150 deg away)
    assert abs(math.degrees(cmath.phase(prev / (k * g_true)))) < 1.0  # and it got there


def test_the_magnitude_is_bounded(program):
    """A loop gain 100 times the nominal is estimated at the bound, 20 times."""
    k = complex(*_gain_at_speed(program.floats, program.ints, ORDER, SPEED))
    s, _, _ = _learn(program, 100.0 / k, 0.2, 8)
    est, l0, _, _ = _entries(program, s)
    assert abs(est) == pytest.approx(20.0 * abs(l0), rel=1e-9)


def test_no_excitation_leaves_the_estimate_at_its_prior(program):
    """Weights that do not move (below the dead zone) teach nothing: nominal gain kept."""
    s, _, k = _learn(program, 2.0 / complex(*_gain_at_speed(program.floats, program.ints,
                                                            ORDER, SPEED)), 1e-4, 10)
    est, l0, cov, conf = _entries(program, s)
    assert est == l0 and conf == 0.0


def test_settings_reject_a_non_boolean_flag():
    with pytest.raises(ParameterError, match="pc_online_gain must be true or false"):
        ControllerSettings(name="dob-rlc-pc", pc_online_gain=1)
    with pytest.raises(ParameterError, match="pc_online_max_ratio"):
        ControllerSettings(name="dob-rlc-pc", pc_online_max_ratio=0.5)


def test_status_reports_the_estimate_only_when_on(program):
    from hdtorque.controllers import Controller

    ctrl = Controller(program)
    st = ctrl.status()["online_gain"]
    assert [e["order"] for e in st] == [1.0, 2.0, 4.0]
    assert not any(e["confident"] for e in st)
    off = design_controller(ControllerSettings(name="dob-rlc-pc")).controller()
    assert "online_gain" not in off.status()
