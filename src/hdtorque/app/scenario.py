"""A :class:`~hdtorque.config.Config` as actuator, plant, reference, design and nominal model.

The paper's experiments as data (section 3.3):

* ``quasi-constant`` (Fig. 5): motor starts at -11.4 rps, r = -35.4 sin(q_m/N),
  ``scenario.revolutions`` complete revolutions.
* ``variable-speed`` (Fig. 6): r of eq. (18), switching at q_m = -10 pi; runs
  until the motor is back below its starting speed, or
  ``scenario.max_revolutions`` revolutions.
* ``constant-speed``: the output driven at the initial speed by a stiff
  dynamometer, r = ``scenario.torque_nm``; for speed sweeps.
* ``speed-steps``: the dynamometer holds each speed of ``scenario.step_speeds_rps``
  for ``scenario.step_revolutions`` motor revolutions, ramping into each
  step after the first in ``scenario.step_ramp_s`` (:mod:`hdtorque.plant.speed_steps`);
  r = ``scenario.torque_nm``; the run is the sum of the steps' revolutions.

This is the only module that maps a configuration onto the library's objects;
the designs, the analysis and the simulator never see a ``Config``.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from .. import paper
from ..analysis.loop_models import PlantCase, linearized_model
from ..analysis.orders import RevolutionMetrics
from ..config import Config
from ..controllers import registry
from ..controllers.design import ControllerDesign, design_controller
from ..controllers.pc_loop_gain import LoadOperatingPoints, operating_points
from ..errors import ConfigError
from ..plant.physical import PhysicalActuator
from ..sim.reference import Reference
from ..sim.result import SimulationResult, runtime_warnings
from ..sim.run import simulate
from .preflight import check_scenario_size

__all__ = ["Scenario", "ScenarioRun", "nominal_model", "build_actuator", "build_reference",
           "build_design", "scenario_plant", "build_scenario", "run_scenario",
           "learned_weights", "scenario_speed_rps", "scenario_revolutions", "step_records"]


def nominal_model(config: Config):
    """P_n of ``[nominal]``: the model file's system, or None for the paper's eq. (1).

    Raises
    ------
    DataError
        A model file that cannot be read (its message names the file).
    """
    if not config.nominal.model_file:
        return None
    from ..ident.model_file import load_model

    return load_model(config.nominal.model_file)


def build_actuator(config: Config) -> PhysicalActuator:
    """The physical actuator with the scenario's load and initial speed.

    ``constant-speed`` and ``speed-steps`` drive the output with a dynamometer;
    the other scenarios run on the free pendulum. The motion is negative, q_m
    decreasing from 0 as in eq. (18).
    """
    sc = config.scenario
    if sc.name == "speed-steps":
        steps = sc.speed_steps()
        return PhysicalActuator(config.plant, initial_speed_rps=steps.speeds_rps[0],
                                load="constant-speed", speed_steps=steps)
    load = "constant-speed" if sc.name == "constant-speed" else "pendulum"
    return PhysicalActuator(config.plant, initial_speed_rps=-sc.initial_speed_rps, load=load)


def scenario_speed_rps(config: Config) -> float:
    """|Motor speed| the scenario starts at, rev/s (``speed-steps``: its first step's)."""
    sc = config.scenario
    return sc.step_speeds_rps[0] if sc.name == "speed-steps" else sc.initial_speed_rps


def scenario_revolutions(config: Config) -> int:
    """Revolutions the scenario runs (variable-speed: at most)."""
    sc = config.scenario
    if sc.name == "speed-steps":
        return sc.step_revolutions * len(sc.step_speeds_rps)
    return sc.max_revolutions if sc.name == "variable-speed" else sc.revolutions


def build_reference(config: Config) -> Reference:
    """The scenario's torque reference."""
    n = config.plant.gear_ratio
    name = config.scenario.name
    if name == "quasi-constant":
        return Reference.quasi_constant(n)
    if name == "variable-speed":
        return Reference.variable_speed(n, cycles=config.scenario.cycles)
    return Reference(const=config.scenario.torque_nm, gear_ratio=n)


def scenario_load(config: Config, reference: Reference | None = None) -> LoadOperatingPoints:
    """The scenario's load and the operating points its run meets, for dob-rlc-pc's gains."""
    sc = config.scenario
    load = "clamped" if sc.name in ("constant-speed", "speed-steps") else "pendulum"
    extra = {}
    if sc.name == "speed-steps":
        extra["speed_range_rps"] = (min(sc.step_speeds_rps), max(sc.step_speeds_rps))
        extra["speed_steps"] = True
    return operating_points(load, reference or build_reference(config),
                            speed_rps=scenario_speed_rps(config),
                            revolutions=scenario_revolutions(config),
                            gear_ratio=config.plant.gear_ratio, **extra)


def build_design(config: Config, nominal=None) -> ControllerDesign:
    """The configured controller designed on ``nominal`` (default: :func:`nominal_model`),
    with dob-rlc-pc's gains from the scenario's own load (:func:`scenario_load`)."""
    return design_controller(config.controller,
                             nominal_model(config) if nominal is None else nominal,
                             load=scenario_load(config))


def scenario_plant(config: Config, actuator: PhysicalActuator | None = None) -> PlantCase:
    """The actual plant P of the stability analysis: the scenario's actuator, linearized.

    ``constant-speed`` and ``speed-steps`` give the clamped linearization (the
    dynamometer holds the speed; speed-steps: at its first speed); ``quasi-constant``
    and ``variable-speed`` the free pendulum, whose rigid-body pole near the upper
    position the IMC loop must stabilize, condition (8).

    Examples
    --------
    >>> from hdtorque.config import load_config
    >>> case = scenario_plant(load_config(overrides=["scenario.name=constant-speed"]))
    >>> case.label, case.sys.nstates, round(float(case.sys.dcgain()), 6)
    ('linearized actuator (constant-speed)', 4, 1.0)
    """
    act = build_actuator(config) if actuator is None else actuator
    return PlantCase(f"linearized actuator ({config.scenario.name})", linearized_model(act))


@dataclasses.dataclass(frozen=True, eq=False)
class Scenario:
    """One configured experiment, built once: what the simulation and the checks share.

    Attributes
    ----------
    config : Config
    actuator : PhysicalActuator
        The scenario's load and initial speed (:func:`build_actuator`).
    reference : Reference
    design : ControllerDesign
        Designed on ``nominal``.
    nominal : control system or None
        P_n from ``[nominal]`` (None: eq. (1)).
    """

    config: Config
    actuator: PhysicalActuator
    reference: Reference
    design: ControllerDesign
    nominal: object = None

    @functools.cached_property
    def plant(self) -> PlantCase:
        """The linearized actuator (computed on first use, then kept)."""
        return scenario_plant(self.config, self.actuator)


def build_scenario(config: Config, *, design: ControllerDesign | None = None) -> Scenario:
    """Actuator, reference, nominal model and design of a configuration.

    Raises
    ------
    ConfigError
        When the scenario cannot complete a motor revolution.
    """
    sc = config.scenario
    if scenario_speed_rps(config) <= 0:
        raise ConfigError(f"scenario.initial_speed_rps = {sc.initial_speed_rps} never completes "
                          "a motor revolution (it must be > 0 rev/s)")
    check_scenario_size(config)
    nominal = None
    if design is None:
        nominal = nominal_model(config)
        design = design_controller(config.controller, nominal, load=scenario_load(config))
    return Scenario(config, build_actuator(config), build_reference(config), design, nominal)


@dataclasses.dataclass(frozen=True, eq=False)
class ScenarioRun:
    """A simulated scenario with its per-revolution metrics."""

    config: Config
    design: ControllerDesign
    result: SimulationResult
    revolutions: list[RevolutionMetrics]

    @property
    def scenario(self) -> str:
        """Scenario name."""
        return self.config.scenario.name

    @property
    def diverged_at_revolution(self) -> int | None:
        """Number, counted from 1 as in the text output, of the revolution in which the run
        diverged (None if it did not)."""
        if not self.result.diverged:
            return None
        return 1 + sum(1 for m in self.revolutions if m.stop <= self.result.diverged_at)

    def to_dict(self) -> dict:
        """The JSON of ``hdtorque simulate --json``."""
        res = self.result
        steps = (step_records(self.config, self.design.dt, self.revolutions)
                 if self.scenario == "speed-steps" else [{}] * len(self.revolutions))
        d = {"scenario": self.scenario, "controller": self.design.name,
             "revolutions": [{"revolution": m.index + 1, **m.to_dict(), **st}
                             for m, st in zip(self.revolutions, steps, strict=True)],
             "diverged": res.diverged, "diverged_at_revolution": self.diverged_at_revolution,
             "sim_time_s": res.sim_time_s, "wall_s": res.wall_s,
             "real_time_factor": res.real_time_factor, "faults": dict(res.faults),
             "supervisor_events": [dict(e) for e in res.supervisor_events],
             "warnings": runtime_warnings(res)}
        if res.online_gain:
            d["online_gain"] = [dict(e) for e in res.online_gain]
        if self.design.name in registry.learning_kinds():
            d["learned_weights"] = learned_weights(self)
        return d


def step_records(config: Config, dt: float, revolutions) -> list[dict]:
    """Per revolution of a ``speed-steps`` run: its step and the dynamometer's speed.

    Returns
    -------
    list of dict
        ``step`` (from 1), ``step_speed_rps`` (that step's speed magnitude) and
        ``ramp`` (True when the dynamometer ramped during the revolution) per
        record of ``revolutions``.
    """
    sc = config.scenario
    sched = sc.speed_steps().schedule(dt, config.plant.gear_ratio)
    out = []
    for m in revolutions:
        i = sched.step_of((m.start + m.stop) // 2)
        # a revolution that overlaps a ramp by more than 1 % (the twist the ramp leaves moves
        # the motor's revolution boundaries by a few samples against the load's)
        overlap = np.minimum(m.stop, sched.ramp_end) - np.maximum(m.start, sched.ramp_start)
        ramp = bool(np.any(overlap > max(2, 0.01 * (m.stop - m.start))))
        out.append({"step": i + 1, "step_speed_rps": float(sc.step_speeds_rps[i]), "ramp": ramp})
    return out


def learned_weights(run: ScenarioRun) -> dict:
    """Per order: the cosine and sine weight of u_ff after each revolution.

    The Fourier forms store these weights (eqs. (13), (16)); for the memory
    forms they are the table's Fourier coefficients at orders 1 to 6, taken
    over the cell centres.
    """
    w = run.result.weights
    if run.design.orders:
        orders = run.design.orders
        coeffs = [[(row[2 * j], row[2 * j + 1]) for j in range(len(orders))] for row in w]
    else:
        orders = tuple(float(m) for m in range(1, 7))
        n = w.shape[1] if w.ndim == 2 else 0
        phi = 2 * np.pi * (np.arange(n) + 0.5) / max(n, 1)
        coeffs = [[(2.0 / n * float(row @ np.cos(m * phi)), 2.0 / n * float(row @ np.sin(m * phi)))
                   for m in orders] for row in w]
    out = {}
    for j, m in enumerate(orders):
        key = str(int(m)) if float(m).is_integer() else str(m)
        out[key] = [{"cos": float(c[j][0]), "sin": float(c[j][1])} for c in coeffs]
    return out


def run_scenario(config: Config | Scenario, *, design: ControllerDesign | None = None,
                 trace: bool = True, time_limit_s: float | None = None) -> ScenarioRun:
    """Simulate the configured scenario with the configured controller.

    Parameters
    ----------
    config : Config or Scenario
        A configuration, or a scenario already built from one
        (:func:`build_scenario`), whose design is then used.
    design : ControllerDesign, optional
        Replaces the configured design (with a ``Config`` only).
    trace : bool
        Record every sample (default). ``False`` keeps only the per-revolution
        metrics and the learned weights, so memory does not grow with the run.
    time_limit_s : float, optional
        Wall-clock limit of the simulation's loop, s (see :func:`hdtorque.simulate`).

    Raises
    ------
    ConfigError
        When the scenario cannot complete a motor revolution.
    SimulationTimeout
        When the loop ran longer than ``time_limit_s``.
    """
    scenario = config if isinstance(config, Scenario) else build_scenario(config, design=design)
    sc = scenario.config.scenario
    act, ref = scenario.actuator, scenario.reference
    if sc.name == "variable-speed":
        last_switch = paper.VARIABLE_SPEED_SWITCH_RAD * (2 * sc.cycles - 1)
        res = simulate(act, scenario.design, ref,
                       variable_speed_stop=(abs(act.initial_speed), last_switch),
                       max_revolutions=sc.max_revolutions, trace=trace,
                       time_limit_s=time_limit_s)
    else:
        res = simulate(act, scenario.design, ref, revolutions=scenario_revolutions(scenario.config),
                       trace=trace, time_limit_s=time_limit_s)
    metrics = res.revolutions
    if not metrics and not res.diverged:
        raise ConfigError(f"scenario {sc.name!r} with scenario.initial_speed_rps = "
                          f"{sc.initial_speed_rps} never completed a motor revolution")
    return ScenarioRun(scenario.config, scenario.design, res, metrics)
