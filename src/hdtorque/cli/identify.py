"""``hdtorque identify``: fit the nominal plant of eq. (1) to measured or simulated data."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from .._atomic import check_output_file
from . import app
from .guards import output_files
from .options import CONFIG, SET, config_from, to_json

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
        help="Numerator order M, 0 to N (default: the lowest of 0 to N - 1 whose fit is "
             "within 25 % of the best weighted error and minimum phase, a model IMC can "
             "invert).")] = None,
    json_out: Annotated[bool, typer.Option("--json", help="Print only a JSON object.")] = False,
    out: Annotated[Path | None, typer.Option(
        "--out", show_default=False,
        help="Write the fitted model to this TOML file (use it with "
             "--set nominal.model_file=FILE).")] = None,
    plot: Annotated[bool, typer.Option(
        "--plot", help="Write a Bode plot of data vs fit (PNG).")] = False,
    plot_dir: Annotated[Path, typer.Option("--plot-dir", help="Folder of the plot.")] = Path("."),
    simulate: Annotated[bool, typer.Option(
        "--simulate",
        help="Run the experiment on a simulated plant (see --plant) instead of reading FILE."
    )] = False,
    plant: Annotated[str, typer.Option(
        "--plant",
        help="--simulate: 'actuator' (the physical actuator model of the configuration, on a "
             "dynamometer at scenario.initial_speed_rps) or 'nominal' (P_n of eq. (1)).")
    ] = "actuator",
    config: Path = CONFIG,
    set_: list[str] = SET,
    amplitude: Annotated[float | None, typer.Option(
        "--amplitude", show_default=False,
        help="--simulate: peak of the multisine, Nm (actuator 20, nominal 5).")] = None,
    min_coherence: Annotated[float | None, typer.Option(
        "--min-coherence", show_default=False,
        help="Exclude the lines whose coherence is below this from the fit (--simulate "
             "--plant actuator: 0.8; time data and FILEs: none).")] = None,
    noise_std: Annotated[float | None, typer.Option(
        "--noise-std", show_default=False,
        help="--simulate: sensor noise std added, Nm (nominal 0.01; actuator 0, it has its "
             "own, plant.sensor_noise).")] = None,
    seed: Annotated[int, typer.Option(
        "--seed", help="--simulate: seed of the added noise (the actuator's own: "
                       "plant.seed).")] = 0,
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

    With --simulate the experiment runs on the physical actuator model
    (--config/--set plant.* and scenario.initial_speed_rps, the dynamometer's
    speed): a log-spaced multisine shaped against P_n, a command offset that
    cancels the drag torque, the periodic FRF estimate over 16 periods, and
    the lines where the kinematic-error ripple makes the data non-coherent
    left out of the fit. --plant nominal runs it on P_n of eq. (1) instead.

    The fitted model replaces P_n in every design, simulation and stability
    command: write it with --out model.toml and pass
    --set nominal.model_file=model.toml (or the key model_file of the
    nominal section of a --config file) to hdtorque simulate, stability or
    demo; every controller is then designed on it instead of eq. (1).

    Examples: hdtorque identify --simulate --out model.toml;
    hdtorque simulate quasi-constant --set nominal.model_file=model.toml;
    hdtorque identify --simulate --plant nominal --json;
    hdtorque identify frf.csv --order 4 --out model.toml --plot.
    """
    from ..app.identify import PLANTS, identify_file, identify_simulated
    from ..errors import ParameterError
    from ..ident import check_orders

    if simulate == (file is not None):
        raise ParameterError("give either a CSV FILE or --simulate, got "
                             + ("both" if simulate else "neither"))
    if plant not in PLANTS:
        raise ParameterError(f"--plant must be one of {', '.join(PLANTS)}, got {plant!r}")
    check_orders(order, num_order)
    if out is not None:
        check_output_file(out, what="--out")
    plot_name = (f"identify_simulated_{plant}_bode.png" if simulate
                 else f"{Path(file).stem}_bode.png")
    if plot:
        output_files(Path(plot_dir), [plot_name], option="--plot-dir")
    if simulate:
        run = identify_simulated(
            plant, config_from(config, set_) if plant == "actuator" else None, order=order,
            num_order=num_order, amplitude=amplitude, min_coherence=min_coherence,
            noise_std=noise_std, seed=seed, f_lo_hz=f_lo_hz, f_hi_hz=f_hi_hz, hold=hold)
    else:
        run = identify_file(file, order=order, num_order=num_order,
                            min_coherence=min_coherence, f_lo_hz=f_lo_hz, f_hi_hz=f_hi_hz,
                            period_samples=period_samples, hold=hold)
    result = run.to_dict()
    if out is not None:
        result["model_file"] = str(run.save_model(out))
    if plot:
        result["plot"] = str(run.plot(plot_dir, file=file))
    if json_out:
        typer.echo(to_json(result))
        return
    _print_text(run.fit, result, run.source)


def _print_text(fit, result, source) -> None:
    if source["kind"] == "simulate" and "dynamometer_speed_rps" in source:
        where = (f"simulated actuator on a dynamometer at {source['dynamometer_speed_rps']:g} "
                 f"rps, sensor noise {source['sensor_noise_nm']:g} Nm")
    elif source["kind"] == "simulate":
        where = f"simulated P_n, noise {source['noise_std_nm']:g} Nm"
    else:
        where = source["path"]
    typer.echo(f"Identified {fit.order} poles, numerator order {fit.num_order}, from "
               f"{fit.freq_hz.size} points ({fit.freq_hz[0]:.4g} to {fit.freq_hz[-1]:.4g} Hz, "
               f"{where})")
    ex = result.get("experiment")
    if ex is not None and "dynamometer_speed_rps" in source:
        e = ex["excitation"]
        lo, hi = ex["output_range_nm"]
        typer.echo(f"  multisine: {e['lines']} lines {e['f_lo_hz']:.3g}-{e['f_hi_hz']:.4g} Hz, "
                   f"{e['peak_nm']:g} Nm peak, offset {ex['offset_nm']:.3g} Nm (cancels the drag "
                   f"torque), {e['periods'] - e['drop_periods']} of {e['periods']} periods "
                   f"averaged; measured torque {lo:.3g} to {hi:.3g} Nm")
    excluded = (ex or {}).get("excluded", source.get("excluded", []))
    if excluded:
        lines = ", ".join(f"{x['freq_hz']:.4g} Hz ({x['coherence']:.2f})" for x in excluded)
        threshold = ex["min_coherence"] if ex else source["min_coherence"]
        typer.echo(f"  excluded {len(excluded)} non-coherent lines (coherence < {threshold}): "
                   f"{lines}")
    for p, fn, z in zip(fit.poles, fit.natural_freq_hz, fit.damping, strict=True):
        if p.imag < 0:
            continue
        pole = f"{p.real:.6g} +/- {p.imag:.6g}j" if p.imag > 0 else f"{p.real:.6g}"
        typer.echo(f"  pole {pole} rad/s: {fn:.4g} Hz, damping {z:.3g}")
    for z in fit.zeros:
        if z.imag >= 0:
            typer.echo(f"  zero {z.real:.6g}" + (f" +/- {z.imag:.6g}j" if z.imag > 0 else "")
                       + f" rad/s ({abs(z) / (2 * math.pi):.4g} Hz)")
    typer.echo(f"  DC gain {fit.dc_gain:.6g}")
    typer.echo(f"  fit error relative to the data: max {100 * fit.max_error:.3g} %, rms "
               f"{100 * fit.rms_error:.3g} %")
    if ex is not None and ex.get("max_error_db_2_300_hz") is not None:
        typer.echo(f"  fit vs the measured (coherent) lines, 2-300 Hz: within "
                   f"{ex['max_error_db_2_300_hz']:.3g} dB")
    if "data_noise_rms" in result:
        typer.echo(f"  the data's own noise: rms {100 * result['data_noise_rms']:.3g} % of |y/u|; "
                   f"weighted rms of the fit {fit.weighted_rms:.3g} (about 1: within the noise)")
    ref = result.get("reference")
    if ref and ref["max_pole_error_pct"] is not None:
        typer.echo(f"  against P_n of eq. (1): poles within {ref['max_pole_error_pct']:.3g} %, "
                   f"DC gain within {ref['dc_gain_error_pct']:.3g} %")
    lin = result.get("linearization")
    if lin and lin["max_pole_error_pct"] is not None:
        typer.echo(f"  against the actuator's linearization (output held): poles within "
                   f"{lin['max_pole_error_pct']:.3g} %, DC gain within "
                   f"{lin['dc_gain_error_pct']:.3g} %")
    if "model_file" in result:
        typer.echo(f"  model written to {result['model_file']}; use it with "
                   f"--set nominal.model_file={result['model_file']}")
    if "plot" in result:
        typer.echo(f"  Bode plot written to {result['plot']}")
