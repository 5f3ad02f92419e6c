"""``hdtorque demo``: the paper's experiment section, reproduced on the simulated actuator."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import typer

from ..controllers import registry
from . import app
from .guards import output_files, warn, write_output
from .options import CONFIG, SET, config_from, to_json

__all__ = ["demo", "DEFAULT_CONTROLLERS"]

#: Every registered controller kind, in registry order.
DEFAULT_CONTROLLERS = registry.names()
SCENARIOS = ("quasi-constant", "variable-speed")
#: Files the demo writes in --out (checked before the first simulation).
OUTPUT_FILES = ("report.md", "demo.json", "fig5-quasi-constant.png", "fig6-variable-speed.png",
                "fig7-spectra.png", "order2-quasi-constant.png", "order2-variable-speed.png")


@app.command()
def demo(
    out: Path = typer.Option(Path("out"), "--out", help="Directory for figures and report.md."),
    controllers: str = typer.Option(",".join(DEFAULT_CONTROLLERS), "--controllers",
                                    help="Comma-separated controllers to compare (imc first)."),
    config: Path = CONFIG,
    set_: list[str] = SET,
) -> None:
    """The experiments of section 3.3, IMC vs DOB-RLC and the baselines: table, figures, report."""
    from ..analysis.comparison import compare_runs, format_table
    from ..sim.preflight import check_scenario_size, nyquist_warnings
    from ..sim.scenarios import run_scenario

    names = [c.strip() for c in controllers.split(",") if c.strip()]
    if "imc" not in names:
        names.insert(0, "imc")
    # every input checked before the first simulation: names, configurations, sizes, outputs
    configs = {(scenario, name): config_from(config, set_,
                                             **{"scenario.name": json.dumps(scenario),
                                                "controller.name": json.dumps(name)})
               for scenario in SCENARIOS for name in names}
    for cfg in configs.values():
        check_scenario_size(cfg)
    output_files(out, OUTPUT_FILES)
    for cfg in configs.values():
        warn(f"{cfg.scenario.name}, {cfg.controller.name}: {w}" for w in nyquist_warnings(cfg))
    results: dict = {}
    t0 = time.perf_counter()
    for scenario in SCENARIOS:
        runs = {}
        for name in names:
            runs[name] = run_scenario(configs[scenario, name])
            print(f"  {scenario:15s} {name:15s} {len(runs[name].revolutions):3d} revolutions "
                  f"({time.perf_counter() - t0:5.1f} s)", file=sys.stderr)
        results[scenario] = runs
    tables = {}
    for scenario, runs in results.items():
        rows = compare_runs(scenario, runs)
        tables[scenario] = rows
        typer.echo(f"\n{scenario} (order-2 error amplitude per phase, Nm; reduction vs IMC):")
        typer.echo(format_table(scenario, rows))
    files = _figures(results, out)
    report = _report(results, tables, files, out)
    write_output(out / "demo.json", to_json(
        {s: [r.to_dict() for r in rows] for s, rows in tables.items()}, indent=1))
    typer.echo(f"\nwrote {report} and {len(files)} figures to {out}/")


def _figures(results, out: Path) -> list[Path]:
    from ..plots.sim import plot_error_spectra, plot_order_history, plot_tracking

    q, v = results["quasi-constant"], results["variable-speed"]
    pick = [n for n in ("imc", "dob-rlc") if n in q]
    files = [
        plot_tracking({n: q[n] for n in pick}, out / "fig5-quasi-constant.png",
                      title="Fig. 5: quasi-constant speed, IMC vs DOB-RLC"),
        plot_tracking({n: v[n] for n in pick}, out / "fig6-variable-speed.png",
                      title="Fig. 6: variable speed, eq. (18), IMC vs DOB-RLC"),
        plot_error_spectra({n: v[n] for n in pick}, out / "fig7-spectra.png",
                           title="Fig. 7: tracking errors and spectra, variable speed"),
        plot_order_history(q, out / "order2-quasi-constant.png",
                           title="order-2 error per revolution, quasi-constant speed"),
        plot_order_history(v, out / "order2-variable-speed.png",
                           title="order-2 error per revolution, variable speed"),
    ]
    return files


def _report(results, tables, files, out: Path) -> Path:
    from ..analysis.comparison import STEADY, markdown_table

    any_run = next(iter(results["quasi-constant"].values()))
    cfg = any_run.config
    lines = ["# hdtorque demo: the paper's experiments on the simulated actuator", "",
             "Every number and figure below comes from the simulations this run made "
             "(`hdtorque demo`).", "",
             f"Actuator: gear ratio {cfg.plant.gear_ratio:g}, J_m = {cfg.plant.motor_inertia:g} "
             f"kg m^2 and J_L = {cfg.plant.load_inertia:g} kg m^2 (load side), kinematic error "
             f"orders {list(cfg.plant.ke_orders)}; IMC wc = {cfg.controller.wc:.1f} rad/s, "
             f"Q_do {cfg.controller.q_do_order}th-order Butterworth at "
             f"{cfg.controller.q_do_cutoff_hz:g} Hz, sample period {cfg.controller.dt * 1e3:g} ms.",
             ""]
    for scenario, rows in tables.items():
        runs = results[scenario]
        n = len(runs["imc"].revolutions)
        lines += [f"## {scenario} ({n} revolutions; reductions over {STEADY[scenario]})", "",
                  markdown_table(scenario, rows), ""]
    for f in files:
        lines += [f"![{f.stem}]({f.name})", ""]
    return write_output(out / "report.md", "\n".join(lines))
