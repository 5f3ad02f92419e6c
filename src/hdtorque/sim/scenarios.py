"""Deprecated: the scenarios moved to the application layer, :mod:`hdtorque.app.scenario`.

``from hdtorque.sim.scenarios import run_scenario`` (and ``ScenarioRun``,
``build_actuator``, ``build_reference``, ``learned_weights``) keeps working
with a :class:`DeprecationWarning`. The simulator does not depend on the
application layer, which sits above it: the names are looked up only when
used.
"""

from __future__ import annotations

import importlib
import warnings

__all__ = ["ScenarioRun", "build_actuator", "build_reference", "learned_weights",
           "run_scenario"]


def __getattr__(name: str):
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    warnings.warn(f"hdtorque.sim.scenarios.{name} moved to hdtorque.app.scenario.{name}",
                  DeprecationWarning, stacklevel=2)
    return getattr(importlib.import_module("hdtorque.app.scenario"), name)
