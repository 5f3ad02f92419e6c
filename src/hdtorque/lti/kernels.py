"""Compiled one-sample and whole-array steps of discrete state-space filters.

A filter bank stores several SISO filters padded to a common order, so that a
controller kernel can step any of them by index with no allocation:
``A[f]`` is (nmax, nmax), ``B[f]``, ``C[f]``, ``X[f]`` are (nmax,), ``D[f]``
scalar, ``order[f]`` the true order.

``A[f]`` holds the transition matrix by columns: ``A[f, j, i]`` is a_ij, so that
the coefficients of x_j in the rows of x <- A x + B u are side by side and a
fourth-order update is four vector products (:mod:`hdtorque._simd`).
:func:`transition_matrix` gives a filter's matrix back.
"""

import numba as nb
import numpy as np

from .._branch import likely
from .._jit import ERROR_MODEL, HOT
from .._simd import mul4, mul_add4, store4

__all__ = ["bank_step", "bank_output", "bank_update", "filter_run", "make_bank",
           "transition_matrix"]


# HOT (compiled once, inlined by LLVM), not numba-inlined: every call site of a numba-inlined
# bank was typed anew (the IMC loop's six updates were a fifth of its cold compile)
@nb.njit(**HOT)
def bank_output(A, B, C, D, order, X, f, u):
    """Output y = C x + D u of filter ``f`` without advancing its state."""
    y = D[f] * u
    n = order[f]
    if likely(n == 4):  # every controller filter today: written out, the sums in the loop's order
        return (((y + C[f, 0] * X[f, 0]) + C[f, 1] * X[f, 1]) + C[f, 2] * X[f, 2]
                + C[f, 3] * X[f, 3])
    for i in range(n):
        y += C[f, i] * X[f, i]
    return y


@nb.njit(**HOT)
def bank_update(A, B, C, D, order, X, f, u, tmp):
    """Advance filter ``f``: x <- A x + B u (``tmp`` is scratch of length nmax)."""
    n = order[f]
    if likely(n == 4):  # every controller filter today: the four rows as one vector per term (no
        # scratch round trip), each row's sum in the order of the loop below
        nmax = B.shape[1]
        fo = f * nmax
        ao = fo * nmax
        x0 = X[f, 0]
        x1 = X[f, 1]
        x2 = X[f, 2]
        x3 = X[f, 3]
        store4(X, fo, mul_add4(mul_add4(mul_add4(mul_add4(mul4(
            B, fo, u), A, ao, x0), A, ao + nmax, x1), A, ao + 2 * nmax, x2),
            A, ao + 3 * nmax, x3))
        return
    for i in range(n):
        acc = B[f, i] * u
        for j in range(n):
            acc += A[f, j, i] * X[f, j]  # (by columns: a_ij)
        tmp[i] = acc
    for i in range(n):
        X[f, i] = tmp[i]


@nb.njit(cache=True, inline="always")
def bank_step(A, B, C, D, order, X, f, u, tmp):
    """One sample of filter ``f``: returns y[k], then advances the state."""
    y = bank_output(A, B, C, D, order, X, f, u)
    bank_update(A, B, C, D, order, X, f, u, tmp)
    return y


# no refcounting in the loop; scratch passed in
@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False)
def filter_run(A, B, C, D, order, X, f, u, y, tmp):
    """Run filter ``f`` over the array ``u`` into ``y``, continuing from its state."""
    for k in range(u.shape[0]):
        y[k] = bank_step(A, B, C, D, order, X, f, u[k], tmp)


def make_bank(realizations):
    """Pack :class:`~hdtorque.lti.DiscreteLTI` objects into bank arrays.

    Returns
    -------
    tuple
        ``(A, B, C, D, order)`` arrays; the state array is ``np.zeros_like(B)``.
    """
    nmax = max([1] + [r.order for r in realizations])
    nf = max(1, len(realizations))
    A = np.zeros((nf, nmax, nmax))
    B = np.zeros((nf, nmax))
    C = np.zeros((nf, nmax))
    D = np.zeros(nf)
    order = np.zeros(nf, np.int64)
    for f, r in enumerate(realizations):
        n = r.order
        A[f, :n, :n] = np.asarray(r.A).T  # by columns (see the module notes)
        B[f, :n] = r.B
        C[f, :n] = r.C
        D[f] = r.D
        order[f] = n
    return A, B, C, D, order


def transition_matrix(A, order, f) -> np.ndarray:
    """The transition matrix of filter ``f`` of a bank (``A`` stores it by columns), (n, n)."""
    n = int(order[f])
    return np.ascontiguousarray(A[f, :n, :n].T)
