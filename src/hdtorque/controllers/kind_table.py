"""The table of registered controller kinds, the one storage the registry fills.

:mod:`hdtorque.controllers.registry` imports every kind module and puts its
:class:`~hdtorque.controllers.kinds.base.ControllerKind` here; the program
builder (:func:`hdtorque.controllers.program.build_program`) reads a kind's
stage flags and index from here. Keeping the table in a module of its own
lets the kinds build programs without the program builder importing the
kinds back.
"""

from __future__ import annotations

from ..errors import ParameterError

__all__ = ["KINDS", "lookup", "position"]

#: Registered kinds by name, in registration order (filled by the registry).
KINDS: dict = {}


def lookup(name: str):
    """The registered kind called ``name``."""
    try:
        return KINDS[name]
    except KeyError:
        raise ParameterError(f"controller.name must be one of {', '.join(KINDS)}, "
                             f"got {name!r}") from None


def position(name: str) -> int:
    """Position of ``name`` among the registered kinds (the program's ``I_KIND``)."""
    return tuple(KINDS).index(lookup(name).name)
