"""``make bench``'s python-control loop (benchmarks/pycontrol_loop.py) is the simulator's loop.

The benchmark's reference re-implements the actuator and the IMC in plain Python over the
plant program's own tables: a change of a table's layout must show here, not only in
``make bench``.
"""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import pycontrol_loop  # noqa: E402
import run as bench  # noqa: E402

from hdtorque.sim import simulate  # noqa: E402


def test_python_control_loop_agrees_with_the_simulator():
    act, design, ref = bench._setup()
    res = simulate(act, design, ref, duration=0.06)
    loop, x0 = pycontrol_loop.closed_loop(act, design, ref)
    resp = pycontrol_loop.run(loop, x0, res.y.size, design.dt)
    y_pc = resp.outputs[0]
    assert res.samples > 500  # past the integrator's history fill: exponential steps
    assert np.max(np.abs(res.y - y_pc)) <= bench.TOLERANCE * np.max(np.abs(y_pc))
