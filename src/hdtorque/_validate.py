"""Boundary checks shared by the parameter classes (never used in hot loops)."""

import math

from .errors import ParameterError

__all__ = ["positive", "nonnegative", "finite", "in_range", "below_nyquist"]


def finite(name: str, value: float, unit: str = "") -> float:
    """Return ``float(value)`` or raise if it is not a finite number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a finite number{_u(unit)}, got {value!r}") from None
    if not math.isfinite(v):
        raise ParameterError(f"{name} must be a finite number{_u(unit)}, got {value!r}")
    return v


def positive(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` if it is finite and > 0."""
    v = finite(name, value, unit)
    if v <= 0:
        raise ParameterError(f"{name} must be > 0{_u(unit)}, got {value!r}")
    return v


def nonnegative(name: str, value: float, unit: str = "") -> float:
    """Return ``value`` if it is finite and >= 0."""
    v = finite(name, value, unit)
    if v < 0:
        raise ParameterError(f"{name} must be >= 0{_u(unit)}, got {value!r}")
    return v


def in_range(name: str, value: float, lo: float, hi: float, unit: str = "",
             *, lo_open: bool = False, hi_open: bool = False) -> float:
    """Return ``value`` if it lies in the interval given by ``lo``, ``hi``."""
    v = finite(name, value, unit)
    bad = (v < lo or (lo_open and v == lo)) or (v > hi or (hi_open and v == hi))
    if bad:
        lb = "(" if lo_open else "["
        rb = ")" if hi_open else "]"
        raise ParameterError(f"{name} must be in {lb}{lo:g}, {hi:g}{rb}{_u(unit)}, got {value!r}")
    return v


def below_nyquist(name: str, freq_hz: float, dt: float) -> float:
    """Return ``freq_hz`` if 0 < freq_hz < 1/(2 dt)."""
    f = positive(name, freq_hz, "Hz")
    nyq = 0.5 / dt
    if f >= nyq:
        raise ParameterError(
            f"{name} must be below the Nyquist frequency {nyq:g} Hz (dt = {dt:g} s), got {f:g} Hz")
    return f


def _u(unit: str) -> str:
    return f" {unit}" if unit and unit != "-" else ""  # ("-": dimensionless)
