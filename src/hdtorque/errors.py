"""Exception and warning classes of hdtorque.

Every error subclasses both :class:`HdtorqueError` and the matching built-in,
so ``except ValueError`` keeps working for users who do not know hdtorque.
"""

__all__ = [
    "HdtorqueError",
    "ParameterError",
    "DesignError",
    "ConfigError",
    "DataError",
    "SimulationDiverged",
    "SimulationTimeout",
    "NumericalWarning",
    "StabilityWarning",
    "LearningWarning",
]


class HdtorqueError(Exception):
    """Base class of every error raised by hdtorque."""


class ParameterError(HdtorqueError, ValueError):
    """A parameter breaks its rule (range, type, finiteness)."""


class DesignError(HdtorqueError, ValueError):
    """A design cannot be built (improper, non-invertible, unstable...)."""


class ConfigError(HdtorqueError, ValueError):
    """A configuration file or ``--set`` override is invalid."""


class DataError(HdtorqueError, ValueError):
    """Measured data (CSV, FRF, time series) cannot be used."""


class SimulationDiverged(HdtorqueError, RuntimeError):
    """A simulation's states left every physical bound."""


class SimulationTimeout(HdtorqueError, TimeoutError):
    """A simulation ran longer than the wall-clock time it was given."""


class NumericalWarning(UserWarning):
    """A computation lost accuracy but could continue."""


class StabilityWarning(UserWarning):
    """A robust stability condition of the paper fails for the given case."""


class LearningWarning(UserWarning):
    """A learned order is left out (or slowed) because its update would not contract."""
