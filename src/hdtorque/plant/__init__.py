"""Plant models: linear (nominal) plants and the physical actuator."""

from .linear import Harmonic, LinearPlant
from .physical import ActuatorParams, PhysicalActuator, series_stiffness

__all__ = ["Harmonic", "LinearPlant", "ActuatorParams", "PhysicalActuator", "series_stiffness"]
