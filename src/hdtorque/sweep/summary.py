"""Summary of a sweep's rows: per controller, the converged fraction, percentiles, worst cases.

converged = not diverged and no supervisor reset (and no error). The
reduction percentiles are over the converged cases of the controller; the
worst cases are the non-converged first, then the smallest reductions against
IMC (for IMC itself: the largest order-2 amplitudes).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["summarize", "summary_markdown", "summary_text", "PERCENTILES"]

PERCENTILES = (5, 50, 95)
_WORST = 5


def _f(x):
    if x is None:
        return None
    try:
        v = float(x)
    except (TypeError, ValueError):
        return x
    return v if math.isfinite(v) else None


def summarize(df, spec) -> dict:
    """``{"cases", "per_controller": {name: {...}}}`` of a sweep's rows (the ``--json`` output)."""
    out = {"scenario": spec.scenario, "cases": int(df["case"].nunique()) if len(df) else 0,
           "keys": list(spec.keys), "per_controller": {}}
    for name in spec.controllers:
        d = df[df["controller"] == name]
        conv = d["converged"].fillna(False).astype(bool)
        red = d.loc[conv, "reduction_db"].to_numpy(float)
        red = red[np.isfinite(red)]
        pct = ({str(p): float(np.percentile(red, p)) for p in PERCENTILES} if red.size
               else {str(p): None for p in PERCENTILES})
        metric = "order2_nm" if name == "imc" else "reduction_db"
        score = d[metric].to_numpy(float)
        score = np.where(np.isfinite(score), score, np.inf)
        order = np.lexsort((-score, conv.to_numpy()))  # not converged first, then the worst
        worst = []
        for i in order[:_WORST]:
            row = d.iloc[int(i)]
            case = spec.case(int(row["case"]))
            item = {"case": int(row["case"]), **{k: _f(row[k]) for k in spec.keys},
                    "converged": bool(row["converged"]) if row["converged"] is not None else False,
                    "diverged": None if row["diverged"] is None else bool(row["diverged"]),
                    "order2_nm": _f(row["order2_nm"]), "imc_order2_nm": _f(row["imc_order2_nm"]),
                    "reduction_db": _f(row["reduction_db"]), "rho_15": _f(row["rho_15"]),
                    "error": row["error"] if isinstance(row["error"], str) else None,
                    "command": spec.command(case, name)}
            worst.append(item)
        out["per_controller"][name] = {
            "cases": int(len(d)),
            "converged_fraction": float(conv.mean()) if len(d) else None,
            "errors": int(d["error"].notna().sum()),
            "reduction_db_percentiles": pct,
            "order2_nm_median": _f(np.nanmedian(d["order2_nm"].to_numpy(float)))
            if d["order2_nm"].notna().any() else None,
            "worst": worst}
    return out


def _num(x, fmt="{:.2f}"):
    return "-" if x is None else fmt.format(x)


def summary_text(summary: dict) -> str:
    """The table printed on stdout."""
    lines = [f"sweep of {summary['scenario']}: {summary['cases']} cases"
             + (f" over {', '.join(summary['keys'])}" if summary["keys"] else ""),
             f"{'controller':<16}{'cases':>7}{'converged':>11}{'errors':>8}"
             f"{'red. 5%':>10}{'50%':>8}{'95%':>8}  (dB vs IMC)"]
    for name, s in summary["per_controller"].items():
        p = s["reduction_db_percentiles"]
        frac = s["converged_fraction"]
        lines.append(f"{name:<16}{s['cases']:>7}{_num(frac and 100 * frac, '{:.1f} %'):>11}"
                     f"{s['errors']:>8}{_num(p['5']):>10}{_num(p['50']):>8}{_num(p['95']):>8}")
    for name, s in summary["per_controller"].items():
        if name == "imc" or not s["worst"]:
            continue
        lines.append(f"worst cases of {name}:")
        for w in s["worst"]:
            what = (w["error"] or ("diverged" if w["diverged"] else
                                   f"{_num(w['reduction_db'])} dB"))
            lines.append(f"  case {w['case']}: {what}   {w['command']}")
    return "\n".join(lines)


def summary_markdown(summary: dict) -> str:
    """``summary.md``: the table, the percentiles and the worst cases with their commands."""
    lines = [f"# Sweep of {summary['scenario']}", "",
             f"{summary['cases']} cases" + (f", swept keys: {', '.join(summary['keys'])}"
                                            if summary["keys"] else "") + ".", "",
             "converged = not diverged and no supervisor reset; reduction = order 2 over the "
             "last revolutions against IMC on the same plant, percentiles over converged cases.",
             "", "| controller | cases | converged | errors | reduction 5 % (dB) | 50 % | 95 % |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for name, s in summary["per_controller"].items():
        p = s["reduction_db_percentiles"]
        frac = s["converged_fraction"]
        lines.append(f"| {name} | {s['cases']} | {_num(frac and 100 * frac, '{:.1f} %')} | "
                     f"{s['errors']} | {_num(p['5'])} | {_num(p['50'])} | {_num(p['95'])} |")
    for name, s in summary["per_controller"].items():
        lines += ["", f"## Worst cases of {name}", "",
                  "| case | converged | order 2 (Nm) | reduction (dB) | rho_15 | reproduce |",
                  "| ---: | --- | ---: | ---: | ---: | --- |"]
        for w in s["worst"]:
            lines.append(f"| {w['case']} | {'yes' if w['converged'] else 'no'} | "
                         f"{_num(w['order2_nm'], '{:.4f}')} | {_num(w['reduction_db'])} | "
                         f"{_num(w['rho_15'], '{:.3f}')} | `{w['command']}`"
                         + (f" ({w['error']})" if w["error"] else "") + " |")
    return "\n".join(lines) + "\n"
