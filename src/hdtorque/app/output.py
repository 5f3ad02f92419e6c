"""Output folders and strict JSON, shared by the reports and the command line."""

from __future__ import annotations

import json
import math
from pathlib import Path

__all__ = ["output_dir", "to_json"]


def output_dir(path: Path) -> Path:
    """Create the output folder ``path``; a clear error if it cannot be written."""
    from .._atomic import check_output_dir

    return check_output_dir(path, what="--out")


def to_json(data, *, indent: int | None = None) -> str:
    """Strict JSON: non-finite numbers (NaN, inf) become ``null``.

    Examples
    --------
    >>> to_json({"a": float("nan"), "b": [1.0, float("inf")]})
    '{"a": null, "b": [1.0, null]}'
    """
    def clean(x):
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, list | tuple):
            return [clean(v) for v in x]
        return x

    try:  # every number finite (the common case): one pass of json's encoder, no copy
        return json.dumps(data, indent=indent, allow_nan=False)
    except ValueError:  # a NaN or an infinity somewhere
        return json.dumps(clean(data), indent=indent, allow_nan=False)
