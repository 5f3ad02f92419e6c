"""Four-lane vector intrinsics (hdtorque._simd): each lane rounds as the scalar expression."""

import numba as nb
import numpy as np
import pytest

from hdtorque._simd import add4, load4, mul4, mul_add4, store4


@nb.njit(cache=False)
def _vector(a, o1, o2, s, t, out):
    v = mul_add4(mul4(a, o1, s), a, o2, t)
    store4(out, 1, add4(v, load4(a, o1 + 1)))


@nb.njit(cache=False)
def _scalar(a, o1, o2, s, t, out):
    for i in range(4):
        out[1 + i] = (a[o1 + i] * s + a[o2 + i] * t) + a[o1 + 1 + i]


def _values(rng, n):
    v = rng.standard_normal(n) * 10.0 ** rng.integers(-6, 6, n)
    special = rng.random(n) < 0.03  # a few infinities, NaNs and subnormals
    v[special] = rng.choice([np.inf, -np.inf, np.nan, 5e-324, 1e-310], special.sum())
    return v


@pytest.mark.parametrize("seed", range(5))
def test_lanes_round_as_scalar_code(seed):
    rng = np.random.default_rng(seed)
    a = _values(rng, 64)
    for _ in range(200):
        o1, o2 = (int(i) for i in rng.integers(0, 59, 2))
        s, t = _values(rng, 2)
        got, want = np.full(6, -7.0), np.full(6, -7.0)
        _vector(a, o1, o2, s, t, got)
        _scalar(a, o1, o2, s, t, want)
        nan = np.isnan(want)
        assert np.array_equal(np.isnan(got), nan)
        assert np.array_equal(got[~nan].view(np.int64), want[~nan].view(np.int64))
        assert got[0] == -7.0 and got[5] == -7.0  # four lanes written, no more


def test_flat_offsets_of_a_3d_array():
    @nb.njit(cache=False)
    def row(a, o):
        return load4(a, o)

    a = np.arange(2 * 3 * 4, dtype=float).reshape(2, 3, 4)
    assert row(a, 1 * 12 + 2 * 4) == tuple(a[1, 2])


@pytest.mark.parametrize("bad", [np.zeros(8)[::2], np.zeros(8, np.float32), np.zeros(8, int)])
def test_an_array_that_is_not_c_contiguous_float64_is_refused(bad):
    @nb.njit(cache=False)
    def read(a):
        return load4(a, 0)

    with pytest.raises(nb.core.errors.TypingError, match="C-contiguous float64"):
        read(bad)
