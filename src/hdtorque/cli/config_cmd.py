"""``hdtorque config show``."""

from __future__ import annotations

import typer

from . import app

__all__ = ["config_app"]

config_app = typer.Typer(no_args_is_help=True, help="Inspect the configuration.")
app.add_typer(config_app, name="config")


@config_app.command("show")
def show() -> None:
    """Print the complete default configuration as TOML, every key with its unit."""
    from ..config import default_config_toml

    typer.echo(default_config_toml())
