"""Loop transfer functions of the IMC + DOB learning scheme, continuous and discrete.

Notation of the paper (section 3.1, appendices): P actual plant, P_n nominal,
Q_im IMC filter, Q_do DOB filter, ``H = [Q_im + (1 - Q_im) P_n P^-1]^-1``.
Over one revolution the learned component of order m obeys, eq. (35),
``w <- (1 - G) w + lambda`` with ``G = Q_do H`` at omega_m (Fourier form,
gain 1); the runtime's discrete realizations give G_d of the same meaning.
"""

from __future__ import annotations

import numpy as np

from ..lti.realize import as_zpk, discretize

__all__ = ["zpk_response", "learning_gain", "learning_gain_discrete", "imc_closed_loop_discrete"]


def zpk_response(zpk, s) -> np.ndarray:
    """Evaluate a (zeros, poles, gain) system at complex points ``s``."""
    z, p, k = zpk
    s = np.atleast_1d(np.asarray(s, complex))
    num = np.prod(s[:, None] - np.asarray(z)[None, :], axis=1) if len(z) else np.ones(s.shape)
    den = np.prod(s[:, None] - np.asarray(p)[None, :], axis=1) if len(p) else np.ones(s.shape)
    return k * num / den


def learning_gain(design, plant, omega) -> np.ndarray:
    """Continuous G(j omega) = Q_do H for a design and an actual plant P.

    Parameters
    ----------
    design : ControllerDesign
        Gives Q_im, Q_do and P_n.
    plant : control system or (zeros, poles, gain)
        Actual plant P.
    omega : array_like
        rad/s.
    """
    s = 1j * np.asarray(omega, float)
    qim = zpk_response(design.imc.q_im_zpk(), s)
    qdo = zpk_response(design.dob.q_do_zpk, s)
    pn = zpk_response(design.imc.nominal, s)
    p = zpk_response(as_zpk(plant, name="plant"), s)
    h = 1.0 / (qim + (1.0 - qim) * pn / p)
    return qdo * h


def imc_closed_loop_discrete(design, plant_d, z):
    """Discrete IMC feedback C_d = K/(1 - K M) and plant P_d at points ``z``."""
    k = design.imc.k.frequency_response_z(z)
    m = design.imc.model.frequency_response_z(z)
    p = plant_d.frequency_response_z(z)
    return k / (1.0 - k * m), p


def learning_gain_discrete(design, plant, omega, *, plant_method: str = "zoh") -> np.ndarray:
    """G_d(e^{j omega dt}) of the runtime's realizations on the sampled plant.

    ``d_hat = Q_u u_fb - Q_y y`` with ``y = P_d (u_fb + u_ff)`` and
    ``u_fb = -C_d y`` gives ``d_hat = -G_d u_ff``,
    ``G_d = P_d (Q_u C_d + Q_y) / (1 + P_d C_d)``; with ideal sampling
    G_d -> Q_do H.
    """
    dt = design.dt
    z = np.exp(1j * np.asarray(omega, float) * dt)
    pd = discretize(plant, dt, method=plant_method, name="P")
    c, p = imc_closed_loop_discrete(design, pd, z)
    qu = design.dob.q_do.frequency_response_z(z)
    qy = design.dob.q_do_pinv.frequency_response_z(z)
    return p * (qu * c + qy) / (1.0 + p * c)
