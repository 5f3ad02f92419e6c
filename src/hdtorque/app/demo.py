"""The paper's experiment section on the simulated actuator: runs, table, figures and report.

``hdtorque demo`` calls :func:`run_demo` and prints its tables; every number
and figure of the report comes from the simulations of that call.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from .._atomic import atomic_write
from ..controllers import registry
from .output import output_dir, to_json

if TYPE_CHECKING:
    from ..config import Config
    from .scenario import ScenarioRun

__all__ = ["DEFAULT_CONTROLLERS", "DEMO_SCENARIOS", "OUTPUT_FILES", "demo_configs", "DemoResult",
           "run_demo", "write_report"]

#: Every registered controller kind, in registry order.
DEFAULT_CONTROLLERS = registry.names()
#: The two experiments of section 3.3 (Figs. 5 and 6).
DEMO_SCENARIOS = ("quasi-constant", "variable-speed")
#: Files the demo writes in its folder (checked before the first simulation).
OUTPUT_FILES = ("report.md", "demo.json", "fig5-quasi-constant.png", "fig6-variable-speed.png",
                "fig7-spectra.png", "order2-quasi-constant.png", "order2-variable-speed.png")


@dataclasses.dataclass(frozen=True, eq=False)
class DemoResult:
    """What :func:`run_demo` ran and wrote.

    Attributes
    ----------
    runs : dict
        Scenario -> controller -> :class:`~hdtorque.app.scenario.ScenarioRun`.
    tables : dict
        Scenario -> list of :class:`~hdtorque.analysis.comparison.ComparisonRow`.
    figures : list of Path
    report : Path
        ``report.md``.
    json : Path
        ``demo.json``: every row of every table.
    """

    runs: dict
    tables: dict
    figures: list
    report: Path
    json: Path


def demo_configs(config: Config, controllers=DEFAULT_CONTROLLERS) -> dict:
    """Every run's configuration, ``{(scenario, controller): Config}``, validated.

    ``imc`` is added first when missing (the reference of every reduction).
    Each configuration is checked for its size and learned orders before any
    run starts (:mod:`hdtorque.app.preflight`).
    """
    from .preflight import check_scenario_size

    names = list(controllers)
    if "imc" not in names:
        names.insert(0, "imc")
    configs = {(scenario, name): config.replace("scenario", name=scenario)
               .replace("controller", name=name)
               for scenario in DEMO_SCENARIOS for name in names}
    for cfg in configs.values():
        check_scenario_size(cfg)
    return configs


def run_demo(config: Config, out: Path, *, controllers=DEFAULT_CONTROLLERS,
             progress: Callable[[str, str, ScenarioRun], None] | None = None) -> DemoResult:
    """Run both scenarios with every controller, compare them with IMC, write figures and report.

    Parameters
    ----------
    config : Config
        Base configuration; its scenario and controller names are replaced by
        each run's.
    out : Path
        Folder for the figures, ``report.md`` and ``demo.json`` (created).
    controllers : sequence of str
        Controller names; ``imc`` is added first when missing (the reference
        of every reduction).
    progress : callable, optional
        Called as ``progress(scenario, controller, run)`` after each run.
    """
    from ..analysis.comparison import compare_runs
    from .scenario import run_scenario

    configs = demo_configs(config, controllers)
    out = output_dir(Path(out))
    runs: dict = {scenario: {} for scenario in DEMO_SCENARIOS}
    for (scenario, name), cfg in configs.items():
        runs[scenario][name] = run_scenario(cfg)
        if progress is not None:
            progress(scenario, name, runs[scenario][name])
    tables = {scenario: compare_runs(scenario, r) for scenario, r in runs.items()}
    figures = write_figures(runs, out)
    report = write_report(runs, tables, figures, out)
    json_path = atomic_write(out / "demo.json", to_json(
        {s: [r.to_dict() for r in rows] for s, rows in tables.items()}, indent=1))
    return DemoResult(runs, tables, figures, report, json_path)


def write_figures(runs: dict, out: Path) -> list[Path]:
    """Figs. 5-7 (IMC vs DOB-RLC) and the order-2 history of every controller."""
    from ..plots.sim import plot_error_spectra, plot_order_history, plot_tracking

    q, v = runs["quasi-constant"], runs["variable-speed"]
    pick = [n for n in ("imc", "dob-rlc") if n in q]
    return [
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


def write_report(runs: dict, tables: dict, figures, out: Path) -> Path:
    """``report.md``: the actuator and design, one table per scenario, the figures."""
    from ..analysis.comparison import STEADY, markdown_table

    cfg = next(iter(runs["quasi-constant"].values())).config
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
        n = len(runs[scenario]["imc"].revolutions)
        lines += [f"## {scenario} ({n} revolutions; reductions over {STEADY[scenario]})", "",
                  markdown_table(scenario, rows), ""]
    for f in figures:
        lines += [f"![{f.stem}]({f.name})", ""]
    return atomic_write(out / "report.md", "\n".join(lines))
