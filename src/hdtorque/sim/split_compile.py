"""The closed loop's first compile, split over two processes (issue 16).

On an empty numba cache the first :func:`~hdtorque.sim.simulate` compiles
:func:`~hdtorque.sim.core.run_loop` and, while numba types it, every kernel it calls, one
after the other in one process. Those callees fall into two halves that do not call each
other:

- the controller's: its output and its update, with the learner, the guard and the
  supervisor (``controller_output``, ``controller_update``; about half of a cold compile
  of the paper's learner);
- the plant's, the sensor's, the D/A converter's and the per-revolution metrics'.

:func:`compile_callees` starts a second Python process that compiles the controller's half
with the signatures ``run_loop`` calls it with, and saves it to numba's cache. Meanwhile this
process compiles the other half. It then waits for the helper. ``run_loop``'s own compile then
finds every callee in the cache, and only the loop itself is left to compile.

Nothing depends on the helper for its results. It may fail, or not be started: on one
core, in a Dask worker (the cluster's workers use the cores), with
``HDTORQUE_COMPILE_JOBS=1``, or in a frozen application. ``run_loop`` then compiles the
callees as it types them, as it did before this module existed, and the compiled code is
the same either way. A helper that did not save its kernels to the cache exits with an
error, which this process reports in one line on stderr.

The two halves share only the linear banks' kernels (``bank_output``, ``bank_update``),
which both compile with the same signature: numba's cache index (which takes no lock)
then gets the same entry from each, never two signatures of one kernel at the same time.
A helper killed on its way (Ctrl-C, the process's exit) may leave a temporary file in the
cache, which numba ignores.
"""

from __future__ import annotations

import atexit
import importlib
import os
import pickle
import subprocess
import sys
import tempfile

from numba import typeof, types
from numba.core.errors import NumbaError

from ..controllers.kernels import controller_output, controller_update
from ..errors import ConfigError
from ..plant import normal_kernel
from ..plant.kernel import (
    dac_write,
    plant_advance,
    plant_mean_speed,
    plant_read,
    sensor_read,
    sensor_seed,
)
from ..plant.physical_kernel import sincos_anchored
from .revolutions import revolution_fold

__all__ = ["ENV_JOBS", "compile_jobs", "loop_callees", "helper_callees", "start_helper",
           "pending", "compile_callees"]

#: Environment variable: processes a cold compile of the loop may use (1: this one only).
#: Unset: two where the process may run on two cores or more, else one.
ENV_JOBS = "HDTORQUE_COMPILE_JOBS"
#: Longest wait for the helper, s: the helper's half takes 5-45 s (every stage).
HELPER_TIMEOUT_S = 600.0
#: Seconds a helper that is ended gets to stop before it is killed.
_END_GRACE_S = 2.0


def compile_jobs() -> int:
    """Processes the loop's cold compile uses.

    Returns
    -------
    int
        ``HDTORQUE_COMPILE_JOBS`` when set (a larger value than 2 means 2: the loop's callees
        split in two halves); else 1 in a Dask worker (the cluster's workers use the cores),
        else 2 where this process may run on two cores or more, else 1.

    Raises
    ------
    ConfigError
        ``HDTORQUE_COMPILE_JOBS`` is not a positive integer.
    """
    value = os.environ.get(ENV_JOBS, "").strip()
    if value:
        try:
            jobs = int(value)
        except ValueError:
            jobs = 0
        if jobs < 1:
            raise ConfigError(f"{ENV_JOBS} must be a positive integer, got {value!r}")
        return min(jobs, 2)
    if _in_a_dask_worker():
        return 1
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # (not Linux)
        cores = os.cpu_count() or 1
    return min(cores, 2)


def _in_a_dask_worker() -> bool:
    """Whether this process runs a Dask worker's task (without importing Dask)."""
    distributed = sys.modules.get("distributed")
    if distributed is None:
        return False
    try:
        distributed.get_worker()
    except ValueError:
        return False
    return True


def loop_callees(ctrl, plant, macc, rows, lp, learn, extras) -> tuple[list, list]:
    """The kernels ``run_loop`` calls, each with the signature of its call there, in halves.

    Parameters
    ----------
    ctrl, plant, macc, rows, lp, learn, extras
        ``run_loop``'s arguments of those names (:func:`~hdtorque.sim.core.run_loop`; its
        ``dt`` is a float).

    Returns
    -------
    helper, own : list of (dispatcher, tuple of numba types)
        The helper's half (:func:`helper_callees`) and this process's.
    """
    f8, i8 = types.float64, types.int64
    tp = tuple(typeof(a) for a in plant)
    io, pf, x = tp[0], tp[1], tp[8]
    every = [
        *_controller_callees(ctrl, learn, extras),
        (sensor_seed, (io,)),
        (plant_read, (*tp[:9], f8)),
        (sincos_anchored, (f8, typeof(lp), i8)),
        (sensor_read, (io, f8, normal_kernel.RANDOM_STATE_TYPE)),
        (dac_write, (io, x, f8)),
        (revolution_fold, _fold_signature(macc, rows)),
        (plant_advance, (*tp, f8, f8, f8, f8, types.boolean)),
        (plant_mean_speed, (io, pf, f8, f8)),
    ]
    helper = helper_callees(ctrl, macc, rows, learn, extras)
    taken = {d for d, _ in helper}
    return helper, [c for c in every if c[0] not in taken]


def _controller_callees(ctrl, learn, extras) -> list:
    """The controller's output and update with the signature of their calls in ``run_loop``."""
    f8 = types.float64
    tc = tuple(typeof(a) for a in ctrl)
    sig = (*tc[:10], f8, f8, f8, tc[10], typeof(learn), typeof(extras))
    return [(controller_output, sig), (controller_update, sig)]


def _fold_signature(macc, rows) -> tuple:
    """``revolution_fold``'s signature in ``run_loop`` (through ``revolution_record``)."""
    return (typeof(macc), typeof(rows), types.int64, types.int64, types.float64)


def helper_callees(ctrl, macc, rows, learn, extras) -> list:
    """The helper's half, chosen so that the two take about as long.

    On the 2-core machine, cold, with a process's start:

    - the paper's learner (``extras`` None): the controller's output and update, 18 s,
      against 16 s for the plant's, the sensor's and the metrics' kernels;
    - a loop that learns nothing (``learn`` None): the update is small, so the helper also
      takes the metrics' fold (the controller alone took 4 s against 14 s);
    - every stage: the update alone, 45 s (the output joins this process's half).

    Parameters
    ----------
    ctrl, macc, rows, learn, extras
        As for :func:`loop_callees`.

    Returns
    -------
    list of (dispatcher, tuple of numba types)
    """
    output, update = _controller_callees(ctrl, learn, extras)
    if learn is None:
        return [output, update, (revolution_fold, _fold_signature(macc, rows))]
    return [output, update] if extras is None else [update]


def _plan(callees) -> list:
    """Picklable ``(module, name, signature)`` of each ``(dispatcher, signature)``."""
    return [(d.py_func.__module__, d.py_func.__name__, sig) for d, sig in callees]


#: The helper's program: this process's ``sys.path`` is set before anything of hdtorque
#: or numba is imported (the plan's types unpickle only then).
_HELPER_CODE = ("import pickle, sys; m = pickle.load(sys.stdin.buffer); sys.path[:] = m['path']; "
                "from hdtorque.sim.split_compile import _helper_main; _helper_main(m['plan'])")


def _helper_command() -> list:
    """The helper's command: isolated (``-I``: no current folder, no ``PYTHON*`` variables)."""
    return [sys.executable, "-I", "-c", _HELPER_CODE]


def _start_helper(callees):
    """Start the helper on ``callees``; None where it cannot start."""
    if not sys.executable or getattr(sys, "frozen", False):
        return None
    message = pickle.dumps({"path": list(sys.path), "plan": pickle.dumps(_plan(callees))})
    err = tempfile.TemporaryFile()  # (a pipe could fill up while this process compiles)
    try:
        helper = subprocess.Popen(_helper_command(), stdin=subprocess.PIPE,
                                  stdout=subprocess.DEVNULL, stderr=err)
    except OSError:
        err.close()
        return None
    helper.err = err
    try:
        helper.stdin.write(message)
    except OSError:  # it ended already: its exit code says why (see _wait)
        pass
    finally:
        try:
            helper.stdin.close()
        except OSError:
            pass
    return helper


def _wait(helper) -> None:
    """Wait for the helper; say in one line on stderr when it failed."""
    with helper.err:
        try:
            code = helper.wait(timeout=HELPER_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            _end(helper)
            why = f"no result after {HELPER_TIMEOUT_S:g} s"
        else:
            if code == 0:
                return
            helper.err.seek(0)
            lines = helper.err.read().decode(errors="replace").strip().splitlines()
            why = f"exit {code}" + (f": {lines[-1]}" if lines else "")
    print(f"hdtorque: the second compile process failed ({why}); this one compiles its "
          "kernels", file=sys.stderr, flush=True)


def _end(helper) -> None:
    """End a helper: terminate, kill if it has not stopped after a grace period, reap, and
    close its stderr file."""
    if helper.poll() is None:
        helper.terminate()
        try:
            helper.wait(timeout=_END_GRACE_S)
        except subprocess.TimeoutExpired:
            helper.kill()
            helper.wait()
    helper.err.close()


#: Helpers started ahead (:func:`start_helper`), by :func:`specialization`, for
#: :func:`compile_callees` to wait for.
_pending: dict = {}


def specialization(learn, extras) -> str:
    """Name of the specialization of :func:`~hdtorque.sim.core.run_loop` that its ``learn``
    and ``extras`` arguments select: "feedback" (``learn`` None: IMC alone), "paper"
    (``extras`` None: a learner without the stages beyond the paper) or "generic"."""
    return "feedback" if learn is None else ("paper" if extras is None else "generic")


def start_helper(ctrl, macc, rows, learn, extras) -> bool:
    """Start the helper on its half now, ahead of :func:`compile_callees`.

    So that it compiles while this process still builds: a scenario's checks linearize the
    actuator, which compiles the plant's derivative, part of this process's half. A helper is
    started once per specialization.

    Parameters
    ----------
    ctrl, macc, rows, learn, extras
        As for :func:`loop_callees`.

    Returns
    -------
    bool
        Whether a helper runs for this specialization.
    """
    key = specialization(learn, extras)
    if key not in _pending and compile_jobs() > 1:
        helper = _start_helper(helper_callees(ctrl, macc, rows, learn, extras))
        if helper is not None:
            _pending[key] = helper
    return key in _pending


def pending(learn, extras) -> bool:
    """Whether a helper started ahead for this specialization is still to be waited for."""
    return specialization(learn, extras) in _pending


def compile_callees(ctrl, plant, macc, rows, lp, learn, extras) -> bool:
    """Compile ``run_loop``'s callees on two processes, before ``run_loop`` itself.

    Call it when numba's cache has no ``run_loop`` of this specialization (a cold compile).
    Without a helper started ahead, none is started when this process has its half compiled
    already (a second specialization in one process: the helper would only add its start).
    A typing error in this process's half ends it (``run_loop``'s compile then says what is
    wrong); an interrupt ends the helper too.

    Parameters
    ----------
    ctrl, plant, macc, rows, lp, learn, extras
        ``run_loop``'s arguments of those names.

    Returns
    -------
    bool
        Whether a helper process took part.
    """
    _, own = loop_callees(ctrl, plant, macc, rows, lp, learn, extras)
    if not pending(learn, extras) and all(sig in d.overloads for d, sig in own):
        return False
    if not start_helper(ctrl, macc, rows, learn, extras):
        return False
    helper = _pending.pop(specialization(learn, extras))
    try:
        for dispatcher, sig in own:
            dispatcher.compile(sig)
    except NumbaError:
        pass  # (run_loop's own compile reports it where it is)
    except BaseException:
        _end(helper)
        raise
    _wait(helper)
    return True


@atexit.register
def _end_pending() -> None:
    """End the helpers no run waited for (the process ended before its simulation)."""
    for helper in _pending.values():
        _end(helper)
    _pending.clear()


def _helper_main(plan: bytes) -> None:
    """The helper: compile each ``(module, name, signature)`` of the plan, check that numba
    cached it, then exit (exit 3 and a line on stderr when it did not)."""
    for module, name, sig in pickle.loads(plan):
        dispatcher = getattr(importlib.import_module(module), name)
        dispatcher.compile(sig)
        index = dispatcher._cache._cache_file
        if not any(key[0] == sig for key in index._load_index()):
            print(f"numba did not cache {name} in {index._cache_path}", file=sys.stderr,
                  flush=True)
            os._exit(3)
    sys.stderr.flush()
    os._exit(0)  # (the interpreter's shutdown took seconds after a compile)
