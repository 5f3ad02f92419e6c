"""Compiled online estimate of the learning-loop gain per order (``dob-rlc-pc``, issue 14).

Over one revolution the learned component of order m obeys, eq. (35) with a
complex gain, ``theta = -G_d W + lambda`` (W = w_a - j w_b the weights the
revolution applied, theta = a - j b the DOB's order-m coefficient of
eq. (12)). Between two revolutions at the same speed lambda is the same, so
the learner's own weight change is an excitation whose answer is measured:

    -K (theta_i - theta_{i-1}) = L (W_i - W_{i-1}),   L = K G_d,

K the design's learning gain at that speed (the table of
:mod:`.kinds.dob_rlc_pc`), L the *learning-loop gain* the update
``W <- W + K theta`` contracts with (rate ``|1 - L|``; the design assumes
``L0 = K G_d,n`` of the nominal P_n, ``gamma`` for its inverse).

Per (speed bin, order) ``L`` is estimated by complex scalar recursive least
squares with forgetting (Pigg and Bodson 2010 estimate the plant's response
at the disturbance frequency the same way), started from ``L0`` with the
prior covariance ``P_EST_P0``. Rules, in this order:

* only pairs of consecutive revolutions in one direction and at nearly one
  speed (``P_EST_DSPEED``) are used (the estimate of the bin of the second),
  and only when the weight change is excitation, ``|W_i - W_{i-1}| >=
  P_EST_MIN_DW`` (a dead zone: no drift where the learner has converged),
  and the order's own (at least :data:`OWN_STEP` of the largest change of
  any order: the orders couple through the gear's nonlinearity);
* the covariance never grows above the prior;
* the estimate's phase moves by at most ``P_EST_PHASE`` per revolution (a
  clipped step leaves the covariance as it was) and its magnitude stays
  within ``[P_EST_LO, P_EST_HI] |L0|``;
* once the covariance falls below ``P_EST_CONF P_EST_P0`` the bin is
  confident (latched until reset) and the update's gain becomes the
  phase-compensated inverse of the estimate, ``K |L0| / L_hat`` (= gamma /
  G_hat on the nominal inverse); before, the design's K.

A converged order (the learner's step below ``P_EST_DITHER``) can be kept
excited by a probing kick of ``P_EST_DITHER`` Nm on its weights, turning by
90 degrees each revolution (off by default: it costs ripple).
"""

import math

import numba as nb

from .layout import (
    I_NEST,
    I_NORD,
    P_EST_CONF,
    P_EST_DITHER,
    P_EST_DSPEED,
    P_EST_FORGET,
    P_EST_HI,
    P_EST_LO,
    P_EST_MIN_DW,
    P_EST_P0,
    P_EST_PHASE,
    P_MAP_HI,
    P_MAP_LO,
    S_EST_HAVE,
    S_EST_SPEED,
    S_NUPD,
    off_est_conf,
    off_est_cov,
    off_est_gain,
    off_est_prev,
    off_est_prior,
    off_weights,
)

__all__ = ["est_bin", "est_consistent", "est_max_step", "est_observe", "est_gain", "est_dither",
           "est_done", "OWN_STEP"]

#: A pair teaches an order only when its weight change is at least this fraction of the
#: largest change of any order over the same revolution.
OWN_STEP = 0.5


@nb.njit(cache=True, inline="always")
def est_bin(pf, pi, speed):
    """Nearest estimator bin of |speed| (bins of equal width over the map's speed range)."""
    n = pi[I_NEST]
    if n <= 1:
        return 0
    x = (abs(speed) - pf[P_MAP_LO]) / ((pf[P_MAP_HI] - pf[P_MAP_LO]) / n) - 0.5
    if not x > 0.0:  # also NaN
        return 0
    return min(int(x + 0.5), n - 1)


@nb.njit(cache=True, inline="always")
def est_consistent(pf, pi, s, speed):
    """True when the last revolution (stored in est_prev) pairs with this one."""
    prev = s[S_EST_SPEED]
    if s[S_EST_HAVE] == 0.0 or prev * speed <= 0.0:
        return False
    return abs(abs(speed) - abs(prev)) <= pf[P_EST_DSPEED] * abs(speed)


@nb.njit(cache=True, inline="always")
def _step(pi, s, j, sgn):
    """|W_i - W_{i-1}| of order j (the stored weights are in the direction's convention)."""
    w = off_weights(pi) + 2 * j
    pv = off_est_prev(pi) + 4 * j
    return math.hypot(s[w] - s[pv + 2], -s[w + 1] * sgn - s[pv + 3])


@nb.njit(cache=True, inline="always")
def est_max_step(pi, s, speed):
    """Largest weight change of any order since the last revolution, Nm."""
    sgn = 1.0 if speed >= 0.0 else -1.0
    out = 0.0
    for j in range(pi[I_NORD]):
        out = max(out, _step(pi, s, j, sgn))
    return out


@nb.njit(cache=True, inline="always")
def est_observe(pf, pi, s, j, speed, a, b, kre, kim, paired, max_step):
    """Before order j's update: feed the pair (last revolution, this one) to its estimate.

    ``a, b`` are this revolution's theta of eq. (12), ``kre, kim`` the
    design's gain at ``speed`` (before the direction's conjugation);
    ``paired`` is :func:`est_consistent`, ``max_step`` :func:`est_max_step`
    (before any order's update): a pair teaches order j only when its own
    weights moved at least :data:`OWN_STEP` times the most any order moved
    (the orders couple through the gear's nonlinearity, so another order's
    change would be read as this one's gain). Stores this revolution's theta
    and weights for the next pair.
    """
    nord = pi[I_NORD]
    w = off_weights(pi) + 2 * j
    pv = off_est_prev(pi) + 4 * j
    sgn = 1.0 if speed >= 0.0 else -1.0  # e^{j m q} turns the other way when q_m decreases
    tr = a
    ti = -b * sgn
    wr = s[w]
    wi = -s[w + 1] * sgn
    if paired:
        xr = wr - s[pv + 2]
        xi = wi - s[pv + 3]
        dr = tr - s[pv]
        di = ti - s[pv + 1]
        yr = -(kre * dr - kim * di)
        yi = -(kre * di + kim * dr)
        k = est_bin(pf, pi, speed) * nord + j
        pr = off_est_prior(pi) + 2 * k
        l0 = math.hypot(pf[pr], pf[pr + 1])
        finite = abs(xr + xi + yr + yi) < math.inf  # never learn from a NaN or inf
        dw = math.hypot(xr, xi)
        if finite and l0 > 0.0 and dw >= pf[P_EST_MIN_DW] and dw >= OWN_STEP * max_step:
            _update(pf, pi, s, k, xr, xi, yr, yi, l0)
    s[pv] = tr
    s[pv + 1] = ti
    s[pv + 2] = wr
    s[pv + 3] = wi


@nb.njit(cache=True, inline="always")
def _update(pf, pi, s, k, xr, xi, yr, yi, l0):
    """RLS step of estimate k on y = L x; phase-step and magnitude bounds; confidence test."""
    go = off_est_gain(pi) + 2 * k
    co = off_est_cov(pi) + k
    lr = s[go]
    li = s[go + 1]
    p = s[co]
    den = pf[P_EST_FORGET] + p * (xr * xr + xi * xi)
    er = yr - (lr * xr - li * xi)
    ei = yi - (lr * xi + li * xr)
    c = p / den
    nr = lr + c * (xr * er + xi * ei)  # L += P conj(x) e / (lambda + P |x|^2)
    ni = li + c * (xr * ei - xi * er)
    p0 = pf[P_EST_P0]
    s[co] = min(c, p0)
    # the phase moves by at most P_EST_PHASE per revolution; a clipped step keeps the
    # covariance (its data are not absorbed yet)
    step = math.atan2(lr * ni - li * nr, lr * nr + li * ni)
    lim = pf[P_EST_PHASE]
    if abs(step) > lim:
        s[co] = p
        mag = math.hypot(nr, ni)
        ph = math.atan2(li, lr) + math.copysign(lim, step)
        nr = mag * math.cos(ph)
        ni = mag * math.sin(ph)
    mag = math.hypot(nr, ni)
    if not (mag > 0.0 and mag < math.inf):  # zero or not finite: keep the last estimate
        nr = lr
        ni = li
        mag = math.hypot(lr, li)
    f = min(max(mag, pf[P_EST_LO] * l0), pf[P_EST_HI] * l0) / mag
    nr *= f
    ni *= f
    s[go] = nr
    s[go + 1] = ni
    if s[co] <= pf[P_EST_CONF] * p0:
        s[off_est_conf(pi) + k] = 1.0


@nb.njit(cache=True, inline="always")
def est_gain(pf, pi, s, j, speed, kre, kim):
    """Order j's learning gain at ``speed``: ``K |L0| / L_hat`` once confident, else K."""
    k = est_bin(pf, pi, speed) * pi[I_NORD] + j
    if s[off_est_conf(pi) + k] == 0.0:
        return kre, kim
    go = off_est_gain(pi) + 2 * k
    lr = s[go]
    li = s[go + 1]
    pr = off_est_prior(pi) + 2 * k
    d = lr * lr + li * li
    if not d > 0.0:
        return kre, kim
    f = math.hypot(pf[pr], pf[pr + 1]) / d
    fr = f * lr
    fi = -f * li
    return kre * fr - kim * fi, kre * fi + kim * fr


@nb.njit(cache=True, inline="always")
def est_dither(pf, pi, s, j, da, db):
    """After order j's update of (da, db): the probing kick where the learner has converged.

    The caller bounds the weights afterwards.
    """
    amp = pf[P_EST_DITHER]
    if amp <= 0.0 or math.hypot(da, db) >= amp:
        return
    w = off_weights(pi) + 2 * j
    ph = 0.5 * math.pi * (s[S_NUPD] + j)
    s[w] += amp * math.cos(ph)
    s[w + 1] += amp * math.sin(ph)


@nb.njit(cache=True, inline="always")
def est_done(s, speed):
    """After every order's update: this revolution is the next pair's first."""
    s[S_EST_HAVE] = 1.0
    s[S_EST_SPEED] = speed
