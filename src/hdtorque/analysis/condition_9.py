"""Condition (9) of the paper: ``|alpha - Q_do H| < 1`` over frequency (memory form).

See :mod:`hdtorque.analysis.stability` for the overview; the plants and the
loop's frequency responses are in :mod:`hdtorque.analysis.loop_models`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..errors import ParameterError
from .formatting import nan_list
from .loop_models import (
    MEMORY_KINDS,
    discrete_plant,
    learning_gains,
    plant_cases,
    plant_zpk,
    table_factor,
)

__all__ = ["Condition9Result", "condition_9"]

_TWO_PI = 2.0 * math.pi


@dataclasses.dataclass(frozen=True, eq=False)
class Condition9Result:
    """Condition (9): ``|alpha - Q_do H| < 1`` over frequency.

    Attributes
    ----------
    frequency_hz : ndarray
        Evaluation grid, Hz: up to the Nyquist frequency, for the memory form
        up to the table's highest order cells/2 at ``speed_rps``.
    value, value_discrete : ndarray
        ``|alpha - Q_do H|`` (continuous, eq. (9)) and the runtime's
        ``|(1 - leak) alpha - S G_d|``; S is the memory table's cell-average and
        interpolation factor (1 for the other kinds).
    max, at_hz : float
        Largest discrete value and where, Hz.
    max_continuous, at_hz_continuous : float
        Largest continuous value and where, Hz.
    holds, holds_continuous : bool
        ``max < 1`` (discrete, the runtime) and the continuous verdict.
    max_difference, max_difference_at_hz : float
        Largest |continuous - discrete| and where, Hz.
    speed_rps : float or None
        Motor speed of the memory form's alpha and table, rev/s.
    alpha : str
        Description of alpha.
    plant : str
        Plant label.
    """

    frequency_hz: np.ndarray
    value: np.ndarray
    value_discrete: np.ndarray
    max: float
    at_hz: float
    max_continuous: float
    at_hz_continuous: float
    holds: bool
    holds_continuous: bool
    max_difference: float
    max_difference_at_hz: float
    speed_rps: float | None
    alpha: str
    plant: str = "P"

    def message(self) -> str:
        """One-line verdict."""
        verdict = "holds" if self.holds else "FAILS"
        at = f" at {self.speed_rps:.4g} rps" if self.speed_rps is not None else ""
        return (f"condition (9) {verdict} on {self.plant}{at} with {self.alpha}: max |alpha - "
                f"Q_do H| = {self.max:.4f} at {self.at_hz:.4g} Hz (continuous "
                f"{self.max_continuous:.4f} at {self.at_hz_continuous:.4g} Hz)")

    def to_dict(self, *, curves: bool = False) -> dict:
        """JSON form (``curves``: include the grid and both curves)."""
        d = {"holds": bool(self.holds), "max": self.max, "at_hz": self.at_hz,
             "holds_continuous": bool(self.holds_continuous),
             "max_continuous": self.max_continuous, "at_hz_continuous": self.at_hz_continuous,
             "max_difference": self.max_difference,
             "max_difference_at_hz": self.max_difference_at_hz,
             "speed_rps": self.speed_rps, "alpha": self.alpha, "plant": self.plant}
        if curves:
            d["frequency_hz"] = self.frequency_hz.tolist()
            d["value"] = self.value.tolist()
            d["value_discrete"] = nan_list(self.value_discrete)
        return d


def condition_9(design, plant=None, *, speed_rps: float | None = None, actuator=None,
                n_points: int = 2000, f_min_hz: float = 0.1, plant_method: str = "zoh"
                ) -> Condition9Result:
    """Condition (9): ``max_omega |alpha - Q_do H(j omega)|`` and where it is reached.

    Parameters
    ----------
    design : ControllerDesign
        alpha is the memory form's zero-phase filter along the cycle,
        ``design.alpha_response`` at order omega/speed (``memory_alpha``,
        ``memory_alpha_order``, ``memory_cells``); alpha = 1 for every other
        kind (the learning law (6) without filter). ``leak`` multiplies alpha.
    plant : control system, (zeros, poles, gain), optional
        Actual plant P (default: the linearization of ``actuator``, :func:`linearized_plant`).
    speed_rps : float, optional
        |Motor speed|, rev/s; required by the memory form, whose alpha and
        table act along the motor angle (order m is omega = m x speed).
    actuator : PhysicalActuator, optional
        Actuator (parameters, load, initial speed) whose linearization is the
        default plant and the base of ActuatorParams plants (default: the paper's
        actuator on the pendulum at its initial speed).
    n_points : int
        Points of the log-spaced grid from ``f_min_hz`` up (see
        ``Condition9Result.frequency_hz``); the maxima are refined between
        grid points.
    f_min_hz : float
        Lowest frequency, Hz.
    plant_method : str
        Sampling of P for the discrete evaluation.

    Returns
    -------
    Condition9Result

    Notes
    -----
    Eq. (7): per cycle the learned error obeys ``e^{i+1} = (alpha - Q_do H) e^i
    + ...``. With alpha = 1 the value tends to 1 as Q_do rolls off, so (9)
    holds at best marginally at high frequency and fails wherever the phase of
    Q_do H lags by more than 90 degrees: the memory form needs alpha < 1
    there, and the paper's Fourier form only needs (15) at its learned
    frequencies. The discrete value
    includes the memory table: a cell averages the DOB output (sinc) and the
    readout interpolates linearly between cell centres (sinc^2), so the update
    multiplies order ``omega/speed`` by ``S = sinc^3``; the table holds orders up
    to cells/2 only.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers.design import design_controller
    >>> from hdtorque.controllers.settings import ControllerSettings
    >>> d = design_controller(ControllerSettings(name="dob-rlc-memory"))
    >>> c9 = condition_9(d, paper.nominal_plant(), speed_rps=11.4)
    >>> c9.holds, round(c9.max, 3)
    (True, 0.993)
    """
    case = plant_cases(plant, actuator=actuator)
    if len(case) != 1:
        raise ParameterError("condition_9 takes one plant; use stability_report for a set")
    case = case[0]
    pz = plant_zpk(case.sys)
    s = design.settings
    memory = s.name in MEMORY_KINDS
    if speed_rps is not None:
        speed_rps = abs(float(speed_rps))
        if not math.isfinite(speed_rps):
            raise ParameterError(f"speed_rps must be finite, got {speed_rps!r}")
    if memory and not speed_rps:
        raise ParameterError("condition_9 of the memory form needs speed_rps > 0 rev/s (alpha "
                             f"and the table act along the motor angle), got {speed_rps!r}")
    speed = _TWO_PI * speed_rps if speed_rps is not None else 0.0
    beta = 1.0 - s.leak
    nyq = math.pi / design.dt
    # the table holds orders up to cells/2: evaluate both forms up to there
    w_top = min(0.999 * nyq, 0.5 * s.memory_cells * speed) if memory else 0.999 * nyq
    w = np.geomspace(_TWO_PI * f_min_hz, w_top, int(n_points))
    pd = discrete_plant(pz, design.dt, plant_method)

    def alpha(om):
        if not memory:
            return np.ones(np.shape(om))
        return design.alpha_response(np.asarray(om, float) / speed)

    def cont(om):
        g, _ = learning_gains(design, pz, om, pd)
        return np.abs(beta * alpha(om) - g)

    def disc(om):
        _, gd = learning_gains(design, pz, om, pd)
        fac = table_factor(om, s.memory_cells, speed) if memory else 1.0
        return np.abs(beta * alpha(om) - fac * gd)

    vc = cont(w)
    vd = disc(w)
    wc_max, mc = _refine_max(cont, w, vc)
    wd_max, md = _refine_max(disc, w, vd)
    diff = np.abs(vc - vd)
    j = int(np.nanargmax(diff)) if np.any(np.isfinite(diff)) else 0
    if memory:
        desc = (f"memory alpha a={s.memory_alpha:g}, cutoff order {s.memory_alpha_order:g}, "
                f"{s.memory_cells} cells")
    else:
        desc = "alpha = 1"
    if s.leak:
        desc += f", leak {s.leak:g}"
    return Condition9Result(w / _TWO_PI, vc, vd, md, wd_max / _TWO_PI, mc, wc_max / _TWO_PI,
                            bool(md < 1.0), bool(mc < 1.0),
                            float(diff[j]) if np.isfinite(diff[j]) else 0.0, float(w[j] / _TWO_PI),
                            speed_rps, desc, case.label)


def _refine_max(fun, w, v):
    """Grid maximum refined by a bounded search on log omega between the neighbours."""
    if not np.any(np.isfinite(v)):
        return float(w[0]), math.nan
    i = int(np.nanargmax(v))
    lo, hi = w[max(i - 1, 0)], w[min(i + 1, w.size - 1)]
    best_w, best_v = float(w[i]), float(v[i])
    if hi > lo:
        import scipy.optimize  # imported here: about 1 s, and only this search needs it

        res = scipy.optimize.minimize_scalar(
            lambda x: -float(np.nan_to_num(fun(np.array([math.exp(x)]))[0], nan=-np.inf)),
            bounds=(math.log(lo), math.log(hi)), method="bounded",
            options={"xatol": 1e-9})
        if -res.fun > best_v:
            best_w, best_v = math.exp(res.x), float(-res.fun)
    return best_w, best_v
