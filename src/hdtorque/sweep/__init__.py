"""Grid and Monte-Carlo sweeps of ``hdtorque simulate`` runs on Dask.

``from hdtorque.sweep import run_sweep``: every case is one ``simulate`` run per
controller (IMC always among them); the rows stream to a parquet store that a
rerun resumes. pandas, pyarrow and dask are imported by this package only.
"""

from .run import run_sweep
from .spec import MAX_CASES, Axis, Case, Draw, SweepSpec
from .summary import summarize

__all__ = ["run_sweep", "SweepSpec", "Axis", "Draw", "Case", "MAX_CASES", "summarize"]
