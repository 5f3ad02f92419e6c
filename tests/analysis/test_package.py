"""The package's names: every one in ``__all__`` is there, some imported on first use."""

import subprocess
import sys

import pytest

import hdtorque.analysis as analysis


@pytest.mark.parametrize("name", analysis.__all__)
def test_every_public_name_resolves_to_its_definition(name):
    obj = getattr(analysis, name)
    assert getattr(obj, "__name__", name) == name
    assert name in dir(analysis)


def test_lazy_names_are_those_of_their_modules():
    from hdtorque.analysis import ComparisonRow, imc_steady_state
    from hdtorque.analysis.comparison import ComparisonRow as row
    from hdtorque.analysis.steady_state import imc_steady_state as imc

    assert ComparisonRow is row and imc_steady_state is imc


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        analysis.nothing  # noqa: B018


_CHILD = """
import sys
from hdtorque.app.checks import scenario_warnings
from hdtorque.app.scenario import build_scenario
from hdtorque.config import load_config
scenario_warnings(build_scenario(load_config()))
print(",".join(m for m in ("hdtorque.analysis.comparison", "hdtorque.analysis.steady_state")
               if m in sys.modules))
"""


def test_the_simulate_warnings_do_not_import_comparison_or_steady_state():
    proc = subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == ""
