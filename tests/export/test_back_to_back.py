"""Back to back: the compiled C export against Python's ``Controller.step`` (SIL practice).

Golden traces are the (r, y, q_m) of closed-loop runs on the physical actuator,
quasi-constant and variable speed, with and without the runtime's fault cases;
both runtimes replay them and must agree within 1e-9 of max |u| (double).
``make check-long`` replays traces of at least 2e5 samples (marker ``long``).
"""

from __future__ import annotations

import numpy as np
import pytest
from export_helpers import KINDS, program_of
from golden import golden_trace

from hdtorque.controllers import Controller

TOL = 1e-9
SCENARIOS = ("quasi-constant", "variable-speed")


def python_u(kind, r, y, q):
    ctrl = Controller(program_of(kind))
    return np.array([ctrl.step(a, b, c) for a, b, c in zip(r, y, q, strict=True)]), ctrl


def assert_back_to_back(kind, r, y, q, c_controller):
    u_py, py = python_u(kind, r, y, q)
    c = c_controller(kind)
    u_c = c.run(r, y, q)
    bad_py, bad_c = ~np.isfinite(u_py), ~np.isfinite(u_c)
    np.testing.assert_array_equal(bad_py, bad_c)
    scale = np.max(np.abs(u_py[~bad_py]))
    diff = np.max(np.abs(u_c[~bad_c] - u_py[~bad_py]))
    assert diff <= TOL * scale, f"{kind}: max |u_C - u_py| = {diff:.3g}, max |u| = {scale:.3g}"
    assert c.counters()["learning_updates"] == py.revolutions_learned
    assert c.counters()["samples"] == r.size
    return diff / scale, py, c


@pytest.mark.parametrize("scenario", SCENARIOS)
@pytest.mark.parametrize("kind", KINDS)
def test_back_to_back_short(kind, scenario, c_controller):
    r, y, q = golden_trace(kind, scenario, faults=scenario == "variable-speed")
    rel, py, c = assert_back_to_back(kind, r, y, q, c_controller)
    print(f"BACK-TO-BACK {kind} {scenario} n={r.size} max|du|/max|u|={rel:.3e}")
    if kind not in ("imc", "dob-feedback"):
        assert py.revolutions_learned >= 5  # the trace exercises the learning updates
        # and both learned the same (the blob is the same array)
        np.testing.assert_allclose(c.learned(), py.learned_blob(), rtol=1e-9, atol=1e-9)


@pytest.mark.long
@pytest.mark.parametrize("scenario", SCENARIOS)
@pytest.mark.parametrize("kind", KINDS)
def test_back_to_back_long(kind, scenario, c_controller):
    r, y, q = golden_trace(kind, scenario, long=True, faults=True)
    assert r.size >= 200_000
    rel, _, _ = assert_back_to_back(kind, r, y, q, c_controller)
    print(f"BACK-TO-BACK {kind} {scenario} n={r.size} max|du|/max|u|={rel:.3e}")


def test_a_flipped_sign_in_c_would_be_caught(c_controller):
    """The comparison can fail: a C run on a perturbed measurement differs."""
    r, y, q = golden_trace("dob-rlc", "quasi-constant")
    u_py, _ = python_u("dob-rlc", r, y, q)
    u_c = c_controller("dob-rlc").run(r, y + 1e-3, q)
    assert np.max(np.abs(u_c - u_py)) > TOL * np.max(np.abs(u_py))


def test_instances_are_independent_and_reset_restarts(c_controller):
    r, y, q = golden_trace("dob-rlc", "quasi-constant")
    a, b = c_controller("dob-rlc"), c_controller("dob-rlc")
    ua = a.run(r[:3000], y[:3000], q[:3000])
    b.run(r[:500], -y[:500], q[:500])  # another instance, other inputs
    a.reset()
    b.reset()
    np.testing.assert_array_equal(ua, a.run(r[:3000], y[:3000], q[:3000]))
    np.testing.assert_array_equal(ua, b.run(r[:3000], y[:3000], q[:3000]))
    assert a.status() == 0  # a clean trace: no safe-runtime bit


@pytest.mark.parametrize("kind", ["dob-rlc", "rlc-error", "dob-rlc-pc"])
def test_wrapped_angle_build_equals_python_on_the_multi_turn_angle(kind, c_controller):
    """With q_m passed within the turn, the C runtime counts the turns as Python's cells."""
    r, y, q = golden_trace(kind, "variable-speed")
    u_py, py = python_u(kind, r, y, q)
    c = c_controller(kind, "double", "wrapped")
    u_c = c.run(r, y, np.mod(q, 2 * np.pi))
    assert np.max(np.abs(u_c - u_py)) <= TOL * np.max(np.abs(u_py))
    assert c.counters()["learning_updates"] == py.revolutions_learned >= 5
