"""Plots of the robust stability conditions (9) and (15)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._mpl import pyplot, save_figure

__all__ = ["plot_stability"]


def plot_stability(report, path: str | Path, *, lifted=None, convergence=None,
                   title: str = "") -> Path:
    """|alpha - Q_do H| over frequency (condition (9)), rho_m over speed (condition (15)),
    and the predicted ratio to IMC within the scenario's run.

    Parameters
    ----------
    report : hdtorque.analysis.stability.StabilityReport
        One line per plant of the report (discrete solid, continuous dashed).
    path : str or Path
        PNG file to write.
    lifted : ndarray, optional
        Per-revolution factor of the exact revolution map, shape (speeds, orders).
    convergence : ScenarioConvergence, optional
        Predicted runs (:func:`hdtorque.analysis.run_convergence.scenario_convergence`):
        a panel of the learned order's ratio to IMC over the last revolutions.
    title : str
        Figure title.

    Returns
    -------
    Path
    """
    plt = pyplot()
    learned = convergence is not None and any(r.order is not None for r in convergence.runs)
    panels = [bool(report.condition_9), bool(report.condition_15), learned]
    n = max(1, sum(panels))
    fig, axes = plt.subplots(n, 1, figsize=(8.5, 3.6 * n), squeeze=False)
    axes = list(axes[:, 0])
    if report.condition_9:
        ax = axes.pop(0)
        for k, c9 in enumerate(report.condition_9):
            line, = ax.semilogx(c9.frequency_hz, c9.value_discrete, lw=1.0,
                                label=f"{c9.plant} (discrete)" if k < 6 else None)
            ax.semilogx(c9.frequency_hz, c9.value, "--", lw=0.8, color=line.get_color(),
                        label="continuous" if k == 0 else None)
        ax.axhline(1.0, color="k", lw=0.8)
        speed = report.condition_9[0].speed_rps
        at = f" at {speed:.3g} rps" if speed is not None else ""
        ax.set_title(f"condition (9){at}: {report.condition_9[0].alpha}", fontsize=9)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("|alpha - Q_do H|")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    if report.condition_15:
        ax = axes.pop(0)
        v = report.speeds_rps
        for k, c15 in enumerate(report.condition_15):
            for j, m in enumerate(c15.orders):
                line, = ax.plot(v, c15.rho[:, j], lw=1.0,
                                label=f"order {m:g}, {c15.plant}" if k < 6 else None)
                ax.plot(v, c15.rho_continuous[:, j], "--", lw=0.8, color=line.get_color())
        if lifted is not None:
            lifted = np.asarray(lifted)
            for j in range(len(report.condition_15[0].orders)):
                ax.plot(v, lifted[:, j], "k:", lw=1.2,
                        label="revolution map, worst" if j == 0 else None)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_title("condition (15): rho_m = |1 - K Q_do H(j m v)| (discrete solid, "
                     "continuous dashed)", fontsize=9)
        ax.set_xlabel("|motor speed| (rev/s)")
        ax.set_ylabel("rho_m per revolution")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    if learned:
        ax = axes.pop(0)
        runs = convergence.runs
        v = convergence.speeds_rps
        ratio = np.array([min(r.ratio, 1e3) for r in runs])
        ax.semilogy(v, ratio, "o-", ms=3, lw=1.0, label="learned order / IMC, predicted")
        ax.semilogy(v, [max(1e-3, r.drift_floor_last or 0.0) for r in runs],
                    "--", lw=0.8, label="drift floor")
        ax.axhline(runs[0].target_ratio, color="k", lw=0.8, label="converged")
        ax.set_title(f"within the run: last {runs[0].window} of {runs[0].revolutions} "
                     f"revolutions ({convergence.load} load, speed drift)", fontsize=9)
        ax.set_xlabel("initial |motor speed| (rev/s)")
        ax.set_ylabel("amplitude / IMC's")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)
