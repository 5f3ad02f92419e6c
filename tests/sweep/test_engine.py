"""run_sweep on a real LocalCluster: rows, equality with simulate, store, resume, errors."""

import json
import math
import random

import numpy as np
import pandas as pd
import pytest

from hdtorque.cli import main
from hdtorque.errors import ConfigError
from hdtorque.sweep import run_sweep
from hdtorque.sweep.engine import LOCAL_CONFIG, MAX_CHUNK, chunk_sizes
from hdtorque.sweep.spec import parse_sample_item

SHORT = ["scenario.revolutions=3"]
SAMPLE = ["plant.stiffness_scale=uniform:0.9:1.1", "plant.inertia_scale=uniform:0.9:1.1"]


@pytest.fixture(scope="module")
def small(cluster, tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    df = run_sweep("quasi-constant", controllers="dob-rlc", sample=SAMPLE, n=3, seed=11,
                   last=2, overrides=SHORT, scheduler=cluster.scheduler_address, out=out)
    return df, out


def test_rows_and_columns(small):
    df, _ = small
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == [
        "case", "controller", "plant.stiffness_scale", "plant.inertia_scale", "diverged",
        "diverged_at_revolution", "order1_nm", "order2_nm", "order4_nm", "imc_order2_nm",
        "reduction_db", "rho_15", "converged", "wall_s", "error"]
    assert list(df["case"]) == [0, 0, 1, 1, 2, 2]
    assert list(df["controller"]) == ["imc", "dob-rlc"] * 3
    assert df["error"].isna().all() and df["converged"].all()
    imc = df[df["controller"] == "imc"]
    rlc = df[df["controller"] == "dob-rlc"]
    np.testing.assert_array_equal(imc["imc_order2_nm"], imc["order2_nm"])
    np.testing.assert_array_equal(rlc["imc_order2_nm"].to_numpy(), imc["order2_nm"].to_numpy())
    np.testing.assert_allclose(rlc["reduction_db"], 20 * np.log10(
        rlc["order2_nm"].to_numpy() / imc["order2_nm"].to_numpy()), rtol=1e-12)
    assert (rlc["reduction_db"] < -3).all()  # learning reduces order 2 already in 3 revolutions
    assert imc["rho_15"].isna().all()
    assert ((rlc["rho_15"] > 0) & (rlc["rho_15"] < 1)).all()
    # every plant differs, the samples are those of (seed, index)
    draw = parse_sample_item(SAMPLE[0])
    assert list(imc["plant.stiffness_scale"]) == [draw.value(11, i) for i in range(3)]
    assert imc["order2_nm"].nunique() == 3


def test_random_row_equals_simulate(small, capsys):
    df, _ = small
    row = df.iloc[random.randrange(len(df))]
    argv = ["simulate", "quasi-constant", "-c", row["controller"], "--json", "--set", SHORT[0]]
    for key in ("plant.stiffness_scale", "plant.inertia_scale"):
        argv += ["--set", f"{key}={float(row[key])!r}"]
    argv += ["--set", f"plant.seed={1 + int(row['case'])}"]
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    revs = d["revolutions"][-2:]
    for m in (1, 2, 4):
        assert row[f"order{m}_nm"] == np.mean([r["order_amplitude_nm"][str(m)] for r in revs])
    assert row["diverged"] == d["diverged"]


def test_every_row_equals_its_run(small):
    """All rows (a worker reuses its designs across cases) equal run_scenario of the config."""
    from hdtorque.app.scenario import run_scenario
    from hdtorque.config import load_config

    df, _ = small
    for _, row in df.iterrows():
        items = [*SHORT, *(f"{k}={float(row[k])!r}" for k in ("plant.stiffness_scale",
                                                               "plant.inertia_scale")),
                 f"plant.seed={1 + int(row['case'])}", "scenario.name=\"quasi-constant\"",
                 f"controller.name=\"{row['controller']}\""]
        run = run_scenario(load_config(None, items))
        revs = run.revolutions[-2:]
        assert row["order2_nm"] == np.mean([r.order_amplitude_nm[2] for r in revs])


def test_resume_runs_only_missing_cases(small, cluster):
    df, out = small
    parts = sorted((out / "results.parquet").glob("part-*.parquet"))
    df2 = run_sweep("quasi-constant", controllers="dob-rlc", sample=SAMPLE, n=3, seed=11,
                    last=2, overrides=SHORT, scheduler=cluster.scheduler_address, out=out)
    assert sorted((out / "results.parquet").glob("part-*.parquet")) == parts  # nothing ran
    pd.testing.assert_frame_equal(df, df2)
    # a larger --n extends: the first 3 cases are kept, only case 3 runs
    df3 = run_sweep("quasi-constant", controllers="dob-rlc", sample=SAMPLE, n=4, seed=11,
                    last=2, overrides=SHORT, scheduler=cluster.scheduler_address, out=out)
    new = sorted(set((out / "results.parquet").glob("part-*.parquet")) - set(parts))
    assert len(new) == 1 and pd.read_parquet(new[0])["case"].tolist() == [3, 3]
    pd.testing.assert_frame_equal(df3.iloc[:6], df)
    assert not df3.duplicated(["case", "controller"]).any()
    # a smaller --n in that folder is its first cases: nothing runs, case 3 is not its own
    df2 = run_sweep("quasi-constant", controllers="dob-rlc", sample=SAMPLE, n=2, seed=11,
                    last=2, overrides=SHORT, scheduler=cluster.scheduler_address, out=out)
    pd.testing.assert_frame_equal(df2, df.iloc[:4])


def test_another_sweep_in_the_same_folder_is_refused(small, cluster):
    _, out = small
    with pytest.raises(ConfigError, match="holds another sweep .*seed"):
        run_sweep("quasi-constant", controllers="dob-rlc", sample=SAMPLE, n=3, seed=12,
                  last=2, overrides=SHORT, scheduler=cluster.scheduler_address, out=out)


def test_invalid_case_is_an_error_row(cluster):
    df = run_sweep("constant-speed", controllers="dob-rlc", vary={"plant.inertia_scale": (
        -0.5, 1.0, 2)}, overrides=["scenario.revolutions=2"], last=1,
        scheduler=cluster.scheduler_address)
    bad, good = df[df["case"] == 0], df[df["case"] == 1]
    assert bad["error"].str.contains("plant.inertia_scale must be > 0").all()
    assert bad["order2_nm"].isna().all() and not bad["converged"].any()
    assert good["error"].isna().all() and good["converged"].all()
    assert math.isfinite(good["reduction_db"].iloc[1])


@pytest.mark.parametrize("cases,workers", [(1, 1), (7, 2), (120, 1), (120, 2), (1000, 2),
                                           (999, 3)])
def test_chunks_cover_the_cases_and_shrink(cases, workers):
    sizes = chunk_sizes(cases, workers)
    assert sum(sizes) == cases and min(sizes) >= 1 and max(sizes) <= MAX_CHUNK
    assert sizes == sorted(sizes, reverse=True)  # the large chunks first
    assert sizes[-1] == 1  # the sweep ends on single cases: the workers finish together
    assert len(sizes) < cases / 2 + 4  # few tasks


def test_local_cluster_runs_with_its_settings(cluster):
    """The workers of the local cluster got LOCAL_CONFIG (profiler off, rare monitors)."""
    import dask
    from distributed import Client

    with Client(cluster) as client:
        seen = client.run(lambda: {k: dask.config.get(k) for k in LOCAL_CONFIG})
    assert len(seen) == 2 and all(v == LOCAL_CONFIG for v in seen.values())


def test_a_worker_compiles_in_one_process(cluster):
    """A cold compile inside a worker's task does not split (hdtorque.sim.split_compile): the
    cluster's workers use the cores already."""
    from distributed import Client

    def jobs_without_the_variable():
        import os

        from hdtorque.sim.split_compile import ENV_JOBS, compile_jobs

        saved = os.environ.pop(ENV_JOBS, None)  # (the suite sets it: see tests/conftest.py)
        try:
            return compile_jobs(), len(os.sched_getaffinity(0))
        finally:
            if saved is not None:
                os.environ[ENV_JOBS] = saved

    with Client(cluster) as client:
        jobs, cores = client.submit(jobs_without_the_variable, pure=False).result()
    if cores < 2:
        pytest.skip("a worker on one core compiles in one process anyway")
    assert jobs == 1
