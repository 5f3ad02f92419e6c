"""Steady-state tracking errors: eq. (11) for IMC alone, eq. (10) with the learning.

Signals are sums of sinusoids ``amplitude * sin(2 pi f t + phase)`` (the
convention of :class:`hdtorque.Reference` and of ``LinearPlant(sinusoids=)``);
a component of frequency 0 is a constant ``amplitude``. Each prediction is
made twice: with the paper's continuous transfer functions and with the
runtime's discrete realizations on the ZOH-sampled plant (the simulator's
sampled r and held d).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..errors import DesignError, ParameterError
from .condition_8 import condition_8
from .loop_models import (
    FOURIER_KINDS,
    MEMORY_KINDS,
    continuous_parts,
    discrete_parts,
    discrete_plant,
    fourier_gain,
    plant_cases,
    plant_zpk,
    table_factor,
)

__all__ = ["ErrorComponent", "SteadyStateResult", "imc_steady_state", "learning_steady_state"]

_TWO_PI = 2.0 * math.pi


@dataclasses.dataclass(frozen=True)
class ErrorComponent:
    """One frequency of the steady-state error e = r - y.

    Attributes
    ----------
    frequency_hz : float
        Hz (0: constant).
    amplitude_nm, phase_rad : float
        Discrete prediction (the runtime on the sampled plant):
        ``e = amplitude sin(2 pi f t + phase)``.
    amplitude_nm_continuous, phase_rad_continuous : float
        The paper's continuous formula.
    imc_amplitude_nm : float
        IMC alone, eq. (11) (discrete), for comparison.
    learned : bool
        The learning acts at this frequency (eq. (10) or its alpha form).
    """

    frequency_hz: float
    amplitude_nm: float
    phase_rad: float
    amplitude_nm_continuous: float
    phase_rad_continuous: float
    imc_amplitude_nm: float
    learned: bool = False

    def to_dict(self) -> dict:
        """JSON form."""
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True, eq=False)
class SteadyStateResult:
    """Predicted steady-state error as a sum of sinusoids.

    Attributes
    ----------
    equation : str
        ``"11"`` (IMC alone) or ``"10"`` (with the learning).
    components : tuple of ErrorComponent
        One per distinct frequency of r and d.
    plant : str
        Plant label.
    speed_rps : float or None
        Motor speed of the learning, rev/s.
    """

    equation: str
    components: tuple
    plant: str = "P"
    speed_rps: float | None = None

    def signal(self, t, *, discrete: bool = True) -> np.ndarray:
        """The predicted e(t), Nm, at times ``t`` (s)."""
        t = np.asarray(t, float)
        e = np.zeros_like(t)
        for c in self.components:
            a, ph = ((c.amplitude_nm, c.phase_rad) if discrete
                     else (c.amplitude_nm_continuous, c.phase_rad_continuous))
            if c.frequency_hz == 0:
                e += a
            else:
                e += a * np.sin(_TWO_PI * c.frequency_hz * t + ph)
        return e

    def amplitude(self, frequency_hz: float, *, discrete: bool = True) -> float:
        """Error amplitude at ``frequency_hz`` (Nm); 0 if there is no such component."""
        for c in self.components:
            if math.isclose(c.frequency_hz, frequency_hz, rel_tol=1e-9, abs_tol=1e-12):
                return c.amplitude_nm if discrete else c.amplitude_nm_continuous
        return 0.0

    @property
    def max_difference(self) -> float:
        """Largest |discrete - continuous| of the complex error amplitudes, Nm."""
        diffs = [abs(c.amplitude_nm * np.exp(1j * c.phase_rad)
                     - c.amplitude_nm_continuous * np.exp(1j * c.phase_rad_continuous))
                 for c in self.components]
        return float(max(diffs, default=0.0))

    def to_dict(self) -> dict:
        """JSON form."""
        return {"equation": self.equation, "plant": self.plant, "speed_rps": self.speed_rps,
                "components": [c.to_dict() for c in self.components],
                "max_difference_nm": self.max_difference}


def _phasors(signal, name) -> dict:
    """{frequency Hz: complex phasor A e^{j phase}} of (amplitude, f[, phase]) items."""
    out: dict = {}
    for item in signal:
        try:
            vals = [float(x) for x in item]
        except (TypeError, ValueError):
            raise ParameterError(f"{name} components must be (amplitude Nm, frequency Hz"
                                 f"[, phase rad]), got {item!r}") from None
        if len(vals) not in (2, 3) or not all(math.isfinite(x) for x in vals):
            raise ParameterError(f"{name} components must be finite (amplitude Nm, frequency "
                                 f"Hz[, phase rad]), got {item!r}")
        a, f = vals[0], vals[1]
        ph = vals[2] if len(vals) == 3 else 0.0
        if f < 0:
            raise ParameterError(f"{name} frequency must be >= 0 Hz, got {f!r}")
        out[f] = out.get(f, 0j) + (a if f == 0 else a * np.exp(1j * ph))
    return out


def _loop_responses(design, pz, pd, f):
    """Continuous and discrete pieces at f (Hz): error responses and learning quantities."""
    w = np.array([_TWO_PI * f])
    q, qdo, pn, p, _ = continuous_parts(design, pz, w)
    with np.errstate(divide="ignore", invalid="ignore"):
        one_q = 1.0 - q
        den = one_q * pn + q * p
        er_c = one_q * pn / den                   # e/r, eq. (11)
        ed_c = -p * er_c                          # e/d, eq. (11)
        if not np.isfinite(p[0]):                 # a pole of P at j omega
            er_c = np.zeros(1, complex)
            ed_c = -one_q * pn / q
        sp_c = -ed_c                              # y/u_ff = P/(1 + P C)
        # d_hat = (Q_u C + Q_y) e - Q_y r with C = Q/(P_n (1 - Q)), Q_u = Q_do, Q_y = Q_do/P_n
        qc_c = qdo * q / (pn * one_q) + qdo / pn if one_q[0] != 0 else np.array([np.inf + 0j])
        qy_c = qdo / pn
    k, m, qu, qy, pdz = discrete_parts(design, pd, w)
    one_km = 1.0 - k * m
    den_d = one_km + k * pdz
    er_d = one_km / den_d
    ed_d = -pdz * one_km / den_d
    sp_d = -ed_d
    with np.errstate(divide="ignore", invalid="ignore"):
        qc_d = qu * k / one_km + qy if one_km[0] != 0 else np.array([np.inf + 0j])
    return {"c": (er_c[0], ed_c[0], sp_c[0], qc_c[0], qy_c[0]),
            "d": (er_d[0], ed_d[0], sp_d[0], qc_d[0], qy[0])}


def _check_loop(design, case, equation):
    c8 = condition_8(design, case)
    if not (c8.holds and c8.holds_discrete):
        raise DesignError(f"eq. ({equation}) needs a stable IMC loop, but condition (8) fails: "
                          + c8.message())


def _component(f, r, d, parts, learned_terms):
    out = {}
    for kind in ("c", "d"):
        er, ed, sp, qc, qy = parts[kind]
        e0 = er * r + ed * d
        e = e0
        if learned_terms is not None:
            beta_alpha, kappa_c, kappa_d = learned_terms
            kappa = kappa_c if kind == "c" else kappa_d
            lam = qc * e0 - qy * r            # DOB output with u_ff = 0
            g = qc * sp                       # learning gain G (Q_do H or G_d)
            den = 1.0 - beta_alpha + kappa * g
            if not np.isfinite(qc):           # at DC: d_hat ~ e / (1 - Q), e -> N r/(C + N) = 0
                e = 0j
            elif den == 0:
                raise DesignError(f"the learning has no steady state at {f:g} Hz "
                                  "(1 - alpha + K G = 0)")
            else:
                u = kappa * lam / den
                e = e0 - sp * u
        out[kind] = (e, e0)
    (ec, _), (ed_, e0d) = out["c"], out["d"]
    return ec, ed_, e0d


def _make(f, ec, ed, e0d, learned):
    if f == 0:
        return ErrorComponent(0.0, float(np.real(ed)), 0.0, float(np.real(ec)), 0.0,
                              float(np.real(e0d)), learned)
    return ErrorComponent(float(f), float(abs(ed)), float(np.angle(ed)) if ed != 0 else 0.0,
                          float(abs(ec)), float(np.angle(ec)) if ec != 0 else 0.0,
                          float(abs(e0d)), learned)


def imc_steady_state(design, plant=None, *, r=(), d=(), actuator=None,
                     plant_method: str = "zoh") -> SteadyStateResult:
    """Eq. (11): steady-state error of IMC alone for sinusoidal r and input disturbance d.

    Parameters
    ----------
    design : ControllerDesign or ImcDesign
        Only the IMC part is used.
    plant : control system or (zeros, poles, gain), optional
        Actual plant P (default: the linearization of ``actuator``).
    r, d : sequence of (amplitude Nm, frequency Hz[, phase rad])
        ``r = sum A sin(2 pi f t + phase)``; d enters at the plant input,
        ``y = P (u + d)``, eq. (2). Frequency 0: a constant A.
    actuator : PhysicalActuator, optional
        Actuator whose linearization is the default plant (default: the paper's
        actuator on the pendulum at its initial speed).
    plant_method : str
        Sampling of P for the discrete prediction.

    Returns
    -------
    SteadyStateResult

    Raises
    ------
    DesignError
        If condition (8) fails: the loop has no steady state.

    Notes
    -----
    Continuous, eq. (11): ``e = (1 - Q_im) (r - P d) / (1 + Q_im (P P_n^-1 - 1))``,
    evaluated as ``(1 - Q_im) P_n (r - P d) / ((1 - Q_im) P_n + Q_im P)``.
    Discrete, with the runtime's K = Q_im P_n^-1 and M = P_n realizations and
    the sampled P_d: ``e = (1 - K M)(r - P_d d) / (1 - K M + K P_d)``.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers import ImcParams, design_imc
    >>> ss = imc_steady_state(design_imc(ImcParams()), 1.2 * paper.nominal_plant(),
    ...                       r=[(1.0, 10.0)], d=[(0.5, 0.0)])
    >>> round(ss.amplitude(10.0), 3), abs(ss.amplitude(0.0)) < 1e-12  # integral action at DC
    (0.808, True)
    """
    case = plant_cases(plant, actuator=actuator)
    if len(case) != 1:
        raise ParameterError("imc_steady_state takes one plant")
    case = case[0]
    pz = plant_zpk(case.sys)
    _check_loop(design, case, "11")
    pd = discrete_plant(pz, design.dt, plant_method)
    rp, dp = _phasors(r, "r"), _phasors(d, "d")
    comps = []
    for f in sorted(set(rp) | set(dp)):
        parts = _loop_responses(design, pz, pd, f)
        ec, ed, e0d = _component(f, rp.get(f, 0j), dp.get(f, 0j), parts, None)
        comps.append(_make(f, ec, ed, e0d, False))
    return SteadyStateResult("11", tuple(comps), case.label, None)


def learning_steady_state(design, plant=None, *, speed_rps: float, r=(), d=(), actuator=None,
                          plant_method: str = "zoh", tol_order: float = 1e-6
                          ) -> SteadyStateResult:
    """Eq. (10): steady-state error with the learning, at constant motor speed.

    Components at frequencies the learning acts on converge to
    ``e = (1 - Q_im) r`` (alpha = 1, no leak: eq. (10), whatever P and d);
    the others keep the IMC error of eq. (11).

    Parameters
    ----------
    design : ControllerDesign
        ``dob-rlc``/``dob-rlc-pc`` (learned frequencies: its orders x speed) or
        ``dob-rlc-memory`` (every integer order up to memory_cells/2).
    plant : control system or (zeros, poles, gain), optional
        Actual plant P (default: the linearization of ``actuator``).
    speed_rps : float
        |Motor speed|, rev/s (> 0).
    r, d : sequence of (amplitude Nm, frequency Hz[, phase rad])
        As in :func:`imc_steady_state`; to be learned, a component must be
        periodic in the motor angle: f = m x speed, m an integer order.
    actuator : PhysicalActuator, optional
        Actuator whose linearization is the default plant (default: the paper's
        actuator on the pendulum at its initial speed).
    plant_method : str
        Sampling of P.
    tol_order : float
        Relative tolerance for f / speed to count as an integer order.

    Returns
    -------
    SteadyStateResult

    Raises
    ------
    DesignError
        If condition (8) fails, or the learning diverges at a learned
        frequency (|(1 - leak) alpha - K G| >= 1: conditions (9), (15)).

    Notes
    -----
    At a learned frequency the feedforward phasor U settles where one
    revolution's update leaves it unchanged: ``U = (1 - leak) alpha U +
    kappa (lambda - G U)``, with lambda the DOB output without feedforward,
    G = Q_do H (continuous) or G_d (discrete) and kappa the learning gain K
    (Fourier form) or the memory table's factor (discrete memory form). Then
    ``e = e_11 - P/(1 + P C) U``. For alpha = 1 and no leak kappa cancels and
    ``e = (1 - Q_im) r`` (continuous, eq. (10)); discretely
    ``e = N (1 - K M) r / (N (1 - K M) + K)`` with ``N = Q_y / Q_u`` the
    DOB's realized P_n^-1, which is ``(1 - Q_im,d) r`` for Tustin.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers.design import design_controller
    >>> ss = learning_steady_state(design_controller(), 1.2 * paper.nominal_plant(),
    ...                            speed_rps=5.0, r=[(1.0, 10.0)], d=[(1.0, 10.0, 0.3)])
    >>> round(ss.amplitude(10.0), 4), round(ss.amplitude(10.0, discrete=False), 4)
    (0.8931, 0.8931)
    >>> q = paper.q_im(2 * 3.141592653589793 * 40.0)  # eq. (10): |1 - Q_im(j 2 pi 10)|
    >>> round(float(abs(1 - q(2j * 3.141592653589793 * 10.0))), 4)
    0.8931
    """
    name = design.settings.name
    if name not in FOURIER_KINDS + MEMORY_KINDS:
        raise DesignError(f"eq. (10) is the steady state of the DOB-based learning "
                          f"({', '.join(FOURIER_KINDS + MEMORY_KINDS)}), not of {name!r}")
    try:
        v = abs(float(speed_rps))
    except (TypeError, ValueError):
        raise ParameterError(f"speed_rps must be a number, got {speed_rps!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(f"speed_rps must be > 0 rev/s, got {speed_rps!r}")
    case = plant_cases(plant, actuator=actuator)
    if len(case) != 1:
        raise ParameterError("learning_steady_state takes one plant")
    case = case[0]
    pz = plant_zpk(case.sys)
    _check_loop(design, case, "10")
    pd = discrete_plant(pz, design.dt, plant_method)
    s = design.settings
    beta = 1.0 - s.leak
    rp, dp = _phasors(r, "r"), _phasors(d, "d")
    comps = []
    for f in sorted(set(rp) | set(dp)):
        m = f / v
        terms = None  # a constant is rejected by IMC's integral action already
        if f > 0 and abs(m - round(m)) <= tol_order * max(1.0, m):
            m = float(round(m))
            terms = _learning_terms(design, m, v, beta)
        parts = _loop_responses(design, pz, pd, f)
        if terms is not None:
            _check_convergence(design, parts, terms, f, m, v)
        ec, ed, e0d = _component(f, rp.get(f, 0j), dp.get(f, 0j), parts, terms)
        comps.append(_make(f, ec, ed, e0d, terms is not None))
    return SteadyStateResult("10", tuple(comps), case.label, v)


def _learning_terms(design, m, v, beta):
    """(beta alpha, kappa continuous, kappa discrete) at order m, or None if not learned."""
    s = design.settings
    if s.name in MEMORY_KINDS:
        if m > s.memory_cells / 2:
            return None
        alpha = float(design.alpha_response([m])[0])
        speed = _TWO_PI * v
        return beta * alpha, 1.0, float(table_factor(np.array([m * speed]), s.memory_cells,
                                                      speed)[0])
    if m == 0:
        return None
    orders = [float(x) for x in design.orders]
    if m not in orders:
        return None
    k = complex(fourier_gain(design, np.array([_TWO_PI * v]), orders.index(m))[0])
    return beta, k, k


def _check_convergence(design, parts, terms, f, m, v):
    beta_alpha, _, kappa_d = terms
    er, ed, sp, qc, qy = parts["d"]
    rho = abs(beta_alpha - kappa_d * qc * sp)
    if not rho < 1.0:
        cond = "(15)" if design.settings.name in FOURIER_KINDS else "(9)"
        raise DesignError(f"the learning does not converge at order {m:g} ({f:.4g} Hz at "
                          f"{v:.4g} rps): |alpha - K G| = {rho:.3g} >= 1, condition {cond} "
                          "fails, so there is no steady state")
