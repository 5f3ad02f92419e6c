"""The sensor noise's ziggurat: its tables, its distribution, its seeding, its cache."""

import math
import subprocess
import sys

import numba as nb
import numpy as np
import pytest
from scipy import integrate, stats

from hdtorque.plant import normal_kernel as nk
from hdtorque.plant.kernel import sensor_read, sensor_seed
from hdtorque.plant.layout import PLANT_PHYSICAL
from hdtorque.plant.program import sensor_array

N = 1 << 22  # draws
SEED = 20261216


@pytest.fixture(scope="module")
def draws():
    out = np.empty(N)
    nk.standard_normal_fill(SEED, out)
    return out


def _f(x):
    return np.exp(-0.5 * np.asarray(x) ** 2)


def test_the_layers_have_one_area_and_the_top_one_closes():
    x, v = nk.ziggurat_edges()
    assert x.shape == (nk.N_LAYERS + 1,) and x[1] == nk.R and x[-1] == 0.0
    assert np.all(np.diff(x) < 0)
    tail, _ = integrate.quad(lambda t: math.exp(-0.5 * t * t), nk.R, np.inf, epsabs=1e-15)
    assert v == pytest.approx(nk.R * math.exp(-0.5 * nk.R ** 2) + tail, rel=1e-12)
    assert x[0] * _f(nk.R) == pytest.approx(v, rel=1e-14)  # the base layer, tail included
    areas = x[1:-1] * (_f(x[2:]) - _f(x[1:-1]))  # layers 1 .. 255, the top one up to f(0) = 1
    np.testing.assert_allclose(areas, v, rtol=1e-11)
    # the tables the kernel reads
    np.testing.assert_array_equal(nk._W, x[:-1] / 2.0 ** 44)
    np.testing.assert_array_equal(nk._K, np.floor(x[1:] / x[:-1] * 2.0 ** 44))
    assert nk._K[-1] == 0 and nk._F[-1] == 1.0


def test_mean_and_variance(draws):
    assert abs(draws.mean()) < 4.0 / math.sqrt(N)
    assert abs(draws.var() - 1.0) < 4.0 * math.sqrt(2.0 / N)


@pytest.mark.parametrize("lag", [1, 2])
def test_draws_and_their_squares_are_uncorrelated(draws, lag):
    """White noise: no correlation of x, nor of x^2 (a rejection that leaks into the next
    draw), between draws ``lag`` apart."""
    for z in (draws, draws ** 2):
        assert abs(np.corrcoef(z[:-lag], z[lag:])[0, 1]) < 4.0 / math.sqrt(N)


def test_kolmogorov_smirnov_against_the_normal(draws):
    assert stats.kstest(draws, "norm").pvalue > 1e-3


M = 1 << 24  # draws of the streamed statistics (binned in a compiled loop, not stored)


@nb.njit
def _stream(seed, n, edges, c):
    """Counts of ``n`` seeded draws over the bins ``edges`` and the draws with |x| > ``c``."""
    counts = np.zeros(edges.size - 1, np.int64)
    beyond = np.empty(n // 256 + 64)
    m = 0
    np.random.seed(seed)  # noqa: NPY002 (numba's generator)
    for _ in range(n):
        x = nk.standard_normal()
        counts[np.searchsorted(edges, x, side="right") - 1] += 1
        if abs(x) > c and m < beyond.size:
            beyond[m] = abs(x)
            m += 1
    return counts, beyond[:m]


@pytest.fixture(scope="module")
def streamed():
    """Signed bins between the layers' edges: -inf, -x_1 (= -r), ..., -x_255, 0, x_255, ..., r,
    inf; and the draws beyond 3."""
    x, _ = nk.ziggurat_edges()
    half = np.concatenate([[0.0], x[-2:0:-1], [np.inf]])  # 0, x_255, ..., x_1 = r, inf
    edges = np.concatenate([-half[::-1], half[1:]])
    counts, beyond = _stream(SEED + 1, M, edges, 3.0)
    return edges, counts, beyond


@pytest.mark.parametrize("c", [3.0, nk.R, 4.5])
def test_tail_frequencies(draws, streamed, c):
    p = 2.0 * stats.norm.sf(c)
    for n, count in ((N, np.count_nonzero(np.abs(draws) > c)),
                     (M, np.count_nonzero(streamed[2] > c))):
        assert abs(count - n * p) < 5.0 * math.sqrt(n * p * (1.0 - p))


def test_the_tail_beyond_r_is_the_normals(streamed):
    """|x| given |x| > r (the draws of Marsaglia's tail method) against the normal's."""
    tail = streamed[2][streamed[2] > nk.R]
    sf_r = stats.norm.sf(nk.R)
    assert tail.size > 3000
    assert stats.kstest(tail, lambda t: 1.0 - stats.norm.sf(t) / sf_r).pvalue > 1e-3


def test_the_layer_edges_chi_square(streamed):
    """Both signs over the bins between the layers' edges (x_255 .. x_1 = r), and the tails."""
    edges, counts, _ = streamed
    expected = M * np.diff(stats.norm.cdf(edges))
    assert len(counts) == 2 * nk.N_LAYERS and expected.min() > 200
    assert stats.chisquare(counts, expected).pvalue > 1e-3
    # the sign is independent of the value: the two halves bin alike
    neg, pos = counts[:nk.N_LAYERS][::-1], counts[nk.N_LAYERS:]
    assert stats.chi2_contingency(np.array([neg, pos])).pvalue > 1e-3


@nb.njit
def _bits_and_uniforms(seed, n):
    a, b = np.empty(n, np.int64), np.empty(n, np.int64)
    np.random.seed(seed)  # noqa: NPY002 (numba's generator)
    state = nk.random_state()
    for i in range(n):
        a[i] = nk._bits53(state)
    np.random.seed(seed)  # noqa: NPY002 (numba's generator)
    for i in range(n):
        b[i] = np.int64(np.random.random() * 9007199254740992.0)  # noqa: NPY002
    return a, b


def test_the_bits_are_those_of_numbas_np_random_random():
    a, b = _bits_and_uniforms(3, 2000)
    np.testing.assert_array_equal(a, b)
    assert a.min() >= 0 and a.max() < 2 ** 53


def test_same_seed_same_sequence_other_seed_other_sequence():
    a, b, c = np.empty(1000), np.empty(1000), np.empty(1000)
    nk.standard_normal_fill(7, a)
    nk.standard_normal_fill(7, b)
    nk.standard_normal_fill(8, c)
    np.testing.assert_array_equal(a, b)
    assert np.count_nonzero(a == c) == 0
    # chunks of one seeded run are the run
    d = np.empty(1000)
    nk.standard_normal_fill(7, d[:377])
    nk.standard_normal_fill(-1, d[377:])
    np.testing.assert_array_equal(a, d)


def test_the_sensor_adds_noise_std_times_the_draw():
    io = sensor_array(PLANT_PHYSICAL, noise=0.25, resolution=0.0, seed=11)
    sensor_seed(io)
    y = np.array([sensor_read(io, 1.5) for _ in range(500)])
    z = np.empty(500)
    nk.standard_normal_fill(11, z)
    np.testing.assert_array_equal(y, 1.5 + 0.25 * z)


def test_a_second_process_loads_the_generator_from_the_cache():
    nk.standard_normal_fill(1, np.empty(4))  # compiled and cached here, or loaded
    script = ("import numpy as np\n"
              "from hdtorque.plant.normal_kernel import standard_normal_fill as f\n"
              "f(1, np.empty(4))\n"
              "s = f.stats\n"
              "print(sum(s.cache_hits.values()), sum(s.cache_misses.values()))\n")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True, timeout=120).stdout.split()
    assert out == ["1", "0"]  # loaded, not compiled
