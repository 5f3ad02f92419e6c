"""The ``hdtorque`` command (typer).

Every subcommand lives in its own module and registers itself on :data:`app`.
Errors of hdtorque become one line on stderr and exit code 2.
"""

from __future__ import annotations

import gc
import os
import sys

import typer

from .._gc import collections_paused
from ..errors import HdtorqueError

__all__ = ["app", "main"]

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Torque control of harmonic-drive actuators (IMC + DOB-based learning).")


@app.callback()
def _root() -> None:
    """Torque control of harmonic-drive actuators (IMC + DOB-based learning)."""


def _register() -> None:
    import importlib

    for module in ("demo", "simulate", "config_cmd", "plant_cmd", "identify", "stability",
                   "sweep", "export", "design"):
        try:
            importlib.import_module(f"{__name__}.{module}")
        except ModuleNotFoundError as exc:  # a command whose module is not there yet
            if exc.name != f"{__name__}.{module}":
                raise


#: Variables by which OpenBLAS (numpy's and scipy's) takes its number of threads.
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")


def _one_blas_thread() -> None:
    """One OpenBLAS thread for this process, unless a number was chosen or numpy is loaded.

    hdtorque's linear algebra is on small matrices (designs, discretization,
    linearization, fits); the OpenBLAS threads, one per core in numpy's and in scipy's
    copy of the library, start with the import and spin: 0.25 s of CPU in a
    ``simulate`` run, 0.3 s of its wall time on a busy 2-core machine. The results are
    the same (``simulate``, ``stability`` and ``identify --json`` compared byte for
    byte). A number set in any of :data:`BLAS_THREAD_VARIABLES` is kept; the variable
    must be set before numpy loads, so an already loaded numpy (a caller that imported
    it, the tests) is left as it is. Child processes (the sweep's workers) inherit it,
    as Dask's own workers set it.
    """
    if "numpy" in sys.modules or any(v in os.environ for v in BLAS_THREAD_VARIABLES):
        return
    os.environ["OPENBLAS_NUM_THREADS"] = "1"


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    _one_blas_thread()
    with collections_paused():
        _register()
    # The imports (scipy, python-control, numba) leave ~150k objects that every full garbage
    # collection would scan again; a run's per-revolution records then cost 10x more.
    gc.freeze()
    if argv is None:
        argv = sys.argv[1:]
    if not argv:  # `hdtorque` alone: the help, not an error
        argv = ["--help"]
    try:
        code = app(args=argv, standalone_mode=False)  # a typer.Exit's code is returned here
    except HdtorqueError as exc:
        print(f"hdtorque: error: {exc}", file=sys.stderr)
        return 2
    except (typer.Abort, KeyboardInterrupt):
        print("hdtorque: aborted", file=sys.stderr)
        return 130
    except typer.Exit as exc:
        return exc.exit_code
    except typer.exceptions.TyperException as exc:  # usage errors, bad parameters
        if getattr(exc, "exit_code", 1) == 0 or type(exc).__name__ == "NoArgsIsHelpError":
            # a command group alone (`hdtorque plant`): its help was printed
            return 0
        print(f"hdtorque: error: {exc.format_message()}", file=sys.stderr)
        return 2
    return code if isinstance(code, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
