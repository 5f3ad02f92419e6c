"""``hdtorque simulate SCENARIO``."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from . import app
from .guards import exit_diverged, output_files, warn, write_output
from .options import CONFIG, SET, config_from, to_json

__all__ = ["simulate_command"]


@app.command("simulate")
def simulate_command(
    scenario: str = typer.Argument(..., help="quasi-constant, variable-speed, constant-speed "
                                             "or speed-steps."),
    controller: str = typer.Option(None, "--controller", "-c",
                                   help="imc, dob-rlc, dob-rlc-memory, rlc-error, dob-feedback, "
                                        "dob-afc, dob-rlc-pc (default: the configuration's)."),
    config: Path = CONFIG,
    set_: list[str] = SET,
    json_out: bool = typer.Option(False, "--json", help="Print only a JSON object."),
    out: Path = typer.Option(None, "--out", help="Directory for result.json and plots."),
    plot: bool = typer.Option(False, "--plot", help="Write Fig. 5/6-style PNGs (to --out, "
                                                    "default out/)."),
    trace: bool = typer.Option(False, "--trace", help="Record every sample (memory grows with "
                                                      "the run; implied by --plot)."),
) -> None:
    """Simulate a scenario on the physical actuator model."""
    from ..app.checks import scenario_warnings
    from ..app.preflight import check_scenario_size, nyquist_warnings
    from ..app.scenario import build_scenario, run_scenario
    from ..sim.run import prepare_compile

    extra = {"scenario.name": json.dumps(scenario)}
    if controller is not None:
        extra["controller.name"] = json.dumps(controller)
    cfg = config_from(config, set_, **extra)
    result_file = output_files(out, ["result.json"])
    if plot:  # checked now, written after the run
        target = output_files(out or Path("out"), [f"{scenario}-{cfg.controller.name}.png"])[0]
    check_scenario_size(cfg)
    warn(nyquist_warnings(cfg))
    built = build_scenario(cfg)
    prepare_compile(built.design)  # a cold compile's second process runs during the checks
    warn(scenario_warnings(built))
    run = run_scenario(built, trace=trace or plot)
    data = run.to_dict()
    warn(data["warnings"])  # what the safe runtime held back (a saturated or faulting loop)
    if result_file:
        write_output(result_file[0], to_json(data, indent=1))
    if plot:
        from ..plots.sim import plot_tracking

        plot_tracking({run.design.name: run}, target,
                      title=f"{scenario}, {run.design.name}")
        if not json_out:
            typer.echo(f"wrote {target}")
    if json_out:
        typer.echo(to_json(data))
    else:
        _print_text(scenario, run)
    if run.result.diverged:
        exit_diverged(f"the simulation diverged in revolution {run.diverged_at_revolution} "
                      f"(|y| or |u| beyond the simulator's limit)")


def _print_text(scenario, run) -> None:
    typer.echo(f"{scenario} with {run.design.name}: {len(run.revolutions)} revolutions, "
               f"{run.result.sim_time_s:.3f} s simulated in {run.result.wall_s * 1e3:.1f} ms "
               f"({run.result.real_time_factor:.0f}x real time)"
               + (f", DIVERGED in revolution {run.diverged_at_revolution}"
                  if run.result.diverged else ""))
    lines = [" rev  speed(rps)  " + "  ".join(f"order{m}(Nm)" for m in range(1, 7)) + "  rms(Nm)"]
    for m in run.revolutions:
        amps = "  ".join(f"{m.order_amplitude_nm[k]:10.4f}" for k in range(1, 7))
        lines.append(f"{m.index + 1:4d}  {m.mean_speed_rps:9.3f}  {amps}  {m.rms_error_nm:7.4f}")
    typer.echo("\n".join(lines))  # one write: a line per echo cost 0.1 ms per revolution

