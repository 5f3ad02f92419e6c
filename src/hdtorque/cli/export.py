"""``hdtorque export c|fmu``: the designed controller as a C99 library or an FMI 3.0 FMU."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import typer

from . import app
from .options import CONFIG, SET, config_from, output_dir

__all__ = ["export_app"]

export_app = typer.Typer(no_args_is_help=True, help="Deploy the designed controller: C99 "
                                                     "library or FMI 3.0 co-simulation FMU.")
app.add_typer(export_app, name="export")

CONTROLLER = typer.Option(None, "--controller", "-c",
                          help="imc, dob-rlc, dob-rlc-memory, rlc-error, dob-feedback, dob-afc, "
                               "dob-rlc-pc (default: the configuration's).")
PRECISION = typer.Option("double", "--precision",
                         help="double, or float (float32 runtime and API, for MCUs without a "
                              "double FPU).")
ANGLE = typer.Option(None, "--angle",
                     help="unwrapped (multi-turn q_m, default of double) or wrapped (q_m within "
                          "the turn, turns counted inside; default of float).")


def _design(controller, config, set_):
    from ..app.scenario import build_design

    extra = {}
    if controller is not None:
        extra["controller.name"] = json.dumps(controller)
    cfg = config_from(config, set_, **extra)
    return build_design(cfg).program(), dataclasses.asdict(cfg.controller)


@export_app.command("c")
def export_c_command(
    out: Path = typer.Option(..., "--out", help="Folder for the generated sources."),
    controller: str = CONTROLLER,
    config: Path = CONFIG,
    set_: list[str] = SET,
    precision: str = PRECISION,
    angle: str = ANGLE,
) -> None:
    """Write the controller as a C99 library (header, runtime, parameters, build files)."""
    from ..errors import ParameterError
    from ..export.c_code import c_sources

    program, settings = _design(controller, config, set_)
    src = c_sources(program, precision=precision, angle=angle, settings=settings)
    output_dir(out)
    try:
        paths = src.write(out)
    except OSError as exc:
        raise ParameterError(f"--out must be a writable folder, cannot write into "
                             f"{str(out)!r}: {exc.strerror}") from None
    typer.echo(f"wrote {len(paths)} files of {program.name} ({src.precision}, {src.angle} "
               f"angle) to {out}")


@export_app.command("fmu")
def export_fmu_command(
    out: Path = typer.Option(..., "--out", help="The .fmu file to write."),
    controller: str = CONTROLLER,
    config: Path = CONFIG,
    set_: list[str] = SET,
    precision: str = PRECISION,
    angle: str = ANGLE,
) -> None:
    """Write the controller as an FMI 3.0 co-simulation FMU (compiled for this platform)."""
    from ..export.fmu import build_fmu, platform_tuple

    program, settings = _design(controller, config, set_)
    path = build_fmu(program, out, precision=precision, angle=angle, settings=settings)
    typer.echo(f"wrote {path} ({program.name}, FMI 3.0 co-simulation, {platform_tuple()})")
