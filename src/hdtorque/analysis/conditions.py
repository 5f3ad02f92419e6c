"""Conditions (8), (9) and (15) of the paper (one module each), gathered.

:mod:`hdtorque.analysis.condition_8`, :mod:`~hdtorque.analysis.condition_9`
and :mod:`~hdtorque.analysis.condition_15` hold the conditions, and
:mod:`hdtorque.analysis.speeds` the speed grids; this module only hands their
names on.
"""

from .condition_8 import Condition8Result, condition_8
from .condition_9 import Condition9Result, condition_9
from .condition_15 import Condition15Result, condition_15, convergence_limit_rps
from .speeds import revolutions_for_reduction, speed_grid

__all__ = ["Condition8Result", "Condition9Result", "Condition15Result", "condition_8",
           "condition_9", "condition_15", "speed_grid", "revolutions_for_reduction",
           "convergence_limit_rps"]
