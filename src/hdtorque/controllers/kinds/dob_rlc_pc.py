"""``dob-rlc-pc``: phase-compensated, speed-scheduled learning over several orders.

Beyond the paper: the update ``w <- w + K_m theta`` of eq. (14) with a
learning gain K_m per (speed, order) that inverts the discrete learning gain
G_d of eq. (35) (optionally robust to a box of plants), a speed map of the
learned weights and a speed/torque schedule (:mod:`..schedule_kernel`).
With ``pc_online_gain`` the learning-loop gain per (speed bin, order) is
estimated online and its inverse used once confident
(:mod:`..gain_est_kernel`); precedence: the confident online estimate, then
the robust gain (``pc_robust_*``), then the nominal inverse.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..loops import learning_gain_discrete
from ..params import Above, Flag, Integer, Interval, NonNegative, Orders, Positive, param
from ..program import OnlineGain, Schedule
from ..stages import Stages
from .base import ControllerKind, LearnerParams
from .dob_rlc import learner_program

__all__ = ["KIND", "PcParams", "program", "gain_table", "actuator_family",
           "phase_compensating_gain", "online_gain", "ONLINE_BINS"]

_K = "dob-rlc-pc"


@dataclasses.dataclass(frozen=True, kw_only=True)
class PcParams(LearnerParams):
    """Gains, speed range, map and schedule of the phase-compensated learner."""

    pc_gamma: float = param(1.0, "-", "fraction gamma of the (robust) inverse learning gain, "
                            "in (0, 4]: the update contracts at rate |1 - gamma| on P_n, so a "
                            "gamma above 2 diverges on purpose (the supervisor's test case)",
                            Interval(0.0, 4.0, lo_open=True), kind=_K)
    pc_free_load_gamma: float = param(0.5, "-", "further fraction of the gain on a free load "
                                      "(the pendulum) for the orders that couple through its "
                                      "speed, which the per-order loop model omits: order 1, an "
                                      "order whose loop gain moves fast with the speed, every "
                                      "order where the load's linearizations disagree",
                                      Interval(0.0, 1.0, lo_open=True), kind=_K)
    pc_resonance_uncertainty: float = param(0.0, "-", "relative uncertainty of P_n's resonance "
                                            "frequency the gains are made robust to (0: nominal "
                                            "inverse)", Interval(0.0, 2.0), kind=_K)
    pc_robust_stiffness: float = param(0.0, "-", "relative stiffness uncertainty of the actuator "
                                       "model the gains are made robust to (0: none)",
                                       Interval(0.0, 0.9), kind=_K)
    pc_robust_inertia: float = param(0.0, "-", "relative inertia uncertainty of the actuator "
                                     "model the gains are made robust to (0: none)",
                                     Interval(0.0, 0.9), kind=_K)
    pc_robust_points: int = param(3, "-", "plants per uncertain parameter in the robust design's "
                                  "grid", Integer(2, 15), kind=_K)
    pc_orders: tuple = param((1.0, 2.0, 4.0), "cycles/rev", "learned orders", Orders(), kind=_K)
    pc_speed_min_rps: float = param(1.0, "rev/s", "lowest speed of the gain table/map",
                                    Positive(), kind=_K)
    pc_speed_max_rps: float = param(80.0, "rev/s", "highest speed of the gain table/map",
                                    Positive(), Above("pc_speed_min_rps"), kind=_K)
    pc_speed_points: int = param(80, "-", "speed points of the gain table", Integer(2, 10000),
                                 kind=_K)
    pc_map_bins: int = param(40, "-", "speed bins of the learned-weight map (0: off)",
                             Integer(0, 10000), kind=_K)
    pc_schedule_forgetting: float = param(0.8, "-", "forgetting factor per revolution of the "
                                          "speed/torque slopes' least squares (0: weights not "
                                          "scheduled)", Interval(0.0, 1.0), kind=_K)
    pc_schedule_ridge: float = param(3e-4, "-", "ridge of the slopes' least squares (feature "
                                     "units squared)", Positive(), kind=_K)
    pc_schedule_speed_rps: float = param(10.0, "rev/s", "speed that is one unit of the speed "
                                         "feature (0: no speed slope)", NonNegative(), kind=_K)
    pc_schedule_torque_nm: float = param(10.0, "Nm", "torque that is one unit of the torque "
                                         "feature (0: no torque slope)", NonNegative(), kind=_K)
    pc_speed_filter_ms: float = param(5.0, "ms", "time constant of the low-passed speed the "
                                      "schedule reads", NonNegative(), kind=_K)
    pc_online_gain: bool = param(False, "-", "estimate the learning-loop gain per (speed bin, "
                                 "order) online from the learner's own weight changes and use "
                                 "its phase-compensated inverse once confident (issue 14; "
                                 "off by default: it costs 3.0 / 2.7 dB on the quasi-constant / "
                                 "variable-speed pendulum runs, where revolutions at nearly one "
                                 "speed also differ in load angle and torque)", Flag(), kind=_K)
    pc_online_forgetting: float = param(0.8, "-", "forgetting factor of the online estimate's "
                                        "RLS per informative revolution",
                                        Interval(0.0, 1.0, lo_open=True), kind=_K)
    pc_online_prior_nm: float = param(0.1, "Nm", "weight of the nominal prior: one revolution "
                                      "with a weight change of this size", Positive(), kind=_K)
    pc_online_confidence: float = param(0.1, "-", "the estimate is used once its covariance is "
                                        "below this fraction of the prior's",
                                        Interval(0.0, 1.0, lo_open=True, hi_open=True), kind=_K)
    pc_online_min_step_nm: float = param(0.01, "Nm", "smallest weight change per revolution "
                                         "the estimate learns from (dead zone)", Positive(),
                                         kind=_K)
    pc_online_max_ratio: float = param(20.0, "-", "bound of the estimate's magnitude: within "
                                       "[1/x, x] times the nominal", Interval(1.0, 1e3),
                                       kind=_K)
    pc_online_phase_step_deg: float = param(60.0, "deg", "largest change of the estimate's "
                                            "phase per revolution",
                                            Interval(0.0, 180.0, lo_open=True), kind=_K)
    pc_online_speed_tolerance: float = param(0.05, "-", "largest relative change of the mean "
                                             "speed between two revolutions the estimate "
                                             "pairs", Interval(0.0, 1.0), kind=_K)
    pc_online_dither_nm: float = param(0.0, "Nm", "probing kick on a converged order's weights "
                                       "(0: none)", NonNegative(), kind=_K)
    pc_exact_factor: bool = param(False, "-", "on a clamped load with pc_robust_* set, pick "
                                  "each order's gain at the table speeds around the run's speed "
                                  "on the exact per-revolution factor with the loop's transients "
                                  "over the box's plants, instead of gamma (1 - rho*) K* from "
                                  "condition (15) (beyond the paper; about 10 s per design)",
                                  Flag(), kind=_K)


def gain_table(design, actuator=None):
    """Speeds (rad/s) and K_m per (speed, order) of :func:`phase_compensating_gain`."""
    s = design.settings
    speeds = 2 * math.pi * np.linspace(s.pc_speed_min_rps, s.pc_speed_max_rps, s.pc_speed_points)
    family = None
    if s.pc_robust_stiffness > 0 or s.pc_robust_inertia > 0:
        family = actuator_family(actuator, s.pc_robust_stiffness, s.pc_robust_inertia,
                                 s.pc_robust_points)
    gain = phase_compensating_gain(design, speeds, s.pc_orders, s.pc_gamma,
                                   s.pc_resonance_uncertainty, plants=family)
    return speeds, gain


def program(design):
    """Gain table, speed map and (with forgetting > 0) the speed/torque schedule."""
    s = design.settings
    schedule = None
    if s.pc_schedule_forgetting > 0:
        schedule = Schedule(forgetting=s.pc_schedule_forgetting, ridge=s.pc_schedule_ridge,
                            speed_scale=2 * math.pi * s.pc_schedule_speed_rps,
                            torque_scale=s.pc_schedule_torque_nm,
                            speed_filter_s=s.pc_speed_filter_ms * 1e-3)
    return learner_program(design, orders=design.orders, gain_speeds=design.gain_speeds,
                           gain_re=design.gain.real, gain_im=design.gain.imag,
                           map_bins=s.pc_map_bins,
                           map_range=(2 * math.pi * s.pc_speed_min_rps,
                                      2 * math.pi * s.pc_speed_max_rps),
                           schedule=schedule, speed_filter_s=s.pc_speed_filter_ms * 1e-3,
                           online=online_gain(design))


#: Estimator bins when the speed map is off.
ONLINE_BINS = 40


def online_gain(design):
    """The online loop-gain estimate of ``design`` (None when ``pc_online_gain`` is off).

    Bins: the map's (``pc_map_bins`` over the speed range, 40 when the map is
    off). Prior per (bin, order): L0 = K G_d,n at the bin's centre, K the
    design's gain there (nominal or robust) and G_d,n the discrete learning
    gain of eq. (35) on P_n.
    """
    s = design.settings
    if not s.pc_online_gain:
        return None
    bins = s.pc_map_bins or ONLINE_BINS
    lo, hi = 2 * math.pi * s.pc_speed_min_rps, 2 * math.pi * s.pc_speed_max_rps
    centres = lo + (np.arange(bins) + 0.5) * (hi - lo) / bins
    prior = np.empty((bins, len(design.orders)), complex)
    for j, m in enumerate(design.orders):
        k = (np.interp(centres, design.gain_speeds, design.gain[:, j].real)
             + 1j * np.interp(centres, design.gain_speeds, design.gain[:, j].imag))
        prior[:, j] = k * learning_gain_discrete(design, design.imc.nominal, m * centres)
    return OnlineGain(prior=prior, forgetting=s.pc_online_forgetting,
                      prior_covariance=s.pc_online_prior_nm ** -2,
                      confidence=s.pc_online_confidence, min_step_nm=s.pc_online_min_step_nm,
                      ratio_lo=1.0 / s.pc_online_max_ratio, ratio_hi=s.pc_online_max_ratio,
                      phase_step_rad=math.radians(s.pc_online_phase_step_deg),
                      dither_nm=s.pc_online_dither_nm,
                      speed_tolerance=s.pc_online_speed_tolerance)


KIND = ControllerKind(
    name=_K, summary="phase-compensated, speed-scheduled learning over several orders "
                     "(beyond the paper)",
    params=PcParams,
    stages=Stages(learns_from="d_hat", store="fourier", speed_map=True, schedule=True),
    program=program, orders=lambda s: s.pc_orders, gain_table=gain_table)


def actuator_family(actuator, stiffness: float, inertia: float, points: int = 3) -> list:
    """Linearized actuators over a box of stiffness and inertia factors.

    Every stiffness (gear and sensor) is scaled by a factor in
    [1 - stiffness, 1 + stiffness] and both inertias by one in
    [1 - inertia, 1 + inertia], ``points`` values each; every plant is
    linearized with the load clamped (the dynamometer) and free (the
    pendulum), since the learning runs on either.

    Returns
    -------
    list of ContinuousLTI
    """
    from ...plant.physical import ActuatorParams, PhysicalActuator

    base = actuator or ActuatorParams()
    out = []
    for ks in np.linspace(1 - stiffness, 1 + stiffness, points if stiffness > 0 else 1):
        for js in np.linspace(1 - inertia, 1 + inertia, points if inertia > 0 else 1):
            act = PhysicalActuator(base.scaled(ks, js), load="pendulum")
            out += [act.linear_model(load="clamped"), act.linear_model(load="pendulum")]
    return out


def phase_compensating_gain(design, speeds, orders, gamma,
                            uncertainty: float = 0.0, points: int = 9,
                            plants=None) -> np.ndarray:
    """Learning gain K_m per (speed, order) for the phase-compensated update.

    Without uncertainty, K_m = gamma / G_d,n(j omega_m), G_d,n the discrete
    learning gain of eq. (35) on the nominal plant P_n: the update then
    converges at rate |1 - gamma| per revolution on P_n.

    With ``uncertainty`` u > 0 the natural frequency of P_n's lightly damped
    pair is taken anywhere in [w_r / (1 + u), w_r (1 + u)] (stiffness and
    inertias unknown to within that); K_m then minimises the worst-case
    contraction max_p |1 - K_m G_d,p| over ``points`` plants of that set, and
    gamma scales the result. Where no K_m contracts for the whole set (the
    candidates' phases spread over more than 180 degrees, near the
    resonance), K_m is 0: that order is not learned at that speed rather than
    risk divergence.

    Parameters
    ----------
    speeds : array_like
        Motor speeds, rad/s; omega_m = m x speed.
    orders : sequence of float
        Learned orders.
    gamma : float
        Fraction of the (robust) gain, in (0, 1].
    uncertainty : float
        Relative uncertainty u of the resonance frequency (0: nominal design).
    points : int
        Plants sampled in the uncertainty set.
    plants : list of control systems, optional
        A plant set to be robust to instead (or, with ``uncertainty``, as
        well), e.g. :func:`actuator_family`; the same minimax applies.
    """
    speeds = np.asarray(speeds, float)
    out = np.empty((len(speeds), len(orders)), complex)
    robust = list(plants or [])
    if uncertainty > 0:
        robust += [_scale_resonance(design.imc.nominal, f)
                   for f in np.geomspace(1 / (1 + uncertainty), 1 + uncertainty, points)]
    for j, m in enumerate(orders):
        g_nom = learning_gain_discrete(design, design.imc.nominal, m * speeds)
        if not robust:
            out[:, j] = gamma / g_nom
            continue
        g = np.array([learning_gain_discrete(design, p, m * speeds) for p in robust])
        out[:, j] = gamma * _minimax_gain(g, g_nom)
    return out


def _scale_resonance(nominal, factor: float):
    """P_n with its lightly damped pole pair's natural frequency times ``factor``, same DC gain."""
    z, p, k = nominal
    p = np.asarray(p, complex).copy()
    pairs = np.nonzero(p.imag != 0)[0]
    damping = -p.real / np.abs(p)
    i = pairs[np.argmin(damping[pairs])]
    dc = k * np.prod(-np.asarray(z)) / np.prod(-p) if len(z) else k / np.prod(-p)
    for idx in np.nonzero(np.isclose(p, p[i]) | np.isclose(p, np.conj(p[i])))[0]:
        p[idx] = p[idx] * factor
    k_new = dc * np.prod(-p) / (np.prod(-np.asarray(z)) if len(z) else 1.0)
    return z, p, float(np.real(k_new))


def _minimax_gain(g, g_nom):
    """Per column: K minimising max_p |1 - K g[p]| (grid over phase and magnitude of K g_nom).

    Returns 0 where even the best K does not contract (worst case >= 1).
    """
    phases = np.linspace(-np.pi, np.pi, 181)
    mags = np.geomspace(0.002, 2.0, 100)
    cand = (mags[:, None] * np.exp(1j * phases)[None, :]).ravel()  # K * g_nom
    out = np.zeros(g.shape[1], complex)
    for i in range(g.shape[1]):
        ratio = g[:, i] / g_nom[i]                      # G_p / G_n
        worst = np.max(np.abs(1 - cand[:, None] * ratio[None, :]), axis=1)
        best = int(np.argmin(worst))
        if worst[best] < 1.0:
            out[i] = cand[best] / g_nom[i]
    return out
