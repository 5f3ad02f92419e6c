"""Back to back on the safe runtime's fault cases (issue 12 in C, issue 15 item 5).

Golden closed-loop traces with faults injected into what the controller
receives (NaN/inf in y and r, q_m NaN bursts, 1e6 Nm spikes, y stuck, q_m
jumps and a lasting re-homing offset), replayed through ``hdt_step`` and
Python's ``Controller.step``: the commands agree within 1e-9 of max |u|, the
``hdt_status`` bits agree sample by sample with the Python runtime's flags
(1 invalid, 2 fault, 4 limited, 8 a supervisor event at the last learning
update) and ``hdt_counters`` with ``Controller.status()``. A learner that
diverges on purpose (dob-rlc-pc at pc_gamma = 2.2) trips the supervisor in both.

These tests need the safe runtime of the Python kernels (issue 12); without it
they are skipped.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from export_helpers import COMPILERS, KINDS, program_of
from golden import golden_trace

from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config
from hdtorque.controllers import Controller, layout
from hdtorque.export.build import STRICT_FLAGS, CController, compile_shared
from hdtorque.export.c_code import LIBRARY_FILES, c_sources, write_c
from hdtorque.export.layout_c import safe_runtime

pytestmark = pytest.mark.skipif(not safe_runtime(), reason="the Python runtime has no guard "
                                "yet (issue 12, branch safe-rt)")

TOL = 1e-9
TWO_PI = 2 * math.pi

#: (name, channel, mode, value, samples): "set" replaces, "stuck" holds the last value,
#: "add" adds for the samples, "lasting" adds from there on.
FAULTS = (
    ("r-nan", "r", "set", math.nan, 3),
    ("r-inf", "r", "set", math.inf, 2),
    ("y-nan", "y", "set", math.nan, 4),
    ("y-minus-inf", "y", "set", -math.inf, 1),
    ("y-spike-1e6", "y", "set", 1e6, 1),
    ("y-spike-burst", "y", "set", -1e6, 20),
    ("q-nan-burst-fault", "q", "set", math.nan, 250),  # beyond fault_ms: fault, ramp, resume
    ("y-stuck", "y", "stuck", 0.0, 400),               # beyond stuck_ms while u moves
    ("q-jump", "q", "add", 1000.0, 1),
    ("q-rehome", "q", "lasting", 3 * TWO_PI, 0),
)


def fault_trace(kind: str):
    """The quasi-constant golden trace of ``kind`` with every fault of :data:`FAULTS`."""
    r, y, q = (a.copy() for a in golden_trace(kind, "quasi-constant"))
    n = r.size
    for i, (_, channel, mode, value, samples) in enumerate(FAULTS):
        k = (i + 1) * n // (len(FAULTS) + 1)
        a = {"r": r, "y": y, "q": q}[channel]
        if mode == "set":
            a[k:k + samples] = value
        elif mode == "stuck":
            a[k:k + samples] = a[k - 1]
        elif mode == "add":
            a[k:k + samples] += value
        else:
            a[k:] += value
    return r, y, q


def python_run(ctrl: Controller, r, y, q):
    """u and the status bits per sample, from the Python runtime's state."""
    s = ctrl._s
    u = np.empty(r.size)
    bits = np.empty(r.size, np.uint32)
    sup = 0
    for k in range(r.size):
        trips = s[layout.S_N_TRIPS]
        nupd = s[layout.S_NUPD]
        u[k] = ctrl.step(r[k], y[k], q[k])
        if s[layout.S_NUPD] != nupd:  # a learning update: bit 8 until the next one
            sup = int(s[layout.S_N_TRIPS] != trips)
        bits[k] = ((s[layout.S_INVALID] != 0) | (s[layout.S_FAULT] != 0) << 1
                   | (s[layout.S_LIMITED] != 0) << 2 | sup << 3)
    return u, bits


def c_run(c: CController, r, y, q):
    step, status, p = c.lib.hdt_step, c.lib.hdt_status, c.ptr
    u = np.empty(r.size)
    bits = np.empty(r.size, np.uint32)
    for k in range(r.size):
        u[k] = step(p, float(r[k]), float(y[k]), float(q[k]))
        bits[k] = status(p)
    return u, bits


def assert_same(ctrl: Controller, c: CController, r, y, q):
    u_py, bits_py = python_run(ctrl, r, y, q)
    u_c, bits_c = c_run(c, r, y, q)
    assert np.all(np.isfinite(u_py)) and np.all(np.isfinite(u_c))
    scale = np.max(np.abs(u_py))
    diff = np.max(np.abs(u_c - u_py))
    assert diff <= TOL * scale, f"max |u_C - u_py| = {diff:.3g}, max |u| = {scale:.3g}"
    np.testing.assert_array_equal(bits_c, bits_py)
    st, k = ctrl.status(), c.counters()
    assert (k["invalid_samples"], k["faults"], k["limited_samples"], k["supervisor_events"],
            k["rehomings"]) == (st["invalid_samples"], st["fault_entries"],
                                st["limited_commands"], st["supervisor_trips"], st["rehomings"])
    assert k["learning_updates"] == ctrl.revolutions_learned
    return bits_c, k, diff / scale


@pytest.mark.parametrize("kind", KINDS)
def test_fault_trace_back_to_back(kind, c_controller):
    r, y, q = fault_trace(kind)
    bits, k, rel = assert_same(Controller(program_of(kind)), c_controller(kind), r, y, q)
    print(f"FAULT-TRACE {kind} n={r.size} max|du|/max|u|={rel:.3e} counters={k}")
    # every family of faults showed: invalid samples, a fault entered and left, a re-homing
    assert np.any(bits & 1) and np.any(bits & 2) and not bits[-1] & 3
    assert k["faults"] >= 1 and k["rehomings"] >= 1
    assert k["invalid_samples"] >= 250


def test_fault_trace_float_build_stays_finite_and_bounded(c_controller):
    """The float build meets the same faults with a finite, limited command."""
    r, y, q = fault_trace("dob-rlc")
    c = c_controller("dob-rlc", "float", "unwrapped")
    u = c.run(r, y, q)
    limit = program_of("dob-rlc").floats[layout.P_MAX_U]
    assert np.all(np.isfinite(u)) and np.max(np.abs(u)) <= limit * (1 + 1e-6)
    assert c.counters()["faults"] >= 1


def test_supervisor_trips_in_c_as_in_python(tmp_path):
    """dob-rlc-pc at an over-inverting gain: the supervisor halves, then resets, in both."""
    cfg = load_config(overrides=['scenario.name="constant-speed"', 'controller.name="dob-rlc-pc"',
                                 "scenario.initial_speed_rps=11.4", "controller.pc_gamma=2.2",
                                 "scenario.revolutions=30"])
    run = run_scenario(cfg)
    res = run.result
    program = run.design.program()
    write_c(program, tmp_path)
    lib = compile_shared([tmp_path / f for f in LIBRARY_FILES], tmp_path / "libhdt.so",
                         compiler=COMPILERS[0], flags=STRICT_FLAGS)
    bits, k, _ = assert_same(Controller(program), CController(lib, "double"), res.r, res.y,
                             res.q_m)
    assert k["supervisor_events"] >= 1 and np.any(bits & 8)


def test_header_says_the_safe_runtime_is_compiled():
    h = c_sources(program_of("imc")).files["hdtorque_controller.h"]
    assert "#define HDT_SAFE_RUNTIME 1" in h


@pytest.mark.parametrize("kind", [k for k in KINDS
                                  if k in ("dob-rlc-memory", "rlc-error", "dob-rlc-pc",
                                           "dob-afc")])
def test_reversal_back_to_back(kind, c_controller):
    """A reversal of the rotation two thirds in: the table kinds exchange their table for the
    other direction's (the first time predicted by the reversal model: the mean negated, bins
    1-4 times their ratios) and blend it in, dob-rlc-pc its weights (the first time this
    direction's last steady ones times the model's ratios) and dob-afc its weights' mean,
    alike."""
    r, y, q = golden_trace(kind, "quasi-constant")
    k = 2 * q.size // 3
    q = q.copy()
    q[k:] = 2 * q[k] - q[k:]
    ctrl = Controller(program_of(kind))
    _, counters, rel = assert_same(ctrl, c_controller(kind), r, y, q)
    print(f"REVERSAL {kind} max|du|/max|u|={rel:.3e} counters={counters}")
    assert abs(ctrl._s[layout.S_TABLE_DIR]) == 2.0  # the tables were exchanged


@pytest.mark.parametrize("kind", ["dob-rlc-memory", "dob-rlc-pc"])
def test_reversal_beyond_the_model_back_to_back(kind, tmp_path):
    """A reversal model whose ratio is 1e6 at every point (``b0`` 1e-6, a near-zero w*_+): C
    and Python both fall back to the mirror (reversal_kernel.REV_MAX_RATIO) and agree, the
    commands those of the program without a model bit for bit; the store in use after the turn
    is within the bound."""
    import dataclasses

    prog = program_of(kind)
    pf, pi = prog.floats.copy(), prog.ints
    raw = pf[layout.off_rev_model(pi):][:layout.len_rev_model(pi)].reshape(-1, 4, 2)
    raw[:] = 0.0
    raw[:, 0, 0] = 1.0
    raw[:, 2, 0] = 1e-6
    prog = dataclasses.replace(prog, floats=pf)
    r, y, q = golden_trace(kind, "quasi-constant")
    k = 2 * q.size // 3
    q = q.copy()
    q[k:] = 2 * q[k] - q[k:]
    write_c(prog, tmp_path)
    lib = compile_shared([tmp_path / f for f in LIBRARY_FILES], tmp_path / "libhdt.so",
                         compiler=COMPILERS[0], flags=STRICT_FLAGS)
    ctrl = Controller(prog)
    assert_same(ctrl, CController(lib, "double"), r, y, q)
    assert abs(ctrl._s[layout.S_TABLE_DIR]) == 2.0 and ctrl._s[layout.S_STEADY_SPEED] > 0.0
    ints = pi.copy()  # the same program without its model: the mirror, bit for bit
    ints[layout.I_NREV] = 0
    ints[layout.I_NRORD] = 0
    u_mirror, _ = python_run(Controller(dataclasses.replace(prog, ints=ints)), r, y, q)
    u, _ = python_run(Controller(prog), r, y, q)
    np.testing.assert_array_equal(u, u_mirror)
    block = "table" if kind == "dob-rlc-memory" else "weights"
    off = getattr(layout, f"off_{block}")(pi)
    store = ctrl._s[off:off + getattr(layout, f"len_{block}")(pi)]
    assert np.all(np.abs(store) <= prog.floats[layout.P_WMAX])
