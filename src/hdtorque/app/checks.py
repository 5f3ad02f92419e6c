"""The warnings of ``hdtorque simulate``: stability conditions failing at the scenario's speeds."""

from __future__ import annotations

from ..analysis.stability import condition_warnings
from ..config import Config
from ..controllers import registry
from ..errors import HdtorqueError
from .preflight import scenario_speeds
from .scenario import Scenario, build_scenario, scenario_speed_rps

__all__ = ["CHECKED_KINDS", "scenario_speeds", "scenario_warnings"]

#: Controllers whose real-time loop is IMC: conditions (8), (9) and (15) describe them.
CHECKED_KINDS = registry.imc_loop_kinds()


def scenario_warnings(scenario: Scenario | Config) -> list[str]:
    """Warnings for ``hdtorque simulate``: failing conditions at the scenario's speeds.

    Condition (15) (Fourier forms) at :func:`scenario_speeds`, condition (9)
    likewise for the memory form, both on the scenario's linearized actuator
    (:func:`~hdtorque.app.scenario.scenario_plant`); condition (8) on the
    dynamometer-driven (clamped) plant of ``constant-speed`` and ``speed-steps`` only (on the free
    pendulum it always fails through the load's rigid-body motion, which the
    scenarios' gravity-compensating reference handles, see
    :func:`~hdtorque.analysis.stability.rigid_body_note`).

    Parameters
    ----------
    scenario : Scenario or Config
        A built scenario (its design and plant are used, nothing is designed
        again), or a configuration, built here.

    Returns
    -------
    list of str
        Empty when every checked condition holds, for ``dob-feedback`` (its DOB
        is inside the real-time loop, which the conditions do not describe) and
        for a scenario that never turns. When the conditions cannot be
        evaluated, one message saying so and why.

    Raises
    ------
    HdtorqueError
        From building a scenario out of a ``Config`` (a design that fails).

    Examples
    --------
    >>> from hdtorque.config import load_config
    >>> scenario_warnings(load_config())
    []
    >>> scenario_warnings(load_config(overrides=["scenario.initial_speed_rps=50",
    ...                                          "scenario.name=constant-speed"]))
    ['condition (15) fails for order 2 at 50 rps: rho = 1.36 >= 1, the order-2 learning diverges']
    """
    config = scenario.config if isinstance(scenario, Scenario) else scenario
    if config.controller.name not in CHECKED_KINDS or scenario_speed_rps(config) <= 0:
        return []
    if not isinstance(scenario, Scenario):
        scenario = build_scenario(config)
    try:
        return condition_warnings(scenario.design, scenario.plant,
                                  speeds_rps=scenario_speeds(config),
                                  check_8=config.scenario.name in ("constant-speed",
                                                                   "speed-steps"))
    except HdtorqueError as exc:
        return [f"stability conditions not checked: {exc}"]
