"""``dob-rlc``: the paper's DOB-based repetitive learning, Fourier form (eqs. (6), (12)-(17))."""

from __future__ import annotations

from ..kind_table import lookup
from ..program import Safety, build_program
from ..reversal_model import TABLE_ORDERS, reversal_model
from ..stages import Stages
from .base import ControllerKind, FourierParams

__all__ = ["KIND", "program", "learner_program"]


def learner_program(design, **kw):
    """IMC + DOB realizations with the learning bounds every learner shares.

    A store kept per direction of rotation and updated per revolution (a table,
    dob-rlc-pc's weights) carries the reversal model of its orders
    (:mod:`..reversal_model`: a table's the kinematic error's orders).
    """
    s = design.settings
    reals = [design.imc.k, design.imc.model, design.dob.q_do, design.dob.q_do_pinv]
    st = lookup(design.name).stages
    if st.per_direction and not st.continuous:
        orders = kw.get("orders", ())
        if st.store == "table":
            orders = range(1, min(TABLE_ORDERS, kw["n_grid"] // 2 - 1) + 1)
        kw["reversal"] = reversal_model(tuple(orders), s.dt)
    return build_program(design.name, reals, s.dt, bound=s.max_feedforward_nm, leak=s.leak,
                         safety=Safety.from_settings(s), **kw)


def program(design):
    """Weights of ``orders`` updated once per revolution from d_hat, gain 1 (eq. (14))."""
    return learner_program(design, orders=design.orders, gain_speeds=design.gain_speeds,
                           gain_re=design.gain.real, gain_im=design.gain.imag)


KIND = ControllerKind(
    name="dob-rlc", summary="the paper's DOB-based repetitive learning, Fourier form, "
                            "eqs. (6), (12)-(17)",
    params=FourierParams, stages=Stages(learns_from="d_hat", store="fourier"), program=program,
    orders=lambda s: s.orders)
