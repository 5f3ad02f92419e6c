import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hdtorque import paper
from hdtorque.lti import DiscreteFilter, discretize, zpk_inverse, zpk_product

REAL = discretize(zpk_product(paper.q_do_zpk(), zpk_inverse(paper.nominal_plant_zpk())),
                  paper.TS, method="tustin")


@settings(max_examples=25, deadline=None)
@given(cuts=st.lists(st.integers(min_value=1, max_value=400), min_size=1, max_size=12))
def test_stream_equals_batch(cuts):
    rng = np.random.default_rng(len(cuts))
    u = rng.standard_normal(3000)
    batch = DiscreteFilter(REAL).run(u)
    f = DiscreteFilter(REAL)
    out = []
    pos = 0
    for c in cuts:
        chunk = u[pos:pos + c]
        if chunk.size % 2:
            out.extend(f.step(x) for x in chunk)  # sample by sample
        else:
            out.extend(f.run(chunk))
        pos += c
    out.extend(f.run(u[pos:]))
    assert np.max(np.abs(np.asarray(out) - batch)) <= 1e-12


def test_reset_is_bit_identical():
    u = np.random.default_rng(1).standard_normal(2000)
    f = DiscreteFilter(REAL)
    a = f.run(u)
    f.reset()
    b = f.run(u)
    assert np.array_equal(a, b)
    assert np.all(f.state != 0)


def test_matches_scipy_lsim():
    import scipy.signal

    u = np.random.default_rng(2).standard_normal(1000)
    y = DiscreteFilter(REAL).run(u)
    sys = (REAL.A, REAL.B[:, None], REAL.C[None, :], np.array([[REAL.D]]), REAL.dt)
    _, y_ref, _ = scipy.signal.dlsim(sys, u)
    assert np.max(np.abs(y - y_ref[:, 0])) < 1e-9 * np.max(np.abs(y_ref))
