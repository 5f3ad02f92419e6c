"""hdtorque.ident.identify: recorded data or an experiment to an Identification."""

import numpy as np
import pytest

from hdtorque import paper
from hdtorque.errors import DataError
from hdtorque.ident import (
    FrfData,
    MultisineParams,
    coherent_lines,
    identify,
    identify_actuator,
    multisine,
    nominal_realization,
    simulate_experiment,
    write_csv,
)

F = np.geomspace(1.0, 500.0, 100)
EXACT = FrfData(F, paper.nominal_plant()(2j * np.pi * F))


def test_identify_exact_frf_recovers_pn_and_compares_to_zero_error():
    res = identify(EXACT)
    assert res.fit.num_order == 0 and res.excitation is None and res.data is None
    cmp = res.compare(paper.nominal_plant())
    assert cmp["max_pole_error_pct"] < 1e-6 and cmp["dc_gain_error_pct"] < 1e-6
    assert res.excluded == [] and res.data_noise_rms is None


def test_identify_reads_a_csv_file_like_its_contents(tmp_path):
    path = write_csv(tmp_path / "frf.csv", EXACT)
    a, b = identify(path, order=4, num_order=0), identify(EXACT, order=4, num_order=0)
    assert np.allclose(a.fit.poles, b.fit.poles, rtol=1e-9)


def test_identify_time_data_leaves_out_incoherent_lines():
    ex = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=8192,
                                   periods=5, amplitude=5.0))
    data = simulate_experiment(nominal_realization(), ex, noise_std=0.2, seed=3)
    res = identify(data, period_samples=ex.period_samples, min_coherence=0.999,
                   f_lo_hz=1.0, f_hi_hz=500.0)
    kept = int(np.sum(res.coherent))
    assert 0 < kept < len(res.frf)
    assert len(res.excluded) == len(res.frf) - kept
    assert all(x["coherence"] < 0.999 for x in res.excluded)
    assert len(res.used) == kept and res.data_noise_rms > 0


def test_coherent_lines_needs_a_coherence_and_one_coherent_line():
    with pytest.raises(DataError, match="needs data with a coherence"):
        coherent_lines(EXACT, 0.5)
    low = FrfData(F, EXACT.response, coherence=np.full(F.size, 0.1))
    with pytest.raises(DataError, match="no line has coherence >= 0.5"):
        coherent_lines(low, 0.5)


def test_identify_of_a_plant_runs_the_experiment():
    params = MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=8192, periods=4,
                             amplitude=5.0)
    a = identify(nominal_realization(), experiment=params, boost=1.0, offset_nm=0.0,
                 drop_periods=1, min_coherence=None, noise_std=0.01, seed=0)
    b = identify_actuator(nominal_realization(), params, boost=1.0, offset_nm=0.0,
                          drop_periods=1, min_coherence=None, noise_std=0.01, seed=0)
    assert np.array_equal(a.fit.poles, b.fit.poles)
    assert a.to_dict() == b.to_dict()


def test_identify_of_data_rejects_experiment_options():
    with pytest.raises(TypeError, match="noise_std"):
        identify(EXACT, noise_std=0.1)
