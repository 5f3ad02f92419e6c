"""``hdtorque stability``: conditions (8), (9) and (15) for a design and the actuator."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from . import app
from .guards import output_files, write_output
from .options import CONFIG, SET, config_from, to_json

__all__ = ["stability_command", "parse_speed_range", "parse_vary"]


def parse_speed_range(text: str):
    """``LO:HI:STEP`` (rev/s) -> speed grid; ``LO:HI`` needs LO == HI, ``V`` is one speed.

    Examples
    --------
    >>> parse_speed_range("10:12:1").tolist()
    [10.0, 11.0, 12.0]
    >>> parse_speed_range("20:20:1").tolist()
    [20.0]
    """
    from ..analysis.stability import speed_grid
    from ..errors import ParameterError

    parts = text.split(":")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ParameterError(f"--speed-rps expects LO:HI:STEP in rev/s, got {text!r}") from None
    if len(vals) == 1:
        return speed_grid(vals[0], vals[0])
    if len(vals) == 2:
        return speed_grid(vals[0], vals[1])
    if len(vals) == 3:
        return speed_grid(*vals)
    raise ParameterError(f"--speed-rps expects LO:HI:STEP in rev/s, got {text!r}")


def parse_vary(items) -> dict:
    """``plant.FIELD=LO:HI:N`` items -> ``{FIELD: (LO, HI, N)}`` for the plant set.

    Examples
    --------
    >>> parse_vary(["plant.motor_inertia=0.2:0.4:5"])
    {'motor_inertia': (0.2, 0.4, 5)}
    """
    from ..errors import ParameterError

    out = {}
    for item in items or []:
        key, sep, rng = item.partition("=")
        if not sep or not key.startswith("plant."):
            raise ParameterError(f"--vary expects plant.FIELD=LO:HI:N, got {item!r}")
        parts = rng.split(":")
        try:
            lo, hi, n = float(parts[0]), float(parts[1]), float(parts[2])
        except (IndexError, ValueError):
            raise ParameterError(f"--vary expects plant.FIELD=LO:HI:N, got {item!r}") from None
        if len(parts) != 3 or not n.is_integer():
            raise ParameterError(f"--vary expects plant.FIELD=LO:HI:N with an integer N, "
                                 f"got {item!r}")
        out[key[len("plant."):]] = (lo, hi, int(n))
    return out


@app.command("stability")
def stability_command(
    controller: str = typer.Option(None, "--controller", "-c",
                                   help="Controller (default: the configuration's, dob-rlc)."),
    config: Path = CONFIG,
    set_: list[str] = SET,
    speed_rps: str = typer.Option("1:100:1", "--speed-rps",
                                  help="Motor speeds LO:HI:STEP, rev/s (LO = HI: one speed)."),
    vary: list[str] = typer.Option(None, "--vary",
                                   help="Plant set: plant.FIELD=LO:HI:N (repeatable); the "
                                        "worst case over the set is reported."),
    lifted: bool = typer.Option(False, "--lifted",
                                help="Also the exact per-revolution map with the transients "
                                     "of the weight updates (Fourier forms)."),
    json_out: bool = typer.Option(False, "--json", help="Print only a JSON object."),
    plot: bool = typer.Option(False, "--plot", help="Write stability plots (to --out, "
                                                    "default out/)."),
    out: Path = typer.Option(None, "--out", help="Directory for stability.json and plots."),
) -> None:
    """Robust stability conditions (8), (9), (15) of the paper on the linearized actuator."""
    from ..app.stability import scenario_stability

    extra = {}
    if controller is not None:
        extra["controller.name"] = json.dumps(controller)
    cfg = config_from(config, set_, **extra)
    speeds = parse_speed_range(speed_rps)
    plants = parse_vary(vary) or None
    if plants:
        from ..analysis.loop_models import check_plant_grid

        check_plant_grid(plants)
    json_file = output_files(out, ["stability.json"])
    if plot:  # checked now, written after the analysis
        target = output_files(out or Path("out"), [f"stability-{cfg.controller.name}.png"])[0]
    result = scenario_stability(cfg, speeds_rps=speeds, vary=plants, lifted=lifted)
    report, data, lifted_rho = result.report, result.data, result.lifted
    if json_file:
        write_output(json_file[0], to_json(data, indent=1))
    if plot:
        from ..plots.stability import plot_stability

        plot_stability(report, target, lifted=lifted_rho, convergence=result.convergence)
        if not json_out:
            typer.echo(f"wrote {target}")
    if json_out:
        typer.echo(to_json(data))
        return
    _print_text(report, data, lifted_rho)


def _print_text(report, data, lifted_rho) -> None:
    plants = report.plants
    head = plants[0].label if len(plants) == 1 else f"{len(plants)} plants (worst case)"
    typer.echo(f"stability of {report.controller} on {head}, scenario {data['scenario']}")
    if len(plants) > 1:
        for p, c8, c15 in zip(plants, report.condition_8,
                              report.condition_15 or [None] * len(plants), strict=True):
            line = f"  {p.label}: (8) {'holds' if c8.holds and c8.holds_discrete else 'FAILS'}"
            if c15 is not None:
                line += "".join(f", (15) order {m:g} converges {_ranges_text(r)}"
                                for m, r in c15.converging_speed_ranges.items())
            typer.echo(line)
    w8 = report.worst_8
    typer.echo(w8.message())
    typer.echo(f"  continuous vs discrete: largest root shift {w8.max_root_shift:.3g} rad/s")
    if "note" in data:
        typer.echo(f"  note: {data['note']}")
    w9 = report.worst_9
    if w9 is not None:
        extra = (" (law (6) without filter; the Fourier form needs only (15))"
                 if report.condition_15 else "")
        typer.echo(w9.message() + extra)
    if report.condition_15:
        rows = data["condition_15"]
        typer.echo("condition (15): rho_m = |1 - K Q_do H(j m |v|)| per revolution "
                   "(discrete realizations; continuous in brackets)")
        typer.echo(" speed(rps)  order  freq(Hz)      rho  (contin.)  holds  revs(-20dB)"
                   + ("  rho_lifted" if lifted_rho is not None else ""))
        for row in rows:
            revs = row["revolutions_20db"]
            line = (f" {row['speed_rps']:10.3f}  {row['order']:5g}  {row['frequency_hz']:8.2f}  "
                    f"{row['rho']:7.4f}  ({row['rho_continuous']:7.4f})  "
                    f"{'yes' if row['holds'] else 'NO':>5s}  {revs if revs else '-':>11}")
            if "rho_lifted" in row:
                line += f"  {row['rho_lifted']:10.4f}"
            typer.echo(line)
        typer.echo(f"  continuous vs discrete: max |rho - rho_cont| = "
                   f"{data['condition_15_max_difference']:.4f}")
        for m, r in report.worst_ranges().items():
            typer.echo(f"converging speed range, order {m:g}: {_ranges_text(r)}")
    if "run_convergence" in data:
        _print_convergence(data["run_convergence"])
    typer.echo("verdict: " + ("all applicable conditions hold" if report.holds
                              else "a condition FAILS (see above)"))


def _print_convergence(conv) -> None:
    rows = conv["rows"]
    if not rows:
        return
    r0 = rows[0]
    typer.echo(f"within the run ({r0['revolutions']} revolutions, the last {r0['window']}; "
               f"nominal actuator on the {conv['load']} load, the scenario's speed drift; "
               f"learner without supervisor): converges when the order-"
               f"{r0['order'] if r0['order'] is not None else 2} amplitude is <= "
               f"{r0['target_ratio']:g} x IMC's")
    typer.echo(" speed(rps)  rho_first  rho_last  dv/rev(rps)  |dw*/dv|(Nm/rps)  drift floor"
               "  ratio  revs needed  verdict")
    for r in rows:
        rho = (f"{r['rho_first']:9.3f}  {r['rho_last']:8.3f}" if r["rho_first"] is not None
               else f"{'-':>9s}  {'-':>8s}")
        floor = f"{r['drift_floor_last']:11.3f}" if r["drift_floor_last"] is not None else \
            f"{'-':>11s}"
        need = r["revolutions_needed"] if r["revolutions_needed"] is not None else "-"
        ratio = f"{r['ratio_to_imc']:5.2f}" if r["order"] is not None else f"{'-':>5s}"
        typer.echo(f" {r['speed_rps']:10.3f}  {rho}  {r['speed_change_per_revolution_rps']:11.4f}"
                   f"  {r['ripple_sensitivity_nm_per_rps']:16.4f}  {floor}  {ratio}  "
                   f"{need!s:>11}  {r['verdict']}")


def _ranges_text(ranges) -> str:
    if not ranges:
        return "nowhere in the range"
    return ", ".join(f"{lo:.4g}-{hi:.4g} rps" for lo, hi in ranges)
