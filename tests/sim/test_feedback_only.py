"""The loop's pruned specializations (``learn`` None: feedback only; ``extras`` None: the paper's
learner) equal the generic loop bit for bit."""

import numpy as np
import pytest

import hdtorque.sim.run as sim_run
from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.plant import PhysicalActuator
from hdtorque.sim import Reference, simulate
from hdtorque.sim.core import run_loop


class _Generic:
    """run_loop called with ``learn`` = ``extras`` = 1 whatever the program (every stage)."""

    def __init__(self):
        self.flags = []
        self.signatures = run_loop.signatures
        self._cache = run_loop._cache

    def __call__(self, *args):
        self.flags.append(args[-2:])
        return run_loop(*args[:-2], 1, 1)


def _same(fast, slow):
    for ch in ("y", "u", "u_ff", "d_hat", "y_true", "q_m"):
        np.testing.assert_array_equal(getattr(fast, ch), getattr(slow, ch), err_msg=ch)
    np.testing.assert_array_equal(fast.weights, slow.weights)
    assert [r.order_amplitude_nm for r in fast.revolutions] == [
        r.order_amplitude_nm for r in slow.revolutions]


@pytest.mark.parametrize("name, flags, revolutions", [
    ("imc", (None, None), 2), ("dob-feedback", (None, None), 2), ("dob-rlc", (1, None), 4)])
def test_pruned_loop_equals_the_generic_one(monkeypatch, name, flags, revolutions):
    design = design_controller(ControllerSettings(name=name))
    plant, ref = PhysicalActuator(), Reference.quasi_constant()  # sensor noise, D/A on
    fast = simulate(plant, design, ref, revolutions=revolutions)
    generic = _Generic()
    monkeypatch.setattr(sim_run, "run_loop", generic)
    slow = simulate(plant, design, ref, revolutions=revolutions)
    assert set(generic.flags) == {flags}  # simulate chose that specialization for it
    _same(fast, slow)
    if name == "dob-rlc":
        assert fast.weights.shape[0] >= 2  # it learned


def test_a_learner_with_other_stages_runs_the_generic_loop(monkeypatch):
    generic = _Generic()
    monkeypatch.setattr(sim_run, "run_loop", generic)
    res = simulate(PhysicalActuator(),
                   design_controller(ControllerSettings(name="dob-rlc-memory")),
                   Reference.quasi_constant(), revolutions=3)
    assert set(generic.flags) == {(1, 1)}
    assert res.weights.shape[0] >= 1  # it learned


def test_the_compile_message_is_said_once_per_specialization(monkeypatch, capsys):
    class Fresh:  # a loop with nothing compiled nor cached
        signatures = []
        _cache = None

    monkeypatch.setattr(sim_run, "_announced", set())
    for learn, extras in [(None, None), (None, None), (1, None), (1, 1), (1, None)]:
        sim_run._announce_compile(Fresh(), learn, extras)
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 3 and all("compiling numba kernels" in line for line in err)
    assert [f"about {sim_run.COMPILE_SECONDS[k][0]} s" in line  # (one process: conftest)
            for k, line in zip(("feedback", "paper", "generic"), err, strict=True)] == [True] * 3

    class Compiled(Fresh):  # the paper's learner's specialization is compiled already
        signatures = [("int64",) * 12 + ("int64", "none")]

    monkeypatch.setattr(sim_run, "_announced", set())
    sim_run._announce_compile(Compiled(), 1, None)
    assert capsys.readouterr().err == ""
