"""A dynamometer that holds the output at a sequence of speeds (the ``speed-steps`` scenario).

Step 0 holds the first speed from the start; every later step ramps the
output from the previous speed to its own over ``ramp_s``, then holds it.
Each step lasts ``revolutions`` motor revolutions, counted from the start of
its ramp, so a run of n steps is n x ``revolutions`` revolutions.

The ramp is linear in speed (a constant acceleration); ``smooth=True`` makes
the acceleration a raised cosine instead (zero at both ends, twice the mean
in the middle: an S-curve of the same duration and the same revolutions), as
a dynamometer with a bounded jerk, whose speed follows its set-point through
its own speed loop and inertia (the configuration's default,
``scenario.step_ramp_shape = "s-curve"``).
A linear ramp's acceleration steps each hit the actuator like a torque step
of J_m x a (1.9 Nm for 30 -> 10 rps in 0.2 s) and ring its lightly damped
33 Hz mode, which the IMC loop leaves undamped, for about two revolutions
at 10 rps (IMC's order 2 in the first revolution after such a ramp: 2.25 Nm
against 1.29 Nm steady; with the S-curve 0.89 Nm).

The schedule is in samples (each ramp an integer number of samples long, its
acceleration constant within every sample), so the RK4 step of the physical
model integrates the imposed load motion exactly and the ramp turns exactly
its nominal revolutions.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._validate import finite, positive
from ..errors import ParameterError

__all__ = ["SpeedSteps", "StepSchedule"]


@dataclasses.dataclass(frozen=True)
class StepSchedule:
    """The sample schedule of :class:`SpeedSteps` at one sample period.

    Attributes
    ----------
    ramp_start, ramp_end, step_end : ndarray of int
        Per step, the first sample of its ramp, the first sample of its hold (equal to
        ``ramp_start`` for step 0, which has no ramp) and the first sample after it.
    segments : ndarray, shape (n, 3)
        ``(end sample, mean load acceleration rad/s^2, shape)`` in order: the kernel's
        table (a segment runs from the end of the one before to before its ``end``;
        shape 1 a raised cosine (``smooth`` ramps), 0 a constant; 0 after the last).
    """

    ramp_start: np.ndarray
    ramp_end: np.ndarray
    step_end: np.ndarray
    segments: np.ndarray

    def step_of(self, sample: int) -> int:
        """Index of the step that sample ``sample`` belongs to (the last one after the end)."""
        return int(min(np.searchsorted(self.step_end, sample, side="right"),
                       len(self.step_end) - 1))


@dataclasses.dataclass(frozen=True, kw_only=True)
class SpeedSteps:
    """Motor speeds the dynamometer imposes one after the other.

    Parameters
    ----------
    speeds_rps : tuple of float
        Motor speed of each step, rev/s, signed (all of one sign, none zero: the
        direction of rotation is the run's).
    revolutions : int
        Motor revolutions of each step, its ramp included (>= 1).
    ramp_s : float
        Duration of the ramp into each step after the first, s (> 0).
    smooth : bool
        S-curve ramps (raised-cosine acceleration) instead of linear ones.

    Examples
    --------
    >>> st = SpeedSteps(speeds_rps=(-10.0, -30.0), revolutions=20)
    >>> st.ramp_revolutions()
    (0.0, 4.0)
    >>> SpeedSteps(speeds_rps=(10.0, 30.0), revolutions=3)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: ramp_s = 0.2 s from 10 to 30 rps turns 4 revolutions, ...
    """

    speeds_rps: tuple
    revolutions: int
    ramp_s: float = 0.2
    smooth: bool = False

    def __post_init__(self):
        v = self.speeds_rps
        if not isinstance(v, tuple | list) or len(v) == 0:
            raise ParameterError(f"speeds_rps must be a non-empty list of speeds, got {v!r}")
        v = tuple(finite("speeds_rps", x, "rev/s") for x in v)
        if any(x == 0 for x in v) or not (all(x > 0 for x in v) or all(x < 0 for x in v)):
            raise ParameterError(f"speeds_rps must be non-zero and of one sign, got {list(v)}")
        object.__setattr__(self, "speeds_rps", v)
        n = self.revolutions
        if isinstance(n, bool) or not float(n).is_integer() or n < 1:
            raise ParameterError(f"revolutions must be an integer >= 1, got {n!r}")
        object.__setattr__(self, "revolutions", int(n))
        positive("ramp_s", self.ramp_s, "s")
        for i, r in enumerate(self.ramp_revolutions()):
            if r >= self.revolutions:
                raise ParameterError(
                    f"ramp_s = {self.ramp_s:g} s from {abs(v[i - 1]):g} to {abs(v[i]):g} rps "
                    f"turns {r:.4g} revolutions, not fewer than the step's {self.revolutions} "
                    f"revolutions (the ramp must leave time at the speed)")

    @property
    def total_revolutions(self) -> int:
        """Revolutions of the whole run."""
        return self.revolutions * len(self.speeds_rps)

    def ramp_revolutions(self) -> tuple:
        """Motor revolutions turned during each step's ramp (0 for the first step)."""
        v = [abs(x) for x in self.speeds_rps]
        pairs = zip(v[:-1], v[1:], strict=True)
        return (0.0,) + tuple(0.5 * (a + b) * self.ramp_s for a, b in pairs)

    def schedule(self, dt: float, gear_ratio: float) -> StepSchedule:
        """The schedule in samples of period ``dt`` for a gear ratio N (load = motor / N)."""
        dt = positive("dt", dt, "s")
        n = positive("gear_ratio", gear_ratio)
        v = np.asarray(self.speeds_rps, float)
        w = 2 * math.pi * v / n  # load speed, rad/s
        n_ramp = max(1, round(self.ramp_s / dt))
        starts, ends, stops, seg = [], [], [], []
        k = 0
        for i in range(len(v)):
            starts.append(k)
            revs = float(self.revolutions)
            if i > 0:
                k += n_ramp
                seg.append((k, (w[i] - w[i - 1]) / (n_ramp * dt), float(self.smooth)))
                revs -= 0.5 * (abs(v[i - 1]) + abs(v[i])) * n_ramp * dt
            ends.append(k)
            k += max(1, round(revs / abs(v[i]) / dt))
            seg.append((k, 0.0, 0.0))
            stops.append(k)
        return StepSchedule(np.asarray(starts), np.asarray(ends), np.asarray(stops),
                            np.asarray(seg, float).reshape(-1, 3))
