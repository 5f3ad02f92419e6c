"""Options shared by the commands that read a configuration."""

from __future__ import annotations

from pathlib import Path

import typer

from ..app.output import output_dir, to_json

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

