"""The Fourier learner's per-revolution factor with the loop's transients, from its modes.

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
:func:`~hdtorque.analysis.revolution_map.learning_loop_ss` diagonalized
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

from .loop_models import FOURIER_KINDS, fourier_gain
from .revolution_map import learning_loop_ss

__all__ = ["learning_factor"]

_TWO_PI = 2.0 * math.pi


def learning_factor(design, plant_d, speeds_rps, *, order_index: int = 0,
                    min_participation: float = 0.01, gains=None) -> np.ndarray:
    """Per-revolution factor of one learned order, transients included (see the module).

    Parameters
    ----------
    design : ControllerDesign
        A Fourier-form learner.
    plant_d : DiscreteLTI
        P sampled at the design's dt (:func:`~hdtorque.analysis.loop_models.discrete_plant`).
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
    >>> from hdtorque.analysis.loop_models import discrete_plant
    >>> from hdtorque.controllers.design import design_controller
    >>> d = design_controller()
    >>> pd = discrete_plant(paper.nominal_plant(), d.dt, "zoh")
    >>> np.abs(learning_factor(d, pd, [3.5, 40.0])).round(2).tolist()
    [0.16, 1.18]
    """
    if design.settings.name not in FOURIER_KINDS:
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
