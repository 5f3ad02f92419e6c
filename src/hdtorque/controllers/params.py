"""Declarative parameters: a field carries its unit, source and constraints; one engine checks.

A controller kind declares its parameters as fields made with :func:`param`;
the record's ``__post_init__`` is :func:`validate`, which applies every
field's constraints in field order (scikit-learn's parameter constraints).
Each rule is written once, here; messages follow ``errors.py``:
"name must be <rule>, got <value>".
"""

from __future__ import annotations

import dataclasses

from .._validate import below_nyquist, in_range, nonnegative, positive
from ..errors import ParameterError

__all__ = ["param", "validate", "Positive", "NonNegative", "Interval", "Integer", "OneOf",
           "BelowNyquist", "Orders", "Above", "IfGiven", "Flag", "constraint_text"]


def param(default, unit: str, doc: str, *constraints, source: str = "", kind: str = ""):
    """A dataclass field whose metadata holds unit, doc, source, kind and constraints.

    Parameters
    ----------
    default
        Default value.
    unit : str
        SI unit ("-" if dimensionless).
    doc : str
        Meaning; the configuration shows it beside the value.
    *constraints
        Rules applied in order by :func:`validate`.
    source : str
        Where the default comes from (paper equation, tuning note).
    kind : str
        Controller kinds the parameter belongs to (filled in by the registry).
    """
    text = f"{kind}: {doc}" if kind else doc
    if source:
        text = f"{text} ({source})"
    return dataclasses.field(default=default, metadata={
        "unit": unit, "doc": text, "source": source, "kind": kind,
        "constraints": tuple(constraints)})


def validate(record) -> None:
    """Apply every field's constraints to ``record`` (a frozen dataclass), normalizing values."""
    for f in dataclasses.fields(record):
        value = getattr(record, f.name)
        for rule in f.metadata.get("constraints", ()):
            value = rule(f.name, value, f.metadata.get("unit", ""), record)
        object.__setattr__(record, f.name, value)


def constraint_text(field) -> str:
    """The constraints of a field as text (for documentation)."""
    return ", ".join(str(c) for c in field.metadata.get("constraints", ()))


def _unit(unit):
    return "" if unit in ("", "-") else unit


@dataclasses.dataclass(frozen=True)
class Positive:
    """Finite and > 0."""

    def __call__(self, name, value, unit, record):
        return positive(name, value, _unit(unit))

    def __str__(self):
        return "> 0"


@dataclasses.dataclass(frozen=True)
class NonNegative:
    """Finite and >= 0."""

    def __call__(self, name, value, unit, record):
        return nonnegative(name, value, _unit(unit))

    def __str__(self):
        return ">= 0"


@dataclasses.dataclass(frozen=True)
class Interval:
    """In [lo, hi] (either end open)."""

    lo: float
    hi: float
    lo_open: bool = False
    hi_open: bool = False

    def __call__(self, name, value, unit, record):
        return in_range(name, value, self.lo, self.hi, "", lo_open=self.lo_open,
                        hi_open=self.hi_open)

    def __str__(self):
        return (f"in {'(' if self.lo_open else '['}{self.lo:g}, {self.hi:g}"
                f"{')' if self.hi_open else ']'}")


@dataclasses.dataclass(frozen=True)
class Integer:
    """An integer in [lo, hi]; ``hi`` may be the name of an integer field minus ``hi_minus``."""

    lo: int
    hi: int | str
    hi_minus: int = 0

    def __call__(self, name, value, unit, record):
        hi = self.hi if isinstance(self.hi, int) else getattr(record, self.hi) - self.hi_minus
        if isinstance(value, bool) or not float(value).is_integer():
            raise ParameterError(f"{name} must be an integer, got {value!r}")
        if not self.lo <= value <= hi:
            raise ParameterError(f"{name} must be in [{self.lo}, {hi}], got {value!r}")
        return value

    def __str__(self):
        hi = self.hi if isinstance(self.hi, int) else f"{self.hi} - {self.hi_minus}"
        return f"integer in [{self.lo}, {hi}]"


@dataclasses.dataclass(frozen=True)
class Flag:
    """True or False (not a number that looks like one)."""

    def __call__(self, name, value, unit, record):
        if not isinstance(value, bool):
            raise ParameterError(f"{name} must be true or false, got {value!r}")
        return value

    def __str__(self):
        return "true or false"


@dataclasses.dataclass(frozen=True)
class OneOf:
    """One of ``choices`` (a tuple, or a callable returning one: a registry that may grow)."""

    choices: object
    label: str = ""

    def __call__(self, name, value, unit, record):
        choices = self.choices() if callable(self.choices) else self.choices
        if value not in choices:
            raise ParameterError(f"{self.label or name} must be one of {', '.join(choices)}, "
                                 f"got {value!r}")
        return value

    def __str__(self):
        choices = self.choices() if callable(self.choices) else self.choices
        return "one of " + ", ".join(choices)


@dataclasses.dataclass(frozen=True)
class BelowNyquist:
    """A frequency ``scale x value`` (Hz) below the Nyquist frequency of the record's ``dt``."""

    scale: float = 1.0
    label: str = ""

    def __call__(self, name, value, unit, record):
        below_nyquist(self.label or name, value * self.scale, record.dt)
        return value

    def __str__(self):
        return "below the Nyquist frequency 1/(2 dt)"


@dataclasses.dataclass(frozen=True)
class Orders:
    """A non-empty list of positive orders (cycles per revolution), stored as a tuple."""

    def __call__(self, name, value, unit, record):
        if not isinstance(value, tuple | list) or len(value) == 0:
            raise ParameterError(f"{name} must be a non-empty list of orders, got {value!r}")
        return tuple(positive(name, x, unit) for x in value)

    def __str__(self):
        return "non-empty list of orders > 0"


@dataclasses.dataclass(frozen=True)
class Above:
    """Greater than the record's field ``other``."""

    other: str

    def __call__(self, name, value, unit, record):
        lo = getattr(record, self.other)
        if not value > lo:
            raise ParameterError(f"{name} must be > {self.other} = {lo} {unit}, got {value}")
        return value

    def __str__(self):
        return f"> {self.other}"



@dataclasses.dataclass(frozen=True)
class IfGiven:
    """``rule`` unless the value is None (an optional parameter)."""

    rule: object

    def __call__(self, name, value, unit, record):
        return value if value is None else self.rule(name, value, unit, record)

    def __str__(self):
        return f"None or {self.rule}"
