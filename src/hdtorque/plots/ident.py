"""Plots of identification results (matplotlib imported lazily, Agg canvas, PNG files)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["plot_fit_bode"]


def plot_fit_bode(fit, path, *, reference=None, reference_label: str = "reference",
                  title: str | None = None) -> Path:
    """Bode plot of the measured frequency response against the fitted model.

    Parameters
    ----------
    fit : hdtorque.ident.RationalFit
        The fit; its data (``response``) are drawn as dots, the model as a line.
    path : str or Path
        PNG file to write (its folder is created).
    reference : control.TransferFunction, optional
        A known model to draw as well (e.g. P_n of eq. (1)).
    reference_label : str
        Legend entry of ``reference``.
    title : str, optional
        Figure title.

    Returns
    -------
    Path
        The file written.

    Notes
    -----
    Draws on a ``matplotlib.figure.Figure`` with an Agg canvas, so no global
    backend or pyplot state is touched.

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> from hdtorque import paper
    >>> from hdtorque.ident import FrfData, fit_rational
    >>> from hdtorque.plots.ident import plot_fit_bode
    >>> f = np.geomspace(1.0, 500.0, 50)
    >>> fit = fit_rational(FrfData(f, paper.nominal_plant()(2j * np.pi * f)), 4)
    >>> out = plot_fit_bode(fit, pathlib.Path(tempfile.mkdtemp()) / "bode.png")
    >>> out.stat().st_size > 0
    True
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    f_data = fit.freq_hz
    lo = f_data[f_data > 0][0] if np.any(f_data > 0) else 0.1
    f_line = np.geomspace(lo, f_data[-1], 800)
    s = 2j * np.pi * f_line
    g_line = np.polyval(fit.num, s) / np.polyval(fit.den, s)

    fig = Figure(figsize=(7.5, 6.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax_mag, ax_ph = fig.subplots(2, 1, sharex=True)
    # the data's phase, unwrapped along the model's so noisy points stay near it
    fit_ph = np.rad2deg(np.unwrap(np.angle(fit.fitted)))
    data_ph = fit_ph + np.rad2deg(np.angle(fit.response / fit.fitted))
    ax_mag.semilogx(f_data, 20 * np.log10(np.abs(fit.response)), ".", ms=3, color="0.45",
                    label="data")
    ax_ph.semilogx(f_data, data_ph, ".", ms=3, color="0.45")
    ax_mag.semilogx(f_line, 20 * np.log10(np.abs(g_line)), "C0", lw=1.6,
                    label=f"fit ({fit.order} poles, {fit.num_order} num. order)")
    ax_ph.semilogx(f_line, _phase_near(g_line, fit_ph, f_line, f_data), "C0", lw=1.6)
    if reference is not None:
        g_ref = np.asarray(reference(s)).ravel()
        ax_mag.semilogx(f_line, 20 * np.log10(np.abs(g_ref)), "C1--", lw=1.2,
                        label=reference_label)
        ax_ph.semilogx(f_line, _phase_near(g_ref, fit_ph, f_line, f_data), "C1--", lw=1.2)
    ax_mag.set_ylabel("|y/u|, dB")
    ax_ph.set_ylabel("phase, deg")
    ax_ph.set_xlabel("frequency, Hz")
    for ax in (ax_mag, ax_ph):
        ax.grid(True, which="both", lw=0.4, alpha=0.6)
    ax_mag.legend(loc="lower left", fontsize="small")
    ax_mag.set_title(title or f"Identified plant: rms error {100 * fit.rms_error:.2g} % of the "
                              f"data, weighted rms {fit.weighted_rms:.3g} ({fit.weighting})",
                     fontsize="medium")
    fig.savefig(path, dpi=120)
    return path


def _phase_near(g, fit_ph, f_line, f_data):
    """Unwrapped phase of ``g``, deg, shifted by whole turns to sit on the fit's."""
    ph = np.rad2deg(np.unwrap(np.angle(g)))
    ref = np.interp(f_data[0], f_line, ph)
    return ph + 360.0 * np.round((fit_ph[0] - ref) / 360.0)
