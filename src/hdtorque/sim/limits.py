"""Size limits of a simulation, checked before any array is allocated.

The compiled core records :data:`~hdtorque.sim.layout.N_CH` float64 channels
per sample into a buffer sized for the worst case of the stop rule
(:func:`buffer_samples`); a run that would need more than
:data:`MAX_SAMPLES` samples is refused with a one-line
:class:`~hdtorque.errors.ParameterError` instead of a ``MemoryError``.
"""

from __future__ import annotations

import math

from ..errors import ParameterError
from .layout import N_CH

__all__ = ["MAX_SAMPLES", "buffer_samples", "check_samples"]

#: Largest recording buffer of one simulation, samples (N_CH float64 channels each, 2 GB).
MAX_SAMPLES = 25_000_000
_MARGIN = 20  # the buffer holds 20x the revolutions at the initial speed (speed may drop)


def buffer_samples(revolutions: float, speed_rad_s: float, dt: float) -> float:
    """Samples the core reserves for ``revolutions`` starting at ``speed_rad_s`` (a float:
    it may be astronomically large, it is checked before it is used)."""
    x = _MARGIN * (revolutions + 1) * 2 * math.pi / abs(speed_rad_s) / dt
    return math.ceil(x) + 10 if math.isfinite(x) else x


def check_samples(n: float, what: str) -> int:
    """Refuse a recording buffer of more than :data:`MAX_SAMPLES` samples.

    Parameters
    ----------
    n : float
        Samples needed.
    what : str
        What asks for them, for the message (e.g. ``"scenario.revolutions = 1e9"``).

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
    if not n <= MAX_SAMPLES:
        gb = MAX_SAMPLES * N_CH * 8 / 1e9
        raise ParameterError(f"{what} needs {n:.3g} samples, more than the limit of "
                             f"{MAX_SAMPLES:.3g} ({gb:.0f} GB of signals); simulate fewer "
                             f"revolutions, at a higher speed or with a longer dt")
    return int(n)
