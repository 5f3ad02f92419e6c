"""Where a value lies in a grid of the program's floats: the speed grids of the learning gains
(eq. (35)'s per-speed gains) and of the reversal model."""

import numba as nb

__all__ = ["bracket"]


@nb.njit(cache=True, inline="always")
def bracket(pf, off, n, x):
    """Interval and fraction of ``x`` in the increasing grid ``pf[off:off + n]`` (clamped at
    its ends).

    Returns ``(k, k1, frac)``: the value at ``x`` is ``(1 - frac) v[k] + frac v[k1]``;
    ``k1 = k + 1``, except on a grid of one point (``k = k1 = 0``, ``frac = 0``).
    """
    if n == 1 or x <= pf[off]:
        return 0, min(1, n - 1), 0.0
    if x >= pf[off + n - 1]:
        return n - 2, n - 1, 1.0
    k = 0
    while pf[off + k + 1] < x:
        k += 1
    return k, k + 1, (x - pf[off + k]) / (pf[off + k + 1] - pf[off + k])
