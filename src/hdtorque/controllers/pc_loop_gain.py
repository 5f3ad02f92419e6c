"""dob-rlc-pc's learning gain from the loop the actuator really has (beyond the paper).

The phase-compensated update of order m, ``w <- w + K_m theta`` with
``theta = -G_d w + lambda`` (eq. (35) with a complex gain), contracts at the
rate ``|1 - K_m G_d(j m v)|`` per revolution. P_n of eq. (1) is the drive
against a held output; on the pendulum of Figs. 5-6 the load is free, its
rigid-body mode and gravity slope ``G cos(q_L)`` change G_d at the low orders,
and the series stiffness (a function of the transmitted torque) moves the
free-load resonance over the orders the learner meets: at 17-20 rps, order 2,
the free pendulum's G_d is up to 3.4 times the clamped one, so the clamped
inverse diverges there.

This module therefore takes the gain from the *nominal actuator model* on
the *scenario's load* at every operating point the scenario will meet
(load angle and transmitted torque over the run), never from the perturbed
plant a simulation runs: per (speed, order), K_m minimises the worst
contraction over that set of linearizations. An order whose best gain
still does not contract (or contracts too slowly to learn within a run) at
a speed is not learned there (K_m = 0), with a :class:`LearningWarning`
when that happens inside the speed range the scenario meets.

On the free load the per-order model is not the whole loop: the pendulum's
speed and torque drift within every revolution, driven in part by the
learning itself, and a revolution's Fourier coefficients of a trend fall as
1/m, so the lowest order sees most of that drift; near the free load's
resonance an order's loop gain also moves fast with the speed. Measured
(quasi-constant, 30 revolutions): order 2 alone learns at the full minimax
gain from 14 to 50 rps (-23 to -40 dB below IMC), while order 1 at that gain
takes the three orders to within 2-6 dB of IMC at 25, 41 and 50 rps. So on a
free load an order is slowed by ``pc_free_load_gamma`` only where it couples
through the speed (:func:`free_load_slowed`), not everywhere.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np

from ..errors import LearningWarning, ParameterError

__all__ = ["LoadOperatingPoints", "operating_points", "loop_plants", "loop_gain_table",
           "LoopGainTable", "SLOW_CONTRACTION", "SPREAD_FLOOR", "DISAGREE", "SPEED_SENSITIVE",
           "DRIFT_ORDER", "RUN_DRIFT", "gain_table_from_samples", "free_load_slowed",
           "torque_feature_usable", "warn_left_out", "design_on_load", "exact_factor_gains"]

#: Worst-case contraction per revolution above which an order is not learned
#: at a speed (more than ~45 revolutions to lose 20 dB).
SLOW_CONTRACTION = 0.95
#: On a free load, the lowest fraction ``1 - rho*`` of the minimax gain the plant set's
#: spread slows to (``c K*`` contracts every plant of the set for any c in (0, 1]).
SPREAD_FLOOR = 0.7
#: rho* above which the load's linearizations disagree at a speed (the gear's stiffness
#: segments put the free load's resonance at 34.1 and 37.1 Hz): every order is slowed there.
DISAGREE = 0.3
#: |d ln G_d / d ln omega| above which an order's loop gain moves too fast with the speed
#: for a per-revolution update on a free load whose speed drifts (near its resonance).
SPEED_SENSITIVE = 5.0
#: Orders up to this one see most of the free load's drift within a revolution (1/m).
DRIFT_ORDER = 1.0
#: The speeds a run meets, as fractions of its initial speed: the pendulum drifts
#: up 15-20 % over 30 revolutions, eq. (18) accelerates it by 25 %.
RUN_DRIFT = (0.95, 1.25)


@dataclasses.dataclass(frozen=True)
class LoadOperatingPoints:
    """Operating points of the scenario's load that the learner will meet.

    Attributes
    ----------
    load : {"clamped", "pendulum"}
        The load the actuator drives: held (dynamometer) or the free pendulum.
    torques_nm : tuple of float
        Transmitted torque at each operating point, Nm.
    load_angles_rad : tuple of float
        Pendulum angle at each operating point, rad (0 for a clamped load).
    speed_rps : float
        Motor speed of the friction linearization, rev/s.
    speed_range_rps : (float, float)
        Motor speeds the run will meet, rev/s: orders left out inside it warn.
    speed_steps : bool
        The dynamometer steps the speed (``speed-steps``), holding each step.
    """

    load: str
    torques_nm: tuple
    load_angles_rad: tuple
    speed_rps: float
    speed_range_rps: tuple
    speed_steps: bool = False

    def __post_init__(self):
        if self.load not in ("clamped", "pendulum"):
            raise ParameterError(f"load must be 'clamped' or 'pendulum', got {self.load!r}")
        if len(self.torques_nm) == 0 or len(self.torques_nm) != len(self.load_angles_rad):
            raise ParameterError("torques_nm and load_angles_rad must be non-empty and of one "
                                 f"length, got {len(self.torques_nm)} and "
                                 f"{len(self.load_angles_rad)}")
        lo, hi = self.speed_range_rps
        if not 0 <= lo <= hi:
            raise ParameterError(f"speed_range_rps must be 0 <= lo <= hi, got {(lo, hi)}")


def operating_points(load: str, reference, *, speed_rps: float, revolutions: float,
                     gear_ratio: float, speed_range_rps: tuple | None = None,
                     points: int = 16, speed_steps: bool = False) -> LoadOperatingPoints:
    """Operating points of a run: the reference torque over the load angles it travels.

    The motor turns ``revolutions`` times from q_m = 0 (negative direction, as
    the scenarios), so the pendulum travels ``2 pi revolutions / N`` (capped at
    one load revolution); the transmitted torque at each angle is the
    reference's (eq. (18) or Fig. 5's r = -35.4 sin(q_m/N)), which is what
    the IMC loop holds.

    Parameters
    ----------
    load : {"clamped", "pendulum"}
    reference : Reference
        Anything with ``value(t, q_m)`` (Nm).
    speed_rps : float
        Initial motor speed, rev/s.
    revolutions : float
        Motor revolutions of the run.
    gear_ratio : float
        N.
    speed_range_rps : (float, float), optional
        Default: 0.5x to 1.6x ``speed_rps`` (the pendulum's drift).
    points : int
        Operating points along the travel.
    speed_steps : bool
        The dynamometer steps the speed (clamped load only).
    """
    span = min(2 * math.pi, 2 * math.pi * (revolutions + 1) / gear_ratio)
    angles = -np.linspace(0.0, span, points, endpoint=span < 2 * math.pi)
    torques = np.array([float(reference.value(0.0, gear_ratio * a)) for a in angles])
    if load == "clamped":
        angles = np.zeros(1)
        torques = np.array([torques.mean()])
    rng = speed_range_rps or (0.5 * speed_rps, 1.6 * speed_rps)
    return LoadOperatingPoints(load, tuple(torques), tuple(angles), float(speed_rps),
                               tuple(float(x) for x in rng),
                               speed_steps=bool(speed_steps) and load == "clamped")


def loop_plants(actuator, ops: LoadOperatingPoints, *, stiffness: float = 0.0,
                inertia: float = 0.0, box_points: int = 3) -> list:
    """Linearizations of the nominal actuator on the scenario's load at its operating points.

    Parameters
    ----------
    actuator : ActuatorParams
        The actuator model the design assumes (never the simulated plant).
    ops : LoadOperatingPoints
    stiffness, inertia : float
        Relative box of the robust design (``pc_robust_*``), 0: nominal only.
    box_points : int
        Values per uncertain parameter of the box.

    Returns
    -------
    list of ContinuousLTI
    """
    from ..plant.physical import PhysicalActuator

    out = []
    for ks in np.linspace(1 - stiffness, 1 + stiffness, box_points if stiffness > 0 else 1):
        for js in np.linspace(1 - inertia, 1 + inertia, box_points if inertia > 0 else 1):
            act = PhysicalActuator(actuator.scaled(ks, js), load="pendulum")
            for tau, ang in zip(ops.torques_nm, ops.load_angles_rad, strict=True):
                out.append(act.linear_model(operating_torque=tau,
                                            operating_speed_rps=ops.speed_rps, load=ops.load,
                                            load_angle=ang))
    return out


@dataclasses.dataclass(frozen=True, eq=False)
class LoopGainTable:
    """Learning gains per (speed, order) and the worst contraction they give.

    Attributes
    ----------
    speeds : ndarray
        |motor speed|, rad/s.
    orders : tuple
    gain : ndarray
        Complex K_m per (speed, order); 0 where the order is not learned.
    contraction : ndarray
        max over the plant set of |1 - K_m G_d| per (speed, order); 1 where not learned.
    spread : ndarray or None
        rho* = min_K max_p |1 - K G_d,p| per (speed, order): how much the set disagrees.
    """

    speeds: np.ndarray
    orders: tuple
    gain: np.ndarray
    contraction: np.ndarray
    spread: np.ndarray | None = None

    def disagree(self, speed_range_rps) -> float:
        """Largest rho* over the orders at the speeds of ``speed_range_rps`` (rev/s)."""
        lo, hi = speed_range_rps
        rps = self.speeds / (2 * math.pi)
        sel = (rps >= lo) & (rps <= hi)
        if self.spread is None or not sel.any():
            return 0.0
        return float(self.spread[sel].max())

    def left_out(self, speed_range_rps) -> dict:
        """Order -> speeds (rev/s) inside ``speed_range_rps`` where it is not learned."""
        lo, hi = speed_range_rps
        rps = self.speeds / (2 * math.pi)
        sel = (rps >= lo) & (rps <= hi)
        return {m: rps[sel & (self.gain[:, j] == 0)] for j, m in enumerate(self.orders)
                if np.any(sel & (self.gain[:, j] == 0))}


def loop_gain_table(design, plants, speeds, orders, gamma: float, *,
                    slow: float = SLOW_CONTRACTION,
                    free_load_gamma: float | None = None) -> LoopGainTable:
    """Per (speed, order), the learning gain from the minimax over ``plants``.

    G_d,p is the discrete learning gain of eq. (35) of the runtime's
    realizations on plant p (:func:`hdtorque.controllers.loops.learning_gain_discrete`);
    K* minimises ``rho* = max_p |1 - K G_d,p|``. Where ``rho* > slow`` the
    order is not learned at that speed (K = 0). Elsewhere
    ``K = gamma (1 - rho*) K*``: the wider the plant set's spread (near the
    free load's resonance, where the stiffness breakpoint moves it), the
    slower the update, since the spread also measures what the per-order
    model leaves out.

    With ``free_load_gamma`` (a free load) the gain is
    ``K = gamma f max(1 - rho*, SPREAD_FLOOR) K*``, f = ``free_load_gamma``
    where :func:`free_load_slowed` says the order couples through the speed,
    else 1. Since ``|1 - c K* G| <= 1 - c (1 - rho*)``, every such gain still
    contracts on every plant of the set.

    Returns
    -------
    LoopGainTable
        ``contraction`` is max_p |1 - K G_d,p| of the gain returned.
    """
    from .loops import learning_gain_discrete

    speeds = np.asarray(speeds, float)
    omega = np.concatenate([m * speeds for m in orders])  # one discretization per plant
    shape = (len(plants), len(orders), len(speeds))
    sens = None
    if free_load_gamma is None:
        g_all = np.array([learning_gain_discrete(design, p, omega) for p in plants])
    else:  # and 1 % above, for the loop gain's sensitivity to the speed
        both = np.array([learning_gain_discrete(design, p, np.concatenate([omega, 1.01 * omega]))
                         for p in plants])
        g_all, g_up = both[:, :omega.size], both[:, omega.size:]
        sens = (np.abs(np.log(g_up / g_all)) / math.log(1.01)).reshape(shape).transpose(0, 2, 1)
    g = g_all.reshape(shape).transpose(0, 2, 1)
    return gain_table_from_samples(speeds, orders, g, gamma, slow=slow,
                                   free_load_gamma=free_load_gamma, sensitivity=sens)


def gain_table_from_samples(speeds, orders, g, gamma: float, *,
                            slow: float = SLOW_CONTRACTION, free_load_gamma: float | None = None,
                            sensitivity=None) -> LoopGainTable:
    """:func:`loop_gain_table` from the learning gains ``g[plant, speed, order]`` themselves.

    ``sensitivity[plant, speed, order]`` is |d ln G_d / d ln omega| (free load only).
    """
    g = np.asarray(g, complex)
    gain = np.zeros(g.shape[1:], complex)
    worst = np.ones(g.shape[1:])
    spread = np.ones(g.shape[1:])
    best = np.zeros(g.shape[1:], complex)
    for j in range(g.shape[2]):
        for i in range(g.shape[1]):
            best[i, j], spread[i, j] = _minimax(g[:, i, j])
    if free_load_gamma is None:
        frac = 1.0 - spread
    else:
        sens = np.zeros(g.shape[1:]) if sensitivity is None else np.max(sensitivity, axis=0)
        slowed = free_load_slowed(orders, spread, sens)
        frac = np.where(slowed, free_load_gamma, 1.0) * np.maximum(1.0 - spread, SPREAD_FLOOR)
    ok = spread <= slow
    gain[ok] = gamma * frac[ok] * best[ok]
    worst[ok] = np.max(np.abs(1 - gain[None] * g), axis=0)[ok]
    return LoopGainTable(np.asarray(speeds, float), tuple(orders), gain, worst, spread)


def free_load_slowed(orders, spread, sensitivity) -> np.ndarray:
    """Where (speed, order) an order couples through the speed of a free load.

    True for the orders up to :data:`DRIFT_ORDER` (the drift within a
    revolution is mostly theirs), where the order's loop gain moves fast with
    the speed (sensitivity above :data:`SPEED_SENSITIVE`), and for every order
    at a speed where some order's linearizations disagree (rho* above
    :data:`DISAGREE`).

    Parameters
    ----------
    orders : sequence of float
    spread, sensitivity : ndarray
        rho* and |d ln G_d / d ln omega| per (speed, order).
    """
    m = np.asarray(orders, float)[None, :]
    spread = np.asarray(spread, float)
    return ((m <= DRIFT_ORDER) | (np.asarray(sensitivity) > SPEED_SENSITIVE)
            | (spread.max(axis=1, keepdims=True) > DISAGREE))


def torque_feature_usable(actuator, ops: LoadOperatingPoints, disagree: float = 1.0) -> bool:
    """False when the run's torques cross a stiffness breakpoint of the gear on a free load
    where the loop gains of the two segments disagree.

    There the ripple's torque dependence is a step (the resonance jumps with
    the stiffness segment), not the schedule's slope, and on the pendulum the
    torque drifts with the angle revolution after revolution together with the
    speed, so a slope fitted between revolutions mostly fits the learning's
    own transient (measured at 8 rps with the clamped gain: 23.5 Nm of order 2
    with the torque slope, 0.16 Nm without; at 16-18 rps with the load's gain:
    -1 to +0.4 dB against IMC with it, -19 to -30 dB without). Away from the
    resonance the segments' loop gains agree and the slope helps (quasi-constant,
    30 revolutions, the last 10: 5 rps -45.1 dB with it, -41.0 dB without;
    25 rps -44.1 and -42.3 dB).

    Parameters
    ----------
    disagree : float
        rho* of the load's linearizations at the speeds the run meets
        (:meth:`LoopGainTable.disagree`); the slope is kept below :data:`DISAGREE`.
    """
    if ops.load != "pendulum" or disagree <= DISAGREE:
        return True
    a = np.abs(np.asarray(ops.torques_nm))
    return not any(a.min() < t < a.max() for t in (actuator.gear_t1, actuator.gear_t2))


def _minimax(g):
    """K minimising max |1 - K g| over the samples g.

    Searched as K = e^(a + j phi) / ref around the set's geometric mean ref,
    on a coarse (a, phi) grid refined three times around its best point.
    """
    ref = np.exp(np.mean(np.log(g)))            # a central gain of the set
    ratio = g / ref
    a0, p0, da, dp = math.log(0.3), 0.0, 1.5, math.pi
    for _ in range(4):
        a = a0 + np.linspace(-da, da, 25)
        p = p0 + np.linspace(-dp, dp, 25)
        cand = np.exp(a[:, None] + 1j * p[None, :]).ravel()
        worst = np.max(np.abs(1 - cand[:, None] * ratio[None, :]), axis=1)
        best = int(np.argmin(worst))
        a0, p0 = a[best // 25], p[best % 25]
        da, dp = da / 6, dp / 6
    k = np.exp(a0 + 1j * p0) / ref
    return k, float(np.max(np.abs(1 - k * g)))


def design_on_load(design, actuator, load: LoadOperatingPoints):
    """dob-rlc-pc's gain table on the scenario's load.

    On a free load the orders that couple through the speed
    (:func:`free_load_slowed`) learn at ``pc_free_load_gamma`` of the gain,
    and the schedule's torque slope is dropped where the run's torques cross
    a stiffness breakpoint at speeds where the segments' loop gains disagree
    (:func:`torque_feature_usable`); the returned design's settings say so.

    When the dynamometer steps the speed (``load.speed_steps``) the schedule's
    speed slope is dropped (``pc_schedule_speed_rps = 0``): it holds each speed,
    so two revolutions of a step do not differ in speed and the only pairs that
    do straddle a ramp, where the weights' change is the learning's transient at
    the new speed, not a speed dependence; that slope then outlives the step
    (its least squares forget that pair's weight change as fast as its speed
    change) and, held across the next jump, moves the map's weights (measured,
    ``speed-steps`` S-curve ramps, revolutions 2-5 back: 10 -> 30 -> 10 rps +17.4 dB
    with the slope, +1.9 dB without). Across steps the speed dependence is the
    map's (learned per bin, read at the speed reached). On ``constant-speed`` the
    slope stays (dropped there too, the online estimate no longer rescued the
    stiffness x0.8 / inertias x1.3 plant at 12 rps, wc 125, from the nominal gain:
    order 2 23.6 Nm against IMC's 8.3 Nm; not understood).
    """
    from ..plant.physical import ActuatorParams

    s = design.settings
    act = actuator or ActuatorParams()
    speeds = 2 * math.pi * np.linspace(s.pc_speed_min_rps, s.pc_speed_max_rps, s.pc_speed_points)
    plants = loop_plants(act, load, stiffness=s.pc_robust_stiffness,
                         inertia=s.pc_robust_inertia, box_points=s.pc_robust_points)
    free = s.pc_free_load_gamma if load.load == "pendulum" else None
    table = loop_gain_table(design, plants, speeds, s.pc_orders, s.pc_gamma,
                            free_load_gamma=free)
    gain = table.gain
    if (s.pc_exact_factor and load.load == "clamped"
            and (s.pc_robust_stiffness > 0 or s.pc_robust_inertia > 0)):
        gain = exact_factor_gains(design, plants, speeds, s.pc_orders, gain, load.speed_rps)
        table = dataclasses.replace(table, gain=gain)
    warn_left_out(table, load.speed_range_rps)
    run = (RUN_DRIFT[0] * load.speed_rps, RUN_DRIFT[1] * load.speed_rps)
    if not torque_feature_usable(act, load, table.disagree(run)):
        s = dataclasses.replace(s, pc_schedule_torque_nm=0.0)
    if load.speed_steps:
        s = dataclasses.replace(s, pc_schedule_speed_rps=0.0)
    return dataclasses.replace(design, settings=s, gain_speeds=speeds, gain=gain)


def warn_left_out(table: LoopGainTable, speed_range_rps) -> None:
    """Warn (:class:`LearningWarning`) for every order not learned somewhere in the range."""
    for m, rps in table.left_out(speed_range_rps).items():
        warnings.warn(f"dob-rlc-pc: order {m:g} is not learned at {rps.size} speed(s) in "
                      f"{rps.min():.1f}-{rps.max():.1f} rev/s: no gain contracts its update on "
                      "the scenario's load there", LearningWarning, stacklevel=3)


def exact_factor_gains(design, plants, speeds, orders, gain, speed_rps: float,
                       slow: float = SLOW_CONTRACTION) -> np.ndarray:
    """Gains chosen on the exact per-revolution factor at the table speeds around ``speed_rps``.

    Condition (15)'s ``|1 - K G_d|`` is the revolution map's factor in steady
    state; with the loop's transients the factor is
    :func:`~.revolution_factor.learning_factor`. Per order
    learned at the two table speeds bracketing ``speed_rps``, K is the
    candidate around the minimax K* (0.05-1.5 |K*|, +-90 deg, refined twice)
    that minimises the worst exact factor over ``plants``; it replaces the
    table's gain only where it beats that gain's worst exact factor and is at
    most ``slow``, else the order is left out there (K = 0) when even the
    table's gain is above ``slow``. Where condition (8) fails on a plant of the box (its
    IMC loop has a pole outside the unit circle: the paper's wc at stiffness x0.8 /
    inertias x1.3) the table's gains are returned unchanged: the exact factor then measures
    the unstable loop, not the learning (measured at 11.4 rps with the paper's wc, order 2
    over the last 5 of 30 revolutions: 1.10 / 4.39 / 0.95 Nm against the table's 0.024 /
    0.034 / 0.123 Nm on the issue's three plants without this rule). Measured
    (constant-speed, wc 162.54, the box's 1.2 / 0.7 corner, 12 rps): the table's
    order-2 gain contracts 0.958 per revolution exactly as in steady state, K* itself
    diverges (above 1).

    Parameters
    ----------
    plants : list of ContinuousLTI
        The box's linearizations (:func:`loop_plants`).
    speeds : ndarray
        Table speeds, rad/s.
    gain : ndarray
        The table's K per (speed, order).
    speed_rps : float
        The run's motor speed, rev/s.
    """
    from ..lti.realize import discretize
    from .loops import learning_gain_discrete
    from .revolution_factor import learning_factor, learning_loop_ss

    gain = np.array(gain, complex)
    w = 2 * math.pi * speed_rps
    i = int(np.clip(np.searchsorted(speeds, w), 1, len(speeds) - 1))
    pds = [discretize(p, design.dt, method="zoh", name="P") for p in plants]
    if max(np.abs(np.linalg.eigvals(learning_loop_ss(design, pd)[0])).max() for pd in pds) >= 1:
        return gain     # condition (8) fails somewhere in the box: no factor to minimise
    for idx in {i - 1, i}:
        rps = speeds[idx] / (2 * math.pi)
        for j, m in enumerate(orders):
            if gain[idx, j] == 0:
                continue
            g = np.array([learning_gain_discrete(design, p, np.array([m * speeds[idx]]))[0]
                          for p in plants])
            k_star, _ = _minimax(g)

            def worst(cand, j=j, rps=rps):
                v = np.full(len(cand), rps)
                return np.max([np.abs(learning_factor(design, pd, v, order_index=j,
                                                      gains=cand)) for pd in pds], axis=0)

            a0, p0, da, dp = math.log(0.28), 0.0, 1.7, math.pi / 2
            best_k, best = gain[idx, j], float(worst(np.array([gain[idx, j]]))[0])
            current = best
            for n in (9, 5, 5):
                a = a0 + np.linspace(-da, da, n)
                ph = p0 + np.linspace(-dp, dp, n)
                cand = k_star * np.exp(a[:, None] + 1j * ph[None, :]).ravel()
                wc = worst(cand)
                b = int(np.argmin(wc))
                a0, p0 = a[b // n], ph[b % n]
                da, dp = 2 * da / (n - 1), 2 * dp / (n - 1)
                if wc[b] < best:
                    best_k, best = cand[b], float(wc[b])
            if best < current and best <= slow:
                gain[idx, j] = best_k
            elif current > slow:
                gain[idx, j] = 0.0
    return gain
