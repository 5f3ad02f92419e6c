"""Deprecated import paths, served from the package's face so no module imports upward.

``hdtorque.sim.scenarios`` moved to the application layer,
:mod:`hdtorque.app.scenario`. ``from hdtorque.sim.scenarios import
run_scenario`` (and ``ScenarioRun``, ``build_actuator``, ``build_reference``,
``learned_weights``) keeps working with a :class:`DeprecationWarning`: the
old module is an alias, installed when :mod:`hdtorque` is imported, whose
names are looked up in the application layer only when used.
"""

from __future__ import annotations

import sys
import types
import warnings

__all__ = ["MOVED", "install"]

#: Old module -> (new module, names still served from it).
MOVED = {"hdtorque.sim.scenarios": ("hdtorque.app.scenario",
                                    ("ScenarioRun", "build_actuator", "build_reference",
                                     "learned_weights", "run_scenario"))}


class _Alias(types.ModuleType):
    """A moved module: each of its names warns and is taken from the new module."""

    def __init__(self, old: str, new: str, names: tuple):
        super().__init__(old, f"Deprecated: moved to {new}.")
        self._new, self._names = new, names

    def __getattr__(self, name: str):
        if name.startswith("__") or name not in self._names:
            raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")
        warnings.warn(f"{self.__name__}.{name} moved to {self._new}.{name}",
                      DeprecationWarning, stacklevel=2)
        import importlib

        return getattr(importlib.import_module(self._new), name)


def install() -> None:
    """Put every moved module's alias in ``sys.modules``."""
    for old, (new, names) in MOVED.items():
        sys.modules.setdefault(old, _Alias(old, new, names))
