"""``imc``: IMC alone (section 2.2, Fig. 2, eqs. (3)-(4)); the baseline of every comparison."""

from __future__ import annotations

from ..program import Safety, build_program
from ..stages import Stages
from .base import ControllerKind, ImcLoopParams

__all__ = ["KIND", "program"]


def program(design):
    """K = Q_im P_n^-1 and the internal model P_n, nothing learned."""
    return build_program("imc", [design.imc.k, design.imc.model], design.dt,
                         safety=Safety.from_settings(design.settings))


KIND = ControllerKind(
    name="imc", summary="IMC alone (section 2.2)", params=ImcLoopParams,
    stages=Stages(dob="none", learns_from="none", store="none"), program=program)
