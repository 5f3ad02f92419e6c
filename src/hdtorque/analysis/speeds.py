"""Speed grids of the stability evaluations and the revolutions a reduction takes."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError

__all__ = ["MAX_SPEED_POINTS", "speed_grid", "check_speeds", "revolutions_for_reduction"]

#: Largest speed grid a stability evaluation accepts.
MAX_SPEED_POINTS = 100_000


def speed_grid(lo_rps: float, hi_rps: float, step_rps: float | None = None) -> np.ndarray:
    """Motor speeds lo, lo + step, ..., hi (rev/s); ``lo == hi`` gives one speed.

    Raises
    ------
    ParameterError
        A reversed (hi < lo) or empty range, a step <= 0, a speed <= 0.

    Examples
    --------
    >>> speed_grid(10, 12, 1).tolist()
    [10.0, 11.0, 12.0]
    >>> speed_grid(5, 5).tolist()
    [5.0]
    >>> speed_grid(12, 10, 1)
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: speed range is reversed: hi 10 rev/s < lo 12 rev/s
    """
    lo = _finite_speed("lo", lo_rps)
    hi = _finite_speed("hi", hi_rps)
    if lo <= 0:
        raise ParameterError(f"speed range lo must be > 0 rev/s, got {lo_rps!r}")
    if hi < lo:
        raise ParameterError(f"speed range is reversed: hi {hi_rps!r} rev/s < lo {lo_rps!r} rev/s")
    if hi == lo:
        return np.array([lo])
    if step_rps is None:
        raise ParameterError("a speed range with hi > lo needs a step, got none")
    step = _finite_speed("step", step_rps)
    if step <= 0:
        raise ParameterError(f"speed range step must be > 0 rev/s, got {step_rps!r}")
    n = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if n > MAX_SPEED_POINTS:
        raise ParameterError(f"speed range {lo:g}:{hi:g}:{step:g} rev/s has {n} points, "
                             f"more than {MAX_SPEED_POINTS}; use a larger step")
    v = lo + step * np.arange(n)
    if v[-1] < hi - 1e-9 * step:
        v = np.append(v, hi)
    return v


def _finite_speed(name, value):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"speed range {name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ParameterError(f"speed range {name} must be finite, got {value!r}")
    return v


def check_speeds(speeds_rps) -> np.ndarray:
    """``speeds_rps`` as a non-empty, finite, positive, strictly increasing array, rev/s.

    Raises
    ------
    ParameterError
        Otherwise, naming the rule and the values.
    """
    v = np.atleast_1d(np.asarray(speeds_rps, float))
    if v.ndim != 1 or v.size == 0:
        raise ParameterError("speeds_rps must be a non-empty 1-d list of speeds, got "
                             f"{np.asarray(speeds_rps).tolist()!r}")
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise ParameterError(f"speeds_rps must be finite and > 0 rev/s, got {v.tolist()!r}")
    if v.size > 1 and np.any(np.diff(v) <= 0):
        raise ParameterError("speeds_rps must increase strictly (a reversed range?), got "
                             f"{v[:6].tolist()!r}{' ...' if v.size > 6 else ''}")
    return v


def revolutions_for_reduction(rho, db: float = 20.0):
    """Revolutions for the learned error to shrink by ``db`` dB: ceil(log(10^(-db/20))/log(rho)).

    None where rho >= 1 (no convergence); 1 where rho = 0.

    Examples
    --------
    >>> revolutions_for_reduction(0.5), revolutions_for_reduction(1.2)
    (4, None)
    """
    rho = float(rho)
    if not rho < 1.0:
        return None
    if rho <= 0.0:
        return 1
    return int(math.ceil(math.log(10.0 ** (-db / 20.0)) / math.log(rho) - 1e-12))
