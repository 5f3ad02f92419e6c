"""Checks the commands make before long work, and their exit codes.

Every bad input is one line on stderr and exit code 2 (raised as an
:class:`~hdtorque.errors.HdtorqueError`, printed by :func:`hdtorque.cli.main`);
a diverged simulation is exit code :data:`EXIT_DIVERGED` (3).
"""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from .._atomic import atomic_write, check_output_dir, check_output_file

__all__ = ["EXIT_DIVERGED", "output_files", "write_output", "warn", "exit_diverged"]

#: Exit code of a simulation that diverged.
EXIT_DIVERGED = 3


def output_files(folder: Path | None, names, *, option: str = "--out") -> list[Path]:
    """Create ``folder`` (when given) and check that every file ``names`` can be written in it.

    Returns
    -------
    list of Path
        The files, ``folder / name`` each (empty when ``folder`` is None).
    """
    if folder is None:
        return []
    check_output_dir(folder, what=option)
    return [check_output_file(Path(folder) / n, what=f"{option} file") for n in names]


def write_output(path: Path, text: str) -> Path:
    """Write a command's output file atomically (never a truncated result.json)."""
    return atomic_write(path, text)


def warn(lines) -> None:
    """Print each line as a warning on stderr."""
    for line in lines:
        print(f"hdtorque: warning: {line}", file=sys.stderr)


def exit_diverged(what: str) -> None:
    """Say on stderr that the simulation diverged, then exit with :data:`EXIT_DIVERGED`."""
    print(f"hdtorque: error: {what} (exit code {EXIT_DIVERGED})", file=sys.stderr)
    raise typer.Exit(EXIT_DIVERGED)
