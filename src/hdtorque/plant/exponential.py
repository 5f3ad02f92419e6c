"""Tables of the physical actuator's exponential integrator (built once per plant and step).

On each of the three stiffness segments of the series spring (stiffness K_s)
the actuator's equations (:mod:`hdtorque.plant.physical_kernel`) split into a
linear part and the rest::

    x' = A_s x + b u + e_wL a + e_wm g_m(x) + e_wL g_L(x)

A_s holds the drive electronics, the inertias, K_s (theta_m - theta_L), the
damping c (omega_m - omega_L) and the viscous friction; ``a`` is the
dynamometer's acceleration (a clamped or driven load; its ``A_s`` has no load
dynamics). The rest is two accelerations: the motor's
g_m = (t_lin - (1 + theta_ke') t_s - T_c sigma(omega_m / w_s)) / J_m and the
pendulum's g_L = (t_s - t_lin + G sin theta_L) / J_L, t_s the transmitted torque
and t_lin = K_s (theta_m - theta_L) + c (omega_m - omega_L) its linear part:
the kinematic error, Coulomb friction, gravity and the segment's offset.

The step is exponential Adams-Bashforth (the ETD multistep family of Cox and
Matthews, J. Comput. Phys. 176, 2002): the linear part and the command held
over the step (zero-order hold) exactly, the rest by the polynomial through its
values at the last ``EXP_ORDER`` samples, integrated exactly against e^{A(h-s)}::

    x_{n+1} = e^{hA} x_n + h phi_1(hA) (b u + e_wL a) + h sum_j W_j g_{n-j}
    W_j = sum_k c_jk k! phi_{k+1}(hA)

with l_j(s / h) = sum_k c_jk (s / h)^k the Lagrange polynomial of node -j
(phi_k from one matrix exponential of a block matrix). One evaluation of the
right-hand side per step instead of RK4's four.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import scipy.linalg

from .layout import (
    EXP_BA,
    EXP_BU,
    EXP_E,
    EXP_ORDER,
    EXP_STRIDE,
    EXP_W,
    PP_2ZW,
    PP_BM,
    PP_C,
    PP_INV_JL,
    PP_INV_JM,
    PP_K1,
    PP_WE2,
    X_DTM,
    X_THL,
    X_THM,
    X_TM,
    X_WL,
    X_WM,
)

__all__ = ["linear_part", "phi_functions", "adams_weights", "exponential_tables"]


def linear_part(pp: np.ndarray, stiffness: float, clamped: bool) -> tuple[np.ndarray, np.ndarray]:
    """``(A_s, b)`` of the actuator on a segment of series stiffness ``stiffness`` (Nm/rad).

    Examples
    --------
    >>> from hdtorque.plant import PhysicalActuator
    >>> pp = PhysicalActuator().parameter_array()
    >>> A, b = linear_part(pp, 1e4, clamped=True)
    >>> A.shape, float(A[5, 2])  # a clamped load has no load dynamics
    ((6, 6), 0.0)
    """
    ijm, ijl, c, bm = pp[PP_INV_JM], pp[PP_INV_JL], pp[PP_C], pp[PP_BM]
    A = np.zeros((6, 6))
    A[X_TM, X_DTM] = 1.0
    A[X_DTM, X_TM] = -pp[PP_WE2]
    A[X_DTM, X_DTM] = -pp[PP_2ZW]
    A[X_THM, X_WM] = 1.0
    A[X_WM, X_TM] = ijm
    A[X_WM, X_THM] = -stiffness * ijm
    A[X_WM, X_THL] = stiffness * ijm
    A[X_WM, X_WM] = -(c + bm) * ijm
    A[X_WM, X_WL] = c * ijm
    A[X_THL, X_WL] = 1.0
    if not clamped:
        A[X_WL, X_THM] = stiffness * ijl
        A[X_WL, X_THL] = -stiffness * ijl
        A[X_WL, X_WM] = c * ijl
        A[X_WL, X_WL] = -c * ijl
    b = np.zeros(6)
    b[X_DTM] = pp[PP_WE2]
    return A, b


def phi_functions(hA: np.ndarray, kmax: int) -> list[np.ndarray]:
    """``[e^{hA}, phi_1(hA), ..., phi_kmax(hA)]``, phi_k(z) = sum_i z^i / (i + k)!.

    From the exponential of the block matrix [[hA, I, 0..], [0, 0, I, ..], ..]
    (Saad 1992), whose first block row is e^{hA}, phi_1, ..., phi_kmax.

    Examples
    --------
    >>> [round(float(p[0, 0]), 6) for p in phi_functions(np.zeros((1, 1)), 3)]
    [1.0, 1.0, 0.5, 0.166667]
    """
    n = hA.shape[0]
    M = np.zeros((n * (kmax + 1), n * (kmax + 1)))
    M[:n, :n] = hA
    for k in range(kmax):
        M[k * n:(k + 1) * n, (k + 1) * n:(k + 2) * n] = np.eye(n)
    X = scipy.linalg.expm(M)
    return [X[:n, k * n:(k + 1) * n] for k in range(kmax + 1)]


def adams_weights(phi: list[np.ndarray], order: int) -> list[np.ndarray]:
    """``W_j`` (j = 0 .. order-1): (1/h) int_0^h e^{A(h-s)} l_j(s/h) ds, nodes s = -j h.

    Examples
    --------
    >>> w = adams_weights(phi_functions(np.zeros((1, 1)), 2), 2)  # A = 0: classical AB2
    >>> [round(float(x[0, 0]), 6) for x in w]
    [1.5, -0.5]
    """
    # column j of the inverse Vandermonde matrix of the nodes: l_j's coefficients of (s/h)^k
    nodes = -np.arange(order, dtype=float)
    c = np.linalg.inv(np.vander(nodes, order, increasing=True))
    return [sum(c[k, j] * math.factorial(k) * phi[k + 1] for k in range(order))
            for j in range(order)]


def exponential_tables(pp: np.ndarray, h: float, clamped: bool) -> np.ndarray:
    """The integrator's tables for step ``h`` (s): ``EXP_STRIDE`` numbers per segment.

    Layout in :mod:`hdtorque.plant.layout` (``EXP_*``); the kernel is
    :func:`hdtorque.plant.physical_kernel.physical_advance`. Kept for the last few
    plants (a run builds its plant program each time).
    """
    return _tables(pp.tobytes(), float(h), bool(clamped)).copy()


@functools.lru_cache(maxsize=16)
def _tables(pp_bytes: bytes, h: float, clamped: bool) -> np.ndarray:
    pp = np.frombuffer(pp_bytes)
    out = np.zeros(3 * EXP_STRIDE)
    for s in range(3):
        A, b = linear_part(pp, float(pp[PP_K1 + s]), clamped)
        phi = phi_functions(h * A, EXP_ORDER)
        w = adams_weights(phi, EXP_ORDER)
        o = s * EXP_STRIDE
        # by columns: a column's rows side by side, as the W's, so that the kernel's four
        # mechanical rows read each term's four coefficients as one vector
        out[o + EXP_E:o + EXP_E + 36] = phi[0].T.ravel()
        out[o + EXP_BU:o + EXP_BU + 6] = h * phi[1] @ b
        out[o + EXP_BA:o + EXP_BA + 6] = h * phi[1][:, X_WL]
        for j in range(EXP_ORDER):
            out[o + EXP_W + 12 * j:o + EXP_W + 12 * j + 6] = h * w[j][:, X_WM]
            out[o + EXP_W + 12 * j + 6:o + EXP_W + 12 * j + 12] = h * w[j][:, X_WL]
    return out
