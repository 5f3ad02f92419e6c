"""Excitation signals for frequency-response experiments on the actuator.

Two signals, each described by a frozen parameter class in SI units and built
by a pure function that returns an :class:`Excitation` (the samples and the
frequency lines it excites):

* :func:`multisine`: a periodic sum of cosines on the lines of one period's
  DFT grid with Schroeder phases, scaled so that its peak equals the
  amplitude limit. Periodic, so leakage-free per-line FRF estimates follow
  from whole periods (:func:`hdtorque.ident.estimate_frf_periodic`).
* :func:`log_chirp`: a logarithmic (exponential) sine sweep with an amplitude
  limit, for the H1 estimator with Welch averaging
  (:func:`hdtorque.ident.estimate_frf_h1`).

The command ``u`` is the motor-torque command of eq. (1) of the paper, Nm,
held by the D/A converter for one sample period ``dt``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.signal

from .. import paper
from .._validate import below_nyquist, positive
from ..errors import ParameterError

__all__ = ["MultisineParams", "ChirpParams", "Excitation", "multisine", "log_chirp"]


def _int_at_least(name: str, value, lo: int) -> int:
    if isinstance(value, bool) or int(value) != value or value < lo:
        raise ParameterError(f"{name} must be an integer >= {lo}, got {value!r}")
    return int(value)


def _band(params) -> None:
    positive("dt", params.dt, "s")
    positive("f_lo_hz", params.f_lo_hz, "Hz")
    below_nyquist("f_hi_hz", params.f_hi_hz, params.dt)
    if params.f_hi_hz <= params.f_lo_hz:
        raise ParameterError(f"f_hi_hz must be > f_lo_hz = {params.f_lo_hz!r} Hz, "
                             f"got {params.f_hi_hz!r}")
    positive("amplitude", params.amplitude, "Nm")


@dataclasses.dataclass(frozen=True, kw_only=True)
class MultisineParams:
    """Periodic multisine with Schroeder phases.

    Parameters
    ----------
    f_lo_hz, f_hi_hz : float
        Excited band, Hz: every line ``k / (period_samples dt)`` inside
        ``[f_lo_hz, f_hi_hz]`` (0 < f_lo_hz < f_hi_hz < Nyquist).
    dt : float
        Sample period, s (default the paper's 0.1024 ms).
    period_samples : int
        Samples per period N (>= 16); the line spacing is ``1/(N dt)`` Hz.
    periods : int
        Number of periods generated (>= 2: the estimator drops the first as a
        transient).
    amplitude : float
        Peak limit, Nm: the signal is scaled so that ``max |u| == amplitude``.
    lines_per_decade : int, optional
        If given, excite only about this many log-spaced lines per decade
        (more power per line at low frequency); by default every line of the
        band.

    Examples
    --------
    >>> from hdtorque.ident import MultisineParams
    >>> MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, amplitude=0.0)
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: amplitude must be > 0 Nm, got 0.0
    """

    f_lo_hz: float
    f_hi_hz: float
    dt: float = paper.TS
    period_samples: int = 16384
    periods: int = 5
    amplitude: float = 1.0
    lines_per_decade: int | None = None

    def __post_init__(self):
        _band(self)
        _int_at_least("period_samples", self.period_samples, 16)
        _int_at_least("periods", self.periods, 2)
        if self.lines_per_decade is not None:
            _int_at_least("lines_per_decade", self.lines_per_decade, 1)
        if self.lines.size == 0:
            raise ParameterError(
                f"f_lo_hz..f_hi_hz must contain a line of the period's grid (spacing "
                f"{self.resolution_hz:g} Hz), got {self.f_lo_hz!r}..{self.f_hi_hz!r} Hz")

    @property
    def resolution_hz(self) -> float:
        """Line spacing 1/(N dt), Hz."""
        return 1.0 / (self.period_samples * self.dt)

    @property
    def lines(self) -> np.ndarray:
        """Indices k of the excited lines on the period's DFT grid (frequency k/(N dt))."""
        df = self.resolution_hz
        k_lo = max(1, math.ceil(self.f_lo_hz / df - 1e-9))
        k_hi = min(math.floor(self.f_hi_hz / df + 1e-9), (self.period_samples - 1) // 2)
        if k_hi < k_lo:
            return np.zeros(0, int)
        if self.lines_per_decade is None:
            return np.arange(k_lo, k_hi + 1)
        n = max(2, math.ceil(self.lines_per_decade * math.log10(k_hi / k_lo)) + 1)
        return np.unique(np.rint(np.geomspace(k_lo, k_hi, n)).astype(int))


@dataclasses.dataclass(frozen=True, kw_only=True)
class ChirpParams:
    """Logarithmic sine sweep from ``f_lo_hz`` to ``f_hi_hz``.

    Parameters
    ----------
    f_lo_hz, f_hi_hz : float
        Start and end frequency, Hz (0 < f_lo_hz < f_hi_hz < Nyquist).
    duration_s : float
        Sweep duration, s (at least 16 samples).
    dt : float
        Sample period, s.
    amplitude : float
        Peak limit, Nm: ``u = amplitude sin(phase(t))``.

    Examples
    --------
    >>> from hdtorque.ident import ChirpParams
    >>> ChirpParams(f_lo_hz=10.0, f_hi_hz=5.0, duration_s=1.0)
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: f_hi_hz must be > f_lo_hz = 10.0 Hz, got 5.0
    """

    f_lo_hz: float
    f_hi_hz: float
    duration_s: float
    dt: float = paper.TS
    amplitude: float = 1.0

    def __post_init__(self):
        _band(self)
        positive("duration_s", self.duration_s, "s")
        if self.duration_s < 16 * self.dt:
            raise ParameterError(f"duration_s must be >= 16 dt = {16 * self.dt:g} s, "
                                 f"got {self.duration_s!r}")


@dataclasses.dataclass(frozen=True, eq=False)
class Excitation:
    """An excitation signal and the lines it excites.

    Attributes
    ----------
    kind : str
        ``"multisine"`` or ``"log_chirp"``.
    t : ndarray
        Sample times, s.
    u : ndarray
        Command, Nm (``max |u| <= amplitude``).
    dt : float
        Sample period, s.
    freq_hz : ndarray
        Excited frequencies, Hz: the multisine's lines, or the record's DFT
        lines inside the chirp's band.
    amplitude : float
        Peak limit, Nm.
    lines : ndarray or None
        Multisine: indices of the excited lines on one period's DFT grid.
    period_samples : int or None
        Multisine: samples per period.
    periods : int
        Number of periods (1 for a chirp).
    """

    kind: str
    t: np.ndarray
    u: np.ndarray
    dt: float
    freq_hz: np.ndarray
    amplitude: float
    lines: np.ndarray | None = None
    period_samples: int | None = None
    periods: int = 1

    def __post_init__(self):
        for name in ("t", "u", "freq_hz", "lines"):
            arr = getattr(self, name)
            if arr is not None:
                arr = np.array(arr)
                arr.setflags(write=False)
                object.__setattr__(self, name, arr)

    @property
    def crest_factor(self) -> float:
        """Peak over RMS of ``u``."""
        return float(np.max(np.abs(self.u)) / np.sqrt(np.mean(self.u**2)))

    def to_dict(self) -> dict:
        """Plain-JSON summary (frequencies, not the samples)."""
        return {"kind": self.kind, "dt": self.dt, "samples": int(self.u.size),
                "amplitude": self.amplitude, "peak": float(np.max(np.abs(self.u))),
                "crest_factor": self.crest_factor, "periods": self.periods,
                "period_samples": self.period_samples, "freq_hz": self.freq_hz.tolist()}


def multisine(params: MultisineParams) -> Excitation:
    """Periodic multisine with Schroeder phases, peak-limited.

    Parameters
    ----------
    params : MultisineParams

    Returns
    -------
    Excitation
        ``periods`` identical periods of ``period_samples`` samples.

    Notes
    -----
    With K excited lines ``k_1 < ... < k_K`` the period is

    .. math:: u[n] = c \\sum_{i=1}^{K} \\cos(2 \\pi k_i n / N + \\phi_i),
              \\quad \\phi_i = -\\pi i (i - 1) / K,

    Schroeder's phases, which give a low crest factor for a flat amplitude
    spectrum; ``c`` scales the sampled peak to ``amplitude``.

    References
    ----------
    M. R. Schroeder, "Synthesis of low-peak-factor signals and binary
    sequences with low autocorrelation", IEEE Trans. Inf. Theory 16(1), 1970.

    Examples
    --------
    >>> from hdtorque.ident import MultisineParams, multisine
    >>> ex = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, amplitude=2.0))
    >>> float(abs(ex.u).max())
    2.0
    >>> ex.freq_hz.size, ex.periods
    (837, 5)
    """
    n = params.period_samples
    lines = params.lines
    k = lines.size
    i = np.arange(1, k + 1)
    phases = -np.pi * i * (i - 1) / k
    spectrum = np.zeros(n // 2 + 1, complex)
    spectrum[lines] = 0.5 * n * np.exp(1j * phases)
    one = np.fft.irfft(spectrum, n)
    one *= params.amplitude / np.max(np.abs(one))
    u = np.tile(one, params.periods)
    return Excitation(kind="multisine", t=np.arange(u.size) * params.dt, u=u, dt=params.dt,
                      freq_hz=lines * params.resolution_hz, amplitude=params.amplitude,
                      lines=lines, period_samples=n, periods=params.periods)


def log_chirp(params: ChirpParams) -> Excitation:
    """Logarithmic sine sweep (scipy's ``chirp(method="logarithmic")``), peak-limited.

    Parameters
    ----------
    params : ChirpParams

    Returns
    -------
    Excitation
        ``u = amplitude sin(phase(t))`` starting at 0; ``freq_hz`` are the
        record's DFT lines inside the band.

    Examples
    --------
    >>> from hdtorque.ident import ChirpParams, log_chirp
    >>> ex = log_chirp(ChirpParams(f_lo_hz=1.0, f_hi_hz=500.0, duration_s=2.0, amplitude=3.0))
    >>> bool(abs(ex.u).max() <= 3.0), float(ex.u[0])
    (True, 0.0)
    """
    n = int(round(params.duration_s / params.dt))
    t = np.arange(n) * params.dt
    u = params.amplitude * scipy.signal.chirp(t, params.f_lo_hz, params.duration_s,
                                              params.f_hi_hz, method="logarithmic", phi=-90.0)
    u[0] = 0.0  # sin(0), exactly
    df = 1.0 / (n * params.dt)
    freq = np.arange(1, n // 2 + 1) * df
    freq = freq[(freq >= params.f_lo_hz) & (freq <= params.f_hi_hz)]
    return Excitation(kind="log_chirp", t=t, u=u, dt=params.dt, freq_hz=freq,
                      amplitude=params.amplitude)
