"""The example scripts run as a user would run them."""

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).parents[2] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_hardware_loop_learns(capsys):
    _load("hardware_loop").main(revolutions=4)
    out = capsys.readouterr().out
    first, last = (float(x.split()[0]) for x in out.split("revolution ")[1:2] + out.split(
        "last ")[1:2])
    assert last < 0.2 * first


@pytest.mark.slow
def test_design_and_check(capsys):
    _load("design_and_check").main()
    assert "dob-rlc" in capsys.readouterr().out
