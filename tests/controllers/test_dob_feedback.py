"""``dob-feedback``: the DOB inside the real-time loop."""

import pytest

from hdtorque.controllers import ControllerSettings, design_controller
from hdtorque.plant import LinearPlant
from hdtorque.sim import simulate


def test_dob_feedback_estimate_has_the_sign_of_eq_6():
    ends = {}
    for name in ("dob-feedback", "dob-rlc"):
        res = simulate(LinearPlant(step=1.0), design_controller(ControllerSettings(name=name)),
                       duration=0.3)
        ends[name] = res.d_hat[-1]
    assert ends["dob-feedback"] == pytest.approx(ends["dob-rlc"], abs=0.05)
