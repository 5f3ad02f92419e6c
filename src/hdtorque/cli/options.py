"""Options shared by the commands that read a configuration."""

from __future__ import annotations

from pathlib import Path

import typer

__all__ = ["CONFIG", "SET", "config_from", "output_dir", "to_json"]

CONFIG = typer.Option(None, "--config",
                      help="TOML configuration file (see `hdtorque config show`).")
SET = typer.Option(None, "--set", help="Override a key: section.key=value (repeatable).")


def config_from(config_file: Path | None, overrides: list[str] | None, **extra):
    """Load the configuration, then apply ``--set`` items and command-specific keys."""
    from ..config import load_config

    items = list(overrides or [])
    items += [f"{k}={v}" for k, v in extra.items() if v is not None]
    return load_config(config_file, items)


def output_dir(path: Path) -> Path:
    """Create the output folder ``path``; a clear error if it cannot be written."""
    from .._atomic import check_output_dir

    return check_output_dir(path, what="--out")


def to_json(data, *, indent: int | None = None) -> str:
    """Strict JSON: non-finite numbers (NaN, inf) become ``null``."""
    import json
    import math

    def clean(x):
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, list | tuple):
            return [clean(v) for v in x]
        return x

    return json.dumps(clean(data), indent=indent, allow_nan=False)
