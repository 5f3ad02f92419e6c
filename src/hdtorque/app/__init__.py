"""The application layer: a :class:`~hdtorque.config.Config` in, runs, reports and checks out.

Everything below this package (designs, analysis, simulation, identification)
takes systems, plants and numbers; this is the one place that reads a
configuration and turns it into an actuator, a plant, a reference, a design
and a nominal model (:mod:`hdtorque.app.scenario`). The ``hdtorque`` command
only parses its arguments, calls this layer and prints.
"""

from .checks import scenario_warnings
from .demo import DEFAULT_CONTROLLERS, DemoResult, run_demo
from .output import output_dir, to_json
from .scenario import (
    Scenario,
    ScenarioRun,
    build_actuator,
    build_design,
    build_reference,
    build_scenario,
    learned_weights,
    nominal_model,
    run_scenario,
    scenario_plant,
)
from .stability import ScenarioStability, scenario_stability

__all__ = [
    "Scenario", "ScenarioRun", "build_actuator", "build_design", "build_reference",
    "build_scenario", "learned_weights", "nominal_model", "run_scenario", "scenario_plant",
    "scenario_warnings", "ScenarioStability", "scenario_stability",
    "DEFAULT_CONTROLLERS", "DemoResult", "run_demo", "output_dir", "to_json",
]
