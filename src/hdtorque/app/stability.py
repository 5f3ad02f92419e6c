"""``hdtorque stability`` as a function: a configuration's design on its actuator, checked."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..analysis.loop_models import FOURIER_KINDS
from ..analysis.revolution_map import revolution_map
from ..analysis.run_convergence import ScenarioConvergence, scenario_convergence
from ..analysis.stability import StabilityReport, rigid_body_note, stability_report
from ..config import Config
from ..controllers import registry
from .scenario import build_actuator, build_design, build_reference, scenario_plant

__all__ = ["ScenarioStability", "scenario_stability", "lifted_rho", "run_prediction"]


@dataclasses.dataclass(frozen=True, eq=False)
class ScenarioStability:
    """Conditions (8), (9), (15) of a configured design, and the JSON of ``hdtorque stability``.

    Attributes
    ----------
    report : StabilityReport
    data : dict
        ``report.to_dict()`` with the scenario name, the rigid-body note when
        (8) fails on the free pendulum, and ``rho_lifted`` per row when asked.
    lifted : ndarray or None
        Worst spectral radius of the exact per-revolution map, per (speed, order).
    convergence : ScenarioConvergence or None
        Per initial speed, whether the learner converges within the scenario's run
        (:func:`run_prediction`); None for kinds it does not cover.
    """

    report: StabilityReport
    data: dict
    lifted: np.ndarray | None = None
    convergence: ScenarioConvergence | None = None


def lifted_rho(design, report: StabilityReport) -> np.ndarray:
    """Worst spectral radius of the per-revolution map over the report's plants, per point."""
    rows = [revolution_map(design, p, speeds_rps=report.speeds_rps, revolutions=2).rho
            for p in report.plants]
    worst = np.max(rows, axis=0)
    return np.repeat(worst[:, None], len(report.condition_15[0].orders), axis=1)


def run_prediction(config: Config, design, *, speeds_rps) -> ScenarioConvergence | None:
    """Whether the configured learner converges within the scenario's run, per initial speed.

    The nominal actuator model (``[plant]``) on the scenario's load (the free
    pendulum, or the dynamometer's constant speed), the scenario's reference
    and its revolutions (``max_revolutions`` for ``variable-speed``), the
    amplitude over the last 4 of them (:func:`~hdtorque.analysis.run_convergence.
    scenario_convergence`); None for kinds other than IMC and the Fourier forms.
    """
    name = design.name
    if name not in registry.imc_loop_kinds() or (name in registry.learning_kinds()
                                                  and name not in FOURIER_KINDS):
        return None
    sc = config.scenario
    revs = sc.max_revolutions if sc.name == "variable-speed" else sc.revolutions
    load = "clamped" if sc.name == "constant-speed" else "pendulum"
    actuator = build_actuator(config)
    return scenario_convergence(design, actuator.params, build_reference(config),
                                speeds_rps=speeds_rps, revolutions=int(revs), load=load,
                                window=min(4, int(revs)), q0=actuator.q0)


def scenario_stability(config: Config, *, speeds_rps, vary: dict | None = None,
                       lifted: bool = False) -> ScenarioStability:
    """The configured controller on the scenario's linearized actuator, or on a plant set.

    Parameters
    ----------
    config : Config
    speeds_rps : array_like
        Increasing speed grid, rev/s.
    vary : dict, optional
        ActuatorParams ranges ``{field: (lo, hi, n)}`` around ``config.plant``
        (see :func:`~hdtorque.analysis.loop_models.plant_cases`); default the
        scenario's actuator alone.
    lifted : bool
        Also the exact per-revolution map (Fourier forms).
    """
    design = build_design(config)
    actuator = build_actuator(config)
    plants = vary or scenario_plant(config, actuator)
    report = stability_report(design, plants, speeds_rps=speeds_rps, actuator=actuator)
    data = report.to_dict()
    data["scenario"] = config.scenario.name
    note = rigid_body_note(actuator)
    if note and not report.worst_8.holds:
        data["note"] = note
    rho = None
    if lifted and design.name in FOURIER_KINDS:
        rho = lifted_rho(design, report)
        for row, x in zip(data["condition_15"], rho.ravel(), strict=True):
            row["rho_lifted"] = float(x)
    conv = run_prediction(config, design, speeds_rps=report.speeds_rps)
    if conv is not None:
        data["run_convergence"] = conv.to_dict()
    return ScenarioStability(report, data, rho, conv)
