"""Plant models: linear (nominal) plants and the physical actuator."""

from .. import _numba_cache  # noqa: F401  (first: drops a stale kernel cache, see there)
from .linear import Harmonic, LinearPlant
from .physical import ActuatorParams, PhysicalActuator, series_stiffness

__all__ = ["Harmonic", "LinearPlant", "ActuatorParams", "PhysicalActuator", "series_stiffness"]
