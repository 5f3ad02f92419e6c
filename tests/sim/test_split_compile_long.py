"""Cold compiles on an empty cache, split over two processes (``make check-long``).

Each case is a real first ``simulate`` in a fresh interpreter on an empty
``NUMBA_CACHE_DIR``, one per specialization of the loop (imc: feedback only; dob-rlc: the
paper's stages, the controller's whole half in the helper; dob-rlc-memory: every stage, the
output in this process). It checks two things. First, that ``run_loop``'s own compile compiles
none of the kernels the split gave to either process, so its plan has every signature
right. Second, that the run's samples equal those of this process's kernels, bit for bit.
The short checks are in ``test_split_compile.py``.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.plant import PhysicalActuator
from hdtorque.sim import Reference, simulate

_CHILD = """
import json, sys
from numba.core import event
import hdtorque.sim.run as run
state = {"split": None, "after": []}
class Listener(event.Listener):
    def on_start(self, e):
        pass
    def on_end(self, e):
        if state["split"] is not None and "dispatcher" in e.data:
            state["after"].append(e.data["dispatcher"].py_func.__name__)
event.register("numba:compile", Listener())
plan = run.compile_callees
def split(*args):
    from hdtorque.sim.split_compile import loop_callees
    controller, rest = loop_callees(*args)
    state["planned"] = [d.py_func.__name__ for d, _ in controller + rest]
    state["split"] = plan(*args)
    return state["split"]
run.compile_callees = split
from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.plant import PhysicalActuator
from hdtorque.sim import Reference, simulate
res = simulate(PhysicalActuator(), design_controller(ControllerSettings(name=sys.argv[1])),
               Reference.quasi_constant(), revolutions=2)
print(json.dumps({"split": state["split"], "planned": state["planned"],
                  "after": state["after"], "y": res.y.tolist()}))
"""


@pytest.mark.long
@pytest.mark.parametrize("name", ["imc", "dob-rlc", "dob-rlc-memory"])
def test_a_cold_compile_on_two_processes_compiles_each_kernel_once(tmp_path, name):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), "HDTORQUE_COMPILE_JOBS": "2"}
    proc = subprocess.run([sys.executable, "-c", _CHILD, name], env=env, capture_output=True,
                          text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    assert "compiling numba kernels" in proc.stderr
    assert "second compile process failed" not in proc.stderr
    got = json.loads(proc.stdout)
    assert got["split"] is True
    assert "run_loop" in got["after"]
    assert not set(got["planned"]) & set(got["after"]), got["after"]
    here = simulate(PhysicalActuator(), design_controller(ControllerSettings(name=name)),
                    Reference.quasi_constant(), revolutions=2)
    np.testing.assert_array_equal(np.array(got["y"]), here.y)
