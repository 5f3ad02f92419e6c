"""Side-by-side comparison of controllers on one scenario: the demo's table."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

__all__ = ["PHASES", "ComparisonRow", "compare_runs", "format_table", "markdown_table"]

#: Phases of each scenario: label -> (first, last) revolution indices (0-based, inclusive;
#: None = to the end). The first revolution is the same for every learning controller.
PHASES = {
    "quasi-constant": {"rev 1": (0, 0), "revs 2-4": (1, 3), "revs 5-end": (4, None)},
    "variable-speed": {"rev 1": (0, 0), "revs 2-5 (accel.)": (1, 4),
                       "revs 6-end (decel.)": (5, None), "revs 3-end": (2, None)},
    "constant-speed": {"rev 1": (0, 0), "revs 2-4": (1, 3), "revs 5-end": (4, None)},
    "speed-steps": {"rev 1": (0, 0), "revs 2-4": (1, 3), "revs 5-end": (4, None)},
}
#: Phase over which reductions are reported (issue's must-show windows).
STEADY = {"quasi-constant": "revs 5-end", "variable-speed": "revs 3-end",
          "constant-speed": "revs 5-end", "speed-steps": "revs 5-end"}


@dataclasses.dataclass(frozen=True)
class ComparisonRow:
    """One controller's numbers on one scenario."""

    controller: str
    order2_by_phase: dict
    reduction_db: float
    other_orders: dict
    rms_error_nm: float
    diverged: bool

    def to_dict(self) -> dict:
        """JSON form."""
        return dataclasses.asdict(self)


def _mean(metrics, key, first, last):
    sel = metrics[first: None if last is None else last + 1]
    if not sel:
        return math.nan
    return float(np.mean([key(m) for m in sel]))


def compare_runs(scenario: str, runs: dict) -> list[ComparisonRow]:
    """Rows for every run, reductions relative to the ``"imc"`` run."""
    phases = PHASES[scenario]
    steady = phases[STEADY[scenario]]
    base = runs["imc"].revolutions
    base2 = _mean(base, lambda m: m.order_amplitude_nm[2], *steady)
    rows = []
    for name, run in runs.items():
        mets = run.revolutions
        by_phase = {p: _mean(mets, lambda m: m.order_amplitude_nm[2], *rng)
                    for p, rng in phases.items()}
        a2 = by_phase[STEADY[scenario]]
        red = 20 * math.log10(a2 / base2) if a2 > 0 and base2 > 0 else math.nan
        others = {str(k): _mean(mets, lambda m, k=k: m.order_amplitude_nm[k], *steady)
                  for k in (1, 3, 4)}
        rms = _mean(mets, lambda m: m.rms_error_nm, *steady)
        rows.append(ComparisonRow(name, by_phase, red, others, rms, run.result.diverged))
    return rows


def _fmt(x, spec=".3f"):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def format_table(scenario: str, rows: list[ComparisonRow]) -> str:
    """Plain-text table for the terminal."""
    phases = list(PHASES[scenario])
    head = (["controller"] + [f"o2 {p}" for p in phases]
            + ["o2 dB vs IMC", "o1", "o3", "o4", "rms"])
    body = [[r.controller] + [_fmt(r.order2_by_phase[p]) for p in phases]
            + [_fmt(r.reduction_db, "+.1f")] + [_fmt(r.other_orders[k]) for k in "134"]
            + [_fmt(r.rms_error_nm)] for r in rows]
    widths = [max(len(row[i]) for row in [head] + body) for i in range(len(head))]
    lines = ["  ".join(h.rjust(w) for h, w in zip(head, widths, strict=True))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)) for row in body]
    return "\n".join(lines)


def markdown_table(scenario: str, rows: list[ComparisonRow]) -> str:
    """GitHub-flavoured Markdown table for the report."""
    phases = list(PHASES[scenario])
    steady = STEADY[scenario]
    head = (["controller"] + [f"order 2, {p} (Nm)" for p in phases]
            + [f"order 2 vs IMC, {steady} (dB)", "order 1 (Nm)", "order 3 (Nm)",
               "order 4 (Nm)", "RMS error (Nm)"])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = ([f"`{r.controller}`" + (" (diverged)" if r.diverged else "")]
                 + [_fmt(r.order2_by_phase[p]) for p in phases] + [_fmt(r.reduction_db, "+.1f")]
                 + [_fmt(r.other_orders[k]) for k in "134"] + [_fmt(r.rms_error_nm)])
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
