"""Compiled closed-loop core, scenarios and results."""

from .. import _numba_cache  # noqa: F401  (first: drops a stale kernel cache, see there)
from .reference import Reference
from .result import SimulationResult
from .run import simulate

__all__ = ["Reference", "SimulationResult", "simulate"]
