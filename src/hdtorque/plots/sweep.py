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
    converged = df["converged"].fillna(False).astype(bool)
    values = {}
    for name in controllers:
        x = df.loc[(df["controller"] == name) & converged, "reduction_db"].to_numpy(float)
        values[name] = x[np.isfinite(x)]
    shown = {name: x for name, x in values.items() if x.size}
    if shown:  # one call: the same bins for every controller, their bars side by side
        pooled = np.concatenate(list(shown.values()))
        edges = np.histogram_bin_edges(pooled, bins=min(40, max(5, pooled.size // 5)))
        ax.hist(list(shown.values()), bins=edges,
                label=[f"{name} ({x.size} converged of {int((df['controller'] == name).sum())})"
                       for name, x in shown.items()])
    ax.set_xlabel("order-2 reduction against IMC on the same plant (dB)")
    ax.set_ylabel("cases")
    ax.yaxis.get_major_locator().set_params(integer=True)
    if ax.get_legend_handles_labels()[0]:
        ax.legend()
    ax.set_title(title)
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def _cells(x: np.ndarray, bins: int = 10, *, grid: bool | None = None):
    """Category index and labels: the distinct values of a grid key (``grid`` True, or None
    and at most ``bins`` * 2 of them) or equal bins (a sampled key: the square root of a
    quarter of its distinct values, 3 to ``bins``, so that two sampled keys leave some four
    cases a cell)."""
    values = np.unique(x[np.isfinite(x)])
    if values.size == 0:
        return np.zeros(x.size, int), np.zeros(1)
    if grid is None:
        grid = values.size <= 2 * bins
    elif not grid:
        bins = int(min(bins, max(3, round(np.sqrt(values.size / 4)))))  # (~4+ cases a cell)
    if grid or values.size == 1:
        return np.searchsorted(values, x), values
    edges = np.linspace(values[0], values[-1], bins + 1)
    idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, bins - 1)
    return idx, 0.5 * (edges[1:] + edges[:-1])


def _median_grid(d, cx_idx, cy_idx, shape):
    """Median ``reduction_db`` of the converged cases per cell, the cells where a case did
    not converge (or failed: an ``error`` row) and the cells with no case."""
    red = d["reduction_db"].to_numpy(float)
    conv = d["converged"].fillna(False).astype(bool).to_numpy()
    grid = np.full(shape, np.nan)
    bad = np.zeros(shape, bool)
    empty = np.zeros(shape, bool)
    for j in range(shape[0]):
        for i in range(shape[1]):
            sel = (cx_idx == i) & (cy_idx == j)
            ok = sel & conv & np.isfinite(red)
            if ok.any():
                grid[j, i] = np.median(red[ok])
            bad[j, i] = bool((sel & ~conv).any())
            empty[j, i] = not sel.any()
    return grid, bad, empty


def plot_heatmap(df, keys, controllers, path: str | Path, *, title: str = "",
                 grid_keys=None) -> Path:
    """Median ``reduction_db`` over two swept keys (grid values or bins), a panel per controller.

    The colour scale is shared and centred on 0 dB: blue cells gain against IMC on the same
    plant, red cells lose. Cells where a case did not converge (or failed) are marked with a
    red x (its median is over the converged cases; a cell with none is grey), cells that no
    case fell into say so.

    Parameters
    ----------
    df : pandas.DataFrame
        Rows of :func:`hdtorque.sweep.run_sweep`.
    keys : (str, str)
        The swept keys on the x and y axes.
    controllers : str or sequence of str
        The learning controllers, one panel each.
    path : str or Path
        PNG file to write.
    title : str
        Figure title.
    grid_keys : collection of str, optional
        The keys swept on a grid (``--vary``): a cell per value. The others (``--sample``) are
        binned. Default: a key with at most 20 distinct values is a grid key.
    """
    from matplotlib.colors import TwoSlopeNorm

    plt = pyplot()
    controllers = [controllers] if isinstance(controllers, str) else list(controllers)
    kx, ky = keys
    on_grid = [None if grid_keys is None else k in grid_keys for k in keys]
    ix, cx = _cells(df[kx].to_numpy(float), grid=on_grid[0])
    iy, cy = _cells(df[ky].to_numpy(float), grid=on_grid[1])
    panels = []
    for name in controllers:
        sel = (df["controller"] == name).to_numpy()
        panels.append(_median_grid(df[sel], ix[sel], iy[sel], (cy.size, cx.size)))
    finite = np.concatenate([g[np.isfinite(g)] for g, _, _ in panels] + [np.zeros(1)])
    span = max(float(np.max(np.abs(finite))), 1.0)
    norm = TwoSlopeNorm(vcenter=0.0, vmin=-span, vmax=span)
    cmap = plt.get_cmap("RdBu_r").with_extremes(bad="0.8")  # (grey, not the white of 0 dB)
    fig, axes = plt.subplots(1, len(controllers), figsize=(1.0 + 5.2 * len(controllers), 4.8),
                             squeeze=False, sharey=True, layout="constrained")
    for ax, name, (grid, bad, empty) in zip(axes[0], controllers, panels, strict=True):
        im = ax.imshow(grid, origin="lower", aspect="auto", cmap=cmap, norm=norm,
                       extent=(-0.5, cx.size - 0.5, -0.5, cy.size - 0.5))
        for j, i in zip(*np.nonzero(bad), strict=True):
            ax.text(i, j, "x", ha="center", va="center", color="red", fontsize=14,
                    fontweight="bold")
        for j, i in zip(*np.nonzero(empty), strict=True):
            ax.text(i, j, "no case", ha="center", va="center", color="0.4", fontsize=7)
        ax.set_xticks(range(cx.size), [f"{v:.4g}" for v in cx], rotation=45)
        ax.set_yticks(range(cy.size), [f"{v:.4g}" for v in cy])
        ax.set_xlabel(kx)
        ax.set_title(name)
    axes[0][0].set_ylabel(ky)
    fig.colorbar(im, ax=axes[0].tolist(),
                 label="median reduction against IMC (dB); x: a case not converged")
    fig.suptitle(title)
    return save_figure(fig, path)
