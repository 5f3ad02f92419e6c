"""The paper's experiments as data: build and run a scenario from a :class:`Config`.

* ``quasi-constant`` (Fig. 5): motor starts at -11.4 rps, r = -35.4 sin(q_m/N),
  ``scenario.revolutions`` complete revolutions.
* ``variable-speed`` (Fig. 6): r of eq. (18), switching at q_m = -10 pi; runs
  until the motor is back below its starting speed, or
  ``scenario.max_revolutions`` revolutions.
* ``constant-speed``: the output driven at the initial speed by a stiff
  dynamometer, r = ``scenario.torque_nm``; for speed sweeps.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import paper
from ..analysis.orders import RevolutionMetrics, revolution_metrics
from ..config import Config
from ..controllers import registry
from ..controllers.design import ControllerDesign, design_controller
from ..errors import ConfigError
from ..plant.physical import PhysicalActuator
from .preflight import check_scenario_size
from .reference import Reference
from .result import SimulationResult
from .run import simulate

__all__ = ["ScenarioRun", "build_actuator", "build_reference", "run_scenario"]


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
        d = {"scenario": self.scenario, "controller": self.design.name,
             "revolutions": [{"revolution": m.index + 1, **m.to_dict()}
                             for m in self.revolutions],
             "diverged": res.diverged, "diverged_at_revolution": self.diverged_at_revolution,
             "sim_time_s": res.sim_time_s, "wall_s": res.wall_s,
             "real_time_factor": res.real_time_factor}
        if self.design.name in registry.learning_kinds():
            d["learned_weights"] = learned_weights(self)
        return d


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


def build_actuator(config: Config) -> PhysicalActuator:
    """The physical actuator with the scenario's load and initial speed."""
    sc = config.scenario
    load = "constant-speed" if sc.name == "constant-speed" else "pendulum"
    return PhysicalActuator(config.plant, initial_speed_rps=-sc.initial_speed_rps, load=load)


def build_reference(config: Config) -> Reference:
    """The scenario's torque reference."""
    n = config.plant.gear_ratio
    name = config.scenario.name
    if name == "quasi-constant":
        return Reference.quasi_constant(n)
    if name == "variable-speed":
        return Reference.variable_speed(n, cycles=config.scenario.cycles)
    return Reference(const=config.scenario.torque_nm, gear_ratio=n)


def run_scenario(config: Config, *, design: ControllerDesign | None = None) -> ScenarioRun:
    """Simulate the configured scenario with the configured controller.

    Raises
    ------
    ConfigError
        When the scenario cannot complete a motor revolution.
    """
    sc = config.scenario
    if sc.initial_speed_rps <= 0:
        raise ConfigError(f"scenario.initial_speed_rps = {sc.initial_speed_rps} never completes "
                          "a motor revolution (it must be > 0 rev/s)")
    check_scenario_size(config)
    design = design or design_controller(config.controller, config.nominal.plant())
    act = build_actuator(config)
    ref = build_reference(config)
    if sc.name == "variable-speed":
        last_switch = paper.VARIABLE_SPEED_SWITCH_RAD * (2 * sc.cycles - 1)
        res = simulate(act, design, ref, variable_speed_stop=(abs(act.initial_speed), last_switch),
                       max_revolutions=sc.max_revolutions)
    else:
        res = simulate(act, design, ref, revolutions=sc.revolutions)
    metrics = revolution_metrics(res.t, res.q_m, res.e)
    if not metrics and not res.diverged:
        raise ConfigError(f"scenario {sc.name!r} with scenario.initial_speed_rps = "
                          f"{sc.initial_speed_rps} never completed a motor revolution")
    return ScenarioRun(config, design, res, metrics)



