"""``run_sweep``: a grid and Monte-Carlo sweep of ``hdtorque simulate`` runs on Dask."""

from __future__ import annotations

import time
from pathlib import Path

from ..errors import ConfigError
from .spec import Axis, Draw, SweepSpec, parse_sample_item, parse_vary_item

__all__ = ["run_sweep", "make_spec", "write_outputs"]


def make_spec(scenario: str, *, controllers=("dob-rlc",), vary=None, sample=None, n: int = 1,
              seed: int = 0, last: int = 5, overrides=(), config=None,
              case_timeout: float | None = None) -> SweepSpec:
    """A validated :class:`SweepSpec` from the arguments of :func:`run_sweep`."""
    if isinstance(controllers, str):
        controllers = controllers.split(",")
    grid = [_axis(k, v) for k, v in _items(vary)]
    samples = [_draw(k, v) for k, v in _items(sample)]
    return SweepSpec(scenario=scenario, controllers=tuple(controllers), grid=tuple(grid),
                     samples=tuple(samples), n=n, seed=seed, last=last,
                     overrides=tuple(overrides or ()),
                     config_file=None if config is None else str(config),
                     case_timeout=case_timeout)


def _items(spec):
    if spec is None:
        return []
    if isinstance(spec, dict):
        return list(spec.items())
    return [(None, s) for s in spec]


def _axis(key, value) -> Axis:
    if isinstance(value, Axis):
        return value
    if key is None:
        return parse_vary_item(value)
    try:
        lo, hi, n = value
    except (TypeError, ValueError):
        raise ConfigError(f"vary[{key!r}] must be (lo, hi, n), got {value!r}") from None
    return Axis(key, float(lo), float(hi), n)


def _draw(key, value) -> Draw:
    if isinstance(value, Draw):
        return value
    if key is None:
        return parse_sample_item(value)
    try:
        dist, a, b = value
    except (TypeError, ValueError):
        raise ConfigError(f"sample[{key!r}] must be (distribution, a, b), got {value!r}") from None
    return Draw(key, str(dist), float(a), float(b))


def run_sweep(scenario: str, *, controllers=("dob-rlc",), vary=None, sample=None, n: int = 1,
              seed: int = 0, last: int = 5, overrides=(), config=None,
              case_timeout: float | None = None, workers: int | None = None,
              scheduler: str | None = None, out=None, progress: bool = False):
    """Run every case of a sweep (each an ``hdtorque simulate`` run) and return the rows.

    Parameters
    ----------
    scenario : str
        ``quasi-constant``, ``variable-speed``, ``constant-speed`` or ``speed-steps``.
    controllers : sequence of str or str
        Learning controllers (``"dob-rlc,dob-rlc-pc"`` or a list); IMC always
        runs too, first, as the reference of each case.
    vary : dict or list, optional
        The grid: ``{"plant.stiffness_scale": (0.9, 1.1, 3)}`` or
        ``["plant.stiffness_scale=0.9:1.1:3"]``; numeric ``plant.``,
        ``scenario.`` and ``controller.`` keys.
    sample : dict or list, optional
        Monte-Carlo keys: ``{"plant.inertia_scale": ("uniform", 0.9, 1.1)}``,
        ``("normal", mean, sd)``, or ``["KEY=uniform:LO:HI"]``.
    n : int
        Samples per grid point (without ``sample``: repetitions, each with its
        own noise seed).
    seed : int
        Seed of the samples; case ``c``'s values depend only on (seed, c).
    last : int
        Revolutions averaged at the end of each run.
    overrides : sequence of str
        ``--set section.key=value`` items for every case.
    config : str or Path, optional
        TOML configuration for every case.
    case_timeout : float, optional
        Wall-clock seconds a case's simulations may take (all its controllers'
        runs together); a case that runs longer (or hangs) gets an ``error`` row
        (``SimulationTimeout: ...``) for each controller not done, as an
        invalid case does, and the sweep goes on.
    workers : int, optional
        Local cluster size (default: the cores).
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://HOST:PORT``).
    out : str or Path, optional
        Folder of ``results.parquet`` (part files); a rerun with the same
        arguments resumes: only missing cases run.
    progress : bool
        Show a progress bar on stderr.

    Returns
    -------
    pandas.DataFrame
        One row per case and controller: ``case``, ``controller``, the swept
        keys, ``diverged``, ``diverged_at_revolution``, ``order1_nm``,
        ``order2_nm``, ``order4_nm`` (means over the last revolutions),
        ``imc_order2_nm``, ``reduction_db``, ``rho_15``, ``converged``,
        ``wall_s``, ``error``.

    Raises
    ------
    ConfigError
        Unknown or non-numeric key, unknown distribution, n < 1, too many cases,
        an invalid configuration, a case timeout <= 0, an unreachable scheduler.
    """
    spec = make_spec(scenario, controllers=controllers, vary=vary, sample=sample, n=n,
                     seed=seed, last=last, overrides=overrides, config=config,
                     case_timeout=case_timeout)
    df, _ = execute(spec, workers=workers, scheduler=scheduler, out=out, progress=progress)
    return df


def execute(spec: SweepSpec, *, workers=None, scheduler=None, out=None, progress=False):
    """Run the missing cases of ``spec``; returns (all rows, cases run now)."""
    from .engine import connect, run_chunks
    from .store import ResultStore, _sorted, schema

    store = ResultStore(out, spec) if out is not None else None
    done = store.done() if store is not None else set()
    todo = [i for i in range(spec.cases_total) if i not in done]
    rows_mem: list[dict] = []

    def on_rows(rows):
        if store is not None:
            store.write(rows)
        else:
            rows_mem.extend(rows)

    ran = 0
    if todo:
        with connect(workers=workers, scheduler=scheduler) as client, \
                _progress(progress, len(todo), len(done)) as tick:
            if store is not None:
                store.claim()
            ran = run_chunks(client, spec, todo, on_rows, progress=tick)
    if store is not None:  # (a folder of a larger --n holds more: this sweep is its first cases)
        df = store.read()
        return df[df["case"] < spec.cases_total].reset_index(drop=True), ran
    import pyarrow as pa

    table = pa.Table.from_pylist(rows_mem, schema=schema(spec.keys))
    return _sorted(table.to_pandas(), spec.controllers), ran


class _progress:
    """A rich progress bar on stderr: cases done, cases/s, time left."""

    def __init__(self, enabled: bool, total: int, already: int):
        self.enabled = enabled
        self.total = total
        self.already = already

    def __enter__(self):
        if not self.enabled:
            return None
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            ProgressColumn,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )
        from rich.text import Text

        t0 = time.perf_counter()

        class Rate(ProgressColumn):
            def render(self, task):
                dt = time.perf_counter() - t0
                return Text(f"{task.completed / dt if dt > 0 else 0.0:.1f} cases/s")

        self.bar = Progress(TextColumn("cases"), BarColumn(), MofNCompleteColumn(), Rate(),
                            TextColumn("elapsed"), TimeElapsedColumn(), TextColumn("left"),
                            TimeRemainingColumn(),
                            console=Console(stderr=True), transient=False,
                            refresh_per_second=2)  # 10 (the default): ~1 % of a core
        self.bar.start()
        label = f"resuming: {self.already} done" if self.already else "sweep"
        self.task = self.bar.add_task(label, total=self.total)
        return lambda done, total: self.bar.update(self.task, completed=done)

    def __exit__(self, *exc):
        if self.enabled:
            self.bar.stop()
        return False


def write_outputs(df, spec, out) -> dict:
    """``summary.md``, ``reduction_hist.png`` and (two swept keys) ``heatmap.png`` in ``out``."""
    from ..plots.sweep import plot_heatmap, plot_reduction_hist
    from .summary import summarize, summary_markdown

    out = Path(out)
    summary = summarize(df, spec)
    (out / "summary.md").write_text(summary_markdown(summary))
    learners = [c for c in spec.controllers if c != "imc"]
    plot_reduction_hist(df, learners, out / "reduction_hist.png",
                        title=f"{spec.scenario}: order-2 reduction against IMC")
    if len(spec.keys) == 2 and learners:
        plot_heatmap(df, spec.keys, learners, out / "heatmap.png",
                     title=f"{spec.scenario}: order-2 reduction against IMC (dB)",
                     grid_keys={a.key for a in spec.grid})
    return summary
