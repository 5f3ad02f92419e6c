"""Every controller's parameters in one flat record: the ``[controller]`` section.

:class:`ControllerSettings` is generated as the union of the parameter
records of the registered kinds (:mod:`hdtorque.controllers.registry`): each
field is declared once, in the kind module it belongs to (its doc names the
kind), and validated by :func:`hdtorque.controllers.params.validate`. One
configuration file therefore describes every controller of the paper and its
baselines side by side, and every parameter is a ``--set controller.X`` key.
"""

from __future__ import annotations

import dataclasses

from .._fields import Documented
from . import registry
from .params import OneOf, param, validate

__all__ = ["ControllerSettings", "CONTROLLER_NAMES"]

#: Names of the built-in controller kinds (CLI choices), from the registry.
CONTROLLER_NAMES = registry.names()


def _union_fields() -> list:
    fields: dict = {}
    for name in registry.names():
        for f in dataclasses.fields(registry.kind(name).params):
            if f.name in fields and fields[f.name] is not f:
                raise TypeError(f"controller parameter {f.name!r} is declared by two kinds; "
                                "declare it once in a shared record (kinds/base.py)")
            fields.setdefault(f.name, f)
    out = [("name", str, param("dob-rlc", "-", "controller: " + ", ".join(registry.names()),
                               OneOf(registry.names, "controller.name")))]
    for f in fields.values():
        new = dataclasses.field(default=f.default, metadata=f.metadata)
        out.append((f.name, f.type, new))
    return out


_DOC = """Parameters of IMC, DOB-RLC (both forms) and the baselines (SI units).

    The union of the registered kinds' parameter records; each controller
    reads the fields its kind declares (the field's doc names the kind).

    Examples
    --------
    >>> ControllerSettings(q_do_cutoff_hz=6000.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: q_do_cutoff_hz must be below the Nyquist frequency ...
    """

ControllerSettings = dataclasses.make_dataclass(
    "ControllerSettings", _union_fields(), bases=(Documented,), frozen=True, kw_only=True,
    namespace={"__post_init__": validate, "__doc__": _DOC})
ControllerSettings.__module__ = __name__
