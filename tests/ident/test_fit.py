import json

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.errors import DataError, ParameterError
from hdtorque.ident import (
    ChirpParams,
    FrfData,
    MultisineParams,
    estimate_frf_h1,
    estimate_frf_periodic,
    fit_rational,
    log_chirp,
    multisine,
    nominal_realization,
    simulate_experiment,
)

PN = paper.nominal_plant()
PN_POLES = paper.nominal_plant_zpk()[1]
PN_DC = float(PN.dcgain())
F = np.geomspace(1.0, 500.0, 200)


def pole_errors(poles):
    """Relative distance of each of P_n's poles to the nearest fitted pole."""
    poles = np.asarray(poles)
    assert poles.size == PN_POLES.size
    return np.array([np.min(np.abs(poles - p)) / abs(p) for p in PN_POLES])


def noisy_pn(seed, level=0.01):
    """P_n at 200 log-spaced points, 1..500 Hz, with complex noise of relative rms ``level``."""
    rng = np.random.default_rng(seed)
    noise = (rng.standard_normal(F.size) + 1j * rng.standard_normal(F.size)) / np.sqrt(2)
    return FrfData(F, PN(2j * np.pi * F) * (1 + level * noise))


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("num_order", [0, None])
def test_round_trip_frf_with_one_percent_noise(seed, num_order):
    fit = fit_rational(noisy_pn(seed), 4, num_order=num_order)
    assert np.max(pole_errors(fit.poles)) < 0.01
    assert abs(fit.dc_gain / PN_DC - 1) < 0.005
    assert fit.weighting == "relative" and fit.reflected == 0
    assert 0.005 < fit.rms_error < 0.02  # the noise, not a model error
    assert np.all(fit.poles.real < 0)


def test_noise_free_fit_is_exact_despite_coefficients_of_1e10():
    frf = FrfData(F, PN(2j * np.pi * F))
    fit = fit_rational(frf, 4, num_order=0)
    assert np.allclose(fit.den, paper.PN_DEN, rtol=1e-9)
    assert np.allclose(fit.num, paper.PN_NUM, rtol=1e-9)
    assert fit.max_error < 1e-9
    fit3 = fit_rational(frf, 4)
    assert np.max(pole_errors(fit3.poles)) < 1e-7 and fit3.num.size == 4


def test_result_object_agrees_with_its_transfer_function():
    fit = fit_rational(noisy_pn(5), 4)
    sys = fit.sys
    assert isinstance(sys, control.TransferFunction)
    assert np.allclose(sys(2j * np.pi * fit.freq_hz), fit.fitted, rtol=1e-9)
    assert np.allclose(np.sort_complex(sys.poles()), fit.poles, rtol=1e-8)
    assert fit.dc_gain == pytest.approx(float(sys.dcgain()), rel=1e-9)
    assert np.allclose(fit.error, np.abs(fit.fitted / fit.response - 1))
    d = json.loads(json.dumps(fit.to_dict()))
    assert d["poles"][0] == [fit.poles[0].real, fit.poles[0].imag]
    assert d["max_error"] == fit.max_error and len(d["error"]) == F.size
    assert fit.natural_freq_hz == pytest.approx(np.abs(fit.poles) / (2 * np.pi))


def test_unstable_poles_are_reflected():
    a = 2 * np.pi * 20
    s = 2j * np.pi * F
    frf = FrfData(F, 1.0 / (s - a) / (s + 3 * a))  # a right-half-plane pole at +a
    free = fit_rational(frf, 2, num_order=0, stable=False)
    assert np.max(free.poles.real) == pytest.approx(a, rel=1e-6)
    flipped = fit_rational(frf, 2, num_order=0, refine=False)
    assert flipped.reflected == 1
    assert np.allclose(np.sort(flipped.poles.real), [-3 * a, -a], rtol=1e-6)
    fit = fit_rational(frf, 2, num_order=0)  # refined among stable models
    assert fit.reflected == 1 and np.all(fit.poles.real < 0)
    assert fit.rms_error < flipped.rms_error


def test_noise_weighting_from_periodic_data():
    ex = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=8192,
                                   periods=5, amplitude=5.0))
    data = simulate_experiment(nominal_realization(), ex, noise_std=0.01, seed=7)
    frf = estimate_frf_periodic(data.u, data.y, dt=data.dt, period_samples=8192, lines=ex.lines)
    fit = fit_rational(frf, 4)
    assert fit.weighting == "noise"
    assert 0.8 < fit.weighted_rms < 1.6  # within the noise
    low = fit_rational(frf, 2)
    assert low.weighted_rms > 10 * fit.weighted_rms  # an order too low shows


@pytest.mark.parametrize("seed", [0, 1])
def test_round_trip_time_data_multisine(seed):
    ex = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=8192,
                                   periods=5, amplitude=5.0))
    data = simulate_experiment(nominal_realization(), ex, noise_std=0.01, seed=seed)
    frf = estimate_frf_periodic(data.u, data.y, dt=data.dt, period_samples=8192, lines=ex.lines)
    for num_order in (0, None):
        fit = fit_rational(frf, 4, num_order=num_order)
        assert np.max(pole_errors(fit.poles)) < 0.03
        assert abs(fit.dc_gain / PN_DC - 1) < 0.03


def test_round_trip_time_data_chirp_h1():
    ex = log_chirp(ChirpParams(f_lo_hz=0.5, f_hi_hz=600.0, duration_s=10.0, amplitude=5.0))
    data = simulate_experiment(nominal_realization(), ex, noise_std=0.01, seed=4)
    frf = estimate_frf_h1(data.u, data.y, dt=data.dt, nperseg=8192).select(1.0, 500.0)
    fit = fit_rational(frf, 4)
    assert np.max(pole_errors(fit.poles)) < 0.03
    assert abs(fit.dc_gain / PN_DC - 1) < 0.03


def test_without_hold_compensation_a_4_pole_model_is_biased():
    ex = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=8192))
    data = simulate_experiment(nominal_realization(), ex)
    frf = estimate_frf_periodic(data.u, data.y, dt=data.dt, period_samples=8192,
                                lines=ex.lines, hold="none")
    assert np.max(pole_errors(fit_rational(frf, 4, num_order=0).poles)) > 0.02


def test_fewer_points_than_parameters():
    frf = FrfData(F[:7], PN(2j * np.pi * F[:7]))
    with pytest.raises(DataError, match="need at least 8 frequency points to fit 4 poles and 4 "
                                        "numerator coefficients, got 7"):
        fit_rational(frf, 4)
    assert fit_rational(frf, 4, num_order=2).order == 4


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"order": 0}, "order must be an integer >= 1, got 0"),
    ({"order": 2.5}, "order must be an integer >= 1, got 2.5"),
    ({"order": 2, "num_order": 3}, "num_order must be <= order = 2"),
    ({"order": 2, "num_order": -1}, "num_order must be an integer >= 0, got -1"),
    ({"order": 2, "weights": "flat"}, "weights must be one of auto, noise, relative, uniform"),
    ({"order": 2, "weights": np.ones(3)}, "weights must be 200 finite values > 0"),
    ({"order": 2, "omega_ref": -1.0}, "omega_ref must be > 0 rad/s, got -1.0"),
])
def test_fit_rejects_bad_parameters(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        fit_rational(noisy_pn(0), **kwargs)


def test_noise_weighting_needs_a_std():
    with pytest.raises(DataError, match="weights 'noise' needs the data's std"):
        fit_rational(noisy_pn(0), 4, weights="noise")
