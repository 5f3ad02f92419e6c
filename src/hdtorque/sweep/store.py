"""The result store: ``DIR/results.parquet``, a directory of part files, one per chunk.

Each finished chunk is written to a hidden temporary file and renamed into
place, so a part is either complete or absent whatever interrupts the sweep;
``DIR/sweep.json`` holds what identifies the sweep, so that a rerun with the
same command resumes it (only the missing cases run) and a different sweep is
refused instead of mixed in.
"""

from __future__ import annotations

import json
import os
import uuid
from pathlib import Path

from .._atomic import atomic_write
from ..errors import ConfigError
from .case import ROW_FIELDS
from .spec import key_type

__all__ = ["ResultStore", "schema"]

_FLOAT = ("order1_nm", "order2_nm", "order4_nm", "imc_order2_nm", "reduction_db", "rho_15",
          "wall_s")


def schema(keys):
    """The pyarrow schema of the rows (swept keys typed as their configuration keys)."""
    import pyarrow as pa

    fields = [pa.field("case", pa.int64()), pa.field("controller", pa.string())]
    fields += [pa.field(k, pa.int64() if key_type(k) is int else pa.float64()) for k in keys]
    types = {"diverged": pa.bool_(), "diverged_at_revolution": pa.int64(),
             "converged": pa.bool_(), "error": pa.string(),
             **{f: pa.float64() for f in _FLOAT}}
    fields += [pa.field(f, types[f]) for f in ROW_FIELDS]
    return pa.schema(fields)


class ResultStore:
    """Part files of one sweep under ``out``.

    Parameters
    ----------
    out : Path
        Output folder (created).
    spec : SweepSpec
        The sweep; its identity is written to (or checked against) ``sweep.json``.
    """

    def __init__(self, out, spec):
        self.out = Path(out)
        if self.out.exists() and not self.out.is_dir():
            raise ConfigError(f"--out must be a folder, but {str(self.out)!r} is a file")
        self.parts = self.out / "results.parquet"
        self.manifest = self.out / "sweep.json"
        self.spec = spec
        self.schema = schema(spec.keys)
        self.identity = spec.identity()
        if self.manifest.exists():
            try:
                old = json.loads(self.manifest.read_text())
            except (json.JSONDecodeError, UnicodeDecodeError):
                raise ConfigError(f"{str(self.manifest)!r} is not a sweep manifest") from None
            diff = sorted(k for k in set(old) | set(self.identity)
                          if old.get(k) != self.identity.get(k))
            if diff:
                raise ConfigError(f"--out {str(self.out)!r} holds another sweep (it differs in "
                                  f"{', '.join(diff)}); use a new --out folder")

    def claim(self) -> None:
        """Make the folder this sweep's: its ``sweep.json`` (once), the part files' folder,
        no half-written part file of a killed run. Called when the cases are about to run, so
        that a sweep that never started (an unreachable scheduler) leaves the folder as it was."""
        self.parts.mkdir(parents=True, exist_ok=True)
        for stale in self.parts.glob(".*.tmp"):  # a part file a killed sweep left half-written
            stale.unlink(missing_ok=True)
        if not self.manifest.exists():
            atomic_write(self.manifest, json.dumps(self.identity, indent=1))

    def files(self) -> list[Path]:
        """The complete part files."""
        return sorted(p for p in self.parts.glob("part-*.parquet"))

    def read(self):
        """Every stored row as a DataFrame (sorted by case and controller order)."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        tables = [pq.read_table(p, schema=self.schema) for p in self.files()]
        table = pa.concat_tables(tables) if tables else self.schema.empty_table()
        return _sorted(table.to_pandas(), self.spec.controllers)

    def done(self) -> set[int]:
        """Case numbers whose rows are stored."""
        import pyarrow.parquet as pq

        out: set[int] = set()
        for p in self.files():
            out.update(pq.read_table(p, columns=["case"]).column("case").to_pylist())
        return out

    def write(self, rows: list[dict]) -> Path:
        """Write one chunk's rows as a new part file (atomically)."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.Table.from_pylist(rows, schema=self.schema)
        first = min(r["case"] for r in rows)
        name = f"part-{first:08d}-{uuid.uuid4().hex[:12]}.parquet"
        tmp = self.parts / f".{name}.tmp"
        pq.write_table(table, tmp)
        os.replace(tmp, self.parts / name)
        return self.parts / name


def _sorted(df, controllers):
    import pandas as pd

    if df.empty:
        return df.reset_index(drop=True)
    order = {c: i for i, c in enumerate(controllers)}
    df = df.drop_duplicates(subset=["case", "controller"], keep="first")
    rank = df["controller"].map(order).fillna(len(order))
    df = df.assign(_rank=rank).sort_values(["case", "_rank"], kind="stable")
    return pd.DataFrame(df.drop(columns="_rank")).reset_index(drop=True)
