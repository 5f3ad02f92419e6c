"""Range, order and complex-number formatting of the stability results' tables and JSON."""

from __future__ import annotations

import numpy as np

__all__ = ["intersect_ranges", "order_key", "ranges_json", "complex_pairs", "nan_list",
           "format_complex"]


def intersect_ranges(a, b):
    """Pairwise intersection of two lists of (lo, hi) ranges."""
    out = []
    for lo1, hi1 in a:
        for lo2, hi2 in b:
            lo, hi = max(lo1, lo2), min(hi1, hi2)
            if lo <= hi:
                out.append((lo, hi))
    return out


def order_key(m, *, num=False):
    """An order as a JSON key: ``'2'`` for 2.0 (``num``: the number 2), ``'1.5'`` otherwise."""
    if float(m).is_integer():
        return int(m) if num else str(int(m))
    return float(m) if num else str(m)


def ranges_json(ranges: dict) -> dict:
    """Order -> list of (lo, hi) as JSON: order keys, [lo, hi] lists."""
    return {order_key(m): [[float(lo), float(hi)] for lo, hi in r] for m, r in ranges.items()}


def complex_pairs(values) -> list:
    """Complex values as [re, im] pairs."""
    return [[float(np.real(x)), float(np.imag(x))] for x in np.asarray(values, complex)]


def nan_list(values) -> list:
    """Floats as a list, None where not finite (JSON has no NaN)."""
    return [None if not np.isfinite(x) else float(x) for x in np.asarray(values, float)]


def format_complex(x) -> str:
    """A complex number in 4 significant digits, the real part alone when real."""
    x = complex(x)
    if abs(x.imag) < 1e-9 * max(1.0, abs(x)):
        return f"{x.real:.4g}"
    return f"{x.real:.4g}{x.imag:+.4g}j"
