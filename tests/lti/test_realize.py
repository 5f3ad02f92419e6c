import control as ct
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.errors import DesignError, ParameterError
from hdtorque.lti import continuous_ss, discretize, zpk_inverse, zpk_product

DT = paper.TS
OMEGA = 2 * np.pi * np.logspace(-1, np.log10(4000), 400)
WC = 2 * np.pi * 40


def designs():
    pn = paper.nominal_plant_zpk()
    return {
        "P_n": pn,
        "Q_im P_n^-1": zpk_product(paper.q_im_zpk(WC), zpk_inverse(pn)),
        "Q_do": paper.q_do_zpk(),
        "Q_do P_n^-1": zpk_product(paper.q_do_zpk(), zpk_inverse(pn)),
    }


@pytest.mark.parametrize("name", list(designs()))
@pytest.mark.parametrize("method", ["zoh", "tustin"])
def test_matches_python_control_sample_system(name, method):
    design = designs()[name]
    ours = discretize(design, DT, method=method)
    ref = ct.sample_system(continuous_ss(design), DT, method)
    z = np.exp(1j * OMEGA * DT)
    h_ref = ref(z)
    assert np.max(np.abs(ours.frequency_response(OMEGA) - h_ref) / np.abs(h_ref)) < 1e-9


def _exact_matched(design):
    z, p, k = design
    zd, pd = np.exp(z * DT), np.exp(p * DT)
    kd = k * np.prod(-z) / np.prod(-p) * np.prod(1 - pd) / np.prod(1 - zd)
    zz = np.exp(1j * OMEGA * DT)
    return np.array([kd * np.prod(x - zd) / np.prod(x - pd) for x in zz])


@pytest.mark.parametrize("name", ["P_n", "Q_do"])
def test_matched_matches_python_control(name):
    design = designs()[name]
    ours = discretize(design, DT, method="matched")
    ref = ct.sample_system(ct.zpk(*design), DT, "matched")
    h_ref = ref(np.exp(1j * OMEGA * DT))
    assert np.max(np.abs(ours.frequency_response(OMEGA) - h_ref) / np.abs(h_ref)) < 1e-9


@pytest.mark.parametrize("name", list(designs()))
def test_matched_equals_exact_pole_zero_map(name):
    """python-control's matched method only takes a TransferFunction, whose roots of
    (s + wc)^4 are off by ~1e-4 relative; against the exact map we hold 1e-11."""
    design = designs()[name]
    ours = discretize(design, DT, method="matched")
    exact = _exact_matched(design)
    assert np.max(np.abs(ours.frequency_response(OMEGA) - exact) / np.abs(exact)) < 1e-11


def test_tustin_prewarp_matches_python_control():
    design = designs()["Q_do"]
    ours = discretize(design, DT, method="tustin", prewarp_hz=180.0)
    ref = ct.sample_system(continuous_ss(design), DT, "tustin", prewarp_frequency=2 * np.pi * 180)
    h = ref(np.exp(1j * OMEGA * DT))
    assert np.max(np.abs(ours.frequency_response(OMEGA) - h) / np.abs(h)) < 1e-9
    w0 = np.array([2 * np.pi * 180])
    assert abs(ours.frequency_response(w0)[0] - paper.q_do()(1j * w0[0])) < 1e-12


def test_discrete_pn_dc_gain():
    for method in ("zoh", "tustin", "matched"):
        pd = discretize(paper.nominal_plant(), DT, method=method)
        assert abs(pd.dcgain() - 4.8371e10 / 4.8480e10) < 1e-10


def test_continuous_realization_is_well_conditioned():
    sys = continuous_ss(designs()["Q_im P_n^-1"])
    assert np.linalg.cond(sys.A) < 1e3
    naive = ct.tf2ss(ct.zpk(*designs()["Q_im P_n^-1"]))
    assert np.linalg.cond(naive.A) > 1e6 * np.linalg.cond(sys.A)
    s = 1j * OMEGA
    exact = np.array([paper.q_im(WC)(x) / paper.nominal_plant()(x) for x in s])
    assert np.max(np.abs(sys(s) - exact) / np.abs(exact)) < 1e-12


def test_bad_inputs():
    with pytest.raises(ParameterError, match="dt must be > 0"):
        discretize(paper.nominal_plant(), 0.0)
    with pytest.raises(ParameterError, match="method must be one of"):
        discretize(paper.nominal_plant(), DT, method="euler")
    with pytest.raises(DesignError, match="must be proper"):
        discretize(ct.tf([1, 0, 0], [1, 1]), DT)
    with pytest.raises(DesignError, match="finite coefficients"):
        discretize(ct.tf([1.0], [1.0, np.nan]), DT)
    with pytest.raises(ParameterError, match="Nyquist"):
        discretize(paper.nominal_plant(), DT, prewarp_hz=5000.0)
    with pytest.raises(ParameterError, match="q_do_cutoff_hz must be below the Nyquist"):
        paper.q_do(cutoff_hz=6000.0)
