"""The bounds every learned quantity and every command obeys; NaN never passes one.

A comparison with NaN is false, so every test below is written as "not
within the bound" (``not (x <= b)``): a NaN or an infinity fails it and is
replaced, never let through (issue 12, item 2).
"""

import math

import numba as nb

from .layout import P_WMAX

__all__ = ["bound_pair", "clamp"]


@nb.njit(cache=True, inline="always")
def bound_pair(pf, s, i):
    """Scale the (cos, sin) pair at s[i], s[i+1] back to magnitude pf[P_WMAX] if above.

    A non-finite pair is set to zero.
    """
    mag = math.sqrt(s[i] * s[i] + s[i + 1] * s[i + 1])
    if not (mag <= pf[P_WMAX]):
        if mag < math.inf:
            f = pf[P_WMAX] / mag
            s[i] *= f
            s[i + 1] *= f
        else:
            s[i] = 0.0
            s[i + 1] = 0.0


@nb.njit(cache=True, inline="always")
def clamp(v, bound):
    """``v`` limited to [-bound, bound]; NaN gives 0."""
    if v <= bound:
        if v >= -bound:
            return v
        return -bound
    if v > bound:
        return bound
    return 0.0
