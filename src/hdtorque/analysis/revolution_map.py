"""The exact per-revolution map of the Fourier-form learning at constant speed.

Condition (15) takes the DOB's response to the feedforward in steady state:
each revolution the weights are multiplied by ``1 - K G``. In the runtime the
weights jump at every revolution boundary, and the loop's response to the jump
(Q_do's delay, the IMC loop's slow modes) still sits in the next revolution's
Fourier analysis. This module builds the map from one revolution boundary to
the next from the runtime's discrete realizations, sample by sample, with the
transients included, and reports its spectral radius: the per-revolution
convergence factor the simulator shows.

The steady-state factor of (15) is its limit when the revolution is long
compared with the transients; with the paper's Q_do (group delay 2.3 ms) the
two differ by about ``sqrt(tau v)`` when rho_15 is small (e.g. 0.16 against
0.10 at 3.5 rev/s on P = P_n).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..controllers.revolution_factor import fourier_gain, learning_loop_ss
from ..errors import DesignError, ParameterError
from .condition_15 import condition_15
from .loop_models import FOURIER_KINDS, discrete_plant, plant_cases, plant_zpk
from .speeds import check_speeds

__all__ = ["RevolutionMapResult", "learning_loop_ss", "revolution_map"]

_TWO_PI = 2.0 * math.pi


@dataclasses.dataclass(frozen=True, eq=False)
class RevolutionMapResult:
    """Per-revolution convergence of the Fourier learning, transients included.

    Attributes
    ----------
    speeds_rps : ndarray
        |Motor speeds|, rev/s.
    orders : tuple of float
        Learned orders (learned jointly: the map couples them).
    rho : ndarray
        Spectral radius of the revolution-to-revolution map, per speed
        (geometric mean over ``revolutions`` consecutive revolutions).
    rho_15 : ndarray
        Condition (15)'s steady-state factor |1 - leak - K G_d| per (speed, order).
    plant : str
        Plant label.
    """

    speeds_rps: np.ndarray
    orders: tuple
    rho: np.ndarray
    rho_15: np.ndarray
    plant: str = "P"

    def to_dict(self) -> dict:
        """JSON form."""
        return {"plant": self.plant, "speeds_rps": self.speeds_rps.tolist(),
                "orders": list(self.orders), "rho": self.rho.tolist(),
                "rho_15": self.rho_15.tolist()}


def revolution_map(design, plant=None, *, speeds_rps, revolutions: int = 4, actuator=None,
                   plant_method: str = "zoh") -> RevolutionMapResult:
    """Spectral radius of the runtime's revolution-to-revolution learning map at constant speed.

    Parameters
    ----------
    design : ControllerDesign
        Fourier form (``dob-rlc``, ``dob-rlc-pc``).
    plant : control system or (zeros, poles, gain), optional
        Actual plant P (default: the linearization of ``actuator``).
    speeds_rps : array_like
        Increasing |motor speeds|, rev/s.
    revolutions : int
        Consecutive revolutions whose maps are multiplied (the sample grid
        shifts by a fraction of a sample from one revolution to the next).
    actuator : PhysicalActuator, optional
        Actuator whose linearization is the default plant (default: the paper's
        actuator on the pendulum at its initial speed).
    plant_method : str
        Sampling of P.

    Returns
    -------
    RevolutionMapResult

    Notes
    -----
    With ``z`` the loop state of :func:`learning_loop_ss` and ``w`` the
    weights, revolution i (samples ``b_i + 1 .. b_{i+1}``, all run with
    ``w_i``) gives ``w_{i+1} = (1 - leak) w_i + K (2/N_i) sum_n d_hat[n]
    phi(q_n)`` with ``phi = (cos m q, sin m q)``, exactly the kernel's CTFA
    and update (eqs. (12), (14), (17)). The map ``(z, w)_i -> (z, w)_{i+1}``
    is linear; its spectral radius is the convergence factor per revolution
    of every signal of the loop, the order-m error included.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers.design import design_controller
    >>> r = revolution_map(design_controller(), paper.nominal_plant(), speeds_rps=[3.5, 40.0])
    >>> r.rho.round(2).tolist(), r.rho_15[:, 0].round(2).tolist()
    ([0.16, 1.18], [0.1, 1.15])
    """
    s = design.settings
    if s.name not in FOURIER_KINDS:
        raise DesignError(f"the revolution map is built for the Fourier-form learning "
                          f"({', '.join(FOURIER_KINDS)}), not for {s.name!r}")
    if isinstance(revolutions, bool) or int(revolutions) != revolutions or revolutions < 1:
        raise ParameterError(f"revolutions must be an integer >= 1, got {revolutions!r}")
    v = check_speeds(speeds_rps)
    case = plant_cases(plant, actuator=actuator)
    if len(case) != 1:
        raise ParameterError("revolution_map takes one plant")
    case = case[0]
    pz = plant_zpk(case.sys)
    pd = discrete_plant(pz, design.dt, plant_method)
    a, b, c, d = learning_loop_ss(design, pd)
    orders = tuple(design.orders)
    rho = np.empty(v.size)
    for i, x in enumerate(v):
        kmat = _gain_matrix(design, _TWO_PI * x, orders)
        rho[i] = _map_radius(a, b, c, d, orders, _TWO_PI * x, design.dt, kmat,
                             1.0 - s.leak, int(revolutions))
    c15 = condition_15(design, case, speeds_rps=v, plant_method=plant_method)
    return RevolutionMapResult(v, orders, rho, c15.rho, case.label)


def _gain_matrix(design, speed_rad, orders):
    nj = len(orders)
    k = np.zeros((2 * nj, 2 * nj))
    for j in range(nj):
        g = complex(fourier_gain(design, np.array([speed_rad]), j)[0])
        k[2 * j:2 * j + 2, 2 * j:2 * j + 2] = [[g.real, g.imag], [-g.imag, g.real]]
    return k


def _map_radius(a, b, c, d, orders, speed, dt, kmat, beta, revolutions):
    n = a.shape[0]
    nw = 2 * len(orders)
    m = np.asarray(orders, float)
    # sample times and angles as the linear plant's core computes them (q = speed t)
    per_rev = _TWO_PI / (speed * dt)
    first = 1
    n_end = int(math.ceil((first + revolutions + 1) * per_rev)) + 2
    q = speed * (np.arange(n_end) * dt)
    cell = np.floor(q / _TWO_PI)
    bounds = np.nonzero(np.diff(cell))[0] + 1  # first sample of each new cell
    prod = np.eye(n + nw)
    used = 0
    for i in range(first, len(bounds) - 1):
        if used == revolutions:
            break
        lo, hi = bounds[i] + 1, bounds[i + 1]
        z = np.hstack([np.eye(n), np.zeros((n, nw))])
        acc = np.zeros((nw, n + nw))
        for k in range(lo, hi + 1):
            arg = m * q[k]
            phi = np.empty(nw)
            phi[0::2] = np.cos(arg)
            phi[1::2] = np.sin(arg)
            u_row = np.concatenate([np.zeros(n), phi])
            dh = c @ z + d * u_row
            acc += np.outer(phi, dh)
            z = a @ z + np.outer(b, u_row)
        theta = acc * (2.0 / (hi - lo + 1))
        w_new = beta * np.hstack([np.zeros((nw, n)), np.eye(nw)]) + kmat @ theta
        prod = np.vstack([z, w_new]) @ prod
        used += 1
    ev = np.linalg.eigvals(prod)
    return float(np.max(np.abs(ev)) ** (1.0 / used))
