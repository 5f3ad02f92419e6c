"""``hdtorque sweep SCENARIO``: grid and Monte-Carlo sweeps of ``simulate`` runs on Dask."""

from __future__ import annotations

from pathlib import Path

import typer

from . import app
from .options import CONFIG, SET, output_dir, to_json

__all__ = ["sweep_command"]


@app.command("sweep")
def sweep_command(
    scenario: str = typer.Argument(..., help="quasi-constant, variable-speed, constant-speed "
                                             "or speed-steps."),
    controller: str = typer.Option("dob-rlc", "--controller", "-c",
                                   help="Learning controllers, comma-separated (IMC always "
                                        "runs too, as each case's reference)."),
    vary: list[str] = typer.Option(None, "--vary",
                                   help="Grid axis KEY=LO:HI:N (repeatable: the Cartesian "
                                        "grid); numeric plant., scenario., controller. keys."),
    sample: list[str] = typer.Option(None, "--sample",
                                     help="Sampled key KEY=uniform:LO:HI or KEY=normal:MEAN:SD "
                                          "(repeatable), --n samples per grid point."),
    n: int = typer.Option(1, "--n", help="Samples per grid point (case numbers extend with N)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the samples."),
    last: int = typer.Option(5, "--last", help="Revolutions averaged at the end of each run."),
    config: Path = CONFIG,
    set_: list[str] = SET,
    case_timeout: float = typer.Option(None, "--case-timeout", metavar="S",
                                       help="Seconds a case may run; a longer (or hung) "
                                            "case gets an error row and the sweep goes on."),
    workers: int = typer.Option(None, "--workers",
                                help="Local cluster: worker processes (default: the cores)."),
    scheduler: str = typer.Option(None, "--scheduler",
                                  help="Run on the Dask cluster at tcp://HOST:PORT."),
    out: Path = typer.Option(Path("out/sweep"), "--out",
                             help="Folder of results.parquet, summary.md and plots; a rerun "
                                  "resumes there."),
    json_out: bool = typer.Option(False, "--json", help="Print only the summary as JSON."),
) -> None:
    """Run a scenario over a grid and/or Monte-Carlo sample of keys (each case a `simulate`)."""
    from ..sweep.run import execute, make_spec, write_outputs
    from ..sweep.summary import summary_text

    spec = make_spec(scenario, controllers=controller, vary=vary, sample=sample, n=n, seed=seed,
                     last=last, overrides=set_ or (), config=config,
                     case_timeout=case_timeout)
    output_dir(out)
    try:
        df, _ = execute(spec, workers=workers, scheduler=scheduler, out=out, progress=True)
    except KeyboardInterrupt:
        typer.echo(f"hdtorque: sweep interrupted; the finished chunks are in "
                   f"{out / 'results.parquet'}: the same command resumes", err=True)
        raise
    summary = write_outputs(df, spec, out)
    if json_out:
        typer.echo(to_json(summary))
        return
    typer.echo(summary_text(summary))
    typer.echo(f"wrote {out / 'results.parquet'}, {out / 'summary.md'}, "
               f"{out / 'reduction_hist.png'}"
               + (f", {out / 'heatmap.png'}" if len(spec.keys) == 2 else ""))
