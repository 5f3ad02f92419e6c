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
