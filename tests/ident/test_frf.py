import numpy as np
import pytest

from hdtorque import paper
from hdtorque.errors import DataError, ParameterError
from hdtorque.ident import (
    FrfData,
    MultisineParams,
    TimeData,
    estimate_frf_h1,
    estimate_frf_periodic,
    hold_response,
    multisine,
    nominal_realization,
    simulate_experiment,
)
from hdtorque.lti import DiscreteFilter

PN = paper.nominal_plant()
REAL = nominal_realization()
EX = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=8192, periods=4,
                               amplitude=5.0))


def test_periodic_noise_free_equals_the_discrete_response():
    d = simulate_experiment(REAL, EX)
    frf = estimate_frf_periodic(d.u, d.y, dt=d.dt, period_samples=8192, lines=EX.lines,
                                drop_periods=2, hold="none")
    h_d = REAL.frequency_response(frf.omega)
    assert np.max(np.abs(frf.response / h_d - 1)) < 1e-8
    assert np.allclose(frf.coherence, 1.0) and frf.n_averages == 2


def test_zoh_compensation_recovers_the_continuous_plant():
    d = simulate_experiment(REAL, EX)
    raw = estimate_frf_periodic(d.u, d.y, dt=d.dt, period_samples=8192, lines=EX.lines,
                                drop_periods=2, hold="none")
    frf = estimate_frf_periodic(d.u, d.y, dt=d.dt, period_samples=8192, lines=EX.lines,
                                drop_periods=2)
    h_c = PN(2j * np.pi * frf.freq_hz)
    assert np.max(np.abs(frf.response / h_c - 1)) < 1e-6
    # without it the half-sample delay of the D/A is 9 degrees at 500 Hz
    assert np.rad2deg(np.angle(h_c[-1] / raw.response[-1])) == pytest.approx(
        180 * frf.freq_hz[-1] * paper.TS, rel=0.01)
    assert np.allclose(hold_response(frf.freq_hz, d.dt), raw.response / frf.response)


def test_periodic_std_describes_the_scatter():
    d = simulate_experiment(REAL, EX, noise_std=0.01, seed=3)
    frf = estimate_frf_periodic(d.u, d.y, dt=d.dt, period_samples=8192, lines=EX.lines)
    h_c = PN(2j * np.pi * frf.freq_hz)
    z = np.abs(frf.response - h_c) / frf.std
    assert 0.7 < np.sqrt(np.mean(z**2)) < 1.5
    assert frf.coherence[0] > 0.999 and frf.coherence[-1] < 0.9


def test_periodic_lines_found_without_being_told():
    d = simulate_experiment(REAL, EX)
    frf = estimate_frf_periodic(d.u, d.y, dt=d.dt, period_samples=8192)
    assert np.allclose(frf.freq_hz, EX.freq_hz)


def test_h1_on_white_noise(rng):
    u = rng.standard_normal(1 << 16)
    y_clean = DiscreteFilter(REAL).run(u)
    frf = estimate_frf_h1(u, y_clean + 1e-3 * rng.standard_normal(u.size), dt=paper.TS,
                          nperseg=4096, hold="none")
    band = (frf.freq_hz > 1) & (frf.freq_hz < 300)
    h_d = REAL.frequency_response(frf.omega[band])
    assert np.median(np.abs(frf.response[band] / h_d - 1)) < 0.01
    assert np.median(frf.coherence[band]) > 0.99
    assert frf.method == "h1" and frf.n_averages == 31
    assert np.all(frf.freq_hz > 0)


def test_h1_of_a_gain_is_exact(rng):
    u = rng.standard_normal(4096)
    frf = estimate_frf_h1(u, -3.0 * u, dt=1e-3, hold="none")
    assert np.allclose(frf.response, -3.0) and np.allclose(frf.coherence, 1.0)


def test_estimators_reject_bad_input(rng):
    u = rng.standard_normal(1000)
    with pytest.raises(DataError, match="u and y must have the same length"):
        estimate_frf_h1(u, u[:-1], dt=1e-3)
    with pytest.raises(DataError, match="y must be finite, got nan at index 3"):
        estimate_frf_h1(u, np.where(np.arange(1000) == 3, np.nan, u), dt=1e-3)
    with pytest.raises(DataError, match="nperseg must be an integer in"):
        estimate_frf_h1(u, u, dt=1e-3, nperseg=5000)
    with pytest.raises(DataError, match="u carries no power"):
        estimate_frf_h1(np.zeros(1000), u, dt=1e-3)
    with pytest.raises(ParameterError, match="hold must be one of zoh, none, got 'foh'"):
        estimate_frf_h1(u, u, dt=1e-3, hold="foh")
    with pytest.raises(DataError, match="need more than drop_periods = 1 whole periods"):
        estimate_frf_periodic(u, u, dt=1e-3, period_samples=600)
    with pytest.raises(ParameterError, match="lines must be increasing integers"):
        estimate_frf_periodic(u, u, dt=1e-3, period_samples=100, lines=[3, 2])


@pytest.mark.parametrize(("freq", "message"), [
    ([-1.0, 2.0], "freq_hz must be >= 0 Hz, got -1.0 at index 0"),
    ([1.0, 3.0, 2.0], "freq_hz must be strictly increasing, got 2.0 after 3.0 at index 2"),
    ([1.0, np.nan], "freq_hz must be finite, got nan at index 1"),
    ([1.0], "freq_hz and response must have the same length, got 1 and 2"),
])
def test_frf_data_rejects_bad_frequencies(freq, message):
    resp = [1.0, 1.0, 1.0][: max(len(freq), 2)]
    with pytest.raises(DataError, match=message):
        FrfData(freq, resp)


def test_frf_data_select_and_dict():
    frf = FrfData([1.0, 2.0, 3.0], [1, 1j, -1], std=[0.1, 0.1, 0.1])
    sub = frf.select(1.5, None)
    assert sub.freq_hz.tolist() == [2.0, 3.0] and sub.std.tolist() == [0.1, 0.1]
    assert frf.to_dict()["im"] == [0.0, 1.0, 0.0]
    with pytest.raises(DataError, match="no frequency point"):
        frf.select(10.0, 20.0)


def test_time_data_rejects_bad_input():
    with pytest.raises(DataError, match="t, u and y must have the same length"):
        TimeData([0, 1], [0, 1, 2], [0, 1], 1.0)
    with pytest.raises(DataError, match="dt must be > 0 s"):
        TimeData([0, 1], [0, 1], [0, 1], 0.0)
