"""Size limits of a simulation, checked before any array is allocated.

A run simulates about :func:`buffer_samples` samples; more than
:data:`MAX_SAMPLES` is refused with a one-line
:class:`~hdtorque.errors.ParameterError` (instead of a run of hours or a
``MemoryError``), and a recorded trace (:data:`~hdtorque.sim.layout.N_CH`
float64 channels per sample) of more than :data:`MAX_TRACE_SAMPLES`
likewise. Without a trace the memory of a run does not grow with its length.
"""

from __future__ import annotations

import math

from ..errors import ParameterError
from .layout import N_CH

__all__ = ["MAX_SAMPLES", "MAX_TRACE_SAMPLES", "buffer_samples", "check_samples", "step_bound"]

#: Most samples one simulation runs (about two minutes of the compiled loop).
MAX_SAMPLES = 250_000_000
#: Longest recorded trace, samples (N_CH float64 channels each, 2 GB).
MAX_TRACE_SAMPLES = 25_000_000
_MARGIN = 1.3  # the speed may drop during the run
_STALL_MARGIN = 20  # a pendulum may nearly stall before its revolutions are done


def buffer_samples(revolutions: float, speed_rad_s: float, dt: float) -> float:
    """Samples of ``revolutions`` (plus the first partial one) at about ``speed_rad_s`` (a
    float: it may be astronomically large, it is checked before it is used)."""
    x = _MARGIN * (revolutions + 2) * 2 * math.pi / abs(speed_rad_s) / dt
    return math.ceil(x) + 64 if math.isfinite(x) else x


def step_bound(revolutions: float, speed_rad_s: float, dt: float) -> int:
    """The compiled loop's hard stop for ``revolutions`` started at about ``speed_rad_s``:
    20 times their samples at that speed (a run that stalls ends there, not never)."""
    x = _STALL_MARGIN * (revolutions + 1) * 2 * math.pi / abs(speed_rad_s) / dt
    return int(min(math.ceil(x) + 10, 2**62))


def check_samples(n: float, what: str, *, trace: bool = False) -> int:
    """Refuse a run of more than :data:`MAX_SAMPLES` samples (a trace: :data:`MAX_TRACE_SAMPLES`).

    Parameters
    ----------
    n : float
        Samples needed.
    what : str
        What asks for them, for the message (e.g. ``"scenario.revolutions = 1e9"``).
    trace : bool
        The samples are recorded (every channel of every sample kept).

    Returns
    -------
    int
        ``n`` as an int.

    Examples
    --------
    >>> check_samples(1000, "a test")
    1000
    >>> check_samples(1e12, "scenario.revolutions = 1e9")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: scenario.revolutions = 1e9 needs 1e+12 samples, ...
    """
    limit = MAX_TRACE_SAMPLES if trace else MAX_SAMPLES
    if not n <= limit:
        if trace:
            gb = limit * N_CH * 8 / 1e9
            tail = f"a recorded trace of {limit:.3g} ({gb:.0f} GB of signals); record none"
        else:
            tail = f"{limit:.3g} for one run"
        raise ParameterError(f"{what} needs {n:.3g} samples, more than the limit of {tail}; "
                             "simulate fewer revolutions, at a higher speed or with a longer dt")
    return int(n)
