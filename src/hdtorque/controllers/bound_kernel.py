"""The anti-windup bound every learned cos/sin pair obeys (``max_feedforward_nm``)."""

import math

import numba as nb

from .layout import P_WMAX

__all__ = ["bound_pair"]


@nb.njit(cache=True, inline="always")
def bound_pair(pf, s, i):
    """Scale the (cos, sin) pair at s[i], s[i+1] back to magnitude pf[P_WMAX] if above."""
    mag = math.sqrt(s[i] * s[i] + s[i + 1] * s[i + 1])
    if mag > pf[P_WMAX]:
        f = pf[P_WMAX] / mag
        s[i] *= f
        s[i + 1] *= f
