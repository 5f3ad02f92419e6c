"""Bode plots of models against the nominal plant."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._mpl import pyplot, save_figure

__all__ = ["plot_bode"]


def plot_bode(freq_hz, responses: dict, path: str | Path, *, title: str = "",
              band_hz: tuple | None = None) -> Path:
    """Magnitude (dB) and phase (deg) of complex responses over Hz.

    Parameters
    ----------
    freq_hz : array_like
        Frequencies, Hz.
    responses : dict
        Label -> complex response array.
    band_hz : (lo, hi), optional
        Shade the band in which the models are compared.
    """
    plt = pyplot()
    fig, (am, ap) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for label, h in responses.items():
        h = np.asarray(h)
        am.semilogx(freq_hz, 20 * np.log10(np.abs(h)), label=label)
        ap.semilogx(freq_hz, np.unwrap(np.angle(h)) * 180 / np.pi, label=label)
    if band_hz:
        for ax in (am, ap):
            ax.axvspan(*band_hz, color="0.9", zorder=0)
    am.set_ylabel("magnitude (dB)")
    ap.set_ylabel("phase (deg)")
    ap.set_xlabel("frequency (Hz)")
    for ax in (am, ap):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    if title:
        am.set_title(title)
    return save_figure(fig, path)
