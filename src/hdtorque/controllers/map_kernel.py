"""Compiled speed-indexed map of learned Fourier weights (``dob-rlc-pc``).

The map holds, per speed bin, the cos/sin weights of every learned order,
learned at that |motor speed|. After each revolution the freshly updated
weights are stored at the revolution's mean speed: each of the two
neighbouring bins moves toward them by its interpolation weight (an empty bin
takes them as they are). An exact fit through successive nearby speeds would
amplify their differences into the bins and diverge; the weighted average
cannot. Weights are read at a speed by interpolating between the two nearest
learned bins around it; where the map has not learned both sides of that
speed it gives no value. Across a gap of more than one empty bin between
the two (a speed the drive only ramps through), the interpolated quantity
is the weights over the speed squared: the feedforward that cancels a
kinematic error of a fixed angle amplitude grows as the drive's motor-side
impedance N J_m s^2 (clamped load: the ratio of the error's path to the
command's), so a feedforward of one angle amplitude and phase at both learned
speeds is read exactly in between (the cos/sin weights over the speed squared
are interpolated on a line, so magnitude and phase follow that chord, not a
linear law). The map belongs to one direction of rotation; a reversal clears it.

Layout in the state array: the blocks ``map_weights`` and ``map_flags`` of
:mod:`hdtorque.controllers.schema`.
"""

import math

import numba as nb

from .layout import (
    I_NMAP,
    I_NORD,
    P_MAP_HI,
    P_MAP_LO,
    S_MAP_SIGN,
    len_map_flags,
    len_map_weights,
    off_map_flags,
    off_map_weights,
)

__all__ = ["map_bin_width", "map_store", "map_lookup", "map_clear"]


@nb.njit(cache=True, inline="always")
def map_bin_width(pf, pi):
    """Width of one speed bin, rad/s."""
    return (pf[P_MAP_HI] - pf[P_MAP_LO]) / pi[I_NMAP]


@nb.njit(cache=True, inline="always")
def _position(pf, pi, speed):
    nb_ = pi[I_NMAP]
    x = (abs(speed) - pf[P_MAP_LO]) / map_bin_width(pf, pi) - 0.5
    if not x > 0.0:  # also NaN
        return 0.0
    return min(x, nb_ - 1.0)


@nb.njit(cache=True, inline="always")
def map_clear(pi, s):
    """Forget the map (all bins empty)."""
    off = off_map_weights(pi)
    n = len_map_weights(pi) + len_map_flags(pi)
    for k in range(n):
        s[off + k] = 0.0
    s[S_MAP_SIGN] = 0.0


@nb.njit(cache=True, inline="always")
def _map_layout(pi):
    """Bins, weights per bin, start of the weights and of the fill flags."""
    return pi[I_NMAP], 2 * pi[I_NORD], off_map_weights(pi), off_map_flags(pi)


@nb.njit(cache=True, inline="always")
def map_store(pf, pi, s, speed, w_off):
    """Store the live weights ``s[w_off:w_off+2M]`` as the value of the map at ``speed``."""
    nbins, nw, off, flags = _map_layout(pi)
    sign = 1.0 if speed >= 0.0 else -1.0
    if s[S_MAP_SIGN] != sign:
        map_clear(pi, s)
        s[S_MAP_SIGN] = sign
    x = _position(pf, pi, speed)
    b0 = min(int(math.floor(x)), nbins - 2) if nbins > 1 else 0
    frac = x - b0 if nbins > 1 else 0.0
    b1 = b0 + 1 if nbins > 1 else 0
    for b, h in ((b0, 1.0 - frac), (b1, frac)):
        if s[flags + b] == 0.0:
            for k in range(nw):
                s[off + b * nw + k] = s[w_off + k]
            s[flags + b] = 1.0
        elif h > 0.0:
            for k in range(nw):
                s[off + b * nw + k] += h * (s[w_off + k] - s[off + b * nw + k])
        if b1 == b0:
            break


@nb.njit(cache=True, inline="always")
def map_lookup(pf, pi, s, speed, w_off):
    """Write the map's prediction at ``speed`` into the live weights; False if empty.

    Linear between the nearest learned bins below and above ``speed`` when at most one
    empty bin lies between them, else linear in the weights over the squared bin centres,
    scaled back by ``speed`` squared (the module's notes); False where either side is empty.
    """
    nbins, nw, off, flags = _map_layout(pi)
    sign = 1.0 if speed >= 0.0 else -1.0
    if s[S_MAP_SIGN] != sign:
        return False
    x = _position(pf, pi, speed)
    lo = int(math.floor(x))
    bl = -1
    for b in range(min(lo, nbins - 1), -1, -1):
        if s[flags + b] != 0.0:
            bl = b
            break
    bu = -1
    for b in range(lo + 1, nbins):
        if s[flags + b] != 0.0:
            bu = b
            break
    if bl < 0 or bu < 0:
        return False
    t = (x - bl) / (bu - bl)
    if bu - bl <= 2:
        for k in range(nw):
            va = s[off + bl * nw + k]
            vc = s[off + bu * nw + k]
            s[w_off + k] = va + t * (vc - va)
        return True
    # a gap between learned bins: interpolate the weights over the speed squared (the
    # feedforward that cancels a kinematic error of fixed angle grows as the motor-side
    # impedance N J_m s^2 of the clamped drive), scaled back at this speed
    width = map_bin_width(pf, pi)
    cl = pf[P_MAP_LO] + (bl + 0.5) * width
    cu = pf[P_MAP_LO] + (bu + 0.5) * width
    cv = pf[P_MAP_LO] + (x + 0.5) * width
    v2 = cv * cv
    for k in range(nw):
        va = s[off + bl * nw + k] / (cl * cl)
        vc = s[off + bu * nw + k] / (cu * cu)
        s[w_off + k] = v2 * (va + t * (vc - va))
    return True
