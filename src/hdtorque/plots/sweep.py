"""Plots of a sweep: the histogram of the reduction and a heatmap over two swept keys."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._mpl import pyplot, save_figure

__all__ = ["plot_reduction_hist", "plot_heatmap"]


def plot_reduction_hist(df, controllers, path: str | Path, *, title: str = "") -> Path:
    """Histogram of ``reduction_db`` (order 2 against IMC) of each controller's converged cases.

    Parameters
    ----------
    df : pandas.DataFrame
        Rows of :func:`hdtorque.sweep.run_sweep`.
    controllers : sequence of str
        The learning controllers to show.
    path : str or Path
        PNG file to write.
    title : str
        Figure title.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.0))
    for name in controllers:
        d = df[(df["controller"] == name) & df["converged"].fillna(False).astype(bool)]
        x = d["reduction_db"].to_numpy(float)
        x = x[np.isfinite(x)]
        if x.size:
            ax.hist(x, bins=min(40, max(5, x.size // 5)), alpha=0.6,
                    label=f"{name} ({x.size} converged of {int((df['controller'] == name).sum())})")
    ax.set_xlabel("order-2 reduction against IMC on the same plant (dB)")
    ax.set_ylabel("cases")
    if ax.get_legend_handles_labels()[0]:
        ax.legend()
    ax.set_title(title)
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def _cells(x: np.ndarray, bins: int = 10):
    """Category index and labels: the distinct values (at most ``bins`` * 2) or equal bins."""
    values = np.unique(x[np.isfinite(x)])
    if values.size <= 2 * bins:
        return np.searchsorted(values, x), values
    edges = np.linspace(values[0], values[-1], bins + 1)
    idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, bins - 1)
    return idx, 0.5 * (edges[1:] + edges[:-1])


def plot_heatmap(df, keys, controller: str, path: str | Path, *, title: str = "") -> Path:
    """Median ``reduction_db`` of ``controller`` over two swept keys (grid values or bins).

    Cells where a case did not converge are hatched over; empty cells are blank.
    """
    plt = pyplot()
    kx, ky = keys
    d = df[df["controller"] == controller]
    x = d[kx].to_numpy(float)
    y = d[ky].to_numpy(float)
    red = d["reduction_db"].to_numpy(float)
    conv = d["converged"].fillna(False).astype(bool).to_numpy()
    ix, cx = _cells(x)
    iy, cy = _cells(y)
    grid = np.full((cy.size, cx.size), np.nan)
    bad = np.zeros((cy.size, cx.size), bool)
    for j in range(cy.size):
        for i in range(cx.size):
            sel = (ix == i) & (iy == j)
            ok = sel & conv & np.isfinite(red)
            if ok.any():
                grid[j, i] = np.median(red[ok])
            bad[j, i] = bool((sel & ~conv).any())
    fig, ax = plt.subplots(figsize=(7.0, 5.0))
    im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis_r",
                   extent=(-0.5, cx.size - 0.5, -0.5, cy.size - 0.5))
    for j, i in zip(*np.nonzero(bad), strict=True):
        ax.text(i, j, "x", ha="center", va="center", color="red")
    ax.set_xticks(range(cx.size), [f"{v:.4g}" for v in cx], rotation=45)
    ax.set_yticks(range(cy.size), [f"{v:.4g}" for v in cy])
    ax.set_xlabel(kx)
    ax.set_ylabel(ky)
    fig.colorbar(im, ax=ax, label="median reduction against IMC (dB); x: not converged")
    ax.set_title(title)
    return save_figure(fig, path)
