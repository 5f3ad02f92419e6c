"""Vector intrinsics (hdtorque._simd), four lanes and pairs: each lane rounds as the scalar
expression."""

import numba as nb
import numpy as np
import pytest

from hdtorque._simd import add2, add4, load2, load4, mul2, mul4, mul_add4, store4, swap2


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


@nb.njit(cache=False)
def _pairs(a, o, s, c, n, out):
    """The kinematic error's recurrence on pairs (plant.physical_kernel), ``n`` steps."""
    acc = (a[o + 2], a[o + 1])
    sc = (s, c)
    cc = (c, c)
    rot = (s, -s)
    for k in range(n):
        t = o + 4 * (k + 1)
        acc = add2(acc, add2(mul2(sc, load2(a, t)), mul2(swap2(sc), load2(a, t + 2))))
        sc = add2(mul2(sc, cc), mul2(swap2(sc), rot))
    out[0], out[1], out[2], out[3] = acc[0], acc[1], sc[0], sc[1]


@nb.njit(cache=False)
def _pairs_scalar(a, o, s, c, n, out):
    e, de = a[o + 2], a[o + 1]
    sk, ck = s, c
    for k in range(n):
        t = o + 4 * (k + 1)
        e += sk * a[t] + ck * a[t + 2]
        de += ck * a[t + 1] - sk * -a[t + 3]
        sk, ck = sk * c + ck * s, ck * c - sk * s
    out[0], out[1], out[2], out[3] = e, de, sk, ck


@pytest.mark.parametrize("seed", range(5))
def test_pairs_round_as_scalar_code(seed):
    rng = np.random.default_rng(seed)
    a = _values(rng, 64)
    for _ in range(200):
        o = int(rng.integers(0, 30))
        n = int(rng.integers(0, 8))
        s, c = _values(rng, 2)
        got, want = np.empty(4), np.empty(4)
        _pairs(a, o, s, c, n, got)
        _pairs_scalar(a, o, s, c, n, want)
        nan = np.isnan(want)
        assert np.array_equal(np.isnan(got), nan)
        assert np.array_equal(got[~nan].view(np.int64), want[~nan].view(np.int64))


def test_a_pair_is_a_two_float_tuple():
    @nb.njit(cache=False)
    def bad(x):
        return add2((x, x, x), (x, x, x))

    with pytest.raises(nb.core.errors.TypingError, match="pair"):
        bad(1.0)
