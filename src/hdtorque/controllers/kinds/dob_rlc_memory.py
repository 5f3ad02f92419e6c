"""``dob-rlc-memory``: the paper's learning law in memory form (eqs. (5)-(6))."""

from __future__ import annotations

import dataclasses

from ..params import Interval, NonNegative, param
from ..stages import Stages
from .base import ControllerKind, TableParams, alpha_kernel, alpha_of_order
from .dob_rlc import learner_program

__all__ = ["KIND", "MemoryParams", "program"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class MemoryParams(TableParams):
    """The table learner's alpha low-pass along the stored cycle."""

    memory_alpha: float = param(0.0, "-", "alpha's [a, 1-2a, a] smoothing along the cycle, a in "
                                "[0, 0.25] (0: none)", Interval(0.0, 0.25),
                                kind="dob-rlc-memory")
    memory_alpha_order: float = param(8.0, "cycles/rev", "cutoff of alpha, 1/(1+(m/m_c)^4) over "
                                      "order m (0: no cutoff; with memory_alpha = 0 that is "
                                      "alpha = 1)", NonNegative(), kind="dob-rlc-memory")


def program(design):
    """A table of ``memory_cells`` updated once per revolution from d_hat, gain 1."""
    s = design.settings
    return learner_program(design, n_grid=s.memory_cells, gain=1.0,
                           alpha_kernel=alpha_kernel(s.memory_cells, s.memory_alpha,
                                                     s.memory_alpha_order))


def _alpha(s, m):
    return alpha_of_order(m, s.memory_cells, s.memory_alpha, s.memory_alpha_order)


KIND = ControllerKind(
    name="dob-rlc-memory", summary="the same learning law in memory form, eqs. (5)-(6)",
    params=MemoryParams, stages=Stages(learns_from="d_hat", store="table"), program=program,
    alpha_response=_alpha)
