"""Fig. 5/6/7-style figures of simulation runs."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ._mpl import pyplot, save_figure

__all__ = ["plot_tracking", "plot_error_spectra", "plot_order_history"]


def plot_tracking(runs: dict, path: str | Path, *, title: str = "") -> Path:
    """Reference and output torque, error and speed against motor angle (Figs. 5, 6).

    Parameters
    ----------
    runs : dict
        Label -> :class:`~hdtorque.app.scenario.ScenarioRun` (or SimulationResult).
    path : str or Path
        PNG file to write.
    """
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    first = True
    for label, run in runs.items():
        res = getattr(run, "result", run)
        rev = -res.q_m / (2 * math.pi)
        if first:
            axes[0].plot(rev, res.r, "k--", lw=1.2, label="reference r")
            first = False
        axes[0].plot(rev, res.y, lw=0.7, label=f"y, {label}")
        axes[1].plot(rev, res.e, lw=0.7, label=label)
        axes[2].plot(rev, np.abs(res.speed) / (2 * math.pi), lw=0.7, label=label)
    axes[0].set_ylabel("torque (Nm)")
    axes[1].set_ylabel("error e = r - y (Nm)")
    axes[2].set_ylabel("|motor speed| (rev/s)")
    axes[2].set_xlabel("motor revolutions, -q_m / 2 pi")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)


def plot_error_spectra(runs: dict, path: str | Path, *, f_max_hz: float = 200.0,
                       title: str = "") -> Path:
    """Tracking errors and their time-domain spectra (Fig. 7)."""
    from ..analysis.orders import time_spectrum

    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(9, 7))
    for label, run in runs.items():
        res = getattr(run, "result", run)
        axes[0].plot(res.t, res.e, lw=0.6, label=label)
        spec = time_spectrum(res.t, res.e)
        sel = spec.axis <= f_max_hz
        axes[1].plot(spec.axis[sel], spec.amplitude[sel], lw=0.8, label=label)
    axes[0].set_xlabel("time (s)")
    axes[0].set_ylabel("error (Nm)")
    axes[1].set_xlabel("frequency (Hz)")
    axes[1].set_ylabel("amplitude (Nm)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)


def plot_order_history(runs: dict, path: str | Path, *, order: int = 2,
                       title: str = "") -> Path:
    """Order-``order`` error amplitude per revolution, one line per controller."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, run in runs.items():
        amps = [m.order_amplitude_nm[order] for m in run.revolutions]
        ax.semilogy(range(1, len(amps) + 1), amps, "o-", ms=3, label=label)
    ax.set_xlabel("motor revolution")
    ax.set_ylabel(f"order-{order} error amplitude (Nm)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return save_figure(fig, path)
