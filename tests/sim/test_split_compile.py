"""The loop's cold compile split over two processes (hdtorque.sim.split_compile).

The full check, two real cold compiles on an empty cache, is in
``test_split_compile_long.py`` (``make check-long``).
"""

import os
import pickle
import subprocess
import sys
import time

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.errors import ConfigError
from hdtorque.plant import PhysicalActuator
from hdtorque.plant.kernel import quantize_step
from hdtorque.sim import Reference, simulate, split_compile
from hdtorque.sim.layout import N_LOOP
from hdtorque.sim.revolutions import N_ROW_FIXED, metrics_state
from hdtorque.sim.run import N_ORDERS, _stages, controller_arrays


def _loop_arguments(name):
    """run_loop's arguments of a controller, built as simulate builds them."""
    design = design_controller(ControllerSettings(name=name))
    program = design.controller().program
    plant = PhysicalActuator().program(design.dt).arrays(ideal_tracking=False)
    rows = np.empty((8, N_ROW_FIXED + N_ORDERS))
    learn, extras = _stages(program)
    return design, (controller_arrays(program), plant, metrics_state(N_ORDERS), rows,
                    np.zeros(N_LOOP), learn, extras)


def _cached_signatures(dispatcher):
    """The signatures of numba's on-disk index of a kernel."""
    cache_file = dispatcher._cache._cache_file
    if not os.path.exists(cache_file._index_path):
        return set()
    return {key[0] for key in cache_file._load_index()}


def _ahead(args):
    """Start the helper of run_loop's arguments ``args`` ahead (as prepare_compile does)."""
    ctrl, _, macc, rows, _, learn, extras = args
    return split_compile.start_helper(ctrl, macc, rows, learn, extras)


def test_no_helper_when_this_process_has_its_half(monkeypatch):
    # a second specialization in one process: the helper would only add its start
    monkeypatch.setenv(split_compile.ENV_JOBS, "2")
    monkeypatch.setattr(split_compile, "_start_helper", lambda _: pytest.fail("started"))
    _, args = _loop_arguments("imc")
    for dispatcher, sig in split_compile.loop_callees(*args)[1]:
        dispatcher.compile(sig)
    assert split_compile.compile_callees(*args) is False


def _stage_types(sig):
    return [str(t) for t in sig[-2:]]


_EVERY = {"controller_output", "controller_update", "sensor_seed", "plant_read",
          "sincos_anchored", "sensor_read", "dac_write", "revolution_fold", "plant_advance",
          "plant_mean_speed"}


@pytest.mark.parametrize("name, helper", [
    ("imc", ["controller_output", "controller_update", "revolution_fold"]),
    ("dob-rlc", ["controller_output", "controller_update"]),
    ("dob-rlc-memory", ["controller_update"]),
])
def test_the_loop_calls_each_callee_with_the_planned_signature(name, helper):
    # The suite runs with HDTORQUE_COMPILE_JOBS=1 (conftest), and on a fresh clone nothing
    # compiled the plan before this file's first test: the index's entries are those of
    # run_loop's own typing (and of Python's calls). The controller's kernels are called
    # with one signature per specialization: a wrong plan that a helper ran in this cache
    # would be a second entry of its specialization.
    design, args = _loop_arguments(name)
    simulate(PhysicalActuator(), design, Reference.quasi_constant(), revolutions=1, trace=False)
    half, own = split_compile.loop_callees(*args)
    assert [d.py_func.__name__ for d, _ in half] == helper
    assert sorted(d.py_func.__name__ for d, _ in half + own) == sorted(_EVERY)
    for dispatcher, sig in half + own:
        assert sig in _cached_signatures(dispatcher), dispatcher.py_func.__name__
    for dispatcher, sig in split_compile.loop_callees(*args)[0][:1]:
        same = [k for k in _cached_signatures(dispatcher)
                if _stage_types(k) == _stage_types(sig) and len(k) == len(sig)]
        assert same == [sig]


def test_a_plan_goes_through_pickle():
    _, args = _loop_arguments("dob-rlc")
    half, own = split_compile.loop_callees(*args)
    plan = split_compile._plan(half + own)
    assert pickle.loads(pickle.dumps(plan)) == plan
    assert [m for m, _, _ in plan[:2]] == ["hdtorque.controllers.kernels"] * 2


def test_the_plan_follows_the_specialization():
    sigs = {}
    for name in ("imc", "dob-rlc", "dob-rlc-memory"):
        _, args = _loop_arguments(name)
        (_, sig), *_ = split_compile.loop_callees(*args)[0]
        sigs[name] = [str(t) for t in sig[-2:]]
    assert sigs == {"imc": ["none", "none"], "dob-rlc": ["int64", "none"],
                    "dob-rlc-memory": ["int64", "int64"]}


@pytest.mark.parametrize("value, jobs", [("1", 1), ("2", 2), (" 8 ", 2)])
def test_the_environment_sets_the_processes(monkeypatch, value, jobs):
    monkeypatch.setenv(split_compile.ENV_JOBS, value)
    assert split_compile.compile_jobs() == jobs


@pytest.mark.parametrize("value", ["0", "-1", "two", "1.5"])
def test_a_bad_number_of_processes_is_an_error(monkeypatch, value):
    monkeypatch.setenv(split_compile.ENV_JOBS, value)
    with pytest.raises(ConfigError, match="HDTORQUE_COMPILE_JOBS must be a positive integer"):
        split_compile.compile_jobs()


@pytest.mark.parametrize("cores, jobs", [(1, 1), (2, 2), (64, 2)])
def test_without_the_variable_the_cores_decide(monkeypatch, cores, jobs):
    monkeypatch.delenv(split_compile.ENV_JOBS, raising=False)
    monkeypatch.setattr(os, "sched_getaffinity", lambda _: set(range(cores)), raising=False)
    assert split_compile.compile_jobs() == jobs


def test_without_an_affinity_the_cpu_count_decides(monkeypatch):
    monkeypatch.delenv(split_compile.ENV_JOBS, raising=False)
    monkeypatch.delattr(os, "sched_getaffinity", raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 1)
    assert split_compile.compile_jobs() == 1


def test_a_dask_worker_compiles_alone(monkeypatch):
    monkeypatch.delenv(split_compile.ENV_JOBS, raising=False)
    monkeypatch.setattr(os, "sched_getaffinity", lambda _: {0, 1}, raising=False)

    class Distributed:  # distributed.get_worker() inside a worker's task
        @staticmethod
        def get_worker():
            return object()

    monkeypatch.setitem(sys.modules, "distributed", Distributed)
    assert split_compile.compile_jobs() == 1
    Distributed.get_worker = staticmethod(lambda: (_ for _ in ()).throw(ValueError("none")))
    assert split_compile.compile_jobs() == 2


def test_one_process_starts_no_helper(monkeypatch):
    monkeypatch.setenv(split_compile.ENV_JOBS, "1")
    monkeypatch.setattr(split_compile, "_start_helper", lambda _: pytest.fail("started"))
    _, args = _loop_arguments("imc")
    assert split_compile.compile_callees(*args) is False


def test_a_failing_helper_leaves_its_kernels_to_this_process(monkeypatch, capsys):
    monkeypatch.setenv(split_compile.ENV_JOBS, "2")
    monkeypatch.setattr(split_compile, "_helper_command", lambda: [
        sys.executable, "-c", "import sys; print('no numba here', file=sys.stderr); sys.exit(3)"])
    design, args = _loop_arguments("imc")
    assert _ahead(args) and split_compile.compile_callees(*args) is True
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["hdtorque: the second compile process failed (exit 3: no numba here); this "
                   "one compiles its kernels"]
    res = simulate(PhysicalActuator(), design, Reference.quasi_constant(), revolutions=2,
                   trace=False)
    assert not res.diverged


def test_the_helper_compiles_its_plan_into_the_cache(monkeypatch, tmp_path):
    # a real helper process on a small kernel, in a cache of its own; a second process
    # then loads that kernel from the cache instead of compiling it
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    sig = (split_compile.types.float64,) * 3
    helper = split_compile._start_helper([(quantize_step, sig)])
    assert helper is not None
    split_compile._wait(helper)
    assert helper.returncode == 0
    assert any("quantize_step" in f.name for f in tmp_path.rglob("*.nbi"))
    probe = ("from numba import types; from hdtorque.plant.kernel import quantize_step as q; "
             "sig = (types.float64,) * 3; q.compile(sig); print(q.stats.cache_hits[sig])")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         env={**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}, timeout=300,
                         check=True).stdout
    assert out.strip() == "1"


def _sleeper(seconds):
    return [sys.executable, "-c", f"import time; time.sleep({seconds})"]


def test_a_helper_started_ahead_is_waited_for_by_the_run(monkeypatch):
    # the command line's path: prepare_compile starts it, simulate's compile waits for it
    from hdtorque.sim import run as sim_run

    monkeypatch.setenv(split_compile.ENV_JOBS, "2")
    monkeypatch.setattr(split_compile, "_helper_command", lambda: _sleeper(0.5))
    monkeypatch.setattr(sim_run, "_cold", lambda *_: True)
    monkeypatch.setattr(sim_run, "_announce_compile", lambda *_: True)
    design = design_controller(ControllerSettings(name="imc"))
    assert sim_run.prepare_compile(design) is True
    assert split_compile.pending(None, None)
    assert sim_run.prepare_compile(design) is True  # (one helper per specialization)
    helper = split_compile._pending["feedback"]
    t0 = time.perf_counter()
    res = simulate(PhysicalActuator(), design, Reference.quasi_constant(), revolutions=1,
                   trace=False)
    assert helper.returncode == 0 and not split_compile.pending(None, None)
    assert time.perf_counter() - t0 < 30 and not res.diverged


def test_a_helper_that_hangs_is_ended(monkeypatch, capsys):
    monkeypatch.setenv(split_compile.ENV_JOBS, "2")
    monkeypatch.setattr(split_compile, "HELPER_TIMEOUT_S", 0.5)
    monkeypatch.setattr(split_compile, "_helper_command", lambda: _sleeper(60))
    _, args = _loop_arguments("imc")
    t0 = time.perf_counter()
    assert _ahead(args) and split_compile.compile_callees(*args) is True
    assert time.perf_counter() - t0 < 20
    assert capsys.readouterr().err.strip() == (
        "hdtorque: the second compile process failed (no result after 0.5 s); this one "
        "compiles its kernels")


def test_a_helper_nobody_waited_for_ends_with_the_process(monkeypatch):
    monkeypatch.setenv(split_compile.ENV_JOBS, "2")
    monkeypatch.setattr(split_compile, "_helper_command", lambda: _sleeper(60))
    _, args = _loop_arguments("dob-rlc")
    assert _ahead(args)
    helper = split_compile._pending["paper"]
    split_compile._end_pending()
    assert helper.returncode is not None and split_compile._pending == {}


def test_an_interrupt_ends_the_helper(monkeypatch):
    monkeypatch.setenv(split_compile.ENV_JOBS, "2")
    monkeypatch.setattr(split_compile, "_helper_command", lambda: _sleeper(60))
    started = []
    real_start = split_compile._start_helper

    def start(callees):
        started.append(real_start(callees))
        return started[-1]

    def interrupted(*_):
        raise KeyboardInterrupt

    monkeypatch.setattr(split_compile, "_start_helper", start)
    monkeypatch.setattr(split_compile, "loop_callees", lambda *a: (
        [], [(type("D", (), {"overloads": {}, "compile": interrupted})(), ())]))
    _, args = _loop_arguments("imc")
    assert _ahead(args)
    with pytest.raises(KeyboardInterrupt):
        split_compile.compile_callees(*args)
    assert started[0].returncode is not None and not split_compile.pending(None, None)


def test_preparing_says_nothing_and_starts_nothing_when_cached(monkeypatch, capsys):
    from hdtorque.sim import run as sim_run

    monkeypatch.setenv(split_compile.ENV_JOBS, "2")
    monkeypatch.setattr(split_compile, "_start_helper", lambda _: pytest.fail("started"))
    design = design_controller(ControllerSettings(name="imc"))
    simulate(PhysicalActuator(), design, Reference.quasi_constant(), revolutions=1, trace=False)
    assert sim_run.prepare_compile(design) is False
    monkeypatch.setattr(sim_run, "_cold", lambda *_: True)  # cold: a helper, and no message
    monkeypatch.setattr(split_compile, "_start_helper", lambda _: None)
    assert sim_run.prepare_compile(design) is False
    assert capsys.readouterr().err == ""
