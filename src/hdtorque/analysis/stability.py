"""Robust stability of IMC + DOB-based learning: conditions (8), (9) and (15).

Notation of the paper (section 3.1, appendices A and B): P actual plant, P_n
nominal plant, Q_im IMC filter (eq. (4)), Q_do DOB filter,
``H = [Q_im + (1 - Q_im) P_n P^-1]^-1`` (evaluated as
``P / (Q_im P + (1 - Q_im) P_n)``, which needs no P^-1).

* Condition (8): the roots of ``1 + Q_im (P P_n^-1 - 1) = 0`` (the closed-loop
  poles of the IMC loop) lie in the open left half-plane; for the runtime, the
  poles of the discrete loop (``design.imc.k``, ``design.imc.model`` and the
  ZOH-sampled P) lie inside the unit circle.
* Condition (9): ``|alpha - Q_do H| < 1`` for all omega (learning law (6), memory
  form).
* Condition (15): ``rho_m = |1 - K Q_do H(j omega_m)| < 1`` at each learned
  order's frequency ``omega_m = m |motor speed|`` (Fourier form, eqs. (14), (35));
  rho_m is the per-revolution convergence factor of order m.

Every condition is evaluated twice: with the continuous transfer functions of
the paper, and with the discrete realizations the runtime kernels run on the
ZOH-sampled plant (:func:`hdtorque.controllers.loops.learning_gain_discrete`).
The conditions themselves are in :mod:`hdtorque.analysis.condition_8`,
:mod:`~hdtorque.analysis.condition_9` and :mod:`~hdtorque.analysis.condition_15`, the
plants and frequency responses in :mod:`hdtorque.analysis.loop_models`; this
module adds the report over a plant set and the warnings of failing
conditions (``hdtorque simulate`` prints them, through :mod:`hdtorque.app`).
The steady-state results (10) and (11) are in
:mod:`hdtorque.analysis.steady_state`; the exact per-revolution map, which
includes the transients (15) neglects, in :mod:`hdtorque.analysis.revolution_map`.

Two facts the numbers show (tests/analysis/test_stability_*.py):

* On the free pendulum (quasi-constant and variable-speed scenarios) condition
  (8) fails for every torque controller: P has the zero +sqrt(G/J_L) and one
  closed-loop root stays next to it (+3.37 rad/s for the defaults). The
  experiments work because their reference r = -35.4 sin(q_m/N) compensates
  gravity; judge the torque loop on the clamped plant (``constant-speed``).
* (15) is the steady-state factor of each revolution's update; when the
  loop's transients last a sizeable part of a revolution the runtime's factor
  is larger (0.16 instead of 0.10 at 3.5 rev/s on P_n) and can exceed 1 while
  (15) holds (P's resonance damping halved: 0.16 predicted, 1.13 simulated).

Examples
--------
>>> from hdtorque import paper
>>> from hdtorque.controllers.design import design_controller
>>> rep = stability_report(design_controller(), 1.2 * paper.nominal_plant(),
...                        speeds_rps=speed_grid(10, 40, 10))
>>> rep.worst_8.holds, rep.worst_rho()[0][:, 0].round(2).tolist()
(True, [0.31, 0.72, 1.0, 1.28])
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from ..controllers import registry
from ..errors import DesignError
from .condition_8 import Condition8Result, condition_8
from .condition_9 import Condition9Result, condition_9
from .condition_15 import Condition15Result, condition_15, convergence_limit_rps
from .formatting import intersect_ranges, order_key, ranges_json
from .loop_models import (
    FOURIER_KINDS,
    MEMORY_KINDS,
    PlantCase,
    linearized_plant,
    plant_cases,
)
from .speeds import check_speeds, revolutions_for_reduction, speed_grid

__all__ = [
    "PlantCase", "Condition8Result", "Condition9Result", "Condition15Result",
    "StabilityReport", "FOURIER_KINDS", "MEMORY_KINDS", "speed_grid", "linearized_plant",
    "plant_cases", "condition_8", "condition_9", "condition_15",
    "revolutions_for_reduction", "convergence_limit_rps", "stability_report",
    "condition_warnings", "rigid_body_note",
]


# ----------------------------------------------------------------------------- report


@dataclasses.dataclass(frozen=True, eq=False)
class StabilityReport:
    """Conditions (8), (9) and (15) of one design over one plant or a set of plants.

    Attributes
    ----------
    controller : str
        Controller name.
    plants : tuple of PlantCase
    condition_8 : tuple of Condition8Result
        One per plant.
    condition_9 : tuple of Condition9Result
        One per plant (memory form: the worst over the speeds); empty for IMC alone.
    condition_15 : tuple of Condition15Result
        One per plant (Fourier forms); empty otherwise.
    speeds_rps : ndarray
        Speed grid, rev/s.
    """

    controller: str
    plants: tuple
    condition_8: tuple
    condition_9: tuple
    condition_15: tuple
    speeds_rps: np.ndarray

    @property
    def worst_8(self) -> Condition8Result:
        """The plant whose loop is least stable (largest real part of a root)."""
        return max(self.condition_8, key=lambda c: (not c.holds_discrete, c.max_real_part))

    @property
    def worst_9(self) -> Condition9Result | None:
        """The largest max |alpha - Q_do H| over the plants."""
        return max(self.condition_9, key=lambda c: c.max) if self.condition_9 else None

    def worst_rho(self) -> tuple[np.ndarray, np.ndarray]:
        """Worst (largest) rho over the plants per (speed, order): discrete, continuous."""
        if not self.condition_15:
            return np.zeros((self.speeds_rps.size, 0)), np.zeros((self.speeds_rps.size, 0))
        return (np.max([c.rho for c in self.condition_15], axis=0),
                np.max([c.rho_continuous for c in self.condition_15], axis=0))

    def worst_ranges(self, *, discrete: bool = True) -> dict:
        """Per order, the speed ranges (rev/s) in which the learning converges on every plant."""
        if not self.condition_15:
            return {}
        out = {}
        for m in self.condition_15[0].orders:
            acc = None
            for c in self.condition_15:
                r = (c.converging_speed_ranges if discrete
                     else c.converging_speed_ranges_continuous)[m]
                acc = r if acc is None else intersect_ranges(acc, r)
            out[m] = acc
        return out

    @property
    def holds(self) -> bool:
        """Every applicable condition holds on every plant (discrete verdicts)."""
        ok = all(c.holds and c.holds_discrete for c in self.condition_8)
        if self.condition_15:
            ok = ok and all(c.all_hold for c in self.condition_15)
        elif self.condition_9:
            ok = ok and all(c.holds for c in self.condition_9)
        return bool(ok)

    def to_dict(self) -> dict:
        """The JSON of ``hdtorque stability --json`` (worst case over the plants at the top)."""
        w8 = self.worst_8
        d = {"controller": self.controller, "holds": self.holds,
             "plants": [p.to_dict() for p in self.plants],
             "speeds_rps": self.speeds_rps.tolist(),
             "condition_8": w8.to_dict(),
             "condition_9": self.worst_9.to_dict() if self.worst_9 else None,
             "condition_15": [], "converging_speed_range_rps": {}}
        if self.condition_15:
            rho, rho_c = self.worst_rho()
            c0 = self.condition_15[0]
            rows = []
            for i, v in enumerate(self.speeds_rps):
                for j, m in enumerate(c0.orders):
                    rows.append({"speed_rps": float(v), "order": order_key(m, num=True),
                                 "frequency_hz": float(c0.frequency_hz[i, j]),
                                 "rho": float(rho[i, j]), "holds": bool(rho[i, j] < 1.0),
                                 "rho_continuous": float(rho_c[i, j]),
                                 "holds_continuous": bool(rho_c[i, j] < 1.0),
                                 "revolutions_20db": revolutions_for_reduction(rho[i, j])})
            d["condition_15"] = rows
            d["condition_15_max_difference"] = float(np.max(np.abs(rho - rho_c)))
            d["converging_speed_range_rps"] = ranges_json(self.worst_ranges())
            d["converging_speed_range_rps_continuous"] = ranges_json(
                self.worst_ranges(discrete=False))
        d["per_plant"] = [
            {"plant": p.label, "condition_8": c8.to_dict(),
             "condition_9": c9.to_dict() if c9 else None,
             "condition_15": c15.to_dict() if c15 else None}
            for p, c8, c9, c15 in itertools.zip_longest(
                self.plants, self.condition_8, self.condition_9, self.condition_15)]
        return d


def stability_report(design, plant=None, *, speeds_rps=None, actuator=None,
                     plant_method: str = "zoh") -> StabilityReport:
    """Conditions (8), (9) and (15) of a design on one plant or a set of plants.

    Parameters
    ----------
    design : ControllerDesign
    plant : see :func:`plant_cases`
        One plant, a list, or ActuatorParams ranges ``{field: (lo, hi, n)}``.
    speeds_rps : array_like, optional
        Increasing speed grid, rev/s (default: 1 to 100 rev/s in 1 rev/s steps).
    actuator : PhysicalActuator, optional
        Load, initial speed and base parameters of the linearized plants
        (default: the paper's actuator on the pendulum at -11.4 rev/s).
    plant_method : str
        Sampling of P for the discrete evaluations.

    Returns
    -------
    StabilityReport
        Condition (15) for the Fourier forms; (9) for the memory form (worst
        over the speeds) and, as information, with alpha = 1 for the Fourier
        forms; (8) for every kind whose real-time loop is IMC.

    Raises
    ------
    DesignError
        For ``dob-feedback``: its DOB is inside the real-time loop, which
        conditions (8)-(15) do not describe.

    Examples
    --------
    >>> from hdtorque.controllers.design import design_controller
    >>> from hdtorque.plant.physical import PhysicalActuator
    >>> dyno = PhysicalActuator(load="constant-speed")
    >>> rep = stability_report(design_controller(), {"motor_inertia": (0.2, 0.3, 2)},
    ...                        speeds_rps=[11.4, 20.0], actuator=dyno)
    >>> rep.holds, rep.worst_rho()[0][:, 0].round(3).tolist()
    (False, [0.435, 2.526])
    """
    name = design.settings.name
    if name not in registry.imc_loop_kinds():
        raise DesignError("stability analysis covers IMC and the learning controllers; "
                          "dob-feedback has its DOB inside the real-time loop")
    v = check_speeds(speed_grid(1.0, 100.0, 1.0) if speeds_rps is None else speeds_rps)
    cases = plant_cases(plant, actuator=actuator)
    c8, c9, c15 = [], [], []
    for case in cases:
        c8.append(condition_8(design, case, plant_method=plant_method))
        if name in FOURIER_KINDS:
            c15.append(condition_15(design, case, speeds_rps=v, plant_method=plant_method))
            c9.append(condition_9(design, case, plant_method=plant_method))
        elif name in MEMORY_KINDS:
            c9.append(max((condition_9(design, case, speed_rps=x, plant_method=plant_method,
                                       n_points=600) for x in v), key=lambda c: c.max))
    return StabilityReport(name, tuple(cases), tuple(c8), tuple(c9), tuple(c15), v)


def condition_warnings(design, plant, *, speeds_rps, check_8: bool = False) -> list[str]:
    """One message per failing condition of a design on a plant at some speeds.

    Condition (15) (Fourier forms) at each speed, one message per failing
    (order, speed) naming the order, the speed (rev/s) and rho; condition (9)
    likewise for the memory form; condition (8) when ``check_8`` (on the free
    pendulum it always fails through the load's rigid-body motion, which a
    gravity-compensating reference handles, see :func:`rigid_body_note`).

    Parameters
    ----------
    design : ControllerDesign
    plant : see :func:`plant_cases`
        One plant.
    speeds_rps : array_like
        |Motor speeds|, rev/s.
    check_8 : bool
        Also check condition (8).

    Returns
    -------
    list of str
        Empty when every checked condition holds.

    Examples
    --------
    >>> from hdtorque import paper
    >>> from hdtorque.controllers.design import design_controller
    >>> condition_warnings(design_controller(), paper.nominal_plant(), speeds_rps=[50.0])
    ['condition (15) fails for order 2 at 50 rps: rho = 1.4 >= 1, the order-2 learning diverges']
    """
    name = design.settings.name
    speeds = np.atleast_1d(np.asarray(speeds_rps, float))
    out = []
    if check_8:
        c8 = condition_8(design, plant)
        if not (c8.holds and c8.holds_discrete):
            out.append(c8.message())
    if name in FOURIER_KINDS:
        c15 = condition_15(design, plant, speeds_rps=speeds)
        for m, v, rho in c15.failures():
            out.append(f"condition (15) fails for order {m:g} at {v:.4g} rps: rho = "
                       f"{rho:.3g} >= 1, the order-{m:g} learning diverges")
    elif name in MEMORY_KINDS:
        for v in speeds:
            c9 = condition_9(design, plant, speed_rps=v, n_points=600)
            if not c9.holds:
                out.append(f"condition (9) fails at {v:.4g} rps: max |alpha - Q_do H| = "
                           f"{c9.max:.3g} >= 1 at {c9.at_hz:.4g} Hz, the memory-form "
                           "learning diverges there")
    return out


def rigid_body_note(actuator) -> str | None:
    """Why condition (8) fails on the free pendulum, with the numbers; None for other loads.

    Parameters
    ----------
    actuator : PhysicalActuator

    Examples
    --------
    >>> from hdtorque.plant.physical import PhysicalActuator
    >>> print(rigid_body_note(PhysicalActuator()))  # doctest: +ELLIPSIS
    the free pendulum's load angle is not held by a torque loop: P has the zero +3.44 rad/s ...
    """
    if actuator.load != "pendulum":
        return None
    p = actuator.params
    z = math.sqrt(p.gravity_torque / p.load_inertia) if p.gravity_torque > 0 else 0.0
    return (f"the free pendulum's load angle is not held by a torque loop: P has the zero "
            f"+{z:.3g} rad/s = +sqrt(G/J_L), so one closed-loop root stays in the right "
            "half-plane for any torque controller (the load falls while y tracks r). In the "
            "paper's runs the reference r = -35.4 sin(q_m/N) compensates gravity; the torque "
            "loop itself is judged on the clamped plant (--set scenario.name=constant-speed).")
