"""hdtorque: torque control of harmonic-drive actuators.

IMC feedback (section 2.2 of the paper) plus DOB-based repetitive learning of
the torque ripple (section 3), with the analysis, simulation and
identification tools to design and check them.
"""

from ._gc import collections_paused as _collections_paused

with _collections_paused():  # no collection while numpy, numba and scipy load
    from . import (
        _numba_cache,  # noqa: F401  (first: drops a stale kernel cache on import)
        paper,
    )
    from ._deprecated import install as _install_deprecated
    from .controllers import Controller, ImcParams, design_imc
    from .errors import (
        ConfigError,
        DataError,
        DesignError,
        HdtorqueError,
        LearningWarning,
        NumericalWarning,
        ParameterError,
        SimulationDiverged,
        StabilityWarning,
    )
    from .lti import DiscreteFilter, DiscreteLTI, discretize
    from .plant import Harmonic, LinearPlant
    from .sim import Reference, SimulationResult, simulate

_install_deprecated()

__version__ = "0.1.0"

__all__ = [
    "paper", "Controller", "ImcParams", "design_imc", "DiscreteFilter", "DiscreteLTI",
    "discretize", "Harmonic", "LinearPlant", "Reference", "SimulationResult", "simulate",
    "HdtorqueError", "ParameterError", "DesignError", "ConfigError", "DataError",
    "SimulationDiverged", "NumericalWarning", "StabilityWarning",
    "LearningWarning",
]
