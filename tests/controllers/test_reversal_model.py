"""The other direction's store predicted at a first reversal (reversal_model, reversal_kernel)."""

import math

import numpy as np
import pytest
from faults import FAULTS, run_fault

from hdtorque.controllers import ControllerSettings, design_controller, kernels, layout
from hdtorque.controllers.program import build_program
from hdtorque.controllers.reversal_model import reversal_model, reversal_ratio
from hdtorque.errors import ParameterError

DT = 1.024e-4


def test_zero_torque_is_a_rotation_by_twice_the_phase():
    """Without transmitted torque the loop's response to the kinematic error is the same both
    ways in time (the gear factor's damping term is the speed's sign times the speed): the
    other direction's coefficient is this one's rotated by -2 arg w*_+, of magnitude 1; with
    10 Nm order 1 at 8 rev/s grows by half (the torque term changes sign with the speed)."""
    speeds, model = reversal_model((1.0, 2.0, 4.0), DT, speeds_rps=(8.0, 20.0))
    a0, _, b0, _ = np.moveaxis(model, -1, 0)
    assert np.allclose(a0, np.conj(b0), rtol=1e-12, atol=0.0)
    r = reversal_ratio(speeds, model, speeds[0], 0.0)
    assert np.allclose(np.abs(r), 1.0, atol=1e-12)
    assert np.allclose(np.angle(r), np.angle(np.conj(b0[0]) / b0[0]), atol=1e-12)
    assert 1.4 < abs(reversal_ratio(speeds, model, speeds[0], 10.0)[0]) < 1.7


def _program(name):
    return design_controller(ControllerSettings(name=name)).controller().program


def _state(prog, have, block):
    s = prog.state0.copy()
    s[layout.S_TABLE_DIR] = have
    s[layout.S_STEADY_SPEED] = 2 * math.pi * 9.3  # between two grid points
    s[layout.S_VALID_R] = 7.0
    rng = np.random.default_rng(3)
    off = getattr(layout, f"off_{block}_steady")(prog.ints)
    n = getattr(layout, f"len_{block}_steady")(prog.ints)
    s[off:off + n] = rng.normal(0.0, 0.3, n) + (2.0 if block == "table" else 0.0)
    return s, s[off:off + n].copy()


def _ratios(prog, to_back):
    pf, ints = prog.floats, prog.ints
    ns, no = ints[layout.I_NREV], ints[layout.I_NRORD]
    sp = pf[layout.off_rev_speeds(ints):][:ns]
    raw = pf[layout.off_rev_model(ints):][:8 * ns * no].reshape(ns, no, 4, 2)
    r = reversal_ratio(sp, raw[..., 0] + 1j * raw[..., 1], 2 * math.pi * 9.3, 7.0)
    return r if to_back else 1.0 / r


@pytest.mark.parametrize("have", [1.0, -1.0])
def test_table_kernel_applies_the_model(have):
    """dob-rlc-memory's first turn: the table in use is the steady one with its mean negated and
    its bins 1-4 times the model's ratio (from this direction to the other)."""
    prog = _program("dob-rlc-memory")
    assert prog.ints[layout.I_NRORD] == 4
    s, steady = _state(prog, have, "table")
    kernels._table_direction(prog.floats, prog.ints, s, -have * 1.0)
    assert s[layout.S_TABLE_DIR] == -2.0 * have
    x = np.fft.rfft(steady)
    x[0] = -x[0]
    x[1:5] *= _ratios(prog, have > 0)
    want = np.fft.irfft(x, steady.size)
    off = layout.off_table(prog.ints)
    assert np.allclose(s[off:off + steady.size], want, rtol=0.0, atol=1e-12)
    oth = layout.off_table_other(prog.ints)
    assert np.array_equal(s[oth:oth + steady.size], steady)  # this direction's kept


@pytest.mark.parametrize("have", [1.0, -1.0])
def test_weights_kernel_applies_the_model(have):
    """dob-rlc-pc's first turn: each order's weights (c = w_a - j w_b) times the ratio."""
    prog = _program("dob-rlc-pc")
    s, steady = _state(prog, have, "weights")
    kernels._weights_direction(prog.floats, prog.ints, s, -have * 1.0)
    c = (steady[0::2] - 1j * steady[1::2]) * _ratios(prog, have > 0)
    w = layout.off_weights(prog.ints)
    got = s[w:w + steady.size]
    assert np.allclose(got[0::2] - 1j * got[1::2], c, rtol=0.0, atol=1e-12)


def test_a_reversal_model_needs_a_per_direction_store_per_revolution():
    prog = _program("dob-afc")
    model = reversal_model((2.0,), DT, speeds_rps=(5.0, 6.0))
    with pytest.raises(ParameterError, match="reversal must be"):
        build_program("dob-afc", [], DT, orders=(2.0,), reversal=model)
    assert prog.ints[layout.I_NREV] == 0


#: The first reversal at 8 rev/s (12 revolutions of warm-up): with the mirror rule dob-rlc-pc
#: tracked 3.6x (the same weights) and dob-rlc-memory 2.4x; predicted 0.84x and 0.85x.
@pytest.mark.parametrize("name", ["dob-rlc-pc", "dob-rlc-memory"])
def test_first_reversal_at_8_rps(name):
    out = run_fault(name, next(f for f in FAULTS if f.name == "reversal"), warm_revolutions=12,
                    speed_rps=8.0)
    msg = (f"{name}: rms {out.rms_before:.4f} -> {out.rms_after:.4f} Nm, weights moved "
           f"{out.weight_change:.1%}")
    assert out.non_finite_commands == 0 and out.beyond_limit == 0
    assert out.weight_change <= 0.10, msg
    assert out.rms_after <= 1.5 * out.rms_before, msg


def test_no_steady_speed_is_the_mirror():
    """A state without a steady revolution's speed (saved before the model) turns as before: the
    table's mean negated, its ripple the same."""
    prog = _program("dob-rlc-memory")
    s, steady = _state(prog, 1.0, "table")
    s[layout.S_STEADY_SPEED] = 0.0
    kernels._table_direction(prog.floats, prog.ints, s, -1.0)
    off = layout.off_table(prog.ints)
    assert np.allclose(s[off:off + steady.size], steady - 2 * steady.mean(), rtol=0.0,
                       atol=1e-12)


def _with_model(prog, b0, a0=1.0):
    """``prog``'s floats with every (speed, order) of its model ``a0 / b0`` (no torque terms)."""
    pf, ints = prog.floats.copy(), prog.ints
    raw = pf[layout.off_rev_model(ints):][:layout.len_rev_model(ints)].reshape(-1, 4, 2)
    raw[:] = 0.0
    raw[:, 0, 0] = a0
    raw[:, 2, 0] = b0
    return pf


@pytest.mark.parametrize("to_back", [True, False])
@pytest.mark.parametrize("b0", [1e-160, 1e-300, 1e3])
def test_a_ratio_beyond_the_model_is_the_mirror(to_back, b0):
    """Near a zero of w*_+ (or of conj(w*_-): the inverse) the ratio (1e160; 1e-300: |b|^2
    underflows to 0; 1e-3) is outside REV_MAX_RATIO: the other direction's weights are this
    one's, never pushed to the bound by a huge ratio (nor the table's bins to its clamp)."""
    prog = _program("dob-rlc-pc")
    pf = _with_model(prog, b0)
    have = 1.0 if to_back else -1.0
    s, steady = _state(prog, have, "weights")
    kernels._weights_direction(pf, prog.ints, s, -have)
    w = layout.off_weights(prog.ints)
    assert np.array_equal(s[w:w + steady.size], steady)
    tprog = _program("dob-rlc-memory")
    s, steady = _state(tprog, have, "table")
    kernels._table_direction(_with_model(tprog, b0), tprog.ints, s, -have)
    off = layout.off_table(tprog.ints)
    assert np.allclose(s[off:off + steady.size], steady - 2 * steady.mean(), rtol=0.0,
                       atol=1e-12)


def test_a_ratio_within_the_model_is_applied():
    """The guard's counterpart: a ratio of 7.9 (within REV_MAX_RATIO) is applied."""
    prog = _program("dob-rlc-pc")
    s, steady = _state(prog, 1.0, "weights")
    kernels._weights_direction(_with_model(prog, 1.0 / 7.9), prog.ints, s, -1.0)
    w = layout.off_weights(prog.ints)
    assert np.allclose(s[w:w + steady.size], 7.9 * steady, rtol=1e-12, atol=0.0)


def test_the_predicted_store_stays_within_the_bound():
    """A ratio of magnitude 1.56 (order 1, 8 rev/s, 10 Nm) applied to weights at 0.9 of the bound
    would put them at 1.4 x the bound: each pair is scaled back to it (and a table's cells are
    clamped to it)."""
    prog = _program("dob-rlc-pc")
    wmax = prog.floats[layout.P_WMAX]
    s, _ = _state(prog, 1.0, "weights")
    s[layout.S_STEADY_SPEED] = 2 * math.pi * 8.0
    s[layout.S_VALID_R] = 10.0
    st = layout.off_weights_steady(prog.ints)
    n = layout.len_weights_steady(prog.ints)
    s[st:st + n] = 0.9 * wmax / math.sqrt(2.0)
    kernels._weights_direction(prog.floats, prog.ints, s, -1.0)
    w = layout.off_weights(prog.ints)
    mag = np.hypot(s[w:w + n:2], s[w + 1:w + n:2])
    assert np.all(mag <= wmax * (1 + 1e-12)), mag
    assert mag[0] == pytest.approx(wmax, rel=1e-12)  # order 1 grew to the bound, scaled back
    tprog = _program("dob-rlc-memory")
    twmax = tprog.floats[layout.P_WMAX]
    s, _ = _state(tprog, 1.0, "table")
    s[layout.S_STEADY_SPEED] = 2 * math.pi * 8.0
    s[layout.S_VALID_R] = 10.0
    st = layout.off_table_steady(tprog.ints)
    n = layout.len_table_steady(tprog.ints)
    s[st:st + n] = 0.9 * twmax * np.cos(2 * math.pi * (np.arange(n) + 0.5) / n)
    kernels._table_direction(tprog.floats, tprog.ints, s, -1.0)
    off = layout.off_table(tprog.ints)
    assert np.max(np.abs(s[off:off + n])) == twmax  # the order 1 grown beyond, clamped


@pytest.mark.parametrize("name, kw, model", [
    ("dob-rlc-pc", {"orders": (1.0, 2.0, 4.0)}, ((5.0, 6.0), (2, 2))),  # 2 orders for 3
    ("dob-rlc-memory", {"n_grid": 8}, ((5.0, 6.0), (2, 4))),  # order 4 is the Nyquist bin
    ("dob-rlc-memory", {"n_grid": 8}, ((6.0, 5.0), (2, 3))),  # not increasing
    ("dob-rlc-memory", {"n_grid": 8}, ((0.0, 5.0), (2, 3))),  # a speed of 0
    ("dob-rlc-memory", {"n_grid": 8}, ((5.0, math.nan), (2, 3))),
    ("dob-rlc-memory", {"n_grid": 8}, ((5.0, 6.0), (2,))),  # not (speeds, orders, 4)
])
def test_a_model_that_does_not_fit_the_store_is_refused(name, kw, model):
    speeds, shape = model
    m = np.ones((*shape, 4), complex) if len(shape) == 2 else np.ones(shape, complex)
    with pytest.raises(ParameterError, match="reversal"):
        build_program(name, [], DT, reversal=(np.asarray(speeds), m), **kw)


def test_a_non_finite_model_is_refused():
    m = np.ones((2, 3, 4), complex)
    m[1, 2, 3] = complex(math.inf, 0.0)
    with pytest.raises(ParameterError, match="reversal model must be finite"):
        build_program("dob-rlc-memory", [], DT, n_grid=8, reversal=(np.array([5.0, 6.0]), m))


def test_a_design_on_its_own_nominal_plant_keeps_the_mirror():
    """The model comes from the actuator model the design assumes: a design on an identified
    P_n without an actuator model has none (the mirror); with an ``actuator`` it is that
    actuator's, and the built-in design's is the built-in actuator's."""
    from hdtorque import paper
    from hdtorque.plant.physical import ActuatorParams

    def n_rev(design):
        return int(design.program().ints[layout.I_NREV])

    settings = ControllerSettings(name="dob-rlc-memory")
    built_in = design_controller(settings)
    own = design_controller(settings, nominal=paper.nominal_plant_zpk())
    stiff = ActuatorParams().scaled(stiffness=1.3)
    with_actuator = design_controller(settings, nominal=paper.nominal_plant_zpk(),
                                      actuator=stiff)
    assert n_rev(built_in) > 0 and n_rev(own) == 0 and n_rev(with_actuator) > 0
    base = layout.off_rev_model(built_in.program().ints)
    size = layout.len_rev_model(built_in.program().ints)
    m_built_in = built_in.program().floats[base:base + size]
    m_stiff = with_actuator.program().floats[base:base + size]
    assert not np.array_equal(m_built_in, m_stiff)  # the model of the actuator given
