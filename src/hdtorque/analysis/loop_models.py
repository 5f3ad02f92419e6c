"""Actual plants and the loop's frequency responses for the stability analysis.

The analysis compares the paper's continuous transfer functions (Q_im, Q_do,
P_n, P and ``H = [Q_im + (1 - Q_im) P_n P^-1]^-1``) with the runtime's
discrete realizations on the ZOH-sampled plant. Plants are given as
python-control systems, (zeros, poles, gain) tuples, ActuatorParams (linearized
on a given :class:`~hdtorque.plant.physical.PhysicalActuator`'s load and speed),
lists of these, or ranges of ActuatorParams fields. Nothing here reads a
configuration: :mod:`hdtorque.app` maps one to an actuator.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from typing import TYPE_CHECKING

import numpy as np

from ..controllers import registry
from ..controllers.loops import zpk_response
from ..controllers.revolution_factor import fourier_gain
from ..errors import DesignError, ParameterError
from ..lti.realize import as_zpk, discretize

if TYPE_CHECKING:
    import control

__all__ = ["FOURIER_KINDS", "MEMORY_KINDS", "PlantCase", "linearized_plant", "linearized_model",
           "plant_cases", "plant_zpk", "discrete_plant", "imc_of", "continuous_parts",
           "discrete_parts", "g_discrete", "learning_gains", "table_factor", "fourier_gain",
           "check_plant_grid", "MAX_PLANT_POINTS"]

#: Controllers whose learning is the Fourier form, eqs. (13)-(17): condition (15)
#: (from the registry: learn from d_hat, Fourier store, once per revolution).
FOURIER_KINDS = registry.dhat_revolution_fourier()
#: Controllers whose learning is the memory form of eq. (6): condition (9)
#: (from the registry: learn from d_hat, angle table).
MEMORY_KINDS = registry.dhat_table()
_TWO_PI = 2.0 * math.pi



@dataclasses.dataclass(frozen=True, eq=False)
class PlantCase:
    """One actual plant P of an analysis.

    Attributes
    ----------
    label : str
        Name used in tables and JSON.
    sys : control system, ContinuousLTI or (zeros, poles, gain)
        Continuous P(s) (a linearized actuator: a ContinuousLTI, whose ``to_control()``
        is the python-control form).
    varied : dict
        ActuatorParams fields that differ from the configuration (plant sets).
    """

    label: str
    sys: object
    varied: dict = dataclasses.field(default_factory=dict)

    def to_dict(self) -> dict:
        """Label and varied fields."""
        return {"label": self.label, "varied": dict(self.varied)}


def linearized_plant(actuator=None) -> control.StateSpace:
    """The linearization u -> y of a physical actuator at its initial speed.

    An actuator driven by a dynamometer (``load="constant-speed"``) or held
    (``"clamped"``) gives the clamped linearization; the free pendulum keeps
    the load's rigid-body mode (one unstable pole near the upper position,
    which the IMC loop must stabilize, condition (8)).

    Parameters
    ----------
    actuator : PhysicalActuator, optional
        Default: the paper's actuator on the pendulum at -11.4 rev/s.

    Returns
    -------
    control.StateSpace
        u (Nm) -> y (Nm), continuous.

    Examples
    --------
    >>> from hdtorque.plant.physical import PhysicalActuator
    >>> p = linearized_plant(PhysicalActuator(load="constant-speed"))
    >>> p.nstates, round(float(p.dcgain()), 6)
    (4, 1.0)
    """
    return linearized_model(actuator).to_control()


def linearized_model(actuator=None):
    """:func:`linearized_plant` as a ContinuousLTI (what the plant cases carry)."""
    from ..plant.physical import PhysicalActuator

    act = PhysicalActuator() if actuator is None else actuator
    return act.linear_model(load="pendulum" if act.load == "pendulum" else "clamped")


def plant_cases(plant=None, *, actuator=None) -> list[PlantCase]:
    """Turn a plant specification into a list of :class:`PlantCase`.

    Parameters
    ----------
    plant : None, control system, (zeros, poles, gain), ActuatorParams, PlantCase, list or dict
        ``None``: the linearization of ``actuator`` (:func:`linearized_plant`).
        A python-control system or a zpk tuple: that plant. An
        ``ActuatorParams``: ``actuator`` with these parameters, linearized. A
        list: each element as above. A dict ``{field: (lo, hi, n)}`` of
        ActuatorParams fields: the grid of ``n`` values from ``lo`` to ``hi``
        (all combinations when several fields vary) around ``actuator.params``,
        each linearized; the pseudo-fields ``stiffness_scale`` and
        ``inertia_scale`` scale every stiffness and both inertias.
    actuator : PhysicalActuator, optional
        Load, initial speed and base parameters of the linearized plants
        (default: the paper's actuator on the pendulum at -11.4 rev/s).

    Raises
    ------
    ParameterError
        Unknown field, empty list or bad range.

    Examples
    --------
    >>> cases = plant_cases({"motor_inertia": (0.2, 0.4, 3)})
    >>> [c.label for c in cases]
    ['motor_inertia=0.2', 'motor_inertia=0.3', 'motor_inertia=0.4']
    """
    from ..plant.physical import ActuatorParams, PhysicalActuator

    act = PhysicalActuator() if actuator is None else actuator
    if plant is None:
        return [PlantCase(f"linearized actuator ({act.load})", linearized_model(act))]
    if isinstance(plant, PlantCase):
        return [plant]
    if isinstance(plant, ActuatorParams):
        return [PlantCase("linearized actuator", linearized_model(_with_params(act, plant)))]
    if isinstance(plant, dict):
        return _plant_grid(plant, act)
    if isinstance(plant, list):
        if not plant:
            raise ParameterError("plant set must hold at least one plant, got an empty list")
        out = []
        for i, p in enumerate(plant):
            for c in plant_cases(p, actuator=act):
                label = c.label if isinstance(p, PlantCase | dict) else f"P{i}"
                out.append(dataclasses.replace(c, label=label))
        return out
    as_zpk(plant, name="plant")  # validate now, with a clear message
    return [PlantCase(getattr(plant, "name", None) or "P", plant)]


def _with_params(act, params):
    """``act`` with other ActuatorParams (same load, initial speed and angle)."""
    from ..plant.physical import PhysicalActuator

    return PhysicalActuator(params, initial_speed_rps=act.initial_speed_rps, q0=act.q0,
                            load=act.load)


#: Pseudo-fields of a plant grid: factors on every stiffness (gear and sensor) and on
#: both inertias (:meth:`ActuatorParams.scaled`).
SCALE_FIELDS = ("stiffness_scale", "inertia_scale")


#: Most plants of a plant grid (the product of its numbers of values), like the speed grid's
#: MAX_SPEED_POINTS.
MAX_PLANT_POINTS = 10_000


def check_plant_grid(spec: dict) -> int:
    """Refuse a plant grid of more than :data:`MAX_PLANT_POINTS` plants, before building it.

    Parameters
    ----------
    spec : dict
        ``{field: (lo, hi, n)}``.

    Returns
    -------
    int
        The number of plants.

    Examples
    --------
    >>> check_plant_grid({"motor_inertia": (0.2, 0.4, 5), "load_inertia": (2, 4, 3)})
    15
    >>> check_plant_grid({"motor_inertia": (0.2, 0.4, 1e9)})  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: plant grid motor_inertia=0.2:0.4:1000000000 has 1e+09 ...
    """
    total = 1.0
    for name, rng in spec.items():
        try:
            n = float(rng[2])
        except (TypeError, ValueError, IndexError):
            raise ParameterError(f"range of {name} must be (lo, hi, n), got {rng!r}") from None
        if not (n >= 1 and n.is_integer()):
            raise ParameterError(f"number of values of {name} must be an integer >= 1, "
                                 f"got {rng[2]!r}")
        total *= n
    if total > MAX_PLANT_POINTS:
        text = ", ".join(f"{k}={r[0]:g}:{r[1]:g}:{int(r[2])}" for k, r in spec.items())
        raise ParameterError(f"plant grid {text} has {total:.3g} plants, more than "
                             f"{MAX_PLANT_POINTS}; use fewer values")
    return int(total)


def _plant_grid(spec: dict, act) -> list[PlantCase]:
    from ..plant.physical import ActuatorParams

    fields = {f.name for f in dataclasses.fields(ActuatorParams)} | set(SCALE_FIELDS)
    if not spec:
        raise ParameterError("plant ranges must name at least one ActuatorParams field")
    check_plant_grid(spec)
    axes = []
    for name, rng in spec.items():
        key = name.split(".", 1)[1] if name.startswith("plant.") else name
        if key not in fields:
            raise ParameterError(f"unknown ActuatorParams field {name!r} in plant ranges")
        try:
            lo, hi, n = rng
        except (TypeError, ValueError):
            raise ParameterError(f"range of {name} must be (lo, hi, n), got {rng!r}") from None
        if isinstance(n, bool) or not float(n).is_integer() or n < 1:
            raise ParameterError(f"number of values of {name} must be an integer >= 1, "
                                 f"got {n!r}")
        if hi < lo:
            raise ParameterError(f"range of {name} is reversed: hi {hi!r} < lo {lo!r}")
        if n == 1 and hi != lo:
            raise ParameterError(f"range of {name} with 1 value needs lo == hi, got {rng!r}")
        axes.append((key, np.linspace(float(lo), float(hi), int(n))))
    out = []
    for values in itertools.product(*[a[1] for a in axes]):
        changes = {k: float(v) for (k, _), v in zip(axes, values, strict=True)}
        params = dataclasses.replace(act.params, **{k: v for k, v in changes.items()
                                                   if k not in SCALE_FIELDS})
        params = params.scaled(changes.get("stiffness_scale", 1.0),
                               changes.get("inertia_scale", 1.0))
        label = ", ".join(f"{k}={v:.4g}" for k, v in changes.items())
        out.append(PlantCase(label, linearized_model(_with_params(act, params)), changes))
    return out


def plant_zpk(plant):
    """P as validated (zeros, poles, gain); DesignError when its gain is zero (no P^-1)."""
    z, p, k = as_zpk(plant, name="plant")
    if k == 0:
        raise DesignError("plant P has zero gain: H = [Q_im + (1 - Q_im) P_n P^-1]^-1 needs "
                          "P^-1, which does not exist")
    return z, p, k


# ------------------------------------------------------------------- frequency responses


def imc_of(design):
    """The ImcDesign of a ControllerDesign (or the ImcDesign itself)."""
    return getattr(design, "imc", design)


def continuous_parts(design, pz, omega):
    """Q_im, Q_do, P_n, P and H at s = j omega (omega rad/s); Q_do = 1 for IMC alone."""
    s = 1j * np.asarray(omega, float)
    imc = imc_of(design)
    q = zpk_response(imc.q_im_zpk(), s)
    dob = getattr(design, "dob", None)
    qdo = zpk_response(dob.q_do_zpk, s) if dob is not None else np.ones(s.shape, complex)
    pn = zpk_response(imc.nominal, s)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        p = zpk_response(pz, s)
        h = p / (q * p + (1.0 - q) * pn)
        at_pole = ~np.isfinite(p)
        if np.any(at_pole):  # a pole of P on j omega: H -> 1/Q_im there
            h[at_pole] = 1.0 / q[at_pole]
    return q, qdo, pn, p, h


def discrete_plant(pz, dt, method):
    """P sampled with period ``dt`` by ``method`` (``"zoh"``: a D/A-driven plant)."""
    return discretize(pz, dt, method=method, name="P")


def discrete_parts(design, pd, omega):
    """K, M (IMC), Q_u, Q_y (DOB) and P_d at z = exp(j omega dt); Q_u = 1, Q_y = 0 for IMC alone."""
    z = np.exp(1j * np.asarray(omega, float) * design.dt)
    imc = imc_of(design)
    dob = getattr(design, "dob", None)
    try:
        k = imc.k.frequency_response_z(z)
        m = imc.model.frequency_response_z(z)
        qu = dob.q_do.frequency_response_z(z) if dob is not None else np.ones(z.shape, complex)
        qy = (dob.q_do_pinv.frequency_response_z(z) if dob is not None
              else np.zeros(z.shape, complex))
        p = pd.frequency_response_z(z)
    except np.linalg.LinAlgError:
        raise DesignError("the sampled plant has a pole on the unit circle at an evaluated "
                          "frequency; evaluate away from it") from None
    return k, m, qu, qy, p


def g_discrete(k, m, qu, qy, p):
    """G_d = P_d (Q_u C_d + Q_y)/(1 + P_d C_d), C_d = K/(1 - K M), without dividing by 1 - K M."""
    one_km = 1.0 - k * m
    with np.errstate(divide="ignore", invalid="ignore"):
        return p * (qu * k + qy * one_km) / (one_km + p * k)


def learning_gains(design, pz, omega, pd):
    """Continuous Q_do H and discrete G_d at omega (rad/s)."""
    _, qdo, _, _, h = continuous_parts(design, pz, omega)
    return qdo * h, g_discrete(*discrete_parts(design, pd, omega))


def table_factor(omega, cells, speed):
    """Cell averaging (sinc) times linear-interpolation readout (sinc^2) at order omega/speed."""
    x = np.asarray(omega, float) * math.pi / (cells * speed)
    return np.sinc(x / math.pi) ** 3
