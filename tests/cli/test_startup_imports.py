"""What a simulation imports (issue 16: the command line's start is part of its cost).

python-control imports scipy.signal and matplotlib.pyplot, about 3 s of every
command's start on the reference machine, more than a short simulation. The
design, the scenario and its stability warnings run on hdtorque's own
realizations (:class:`hdtorque.lti.ContinuousLTI`, :mod:`hdtorque.lti.transforms`),
so ``hdtorque simulate`` imports none of them; the python-control forms are
made when asked for.
"""

import subprocess
import sys

from hdtorque.controllers import registry

HEAVY = ("control", "scipy.signal", "matplotlib", "pandas", "pyarrow", "dask")

# everything `hdtorque simulate` does before the compiled loop, for every kind and both
# scenarios of the paper (the loop itself is numba: no import at run time)
_CHILD = """
import sys
from hdtorque.app.checks import scenario_warnings
from hdtorque.app.preflight import nyquist_warnings
from hdtorque.app.scenario import build_scenario
from hdtorque.cli.options import config_from
for scenario in ("quasi-constant", "variable-speed"):
    for name in sys.argv[1].split(","):
        cfg = config_from(None, [], **{"scenario.name": f'"{scenario}"',
                                       "controller.name": f'"{name}"'})
        nyquist_warnings(cfg)
        scenario_warnings(build_scenario(cfg))
print(",".join(m for m in sys.argv[2].split(",") if m in sys.modules))
"""


def test_simulate_imports_no_python_control_scipy_signal_or_matplotlib():
    proc = subprocess.run([sys.executable, "-c", _CHILD, ",".join(registry.names()),
                           ",".join(HEAVY)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "", f"imported: {proc.stdout.strip()}"


def test_python_control_forms_are_still_there():
    import control

    from hdtorque import paper
    from hdtorque.analysis.loop_models import linearized_plant
    from hdtorque.plant.physical import PhysicalActuator

    assert isinstance(paper.nominal_plant(), control.TransferFunction)
    lin = PhysicalActuator(load="constant-speed").linearize()
    assert isinstance(lin, control.StateSpace)
    assert isinstance(linearized_plant(), control.StateSpace)
    model = PhysicalActuator(load="constant-speed").linear_model()
    assert (model.A == lin.A).all() and (model.C == lin.C).all()
    assert abs(model.dcgain() - float(lin.dcgain())) < 1e-12
