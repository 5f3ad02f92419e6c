"""Canonical sections and ZOH / bilinear discretization without importing scipy.signal.

These are scipy.signal's own formulas (``tf2ss``'s controllable canonical
form, ``cont2discrete``'s ``"zoh"`` and ``"bilinear"``), operation for
operation, so the realizations are bit-identical to scipy's. They live here
because importing scipy.signal (and python-control, which imports it) costs
about 2-3 s at the start of every command, more than a short simulation;
scipy.linalg, which does the work, imports in a fraction of that.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

__all__ = ["section_ss", "zoh", "bilinear", "butterworth_zpk"]


def section_ss(num, den):
    """Controllable canonical (A, B, C, D) of ``num / den`` (scipy's ``tf2ss``).

    Parameters
    ----------
    num, den : array_like
        Coefficients in descending powers, ``len(num) <= len(den)``; ``den[0]`` nonzero.
    """
    num = np.atleast_1d(np.asarray(num, float))
    den = np.atleast_1d(np.asarray(den, float))
    num, den = num / den[0], den / den[0]
    k = len(den)
    if len(num) > k:
        raise ValueError("improper section: numerator longer than denominator")
    num = np.hstack((np.zeros(k - len(num)), num))
    d = np.atleast_2d(num[0])
    if k == 1:
        return np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), d
    a = np.r_[-np.array([den[1:]]), np.eye(k - 2, k - 1)]
    b = np.eye(k - 1, 1)
    c = np.atleast_2d(num[1:] - num[0] * den[1:])
    return a, b, c, d.reshape((1, 1))


def zoh(a, b, c, d, dt: float):
    """Zero-order-hold discretization: the exponential of [[A, B], [0, 0]] dt."""
    n, m = a.shape[0], b.shape[1]
    em = np.vstack((np.hstack((a, b)), np.zeros((m, n + m))))
    ms = scipy.linalg.expm(dt * em)[:n, :]
    return ms[:, :n], ms[:, n:], c, d


def bilinear(a, b, c, d, dt: float):
    """Tustin (bilinear) discretization: the generalized bilinear transform at alpha = 1/2."""
    alpha = 0.5
    ima = np.eye(a.shape[0]) - alpha * dt * a
    ad = scipy.linalg.solve(ima, np.eye(a.shape[0]) + (1.0 - alpha) * dt * a)
    bd = scipy.linalg.solve(ima, dt * b)
    cd = scipy.linalg.solve(ima.transpose(), c.transpose()).transpose()
    dd = d + alpha * np.dot(c, bd)
    return ad, bd, cd, dd


def butterworth_zpk(order: int, cutoff_rad_s: float):
    """Zeros, poles and gain of the analog Butterworth low-pass (scipy's
    ``butter(order, cutoff, analog=True, output="zpk")``).

    Parameters
    ----------
    order : int
        Filter order, >= 1.
    cutoff_rad_s : float
        -3 dB cutoff, rad/s.
    """
    m = np.arange(-order + 1, order, 2, dtype=np.float64)
    p = -np.exp(1j * np.pi * m / (2 * order))  # the middle value 0 gives an exactly real pole
    wo = float(cutoff_rad_s)
    return np.zeros(0) * wo, wo * p, 1.0 * wo ** len(p)
