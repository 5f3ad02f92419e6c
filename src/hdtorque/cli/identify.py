"""``hdtorque identify``: fit the nominal plant of eq. (1) to measured or simulated data."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from . import app

__all__ = ["identify"]


@app.command()
def identify(
    file: Annotated[Path | None, typer.Argument(
        show_default=False,
        help="CSV with header t,u,y (time data) or freq_hz,re,im or freq_hz,mag_db,phase_deg "
             "(frequency response).")] = None,
    order: Annotated[int, typer.Option("--order", help="Number of poles N.")] = 4,
    num_order: Annotated[int | None, typer.Option(
        "--num-order", show_default=False,
        help="Numerator order M (default N - 1: strictly proper).")] = None,
    json_out: Annotated[bool, typer.Option("--json", help="Print only a JSON object.")] = False,
    out: Annotated[Path | None, typer.Option(
        "--out", show_default=False, help="Write the fitted model to this TOML file.")] = None,
    plot: Annotated[bool, typer.Option(
        "--plot", help="Write a Bode plot of data vs fit (PNG).")] = False,
    plot_dir: Annotated[Path, typer.Option("--plot-dir", help="Folder of the plot.")] = Path("."),
    simulate: Annotated[bool, typer.Option(
        "--simulate",
        help="Run the experiment on the simulated plant P_n (multisine, sensor noise) "
             "instead of reading FILE.")] = False,
    noise_std: Annotated[float | None, typer.Option(
        "--noise-std", show_default=False,
        help="--simulate: sensor noise std, Nm (default 0.01).")] = None,
    seed: Annotated[int, typer.Option("--seed", help="--simulate: seed of the sensor noise.")] = 0,
    f_lo_hz: Annotated[float | None, typer.Option(
        "--f-lo-hz", show_default=False,
        help="Lowest frequency identified, Hz (--simulate: 1).")] = None,
    f_hi_hz: Annotated[float | None, typer.Option(
        "--f-hi-hz", show_default=False,
        help="Highest frequency identified, Hz (--simulate: 500).")] = None,
    period_samples: Annotated[int | None, typer.Option(
        "--period-samples", show_default=False,
        help="Time data from a periodic input: samples per period (per-line estimate, first "
             "period dropped); default the H1 estimator with Welch averaging.")] = None,
    hold: Annotated[str, typer.Option(
        "--hold", help="Time data: 'zoh' removes the D/A's zero-order hold, 'none' keeps it."
    )] = "zoh",
) -> None:
    """Identify P(s) = y(s)/u(s) (eq. (1)) by a weighted rational fit with stable poles.

    Examples: hdtorque identify --simulate --json;
    hdtorque identify frf.csv --order 4 --out model.toml --plot.
    """
    import dataclasses

    from .. import ident, paper
    from ..errors import ParameterError

    if simulate == (file is not None):
        raise ParameterError("give either a CSV FILE or --simulate, got "
                             + ("both" if simulate else "neither"))
    n_params = order + 1 + (order - 1 if num_order is None else num_order)
    reference = None
    if simulate:
        params = dataclasses.replace(
            ident.DEFAULT_MULTISINE,
            **{k: v for k, v in (("f_lo_hz", f_lo_hz), ("f_hi_hz", f_hi_hz)) if v is not None})
        noise = ident.DEFAULT_NOISE_STD if noise_std is None else noise_std
        excitation = ident.multisine(params)
        data = ident.simulate_experiment(ident.nominal_realization(params.dt), excitation,
                                         noise_std=noise, seed=seed)
        frf = ident.estimate_frf_periodic(data.u, data.y, dt=data.dt,
                                          period_samples=excitation.period_samples,
                                          lines=excitation.lines, hold=hold)
        reference = paper.nominal_plant()
        source = {"kind": "simulate", "plant": "P_n (eq. (1)), zoh at dt", "dt": data.dt,
                  "excitation": "multisine", "amplitude_nm": params.amplitude,
                  "noise_std_nm": noise, "seed": seed, "periods": params.periods,
                  "period_samples": params.period_samples}
    else:
        loaded = ident.read_csv(file, min_points=n_params)
        if isinstance(loaded, ident.TimeData):
            if period_samples is not None:
                frf = ident.estimate_frf_periodic(loaded.u, loaded.y, dt=loaded.dt,
                                                  period_samples=period_samples, hold=hold)
            else:
                frf = ident.estimate_frf_h1(loaded.u, loaded.y, dt=loaded.dt, hold=hold)
        else:
            frf = loaded
        if f_lo_hz is not None or f_hi_hz is not None:
            frf = frf.select(f_lo_hz, f_hi_hz)
        source = {"kind": "file", "path": str(file), "estimator": frf.method}
    fit = ident.fit_rational(frf, order, num_order=num_order)

    result = fit.to_dict()
    result["source"] = source
    if frf.std is not None:
        noise = frf.std / abs(frf.response)
        result["data_noise_rms"] = float(math.sqrt(sum(noise**2) / noise.size))
    if reference is not None:
        result["reference"] = _compare(fit, reference)
    if out is not None:
        ident.save_model(out, fit, metadata={"created_by": "hdtorque identify",
                                             "source": source["kind"]})
        result["model_file"] = str(out)
    if plot:
        from ..plots.ident import plot_fit_bode

        name = "identify_simulated_bode.png" if simulate else f"{Path(file).stem}_bode.png"
        result["plot"] = str(plot_fit_bode(fit, Path(plot_dir) / name, reference=reference,
                                           reference_label="P_n, eq. (1)"))
    if json_out:
        typer.echo(json.dumps(result))
        return
    _print_text(fit, result, source)


def _compare(fit, reference) -> dict:
    """Relative errors of the fitted poles and DC gain against a known model, %."""
    import numpy as np

    from ..lti import as_zpk

    _, p_ref, _ = as_zpk(reference)
    pole_err = []
    if len(p_ref) == len(fit.poles):
        pole_err = [float(100 * np.min(np.abs(fit.poles - p)) / abs(p)) for p in p_ref]
    dc_ref = float(np.real(reference.dcgain()))
    return {"poles": [[float(p.real), float(p.imag)] for p in np.sort_complex(p_ref)],
            "dc_gain": dc_ref,
            "pole_error_pct": pole_err,
            "max_pole_error_pct": max(pole_err) if pole_err else None,
            "dc_gain_error_pct": float(100 * abs(fit.dc_gain / dc_ref - 1))
            if math.isfinite(fit.dc_gain) else None}


def _print_text(fit, result, source) -> None:
    where = (f"simulated P_n, noise {source['noise_std_nm']:g} Nm" if source["kind"] == "simulate"
             else source["path"])
    typer.echo(f"Identified {fit.order} poles, numerator order {fit.num_order}, from "
               f"{fit.freq_hz.size} points ({fit.freq_hz[0]:.4g} to {fit.freq_hz[-1]:.4g} Hz, "
               f"{where})")
    for p, fn, z in zip(fit.poles, fit.natural_freq_hz, fit.damping, strict=True):
        if p.imag < 0:
            continue
        pole = f"{p.real:.6g} +/- {p.imag:.6g}j" if p.imag > 0 else f"{p.real:.6g}"
        typer.echo(f"  pole {pole} rad/s: {fn:.4g} Hz, damping {z:.3g}")
    typer.echo(f"  DC gain {fit.dc_gain:.6g}")
    typer.echo(f"  fit error relative to the data: max {100 * fit.max_error:.3g} %, rms "
               f"{100 * fit.rms_error:.3g} %")
    if "data_noise_rms" in result:
        typer.echo(f"  the data's own noise: rms {100 * result['data_noise_rms']:.3g} % of |y/u|; "
                   f"weighted rms of the fit {fit.weighted_rms:.3g} (about 1: within the noise)")
    ref = result.get("reference")
    if ref and ref["max_pole_error_pct"] is not None:
        typer.echo(f"  against P_n of eq. (1): poles within {ref['max_pole_error_pct']:.3g} %, "
                   f"DC gain within {ref['dc_gain_error_pct']:.3g} %")
    if "model_file" in result:
        typer.echo(f"  model written to {result['model_file']}")
    if "plot" in result:
        typer.echo(f"  Bode plot written to {result['plot']}")
