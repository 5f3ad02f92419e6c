"""Deprecated: the scenarios moved to the application layer, :mod:`hdtorque.app.scenario`.

``from hdtorque.sim.scenarios import run_scenario`` (and ``ScenarioRun``,
``build_actuator``, ``build_reference``, ``learned_weights``) keeps working
with a :class:`DeprecationWarning`; the names are looked up in the
application layer (which sits above the simulator) only when used. Remove
this module, and its import running back up, once no user needs the old path.
"""

from __future__ import annotations

import warnings

__all__: list[str] = []
#: Names still served from :mod:`hdtorque.app.scenario`, each with a DeprecationWarning.
MOVED = ("ScenarioRun", "build_actuator", "build_reference", "learned_weights", "run_scenario")


def __getattr__(name: str):
    if name not in MOVED:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    warnings.warn(f"hdtorque.sim.scenarios.{name} moved to hdtorque.app.scenario.{name}",
                  DeprecationWarning, stacklevel=2)
    from ..app import scenario  # the one import from sim up to the application layer

    return getattr(scenario, name)
