"""The C port of dob-rlc-pc's online loop-gain estimate, back to back with Python."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from export_helpers import COMPILERS

from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config
from hdtorque.controllers import Controller
from hdtorque.export.build import STRICT_FLAGS, CController, compile_shared
from hdtorque.export.c_code import LIBRARY_FILES, write_c

pytestmark = pytest.mark.skipif(not COMPILERS, reason="no C compiler")

#: A plant of the box on which the estimate becomes confident within the trace (the supervisor
#: off: its growth-factor trip would halve the orders in the estimator's first transient).
ITEMS = ['controller.name="dob-rlc-pc"', "controller.pc_online_gain=true",
         "controller.supervisor_revolutions=0",
         'scenario.name="constant-speed"', "scenario.initial_speed_rps=12",
         "scenario.revolutions=10", "plant.stiffness_scale=0.8", "plant.inertia_scale=1.3"]


@functools.lru_cache(maxsize=1)
def _trace():
    run = run_scenario(load_config(None, ITEMS))
    res = run.result
    return run.design.program(), res.r.copy(), res.y.copy(), res.q_m.copy()


@pytest.mark.parametrize("precision", ["double"])
def test_online_estimate_in_c_equals_python(precision, tmp_path):
    program, r, y, q = _trace()
    py = Controller(program)
    u_py = np.array([py.step(a, b, c) for a, b, c in zip(r, y, q, strict=True)])
    st = py.status()["online_gain"]
    assert any(e["confident"] for e in st)  # the trace exercises the estimate's gain
    write_c(program, tmp_path, precision=precision)
    lib = compile_shared([tmp_path / f for f in LIBRARY_FILES], tmp_path / "libhdt.so",
                         compiler=COMPILERS[0], flags=STRICT_FLAGS)
    c = CController(lib, precision)
    u_c = c.run(r, y, q)
    assert np.max(np.abs(u_c - u_py)) <= 1e-9 * np.max(np.abs(u_py))
    np.testing.assert_allclose(c.learned(), py.learned_blob(), rtol=1e-9, atol=1e-9)
