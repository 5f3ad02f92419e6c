"""The C port of dob-rlc-pc's speed map across a jump, back to back with Python.

A ``speed-steps`` run 10 -> 30 -> 10 rps (s-curve ramps): on the way back the map is read
through the ramp across the gap between the two learned speeds (the weights over the speed
squared, :mod:`hdtorque.controllers.map_kernel`), then at 10 rps.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from export_helpers import COMPILERS

from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config
from hdtorque.controllers import Controller
from hdtorque.controllers.layout import S_MAP_JUMP, S_SPEED_EST
from hdtorque.export.build import STRICT_FLAGS, CController, compile_shared
from hdtorque.export.c_code import LIBRARY_FILES, write_c

pytestmark = pytest.mark.skipif(not COMPILERS, reason="no C compiler")

ITEMS = ['controller.name="dob-rlc-pc"', "controller.pc_orders=[1, 2, 3, 4]",
         'scenario.name="speed-steps"', "scenario.step_speeds_rps=[10, 30, 10]",
         "scenario.step_revolutions=8", 'scenario.step_ramp_shape="s-curve"']


def test_speed_map_across_a_jump_in_c_equals_python(tmp_path):
    run = run_scenario(load_config(None, ITEMS), trace=True)
    program, res = run.design.program(), run.result
    r, y, q = res.r.copy(), res.y.copy(), res.q_m.copy()
    py = Controller(program)
    u_py = np.empty(r.size)
    gap_reads = 0
    for k, (a, b, c) in enumerate(zip(r, y, q, strict=True)):
        u_py[k] = py.step(a, b, c)
        st = py.learned_state()
        speed = abs(st[S_SPEED_EST]) / (2 * math.pi)
        gap_reads += st[S_MAP_JUMP] == 2.0 and 13.0 < speed < 27.0
    assert gap_reads > 0  # the trace reads the map between the learned speeds
    write_c(program, tmp_path, precision="double")
    lib = compile_shared([tmp_path / f for f in LIBRARY_FILES], tmp_path / "libhdt.so",
                         compiler=COMPILERS[0], flags=STRICT_FLAGS)
    c = CController(lib, "double")
    u_c = c.run(r, y, q)
    assert np.max(np.abs(u_c - u_py)) <= 1e-9 * np.max(np.abs(u_py))
    np.testing.assert_allclose(c.learned(), py.learned_blob(), rtol=1e-9, atol=1e-9)
