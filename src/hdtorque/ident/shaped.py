"""A multisine shaped against the expected plant gain (more power where the gain is low)."""

from __future__ import annotations

import numpy as np

from .. import paper
from .._validate import finite
from ..errors import ParameterError
from ..lti.realize import as_zpk
from .excitation import Excitation, MultisineParams

__all__ = ["DEFAULT_BOOST", "shaped_multisine"]

#: Default largest amplitude ratio between lines of :func:`shaped_multisine`.
DEFAULT_BOOST = 10.0

def _gain(reference, freq_hz) -> np.ndarray:
    """|reference(j 2 pi f)| of a continuous system in any form accepted by ``as_zpk``."""
    z, p, k = as_zpk(paper.nominal_plant_zpk() if reference is None else reference,
                     name="reference")
    s = 2j * np.pi * np.asarray(freq_hz, float)
    num = np.prod(s[:, None] - np.asarray(z, complex)[None, :], axis=1)
    den = np.prod(s[:, None] - np.asarray(p, complex)[None, :], axis=1)
    return np.abs(k * num / den)


def shaped_multisine(params: MultisineParams, *, reference=None,
                     boost: float = DEFAULT_BOOST) -> Excitation:
    """Multisine whose line amplitudes rise where the expected plant gain falls.

    Parameters
    ----------
    params : MultisineParams
        Band, grid, periods and peak (``amplitude``, Nm); ``lines_per_decade``
        gives a log-spaced set of lines.
    reference : control system or (zeros, poles, gain), optional
        The gain expected of the plant (default P_n of eq. (1)).
    boost : float
        Largest amplitude ratio between two lines (>= 1; 1 gives the flat
        multisine of :func:`~hdtorque.ident.multisine`).

    Returns
    -------
    Excitation
        Peak ``amplitude``; ``kind`` is ``"multisine"``.

    Notes
    -----
    Line k gets the amplitude ``a_k = clip(|P(f_1)| / |P(f_k)|, 1, boost)``
    with ``f_1`` the lowest line: flat where the plant's gain is at or above
    its low-frequency value (below and through the resonance, where a large
    input would drive the output beyond the gear's first stiffness segment),
    rising as the plant rolls off, so that the output keeps a useful
    signal-to-noise ratio up to the top of the band. The phases are
    Schroeder's for an arbitrary power spectrum,
    ``phi_k = -2 pi sum_{i<k} (k - i) p_i`` with ``p_i = a_i^2 / sum a^2``.

    References
    ----------
    M. R. Schroeder, "Synthesis of low-peak-factor signals and binary
    sequences with low autocorrelation", IEEE Trans. Inf. Theory 16(1), 1970.

    Examples
    --------
    >>> from hdtorque.ident import DEFAULT_ACTUATOR_MULTISINE, shaped_multisine
    >>> ex = shaped_multisine(DEFAULT_ACTUATOR_MULTISINE)
    >>> ex.lines.size, float(abs(ex.u).max())
    (48, 20.0)
    """
    from .excitation import multisine

    if not isinstance(params, MultisineParams):
        raise ParameterError(f"params must be a MultisineParams, got {type(params).__name__}")
    boost = finite("boost", boost)
    if boost < 1.0:
        raise ParameterError(f"boost must be >= 1, got {boost!r}")
    if boost == 1.0:
        return multisine(params)
    n = params.period_samples
    lines = params.lines
    freq = lines * params.resolution_hz
    g = _gain(reference, freq)
    if not np.all(np.isfinite(g) & (g > 0)):
        raise ParameterError("reference must have a finite, non-zero gain on every excited line")
    a = np.clip(g[0] / g, 1.0, boost)
    p = a**2 / np.sum(a**2)
    k = np.arange(1, lines.size + 1)
    # phi_k = -2 pi sum_{i<k} (k - i) p_i = -2 pi (k C_{k-1} - S_{k-1})
    c = np.concatenate([[0.0], np.cumsum(p)[:-1]])
    m = np.concatenate([[0.0], np.cumsum(k * p)[:-1]])
    phases = -2 * np.pi * (k * c - m)
    spectrum = np.zeros(n // 2 + 1, complex)
    spectrum[lines] = 0.5 * n * a * np.exp(1j * phases)
    one = np.fft.irfft(spectrum, n)
    one *= params.amplitude / np.max(np.abs(one))
    u = np.tile(one, params.periods)
    return Excitation(kind="multisine", t=np.arange(u.size) * params.dt, u=u, dt=params.dt,
                      freq_hz=freq, amplitude=params.amplitude, lines=lines, period_samples=n,
                      periods=params.periods)
