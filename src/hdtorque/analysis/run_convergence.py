"""Whether a per-revolution learner converges within a run whose ripple drifts (beyond the paper).

Condition (15) assumes the disturbance repeats every revolution (eq. (35)
with a constant ``lambda_m``). On the paper's pendulum it does not: the
transmitted torque follows r = -35.4 sin(q_m/N) from 0 to 35 Nm over a
25-revolution run (the gear stiffens at T1 = 14 Nm, and the resonance moves
from 34 to 37 Hz), and IMC's lag lets the reference's work run ahead of
gravity, so the speed drifts revolution after revolution. This module
follows the run revolution by revolution on the nominal actuator model on
the scenario's load, for all initial speeds at once:

* revolution i has its operating point (reference torque, load angle);
* the stiffness the ripple meets there is the gear's describing function
  over the predicted ripple's amplitude about that torque
  (:func:`~hdtorque.analysis.gear_stiffness.equivalent_stiffness`): the local
  slope for a small ripple, a blend across a breakpoint;
* at that stiffness (linearizations of a linear gear on a grid of the
  stiffnesses the run meets, :class:`_LoopGrid`): the ripple's input-equivalent
  ``w*_i`` (the feedforward that cancels it, :mod:`hdtorque.plant.ripple_model`)
  at the revolution's speed ``v_i``, and the learner's factor per revolution
  ``zeta_i`` with the loop's transients (:func:`~hdtorque.analysis.learning_factor.
  learning_factor`; condition (15)'s ``beta - K G_d`` is its steady-state limit,
  far off near the resonance: 2.5 against 1.07 at 19 rev/s above T1);
* the learned order's error ``eps_i = w*_i - w_i`` evolves as
  ``eps_{i+1} = zeta_i eps_i + (w*_{i+1} - beta w*_i)`` (the weights
  ``w_{i+1} = beta w_i + (beta - zeta_i) eps_i``, each within
  ``max_feedforward_nm``); with a constant drift ``Delta`` per revolution it
  settles at ``|Delta| / |1 - zeta|``, the residual a per-revolution learner
  leaves (``Delta ~ dw*/dv dv/drev + dw*/dtau dtau/drev``, ``drift_floor``);
* the load's energy changes by the reference's mismatch with gravity and
  IMC's lag (the ripple does no mean work on it: the loop holds the mean
  transmitted torque at r, and on the load's inertia the ripple's torque and
  speed are in quadrature), which gives ``v_{i+1}``.

The same recursion without learning is IMC's run; the prediction is the
ratio of the learned order's amplitude over the last ``window`` revolutions
to IMC's, and the learner is predicted to converge within the run when that
ratio is at most ``target_ratio``. ``revolutions_needed`` is the first
revolution from which the ratio over a window is at most ``target_ratio``
(the recursion continued past the run's end); the learner itself is
predicted, without the runtime's supervisor (which halves or resets a
learned order that grows, ``controller.supervisor_revolutions``).

Measured (tests/scenarios/test_run_convergence.py; the paper's dob-rlc on
quasi-constant, 24 revolutions, 5-59 rev/s): the verdict is right at 26 of 28
speeds and at 27-28 of 28 on plants with stiffness x0.9, x1.1 or inertia x0.9,
x1.1. Above T1 the learner's factor exceeds 1 at about 18-24 and 31-36 rev/s
(1.01-1.15): the residual converges, then grows again ~1.1x per revolution,
as simulated. 21 and 31 rev/s end between the bounds in the run (0.42 and
0.65 x IMC; predicted 0.36 and 1.04 x); 17 rev/s is predicted at the bound
(0.30 x, simulated 0.069 x: its residual over-predicted 2.6x in revolution 8).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..controllers import registry
from ..controllers.loops import zpk_response
from ..controllers.pc_loop_gain import LoadOperatingPoints, loop_plants
from ..errors import DesignError, ParameterError
from ..plant.ripple_model import ripple_response
from .formatting import order_key
from .gear_stiffness import equivalent_stiffness, spring_twist
from .learning_factor import learning_factor
from .loop_models import FOURIER_KINDS, discrete_parts, discrete_plant, imc_of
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
        ``|zeta_i|`` per revolution: the learner's factor at the revolution's speed and
        stiffness, the loop's transients included (condition (15)'s ``|beta - K G_d|`` is
        its steady-state limit).
    drift_floor : ndarray
        ``|w*_{i+1} - beta w*_i| / |1 - zeta_i| / |w*_i|`` per revolution: the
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
        """JSON form (per-revolution arrays over the run only).

        ``rho_first`` is ``rho`` of the first revolution and ``rho_last`` its mean over the
        last ``window`` revolutions: the learner's factor with the loop's transients
        (:func:`~hdtorque.analysis.learning_factor.learning_factor`), not condition (15)'s
        ``|beta - K G_d|``, which these keys held before the gear's describing function and
        the transients were followed.
        """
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


class _LoopGrid:
    """The loop's responses on a grid of (series stiffness, speed), per order.

    One linearization per stiffness of the gear segments the run meets (a
    linear gear of that series stiffness, at the load angle half-way through
    the run and the first speed's friction), computed once and shared by the
    speeds and revolutions; looked up bilinearly. Per order: the ripple's
    input-equivalent ``w*`` at zero torque and per Nm of transmitted torque
    (the gear factor's reaction enters affinely), ``S p`` (y per unit input
    disturbance) and, for the learned orders, the learner's per-revolution
    factor with the loop's transients (:func:`~hdtorque.analysis.learning_factor.
    learning_factor`, on a 4x coarser speed grid).
    """

    def __init__(self, design, params, load, angle, speed_rps, orders, amps, learned, stiffness,
                 grid_rps):
        self.stiffness = np.asarray(stiffness, float)
        self.v = np.asarray(grid_rps, float)
        self.step = float(self.v[1] - self.v[0]) if self.v.size > 1 else 1.0
        nk, nv, no = self.stiffness.size, self.v.size, len(orders)
        w0, w1, sp = (np.empty((nk, nv, no), complex) for _ in range(3))
        zeta = np.empty((nk, nv, max(1, len(learned))), complex)
        om = _TWO_PI * self.v[:, None] * np.asarray(orders, float)[None, :]
        mot = -_TWO_PI * self.v / params.gear_ratio
        coarse = self.v[::4] if nv > 8 else self.v
        if coarse[-1] != self.v[-1]:
            coarse = np.append(coarse, self.v[-1])
        ops = LoadOperatingPoints(load, (0.0,), (angle,), speed_rps, (speed_rps, speed_rps))
        zz = np.exp(1j * om * design.dt)
        parts = None                                   # K and M: one evaluation for the grid
        for i, k in enumerate(self.stiffness):
            plant = loop_plants(_linear_gear(params, k), ops)[0]
            pd = discrete_plant(plant, design.dt, "zoh")
            if parts is None:
                parts = [discrete_parts(design, pd, om[:, j])[:2] for j in range(no)]
            for j in range(no):
                y0 = ripple_response(plant, om[:, j], operating_torque=0.0, motor_speed=mot,
                                     params=params)
                y1 = ripple_response(plant, om[:, j], operating_torque=1.0, motor_speed=mot,
                                     params=params) - y0
                kk, m = parts[j]
                pp = pd.frequency_response_z(zz[:, j])
                one_km = 1.0 - kk * m
                sp[i, :, j] = pp * one_km / (one_km + pp * kk)
                w0[i, :, j] = -y0 * amps[j] / pp
                w1[i, :, j] = -y1 * amps[j] / pp
            for j in range(len(learned)):
                z = learning_factor(design, pd, coarse, order_index=j)
                zeta[i, :, j] = _polar_interp(self.v, coarse, z)
        if not learned:
            zeta[:] = 1.0
        self.tables = (w0, w1, sp, zeta)

    def at(self, k, v, tau):
        """w*, S p and the learned orders' factors at stiffnesses ``k``, speeds ``v``."""
        nk, nv = self.stiffness.size, self.v.size
        fk = (np.interp(k, self.stiffness, np.arange(nk, dtype=float)) if nk > 1
              else np.zeros(np.shape(v)))
        fv = np.clip((np.asarray(v, float) - self.v[0]) / self.step, 0.0, nv - 1.0)
        i0 = np.minimum(fk.astype(int), max(nk - 2, 0))
        j0 = np.minimum(fv.astype(int), max(nv - 2, 0))
        i1, j1 = np.minimum(i0 + 1, nk - 1), np.minimum(j0 + 1, nv - 1)
        a, b = (fk - i0)[:, None], (fv - j0)[:, None]
        def lerp(x):
            return ((1 - a) * ((1 - b) * x[i0, j0] + b * x[i0, j1])
                    + a * ((1 - b) * x[i1, j0] + b * x[i1, j1]))

        w0, w1, sp, zeta = self.tables
        # the factor is the largest of the learner's eigenvalues: where the one picked changes
        # between grid points, its magnitude is continuous and its phase is not
        mag = np.abs(zeta)
        zeta = lerp(mag) * np.exp(1j * np.angle(lerp(zeta / np.maximum(mag, 1e-300))))
        w0, w1, sp = lerp(w0), lerp(w1), lerp(sp)
        return w0 + np.asarray(tau, float)[..., None] * w1, sp, zeta


def _polar_interp(x, xp, z):
    """Interpolate complex ``z`` in magnitude and (unit phasor) phase."""
    mag = np.abs(z)
    u = z / np.maximum(mag, 1e-300)
    ph = np.interp(x, xp, u.real) + 1j * np.interp(x, xp, u.imag)
    return np.interp(x, xp, mag) * np.exp(1j * np.angle(ph))


def _linear_gear(params, k):
    """``params`` (resolved) with a linear gear whose series stiffness with the sensor is ``k``."""
    p = params.resolved()
    kg = 1.0 / (1.0 / k - 1.0 / p.sensor_stiffness)
    return dataclasses.replace(p, gear_k1=kg, gear_k2=kg, gear_k3=kg)


def _grid(speeds, step=0.1):
    lo = max(0.05, 0.8 * float(np.min(speeds)) - 1.0)
    hi = 1.2 * float(np.max(speeds)) + 10.0
    return np.arange(lo, hi + step, step)


class _Points:
    """Operating point (reference torque, its slope, load angle, twist) of revolutions 0, 1, ...

    Revolution i spans q_m from ``q0 - 2 pi i`` to ``q0 - 2 pi (i + 1)`` (the
    scenarios' negative motion); its operating point is at the middle.
    """

    def __init__(self, params, reference, load, q0, horizon):
        i = np.arange(horizon)
        q_mid = q0 - _TWO_PI * (i + 0.5)
        dq = 1e-3
        self.tau = np.asarray(reference.value(0.0, q_mid), float) * np.ones(horizon)
        self.slope = (np.asarray(reference.value(0.0, q_mid + dq), float)
                      - np.asarray(reference.value(0.0, q_mid - dq), float)) / (2 * dq)
        self.slope = self.slope * np.ones(horizon)
        self.angle = q_mid / params.gear_ratio if load == "pendulum" else np.zeros(horizon)
        self.twist = spring_twist(params, self.tau)


def _stiffness_grid(params, tau, points=4):
    """Series stiffnesses of the segments the torques ``tau`` meet (one point for one segment)."""
    k, _, _ = params.stiffness_segments()
    a = np.abs(tau)
    seg = np.where(a <= params.gear_t1, 0, np.where(a <= params.gear_t2, 1, 2))
    lo, hi = min(k[s] for s in set(seg.tolist())), max(k[s] for s in set(seg.tolist()))
    return np.array([lo]) if hi - lo < 1e-9 * lo else np.linspace(lo, hi, points)


def _follow(ctx, v0, learn):
    """The predicted runs from the initial speeds ``v0`` at once (see the module)."""
    grid, pts, params, load = ctx["grid"], ctx["points"], ctx["params"], ctx["load"]
    orders, li, report = ctx["orders"], ctx["li"], ctx["report"]
    beta, bound, horizon = ctx["beta"], ctx["bound"], ctx["horizon"]
    n_ratio, jl = params.gear_ratio, params.load_inertia
    grav = params.gravity_torque if load == "pendulum" else 0.0
    ns = v0.size
    v = v0.astype(float).copy()
    e_kin = 0.5 * jl * (_TWO_PI * v / n_ratio) ** 2
    alive = np.ones(ns, bool)
    w = np.zeros((ns, len(orders)), complex)          # learned feedforward phasors
    amp_prev = np.zeros(ns)
    speeds, amp, rho, floor = (np.full((horizon, ns), np.nan) for _ in range(4))
    for i in range(horizon):
        tau = np.full(ns, pts.tau[i])
        a_guess = amp_prev
        for _ in range(2):                            # the ripple's amplitude sets its stiffness
            k = equivalent_stiffness(params, tau, a_guess) if ctx["describing"] else \
                equivalent_stiffness(params, tau, 0.0)
            w_star, sp, zeta = grid.at(k, v, tau)
            t = -sp * (w_star - w)                     # transmitted ripple phasor per order
            a_guess = np.sqrt(np.sum(np.abs(t) ** 2, axis=1))
        amp_prev = a_guess
        speeds[i] = np.where(alive, v, np.nan)
        amp[i] = np.where(alive, np.abs(t[:, report]), np.nan)
        if learn and li:
            rho[i] = np.where(alive, np.abs(zeta[:, 0]), np.nan)
        # the ripple does no mean work on the load: the loop holds the transmitted torque's
        # mean at r, and on the load's inertia the ripple's torque and speed are in quadrature
        work = np.zeros(ns)
        if load == "pendulum":
            # the reference's mismatch with gravity and IMC's lag e = tau_v dr/dt
            lag = ctx["tau_v"] * pts.slope[i] * (-_TWO_PI * v)
            work = work + (pts.tau[i] - lag + grav * math.sin(pts.angle[i] - pts.twist[i])) * (
                -_TWO_PI / n_ratio)
        e_kin = e_kin + work
        alive &= e_kin > 0                             # the pendulum stalls: the run ends
        if load == "pendulum":
            v = np.where(alive, n_ratio * np.sqrt(np.maximum(2 * e_kin / jl, 0.0)) / _TWO_PI, v)
        if learn and li:
            # the target's drift to the next revolution (its speed and torque, this stiffness)
            w_next, _, _ = grid.at(k, v, np.full(ns, pts.tau[i + 1]))
            drift = np.abs(w_next[:, report] - beta * w_star[:, report])
            floor[i] = np.where(alive, drift / np.maximum(np.abs(1.0 - zeta[:, 0]), 1e-12)
                                / np.abs(w_star[:, report]), np.nan)
            eps = w_star[:, li] - w[:, li]
            new = beta * w[:, li] + (beta - zeta[:, :len(li)]) * eps
            w[:, li] = np.clip(new.real, -bound, bound) + 1j * np.clip(new.imag, -bound, bound)
        if not alive.any():
            break
    return speeds, amp, rho, floor


def _prepare(design, params, reference, *, speeds, revolutions, load, horizon, q0,
             describing=True):
    learned = (tuple(float(m) for m in design.orders)
               if design.settings.name in FOURIER_KINDS else ())
    orders, amps = _orders(params, learned)
    pts = _Points(params, reference, load, q0, horizon + 1)
    mid = min(revolutions // 2, horizon - 1)
    li = [orders.index(m) for m in learned]
    grid = _LoopGrid(design, params, load, float(pts.angle[mid]), float(speeds[0]), orders,
                     amps, learned, _stiffness_grid(params, pts.tau), _grid(speeds))
    return dict(grid=grid, points=pts, params=params, load=load, orders=orders, amps=amps,
                li=li, report=li[0] if li else orders.index(2.0), learned=learned,
                beta=1.0 - design.settings.leak, horizon=horizon, describing=describing,
                bound=float(getattr(design.settings, "max_feedforward_nm", math.inf)),
                tau_v=velocity_error_constant(design))


def run_convergence(design, params, reference, *, speed_rps: float, revolutions: int,
                    load: str = "pendulum", window: int = 4, target_ratio: float = 0.3,
                    horizon: int | None = None, q0: float = 0.0) -> RunConvergence:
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
        Revolutions followed for ``revolutions_needed`` (default 2 x the run).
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
    return scenario_convergence(design, params, reference, speeds_rps=[speed_rps],
                                revolutions=revolutions, load=load, window=window,
                                target_ratio=target_ratio, horizon=horizon, q0=q0).runs[0]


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
        elif floor.size and np.nanmean(floor[last]) > target:
            verdict = "drift-limited"
        else:
            verdict = "too slow"
    return RunConvergence(v0, n, order, v, imc_v, a, imc_a, rho, floor, sens, ratio, needed,
                          converges, verdict, window, target)


def _alive(x):
    ok = np.isfinite(x)
    return x[: int(np.argmin(ok)) if not ok.all() else x.size]


def scenario_convergence(design, params, reference, *, speeds_rps, revolutions: int,
                         load: str = "pendulum", window: int = 4, target_ratio: float = 0.3,
                         horizon: int | None = None, q0: float = 0.0,
                         describing: bool = True) -> ScenarioConvergence:
    """:func:`run_convergence` at every initial speed of ``speeds_rps``, followed at once.

    The loop's responses are computed once on a (stiffness, speed) grid and
    shared by the speeds and revolutions. ``describing=False`` takes the
    gear's local slope at the mean torque instead of the describing function
    of the predicted ripple.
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
    v0 = np.asarray(check_speeds(speeds_rps), float)
    horizon = 2 * revolutions if horizon is None else int(horizon)
    if horizon < revolutions:
        raise ParameterError(f"horizon must be >= revolutions = {revolutions}, got {horizon}")
    ctx = _prepare(design, params, reference, speeds=v0, revolutions=revolutions, load=load,
                   horizon=horizon, q0=q0, describing=describing)
    imc_v, imc_a, _, _ = _follow(ctx, v0, False)
    runs = []
    if not ctx["li"]:
        for s in range(v0.size):
            iv, ia = _alive(imc_v[:, s]), _alive(imc_a[:, s])
            runs.append(_result(float(v0[s]), revolutions, None, iv, iv, ia, ia, np.zeros(0),
                                np.zeros(0), 0.0, window, target_ratio, "no learning"))
        return ScenarioConvergence(name, load, tuple(runs))
    v, a, rho, floor = _follow(ctx, v0, True)
    h = 0.1
    pts, report = ctx["points"], ctx["report"]
    k0 = equivalent_stiffness(params, np.full(v0.size, pts.tau[0]), 0.0)
    wp, _, _ = ctx["grid"].at(k0, v0 + h, np.full(v0.size, pts.tau[0]))
    wm, _, _ = ctx["grid"].at(k0, v0 - h, np.full(v0.size, pts.tau[0]))
    sens = np.abs(wp[:, report] - wm[:, report]) / (2 * h)
    for s in range(v0.size):
        n_ok = _alive(a[:, s]).size
        runs.append(_result(float(v0[s]), revolutions, ctx["learned"][0], v[:n_ok, s],
                            _alive(imc_v[:, s]), a[:n_ok, s], _alive(imc_a[:, s]),
                            rho[:n_ok, s], floor[:n_ok, s], float(sens[s]), window,
                            target_ratio, None))
    return ScenarioConvergence(name, load, tuple(runs))
