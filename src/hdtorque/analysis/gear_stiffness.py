"""The stiffness a ripple meets on the piecewise-linear gear: its describing function.

The actuator's gear + sensor spring ``f(delta)`` is piecewise linear and odd
(slopes ``k_1, k_2, k_3`` of :meth:`ActuatorParams.stiffness_segments`,
breakpoints at the transmitted torques ``T1``, ``T2``). A ripple of torque
amplitude ``A`` about a mean torque ``tau`` swings the twist about
``delta_0 = f^-1(tau)`` by ``X``; the spring's first harmonic is then that of
the equivalent stiffness

``k_eq(delta_0, X) = 1 / (pi X) int_0^{2 pi} f(delta_0 + X sin phi) sin phi dphi``

(the describing function, Slotine & Li, ch. 5), with ``X = A / k_eq`` (solved
by fixed-point iteration). For ``A -> 0`` it is the local slope; a large
ripple about a mean near a breakpoint sees a blend of the two segments.
"""

from __future__ import annotations

import numpy as np

__all__ = ["equivalent_stiffness", "spring_torque", "spring_twist"]

_PHI = (np.arange(64) + 0.5) * (2.0 * np.pi / 64)
_SIN = np.sin(_PHI)


def spring_torque(params, delta):
    """The series spring's torque f(delta), Nm (vectorized; the kernel's ``spring_torque``)."""
    k, d1, d2 = params.stiffness_segments()
    a = np.abs(np.asarray(delta, float))
    f = np.where(a <= d1, k[0] * a, np.where(a <= d2, params.gear_t1 + k[1] * (a - d1),
                                             params.gear_t2 + k[2] * (a - d2)))
    return np.copysign(f, delta)


def spring_twist(params, torque):
    """The series spring's twist f^-1(torque), rad (vectorized; inverse of spring_torque)."""
    k, d1, d2 = params.stiffness_segments()
    a = np.abs(np.asarray(torque, float))
    d = np.where(a <= params.gear_t1, a / k[0],
                 np.where(a <= params.gear_t2, d1 + (a - params.gear_t1) / k[1],
                          d2 + (a - params.gear_t2) / k[2]))
    return np.copysign(d, torque)


def equivalent_stiffness(params, torque, amplitude, *, iterations: int = 4) -> np.ndarray:
    """Describing-function stiffness of the gear + sensor for a ripple about a mean torque.

    Parameters
    ----------
    params : ActuatorParams
    torque : float or array_like
        Mean transmitted torque, Nm.
    amplitude : float or array_like
        Amplitude of the transmitted torque ripple, Nm (>= 0; 0: the local slope).
    iterations : int
        Fixed-point iterations of ``X = A / k_eq(X)``.

    Returns
    -------
    ndarray
        ``k_eq``, Nm/rad (broadcast of the two inputs).

    Examples
    --------
    >>> from hdtorque.plant.physical import ActuatorParams
    >>> p = ActuatorParams()
    >>> k, _, _ = p.stiffness_segments()
    >>> [round(float(equivalent_stiffness(p, t, 0.0)) / x, 6) for t, x in ((5, k[0]), (20, k[1]))]
    [1.0, 1.0]
    >>> k[0] < float(equivalent_stiffness(p, 14.0, 5.0)) < k[1]
    True
    """
    tau, amp = np.broadcast_arrays(np.asarray(torque, float), np.abs(np.asarray(amplitude, float)))
    k, _, _ = params.stiffness_segments()
    d0 = spring_twist(params, tau)[..., None]
    local = np.where(np.abs(tau) <= params.gear_t1, k[0],
                     np.where(np.abs(tau) <= params.gear_t2, k[1], k[2]))
    keq = local.astype(float)
    small = amp <= 1e-9 * max(1.0, float(np.max(np.abs(tau), initial=0.0)))
    for _ in range(iterations):
        x = np.where(small, 1.0, amp / keq)[..., None]
        f = spring_torque(params, d0 + x * _SIN)
        keq = np.where(small, local, np.mean(f * _SIN, axis=-1) * 2.0 / x[..., 0])
    return keq
