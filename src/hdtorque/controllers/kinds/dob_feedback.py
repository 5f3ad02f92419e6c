"""``dob-feedback``: a classical DOB inside the real-time loop (refs. [6-9])."""

from __future__ import annotations

import dataclasses

from ..params import BelowNyquist, param
from ..stages import Stages
from .base import ControllerKind, DobParams
from .dob_rlc import learner_program

__all__ = ["KIND", "DobFeedbackParams", "program"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class DobFeedbackParams(DobParams):
    """The feedback DOB's own filter."""

    dob_feedback_cutoff_hz: float = param(180.0, "Hz", "cutoff of the feedback DOB's Butterworth "
                                          "Q (default: the paper's Q_do)", BelowNyquist(),
                                          kind="dob-feedback")


def program(design):
    """IMC with u = (u_fb - Q P_n^-1 y + Q u) / ... : the DOB closes the loop."""
    return learner_program(design)


KIND = ControllerKind(
    name="dob-feedback", summary="a classical DOB in the real-time loop (refs. [6-9])",
    params=DobFeedbackParams,
    stages=Stages(dob="in-loop", learns_from="none", store="none"), program=program,
    dob_cutoff_hz=lambda s: s.dob_feedback_cutoff_hz)
