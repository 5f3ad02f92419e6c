"""Stability conditions, steady-state predictions, order spectra and metrics.

:mod:`.comparison` and :mod:`.steady_state` are imported when one of their names is
first used (PEP 562): ``hdtorque simulate``'s warnings need neither.
"""

from __future__ import annotations

import importlib

from ..controllers.loops import learning_gain, learning_gain_discrete, zpk_response
from .condition_8 import Condition8Result, condition_8
from .condition_9 import Condition9Result, condition_9
from .condition_15 import Condition15Result, condition_15, convergence_limit_rps
from .loop_models import PlantCase, linearized_plant, plant_cases
from .orders import (
    OrderSpectrum,
    RevolutionMetrics,
    mean_order_amplitude,
    order_amplitudes,
    order_spectrum,
    revolution_bounds,
    revolution_metrics,
    time_spectrum,
)
from .revolution_map import RevolutionMapResult, revolution_map
from .speeds import revolutions_for_reduction, speed_grid
from .stability import StabilityReport, condition_warnings, stability_report

#: Names served on first use -> the module of this package that defines them.
_LAZY = {**dict.fromkeys(("ComparisonRow", "compare_runs"), ".comparison"),
         **dict.fromkeys(("SteadyStateResult", "imc_steady_state", "learning_steady_state"),
                         ".steady_state")}

__all__ = [
    "ComparisonRow", "compare_runs",
    "Condition8Result", "Condition9Result", "Condition15Result", "condition_8", "condition_9",
    "condition_15", "convergence_limit_rps", "revolutions_for_reduction", "speed_grid",
    "PlantCase", "linearized_plant", "plant_cases",
    "learning_gain", "learning_gain_discrete", "zpk_response",
    "OrderSpectrum", "RevolutionMetrics", "mean_order_amplitude", "order_amplitudes",
    "order_spectrum", "revolution_bounds", "revolution_metrics", "time_spectrum",
    "RevolutionMapResult", "revolution_map",
    "StabilityReport", "condition_warnings", "stability_report",
    "SteadyStateResult", "imc_steady_state", "learning_steady_state",
]


def __getattr__(name: str):
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value  # later look-ups are plain attribute reads
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
