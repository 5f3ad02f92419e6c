"""Documented dataclass fields: a default with its unit and meaning.

The configuration (``hdtorque config show``) and the error messages read the
unit and the text from the field's metadata, so each is written once.
"""

import dataclasses
import functools

__all__ = ["documented", "Documented"]


def documented(default, unit: str, doc: str):
    """A dataclass field with ``unit`` and ``doc`` in its metadata."""
    return dataclasses.field(default=default, metadata={"unit": unit, "doc": doc})


class Documented:
    """Mixin for dataclasses built from :func:`documented` fields."""

    @classmethod
    def unit(cls, name: str) -> str:
        """Unit of the field ``name`` ("" if it has none)."""
        return _units(cls)[name]


@functools.cache
def _units(cls) -> dict:
    """Field name -> unit of a dataclass (read once per class: validation calls it often)."""
    return {f.name: f.metadata.get("unit", "") for f in dataclasses.fields(cls)}
