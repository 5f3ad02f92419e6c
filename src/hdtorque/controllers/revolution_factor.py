"""The runtime's learning loop and the Fourier learner's per-revolution factor with its transients.

Condition (15) takes the learning loop in steady state: each revolution the
order's error is multiplied by ``beta - K G_d`` (``beta = 1 - leak``). Near
a lightly damped resonance the loop's response to the weights' jump at a
revolution boundary rings into the next revolutions, and the factor the run
shows differs a lot: on the pendulum with the gear's second stiffness
(14.8 kNm/rad) at 19 rev/s, (15) gives 2.50, the exact map of
:func:`~hdtorque.analysis.revolution_map.revolution_map` 1.07 (what the run
shows); on the dynamometer 1.43 against 0.92 (the run converges).

This module computes the exact map's learning eigenvalue in closed form, fast
enough for a grid of speeds and stiffnesses. With the loop of
:func:`learning_loop_ss` diagonalized
(modes ``lambda_k``, input and output weights ``b_k``, ``c_k``), the order's
complex weight ``W`` (``u_ff = Re(W e^{j m q})``), ``N = 1 / (v dt)`` samples
per revolution and ``phi = 2 pi m v dt`` per sample, and ``e_k`` the loop's
state off its steady state for the current weight (demodulated), one
revolution maps

* ``W' = (beta + K T) W + K sum_k h_k e_k`` (the CTFA, eq. (12), and the update (14)),
* ``e_k' = mu_k e_k - s_k (W' - W)`` (the state decays; its steady state moves with W),

with ``T = sum_k c_k b_k / (e^{j phi} - lambda_k) + D`` (``= -G_d``),
``mu_k = lambda_k^N``, ``s_k = b_k / (2 (e^{j phi} - lambda_k))`` and
``h_k = (2 / N) c_k (1 - mu_k) / (1 - lambda_k e^{-j phi})`` (the conjugate
frequency's part averages out over a revolution). Without learning the map's
eigenvalues are the loop's ``mu_k`` and ``beta``; the learner's are those in
which ``W`` participates (participation factor ``>= min_participation``,
scale-free), and the factor is the largest of them: where the learning
hybridizes with the resonance, two eigenvalues share ``W``. A slow loop mode
that the order barely excites (the pendulum's rigid-body mode, unstable in a
fixed-angle linearization) does not count.
"""

from __future__ import annotations

import math

import numpy as np

from . import registry

__all__ = ["learning_loop_ss", "fourier_gain", "learning_factor"]

_TWO_PI = 2.0 * math.pi


def learning_loop_ss(design, plant_d):
    """Discrete closed loop from u_ff to the DOB output d_hat, as the runtime computes it.

    States: IMC controller K, internal model M, sampled plant P_d, Q_do on
    u_fb and Q_do P_n^-1 on y (in that order).

    Parameters
    ----------
    design : ControllerDesign
    plant_d : DiscreteLTI
        P sampled at the design's dt.

    Returns
    -------
    A, B, C, D : ndarray
        ``z[n+1] = A z[n] + B u_ff[n]``, ``d_hat[n] = C z[n] + D u_ff[n]``;
        its frequency response is ``-G_d`` of
        :func:`hdtorque.controllers.loops.learning_gain_discrete`.
    """
    blocks = [design.imc.k, design.imc.model, plant_d, design.dob.q_do, design.dob.q_do_pinv]
    sizes = [b.order for b in blocks]
    offs = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
    n = int(offs[-1])

    def out(i):  # row over [z, u_ff] of block i's C x
        row = np.zeros(n + 1)
        row[offs[i]:offs[i + 1]] = blocks[i].C
        return row

    e_u = np.zeros(n + 1)
    e_u[n] = 1.0
    k, m, p, qu, qy = blocks
    g = 1.0 / (1.0 + k.D * p.D - k.D * m.D)
    u_fb = g * (out(0) + k.D * (out(1) - out(2) - p.D * e_u))
    y = out(2) + p.D * (u_fb + e_u)
    e_in = -y + out(1) + m.D * u_fb
    d_hat = out(3) + qu.D * u_fb - out(4) - qy.D * y
    inputs = [e_in, u_fb, u_fb + e_u, u_fb, y]
    ab = np.zeros((n, n + 1))
    for i, b in enumerate(blocks):
        sl = slice(offs[i], offs[i + 1])
        ab[sl, sl] += b.A
        ab[sl, :] += np.outer(b.B, inputs[i])
    return ab[:, :n], ab[:, n], d_hat[:n], float(d_hat[n])


def fourier_gain(design, speed_rad, j):
    """K of order index j at |speed| (rad/s), linear in the table, clamped (as the kernel)."""
    sp = np.asarray(design.gain_speeds, float)
    g = np.asarray(design.gain)[:, j]
    if sp.size == 1:
        return np.full(np.shape(speed_rad), g[0], complex)
    return np.interp(speed_rad, sp, g.real) + 1j * np.interp(speed_rad, sp, g.imag)


def learning_factor(design, plant_d, speeds_rps, *, order_index: int = 0,
                    min_participation: float = 0.01, gains=None) -> np.ndarray:
    """Per-revolution factor of one learned order, transients included (see the module).

    Parameters
    ----------
    design : ControllerDesign
        A Fourier-form learner.
    plant_d : DiscreteLTI
        P sampled at the design's dt (:func:`hdtorque.lti.realize.discretize`, zoh).
    speeds_rps : array_like
        |Motor speeds|, rev/s (> 0).
    order_index : int
        Index of the order in ``design.orders``.
    min_participation : float
        Participation of the weight in an eigenvalue that makes it the learner's.
    gains : array_like of complex, optional
        K per entry of ``speeds_rps`` instead of the design's table (speeds may repeat:
        candidate gains at one speed).

    Returns
    -------
    ndarray of complex
        The learner's dominant eigenvalue per speed (``|.| < 1``: the order converges);
        at ``min_participation -> 0`` without transients it is ``beta - K G_d``.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.lti.realize import discretize
    >>> from hdtorque.controllers.design import design_controller
    >>> d = design_controller()
    >>> pd = discretize(paper.nominal_plant(), d.dt, method="zoh")
    >>> np.abs(learning_factor(d, pd, [3.5, 40.0])).round(2).tolist()
    [0.16, 1.18]
    """
    if design.settings.name not in registry.dhat_revolution_fourier():
        raise ValueError(f"design must be a Fourier-form learner, got {design.settings.name!r}")
    a, b, c, d = learning_loop_ss(design, plant_d)
    lam, vec = np.linalg.eig(a)
    bm = np.linalg.solve(vec, b)
    cm = c @ vec
    v = np.atleast_1d(np.asarray(speeds_rps, float))
    m = float(design.orders[order_index])
    n_rev = 1.0 / (v * design.dt)
    ej = np.exp(1j * m * _TWO_PI * v * design.dt)[:, None]
    den = ej - lam[None, :]
    t = (cm * bm)[None, :] / den
    t = t.sum(axis=1) + d
    with np.errstate(under="ignore"):
        mu = np.exp(n_rev[:, None] * np.log(lam.astype(complex))[None, :])
    s = bm[None, :] / (2.0 * den)
    h = (2.0 / n_rev[:, None]) * cm[None, :] * (1.0 - mu) * ej / den
    beta = 1.0 - design.settings.leak
    k = (np.asarray(fourier_gain(design, _TWO_PI * v, order_index), complex) if gains is None
         else np.broadcast_to(np.asarray(gains, complex), v.shape))
    n = lam.size
    mat = np.zeros((v.size, n + 1, n + 1), complex)
    idx = np.arange(n)
    mat[:, idx, idx] = mu
    mat[:, :n, :n] -= k[:, None, None] * s[:, :, None] * h[:, None, :]
    mat[:, :n, n] = -s * (beta - 1.0 + k * t)[:, None]
    mat[:, n, :n] = k[:, None] * h
    mat[:, n, n] = beta + k * t
    ev, right = np.linalg.eig(mat)
    part = np.abs(right[:, n, :] * np.linalg.inv(right)[:, :, n])
    mag = np.where(part >= min_participation, np.abs(ev), -1.0)
    pick = np.argmax(mag, axis=1)
    return ev[np.arange(v.size), pick]
