"""Whether a per-revolution learner converges within a run whose ripple drifts (beyond the paper).

Condition (15) assumes the disturbance repeats every revolution (eq. (35)
with a constant ``lambda_m``). On the paper's pendulum it does not: the
transmitted torque follows r = -35.4 sin(q_m/N) from 0 to 35 Nm over a
25-revolution run (the local stiffness, and with it the resonance, steps at
the gear's breakpoints), and the ripple does work on the load through the
kinematic error, so the speed drifts revolution after revolution (by a sign
that flips across the resonance). This module follows the run revolution by
revolution on the nominal actuator model on the scenario's load:

* revolution i has its operating point (load angle, reference torque) and
  its linearization (:func:`hdtorque.controllers.pc_loop_gain.loop_plants`);
* the ripple's input-equivalent ``w*_i`` (the feedforward that cancels it,
  :mod:`hdtorque.analysis.ripple_model`) at the revolution's speed ``v_i``;
* the learned order's error ``eps_i = w*_i - w_i`` evolves by eq. (35) with
  the runtime's gain and leak, plus the drift of the target:
  ``eps_{i+1} = (beta - K G_d,i) eps_i + (w*_{i+1} - beta w*_i)``;
  each weight within ``max_feedforward_nm``; with a constant drift ``Delta``
  per revolution it settles at
  ``|Delta| / |1 - beta + K G_d|``, the residual a per-revolution learner
  leaves (``Delta ~ dw*/dv dv/drev + dw*/dtau dtau/drev``);
* the load's energy changes by the ripple's work and the reference's
  mismatch with gravity, which gives ``v_{i+1}``.

The same recursion without learning is IMC's run; the prediction is the
ratio of the learned order's amplitude over the last ``window`` revolutions
to IMC's, and the learner is predicted to converge within the run when that
ratio is at most ``target_ratio``. ``revolutions_needed`` is the first
revolution from which the ratio over a window is at most ``target_ratio``
(the recursion continued past the run's end); the learner itself is
predicted, without the runtime's supervisor (which halves or resets a
learned order that grows, ``controller.supervisor_revolutions``).

Limitation (measured, tests/scenarios/test_run_convergence.py): one
linearization on the gear's first stiffness segment serves the run. With a
linear gear it predicts the paper's dob-rlc on quasi-constant right (19 rev/s:
0.005 x IMC predicted, 0.009 x simulated; IMC's ripple 5.2 vs 5.5 Nm). With the
gear's stiffening above T1 = 14 Nm, reached after ~7 revolutions, the run at
19 rev/s is drift-limited (0.71 x IMC) while predicted to converge; the local
stiffness's linearization does not help (it predicts divergence at 23-29 rev/s,
where the runs converge).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..controllers import registry
from ..controllers.loops import zpk_response
from ..controllers.pc_loop_gain import LoadOperatingPoints, loop_plants
from ..errors import DesignError, ParameterError
from .formatting import order_key
from .loop_models import (
    FOURIER_KINDS,
    discrete_parts,
    discrete_plant,
    fourier_gain,
    g_discrete,
    imc_of,
)
from .ripple_model import ripple_response, ripple_work_per_revolution
from .speeds import check_speeds

__all__ = ["RunConvergence", "ScenarioConvergence", "run_convergence", "scenario_convergence",
           "velocity_error_constant", "VERDICTS"]

_TWO_PI = 2.0 * math.pi

#: Verdicts of a speed: the learner converges within the run; its update does not contract
#: (rho >= 1); it contracts but the drift keeps the residual above the target; it would
#: converge, in more revolutions than the run has; no learned order (IMC).
VERDICTS = ("converges", "diverges", "drift-limited", "too slow", "no learning")


@dataclasses.dataclass(frozen=True, eq=False)
class RunConvergence:
    """The predicted run at one initial speed.

    Attributes
    ----------
    speed_rps : float
        Initial |motor speed|, rev/s.
    revolutions : int
        Revolutions of the run.
    order : float or None
        The learned order reported (the design's first; None for IMC).
    speeds_rps, imc_speeds_rps : ndarray
        Predicted mean speed of each revolution with the learner and with IMC.
    amplitude_nm, imc_amplitude_nm : ndarray
        Predicted amplitude of ``order`` (IMC: order 2) per revolution, Nm.
    rho : ndarray
        ``|beta - K G_d|`` per revolution (condition (15) at the revolution's point).
    drift_floor : ndarray
        ``|w*_{i+1} - beta w*_i| / |1 - beta + K G_d| / |w*_i|`` per revolution: the
        residual the target's drift leaves, as a fraction of the ripple.
    ripple_sensitivity_nm_per_rps : float
        ``|d w*/d v|`` at the first revolution, Nm per rev/s (input-equivalent).
    ratio : float
        Mean amplitude over the last ``window`` revolutions, over IMC's.
    revolutions_needed : int or None
        First revolution (1-based) from which a window's ratio is at most the
        target; None within the horizon.
    converges : bool
        ``ratio <= target_ratio``.
    verdict : str
        One of :data:`VERDICTS`.
    window : int
    target_ratio : float
    """

    speed_rps: float
    revolutions: int
    order: float | None
    speeds_rps: np.ndarray
    imc_speeds_rps: np.ndarray
    amplitude_nm: np.ndarray
    imc_amplitude_nm: np.ndarray
    rho: np.ndarray
    drift_floor: np.ndarray
    ripple_sensitivity_nm_per_rps: float
    ratio: float
    revolutions_needed: int | None
    converges: bool
    verdict: str
    window: int
    target_ratio: float

    @property
    def drift_floor_last(self) -> float | None:
        """Mean drift floor over the run's last ``window`` revolutions (None without learning)."""
        f = self.drift_floor[max(0, self.revolutions - self.window): self.revolutions]
        return float(np.mean(f)) if f.size else None

    @property
    def speed_change_per_revolution_rps(self) -> float:
        """Mean speed change per revolution over the run, rev/s (learner's run)."""
        v = self.speeds_rps[: self.revolutions]
        return float((v[-1] - v[0]) / max(1, v.size - 1))

    def to_dict(self) -> dict:
        """JSON form (per-revolution arrays over the run only)."""
        n = self.revolutions
        last = slice(max(0, n - self.window), n)
        return {"speed_rps": self.speed_rps, "order": None if self.order is None
                else order_key(self.order, num=True),
                "converges": self.converges, "verdict": self.verdict,
                "ratio_to_imc": self.ratio, "revolutions_needed": self.revolutions_needed,
                "revolutions": n, "window": self.window, "target_ratio": self.target_ratio,
                "rho_first": float(self.rho[0]) if self.rho.size else None,
                "rho_last": float(np.mean(self.rho[last])) if self.rho.size else None,
                "drift_floor_last": self.drift_floor_last,
                "speed_change_per_revolution_rps": self.speed_change_per_revolution_rps,
                "final_speed_rps": float(self.speeds_rps[n - 1]),
                "imc_final_speed_rps": float(self.imc_speeds_rps[n - 1]),
                "ripple_sensitivity_nm_per_rps": self.ripple_sensitivity_nm_per_rps,
                "amplitude_nm_last": float(np.mean(self.amplitude_nm[last])),
                "imc_amplitude_nm_last": float(np.mean(self.imc_amplitude_nm[last])),
                "amplitude_nm": self.amplitude_nm[:n].tolist(),
                "imc_amplitude_nm": self.imc_amplitude_nm[:n].tolist(),
                "speeds_rps": self.speeds_rps[:n].tolist()}


@dataclasses.dataclass(frozen=True, eq=False)
class ScenarioConvergence:
    """:class:`RunConvergence` over a grid of initial speeds."""

    controller: str
    load: str
    runs: tuple

    @property
    def speeds_rps(self) -> np.ndarray:
        """Initial speeds, rev/s."""
        return np.array([r.speed_rps for r in self.runs])

    @property
    def converges(self) -> np.ndarray:
        """Predicted convergence within the run, per speed."""
        return np.array([r.converges for r in self.runs])

    def to_dict(self) -> dict:
        """JSON form."""
        return {"controller": self.controller, "load": self.load,
                "rows": [r.to_dict() for r in self.runs]}


def velocity_error_constant(design) -> float:
    """``tau_v = lim (1 - Q_im(s)) / s`` (s): IMC's error e = tau_v dr/dt for a slow reference.

    For eq. (4) it is ``4 / wc``. On the pendulum, r = -35.4 sin(q_m/N) lags by
    it, and the load gains ``tau_v G cos(theta) (2 pi / N)^2 v`` of energy per
    motor revolution: the speed drifts up by ``4 G cos(theta) / (wc J_L)`` rev/s
    per revolution whatever the speed (0.19 rev/s for the defaults).

    Examples
    --------
    >>> from hdtorque.controllers.design import design_controller
    >>> d = design_controller()
    >>> round(velocity_error_constant(d) * d.settings.wc, 6)
    4.0
    """
    zpk = imc_of(design).q_im_zpk()
    w = 1e-4 * float(np.min(np.abs(zpk[1])))
    q = zpk_response(zpk, np.array([1j * w]))[0]
    return float(np.real((1.0 - q) / (1j * w)))


class _Revolutions:
    """Operating points of revolutions 0, 1, ... and the loop's responses on a speed grid.

    Revolution i spans q_m from ``q0 - 2 pi i`` to ``q0 - 2 pi (i + 1)`` (the
    scenarios' negative motion); its operating point is the reference torque
    and the load angle at the middle. One linearization serves every
    revolution (see :func:`run_convergence`): at the gear's first stiffness
    segment and the load angle half-way through the run; the transmitted
    torque enters the ripple through the gear factor's reaction, affinely, and
    per revolution. The responses are computed once per order on ``grid_rps``
    and interpolated.
    """

    def __init__(self, design, params, reference, load, speed_rps, q0, orders, amps, grid_rps,
                 revolutions):
        self.design, self.params, self.reference, self.load = design, params, reference, load
        self.speed_rps, self.q0, self.revolutions = speed_rps, q0, revolutions
        self.orders, self.amps, self.grid = orders, amps, np.asarray(grid_rps, float)
        self.items = []
        self._responses = None

    def __getitem__(self, i):
        while len(self.items) <= i:
            self._add(len(self.items))
        return self.items[i]

    def _point(self, i):
        q_mid = self.q0 - _TWO_PI * (i + 0.5)
        angle = q_mid / self.params.gear_ratio if self.load == "pendulum" else 0.0
        return q_mid, float(self.reference.value(0.0, q_mid)), angle

    def _add(self, i):
        p = self.params
        q_mid, tau, angle = self._point(i)
        dq = 1e-3
        slope = float(self.reference.value(0.0, q_mid + dq)
                      - self.reference.value(0.0, q_mid - dq)) / (2 * dq)
        k, d1, _ = p.stiffness_segments()
        a = abs(tau)
        twist = math.copysign(a / k[0] if a <= p.gear_t1 else d1 + (a - p.gear_t1) / k[1], tau)
        self.items.append(dict(tau=tau, slope=slope, angle=angle, twist=twist))

    def responses(self):
        """Per order on the grid: w* at zero torque and per Nm, S p and G_d."""
        if self._responses is not None:
            return self._responses
        p = self.params
        _, tau, angle = self._point(self.revolutions // 2)
        tau_lin = math.copysign(min(abs(tau), p.gear_t1 * (1 - 1e-6)), tau)
        ops = LoadOperatingPoints(self.load, (tau_lin,), (angle,), self.speed_rps,
                                  (self.speed_rps, self.speed_rps))
        plant = loop_plants(p, ops)[0]
        pd = discrete_plant(plant, self.design.dt, "zoh")
        v = self.grid
        om = _TWO_PI * v[:, None] * np.asarray(self.orders, float)[None, :]
        w0 = -_TWO_PI * v / p.gear_ratio
        y0 = np.empty(om.shape, complex)
        y1 = np.empty(om.shape, complex)
        for j in range(om.shape[1]):
            y0[:, j] = ripple_response(plant, om[:, j], operating_torque=0.0, motor_speed=w0,
                                       params=p)
            y1[:, j] = ripple_response(plant, om[:, j], operating_torque=1.0, motor_speed=w0,
                                       params=p) - y0[:, j]
        parts = discrete_parts(self.design, pd, om.ravel())
        kk, m, qu, qy, pp = (x.reshape(om.shape) for x in parts)
        one_km = 1.0 - kk * m
        sp = pp * one_km / (one_km + pp * kk)          # y per unit input disturbance
        g = g_discrete(kk, m, qu, qy, pp)
        amps = self.amps[None, :]
        self._responses = (-y0 * amps / pp, -y1 * amps / pp, sp, g)
        return self._responses

    def at(self, i, v):
        """w*, S p and G_d per order at speed v (rev/s) on revolution i."""
        tau = self[i]["tau"]
        out = []
        for x in self.responses():
            out.append(np.array([np.interp(v, self.grid, x[:, j].real)
                                 + 1j * np.interp(v, self.grid, x[:, j].imag)
                                 for j in range(x.shape[1])]))
        w0, w1, sp, g = out
        return w0 + tau * w1, sp, g


def _grid(speeds, step=0.05):
    lo = max(0.05, 0.8 * float(np.min(speeds)) - 1.0)
    hi = 1.2 * float(np.max(speeds)) + 10.0
    return np.arange(lo, hi + step, step)


def run_convergence(design, params, reference, *, speed_rps: float, revolutions: int,
                    load: str = "pendulum", window: int = 4, target_ratio: float = 0.3,
                    horizon: int | None = None, q0: float = 0.0, _revs=None) -> RunConvergence:
    """Predict one run of ``design`` on the scenario's load from ``speed_rps`` (see the module).

    Parameters
    ----------
    design : ControllerDesign
        IMC or a Fourier-form learner (``dob-rlc``, ``dob-rlc-pc``).
    params : ActuatorParams
        The actuator model (never the perturbed plant a simulation may run).
    reference : Reference
        The scenario's torque reference.
    speed_rps : float
        Initial |motor speed|, rev/s (the motion is negative, as the scenarios').
    revolutions : int
        Complete revolutions of the run.
    load : {"pendulum", "clamped"}
        The free pendulum, or a load held at a constant speed (dynamometer).
    window : int
        Last revolutions over which the ratio to IMC is taken.
    target_ratio : float
        Ratio to IMC at or below which the learner has converged.
    horizon : int, optional
        Revolutions followed for ``revolutions_needed`` (default 4 x the run, >= run + 50).
    q0 : float
        Initial motor angle, rad.

    Returns
    -------
    RunConvergence

    Examples
    --------
    >>> from hdtorque.controllers.design import design_controller
    >>> from hdtorque.plant.physical import ActuatorParams
    >>> from hdtorque.sim.reference import Reference
    >>> r = run_convergence(design_controller(), ActuatorParams(), Reference.quasi_constant(),
    ...                     speed_rps=11.4, revolutions=24)
    >>> r.verdict, r.converges
    ('converges', True)
    """
    if not (isinstance(revolutions, int | np.integer) and revolutions >= 1):
        raise ParameterError(f"revolutions must be an integer >= 1, got {revolutions!r}")
    if not (isinstance(window, int | np.integer) and 1 <= window <= revolutions):
        raise ParameterError(f"window must be an integer in 1..revolutions, got {window!r}")
    if not target_ratio > 0:
        raise ParameterError(f"target_ratio must be > 0, got {target_ratio!r}")
    name = design.settings.name
    if name in registry.learning_kinds() and name not in FOURIER_KINDS:
        raise DesignError(f"design must be IMC or a Fourier-form learner "
                          f"({', '.join(FOURIER_KINDS)}), got {name!r}")
    v0 = float(check_speeds([speed_rps])[0])
    horizon = 2 * revolutions if horizon is None else int(horizon)
    learned = tuple(float(m) for m in design.orders) if name in FOURIER_KINDS else ()
    orders, amps = _orders(params, learned)
    revs = _revs or _Revolutions(design, params, reference, load, v0, q0, orders, amps,
                                 _grid([v0]), revolutions)
    li = [orders.index(m) for m in learned]
    report = li[0] if li else orders.index(2.0)
    beta = 1.0 - design.settings.leak
    n_ratio = params.gear_ratio
    jl = params.load_inertia
    grav = params.gravity_torque if load == "pendulum" else 0.0
    tau_v = velocity_error_constant(design)
    bound = float(getattr(design.settings, "max_feedforward_nm", math.inf))

    def energy(v):
        return 0.5 * jl * (_TWO_PI * v / n_ratio) ** 2

    def follow(learn: bool):
        v = v0
        e_kin = energy(v)
        eps = None
        speeds, amp, rho, floor = [], [], [], []
        for i in range(horizon):
            rev = revs[i]
            w_star, sp, g = revs.at(i, v)
            if eps is None:
                eps = w_star.copy()                  # the first revolution learns from zero
            resid = eps if learn else w_star
            t = -sp * resid                           # transmitted ripple phasor per order
            speeds.append(v)
            amp.append(abs(t[report]))
            work = sum(ripple_work_per_revolution(m, a, x / a) for m, a, x
                       in zip(orders, amps, t, strict=True) if a > 0)
            if load == "pendulum":
                # the reference's mismatch with gravity and IMC's lag e = tau_v dr/dt
                lag = tau_v * rev["slope"] * (-_TWO_PI * v)
                work += (rev["tau"] - lag + grav * math.sin(rev["angle"] - rev["twist"])) * (
                    -_TWO_PI / n_ratio)
            e_kin += work
            if e_kin <= 0:                            # the pendulum stalls: the run ends
                break
            v_next = n_ratio * math.sqrt(2 * e_kin / jl) / _TWO_PI if load == "pendulum" else v
            if learn and li:
                w_next, _, _ = revs.at(i + 1, v_next)
                kk = np.array([fourier_gain(design, _TWO_PI * v, j) for j in range(len(li))])
                kg = kk * g[li]
                rho.append(abs(beta - kg[0]))
                denom = abs(1.0 - beta + kg[0])
                drift = abs(w_next[report] - beta * w_star[report])
                floor.append(drift / denom / abs(w_star[report]) if denom > 0 else math.inf)
                new = w_next.copy()
                new[li] = (beta - kg) * eps[li] + (w_next[li] - beta * w_star[li])
                w = w_next[li] - new[li]                 # the weights, each bounded (anti-windup)
                w = np.clip(w.real, -bound, bound) + 1j * np.clip(w.imag, -bound, bound)
                new[li] = w_next[li] - w
                eps = new
            else:
                eps = None
            v = v_next
        return np.array(speeds), np.array(amp), np.array(rho), np.array(floor)

    imc_v, imc_a, _, _ = follow(False)
    if not li:
        return _result(v0, revolutions, None, imc_v, imc_v, imc_a, imc_a, np.zeros(0),
                       np.zeros(0), 0.0, window, target_ratio, "no learning")
    v, a, rho, floor = follow(True)
    h = 0.1
    wp, _, _ = revs.at(0, v0 + h)
    wm, _, _ = revs.at(0, v0 - h)
    sens = float(abs(wp[report] - wm[report]) / (2 * h))
    return _result(v0, revolutions, learned[0], v, imc_v, a, imc_a, rho, floor, sens, window,
                   target_ratio, None)


def _orders(params, learned):
    """Orders followed (the kinematic error's, the learned ones, 2) and their amplitudes (rad)."""
    ke = {float(m): float(a) for m, a in zip(params.ke_orders, params.ke_amplitudes,
                                              strict=True)}
    orders = tuple(sorted(set(ke) | set(learned) | {2.0}))
    return orders, np.array([ke.get(m, 0.0) for m in orders])


def _result(v0, n, order, v, imc_v, a, imc_a, rho, floor, sens, window, target, verdict):
    m = min(a.size, imc_a.size)
    if m < n:                                          # stalled before the run's end
        ratio = math.inf
    else:
        ratio = float(np.mean(a[n - window: n]) / np.mean(imc_a[n - window: n]))
    needed = None
    for i in range(0, m - window + 1):
        if np.mean(a[i: i + window]) <= target * np.mean(imc_a[i: i + window]):
            needed = i + 1
            break
    converges = verdict is None and ratio <= target
    if verdict is None:
        last = slice(max(0, n - window), n)
        if converges:
            verdict = "converges"
        elif rho.size and np.mean(rho[last]) >= 1.0:
            verdict = "diverges"
        elif floor.size and np.mean(floor[last]) > target:
            verdict = "drift-limited"
        else:
            verdict = "too slow"
    return RunConvergence(v0, n, order, v, imc_v, a, imc_a, rho, floor, sens, ratio, needed,
                          converges, verdict, window, target)


def scenario_convergence(design, params, reference, *, speeds_rps, revolutions: int,
                         load: str = "pendulum", window: int = 4, target_ratio: float = 0.3,
                         q0: float = 0.0) -> ScenarioConvergence:
    """:func:`run_convergence` at every initial speed of ``speeds_rps`` (one linearization
    per revolution, shared by the speeds)."""
    v = check_speeds(speeds_rps)
    learned = (tuple(float(m) for m in design.orders)
               if design.settings.name in FOURIER_KINDS else ())
    orders, amps = _orders(params, learned)
    revs = _Revolutions(design, params, reference, load, float(v[0]), q0, orders, amps, _grid(v),
                        revolutions)
    runs = tuple(run_convergence(design, params, reference, speed_rps=float(x),
                                 revolutions=revolutions, load=load, window=window,
                                 target_ratio=target_ratio, q0=q0, _revs=revs) for x in v)
    return ScenarioConvergence(design.settings.name, load, runs)
