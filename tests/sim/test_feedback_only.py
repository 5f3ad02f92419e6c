"""The loop's feedback-only specialization (``learn`` None) equals the generic loop bit for bit."""

import numpy as np
import pytest

import hdtorque.sim.run as sim_run
from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.plant import PhysicalActuator
from hdtorque.sim import Reference, simulate
from hdtorque.sim.core import run_loop


class _Generic:
    """run_loop called with ``learn`` = 1 whatever the program (the generic kernels)."""

    def __init__(self):
        self.learns = []
        self.signatures = run_loop.signatures
        self._cache = run_loop._cache

    def __call__(self, *args):
        self.learns.append(args[-1])
        return run_loop(*args[:-1], 1)


@pytest.mark.parametrize("name", ["imc", "dob-feedback"])
def test_feedback_only_loop_equals_the_generic_one(monkeypatch, name):
    design = design_controller(ControllerSettings(name=name))
    plant, ref = PhysicalActuator(), Reference.quasi_constant()  # sensor noise, D/A on
    fast = simulate(plant, design, ref, revolutions=2)
    generic = _Generic()
    monkeypatch.setattr(sim_run, "run_loop", generic)
    slow = simulate(plant, design, ref, revolutions=2)
    assert set(generic.learns) == {None}  # simulate chose the feedback-only loop for it
    for ch in ("y", "u", "u_ff", "d_hat", "y_true", "q_m"):
        np.testing.assert_array_equal(getattr(fast, ch), getattr(slow, ch), err_msg=ch)
    assert [r.order_amplitude_nm for r in fast.revolutions] == [
        r.order_amplitude_nm for r in slow.revolutions]


def test_a_learning_program_runs_the_generic_loop(monkeypatch):
    generic = _Generic()
    monkeypatch.setattr(sim_run, "run_loop", generic)
    res = simulate(PhysicalActuator(), design_controller(ControllerSettings(name="dob-rlc")),
                   Reference.quasi_constant(), revolutions=3)
    assert set(generic.learns) == {1}
    assert res.weights.shape[0] >= 1  # it learned
