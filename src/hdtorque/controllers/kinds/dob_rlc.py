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

    A store kept per direction of rotation, updated per revolution from d_hat
    (dob-rlc-memory's table, dob-rlc-pc's weights), carries the reversal model of
    its orders (:mod:`..reversal_model`; a table's: the kinematic error's orders), on
    the actuator model the design assumes; a design on the caller's own P_n without an
    actuator model keeps the mirror (nothing describes its kinematic-error path).
    rlc-error keeps the mirror: learning from the tracking error through its lead
    at a gain below 1 its table is not the cancellation value the model predicts
    (0.63 Nm rms left at 11.4 rev/s); predicted, its first reversal measured 0.77x
    -> 0.90x at 11.4 rev/s and 0.88x -> 1.05x at 8 rev/s (60 revolutions of warm-up).
    """
    s = design.settings
    reals = [design.imc.k, design.imc.model, design.dob.q_do, design.dob.q_do_pinv]
    st = lookup(design.name).stages
    modelled = design.actuator is not None or not design.nominal_given
    if st.per_direction and not st.continuous and st.learns_from == "d_hat" and modelled:
        orders = kw.get("orders", ())
        if st.store == "table":
            orders = range(1, min(TABLE_ORDERS, kw["n_grid"] // 2 - 1) + 1)
        kw["reversal"] = reversal_model(tuple(orders), s.dt, actuator=design.actuator)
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
