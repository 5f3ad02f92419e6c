"""Programs and the runtime Controller: what build_program refuses, what load() checks."""

import numpy as np
import pytest

from hdtorque.controllers import ControllerSettings, build_program, design_controller
from hdtorque.errors import DataError, ParameterError


@pytest.mark.parametrize("kw,msg", [
    ({"gain_speeds": ()}, "gain_speeds must be a non-empty"),
    ({"gain_speeds": (2.0, 1.0), "orders": (2,)}, "gain_speeds must be increasing"),
    ({"orders": ()}, "needs at least one order"),
    ({"orders": (2.0,), "map_bins": 4, "map_range": (0.0, 0.0)}, "map_range must be finite"),
])
def test_build_program_refuses_what_kernels_cannot_run(kw, msg):
    d = design_controller(ControllerSettings(name="dob-rlc"))
    reals = [d.imc.k, d.imc.model, d.dob.q_do, d.dob.q_do_pinv]
    with pytest.raises(ParameterError, match=msg):
        build_program("dob-rlc", reals, d.dt, **kw)
    with pytest.raises(ParameterError, match="needs n_grid >= 1"):
        build_program("dob-rlc-memory", reals, d.dt)


def test_load_checks_the_orders(tmp_path):
    a = design_controller(ControllerSettings(name="dob-rlc")).controller()
    a.save(tmp_path / "s.npz")
    b = design_controller(ControllerSettings(name="dob-rlc", orders=(4.0,))).controller()
    with pytest.raises(DataError, match="orders"):
        b.load(tmp_path / "s.npz")


def test_load_refuses_another_controller_and_junk(tmp_path):
    ctrl = design_controller(ControllerSettings(name="dob-rlc")).controller()
    ctrl.save(tmp_path / "learned.npz")
    with pytest.raises(DataError, match="not of 'imc'"):
        design_controller(ControllerSettings(name="imc")).controller().load(
            tmp_path / "learned.npz")
    (tmp_path / "junk.npz").write_text("no")
    with pytest.raises(DataError, match="cannot read"):
        ctrl.load(tmp_path / "junk.npz")
    with pytest.raises(ParameterError, match="state must have shape"):
        ctrl.load_state(np.zeros(3))


def _resonance(f_hz, zeta, dt=1.024e-4):
    from scipy.signal import cont2discrete

    from hdtorque.lti.realize import DiscreteLTI

    w = 2 * np.pi * f_hz
    a = np.array([[0.0, 1.0], [-w * w, -2 * zeta * w]])
    ad, bd, cd, dd, _ = cont2discrete((a, np.array([[0.0], [w * w]]), np.array([[1.0, 0.0]]),
                                       np.array([[0.0]])), dt, method="zoh")
    return DiscreteLTI(ad, bd.ravel(), cd.ravel(), float(dd[0, 0]), dt, "zoh")


def test_resume_ramp_lasts_two_periods_of_the_models_least_damped_pair():
    from hdtorque.controllers.layout import P_RAMP_IN_STEP
    from hdtorque.controllers.program import RAMP_IN_S, resume_ramp_s

    d = design_controller(ControllerSettings(name="dob-rlc"))
    ramp = resume_ramp_s(d.imc.model)  # P_n: 32.6 Hz, damping 0.068 (damped 32.48 Hz)
    assert ramp == pytest.approx(2 / 32.48, rel=1e-3)
    assert d.controller().program.floats[P_RAMP_IN_STEP] == pytest.approx(d.dt / ramp)
    f_d = 20.0 * np.sqrt(1 - 0.05 ** 2)
    assert resume_ramp_s(_resonance(20.0, 0.05)) == pytest.approx(2 / f_d, rel=1e-6)
    assert resume_ramp_s(_resonance(20.0, 0.9)) == RAMP_IN_S  # no lightly damped pair
    assert resume_ramp_s(None) == RAMP_IN_S
