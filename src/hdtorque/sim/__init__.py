"""Compiled closed-loop core, scenarios and results."""

from .reference import Reference
from .result import SimulationResult
from .run import simulate

__all__ = ["Reference", "SimulationResult", "simulate"]
