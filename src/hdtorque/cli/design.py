"""``hdtorque design imc``: the largest IMC bandwidth that keeps condition (8) on a plant set."""

from __future__ import annotations

import math
from pathlib import Path

import typer

from . import app
from .options import CONFIG, SET, config_from, to_json

__all__ = ["design_app", "design_imc_command"]

design_app = typer.Typer(no_args_is_help=True, help="Design parameters from the actuator model "
                                                     "(robust IMC bandwidth).")
app.add_typer(design_app, name="design")


@design_app.command("imc")
def design_imc_command(
    vary: list[str] = typer.Option(None, "--vary",
                                   help="Plant set: plant.FIELD=LO:HI:N (repeatable), as for "
                                        "`hdtorque stability`."),
    margin: float = typer.Option(0.001, "--margin",
                                 help="Every discrete closed-loop pole radius at most 1 - X."),
    config: Path = CONFIG,
    set_: list[str] = SET,
    json_out: bool = typer.Option(False, "--json", help="Print only a JSON object."),
) -> None:
    """Largest wc of Q_im (eq. (4)) for which (8) holds on every plant of the set (clamped)."""
    from ..analysis.loop_models import check_plant_grid
    from ..app.design import robust_imc
    from .stability import parse_vary

    cfg = config_from(config, set_)
    plants = parse_vary(vary) or None
    if plants:
        check_plant_grid(plants)
    result = robust_imc(cfg, vary=plants, margin=margin)
    data = result.to_dict(cfg.controller.wc)
    if json_out:
        typer.echo(to_json(data))
        return
    n = len(result.plants)
    worst = ", ".join(f"{k}={v:g}" for k, v in data["worst_plant"].items()) or result.plant.label
    typer.echo(f"robust IMC bandwidth over {n} plant{'s' if n > 1 else ''} (output held by the "
               f"dynamometer at {cfg.scenario.initial_speed_rps:g} rps), margin {margin:g}:")
    typer.echo(f"  wc = {data['wc_rad_s']:.6g} rad/s ({data['wc_hz']:.4g} Hz); configured wc = "
               f"{data['nominal_wc_rad_s']:.6g} rad/s "
               f"({data['nominal_wc_rad_s'] / (2 * math.pi):.4g} Hz)")
    at = result.at_wc
    line = f"  binding plant: {worst} (discrete pole radius {at.max_pole_radius:.6f} at wc"
    if result.above is not None:
        line += f", {result.above.max_pole_radius:.6f} at {result.wc_fail:.6g} rad/s"
    else:
        line += "; the top of the searched range binds"
    typer.echo(line + ")")
    typer.echo(f"  use it with --set controller.wc={data['wc_rad_s']:.6g}")
