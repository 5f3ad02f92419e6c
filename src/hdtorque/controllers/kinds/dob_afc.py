"""``dob-afc``: Lu and Lin's DOB-based adaptive feedforward cancellation (ref. [5])."""

from __future__ import annotations

import dataclasses

from ..params import NonNegative, param
from ..stages import Stages
from .base import ControllerKind, FourierParams
from .dob_rlc import learner_program

__all__ = ["KIND", "AfcParams", "program"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class AfcParams(FourierParams):
    """Adaptation gain of the continuously adapted weights."""

    afc_gain: float = param(40.0, "1/s", "adaptation gain of the cos/sin weights",
                            NonNegative(), kind="dob-afc")


def program(design):
    """cos/sin weights of ``orders`` adapted every sample from d_hat."""
    return learner_program(design, orders=design.orders, gain=design.settings.afc_gain)


KIND = ControllerKind(
    name="dob-afc", summary="Lu and Lin's DOB-based adaptive feedforward cancellation "
                            "(ref. [5]): cos/sin weights adapted continuously from the DOB output",
    params=AfcParams, stages=Stages(learns_from="d_hat", store="fourier", continuous=True),
    program=program, orders=lambda s: s.orders)
