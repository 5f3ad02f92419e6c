"""The registry of controller kinds: every list of kinds in hdtorque is derived from it.

Adding a controller is one module in :mod:`hdtorque.controllers.kinds`
defining a :class:`~hdtorque.controllers.kinds.base.ControllerKind` plus one
line in :data:`_BUILTIN`. The CLI choices, the demo's list, the stability
gates and the configuration's ``[controller]`` section all follow.

Examples
--------
>>> names()[:2]
('imc', 'dob-rlc')
>>> select(learns_from="d_hat", store="table")
('dob-rlc-memory',)
"""

from __future__ import annotations

import contextlib
import dataclasses

from .kind_table import KINDS, lookup, position
from .kinds import dob_afc, dob_feedback, dob_rlc, dob_rlc_memory, dob_rlc_pc, imc, rlc_error
from .kinds.base import ControllerKind

__all__ = ["names", "kind", "index", "select", "register", "registered", "learning_kinds",
           "fourier_learners", "table_learners", "dhat_revolution_fourier", "dhat_table",
           "imc_loop_kinds"]

_BUILTIN = (
    imc.KIND,
    dob_rlc.KIND,
    dob_rlc_memory.KIND,
    rlc_error.KIND,
    dob_feedback.KIND,
    dob_afc.KIND,
    dob_rlc_pc.KIND,
)

_KINDS = KINDS
_KINDS.update({k.name: k for k in _BUILTIN})


def names() -> tuple:
    """Names of every registered kind, in registration order."""
    return tuple(_KINDS)


def kind(name: str) -> ControllerKind:
    """The registered kind called ``name``."""
    return lookup(name)


def index(name: str) -> int:
    """Position of ``name`` in the registry (the program's ``I_KIND``)."""
    return position(name)


def select(**stages) -> tuple:
    """Names of the kinds whose :class:`~.stages.Stages` have these attribute values."""
    return tuple(n for n, k in _KINDS.items()
                 if all(getattr(k.stages, a) == v for a, v in stages.items()))


def register(new: ControllerKind) -> None:
    """Add a kind (its parameters must be fields of :class:`~.settings.ControllerSettings`)."""
    if new.name in _KINDS:
        raise ValueError(f"controller kind {new.name!r} is already registered")
    # the [controller] section is the union of the built-in kinds' parameters
    known = {f.name for k in _BUILTIN for f in dataclasses.fields(k.params)}
    missing = [f.name for f in dataclasses.fields(new.params) if f.name not in known]
    if missing:
        raise ValueError(f"kind {new.name!r} has parameters outside [controller]: {missing}")
    _KINDS[new.name] = new


@contextlib.contextmanager
def registered(new: ControllerKind):
    """Register ``new`` for the duration of a ``with`` block (tests, experiments)."""
    register(new)
    try:
        yield new
    finally:
        del _KINDS[new.name]


def learning_kinds() -> tuple:
    """Kinds that learn a feedforward."""
    return tuple(n for n, k in _KINDS.items() if k.stages.learns)


def fourier_learners() -> tuple:
    """Kinds storing cos/sin weights of learned orders."""
    return select(store="fourier")


def table_learners() -> tuple:
    """Kinds storing a table over the motor angle."""
    return select(store="table")


def dhat_revolution_fourier() -> tuple:
    """Fourier learners from d_hat updated per revolution: conditions (15) and the lifted map."""
    return select(learns_from="d_hat", store="fourier", continuous=False)


def dhat_table() -> tuple:
    """Table learners from d_hat: condition (9)."""
    return select(learns_from="d_hat", store="table")


def imc_loop_kinds() -> tuple:
    """Kinds whose real-time loop is IMC alone (condition (8) applies)."""
    return tuple(n for n, k in _KINDS.items() if k.stages.dob != "in-loop")
