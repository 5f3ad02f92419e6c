"""What a simulation imports (issue 16: the command line's start is part of its cost).

python-control imports scipy.signal and matplotlib.pyplot, about 3 s of every
command's start on the reference machine, more than a short simulation. The
design, the scenario and its stability warnings run on hdtorque's own
realizations (:class:`hdtorque.lti.ContinuousLTI`, :mod:`hdtorque.lti.transforms`),
so ``hdtorque simulate`` imports none of them; the python-control forms are
made when asked for.
"""

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

import hdtorque
from hdtorque import cli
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


def _child(code: str, env_update: dict | None = None, drop=()) -> str:
    env = {k: v for k, v in os.environ.items() if k not in drop}
    env.update(env_update or {})
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300, env=env)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip()


def test_the_package_and_the_cli_module_load_no_numerics():
    # so that the command line can set the BLAS threads before numpy loads
    out = _child("import sys, hdtorque, hdtorque.cli\n"
                 "print(sorted(m for m in ('numpy', 'numba', 'scipy', 'hdtorque._numba_cache')"
                 " if m in sys.modules))")
    assert out == "[]"


@pytest.mark.parametrize("package", ["lti", "controllers", "plant", "sim"])
def test_each_kernel_package_runs_the_cache_guard_before_its_kernels(package):
    init = Path(hdtorque.__file__).parent / package / "__init__.py"
    tree = ast.parse(init.read_text())
    first = next(n for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom))
    assert isinstance(first, ast.ImportFrom) and first.level == 2 and first.module is None
    assert [a.name for a in first.names] == ["_numba_cache"]


def test_importing_a_kernel_package_runs_the_guard():
    out = _child("import sys, hdtorque\nprint('hdtorque._numba_cache' in sys.modules)\n"
                 "from hdtorque.sim import simulate\n"
                 "print('hdtorque._numba_cache' in sys.modules)")
    assert out.split() == ["False", "True"]


_MAIN = """
import os
from hdtorque.cli import main
code = main(["config", "show"])
print(code, os.environ.get("OPENBLAS_NUM_THREADS"), len(os.listdir("/proc/self/task")))
"""


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs /proc")
def test_the_command_line_runs_one_blas_thread():
    out = _child(_MAIN, drop=cli.BLAS_THREAD_VARIABLES).splitlines()[-1].split()
    assert out[:2] == ["0", "1"]
    assert out[2] == "1"  # no OpenBLAS thread beside the main one


@pytest.mark.parametrize("var", ["OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"])
def test_a_number_of_threads_the_user_set_is_kept(var):
    out = _child(_MAIN, {var: "2"}, drop=cli.BLAS_THREAD_VARIABLES).splitlines()[-1].split()
    assert out[0] == "0"
    assert out[1] == ("2" if var == "OPENBLAS_NUM_THREADS" else "None")


def test_a_loaded_numpy_is_left_alone(monkeypatch):
    for var in cli.BLAS_THREAD_VARIABLES:
        monkeypatch.delenv(var, raising=False)
    assert "numpy" in sys.modules  # the tests import it
    cli._one_blas_thread()
    assert "OPENBLAS_NUM_THREADS" not in os.environ
