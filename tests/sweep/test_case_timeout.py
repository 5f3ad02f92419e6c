"""``--case-timeout``: a case that runs too long is an error row; the sweep goes on."""

import math

from hdtorque.cli import main
from hdtorque.sweep.case import run_case
from hdtorque.sweep.run import make_spec

LONG = "scenario.revolutions=1:100000:2"  # case 0: one revolution; case 1: ~1 min of loop


def test_a_case_over_its_timeout_is_an_error_row():
    spec = make_spec("constant-speed", controllers="imc", vary=[LONG], last=1, case_timeout=0.5)
    (row,) = run_case(spec, spec.case(1))
    assert row["error"].startswith("SimulationTimeout: case ran longer than --case-timeout "
                                   "= 0.5 s (imc: simulation time_limit_s"), row["error"]
    assert math.isnan(row["order2_nm"]) and not row["converged"]


def test_the_sweep_goes_on_past_a_timed_out_case(tmp_path, address):
    out = tmp_path / "t"
    code = main(["sweep", "constant-speed", "-c", "dob-rlc", "--vary", LONG, "--last", "1",
                 "--case-timeout", "3", "--scheduler", address, "--out", str(out)])
    assert code == 0
    import pandas as pd

    df = pd.read_parquet(out / "results.parquet")
    ok, slow = df[df["case"] == 0], df[df["case"] == 1]
    assert len(ok) == len(slow) == 2
    assert ok["error"].isna().all() and ok["order2_nm"].notna().all()
    assert slow["error"].str.contains("--case-timeout = 3 s").all()
    assert slow["error"].str.startswith("SimulationTimeout: case ran longer").all()
