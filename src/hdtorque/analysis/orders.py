"""Angle-domain metrics: per-revolution order amplitudes, order and time spectra.

The ripple is periodic in the motor angle, so its components are measured in
orders (cycles per motor revolution) by integrating over the angle, which
stays right when the speed changes within a revolution.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..errors import DataError

__all__ = ["RevolutionMetrics", "revolution_bounds", "revolution_metrics", "order_amplitudes",
           "OrderSpectrum", "order_spectrum", "time_spectrum", "mean_order_amplitude"]

TWO_PI = 2 * math.pi


@dataclasses.dataclass(frozen=True)
class RevolutionMetrics:
    """Metrics of one complete motor revolution.

    Attributes
    ----------
    index : int
        0 for the first complete revolution.
    start, stop : int
        Sample range [start, stop] of the revolution.
    mean_speed_rps : float
        Magnitude of the mean motor speed, rev/s.
    order_amplitude_nm : dict
        Order (int) -> Fourier amplitude of the error, Nm.
    rms_error_nm : float
        RMS tracking error over the revolution, Nm.
    """

    index: int
    start: int
    stop: int
    mean_speed_rps: float
    order_amplitude_nm: dict
    rms_error_nm: float

    def to_dict(self) -> dict:
        """JSON form with string keys for the orders."""
        return {"index": self.index, "mean_speed_rps": self.mean_speed_rps,
                "order_amplitude_nm": {str(k): v for k, v in self.order_amplitude_nm.items()},
                "rms_error_nm": self.rms_error_nm}


def revolution_bounds(q_m) -> list[tuple[int, int]]:
    """Sample ranges of the complete revolutions in ``q_m``.

    A revolution runs between two crossings of multiples of 2 pi; it is
    complete when it leaves through the boundary opposite to the one it
    entered by (so a reversal inside a revolution yields no revolution).
    """
    q = np.asarray(q_m, float)
    if q.size < 2:
        return []
    cell = np.floor(q / TWO_PI)
    idx = np.nonzero(np.diff(cell))[0] + 1
    bounds = []
    # the last boundary crossed: cell when moving up, cell + 1 when moving down
    boundaries = np.where(cell[idx] > cell[idx - 1], cell[idx], cell[idx] + 1)
    for i in range(len(idx) - 1):
        if boundaries[i] != boundaries[i + 1] and abs(cell[idx[i + 1]] - cell[idx[i]]) == 1:
            bounds.append((int(idx[i]), int(idx[i + 1])))
    return bounds


def order_amplitudes(q, x, orders) -> np.ndarray:
    """Fourier amplitudes of ``x`` at ``orders`` over one revolution of ``q`` (angle-integrated).

    ``a_m = (2/L) int x cos(m q) |dq|``, ``b_m`` likewise with sin, L the angle
    travelled; returns ``sqrt(a_m^2 + b_m^2)``.
    """
    q = np.asarray(q, float)
    x = np.asarray(x, float)
    dq = np.abs(np.diff(q))
    length = dq.sum()
    if length <= 0:
        raise DataError("the angle does not advance: no revolution to analyse")
    xm = 0.5 * (x[1:] + x[:-1])
    qm = 0.5 * (q[1:] + q[:-1])
    orders = np.asarray(orders, float)
    arg = orders[:, None] * qm[None, :]
    a = 2.0 / length * (xm * np.cos(arg) * dq).sum(axis=1)
    b = 2.0 / length * (xm * np.sin(arg) * dq).sum(axis=1)
    return np.hypot(a, b)


def revolution_metrics(t, q_m, e, orders=range(1, 7)) -> list[RevolutionMetrics]:
    """Per-revolution order amplitudes, mean speed and RMS error.

    Parameters
    ----------
    t, q_m, e : array_like
        Time (s), motor angle (rad) and tracking error (Nm) samples.
    orders : iterable of int
        Orders to report.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0, 1, 1e-4); q = -2 * np.pi * 10 * t
    >>> m = revolution_metrics(t, q, 0.5 * np.cos(2 * q))
    >>> len(m), round(m[0].order_amplitude_nm[2], 4), round(m[0].mean_speed_rps, 3)
    (9, 0.5, 10.0)
    """
    t = np.asarray(t, float)
    q = np.asarray(q_m, float)
    e = np.asarray(e, float)
    orders = list(orders)
    out = []
    for i, (a, b) in enumerate(revolution_bounds(q)):
        sl = slice(a, b + 1)
        amps = order_amplitudes(q[sl], e[sl], orders)
        duration = t[b] - t[a]
        speed = abs(q[b] - q[a]) / TWO_PI / duration if duration > 0 else 0.0
        out.append(RevolutionMetrics(i, a, b, float(speed),
                                     {int(m): float(v) for m, v in zip(orders, amps, strict=True)},
                                     float(np.sqrt(np.mean(e[sl] ** 2)))))
    return out


def mean_order_amplitude(metrics, order: int, first: int = 0, last: int | None = None) -> float:
    """Mean order-``order`` amplitude over revolutions ``first`` to ``last`` (inclusive), Nm."""
    sel = metrics[first: None if last is None else last + 1]
    if not sel:
        raise DataError(f"no complete revolution from index {first} on (only {len(metrics)})")
    return float(np.mean([m.order_amplitude_nm[order] for m in sel]))


@dataclasses.dataclass(frozen=True)
class OrderSpectrum:
    """Amplitude spectrum over orders (cycles per motor revolution) or Hz."""

    axis: np.ndarray
    amplitude: np.ndarray
    unit: str

    def at(self, x: float) -> float:
        """Amplitude at the bin nearest to ``x``."""
        return float(self.amplitude[np.argmin(np.abs(self.axis - x))])


def order_spectrum(q_m, x, *, points_per_rev: int = 256) -> OrderSpectrum:
    """Order spectrum of ``x`` resampled on a uniform motor-angle grid.

    The run must be monotonic in q_m (one direction); the analysis uses the
    whole revolutions it contains.
    """
    q = np.asarray(q_m, float)
    x = np.asarray(x, float)
    if q.size < 2 or np.any(np.diff(q) == 0) or not (np.all(np.diff(q) > 0)
                                                     or np.all(np.diff(q) < 0)):
        raise DataError("order_spectrum needs a strictly monotonic motor angle")
    sign = 1.0 if q[-1] > q[0] else -1.0
    qs = sign * q
    xs = x
    n_rev = int(math.floor((qs[-1] - qs[0]) / TWO_PI))
    if n_rev < 1:
        raise DataError("order_spectrum needs at least one complete revolution")
    grid = qs[0] + np.arange(n_rev * points_per_rev) * TWO_PI / points_per_rev
    xr = np.interp(grid, qs, xs)
    spec = np.abs(np.fft.rfft(xr)) * 2.0 / xr.size
    spec[0] /= 2
    orders = np.fft.rfftfreq(xr.size, d=1.0 / points_per_rev)
    return OrderSpectrum(orders, spec, "order")


def time_spectrum(t, x) -> OrderSpectrum:
    """One-sided amplitude spectrum of ``x`` over frequency, Hz (Fig. 7)."""
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    if t.size < 2:
        raise DataError("time_spectrum needs at least two samples")
    dt = t[1] - t[0]
    w = np.hanning(x.size)
    spec = np.abs(np.fft.rfft((x - x.mean()) * w)) * 2.0 / w.sum()
    return OrderSpectrum(np.fft.rfftfreq(x.size, dt), spec, "Hz")
