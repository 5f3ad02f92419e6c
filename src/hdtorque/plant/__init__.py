"""Plant models: linear (nominal) plants and the physical actuator."""

from .linear import Harmonic, LinearPlant

__all__ = ["Harmonic", "LinearPlant"]
