"""``hdtorque demo``: the paper's experiment section, reproduced on the simulated actuator."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import typer

from ..app.demo import DEFAULT_CONTROLLERS
from . import app
from .guards import output_files, warn
from .options import CONFIG, SET, config_from

__all__ = ["demo", "DEFAULT_CONTROLLERS"]


@app.command()
def demo(
    out: Path = typer.Option(Path("out"), "--out", help="Directory for figures and report.md."),
    controllers: str = typer.Option(",".join(DEFAULT_CONTROLLERS), "--controllers",
                                    help="Comma-separated controllers to compare (imc first)."),
    config: Path = CONFIG,
    set_: list[str] = SET,
) -> None:
    """The experiments of section 3.3, IMC vs DOB-RLC and the baselines: table, figures, report."""
    from ..analysis.comparison import format_table
    from ..app.demo import OUTPUT_FILES, demo_configs, run_demo
    from ..app.preflight import nyquist_warnings

    names = [c.strip() for c in controllers.split(",") if c.strip()]
    base = config_from(config, set_)
    # every input checked before the first simulation: names, configurations, sizes, outputs
    configs = demo_configs(base, names)
    output_files(out, OUTPUT_FILES)
    for cfg in configs.values():
        warn(f"{cfg.scenario.name}, {cfg.controller.name}: {w}" for w in nyquist_warnings(cfg))
    t0 = time.perf_counter()

    def progress(scenario, name, run):
        print(f"  {scenario:15s} {name:15s} {len(run.revolutions):3d} revolutions "
              f"({time.perf_counter() - t0:5.1f} s)", file=sys.stderr)

    result = run_demo(base, out, controllers=names, progress=progress)
    for scenario, rows in result.tables.items():
        typer.echo(f"\n{scenario} (order-2 error amplitude per phase, Nm; reduction vs IMC):")
        typer.echo(format_table(scenario, rows))
    typer.echo(f"\nwrote {result.report} and {len(result.figures)} figures to {out}/")
