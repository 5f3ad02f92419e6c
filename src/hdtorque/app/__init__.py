"""The application layer: a :class:`~hdtorque.config.Config` in, runs, reports and checks out.

Everything below this package (designs, analysis, simulation, identification)
takes systems, plants and numbers; this is the one place that reads a
configuration and turns it into an actuator, a plant, a reference, a design
and a nominal model (:mod:`hdtorque.app.scenario`). The ``hdtorque`` command
only parses its arguments, calls this layer and prints.
"""

import importlib

#: Public name -> module of this package that defines it (imported on first use, so
#: that ``hdtorque --help`` and ``hdtorque config show`` do not load the simulator).
_WHERE = {
    "Scenario": "scenario", "ScenarioRun": "scenario", "build_actuator": "scenario",
    "build_design": "scenario", "build_reference": "scenario", "build_scenario": "scenario",
    "learned_weights": "scenario", "nominal_model": "scenario", "run_scenario": "scenario",
    "scenario_plant": "scenario", "scenario_warnings": "checks",
    "ScenarioStability": "stability", "scenario_stability": "stability",
    "DEFAULT_CONTROLLERS": "demo", "DemoResult": "demo", "run_demo": "demo",
    "IdentifyRun": "identify", "identify_file": "identify", "identify_simulated": "identify",
    "output_dir": "output", "to_json": "output",
    "robust_imc": "design", "clamped_actuator": "design",
}

__all__ = list(_WHERE)


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)


def __dir__():
    return sorted(set(globals()) | set(_WHERE))
