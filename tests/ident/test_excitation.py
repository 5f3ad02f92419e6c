import dataclasses

import numpy as np
import pytest

from hdtorque import paper
from hdtorque.errors import ParameterError
from hdtorque.ident import ChirpParams, MultisineParams, log_chirp, multisine

BAND = {"f_lo_hz": 1.0, "f_hi_hz": 500.0}


def test_multisine_peak_period_and_lines():
    p = MultisineParams(**BAND, period_samples=4096, periods=3, amplitude=2.5)
    ex = multisine(p)
    n = p.period_samples
    assert ex.u.size == 3 * n and ex.t[1] == pytest.approx(paper.TS)
    assert np.max(np.abs(ex.u)) == pytest.approx(2.5, rel=1e-12)
    assert np.array_equal(ex.u[:n], ex.u[n:2 * n])
    spec = np.abs(np.fft.rfft(ex.u[:n]))
    off = np.ones(spec.size, bool)
    off[ex.lines] = False
    assert np.max(spec[off]) < 1e-9 * np.max(spec)
    assert np.ptp(spec[ex.lines]) < 1e-9 * np.max(spec)  # flat amplitude spectrum
    assert np.allclose(ex.freq_hz, ex.lines / (n * paper.TS))
    assert ex.freq_hz[0] >= 1.0 and ex.freq_hz[-1] <= 500.0
    assert ex.freq_hz[0] - p.resolution_hz < 1.0 and ex.freq_hz[-1] + p.resolution_hz > 500.0


def test_schroeder_phases_keep_the_crest_factor_low():
    ex = multisine(MultisineParams(**BAND, period_samples=8192))
    assert ex.crest_factor < 2.0  # a random-phase multisine is typically 3-4
    zero_phase = np.fft.irfft(np.where(np.isin(np.arange(4097), ex.lines), 1.0, 0.0), 8192)
    assert np.max(np.abs(zero_phase)) / np.sqrt(np.mean(zero_phase**2)) > 10.0


def test_log_spaced_lines():
    p = MultisineParams(**BAND, period_samples=8192, lines_per_decade=20)
    ex = multisine(p)
    assert 40 <= ex.lines.size <= 60
    ratios = ex.freq_hz[1:] / ex.freq_hz[:-1]
    assert np.all(np.diff(ex.lines) > 0) and np.max(ratios[5:]) < 1.2


def test_log_chirp_amplitude_and_band():
    p = ChirpParams(f_lo_hz=5.0, f_hi_hz=200.0, duration_s=4.0, amplitude=3.0)
    ex = log_chirp(p)
    assert np.max(np.abs(ex.u)) <= 3.0 and np.max(np.abs(ex.u)) > 2.99
    spec = np.abs(np.fft.rfft(ex.u)) ** 2
    f = np.fft.rfftfreq(ex.u.size, paper.TS)
    in_band = (f >= 5.0) & (f <= 200.0)
    assert spec[in_band].sum() / spec.sum() > 0.95
    assert ex.freq_hz[0] >= 5.0 and ex.freq_hz[-1] <= 200.0
    # instantaneous frequency rises exponentially: zero crossings per second at the ends
    crossings = np.flatnonzero(np.diff(np.signbit(ex.u)))
    t_c = crossings * paper.TS
    first = np.sum(t_c < 0.4) / 0.4 / 2
    last = np.sum(t_c > 3.9) / 0.1 / 2
    assert first == pytest.approx(5.0 * (200 / 5) ** (0.2 / 4), rel=0.2)
    assert last == pytest.approx(200.0 * (200 / 5) ** (-0.05 / 4), rel=0.1)


@pytest.mark.parametrize(("changes", "message"), [
    ({"f_lo_hz": 0.0}, "f_lo_hz must be > 0 Hz, got 0.0"),
    ({"f_hi_hz": 6000.0}, "f_hi_hz must be below the Nyquist frequency"),
    ({"f_hi_hz": 0.5}, "f_hi_hz must be > f_lo_hz = 1.0 Hz, got 0.5"),
    ({"amplitude": -1.0}, "amplitude must be > 0 Nm, got -1.0"),
    ({"dt": -1e-4}, "dt must be > 0 s, got -0.0001"),
    ({"period_samples": 8}, "period_samples must be an integer >= 16, got 8"),
    ({"period_samples": 100.5}, "period_samples must be an integer >= 16, got 100.5"),
    ({"periods": 1}, "periods must be an integer >= 2, got 1"),
    ({"lines_per_decade": 0}, "lines_per_decade must be an integer >= 1, got 0"),
    ({"f_lo_hz": 1.0, "f_hi_hz": 1.1}, "must contain a line of the period's grid"),
])
def test_multisine_params_reject_bad_values(changes, message):
    with pytest.raises(ParameterError, match=message.replace("(", r"\(")):
        MultisineParams(**{**BAND, **changes})
    with pytest.raises(ParameterError):
        dataclasses.replace(MultisineParams(**BAND), **changes)


@pytest.mark.parametrize(("changes", "message"), [
    ({"duration_s": 0.0}, "duration_s must be > 0 s, got 0.0"),
    ({"duration_s": 1e-3}, "duration_s must be >= 16 dt"),
    ({"f_lo_hz": -1.0}, "f_lo_hz must be > 0 Hz, got -1.0"),
    ({"amplitude": float("nan")}, "amplitude must be a finite number Nm, got nan"),
])
def test_chirp_params_reject_bad_values(changes, message):
    with pytest.raises(ParameterError, match=message):
        ChirpParams(**{**BAND, "duration_s": 1.0, **changes})
