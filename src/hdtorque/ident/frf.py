"""Frequency-response estimates of the plant P(s) = y(s)/u(s) of eq. (1) from sampled data.

Two estimators, both returning an :class:`FrfData`:

* :func:`estimate_frf_h1`: the H1 estimator ``H = S_uy / S_uu`` with Welch
  averaging (scipy's ``csd``/``welch``) and the magnitude-squared coherence,
  for any broadband input (chirp, noise, multisine).
* :func:`estimate_frf_periodic`: for a periodic input (a multisine), the
  per-line ratio of the period-averaged spectra, after dropping transient
  periods; leakage-free, with the period-to-period scatter as the noise
  estimate.

Both can remove the D/A converter's zero-order hold from the estimate
(``hold="zoh"``), so that what remains is the continuous plant P(jw) that a
rational fit in s describes.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.signal

from .._validate import positive
from ..errors import DataError, ParameterError

__all__ = ["TimeData", "FrfData", "HOLDS", "estimate_frf_h1", "estimate_frf_periodic",
           "hold_response"]

#: Accepted values of ``hold``.
HOLDS = ("zoh", "none")


def _as_1d(name: str, values, dtype=float) -> np.ndarray:
    arr = np.asarray(values, dtype)
    if arr.ndim != 1:
        raise DataError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.isfinite(arr))[0])
        raise DataError(f"{name} must be finite, got {arr[bad].item()!r} at index {bad}")
    arr = np.array(arr)  # own copy
    arr.setflags(write=False)
    return arr


@dataclasses.dataclass(frozen=True, eq=False)
class TimeData:
    """Uniformly sampled input/output record of one experiment.

    Attributes
    ----------
    t : ndarray
        Sample times, s (uniform spacing ``dt``).
    u : ndarray
        Command (plant input of eq. (1)), Nm.
    y : ndarray
        Measured output torque, Nm.
    dt : float
        Sample period, s.
    """

    t: np.ndarray
    u: np.ndarray
    y: np.ndarray
    dt: float

    def __post_init__(self):
        for name in ("t", "u", "y"):
            object.__setattr__(self, name, _as_1d(name, getattr(self, name)))
        if not self.t.size == self.u.size == self.y.size:
            raise DataError(f"t, u and y must have the same length, got {self.t.size}, "
                            f"{self.u.size} and {self.y.size}")
        if self.t.size < 2:
            raise DataError(f"time data must have at least 2 samples, got {self.t.size}")
        try:
            dt = positive("dt", self.dt, "s")
        except ParameterError as exc:
            raise DataError(str(exc)) from None
        object.__setattr__(self, "dt", dt)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {"dt": self.dt, "t": self.t.tolist(), "u": self.u.tolist(), "y": self.y.tolist()}


@dataclasses.dataclass(frozen=True, eq=False)
class FrfData:
    """A frequency response on a grid of frequencies.

    Attributes
    ----------
    freq_hz : ndarray
        Frequencies, Hz (>= 0, strictly increasing).
    response : ndarray of complex
        y/u at each frequency (Nm/Nm for eq. (1)).
    coherence : ndarray or None
        Magnitude-squared coherence in [0, 1], if estimated from time data.
    std : ndarray or None
        Standard deviation of ``response`` (of its complex error), if known;
        the fit's default weighting uses it.
    method : str
        How the data were obtained: ``"h1"``, ``"periodic"``, ``"given"``.
    n_averages : int
        Segments (H1) or periods (periodic) averaged; 0 for given data.

    Examples
    --------
    >>> from hdtorque.ident import FrfData
    >>> FrfData([1.0, 1.0], [1.0, 1.0])
    Traceback (most recent call last):
    ...
    hdtorque.errors.DataError: freq_hz must be strictly increasing, got 1.0 after 1.0 at index 1
    """

    freq_hz: np.ndarray
    response: np.ndarray
    coherence: np.ndarray | None = None
    std: np.ndarray | None = None
    method: str = "given"
    n_averages: int = 0

    def __post_init__(self):
        f = _as_1d("freq_hz", self.freq_hz)
        h = _as_1d("response", self.response, complex)
        if f.size != h.size:
            raise DataError(f"freq_hz and response must have the same length, got {f.size} "
                            f"and {h.size}")
        if f.size == 0:
            raise DataError("frequency response data must have at least one point, got none")
        if f[0] < 0:
            raise DataError(f"freq_hz must be >= 0 Hz, got {f[0].item()!r} at index 0")
        steps = np.diff(f)
        if np.any(steps <= 0):
            i = int(np.flatnonzero(steps <= 0)[0]) + 1
            raise DataError(f"freq_hz must be strictly increasing, got {f[i].item()!r} after "
                            f"{f[i - 1].item()!r} at index {i}")
        object.__setattr__(self, "freq_hz", f)
        object.__setattr__(self, "response", h)
        for name in ("coherence", "std"):
            v = getattr(self, name)
            if v is not None:
                v = _as_1d(name, v)
                if v.size != f.size:
                    raise DataError(f"{name} must have one value per frequency ({f.size}), "
                                    f"got {v.size}")
                if np.any(v < 0):
                    raise DataError(f"{name} must be >= 0, got {v[v < 0][0].item()!r}")
                object.__setattr__(self, name, v)

    @property
    def omega(self) -> np.ndarray:
        """Angular frequencies, rad/s."""
        return 2 * np.pi * self.freq_hz

    def __len__(self) -> int:
        return self.freq_hz.size

    def select(self, f_lo_hz: float | None = None, f_hi_hz: float | None = None) -> FrfData:
        """The points with ``f_lo_hz <= freq_hz <= f_hi_hz`` (either bound optional), Hz."""
        keep = np.ones(self.freq_hz.size, bool)
        if f_lo_hz is not None:
            keep &= self.freq_hz >= f_lo_hz
        if f_hi_hz is not None:
            keep &= self.freq_hz <= f_hi_hz
        if not np.any(keep):
            raise DataError(f"no frequency point in [{f_lo_hz}, {f_hi_hz}] Hz; the data span "
                            f"{self.freq_hz[0]:g}..{self.freq_hz[-1]:g} Hz")
        return dataclasses.replace(
            self, freq_hz=self.freq_hz[keep], response=self.response[keep],
            coherence=None if self.coherence is None else self.coherence[keep],
            std=None if self.std is None else self.std[keep])

    def to_dict(self) -> dict:
        """Plain-JSON form (the response as real and imaginary parts)."""
        return {"method": self.method, "n_averages": self.n_averages,
                "freq_hz": self.freq_hz.tolist(), "re": self.response.real.tolist(),
                "im": self.response.imag.tolist(),
                "coherence": None if self.coherence is None else self.coherence.tolist(),
                "std": None if self.std is None else self.std.tolist()}


def hold_response(freq_hz, dt: float) -> np.ndarray:
    """Frequency response of a zero-order hold of period ``dt`` over ``dt``.

    ``exp(-j w dt/2) sin(w dt/2)/(w dt/2)``: the half-sample delay and the
    droop that a D/A converter adds between a sampled command and the
    continuous plant.

    Parameters
    ----------
    freq_hz : array_like
        Frequencies, Hz.
    dt : float
        Sample period, s.

    Examples
    --------
    >>> from hdtorque.ident import hold_response
    >>> complex(hold_response([0.0], 1e-4)[0])
    (1+0j)
    """
    f = np.asarray(freq_hz, float)
    return np.exp(-1j * np.pi * f * dt) * np.sinc(f * dt)


def _hold(name: str) -> str:
    if name not in HOLDS:
        raise ParameterError(f"hold must be one of {', '.join(HOLDS)}, got {name!r}")
    return name


def _signals(u, y, dt):
    u = _as_1d("u", u)
    y = _as_1d("y", y)
    if u.size != y.size:
        raise DataError(f"u and y must have the same length, got {u.size} and {y.size}")
    return u, y, positive("dt", dt, "s")


def estimate_frf_h1(u, y, *, dt: float, nperseg: int | None = None,
                    noverlap: int | None = None, window: str = "hann",
                    hold: str = "zoh") -> FrfData:
    """H1 estimate ``S_uy/S_uu`` with Welch averaging, and the coherence.

    Parameters
    ----------
    u, y : array_like
        Input (command, Nm) and output (measured torque, Nm), sampled at ``dt``.
    dt : float
        Sample period, s.
    nperseg : int, optional
        Samples per Welch segment (the resolution is ``1/(nperseg dt)`` Hz);
        default the largest power of two giving at least 8 half-overlapping
        segments.
    noverlap : int, optional
        Overlap of segments, samples; default ``nperseg // 2``.
    window : str
        Window of each segment (scipy's ``get_window`` names).
    hold : {"zoh", "none"}
        ``"zoh"`` divides out the D/A's zero-order hold
        (:func:`hold_response`), estimating the continuous plant.

    Returns
    -------
    FrfData
        At the positive DFT lines of a segment (the DC line, removed by
        detrending, is left out), with ``coherence`` and ``std``.

    Notes
    -----
    ``H1 = S_uy / S_uu`` is unbiased by output noise. Its standard deviation
    is estimated as ``|H| sqrt((1 - g) / (2 n g))`` with ``g`` the coherence
    and ``n`` the number of segments (Bendat & Piersol, eq. 9.90).

    References
    ----------
    J. S. Bendat, A. G. Piersol, *Random Data*, 4th ed., Wiley, 2010, ch. 9.

    Examples
    --------
    >>> import numpy as np
    >>> from hdtorque.ident import estimate_frf_h1
    >>> u = np.random.default_rng(0).standard_normal(8192)
    >>> frf = estimate_frf_h1(u, 0.5 * u, dt=1e-3, hold="none")
    >>> bool(np.allclose(frf.response, 0.5) and np.allclose(frf.coherence, 1.0))
    True
    """
    u, y, dt = _signals(u, y, dt)
    hold = _hold(hold)
    if nperseg is None:
        nperseg = 1 << max(4, int(np.floor(np.log2(2 * u.size / 9))))
    if isinstance(nperseg, bool) or int(nperseg) != nperseg or not 16 <= nperseg <= u.size:
        raise DataError(f"nperseg must be an integer in [16, {u.size}] (the record length), "
                        f"got {nperseg!r}")
    nperseg = int(nperseg)
    if noverlap is None:
        noverlap = nperseg // 2
    if isinstance(noverlap, bool) or int(noverlap) != noverlap or not 0 <= noverlap < nperseg:
        raise ParameterError(f"noverlap must be an integer in [0, {nperseg}), got {noverlap!r}")
    kw = {"fs": 1.0 / dt, "window": window, "nperseg": nperseg, "noverlap": int(noverlap)}
    f, s_uu = scipy.signal.welch(u, **kw)
    _, s_yy = scipy.signal.welch(y, **kw)
    _, s_uy = scipy.signal.csd(u, y, **kw)
    keep = (f > 0) & (s_uu > 1e-14 * np.max(s_uu, initial=0.0))
    if not np.any(keep):
        raise DataError("u carries no power: the input is constant or zero")
    f, s_uu, s_yy, s_uy = f[keep], s_uu[keep], s_yy[keep], s_uy[keep]
    h = s_uy / s_uu
    with np.errstate(invalid="ignore", divide="ignore"):
        coh = np.where(s_yy > 0, np.abs(s_uy) ** 2 / (s_uu * s_yy), 0.0)
    coh = np.clip(coh, 0.0, 1.0)
    n_seg = 1 + (u.size - nperseg) // (nperseg - int(noverlap))
    g = np.clip(coh, 1e-12, 1.0)
    std = np.abs(h) * np.sqrt((1.0 - g) / (2.0 * n_seg * g))
    if hold == "zoh":
        zoh = hold_response(f, dt)
        h = h / zoh
        std = std / np.abs(zoh)
    return FrfData(f, h, coherence=coh, std=std, method="h1", n_averages=n_seg)


def estimate_frf_periodic(u, y, *, dt: float, period_samples: int, lines=None,
                          drop_periods: int = 1, hold: str = "zoh") -> FrfData:
    """Per-line estimate for a periodic input: period-averaged spectra, transient dropped.

    Parameters
    ----------
    u, y : array_like
        Input (Nm) and output (Nm), whole periods of ``period_samples``
        samples (a trailing partial period is ignored).
    dt : float
        Sample period, s.
    period_samples : int
        Samples per period N.
    lines : array_like of int, optional
        Indices of the excited lines on the period's DFT grid (an
        :class:`~hdtorque.ident.Excitation`'s ``lines``); by default the
        lines where the averaged input spectrum exceeds 1e-6 of its peak.
    drop_periods : int
        Leading periods discarded as the transient (>= 0).
    hold : {"zoh", "none"}
        ``"zoh"`` divides out the D/A's zero-order hold.

    Returns
    -------
    FrfData
        ``response = mean_p Y_p / mean_p U_p`` per line; ``std`` from the
        scatter of the per-period ratios (needs >= 2 kept periods, else
        ``None``); ``coherence = |sum U_p* Y_p|^2 / (sum |U_p|^2 sum |Y_p|^2)``.

    Examples
    --------
    >>> import numpy as np
    >>> from hdtorque.ident import MultisineParams, estimate_frf_periodic, multisine
    >>> ex = multisine(MultisineParams(f_lo_hz=10.0, f_hi_hz=100.0, dt=1e-3,
    ...                                period_samples=1000, periods=3))
    >>> frf = estimate_frf_periodic(ex.u, 2.0 * ex.u, dt=ex.dt, period_samples=1000,
    ...                             lines=ex.lines, hold="none")
    >>> frf.freq_hz[:3].tolist(), bool(np.allclose(frf.response, 2.0))
    ([10.0, 11.0, 12.0], True)
    """
    u, y, dt = _signals(u, y, dt)
    hold = _hold(hold)
    n = period_samples
    if isinstance(n, bool) or int(n) != n or n < 16:
        raise ParameterError(f"period_samples must be an integer >= 16, got {n!r}")
    n = int(n)
    if isinstance(drop_periods, bool) or int(drop_periods) != drop_periods or drop_periods < 0:
        raise ParameterError(f"drop_periods must be an integer >= 0, got {drop_periods!r}")
    total = u.size // n
    kept = total - int(drop_periods)
    if kept < 1:
        raise DataError(f"need more than drop_periods = {drop_periods} whole periods of "
                        f"{n} samples, got {u.size} samples ({total} periods)")
    seg = slice(int(drop_periods) * n, total * n)
    uu = np.fft.rfft(u[seg].reshape(kept, n), axis=1)
    yy = np.fft.rfft(y[seg].reshape(kept, n), axis=1)
    u_mean = uu.mean(axis=0)
    if lines is None:
        mag = np.abs(u_mean)
        mag[0] = 0.0
        lines = np.flatnonzero(mag > 1e-6 * np.max(mag))
        if lines.size == 0:
            raise DataError("u carries no power: the input is constant or zero")
    else:
        lines = np.asarray(lines)
        if (lines.ndim != 1 or lines.size == 0 or not np.issubdtype(lines.dtype, np.integer)
                or np.any(lines < 1) or np.any(lines > n // 2) or np.any(np.diff(lines) <= 0)):
            raise ParameterError(f"lines must be increasing integers in [1, {n // 2}], "
                                 f"got {lines!r}")
        if np.any(np.abs(u_mean[lines]) == 0):
            raise DataError("u carries no power on some of the given lines")
    uu, yy, u_mean = uu[:, lines], yy[:, lines], u_mean[lines]
    f = lines / (n * dt)
    h = yy.mean(axis=0) / u_mean
    std = None
    if kept >= 2:
        std = np.std(yy / uu, axis=0, ddof=1) / np.sqrt(kept)
    with np.errstate(invalid="ignore", divide="ignore"):
        den = np.sum(np.abs(uu) ** 2, axis=0) * np.sum(np.abs(yy) ** 2, axis=0)
        coh = np.where(den > 0, np.abs(np.sum(np.conj(uu) * yy, axis=0)) ** 2 / den, 0.0)
    coh = np.clip(coh, 0.0, 1.0)
    if hold == "zoh":
        zoh = hold_response(f, dt)
        h = h / zoh
        if std is not None:
            std = std / np.abs(zoh)
    return FrfData(f, h, coherence=coh, std=std, method="periodic", n_averages=kept)
