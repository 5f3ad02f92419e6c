"""hdtorque: torque control of harmonic-drive actuators.

IMC feedback (section 2.2 of the paper) plus DOB-based repetitive learning of
the torque ripple (section 3), with the analysis, simulation and
identification tools to design and check them.

``import hdtorque`` itself loads no numerics: each name below (and each subpackage,
``hdtorque.plant``) is imported on first use (PEP 562), so that the command line can
set the process up (one BLAS thread, :func:`hdtorque.cli.main`) before numpy loads.
The numba kernels' cache guard runs when a kernel package (``lti``, ``controllers``,
``plant``, ``sim``) is first imported (:mod:`hdtorque._numba_cache`).
"""

import importlib
import importlib.util

from ._deprecated import install as _install_deprecated
from ._gc import collections_paused as _collections_paused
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

#: Public name -> the subpackage it comes from (``paper`` is a module of its own).
_LAZY = {"paper": ".paper",
         **dict.fromkeys(("Controller", "ImcParams", "design_imc"), ".controllers"),
         **dict.fromkeys(("DiscreteFilter", "DiscreteLTI", "discretize"), ".lti"),
         **dict.fromkeys(("Harmonic", "LinearPlant"), ".plant"),
         **dict.fromkeys(("Reference", "SimulationResult", "simulate"), ".sim")}

_install_deprecated()

__version__ = "0.1.0"

__all__ = [
    "paper", "Controller", "ImcParams", "design_imc", "DiscreteFilter", "DiscreteLTI",
    "discretize", "Harmonic", "LinearPlant", "Reference", "SimulationResult", "simulate",
    "HdtorqueError", "ParameterError", "DesignError", "ConfigError", "DataError",
    "SimulationDiverged", "NumericalWarning", "StabilityWarning",
    "LearningWarning",
]


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        if name.startswith("__") or importlib.util.find_spec(f"{__name__}.{name}") is None:
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
        module = f".{name}"  # a subpackage or module: hdtorque.plant, hdtorque.analysis
    with _collections_paused():  # no collection while numpy, numba and scipy load
        mod = importlib.import_module(module, __name__)
    value = mod if module == f".{name}" else getattr(mod, name)
    globals()[name] = value  # later look-ups are plain attribute reads
    return value


def __dir__() -> list:
    return sorted(set(globals()) | set(__all__))
