"""Steady-state errors, eqs. (10) and (11), and condition (9), against simulation.

Measured with this file (linear plant P = P_n with the 32.6 Hz pair at
1.1 x its frequency and the gain x 1.2):

* eq. (11), IMC alone, r = 2 sin(2 pi 7 t), d = sin(2 pi 17 t + 0.4): the
  simulated amplitudes equal the discrete prediction to 1e-6 relative (the
  continuous formula is 0.1 % and 0.4 % lower: the ZOH's half-sample delay);
* eq. (10), memory form with alpha = 1 (memory_alpha = 0, no cutoff), 32 cells,
  at 2 rev/s, r = 2 sin(2 pi 2 t) (one period per revolution) and d = 1 Nm at
  order 2: the order-1 error settles at (1 - Q_im) r = 0.3981 Nm within
  0.01 %, the order-2 error (0.403 Nm with IMC alone) falls to 3e-4 Nm, and
  the waveform matches (1 - Q_im) r within 1.0 % rms (the table's linear
  interpolation);
* condition (9) with the memory table: with 64 cells at 2 rev/s it fails
  (1.22 at 37 Hz) and the same run diverges; with 32 cells it holds (0.87).
"""

import math

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis.orders import revolution_metrics
from hdtorque.analysis.stability import condition_9, linearized_plant
from hdtorque.analysis.steady_state import imc_steady_state, learning_steady_state
from hdtorque.controllers import ImcParams, design_imc
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import DesignError, ParameterError
from hdtorque.plant.linear import Harmonic, LinearPlant
from hdtorque.plant.physical import PhysicalActuator
from hdtorque.sim.reference import Reference
from hdtorque.sim.run import simulate

#: the theory is linear: no command limit, no measurement bound, no supervisor
UNGUARDED = {"max_command_nm": 1e9, "max_measurement_nm": 1e12, "supervisor_revolutions": 0}

TWO_PI = 2 * math.pi


def mismatched():
    """P_n with its mechanical pair 10 % higher and the gain x 1.2."""
    _, p, k = paper.nominal_plant_zpk()
    mech = p[np.argmin(np.abs(p))]
    elec = p[np.argmax(np.abs(p))]
    poles = [1.1 * mech, 1.1 * np.conj(mech), elec, np.conj(elec)]
    gain = 1.2 * k / np.prod(np.abs(p)) * np.prod(np.abs(poles))
    return control.zpk([], poles, gain)


def sine_fit(t, e, freqs):
    cols = [np.ones_like(t)]
    for f in freqs:
        cols += [np.sin(TWO_PI * f * t), np.cos(TWO_PI * f * t)]
    c = np.linalg.lstsq(np.array(cols).T, e, rcond=None)[0]
    return {f: math.hypot(c[1 + 2 * i], c[2 + 2 * i]) for i, f in enumerate(freqs)}


def memory_design(cells):
    return design_controller(ControllerSettings(
        name="dob-rlc-memory", memory_alpha=0.0, memory_alpha_order=0.0, memory_cells=cells,
        max_feedforward_nm=1e6, **UNGUARDED))


def test_eq_11_imc_steady_state_matches_simulation():
    design = design_imc(ImcParams())
    p = mismatched()
    ss = imc_steady_state(design, p, r=[(2.0, 7.0)], d=[(1.0, 17.0, 0.4)])
    lp = LinearPlant(sys=p, speed_rps=5.0, sinusoids=((1.0, 17.0, 0.4),))
    res = simulate(lp, design, Reference(amp_t=2.0, freq_t_hz=7.0), duration=2.0)
    sel = res.t > 1.0  # transient over
    amps = sine_fit(res.t[sel], res.e[sel], [7.0, 17.0])
    for f in (7.0, 17.0):
        assert amps[f] == pytest.approx(ss.amplitude(f), rel=0.02)       # the 2 %
        assert amps[f] == pytest.approx(ss.amplitude(f), rel=1e-5)       # in fact
        assert amps[f] == pytest.approx(ss.amplitude(f, discrete=False), rel=0.02)
    pred = ss.signal(res.t[sel])
    assert np.sqrt(np.mean((res.e[sel] - pred) ** 2)) < 1e-4 * np.sqrt(np.mean(pred**2))
    assert ss.max_difference < 0.02


def test_eq_11_values():
    """With P = P_n and d = 0, eq. (11) is (1 - Q_im) r; a constant d leaves no error."""
    d = design_imc(ImcParams())
    ss = imc_steady_state(d, paper.nominal_plant(), r=[(1.0, 10.0)], d=[(3.0, 0.0)])
    q = paper.q_im(d.params.wc)
    assert ss.amplitude(10.0, discrete=False) == pytest.approx(abs(1 - q(TWO_PI * 10j)),
                                                               rel=1e-12)
    assert abs(ss.amplitude(0.0)) < 1e-12 and abs(ss.amplitude(0.0, discrete=False)) < 1e-12


def test_eq_10_memory_form_converges_to_one_minus_q_im_r():
    """Mismatch: P_n's pair x 1.1 in frequency, gain x 1.2. Tolerances: order-1 error
    within 0.5 % of (1 - Q_im) r, order-2 error below 1e-3 Nm (0.25 % of IMC's), waveform
    within 2 % rms."""
    v = 2.0
    design = memory_design(32)
    p = mismatched()
    assert condition_9(design, p, speed_rps=v).holds
    ss = learning_steady_state(design, p, speed_rps=v, r=[(2.0, v)], d=[(1.0, 2 * v)])
    q = paper.q_im(design.settings.wc)
    target = 2.0 * abs(1 - q(TWO_PI * v * 1j))  # eq. (10)
    assert ss.amplitude(v, discrete=False) == pytest.approx(target, rel=1e-6)
    assert ss.amplitude(v) == pytest.approx(target, rel=1e-4)
    assert ss.amplitude(2 * v) < 1e-12  # d is rejected whatever P
    lp = LinearPlant(sys=p, speed_rps=v, harmonics=(Harmonic(order=2, amplitude=1.0),))
    res = simulate(lp, design, Reference(amp_t=2.0, freq_t_hz=v), revolutions=30, y_limit=1e9)
    m = revolution_metrics(res.t, res.q_m, res.e, orders=[1, 2])
    imc = m[0].order_amplitude_nm  # first revolution: nothing learned yet
    last = m[-1].order_amplitude_nm
    assert imc[2] == pytest.approx(ss.components[1].imc_amplitude_nm, rel=0.02)
    assert last[1] == pytest.approx(target, rel=0.005)
    assert last[2] < 1e-3
    a, b = m[-1].start, m[-1].stop
    pred = ss.signal(res.t[a:b + 1])
    err = np.sqrt(np.mean((res.e[a:b + 1] - pred) ** 2)) / np.sqrt(np.mean(pred**2))
    assert err < 0.02


def test_condition_9_of_the_table_predicts_memory_divergence():
    """64 cells at 2 rev/s hold orders up to 32 (64 Hz), where |1 - S G_d| > 1: diverges."""
    v = 2.0
    p = mismatched()
    bad = condition_9(memory_design(64), p, speed_rps=v)
    good = condition_9(memory_design(32), p, speed_rps=v)
    assert not bad.holds and bad.max == pytest.approx(1.22, abs=0.01)
    assert good.holds and good.max < 0.9
    lp = LinearPlant(sys=p, speed_rps=v, harmonics=(Harmonic(order=2, amplitude=1.0),))
    runs = {n: simulate(lp, memory_design(n), revolutions=30, y_limit=1e9) for n in (32, 64)}
    rms = {n: [m.rms_error_nm for m in revolution_metrics(r.t, r.q_m, r.e)]
           for n, r in runs.items()}
    assert rms[64][-1] > 10 * rms[64][0]
    assert rms[32][-1] < 0.01 * rms[32][0]


def test_eq_10_fourier_form_learns_only_its_orders():
    d = design_controller()
    p = mismatched()
    ss = learning_steady_state(d, p, speed_rps=5.0, r=[(1.0, 10.0), (1.0, 5.0)],
                               d=[(0.5, 10.0), (0.5, 15.0)])
    learned = {c.frequency_hz: c.learned for c in ss.components}
    assert learned == {5.0: False, 10.0: True, 15.0: False}
    imc = imc_steady_state(d, p, r=[(1.0, 5.0)], d=[(0.5, 15.0)])
    assert ss.amplitude(5.0) == pytest.approx(imc.amplitude(5.0), rel=1e-12)
    assert ss.amplitude(15.0) == pytest.approx(imc.amplitude(15.0), rel=1e-12)


def test_steady_state_errors():
    d = design_controller()
    pend = linearized_plant(PhysicalActuator())  # the free pendulum: (8) fails, no steady state
    with pytest.raises(DesignError, match=r"condition \(8\) fails"):
        imc_steady_state(d, pend, r=[(1.0, 5.0)])
    with pytest.raises(DesignError, match="zero gain"):
        imc_steady_state(d, control.tf([0.0], [1.0, 2.0]), r=[(1.0, 5.0)])
    with pytest.raises(DesignError, match=r"does not converge at order 2 .* condition \(15\)"):
        learning_steady_state(d, paper.nominal_plant(), speed_rps=50.0, r=[(1.0, 100.0)])
    with pytest.raises(ParameterError, match="speed_rps"):
        learning_steady_state(d, paper.nominal_plant(), speed_rps=0.0, r=[(1.0, 10.0)])
    with pytest.raises(ParameterError, match="frequency must be >= 0"):
        imc_steady_state(d, paper.nominal_plant(), r=[(1.0, -3.0)])
    with pytest.raises(ParameterError, match="components"):
        imc_steady_state(d, paper.nominal_plant(), r=[(1.0,)])
    with pytest.raises(DesignError, match="not of 'imc'"):
        learning_steady_state(design_controller(ControllerSettings(name="imc")),
                              paper.nominal_plant(), speed_rps=5.0, r=[(1.0, 10.0)])
