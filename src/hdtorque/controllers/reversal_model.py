"""The other direction's learned store predicted from this one's (beyond the paper).

A learner that keeps its store per direction of rotation (a table, dob-rlc-pc's
weights) meets the other direction for the first time at a reversal. The
kinematic error ``theta_ke(q_m) = sum a sin(m q_m + phi)`` is the same function
of the angle both ways; at a constant speed the loop's response to it, the
input-equivalent ``w*`` a learned feedforward cancels (the ``d`` of eqs. (2),
(28)), is a response at ``m |omega|``. In motor-angle coordinates (a store's
coefficient ``c = w_a - j w_b`` of ``w_a cos(m q) + w_b sin(m q)``) the order's
coefficient is ``w*_+ E`` turning forward and ``conj(w*_-) E`` turning back
(``e^{j m q}`` turns the other way in time): the other direction's store is this
one's times ``conj(w*_-) / w*_+``, a rotation by twice the loop's phase and,
through the gear factor's damping and torque terms (which change sign with the
speed), a change of magnitude (x1.56 for order 1 at 8 rev/s and 10 Nm).

Measured (each direction run to convergence on its own, built-in actuator,
constant-speed, 10 Nm; ||predicted - converged|| / ||converged||, the mirror's
in brackets): dob-rlc-pc's weights 0.8 % (23 %) at 8 rev/s, 1.1 % (16 %) at
11.4, 1.5 % (75 %) at 30 (at 20 its order 4 was not learned in one direction);
dob-rlc's weights (one store for both directions, not predicted) 7.1 % (29 %),
1.1 % (10 %), 1.1 % (27 %), 3.9 % (57 %) at 8 / 11.4 / 20 / 30 rev/s;
dob-rlc-memory's table ripple 3.9 % (24 %) at 8 rev/s, 11 % (18 %) at 11.4 (its
orders 1 and 2 within 1 %, 4 within 6 %; what is left are orders 3, 5-8, the
kinematic error's orders' products, and the mean's direction-even part, which
the mirror's rule, the mean negated, keeps). dob-afc's weights' mean is not the
cancellation value (its weights circle within a revolution): predicted 52 % and
40 % at 8 and 11.4 rev/s against the mirror's 26 % and 33 %, so dob-afc keeps
its rule (the mean moved, the motion kept).

``w*`` is taken from the nominal actuator model (never the perturbed plant a
simulation runs), clamped, linearized once (its stiffness does not change the
ratio at the torques the drive sees), through the ripple model's inputs
(:func:`hdtorque.plant.ripple_model.ripple_response`) and the ZOH-discretized
plant. It is affine in the transmitted torque tau: the runtime evaluates the
ratio ``(a0 + tau a1) / (b0 + tau b1)`` at the reference and at the direction's
last steady speed (``S_STEADY_SPEED``), interpolated in |speed|.
"""

from __future__ import annotations

import functools
import math

import numpy as np

__all__ = ["REV_SPEEDS_RPS", "TABLE_ORDERS", "reversal_model", "reversal_ratio"]

#: |motor speed| grid of the model, rev/s (1 rev/s steps: on the built-in actuator at 10 Nm the
#: ratio's phase moves by at most 4.0 / 3.3 / 4.9 / 6.5 degrees per step at orders 1-4, and the
#: linear interpolation is within 0.6 % of the exact ratio half-way between grid points)
REV_SPEEDS_RPS = tuple(float(v) for v in range(1, 65))
#: Orders a table's prediction covers: those of the built-in actuator's kinematic error (1-4);
#: the others keep the mirror (predicting them too made dob-rlc-memory's reversal at 11.4 rev/s
#: worse, 3.35x -> 4.43x: what a table holds there is not the kinematic error's response)
TABLE_ORDERS = 4
#: Transmitted torque of the linearization, Nm
_LINEAR_TORQUE = 0.0


def _wstar(plant, pd, params, orders, speeds_rps, sign, torque, dt):
    """-Y / P per (speed, order): the input-equivalent of a unit kinematic-error phasor."""
    from ..plant.ripple_model import ripple_response

    v = np.repeat(np.asarray(speeds_rps, float), len(orders))
    om = 2 * math.pi * v * np.tile(np.asarray(orders, float), len(speeds_rps))
    p = pd.frequency_response_z(np.exp(1j * om * dt))
    mot = sign * 2 * math.pi * v / params.gear_ratio
    y = ripple_response(plant, om, operating_torque=torque, motor_speed=mot, params=params)
    return (-y / p).reshape(len(speeds_rps), len(orders))


def reversal_model(orders, dt: float, *, actuator=None, speeds_rps=REV_SPEEDS_RPS):
    """The reversal model of ``orders`` on the nominal actuator, clamped.

    Parameters
    ----------
    orders : sequence of float
        Orders m the store holds (cycles per motor revolution).
    dt : float
        Sample period, s.
    actuator : ActuatorParams, optional
        The actuator model the design assumes (default the built-in one).
    speeds_rps : sequence of float
        |motor speed| grid, rev/s.

    Returns
    -------
    speeds : ndarray
        The grid, rad/s.
    model : ndarray, shape (len(speeds), len(orders), 4), complex
        ``a0, a1, b0, b1``: ``conj(w*_-) = a0 + tau a1`` and ``w*_+ = b0 + tau b1``
        (tau the transmitted torque, Nm).
    """
    speeds, model = _cached(tuple(float(m) for m in orders), float(dt), actuator,
                            tuple(float(v) for v in speeds_rps))
    return speeds.copy(), model.copy()


@functools.lru_cache(maxsize=32)
def _cached(orders, dt, actuator, speeds_rps):
    from ..lti.realize import discretize
    from ..plant.physical import ActuatorParams, PhysicalActuator

    params = actuator or ActuatorParams()
    sp = np.asarray(speeds_rps, float)
    plant = PhysicalActuator(params).linear_model(
        operating_torque=_LINEAR_TORQUE, operating_speed_rps=float(sp[len(sp) // 2]),
        load="clamped", load_angle=0.0)
    pd = discretize(plant, dt, method="zoh", name="P")
    m0, p0 = (_wstar(plant, pd, params, orders, sp, s, 0.0, dt) for s in (-1.0, 1.0))
    m1, p1 = (_wstar(plant, pd, params, orders, sp, s, 1.0, dt) for s in (-1.0, 1.0))
    model = np.stack([np.conj(m0), np.conj(m1 - m0), p0, p1 - p0], axis=-1)
    return 2 * math.pi * sp, model


def reversal_ratio(speeds, model, speed: float, torque: float) -> np.ndarray:
    """``c_- / c_+`` per order at |speed| (rad/s) and ``torque`` (Nm), as the kernel has it
    (:func:`.reversal_kernel.reversal_ratio`: 1, the mirror, where its magnitude is beyond
    :data:`.reversal_kernel.REV_MAX_RATIO` or below its inverse, or not finite)."""
    from .reversal_kernel import REV_MAX_RATIO

    sp = np.asarray(speeds, float)
    parts = [np.interp(abs(speed), sp, model[:, j, k].real)
             + 1j * np.interp(abs(speed), sp, model[:, j, k].imag)
             for j in range(model.shape[1]) for k in range(4)]
    a0, a1, b0, b1 = np.asarray(parts).reshape(model.shape[1], 4).T
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        r = (a0 + torque * a1) / (b0 + torque * b1)
    ok = (np.abs(r) <= REV_MAX_RATIO) & (np.abs(r) >= 1.0 / REV_MAX_RATIO)
    return np.where(ok, r, 1.0 + 0.0j)
