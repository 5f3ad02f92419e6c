"""Physical model of a harmonic-drive actuator like the paper's SD-25B.

Quantities are referred to the load side of the gear. The dynamics are in
:mod:`hdtorque.plant.physical_kernel`; this module holds the parameters with
their sources, builds the arrays of the compiled core, and linearizes.

Sources of the defaults: "P_n" means chosen so that the load-clamped
linearization reproduces the identified model of eq. (1); "catalog" means a
size-25 harmonic-drive catalog (stiffness, transmission accuracy); "paper" is
section 2.1/3.3; "assumption" is ours and says so.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np

from .. import paper
from .._fields import Documented
from .._fields import documented as _f
from .._validate import finite, in_range, nonnegative, positive
from ..errors import ParameterError
from ..lti.realize import ContinuousLTI
from .exponential import exponential_tables
from .layout import (
    EXP_STRIDE,
    KE_DENSE_MAX,
    MAX_KE,
    N_PP_FIXED,
    N_X,
    PLANT_PHYSICAL,
    PP_2ZW,
    PP_BM,
    PP_C,
    PP_CLAMP,
    PP_D1,
    PP_D2,
    PP_EXP,
    PP_EXP_H,
    PP_G,
    PP_GEAR,
    PP_INV_JL,
    PP_INV_JM,
    PP_INV_WS,
    PP_JL,
    PP_JM,
    PP_K1,
    PP_K2,
    PP_K3,
    PP_KE_INTEGER,
    PP_KE_MMAX,
    PP_KE_TRIG,
    PP_NKE,
    PP_NSEG,
    PP_NSUB,
    PP_SEG,
    PP_T1,
    PP_T2,
    PP_TC,
    PP_WE,
    PP_WE2,
    PP_WS,
    PP_ZE,
    X_THL,
    X_THM,
    X_WL,
    X_WM,
)
from .physical_kernel import kinematic_error, physical_derivative, transmitted_torque
from .program import PlantProgram, sensor_array, state, zero_bank
from .speed_steps import SpeedSteps

if TYPE_CHECKING:
    import control

LOADS = ("pendulum", "clamped", "constant-speed")
INTEGRATORS = ("exponential", "rk4")

__all__ = ["LOADS", "INTEGRATORS", "ActuatorParams", "PhysicalActuator", "series_stiffness",
           "default_sensor_stiffness"]

_PN_POLES = paper.nominal_plant_zpk()[1]
_MECH = _PN_POLES[np.argmin(np.abs(_PN_POLES))]
_ELEC = _PN_POLES[np.argmax(np.abs(_PN_POLES))]
#: P_n's lightly damped pair: natural frequency (rad/s) and damping ratio (32.6 Hz, 0.068).
PN_MECH_WN = float(abs(_MECH))
PN_MECH_ZETA = float(-_MECH.real / abs(_MECH))
#: P_n's fast pair, the drive electronics (171 Hz, 0.45).
PN_ELEC_WN = float(abs(_ELEC))
PN_ELEC_ZETA = float(-_ELEC.real / abs(_ELEC))

_DEFAULT_JM = 0.3
_DEFAULT_K1 = 31e3
_STRUCTURAL_ZETA = 0.01


def default_sensor_stiffness(motor_inertia: float = _DEFAULT_JM, k1: float = _DEFAULT_K1) -> float:
    """Sensor stiffness (Nm/rad) that puts the clamped resonance on P_n's 32.6 Hz pair."""
    k_eff = PN_MECH_WN**2 * motor_inertia
    if k_eff >= k1:
        raise ParameterError(f"motor_inertia {motor_inertia} kg m^2 needs a series stiffness "
                             f"{k_eff:.4g} Nm/rad above the gear's K1 = {k1:.4g} Nm/rad")
    return 1.0 / (1.0 / k_eff - 1.0 / k1)


_DEFAULT_KS = default_sensor_stiffness()
_DEFAULT_DAMP_TOTAL = 2 * PN_MECH_ZETA * math.sqrt(PN_MECH_WN**2 * _DEFAULT_JM * _DEFAULT_JM)
_DEFAULT_C = 2 * _STRUCTURAL_ZETA * math.sqrt(PN_MECH_WN**2 * _DEFAULT_JM * _DEFAULT_JM)



@dataclasses.dataclass(frozen=True, kw_only=True)
class ActuatorParams(Documented):
    """Parameters of the physical actuator (load-side SI units; sources in each doc).

    Examples
    --------
    >>> ActuatorParams(motor_inertia=-1.0)
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: motor_inertia must be > 0 kg m^2, got -1.0
    """

    gear_ratio: float = _f(paper.GEAR_RATIO, "-", "gear ratio N (assumption: not in the paper)")
    motor_inertia: float = _f(_DEFAULT_JM, "kg m^2",
                              "motor + wave generator, load side (3e-5 kg m^2 at the motor; "
                              "assumption, sets the sensor stiffness with P_n)")
    load_inertia: float = _f(3.0, "kg m^2", "pendulum load (assumption: quasi-constant speed "
                                            "in Fig. 5, +25 % speed under eq. (18))")
    gravity_torque: float = _f(paper.RIPPLE_AMPLITUDE_REFERENCE_NM, "Nm",
                               "pendulum gravity peak (paper, section 3.3)")
    viscous_friction: float = _f(_DEFAULT_DAMP_TOTAL - _DEFAULT_C, "Nm s/rad",
                                 "motor-side viscous friction, load side (P_n: with the "
                                 "structural damping gives the 0.068 damping)")
    coulomb_friction: float = _f(0.5, "Nm", "motor-side Coulomb friction, load side (assumption)")
    coulomb_speed: float = _f(0.005, "rad/s", "speed over which Coulomb friction is smoothed "
                                              "through zero, load side (assumption)")
    structural_damping: float = _f(_DEFAULT_C, "Nm s/rad",
                                   "damping across gear and sensor (assumption: 1 % of "
                                   "critical; its zero sits at 1.6 kHz)")
    gear_k1: float = _f(_DEFAULT_K1, "Nm/rad", "gear stiffness below T1 (catalog, size 25)")
    gear_k2: float = _f(50e3, "Nm/rad", "gear stiffness between T1 and T2 (catalog)")
    gear_k3: float = _f(57e3, "Nm/rad", "gear stiffness above T2 (catalog)")
    gear_t1: float = _f(14.0, "Nm", "first stiffness breakpoint (catalog)")
    gear_t2: float = _f(48.0, "Nm", "second stiffness breakpoint (catalog)")
    sensor_stiffness: float = _f(_DEFAULT_KS, "Nm/rad",
                                 "torque-sensor stiffness in series with the gear (P_n: "
                                 "puts the clamped resonance at 32.6 Hz)")
    electronics_hz: float = _f(PN_ELEC_WN / (2 * math.pi), "Hz",
                               "drive electronics natural frequency (P_n's fast pair)")
    electronics_damping: float = _f(PN_ELEC_ZETA, "-", "drive electronics damping (P_n)")
    ke_orders: tuple = _f((1.0, 2.0, 3.0, 4.0), "cycles/rev",
                          "orders of the kinematic error (order 2 dominant, catalog)")
    ke_amplitudes: tuple = _f((0.6e-4, 1.3e-4, 0.03e-4, 0.12e-4), "rad",
                              "kinematic-error amplitudes, load side (peak within the "
                              "catalog's 1 arcmin = 2.9e-4 rad; assumption)")
    ke_phases: tuple = _f((0.4, 0.0, 1.3, 2.1), "rad", "kinematic-error phases (assumption)")
    sensor_noise: float = _f(0.01, "Nm", "torque-sensor noise, rms (assumption)")
    sensor_resolution: float = _f(0.005, "Nm", "torque-sensor resolution (assumption)")
    dac_bits: int = _f(12, "bits", "D/A converter resolution (paper, section 2.1)")
    dac_range: float = _f(60.0, "Nm", "D/A full scale, +-, load side (assumption)")
    delay_samples: int = _f(0, "samples", "computation delay, 0 or 1 (assumption: none)")
    integrator: str = _f("exponential", "-",
                         "the plant's integrator: exponential (Adams-Bashforth of order 5 "
                         "with the linear part exact per stiffness segment, one evaluation "
                         "per step) or rk4 (classical Runge-Kutta, four)")
    substeps: int = _f(1, "-", "integrator steps per sample period (1 already gives 4e-8 Nm)")
    seed: int = _f(1, "-", "seed of the sensor noise")
    stiffness_scale: float = _f(1.0, "-", "factor on gear_k1..k3 and sensor_stiffness, on top "
                                          "of their values (unit-to-unit tolerance)")
    inertia_scale: float = _f(1.0, "-", "factor on motor_inertia and load_inertia, on top of "
                                        "their values (payload, tolerance)")
    ke_scale: float = _f(1.0, "-", "factor on every kinematic-error amplitude (the ripple's "
                                   "unit-to-unit tolerance)")

    def __post_init__(self):
        for name in ("gear_ratio", "motor_inertia", "load_inertia", "coulomb_speed",
                     "gear_k1", "gear_k2", "gear_k3", "gear_t1", "gear_t2",
                     "sensor_stiffness", "electronics_hz", "electronics_damping", "dac_range",
                     "stiffness_scale", "inertia_scale"):
            positive(name, getattr(self, name), self.unit(name))
        for name in ("gravity_torque", "viscous_friction", "coulomb_friction",
                     "structural_damping", "sensor_noise", "sensor_resolution", "ke_scale"):
            nonnegative(name, getattr(self, name), self.unit(name))
        if self.gear_t2 <= self.gear_t1:
            raise ParameterError(f"gear_t2 must be > gear_t1 = {self.gear_t1} Nm, "
                                 f"got {self.gear_t2}")
        for name in ("ke_orders", "ke_amplitudes", "ke_phases"):
            v = getattr(self, name)
            if not isinstance(v, tuple | list):
                raise ParameterError(f"{name} must be a list of numbers, got {v!r}")
            for x in v:
                finite(name, x, self.unit(name))
            object.__setattr__(self, name, tuple(float(x) for x in v))
        if len(self.ke_orders) > MAX_KE:
            raise ParameterError(f"ke_orders may hold at most {MAX_KE} harmonics, "
                                 f"got {len(self.ke_orders)}")
        if not len(self.ke_orders) == len(self.ke_amplitudes) == len(self.ke_phases):
            raise ParameterError("ke_orders, ke_amplitudes and ke_phases must have equal "
                                 f"lengths, got {len(self.ke_orders)}, "
                                 f"{len(self.ke_amplitudes)}, {len(self.ke_phases)}")
        if self.integrator not in INTEGRATORS:
            raise ParameterError(f"integrator must be one of {', '.join(INTEGRATORS)}, "
                                 f"got {self.integrator!r}")
        for name in ("dac_bits", "delay_samples", "substeps", "seed"):
            v = getattr(self, name)
            if isinstance(v, bool) or int(v) != v:
                raise ParameterError(f"{name} must be an integer, got {v!r}")
        in_range("dac_bits", self.dac_bits, 0, 24, "bits")
        in_range("delay_samples", self.delay_samples, 0, 1, "samples")
        in_range("substeps", self.substeps, 1, 64)

    def scaled(self, stiffness: float = 1.0, inertia: float = 1.0) -> ActuatorParams:
        """These parameters with every stiffness (gear and sensor) and both inertias scaled.

        Examples
        --------
        >>> p = ActuatorParams().scaled(stiffness=0.8, inertia=1.3)
        >>> round(p.motor_inertia, 3), round(p.load_inertia, 3)
        (0.39, 3.9)
        """
        return dataclasses.replace(
            self, gear_k1=self.gear_k1 * stiffness, gear_k2=self.gear_k2 * stiffness,
            gear_k3=self.gear_k3 * stiffness, sensor_stiffness=self.sensor_stiffness * stiffness,
            motor_inertia=self.motor_inertia * inertia, load_inertia=self.load_inertia * inertia)

    def resolved(self) -> ActuatorParams:
        """These parameters with ``stiffness_scale``, ``inertia_scale`` and ``ke_scale``
        folded into the stiffnesses, inertias and kinematic-error amplitudes (factors 1).

        Examples
        --------
        >>> p = ActuatorParams(motor_inertia=0.2, inertia_scale=1.5, ke_scale=0.5).resolved()
        >>> round(p.motor_inertia, 3), p.inertia_scale, round(p.ke_amplitudes[1] * 1e4, 3)
        (0.3, 1.0, 0.65)
        """
        if self.stiffness_scale == self.inertia_scale == self.ke_scale == 1.0:
            return self
        c, j = self.stiffness_scale, self.inertia_scale
        return dataclasses.replace(
            self, gear_k1=self.gear_k1 * c, gear_k2=self.gear_k2 * c, gear_k3=self.gear_k3 * c,
            sensor_stiffness=self.sensor_stiffness * c, motor_inertia=self.motor_inertia * j,
            load_inertia=self.load_inertia * j,
            ke_amplitudes=tuple(a * self.ke_scale for a in self.ke_amplitudes),
            stiffness_scale=1.0, inertia_scale=1.0, ke_scale=1.0)

    def stiffness_segments(self):
        """Series stiffnesses (Nm/rad) and the twist breakpoints (rad) of gear + sensor."""
        c = self.stiffness_scale
        ks = self.sensor_stiffness * c
        k = [1.0 / (1.0 / (kg * c) + 1.0 / ks)
             for kg in (self.gear_k1, self.gear_k2, self.gear_k3)]
        d1 = self.gear_t1 / k[0]
        d2 = d1 + (self.gear_t2 - self.gear_t1) / k[1]
        return k, d1, d2


def series_stiffness(params: ActuatorParams, torque: float = 0.0) -> float:
    """Local series stiffness (Nm/rad) of gear + sensor at a transmitted torque (Nm)."""
    k, _, _ = params.stiffness_segments()
    a = abs(torque)
    return k[0] if a <= params.gear_t1 else (k[1] if a <= params.gear_t2 else k[2])


class PhysicalActuator:
    """The physical actuator with its initial condition, ready for :func:`hdtorque.simulate`.

    Parameters
    ----------
    params : ActuatorParams
        Model parameters.
    initial_speed_rps : float
        Initial motor speed, rev/s (signed; the paper's runs go negative).
    q0 : float
        Initial motor angle, rad.
    load : {"pendulum", "clamped", "constant-speed"}
        The paper's pendulum (section 3.3); the output locked (identification);
        or the output driven at the initial speed by a stiff dynamometer, which
        holds the speed constant whatever the torque (speed sweeps).
    speed_steps : SpeedSteps, optional
        With ``load="constant-speed"``: the dynamometer holds these speeds one
        after the other (:mod:`hdtorque.plant.speed_steps`); its first speed
        must be ``initial_speed_rps``.

    Examples
    --------
    >>> act = PhysicalActuator(ActuatorParams(), initial_speed_rps=-11.4)
    >>> round(act.initial_speed, 2)
    -71.63
    """

    def __init__(self, params: ActuatorParams = ActuatorParams(), *,
                 initial_speed_rps: float = -paper.INITIAL_SPEED_RPS, q0: float = 0.0,
                 load: str = "pendulum", speed_steps: SpeedSteps | None = None):
        if load not in LOADS:
            raise ParameterError(f"load must be one of {', '.join(LOADS)}, got {load!r}")
        if speed_steps is not None:
            if load != "constant-speed":
                raise ParameterError(f"speed_steps needs load 'constant-speed', got {load!r}")
            if speed_steps.speeds_rps[0] != initial_speed_rps:
                raise ParameterError(f"initial_speed_rps must be the first step's speed "
                                     f"{speed_steps.speeds_rps[0]:g} rev/s, got "
                                     f"{initial_speed_rps!r}")
        self.speed_steps = speed_steps
        self.params = params.resolved()  # the scale factors act on top of the explicit values
        self.initial_speed_rps = finite("initial_speed_rps", initial_speed_rps, "rev/s")
        self.q0 = finite("q0", q0, "rad")
        self.load = load
        if load == "clamped":
            self.initial_speed_rps = 0.0

    @property
    def clamped(self) -> bool:
        """True when the load's speed is imposed (clamped or constant speed)."""
        return self.load != "pendulum"

    @property
    def initial_speed(self) -> float:
        """Initial motor speed, rad/s (motor side)."""
        return 2 * math.pi * self.initial_speed_rps

    def parameter_array(self) -> np.ndarray:
        """Parameters for the compiled kernels (layout in :mod:`hdtorque.plant.layout`)."""
        p = self.params
        k, d1, d2 = p.stiffness_segments()
        nke = len(p.ke_orders)
        integer = all(m == round(m) and m >= 0 for m in p.ke_orders)
        mmax = int(max(p.ke_orders)) if integer and nke and max(p.ke_orders) <= KE_DENSE_MAX \
            else -1
        pp = np.zeros(N_PP_FIXED + 3 * nke + 4 * (mmax + 1))
        pp[PP_GEAR] = p.gear_ratio
        pp[PP_JM] = p.motor_inertia
        pp[PP_JL] = p.load_inertia
        pp[PP_BM] = p.viscous_friction
        pp[PP_TC] = p.coulomb_friction
        pp[PP_WS] = p.coulomb_speed
        pp[PP_C] = p.structural_damping
        pp[PP_WE] = 2 * math.pi * p.electronics_hz
        pp[PP_ZE] = p.electronics_damping
        pp[PP_G] = p.gravity_torque
        pp[PP_INV_JM] = 1.0 / p.motor_inertia
        pp[PP_INV_JL] = 1.0 / p.load_inertia
        pp[PP_WE2] = pp[PP_WE] ** 2
        pp[PP_2ZW] = 2.0 * pp[PP_ZE] * pp[PP_WE]
        pp[PP_INV_WS] = 1.0 / p.coulomb_speed
        pp[PP_K1], pp[PP_K2], pp[PP_K3] = k
        pp[PP_D1], pp[PP_D2] = d1, d2
        pp[PP_T1], pp[PP_T2] = p.gear_t1, p.gear_t2
        pp[PP_NSUB] = p.substeps
        pp[PP_CLAMP] = 1.0 if self.clamped else 0.0
        pp[PP_NKE] = len(p.ke_orders)
        order = np.argsort(p.ke_orders, kind="stable")
        orders = np.asarray(p.ke_orders)[order]
        pp[PP_KE_INTEGER] = float(np.all(orders == np.round(orders)) and np.all(orders >= 0))
        for i, j in enumerate(order):
            m, a, ph = p.ke_orders[j], p.ke_amplitudes[j], p.ke_phases[j]
            pp[N_PP_FIXED + 3 * i: N_PP_FIXED + 3 * i + 3] = (m, a, ph)
            pp[PP_KE_TRIG + 2 * i: PP_KE_TRIG + 2 * i + 2] = (math.cos(ph), math.sin(ph))
        # the dense table of integer orders (one rotation per order, no branch in the kernel)
        pp[PP_KE_MMAX] = mmax
        dense = N_PP_FIXED + 3 * nke
        for m, a, ph in zip(p.ke_orders, p.ke_amplitudes, p.ke_phases, strict=True):
            if mmax >= 0:
                o = dense + 4 * int(round(m))
                pp[o:o + 4] += (a * math.cos(ph), a * m * math.cos(ph), a * math.sin(ph),
                                -(a * m * math.sin(ph)))
        return pp

    def initial_state(self) -> np.ndarray:
        """Zero twist and zero twist rate at q0 with the initial speed.

        With the pendulum the motor starts at the initial speed; with a
        dynamometer the output turns at initial speed / N, so that the motor's
        mean speed is the initial speed.
        """
        pp = self.parameter_array()
        x = np.zeros(N_X)
        n = self.params.gear_ratio
        x[X_THM] = self.q0 / n
        x[X_WM] = self.initial_speed / n
        e, de = kinematic_error(pp, self.q0)
        x[X_THL] = x[X_THM] + e
        if self.load == "pendulum":
            x[X_WL] = (1.0 + n * de) * x[X_WM]
        else:  # the dynamometer holds the output: the motor averages exactly N times its speed
            x[X_WL] = x[X_WM]
            x[X_WM] = x[X_WL] / (1.0 + n * de)
        return x

    def program(self, dt: float) -> PlantProgram:
        """The plant program of the compiled loops (sensor, D/A, parameters, initial state).

        Parameters
        ----------
        dt : float
            Sample period, s.
        """
        p = self.params
        io = sensor_array(PLANT_PHYSICAL, noise=p.sensor_noise, resolution=p.sensor_resolution,
                          dac_bits=p.dac_bits, dac_range=p.dac_range, delay=p.delay_samples,
                          seed=p.seed)
        dt = float(positive("dt", dt, "s"))
        pp = self.parameter_array()
        slowest = None
        if self.speed_steps is not None:
            seg = self.speed_steps.schedule(dt, p.gear_ratio).segments
            pp = np.concatenate([pp, seg.ravel()])
            pp[PP_SEG] = len(pp) - seg.size
            pp[PP_NSEG] = len(seg)
            slowest = 2 * math.pi * min(abs(v) for v in self.speed_steps.speeds_rps)
        if p.integrator == "exponential":
            h = dt / p.substeps  # as the kernel divides
            pp = np.concatenate([pp, exponential_tables(pp, h, self.clamped)])
            pp[PP_EXP] = len(pp) - 3 * EXP_STRIDE
            pp[PP_EXP_H] = h
        return PlantProgram(io, pp, zero_bank(), state(self.initial_state()), dt,
                            self.initial_speed, slowest)

    def sim_arrays(self, dt: float) -> PlantProgram:
        """Alias of :meth:`program`."""
        return self.program(dt)

    def linearize(self, *, operating_torque: float = 0.0,
                  operating_speed_rps: float | None = None, load: str = "clamped",
                  load_angle: float = 0.0) -> control.StateSpace:
        """Linearized u -> y, by central differences of the simulated model.

        The python-control form of :meth:`linear_model` (same arguments, same numbers).

        ``load="clamped"`` (default, also right for the constant-speed
        dynamometer) is the model to compare with P_n: P_n's DC gain (0.9978)
        says that at low frequency the measured torque equals the commanded
        motor torque, i.e. the FRF of eq. (1) is the drive working against a
        held (or very heavy) output, not the free pendulum whose rigid-body
        mode divides the gain by (J_m + J_L)/J_L. ``load="pendulum"`` keeps
        the load's inertia and the gravity slope G cos(load_angle) (an
        unstable rigid-body pole near the upper position): the actual plant the
        quasi-constant and variable-speed scenarios run on.

        Friction is linearized at the operating motor speed (default: the
        initial speed), where the smooth Coulomb term has negligible slope, as
        in a measurement taken while the motor turns.

        Parameters
        ----------
        operating_torque : float
            Transmitted torque at the operating point, Nm (sets the local stiffness).
        operating_speed_rps : float, optional
            Motor speed for the friction slope, rev/s.
        load : {"clamped", "pendulum"}
            See above.
        load_angle : float
            Pendulum angle of the operating point, rad.

        Returns
        -------
        control.StateSpace
            States: motor torque, its rate, motor angle (load side), motor
            speed, and for the pendulum load angle and speed.
        """
        return self.linear_model(operating_torque=operating_torque,
                                 operating_speed_rps=operating_speed_rps, load=load,
                                 load_angle=load_angle).to_control()

    def linear_model(self, *, operating_torque: float = 0.0,
                     operating_speed_rps: float | None = None, load: str = "clamped",
                     load_angle: float = 0.0) -> ContinuousLTI:
        """:meth:`linearize` as a :class:`~hdtorque.lti.ContinuousLTI` (no python-control).

        The designs and the analysis use this form; it imports nothing more.
        """
        if load not in ("clamped", "pendulum"):
            raise ParameterError(f"load must be 'clamped' or 'pendulum', got {load!r}")
        pp = self.parameter_array()
        pp[PP_NKE] = 0.0  # kinematic error is a disturbance, not a dynamic
        pp[PP_KE_MMAX] = -1.0
        pp[PP_CLAMP] = 1.0 if load == "clamped" else 0.0
        n = self.params.gear_ratio
        spd = self.initial_speed_rps if operating_speed_rps is None else operating_speed_rps
        w0 = 2 * math.pi * spd / n
        k, d1, _ = self.params.stiffness_segments()
        a = abs(operating_torque)
        if a <= self.params.gear_t1:
            delta0 = operating_torque / k[0]
        else:
            delta0 = math.copysign(d1 + (a - self.params.gear_t1) / k[1], operating_torque)
        v0 = w0 / self.params.coulomb_speed
        fric0 = (self.params.viscous_friction * w0
                 + self.params.coulomb_friction * v0 / math.sqrt(1.0 + v0 * v0))
        tau0 = operating_torque + fric0
        nx = 4 if load == "clamped" else 6
        x0 = np.array([tau0, 0.0, load_angle + delta0, w0, load_angle, w0])[:nx]
        u0 = tau0

        def full(x):
            return x if nx == 6 else np.concatenate([x, [load_angle, w0]])

        def g(x):
            xf = full(x)
            ts, _ = transmitted_torque(pp, xf[0], xf[3], xf[4], xf[5], xf[2])
            return ts

        def fx(x, u):
            xf = full(x)
            return np.array(physical_derivative(pp, u, *xf))[:nx]

        h = np.array([1e-6 * max(1.0, abs(tau0)), 1e-3, 1e-9, 1e-6, 1e-9, 1e-6])[:nx]
        A = np.zeros((nx, nx))
        C = np.zeros((1, nx))
        for i in range(nx):
            dx = np.zeros(nx)
            dx[i] = h[i]
            A[:, i] = (fx(x0 + dx, u0) - fx(x0 - dx, u0)) / (2 * h[i])
            C[0, i] = (g(x0 + dx) - g(x0 - dx)) / (2 * h[i])
        hu = 1e-6 * max(1.0, abs(u0))
        B = ((fx(x0, u0 + hu) - fx(x0, u0 - hu)) / (2 * hu)).reshape(nx, 1)
        return ContinuousLTI(A, B, C, [[0.0]], name=f"actuator (load {load})")

