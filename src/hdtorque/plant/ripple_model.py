"""The kinematic error's torque ripple through the loop, and the work it does on the load.

Beyond the paper: the paper measures the ripple; this module predicts it
from the actuator model's kinematic error (:mod:`hdtorque.plant.physical_kernel`),
so that the analysis knows how the ripple a per-revolution learner must
cancel changes with the speed and the transmitted torque, and a design can
predict one direction's learned store from the other's
(:mod:`hdtorque.controllers.reversal_model`). It is a model of the plant, so it
lives with the plant, below both.

The kinematic error ``theta_ke(q_m)`` enters the twist ``delta = theta_m +
theta_ke - theta_L`` and, through ``d theta_ke/d theta_m = N theta_ke'``, the
gear factor ``1 + N theta_ke'`` of the motor's reaction and of the twist
rate. Linearized about an operating point (transmitted torque ``tau_0``,
load-side motor speed ``w_0``) the two are inputs ``e`` (rad) and
``g = N theta_ke' = e_dot / w_0`` of the actuator's linearization
(:meth:`~hdtorque.plant.physical.PhysicalActuator.linearize`):

* ``e`` acts as the motor angle does: ``B_e = A[:, theta_m]``, ``D_e = C[theta_m]``;
* ``g`` adds ``c w_0 g`` to the transmitted torque and ``-tau_0 g`` to the
  motor's reaction.

For an order-m harmonic of amplitude ``a`` at the motor speed, the time
phasor of g is ``j Omega E / w_0`` (``Omega = m |2 pi v|``), so the open-loop
ripple of y per unit kinematic-error phasor is
``Y(j Omega) = C (j Omega - A)^-1 (B_e + B_g j Omega / w_0) + D_e + D_g j Omega / w_0``.
Its input-equivalent ``d_eq = Y / P`` is what a learned feedforward cancels
(the ``d`` of eqs. (2), (28)).

The ripple does no mean work on a free load whose mean transmitted torque
the loop holds at r: the load's own equation makes the ripple's torque and
speed ripple quadrature, so :mod:`hdtorque.analysis.run_convergence` leaves
it out (the mean of ``tau_s omega_L`` with the motor speed held,
``pi m Im(T conj(E))``, made IMC's predicted speed on the pendulum run
1.2 rev/s ahead of the run's in 24 revolutions from 17 rev/s).
"""

from __future__ import annotations

import numpy as np

from ..plant.layout import X_THM, X_WL, X_WM

__all__ = ["ripple_input_matrices", "ripple_response"]


def ripple_input_matrices(plant, *, operating_torque: float, motor_speed: float,
                          params) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Input columns of the kinematic error's two inputs (e, g) of a linearized actuator.

    Parameters
    ----------
    plant : control.StateSpace
        u -> y linearization from :meth:`PhysicalActuator.linearize` (4 states
        clamped, 6 on the pendulum), at ``operating_torque``.
    operating_torque : float
        Transmitted torque tau_0 of the operating point, Nm.
    motor_speed : float
        Load-side motor speed w_0 = theta_m' (signed), rad/s.
    params : ActuatorParams
        The actuator the plant linearizes (resolved: scale factors folded in).

    Returns
    -------
    b_e, b_g : ndarray
        State input columns of e (rad) and g (-).
    d_e, d_g : float
        Their feedthrough to y, Nm.
    """
    a = np.asarray(plant.A, float)
    c = np.asarray(plant.C, float).ravel()
    nx = a.shape[0]
    b_e = a[:, X_THM].copy()
    d_e = float(c[X_THM])
    damp = params.structural_damping * motor_speed       # d tau_s / d g
    b_g = np.zeros(nx)
    b_g[X_WM] = -(operating_torque + damp) / params.motor_inertia
    if nx > X_WL:
        b_g[X_WL] = damp / params.load_inertia
    return b_e, b_g, d_e, float(damp)


def ripple_response(plant, omega, *, operating_torque: float, motor_speed: float,
                    params) -> np.ndarray:
    """Open-loop y per unit kinematic-error phasor, ``Y(j omega)`` (Nm/rad), see the module notes.

    Parameters
    ----------
    plant, operating_torque, motor_speed, params
        As :func:`ripple_input_matrices`.
    omega : array_like
        Ripple frequencies ``m |motor speed|``, rad/s (> 0).
    motor_speed : float or array_like
        w_0 (signed, rad/s, load side), one or one per frequency.

    Returns
    -------
    ndarray of complex
    """
    om = np.atleast_1d(np.asarray(omega, float))
    w0 = np.broadcast_to(np.asarray(motor_speed, float), om.shape)
    a = np.asarray(plant.A, float)
    c = np.asarray(plant.C, float).ravel()
    cols = [ripple_input_matrices(plant, operating_torque=operating_torque, motor_speed=w,
                                  params=params) for w in (1.0, 0.0)]
    b_e, d_e = cols[0][0], cols[0][2]
    b_g = cols[1][1][None, :] + w0[:, None] * (cols[0][1] - cols[1][1])[None, :]  # affine in w0
    d_g = cols[1][3] + w0 * (cols[0][3] - cols[1][3])
    gfac = 1j * om / w0
    mats = 1j * om[:, None, None] * np.eye(a.shape[0])[None] - a[None]
    rhs = b_e[None, :] + gfac[:, None] * b_g
    x = np.linalg.solve(mats, rhs[..., None])[..., 0]
    return x @ c + d_e + d_g * gfac

