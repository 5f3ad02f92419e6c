"""``rlc-error``: conventional repetitive control from the tracking error (refs. [18, 20-24])."""

from __future__ import annotations

import dataclasses

from ..params import Integer, NonNegative, Positive, param
from ..stages import Stages
from .base import ControllerKind, TableParams, alpha_kernel, alpha_of_order
from .dob_rlc import learner_program

__all__ = ["KIND", "RlcErrorParams", "program"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class RlcErrorParams(TableParams):
    """Gain, phase lead and low-pass of the error-based repetitive controller."""

    rlc_gain: float = param(0.1, "-", "learning gain on the tracking error (tuned for 11.4 rps: "
                            "rho = 0.76 at order 2)", Positive(), kind="rlc-error")
    rlc_lead_cells: int = param(2, "cells", "phase lead along the rotation, memory cells",
                                Integer(0, "memory_cells", 1), kind="rlc-error")
    rlc_alpha_order: float = param(4.0, "cycles/rev", "cutoff of its alpha low-pass (as "
                                   "memory_alpha_order)", NonNegative(), kind="rlc-error")


def program(design):
    """A table updated once per revolution from r - y with gain and lead."""
    s = design.settings
    return learner_program(design, n_grid=s.memory_cells, gain=s.rlc_gain,
                           lead_cells=s.rlc_lead_cells,
                           alpha_kernel=alpha_kernel(s.memory_cells, 0.0, s.rlc_alpha_order))


def _alpha(s, m):
    return alpha_of_order(m, s.memory_cells, 0.0, s.rlc_alpha_order)


KIND = ControllerKind(
    name="rlc-error", summary="conventional repetitive control learning from the tracking "
                              "error with a gain and a phase lead (refs. [18, 20-24])",
    params=RlcErrorParams, stages=Stages(learns_from="error", store="table"), program=program,
    alpha_response=_alpha)
