"""Per-revolution metrics computed as the run goes (no trace needed).

Each completed revolution writes one row of ``rows``. The definitions are
those of :func:`hdtorque.analysis.orders.revolution_metrics` on the recorded
trace (revolution bounds, angle-integrated order amplitudes by the midpoint
rule, mean speed, RMS error); only the rounding differs.

:func:`revolution_step` adds one sample at a time. The simulator's loop does
not call it: it records each sample's angle and error in the accumulator's
buffer (:func:`revolution_record`: two stores and two compares) and
:func:`revolution_fold` adds the buffered samples at once when the angle may
have left the revolution cell (a revolution may have completed: the row is
written at that very sample, and the stop rule sees it), when it has
travelled :data:`FOLD_SPAN` rad since the last fold, or when the buffer is
full. Where the fold happens depends on the trajectory only, not on where a
call of the loop returns (the buffer is kept in the accumulator), so a run
continued call after call gives the same rows as one call. The fold is a
loop over the samples that the compiler vectorizes: sin and cos of each
midpoint angle are one rotation (its series, exact to rounding within
:data:`FOLD_SPAN` and a sample) from libm's at the fold's first midpoint,
and the sums are reassociated (a few ulp from :func:`revolution_step`'s).

Row layout: ``[start, stop, mean_speed_rps, rms_error_nm, amp(order 1..n)]``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from .._branch import likely
from .._jit import ERROR_MODEL, NONNEG
from ..plant.physical_kernel import INV_FACTORIAL, sincos_near

__all__ = ["FOLD_BUFFER", "FOLD_SPAN", "N_ROW_FIXED", "metrics_state", "revolution_fold",
           "revolution_record", "revolution_step", "rows_to_metrics"]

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
M_CAP = 17    # samples the buffer holds (its first slot is the sample before them)
M_NB = 18     # samples in the buffer now
M_LO = 19     # angles within [lo, hi) are surely in cell M_CELL and within FOLD_SPAN of
M_HI = 20     # the last folded sample (no fold needed for them)
M_ACC = 21    # (cos, sin) sums per order, then a fold's scratch (2 n + 3), then the buffer:
#               q_m (1 + cap), then e (1 + cap)
N_ROW_FIXED = 4
#: Samples the buffer holds: a fold every 256 samples at most.
FOLD_BUFFER = 256
#: Angle (rad) after which the loop folds (the midpoints' rotation from the fold's first one
#: stays within ``_SERIES_MAX``).
FOLD_SPAN = 0.5
_SERIES_MAX = 0.75  # |d| up to which the series of sin d and cos d below are exact to rounding


def metrics_state(n_orders: int = 6, n_buffer: int = FOLD_BUFFER) -> np.ndarray:
    """A fresh accumulator for orders 1 to ``n_orders``, its buffer ``n_buffer`` samples."""
    m = np.zeros(M_ACC + 4 * n_orders + 3 + 2 * (n_buffer + 1))
    m[M_NORD] = n_orders
    m[M_QM] = np.nan
    m[M_CAP] = n_buffer
    m[M_LO] = np.inf  # the first sample folds
    m[M_HI] = -np.inf
    return m


@nb.njit(cache=True, inline="always")
def _boundary(m, rows, n_rows, k, t, q, e, cell):
    """Sample ``k`` (time ``t``, angle ``q``, error ``e``) entered revolution cell ``cell``:
    write the row of the revolution it completes, if any, and start the next one. Returns
    the rows written so far, ``-1`` (and nothing changed) when ``rows`` is full."""
    nord = int(m[M_NORD])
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
    for j in range(2 * nord):
        m[M_ACC + j] = 0.0
    return n_rows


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
        n_rows = _boundary(m, rows, n_rows, k, t, q, e, cell)
        if n_rows < 0:
            return -1
        m[M_QM] = np.nan  # the next midpoint calls sin and cos
    m[M_CELL] = cell
    m[M_QP] = q
    m[M_EP] = e
    return n_rows


@nb.njit(cache=True, inline="always")
def _buffer(m):
    """Offset of the sample buffer in accumulator ``m``."""
    return M_ACC + 4 * int(m[M_NORD]) + 3


@nb.njit(cache=True, inline="always")
def revolution_record(m, rows, n_rows, k, q, e, dt):
    """Record sample ``k`` (angle rad, error Nm) in the buffer, folding when needed.

    Returns the rows written so far, ``-1`` when a revolution completed but
    ``rows`` is full (as :func:`revolution_step`).
    """
    n = int(m[M_NB]) + 1
    b = _buffer(m)
    m[(b + n) & NONNEG] = q
    m[(b + 1 + int(m[M_CAP]) + n) & NONNEG] = e
    m[M_NB] = n
    if likely(q >= m[M_LO] and q < m[M_HI] and n < m[M_CAP]):  # (NaN folds)
        return n_rows
    return revolution_fold(m, rows, n_rows, k, dt)


_F = INV_FACTORIAL  # 1 / n! (products, not divisions)


@nb.njit(cache=True, inline="always")
def _sincos_series(d):
    """sin d, cos d for |d| <= 0.75 (the first term left out is below 3e-17)."""
    d2 = d * d
    sd = d * (1.0 - d2 * (_F[3] - d2 * (_F[5] - d2 * (_F[7] - d2 * (_F[9] - d2 * (
        _F[11] - d2 * (_F[13] - d2 * _F[15])))))))
    cd = 1.0 - d2 * (0.5 - d2 * (_F[4] - d2 * (_F[6] - d2 * (_F[8] - d2 * (_F[10] - d2 * (
        _F[12] - d2 * (_F[14] - d2 * _F[16])))))))
    return sd, cd


@nb.njit(cache=True, inline="always")
def _pair(qb, eb, j):
    """The pair (j - 1, j) of the buffer by the midpoint rule: e_j, |dq|, the weight
    e_mid |dq| and the midpoint angle (as :func:`revolution_step`)."""
    q = qb[j]
    qp = qb[j - 1]
    e = eb[j]
    dq = abs(q - qp)
    return e, dq, 0.5 * (e + eb[j - 1]) * dq, 0.5 * (q + qp)


# the sums reassociated, so that the samples' loop vectorizes (its result a few ulp from the
# sample-by-sample sums); NaN and inf keep their meaning (no "nnan", "ninf")
_FOLD_MATH = {"reassoc", "contract", "nsz"}


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, fastmath=_FOLD_MATH)
def _fold_sums6(qb, eb, n, qa, sa, ca, out):
    """Sums over the buffered pairs 1..n of 6 orders (``out[0:12]``), the angle travelled
    (``out[12]``), e^2 (``out[13]``) and the midpoints beyond the series' range (``out[14]``)."""
    a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = a8 = a9 = a10 = a11 = 0.0
    length = 0.0
    e2 = 0.0
    far = 0.0
    for j in range(1, n + 1):
        e, dq, w, qm = _pair(qb, eb, j)
        d = qm - qa
        far += 1.0 if abs(d) > _SERIES_MAX else 0.0
        sd, cd = _sincos_series(d)
        s1 = sa * cd + ca * sd
        c1 = ca * cd - sa * sd
        c2, s2 = c1 * c1 - s1 * s1, 2.0 * s1 * c1
        c3, s3 = c2 * c1 - s2 * s1, s2 * c1 + c2 * s1
        c4, s4 = c2 * c2 - s2 * s2, 2.0 * s2 * c2
        c5, s5 = c4 * c1 - s4 * s1, s4 * c1 + c4 * s1
        c6, s6 = c3 * c3 - s3 * s3, 2.0 * s3 * c3
        a0 += w * c1
        a1 += w * s1
        a2 += w * c2
        a3 += w * s2
        a4 += w * c3
        a5 += w * s3
        a6 += w * c4
        a7 += w * s4
        a8 += w * c5
        a9 += w * s5
        a10 += w * c6
        a11 += w * s6
        length += dq
        e2 += e * e
    out[0], out[1], out[2], out[3], out[4], out[5] = a0, a1, a2, a3, a4, a5
    out[6], out[7], out[8], out[9], out[10], out[11] = a6, a7, a8, a9, a10, a11
    out[12] = length
    out[13] = e2
    out[14] = far


@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False)
def _fold_sums(qb, eb, n, nord, out):
    """:func:`_fold_sums6`'s sums for any number of orders, sample by sample with libm's sin
    and cos of every midpoint (orders other than 6, and midpoints beyond the series)."""
    for j in range(2 * nord + 2):
        out[j] = 0.0
    for j in range(1, n + 1):
        e, dq, w, qm = _pair(qb, eb, j)
        s1, c1 = math.sin(qm), math.cos(qm)
        ck, sk = c1, s1
        for i in range(nord):
            out[2 * i] += w * ck
            out[2 * i + 1] += w * sk
            ck, sk = ck * c1 - sk * s1, sk * c1 + ck * s1
        out[2 * nord] += dq
        out[2 * nord + 1] += e * e


# COLD (called once per fold, not inlined into the loop)
@nb.njit(cache=True, error_model=ERROR_MODEL, _nrt=False, forceinline=False)
def revolution_fold(m, rows, n_rows, k, dt):
    """Add the buffered samples (the last one is sample ``k``) as :func:`revolution_step` would.

    Every buffered sample but the last lies within the revolution cell of
    the fold before (the loop's bounds), so only the last may complete a
    revolution; its pair still counts in the revolution it ends, as in
    :func:`revolution_step`. Returns the rows written so far, or ``-1`` when
    a revolution completed but ``rows`` is full.
    """
    nord = int(m[M_NORD])
    cap = int(m[M_CAP])
    b = _buffer(m)
    qb = m[b:b + cap + 1]
    eb = m[b + cap + 1:b + 2 * cap + 2]
    n = int(m[M_NB])
    m[M_NB] = 0.0
    if n == 0:
        return n_rows
    q = qb[n]
    e = eb[n]
    if m[M_INIT] == 0.0:  # the run's first sample (it is alone in the buffer: bounds empty)
        m[M_INIT] = 1.0
        m[M_CELL] = np.floor(q / TWO_PI)
        n = 0
    elif m[M_HAVE] == 1.0:
        qb[0] = m[M_QP]  # the pair (k - n, k - n + 1) first
        eb[0] = m[M_EP]
        scratch = m[M_ACC + 2 * nord:M_ACC + 4 * nord + 3]
        if nord == 6:
            qa = 0.5 * (qb[0] + qb[1])
            _fold_sums6(qb, eb, n, qa, math.sin(qa), math.cos(qa), scratch)
            if scratch[14] > 0.0:  # (a sample travelled beyond the span: a fast run)
                _fold_sums(qb, eb, n, nord, scratch)
        else:
            _fold_sums(qb, eb, n, nord, scratch)
        for j in range(2 * nord):
            m[M_ACC + j] += scratch[j]
        m[M_LEN] += scratch[2 * nord]
        m[M_E2] += scratch[2 * nord + 1]
        m[M_N] += n
    cell = np.floor(q / TWO_PI)
    if n > 0 and cell != m[M_CELL]:
        n_rows = _boundary(m, rows, n_rows, k, k * dt, q, e, cell)
        if n_rows < 0:
            return -1
    m[M_CELL] = cell
    m[M_QP] = q
    m[M_EP] = e
    # the next fold: before q_m may leave this cell (a margin of 1e-9 revolution, far beyond
    # the rounding of q / 2 pi for |cell| < 1e5) or travels FOLD_SPAN from here
    if abs(cell) < 1e5:
        m[M_LO] = max((cell + 1e-9) * TWO_PI, q - FOLD_SPAN)
        m[M_HI] = min((cell + 1.0 - 1e-9) * TWO_PI, q + FOLD_SPAN)
    else:  # (and NaN) every sample folds
        m[M_LO] = np.inf
        m[M_HI] = -np.inf
    return n_rows


def rows_to_metrics(rows: np.ndarray) -> list:
    """:class:`~hdtorque.analysis.orders.RevolutionMetrics` of the rows written."""
    from ..analysis.orders import RevolutionMetrics

    nord = rows.shape[1] - N_ROW_FIXED
    return [RevolutionMetrics(i, int(r[0]), int(r[1]), r[2],
                              {m + 1: r[N_ROW_FIXED + m] for m in range(nord)}, r[3])
            for i, r in enumerate(rows.tolist())]  # Python floats: no numpy scalar per field
