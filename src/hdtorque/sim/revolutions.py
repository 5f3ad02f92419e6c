"""Per-revolution metrics computed as the run goes (no trace needed).

The compiled loop calls :func:`revolution_step` once per sample with the
time, the motor angle and the tracking error; each completed revolution
writes one row of ``rows``. The definitions are those of
:func:`hdtorque.analysis.orders.revolution_metrics` on the recorded trace
(revolution bounds, angle-integrated order amplitudes, mean speed, RMS
error); only the rounding differs: the sums run in sample order and sin / cos
of the midpoint angle are rotated on from the previous sample (a few ulp).

Row layout: ``[start, stop, mean_speed_rps, rms_error_nm, amp(order 1..n)]``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .._jit import ERROR_MODEL
from ..plant.physical_kernel import sincos_near

__all__ = ["N_ROW_FIXED", "metrics_state", "revolution_step", "rows_to_metrics"]

TWO_PI = 2.0 * math.pi

# accumulator layout
M_NORD = 0    # orders 1..n reported
M_INIT = 1    # 1 once the first sample is in
M_CELL = 2    # floor(q / 2 pi) of the previous sample
M_HAVE = 3    # 1 once a boundary was crossed (a revolution may be under way)
M_ENTRY = 4   # the boundary it was entered by
M_CELLA = 5   # cell just after that crossing
M_A = 6       # sample index of that crossing
M_TA = 7
M_QA = 8
M_LEN = 9     # angle travelled, rad
M_E2 = 10     # sum of e^2
M_N = 11      # samples since the crossing (inclusive)
M_QP = 12     # previous sample's q and e
M_EP = 13
M_QM = 14     # previous midpoint angle and its sin, cos (rotated on, re-anchored
M_SM = 15     # by sin / cos at every revolution boundary)
M_CM = 16
M_ACC = 17    # (cos, sin) sums per order
N_ROW_FIXED = 4


def metrics_state(n_orders: int = 6) -> np.ndarray:
    """A fresh accumulator for orders 1 to ``n_orders``."""
    m = np.zeros(M_ACC + 2 * n_orders)
    m[M_NORD] = n_orders
    m[M_QM] = np.nan
    return m


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, forceinline=True)
def revolution_step(m, rows, n_rows, k, t, q, e):
    """Add sample ``k`` (time s, angle rad, error Nm); returns the rows written so far.

    Returns ``-1`` when a revolution completed but ``rows`` is full.
    """
    nord = int(m[M_NORD])
    cell = np.floor(q / TWO_PI)
    if m[M_INIT] == 0.0:
        m[M_INIT] = 1.0
        m[M_CELL] = cell
        m[M_QP] = q
        m[M_EP] = e
        return n_rows
    if m[M_HAVE] == 1.0:  # the pair (k-1, k) by the midpoint rule, as order_amplitudes
        dq = abs(q - m[M_QP])
        xm = 0.5 * (e + m[M_EP])
        qm = 0.5 * (q + m[M_QP])
        m[M_LEN] += dq
        m[M_E2] += e * e
        m[M_N] += 1.0
        s1, c1 = sincos_near(qm, m[M_QM], m[M_SM], m[M_CM])
        m[M_QM] = qm
        m[M_SM] = s1
        m[M_CM] = c1
        ck, sk = c1, s1
        w = xm * dq
        for j in range(nord):
            m[M_ACC + 2 * j] += w * ck
            m[M_ACC + 2 * j + 1] += w * sk
            ck, sk = ck * c1 - sk * s1, sk * c1 + ck * s1
    if cell != m[M_CELL]:
        boundary = cell if cell > m[M_CELL] else cell + 1.0  # the last boundary crossed
        if m[M_HAVE] == 1.0 and m[M_ENTRY] != boundary and abs(cell - m[M_CELLA]) == 1.0:
            if n_rows >= rows.shape[0]:
                return -1
            rows[n_rows, 0] = m[M_A]
            rows[n_rows, 1] = k
            dur = t - m[M_TA]
            rows[n_rows, 2] = abs(q - m[M_QA]) / TWO_PI / dur if dur > 0 else 0.0
            rows[n_rows, 3] = math.sqrt(m[M_E2] / m[M_N])
            g = 2.0 / m[M_LEN]
            for j in range(nord):
                rows[n_rows, N_ROW_FIXED + j] = math.hypot(g * m[M_ACC + 2 * j],
                                                           g * m[M_ACC + 2 * j + 1])
            n_rows += 1
        m[M_HAVE] = 1.0
        m[M_ENTRY] = boundary
        m[M_CELLA] = cell
        m[M_A] = k
        m[M_TA] = t
        m[M_QA] = q
        m[M_LEN] = 0.0
        m[M_E2] = e * e
        m[M_N] = 1.0
        m[M_QM] = np.nan  # the next midpoint calls sin and cos
        for j in range(2 * nord):
            m[M_ACC + j] = 0.0
    m[M_CELL] = cell
    m[M_QP] = q
    m[M_EP] = e
    return n_rows


def rows_to_metrics(rows: np.ndarray) -> list:
    """:class:`~hdtorque.analysis.orders.RevolutionMetrics` of the rows written."""
    from ..analysis.orders import RevolutionMetrics

    nord = rows.shape[1] - N_ROW_FIXED
    return [RevolutionMetrics(i, int(r[0]), int(r[1]), r[2],
                              {m + 1: r[N_ROW_FIXED + m] for m in range(nord)}, r[3])
            for i, r in enumerate(rows.tolist())]  # Python floats: no numpy scalar per field
