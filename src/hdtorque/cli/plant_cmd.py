"""``hdtorque plant bode``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import typer

from . import app
from .guards import output_files
from .options import CONFIG, SET, config_from

__all__ = ["plant_app"]

plant_app = typer.Typer(no_args_is_help=True, help="The physical actuator model.")
app.add_typer(plant_app, name="plant")


@plant_app.command("bode")
def bode(
    config: Path = CONFIG,
    set_: list[str] = SET,
    out: Path = typer.Option(Path("out"), "--out", help="Directory for plant-bode.png."),
) -> None:
    """Linearized model (load clamped) against the nominal plant: table and Bode plot.

    The nominal plant is P_n(s) of eq. (1), or the model in ``nominal.model_file``.
    """
    from .. import paper
    from ..app.scenario import nominal_model
    from ..controllers.loops import zpk_response
    from ..plant.physical import PhysicalActuator
    from ..plots.bode import plot_bode

    cfg = config_from(config, set_)
    (target,) = output_files(out, ["plant-bode.png"])
    lin = PhysicalActuator(cfg.plant).linearize()
    f = np.logspace(np.log10(0.5), np.log10(1000), 400)
    s = 2j * np.pi * f
    h_lin = np.array([lin(x) for x in s])
    nominal = nominal_model(cfg)
    label = "P_n, eq. (1)" if nominal is None else f"P_n, {cfg.nominal.model_file}"
    h_pn = (zpk_response(paper.nominal_plant_zpk(), s) if nominal is None
            else np.array([nominal(x) for x in s]))
    band = (f >= 2) & (f <= 300)
    ratio = h_lin[band] / h_pn[band]
    db = np.max(np.abs(20 * np.log10(np.abs(ratio))))
    deg = np.max(np.abs(np.angle(ratio, deg=True)))
    path = plot_bode(f, {"model, load clamped": h_lin, label: h_pn},
                     target, title="actuator model vs P_n", band_hz=(2, 300))
    typer.echo(f"linearized model (load clamped) vs {label} over 2-300 Hz: max |error| "
               f"{db:.3f} dB, {deg:.2f} deg; wrote {path}")
    for fr in (2, 10, 20, 32.6, 50, 100, 171, 300):
        i = int(np.argmin(np.abs(f - fr)))
        typer.echo(f"  {f[i]:8.2f} Hz  model {20 * np.log10(abs(h_lin[i])):7.2f} dB "
                   f"{np.angle(h_lin[i], deg=True):8.2f} deg   P_n "
                   f"{20 * np.log10(abs(h_pn[i])):7.2f} dB {np.angle(h_pn[i], deg=True):8.2f} deg")
