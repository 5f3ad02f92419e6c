"""Conditions (8), (9) and (15) of the paper, continuous and discrete.

See :mod:`hdtorque.analysis.stability` for the overview; the plants and the
loop's frequency responses are in :mod:`hdtorque.analysis.loop_models`.
"""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import scipy.optimize

from ..errors import DesignError, ParameterError
from ..lti.realize import continuous_ss
from .loop_models import (
    FOURIER_KINDS,
    MEMORY_KINDS,
    _discrete_plant,
    _fourier_gain,
    _imc,
    _learning_gains,
    _plant_zpk,
    _table_factor,
    plant_cases,
)

__all__ = ["Condition8Result", "Condition9Result", "Condition15Result", "condition_8",
           "condition_9", "condition_15", "speed_grid", "revolutions_for_reduction",
           "convergence_limit_rps"]

_TWO_PI = 2.0 * math.pi
#: Largest speed grid a stability evaluation accepts.
MAX_SPEED_POINTS = 100_000


# ----------------------------------------------------------------------- condition (8)


@dataclasses.dataclass(frozen=True, eq=False)
class Condition8Result:
    """Condition (8): stability of the IMC loop on the actual plant.

    Attributes
    ----------
    roots : ndarray of complex
        Roots of ``1 + Q_im (P P_n^-1 - 1) = 0`` after clearing denominators
        (the closed-loop poles of the IMC loop), rad/s.
    holds : bool
        All roots in the open left half-plane.
    discrete_poles : ndarray of complex
        Poles of the runtime's discrete loop (K, internal model, ZOH-sampled P).
    holds_discrete : bool
        All discrete poles strictly inside the unit circle.
    max_real_part : float
        Largest real part of ``roots``, rad/s.
    max_pole_radius : float
        Largest ``|z|`` of ``discrete_poles``.
    max_root_shift : float
        Largest distance, rad/s, between a continuous root s and the nearest
        discrete pole mapped back by ``log(z)/dt``: how much the runtime's loop
        differs from the continuous one. Multiple roots are ill-conditioned:
        with P = P_n, Q_im's four-fold pole at -wc splits by ~80 rad/s between
        the Tustin controller and the ZOH plant while both loops stay stable.
    plant : str
        Plant label.
    """

    roots: np.ndarray
    holds: bool
    discrete_poles: np.ndarray
    holds_discrete: bool
    max_real_part: float
    max_pole_radius: float
    max_root_shift: float
    plant: str = "P"

    @property
    def offending_roots(self) -> np.ndarray:
        """Roots with real part >= 0, rad/s."""
        return self.roots[self.roots.real >= 0]

    def message(self) -> str:
        """One-line verdict."""
        if self.holds and self.holds_discrete:
            return (f"condition (8) holds on {self.plant}: IMC loop stable (largest real part "
                    f"{self.max_real_part:.4g} rad/s, discrete radius {self.max_pole_radius:.6f})")
        bad = ", ".join(_fmt_complex(r) for r in self.offending_roots) or "none"
        return (f"condition (8) FAILS on {self.plant}: roots {bad} rad/s in the closed right "
                f"half-plane; discrete pole radius {self.max_pole_radius:.6f}")

    def to_dict(self) -> dict:
        """JSON form; complex numbers as [re, im] pairs."""
        return {"holds": bool(self.holds), "roots": _pairs(self.roots),
                "offending_roots": _pairs(self.offending_roots),
                "max_real_part": self.max_real_part,
                "holds_discrete": bool(self.holds_discrete),
                "discrete_poles": _pairs(self.discrete_poles),
                "max_pole_radius": self.max_pole_radius,
                "max_root_shift": self.max_root_shift, "plant": self.plant}


def _imc_feedback_zpk(design):
    """C = Q_im P_n^-1 / (1 - Q_im) as zeros, poles, gain (minimal: IMC as unity feedback)."""
    qz, qp, qk = _imc(design).q_im_zpk()
    qss = continuous_ss((qz, qp, qk), name="Q_im")
    dq = float(qss.D[0, 0])
    if abs(1.0 - dq) < 1e-12:
        raise DesignError("Q_im(inf) = 1: 1 - Q_im is strictly proper and IMC is not a "
                          "proper feedback")
    zeros_1mq = np.linalg.eigvals(qss.A + qss.B @ qss.C / (1.0 - dq))
    nz, npol, nk = _imc(design).nominal
    zeros = np.concatenate([np.asarray(qz, complex), np.asarray(npol, complex)])
    poles = np.concatenate([zeros_1mq, np.asarray(nz, complex)])
    return zeros, poles, qk / (nk * (1.0 - dq))


def _feedback_a(a1, b1, c1, d1, a2, b2, c2, d2):
    """A of the loop u1 = y2 + r, u2 = -y1 (system 1 forward, system 2 in feedback)."""
    n1, n2 = a1.shape[0], a2.shape[0]
    b1 = b1.reshape(n1, 1)
    b2 = b2.reshape(n2, 1)
    c1 = c1.reshape(1, n1)
    c2 = c2.reshape(1, n2)
    g = 1.0 / (1.0 + float(d1) * float(d2))
    # u1 = g (c2 x2 - d2 c1 x1); y1 = c1 x1 + d1 u1
    u1 = g * np.hstack([-float(d2) * c1, c2])
    y1 = np.hstack([c1, np.zeros((1, n2))]) + float(d1) * u1
    a = np.zeros((n1 + n2, n1 + n2))
    a[:n1, :n1] = a1
    a[n1:, n1:] = a2
    a[:n1, :] += b1 @ u1
    a[n1:, :] += b2 @ (-y1)
    return a


def _runtime_loop_a(design, pd):
    """A of the runtime's discrete IMC loop: K, internal model M, sampled plant P_d."""
    k, m = _imc(design).k, _imc(design).model
    nk, nm, npl = k.order, m.order, pd.order
    n = nk + nm + npl
    ck = np.zeros(n)
    ck[:nk] = k.C
    cm = np.zeros(n)
    cm[nk:nk + nm] = m.C
    cp = np.zeros(n)
    cp[nk + nm:] = pd.C
    # e_in = r - y + y_m, y = cp x + Dp u_fb, y_m = cm x + Dm u_fb, u_fb = ck x + Dk e_in
    g = 1.0 / (1.0 + k.D * pd.D - k.D * m.D)
    u_fb = g * (ck + k.D * (cm - cp))
    e_in = -cp - pd.D * u_fb + cm + m.D * u_fb
    a = np.zeros((n, n))
    a[:nk, :nk] = k.A
    a[nk:nk + nm, nk:nk + nm] = m.A
    a[nk + nm:, nk + nm:] = pd.A
    a[:nk, :] += np.outer(k.B, e_in)
    a[nk:nk + nm, :] += np.outer(m.B, u_fb)
    a[nk + nm:, :] += np.outer(pd.B, u_fb)
    return a


def condition_8(design, plant=None, *, config=None, plant_method: str = "zoh"
                ) -> Condition8Result:
    """Condition (8): roots of ``1 + Q_im (P P_n^-1 - 1) = 0``, continuous and discrete.

    Parameters
    ----------
    design : ControllerDesign or ImcDesign
        Gives Q_im, P_n and the runtime's IMC realizations.
    plant : control system or (zeros, poles, gain), optional
        Actual plant P (default: :func:`scenario_plant` of ``config``).
    config : Config, optional
        Scenario for the default plant.
    plant_method : str
        Sampling of P for the discrete loop (``"zoh"``: a D/A-driven plant).

    Returns
    -------
    Condition8Result

    Notes
    -----
    Eq. (8) times ``(1 - Q_im) P`` is ``1 + Q_im (P P_n^-1 - 1) = 0``, the
    characteristic equation of the IMC loop of eq. (3). Its roots are computed
    as the eigenvalues of the unity-feedback loop of balanced realizations of P
    and ``C = Q_im P_n^-1 / (1 - Q_im)`` (never from the raw polynomial, whose
    coefficients reach 1e20). Clearing denominators keeps a pole of P that C
    cancels as a root, as it must: a cancelled unstable pole is an unstable
    loop. The discrete loop is the runtime's: ``design.imc.k``,
    ``design.imc.model`` and P sampled with ``plant_method``; its poles include
    the internal model's own (stable) modes.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers.design import design_controller
    >>> c8 = condition_8(design_controller(), 1.5 * paper.nominal_plant())
    >>> c8.holds, c8.holds_discrete, len(c8.roots)
    (True, True, 8)
    """
    case = plant_cases(plant, config=config)
    if len(case) != 1:
        raise ParameterError("condition_8 takes one plant; use stability_report for a set")
    case = case[0]
    pz = _plant_zpk(case.sys)
    dt = design.dt
    pss = continuous_ss(case.sys if isinstance(case.sys, control.StateSpace) else pz, name="P")
    css = continuous_ss(_imc_feedback_zpk(design), name="C")
    a = _feedback_a(pss.A, pss.B, pss.C, pss.D[0, 0], css.A, css.B, css.C, css.D[0, 0])
    roots = np.sort_complex(np.linalg.eigvals(a))
    pd = _discrete_plant(pz, dt, plant_method)
    zpoles = np.linalg.eigvals(_runtime_loop_a(design, pd))
    zpoles = zpoles[np.argsort(-np.abs(zpoles))]
    with np.errstate(divide="ignore"):
        s_eq = np.log(zpoles.astype(complex)) / dt
    shift = float(max((np.min(np.abs(s_eq - r)) for r in roots), default=0.0))
    max_re = float(np.max(roots.real)) if roots.size else -math.inf
    radius = float(np.max(np.abs(zpoles))) if zpoles.size else 0.0
    return Condition8Result(roots, bool(max_re < 0), zpoles, bool(radius < 1.0), max_re, radius,
                            shift, case.label)


# ----------------------------------------------------------------------- condition (9)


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
            d["value_discrete"] = _nan_list(self.value_discrete)
        return d


def condition_9(design, plant=None, *, speed_rps: float | None = None, config=None,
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
        Actual plant P (default: :func:`scenario_plant` of ``config``).
    speed_rps : float, optional
        |Motor speed|, rev/s; required by the memory form, whose alpha and
        table act along the motor angle (order m is omega = m x speed).
    config : Config, optional
        Scenario for the default plant.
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
    case = plant_cases(plant, config=config)
    if len(case) != 1:
        raise ParameterError("condition_9 takes one plant; use stability_report for a set")
    case = case[0]
    pz = _plant_zpk(case.sys)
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
    pd = _discrete_plant(pz, design.dt, plant_method)

    def alpha(om):
        if not memory:
            return np.ones(np.shape(om))
        return design.alpha_response(np.asarray(om, float) / speed)

    def cont(om):
        g, _ = _learning_gains(design, pz, om, pd)
        return np.abs(beta * alpha(om) - g)

    def disc(om):
        _, gd = _learning_gains(design, pz, om, pd)
        fac = _table_factor(om, s.memory_cells, speed) if memory else 1.0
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
        res = scipy.optimize.minimize_scalar(
            lambda x: -float(np.nan_to_num(fun(np.array([math.exp(x)]))[0], nan=-np.inf)),
            bounds=(math.log(lo), math.log(hi)), method="bounded",
            options={"xatol": 1e-9})
        if -res.fun > best_v:
            best_w, best_v = math.exp(res.x), float(-res.fun)
    return best_w, best_v


# ---------------------------------------------------------------------- condition (15)


def speed_grid(lo_rps: float, hi_rps: float, step_rps: float | None = None) -> np.ndarray:
    """Motor speeds lo, lo + step, ..., hi (rev/s); ``lo == hi`` gives one speed.

    Raises
    ------
    ParameterError
        A reversed (hi < lo) or empty range, a step <= 0, a speed <= 0.

    Examples
    --------
    >>> speed_grid(10, 12, 1).tolist()
    [10.0, 11.0, 12.0]
    >>> speed_grid(5, 5).tolist()
    [5.0]
    >>> speed_grid(12, 10, 1)
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: speed range is reversed: hi 10 rev/s < lo 12 rev/s
    """
    lo = _finite_speed("lo", lo_rps)
    hi = _finite_speed("hi", hi_rps)
    if lo <= 0:
        raise ParameterError(f"speed range lo must be > 0 rev/s, got {lo_rps!r}")
    if hi < lo:
        raise ParameterError(f"speed range is reversed: hi {hi_rps!r} rev/s < lo {lo_rps!r} rev/s")
    if hi == lo:
        return np.array([lo])
    if step_rps is None:
        raise ParameterError("a speed range with hi > lo needs a step, got none")
    step = _finite_speed("step", step_rps)
    if step <= 0:
        raise ParameterError(f"speed range step must be > 0 rev/s, got {step_rps!r}")
    n = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if n > MAX_SPEED_POINTS:
        raise ParameterError(f"speed range {lo:g}:{hi:g}:{step:g} rev/s has {n} points, "
                             f"more than {MAX_SPEED_POINTS}; use a larger step")
    v = lo + step * np.arange(n)
    if v[-1] < hi - 1e-9 * step:
        v = np.append(v, hi)
    return v


def _finite_speed(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"speed range {name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ParameterError(f"speed range {name} must be finite, got {value!r}")
    return v


def _check_speeds(speeds_rps) -> np.ndarray:
    v = np.atleast_1d(np.asarray(speeds_rps, float))
    if v.ndim != 1 or v.size == 0:
        raise ParameterError("speeds_rps must be a non-empty 1-d list of speeds, got "
                             f"{np.asarray(speeds_rps).tolist()!r}")
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise ParameterError(f"speeds_rps must be finite and > 0 rev/s, got {v.tolist()!r}")
    if v.size > 1 and np.any(np.diff(v) <= 0):
        raise ParameterError("speeds_rps must increase strictly (a reversed range?), got "
                             f"{v[:6].tolist()!r}{' ...' if v.size > 6 else ''}")
    return v


def revolutions_for_reduction(rho, db: float = 20.0):
    """Revolutions for the learned error to shrink by ``db`` dB: ceil(log(10^(-db/20))/log(rho)).

    None where rho >= 1 (no convergence); 1 where rho = 0.

    Examples
    --------
    >>> revolutions_for_reduction(0.5), revolutions_for_reduction(1.2)
    (4, None)
    """
    rho = float(rho)
    if not rho < 1.0:
        return None
    if rho <= 0.0:
        return 1
    return int(math.ceil(math.log(10.0 ** (-db / 20.0)) / math.log(rho) - 1e-12))


def _rho_function(design, pz, pd, order, j, beta, discrete):
    def rho(v_rps):
        v = np.atleast_1d(np.asarray(v_rps, float))
        om = _TWO_PI * order * v
        g, gd = _learning_gains(design, pz, om, pd)
        k = _fourier_gain(design, _TWO_PI * v, j)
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
                out.append({"speed_rps": float(v), "order": _order_key(m, num=True),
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
                "converging_speed_range_rps": _ranges_json(self.converging_speed_ranges),
                "converging_speed_range_rps_continuous":
                    _ranges_json(self.converging_speed_ranges_continuous)}


def condition_15(design, plant=None, *, speeds_rps=None, orders=None, config=None,
                 plant_method: str = "zoh") -> Condition15Result:
    """Condition (15): per-revolution convergence factor of each learned order over speed.

    Parameters
    ----------
    design : ControllerDesign
        A Fourier-form design (``dob-rlc``, ``dob-rlc-pc``): K from its gain
        table (``design.gain`` over ``design.gain_speeds``), 1 for the paper's
        eq. (14); ``leak`` enters as ``(1 - leak) - K G``.
    plant : control system or (zeros, poles, gain), optional
        Actual plant P (default: :func:`scenario_plant` of ``config``).
    speeds_rps : array_like, optional
        Strictly increasing |motor speeds|, rev/s (see :func:`speed_grid`);
        default the scenario's initial speed.
    orders : sequence of float, optional
        Default: the design's learned orders.
    config : Config, optional
        Scenario for the default plant and speed.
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
    from ..config import Config

    cfg = config or Config()
    if speeds_rps is None:
        speeds_rps = [cfg.scenario.initial_speed_rps]
    v = _check_speeds(speeds_rps)
    orders = tuple(float(m) for m in (design.orders if orders is None else orders))
    if not orders or any(not (m > 0 and math.isfinite(m)) for m in orders):
        raise ParameterError(f"orders must be a non-empty list of positive orders, got {orders!r}")
    case = plant_cases(plant, config=cfg)
    if len(case) != 1:
        raise ParameterError("condition_15 takes one plant; use stability_report for a set")
    case = case[0]
    pz = _plant_zpk(case.sys)
    pd = _discrete_plant(pz, design.dt, plant_method)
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
        gain[:, j] = _fourier_gain(design, _TWO_PI * v, jj)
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
    return float(scipy.optimize.brentq(f, a, b, xtol=1e-9 * max(1.0, b)))


def convergence_limit_rps(design, plant=None, *, order: float | None = None,
                          lo_rps: float = 0.5, hi_rps: float = 200.0, step_rps: float = 0.25,
                          discrete: bool = True, config=None) -> float | None:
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
                       orders=None if order is None else [order], config=config)
    m = c15.orders[0]
    ranges = (c15.converging_speed_ranges if discrete
              else c15.converging_speed_ranges_continuous)[m]
    if not ranges or ranges[0][0] > c15.speeds_rps[0]:
        return float(c15.speeds_rps[0])
    hi = ranges[0][1]
    return None if hi >= c15.speeds_rps[-1] else hi


# ---------------------------------------------------------------------------- helpers


def _intersect(a, b):
    out = []
    for lo1, hi1 in a:
        for lo2, hi2 in b:
            lo, hi = max(lo1, lo2), min(hi1, hi2)
            if lo <= hi:
                out.append((lo, hi))
    return out


def _order_key(m, *, num=False):
    if float(m).is_integer():
        return int(m) if num else str(int(m))
    return float(m) if num else str(m)


def _ranges_json(ranges: dict) -> dict:
    return {_order_key(m): [[float(lo), float(hi)] for lo, hi in r] for m, r in ranges.items()}


def _pairs(values) -> list:
    return [[float(np.real(x)), float(np.imag(x))] for x in np.asarray(values, complex)]


def _nan_list(values) -> list:
    return [None if not np.isfinite(x) else float(x) for x in np.asarray(values, float)]


def _fmt_complex(x) -> str:
    x = complex(x)
    if abs(x.imag) < 1e-9 * max(1.0, abs(x)):
        return f"{x.real:.4g}"
    return f"{x.real:.4g}{x.imag:+.4g}j"
