"""Condition (15) of the paper: per-revolution convergence of the Fourier-form learning.

See :mod:`hdtorque.analysis.stability` for the overview; the plants and the
loop's frequency responses are in :mod:`hdtorque.analysis.loop_models`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import paper
from ..errors import DesignError, ParameterError
from .formatting import order_key, ranges_json
from .loop_models import (
    FOURIER_KINDS,
    discrete_plant,
    fourier_gain,
    learning_gains,
    plant_cases,
    plant_zpk,
)
from .speeds import check_speeds, revolutions_for_reduction, speed_grid

__all__ = ["Condition15Result", "condition_15", "convergence_limit_rps"]

_TWO_PI = 2.0 * math.pi


def _rho_function(design, pz, pd, order, j, beta, discrete):
    def rho(v_rps):
        v = np.atleast_1d(np.asarray(v_rps, float))
        om = _TWO_PI * order * v
        g, gd = learning_gains(design, pz, om, pd)
        k = fourier_gain(design, _TWO_PI * v, j)
        return np.abs(beta - k * (gd if discrete else g))
    return rho


@dataclasses.dataclass(frozen=True, eq=False)
class Condition15Result:
    """Condition (15) over a speed range: ``rho_m = |1 - K Q_do H(j m |v|)|`` per order.

    Attributes
    ----------
    speeds_rps : ndarray
        |Motor speed| grid, rev/s.
    orders : tuple of float
        Learned orders (cycles per motor revolution).
    frequency_hz : ndarray
        ``m |v|``, Hz, shape (speeds, orders).
    gain : ndarray of complex
        Learning gain K per (speed, order) (1 for the paper's eq. (14)).
    rho, rho_continuous : ndarray
        Per-revolution convergence factors from the discrete realizations (the
        runtime) and from the continuous transfer functions.
    converging_speed_ranges, converging_speed_ranges_continuous : dict
        Order -> list of (lo, hi) rev/s where rho < 1; an end inside the grid
        is the refined crossing rho = 1, an end at the grid's edge is the edge.
    plant : str
        Plant label.
    """

    speeds_rps: np.ndarray
    orders: tuple
    frequency_hz: np.ndarray
    gain: np.ndarray
    rho: np.ndarray
    rho_continuous: np.ndarray
    converging_speed_ranges: dict
    converging_speed_ranges_continuous: dict
    plant: str = "P"

    @property
    def holds(self) -> np.ndarray:
        """rho < 1 per (speed, order) (discrete)."""
        return self.rho < 1.0

    @property
    def holds_continuous(self) -> np.ndarray:
        """rho < 1 per (speed, order) (continuous)."""
        return self.rho_continuous < 1.0

    @property
    def all_hold(self) -> bool:
        """Condition (15) at every speed and order (discrete)."""
        return bool(np.all(self.holds))

    @property
    def max_difference(self) -> float:
        """Largest |rho - rho_continuous| over the grid."""
        return float(np.max(np.abs(self.rho - self.rho_continuous)))

    def revolutions_20db(self) -> list:
        """Revolutions needed for a 20 dB reduction per (speed, order); None where rho >= 1."""
        return [[revolutions_for_reduction(x) for x in row] for row in self.rho]

    def failures(self) -> list[tuple[float, float, float]]:
        """(order, speed rps, rho) of every failing grid point (discrete)."""
        out = []
        for i, v in enumerate(self.speeds_rps):
            for j, m in enumerate(self.orders):
                if not self.rho[i, j] < 1.0:
                    out.append((m, float(v), float(self.rho[i, j])))
        return out

    def rows(self) -> list[dict]:
        """One record per (speed, order), for tables and JSON."""
        out = []
        revs = self.revolutions_20db()
        for i, v in enumerate(self.speeds_rps):
            for j, m in enumerate(self.orders):
                out.append({"speed_rps": float(v), "order": order_key(m, num=True),
                            "frequency_hz": float(self.frequency_hz[i, j]),
                            "rho": float(self.rho[i, j]), "holds": bool(self.rho[i, j] < 1.0),
                            "rho_continuous": float(self.rho_continuous[i, j]),
                            "holds_continuous": bool(self.rho_continuous[i, j] < 1.0),
                            "gain": [float(self.gain[i, j].real), float(self.gain[i, j].imag)],
                            "revolutions_20db": revs[i][j]})
        return out

    def to_dict(self) -> dict:
        """JSON form."""
        return {"plant": self.plant, "holds": self.all_hold, "rows": self.rows(),
                "max_difference": self.max_difference,
                "converging_speed_range_rps": ranges_json(self.converging_speed_ranges),
                "converging_speed_range_rps_continuous":
                    ranges_json(self.converging_speed_ranges_continuous)}


def condition_15(design, plant=None, *, speeds_rps=None, orders=None, actuator=None,
                 plant_method: str = "zoh") -> Condition15Result:
    """Condition (15): per-revolution convergence factor of each learned order over speed.

    Parameters
    ----------
    design : ControllerDesign
        A Fourier-form design (``dob-rlc``, ``dob-rlc-pc``): K from its gain
        table (``design.gain`` over ``design.gain_speeds``), 1 for the paper's
        eq. (14); ``leak`` enters as ``(1 - leak) - K G``.
    plant : control system or (zeros, poles, gain), optional
        Actual plant P (default: the linearization of ``actuator``, :func:`linearized_plant`).
    speeds_rps : array_like, optional
        Strictly increasing |motor speeds|, rev/s (see :func:`speed_grid`);
        default the actuator's initial speed (the paper's 11.4 rev/s).
    orders : sequence of float, optional
        Default: the design's learned orders.
    actuator : PhysicalActuator, optional
        Actuator (parameters, load, initial speed) whose linearization is the
        default plant and the base of ActuatorParams plants (default: the paper's
        actuator on the pendulum at its initial speed).
    plant_method : str
        Sampling of P for the discrete evaluation.

    Returns
    -------
    Condition15Result

    Raises
    ------
    ParameterError
        Empty, reversed or non-positive speeds.
    DesignError
        A design that does not learn in the Fourier form, or a plant of zero gain.

    Notes
    -----
    Appendix B, eq. (35): ``w_m^{i+1} = (1 - Q_do H) w_m^i + lambda_m`` per
    revolution. The runtime's weight update is ``w <- (1 - leak) w + K theta``
    with theta the DOB's Fourier coefficient over the revolution, so the
    learned order-m error shrinks by ``rho_m = |1 - leak - K G(omega_m)|``
    each revolution; G is ``Q_do H`` (continuous) or ``G_d`` of the discrete
    realizations on the ZOH-sampled plant. rho_m < 1 is condition (15); a
    20 dB reduction takes ``ceil(log(0.1)/log(rho_m))`` revolutions.

    rho_m assumes the DOB's response to the weights is in steady state over
    the whole revolution. The weights jump at each revolution boundary, and
    the response to the jump (Q_do's delay, slow modes of the IMC loop) adds to
    the next revolution's Fourier coefficient: for small rho_m or slowly
    decaying loop modes the runtime converges more slowly, or diverges, see
    :func:`hdtorque.analysis.revolution_map.revolution_map`.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers.design import design_controller
    >>> c15 = condition_15(design_controller(), paper.nominal_plant(), speeds_rps=[11.4, 50.0])
    >>> c15.rho[:, 0].round(3).tolist(), c15.holds[:, 0].tolist()
    ([0.34, 1.405], [True, False])
    """
    s = design.settings
    if s.name not in FOURIER_KINDS:
        raise DesignError(f"condition (15) applies to the Fourier-form learning "
                          f"({', '.join(FOURIER_KINDS)}), not to {s.name!r}")
    if speeds_rps is None:
        speeds_rps = [abs(actuator.initial_speed_rps) if actuator is not None
                      else paper.INITIAL_SPEED_RPS]
    v = check_speeds(speeds_rps)
    orders = tuple(float(m) for m in (design.orders if orders is None else orders))
    if not orders or any(not (m > 0 and math.isfinite(m)) for m in orders):
        raise ParameterError(f"orders must be a non-empty list of positive orders, got {orders!r}")
    case = plant_cases(plant, actuator=actuator)
    if len(case) != 1:
        raise ParameterError("condition_15 takes one plant; use stability_report for a set")
    case = case[0]
    pz = plant_zpk(case.sys)
    pd = discrete_plant(pz, design.dt, plant_method)
    beta = 1.0 - s.leak
    if design.orders and len(design.orders) != np.asarray(design.gain).shape[1]:
        raise DesignError("the design's gain table does not match its orders")
    idx = {float(m): j for j, m in enumerate(design.orders)}
    freq = np.empty((v.size, len(orders)))
    gain = np.empty((v.size, len(orders)), complex)
    rho = np.empty_like(freq)
    rho_c = np.empty_like(freq)
    ranges, ranges_c = {}, {}
    for j, m in enumerate(orders):
        jj = idx.get(m)
        if jj is None:
            raise ParameterError(f"order {m:g} is not learned by the design (orders "
                                 f"{', '.join(f'{x:g}' for x in design.orders)})")
        freq[:, j] = m * v
        gain[:, j] = fourier_gain(design, _TWO_PI * v, jj)
        fd = _rho_function(design, pz, pd, m, jj, beta, True)
        fc = _rho_function(design, pz, pd, m, jj, beta, False)
        rho[:, j] = fd(v)
        rho_c[:, j] = fc(v)
        ranges[m] = _converging_ranges(v, rho[:, j], fd)
        ranges_c[m] = _converging_ranges(v, rho_c[:, j], fc)
    return Condition15Result(v, orders, freq, gain, rho, rho_c, ranges, ranges_c, case.label)


def _converging_ranges(v, rho, fun) -> list[tuple[float, float]]:
    ok = rho < 1.0
    out = []
    i = 0
    n = v.size
    while i < n:
        if not ok[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and ok[j + 1]:
            j += 1
        lo = float(v[i]) if i == 0 else _crossing(fun, v[i - 1], v[i])
        hi = float(v[j]) if j == n - 1 else _crossing(fun, v[j], v[j + 1])
        out.append((lo, hi))
        i = j + 1
    return out


def _crossing(fun, a, b) -> float:
    f = lambda x: float(fun(np.array([x]))[0]) - 1.0  # noqa: E731
    fa, fb = f(a), f(b)
    if not (np.isfinite(fa) and np.isfinite(fb)) or fa * fb > 0:
        return float(0.5 * (a + b))
    if fa == 0:
        return float(a)
    if fb == 0:
        return float(b)
    import scipy.optimize  # imported here: about 1 s, and only this search needs it

    return float(scipy.optimize.brentq(f, a, b, xtol=1e-9 * max(1.0, b)))


def convergence_limit_rps(design, plant=None, *, order: float | None = None,
                          lo_rps: float = 0.5, hi_rps: float = 200.0, step_rps: float = 0.25,
                          discrete: bool = True, actuator=None) -> float | None:
    """Lowest speed above ``lo_rps`` at which order-``order`` learning stops converging.

    The first crossing of rho_m = 1 (condition (15)) going up from ``lo_rps``,
    rev/s; None when rho_m < 1 up to ``hi_rps``; ``lo_rps`` when it already
    fails there.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers.design import design_controller
    >>> round(convergence_limit_rps(design_controller(), paper.nominal_plant()), 2)
    34.52
    """
    c15 = condition_15(design, plant, speeds_rps=speed_grid(lo_rps, hi_rps, step_rps),
                       orders=None if order is None else [order], actuator=actuator)
    m = c15.orders[0]
    ranges = (c15.converging_speed_ranges if discrete
              else c15.converging_speed_ranges_continuous)[m]
    if not ranges or ranges[0][0] > c15.speeds_rps[0]:
        return float(c15.speeds_rps[0])
    hi = ranges[0][1]
    return None if hi >= c15.speeds_rps[-1] else hi
