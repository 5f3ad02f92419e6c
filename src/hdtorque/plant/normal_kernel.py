"""Compiled standard-normal draws for the sensor noise: a 256-layer ziggurat.

:func:`standard_normal` is Marsaglia and Tsang's ziggurat [1]_ over 256 layers
with Doornik's correction [2]_ (the layer index and the value come from
independent bits). Its uniform bits are numba's own generator's (MT19937 of
the compiled thread, ``np.random.random()``): :func:`hdtorque.plant.kernel.sensor_seed`
(``np.random.seed``) seeds it, so a closed-loop run, an open-loop run and a bench
with one seed see one noise sequence.

Notes
-----
With f(x) = exp(-x^2/2) (unnormalized), the ziggurat covers f on x >= 0 with
256 layers of equal area v: the base layer (the rectangle [0, r] x [0, f(r)]
and the tail x > r) and 255 rectangles [0, x_i] x [f(x_i), f(x_{i+1})],
stacked up to f(0) = 1. The edges are::

    r   = 3.6541528853610088           (the top layer closes: x_255 (1 - f(x_255)) = v)
    v   = r f(r) + sqrt(pi/2) erfc(r / sqrt(2))
    x_0 = v / f(r),  x_1 = r,  x_{i+1} = sqrt(-2 ln(f(x_i) + v / x_i)),  x_256 = 0

One draw takes the 53 random bits k of one ``np.random.random()`` (= k / 2^53;
the same two MT19937 words, generated inline by :func:`_bits53`): bits 0-7 are
the layer i, bit 8 the sign and bits 9-52 the uniform j / 2^44, so
x = j x_i / 2^44. When x < x_{i+1} (j < K_i = floor(2^44 x_{i+1} / x_i)) the
point lies under f and x is returned (98.5 % of the draws). Otherwise, in
layer 0, x comes from the tail by Marsaglia's method (x = r + e_1 / r with
e_1, e_2 exponential, accepted when 2 e_2 > (e_1 / r)^2); in layer i >= 1 the
wedge test accepts x when f(x_i) + U (f(x_{i+1}) - f(x_i)) < f(x). A rejected
point starts a new draw. Every uniform of the slow path is a fresh
``np.random.random()`` of the same generator.

The tables are built below in float64 at import; numba freezes module-level
arrays into the machine code as constants (and caches it with them).

References
----------
.. [1] G. Marsaglia and W. W. Tsang, "The Ziggurat Method for Generating
   Random Variables", Journal of Statistical Software 5(8), 2000.
.. [2] J. A. Doornik, "An Improved Ziggurat Method to Generate Normal Random
   Samples", University of Oxford, 2005.
.. [3] G. Marsaglia, "Generating a Variable from the Tail of the Normal
   Distribution", Technometrics 6(1), 1964.
"""

import math

import numba as nb
import numpy as np

try:  # numba's MT19937 in LLVM IR (internal to numba: a numba without it takes the call below)
    from llvmlite import ir
    from numba.core import types
    from numba.core.extending import intrinsic
    from numba.cpython.randomimpl import get_next_int32, get_state_ptr, rnd_state_ptr_t
except ImportError:  # pragma: no cover - another numba layout
    intrinsic = None

from .._branch import likely
from .._jit import COLD, HOT

__all__ = ["N_LAYERS", "R", "RANDOM_STATE_TYPE", "ziggurat_edges", "random_state",
           "standard_normal", "standard_normal_at", "standard_normal_fill"]

#: Number of layers (the low 8 bits of a draw).
N_LAYERS = 256
#: Start of the tail, the right edge of the base rectangle (256 layers).
R = 3.6541528853610088
_BITS = 44  # bits of the uniform: 53 - 8 (layer) - 1 (sign)


def ziggurat_edges(r: float = R, n: int = N_LAYERS):
    """Layer edges ``x[0..n]`` and the common layer area ``v`` of the ziggurat.

    Parameters
    ----------
    r : float
        Start of the tail (the base rectangle's right edge).
    n : int
        Number of layers.

    Returns
    -------
    x : ndarray, shape (n + 1,)
        ``x[0] = v / f(r)`` (the base layer's width, tail included), ``x[1] = r``
        down to ``x[n - 1]``, and ``x[n] = 0``.
    v : float
        Area of each layer under f(x) = exp(-x^2/2).
    """
    fr = math.exp(-0.5 * r * r)
    v = r * fr + math.sqrt(0.5 * math.pi) * math.erfc(r / math.sqrt(2.0))
    x = np.zeros(n + 1)
    x[0], x[1] = v / fr, r
    for i in range(1, n - 1):
        x[i + 1] = math.sqrt(-2.0 * math.log(math.exp(-0.5 * x[i] * x[i]) + v / x[i]))
    return x, v


_X, _V = ziggurat_edges()
#: value of the uniform integer j in layer i: x = j * _W[i]
_W = _X[:N_LAYERS] / 2.0 ** _BITS
#: j < _K[i]: x < x_{i+1}, under f for sure (0 for the top layer, all wedge)
_K = np.floor(_X[1:] / _X[:N_LAYERS] * 2.0 ** _BITS).astype(np.int64)
#: f(x_i), i = 0..256 (f(x_256) = 1)
_F = np.exp(-0.5 * _X * _X)


if intrinsic is not None:
    @intrinsic
    def random_state(typingcontext):
        """The compiled thread's NumPy-state generator (numba's MT19937), as a pointer.

        A loop takes it once before its first sample and passes it to
        :func:`standard_normal_at`: numba's ``np.random`` calls a C function per draw for
        it (a call in the loop, and every floating-point value live across it spilled).
        """

        def codegen(context, builder, sig, args):
            ptr = get_state_ptr(context, builder, "np")
            return builder.bitcast(ptr, ir.IntType(8).as_pointer())

        return types.voidptr(), codegen

    @intrinsic
    def _bits53(typingcontext, state):
        """The 53-bit integer ``np.random.random() * 2^53`` of the next draw of the generator
        at ``state`` (:func:`random_state`), as an int64.

        The same two MT19937 words of numba's NumPy-state generator in the same order as
        ``np.random.random()`` (``(a >> 5) * 2^26 + (b >> 6)``), generated inline: numba
        compiles ``np.random.random()`` as a function of its own and calls it.
        """

        def codegen(context, builder, sig, args):
            ptr = builder.bitcast(args[0], rnd_state_ptr_t)
            i64 = ir.IntType(64)
            a = builder.zext(builder.lshr(get_next_int32(context, builder, ptr),
                                          ir.Constant(ir.IntType(32), 5)), i64)
            b = builder.zext(builder.lshr(get_next_int32(context, builder, ptr),
                                          ir.Constant(ir.IntType(32), 6)), i64)
            return builder.or_(builder.shl(a, ir.Constant(i64, 26)), b)

        return types.int64(types.voidptr), codegen

    #: numba's type of :func:`random_state`'s value (a loop's generator argument)
    RANDOM_STATE_TYPE = types.voidptr
else:  # pragma: no cover - the same bits through numba's own (called) np.random.random()
    @nb.njit(cache=True)
    def random_state():
        """No pointer on this numba: :func:`_bits53` calls ``np.random.random()``."""
        return 0

    RANDOM_STATE_TYPE = nb.int64

    @nb.njit(cache=True)
    def _bits53(state):
        """The 53-bit integer ``np.random.random() * 2^53`` of numba's next draw."""
        return np.int64(np.random.random() * 9007199254740992.0)  # noqa: NPY002


@nb.njit(**COLD)
def _slow(k, state):
    """The rare part of a draw from its 53-bit integer ``k``: tail, wedge, rejection."""
    while True:
        i = k & 0xFF
        j = k >> 9
        x = j * _W[i]
        if j < _K[i]:
            break
        if i == 0:  # the tail x > R: Marsaglia's method (1964, ref. [3])
            while True:
                e1 = -math.log1p(-np.random.random()) / R  # noqa: NPY002 (numba's generator)
                e2 = -math.log1p(-np.random.random())  # noqa: NPY002
                if e2 + e2 > e1 * e1:
                    break
            x = R + e1
            break
        if _F[i] + np.random.random() * (_F[i + 1] - _F[i]) < math.exp(-0.5 * x * x):  # noqa: NPY002
            break
        k = _bits53(state)  # rejected: a new draw
    return -x if k & 0x100 else x


@nb.njit(**HOT)
def standard_normal_at(state):
    """One standard-normal draw (mean 0, variance 1) from the generator at ``state``
    (:func:`random_state`: numba's seeded generator of this thread)."""
    k = _bits53(state)
    i = k & 0xFF
    j = k >> 9
    if likely(j < _K[i]):
        x = j * _W[i]
        return -x if k & 0x100 else x
    return _slow(k, state)


@nb.njit(**HOT)
def standard_normal():
    """One standard-normal draw (mean 0, variance 1) from numba's seeded generator."""
    return standard_normal_at(random_state())


@nb.njit(cache=True)
def standard_normal_fill(seed, out):
    """Seed numba's generator with ``seed`` (< 0: do not seed) and fill ``out`` with draws.

    Parameters
    ----------
    seed : int
        Seed of numba's generator (as :func:`hdtorque.plant.kernel.sensor_seed`), or < 0
        to go on with the generator's current state.
    out : ndarray of float64, shape (n,)
        Written with n standard-normal draws.

    Examples
    --------
    >>> import numpy as np
    >>> from hdtorque.plant.normal_kernel import standard_normal_fill
    >>> out = np.empty(100_000)
    >>> standard_normal_fill(1, out)
    >>> bool(abs(out.mean()) < 0.02 and abs(out.std() - 1.0) < 0.02)
    True
    """
    if seed >= 0:
        np.random.seed(seed)  # noqa: NPY002
    state = random_state()
    for n in range(out.shape[0]):
        out[n] = standard_normal_at(state)
