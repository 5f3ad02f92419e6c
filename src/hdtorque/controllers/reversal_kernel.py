"""At a first reversal, the other direction's store predicted from this one (compiled).

The model (:mod:`.reversal_model`) gives per (|speed|, order) the ratio
``c_- / c_+ = (a0 + tau a1) / (b0 + tau b1)`` of a store's coefficient
``c = w_a - j w_b`` turning back to turning forward; the kernels here apply it
(or its inverse, turning back) at the direction's last steady speed
(``S_STEADY_SPEED``) and the last valid reference (``S_VALID_R``), interpolated
linearly in |speed| (held beyond the grid). A table's orders 1..``NRORD`` are
its discrete Fourier bins over the cells; its other bins and its mean keep the
mirror's rule (the mean negated). A ratio whose magnitude is beyond
:data:`REV_MAX_RATIO` or below its inverse (near a zero of ``a0 + tau a1`` or
``b0 + tau b1``; non-finite) is the mirror's, 1.
"""

import math

import numba as nb

from .._jit import COLD
from .bound_kernel import bound_pair, clamp
from .grid_kernel import bracket
from .layout import (
    I_NGRID,
    I_NORD,
    I_NREV,
    I_NRORD,
    P_WMAX,
    S_STEADY_SPEED,
    S_VALID_R,
    off_rev_model,
    off_rev_speeds,
    off_weights_other,
    off_weights_steady,
)

__all__ = ["REV_MAX_RATIO", "reversal_ratio", "predict_table", "predict_weights"]

TWO_PI = 2.0 * math.pi
#: Largest |ratio| (and 1 / the smallest) the prediction applies (beyond: the mirror, 1). On
#: the built-in actuator |ratio| and its inverse stay within 4.02 over the model's grid at every
#: reference the guard lets through (|r| <= max_measurement_nm, 120 Nm; 1.59 at 10 Nm); a larger
#: one comes from a reference near a zero of conj(w*_-) or w*_+, where the model predicts nothing
REV_MAX_RATIO = 8.0


@nb.njit(cache=True, inline="always")
def _lerp(pf, lo, hi, i, frac):
    return (1.0 - frac) * pf[lo + i] + frac * pf[hi + i]


@nb.njit(**COLD)  # once per reversal
def reversal_ratio(pf, pi, s, j, to_back):
    """``(re, im)`` of the ratio of order ``j`` (index) from this direction's store to the
    other's: ``c_- / c_+`` turning forward (``to_back``), its inverse turning back."""
    sp = s[S_STEADY_SPEED]
    if not (sp > 0.0):  # no steady revolution recorded (a state saved before the model): mirror
        return 1.0, 0.0
    k, k1, frac = bracket(pf, off_rev_speeds(pi), pi[I_NREV], sp)
    lo = off_rev_model(pi) + 8 * (k * pi[I_NRORD] + j)  # a0, a1, b0, b1 (re, im)
    hi = off_rev_model(pi) + 8 * (k1 * pi[I_NRORD] + j)
    tau = s[S_VALID_R]
    nr = _lerp(pf, lo, hi, 0, frac) + tau * _lerp(pf, lo, hi, 2, frac)
    ni = _lerp(pf, lo, hi, 1, frac) + tau * _lerp(pf, lo, hi, 3, frac)
    dr = _lerp(pf, lo, hi, 4, frac) + tau * _lerp(pf, lo, hi, 6, frac)
    di = _lerp(pf, lo, hi, 5, frac) + tau * _lerp(pf, lo, hi, 7, frac)
    if not to_back:
        nr, ni, dr, di = dr, di, nr, ni
    den = dr * dr + di * di
    if not (den > 0.0):  # (a model of zeros: the mirror)
        return 1.0, 0.0
    rr = (nr * dr + ni * di) / den
    ri = (ni * dr - nr * di) / den
    mag2 = rr * rr + ri * ri
    if not (REV_MAX_RATIO ** -2 <= mag2 <= REV_MAX_RATIO ** 2):  # (NaN, inf too): the mirror
        return 1.0, 0.0
    return rr, ri


@nb.njit(**COLD)  # once per reversal
def predict_weights(pf, pi, s, to_back):
    """``weights_other`` <- ``weights_steady`` with each order's pair times its ratio."""
    oth = off_weights_other(pi)
    st = off_weights_steady(pi)
    for j in range(pi[I_NORD]):
        rr, ri = reversal_ratio(pf, pi, s, j, to_back)
        wa = s[st + 2 * j]
        wb = s[st + 2 * j + 1]
        # c = wa - j wb; c' = R c = (rr wa + ri wb) - j (rr wb - ri wa)
        s[oth + 2 * j] = rr * wa + ri * wb
        s[oth + 2 * j + 1] = rr * wb - ri * wa
        bound_pair(pf, s, oth + 2 * j)


@nb.njit(**COLD)  # once per reversal
def predict_table(pf, pi, s, st, oth, to_back):
    """``table_other`` (at ``oth``) <- the table ``st`` with its mean negated and its bins
    1..``NRORD`` times their ratios (the cells at the angles ``2 pi (i + 1/2) / n``)."""
    n = pi[I_NGRID]
    mean = 0.0
    for i in range(n):
        mean += s[st + i]
    mean /= n
    for i in range(n):
        s[oth + i] = s[st + i] - 2.0 * mean
    for j in range(pi[I_NRORD]):
        m = j + 1
        rr, ri = reversal_ratio(pf, pi, s, j, to_back)
        xr = 0.0  # X = sum x e^{-j m 2 pi i / n}
        xi = 0.0
        for i in range(n):
            a = TWO_PI * m * i / n
            xr += s[st + i] * math.cos(a)
            xi -= s[st + i] * math.sin(a)
        # the change (R - 1) X, back to the cells: (2 / n) Re(dX e^{j m 2 pi i / n})
        dr = (rr - 1.0) * xr - ri * xi
        di = (rr - 1.0) * xi + ri * xr
        for i in range(n):
            a = TWO_PI * m * i / n
            s[oth + i] += 2.0 / n * (dr * math.cos(a) - di * math.sin(a))
    for i in range(n):
        s[oth + i] = clamp(s[oth + i], pf[P_WMAX])
