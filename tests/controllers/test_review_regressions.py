"""Regressions found in review: kernels fed bad values, boundary cases, CLI edges."""

import math

import numpy as np
import pytest

from hdtorque.analysis import revolution_bounds
from hdtorque.cli import main
from hdtorque.controllers import ControllerSettings, build_program, design_controller
from hdtorque.errors import DataError, ParameterError
from hdtorque.plant import Harmonic, LinearPlant, PhysicalActuator
from hdtorque.sim import Reference, simulate


@pytest.mark.parametrize("name", ["dob-rlc", "dob-rlc-memory", "rlc-error", "dob-rlc-pc"])
def test_non_finite_angle_is_never_learned_from(name):
    ctrl = design_controller(ControllerSettings(name=name)).controller()
    for k in range(3000):
        ctrl.step(0.0, 0.1, -0.007 * k)
    before = ctrl.learned_state()
    for bad in (math.nan, math.inf, -math.inf):
        ctrl.step(0.0, 0.1, bad)
    after = ctrl.learned_state()
    assert np.array_equal(before, after)


def test_nan_map_range_is_refused():
    with pytest.raises(ParameterError, match="pc_speed_max_rps must be a finite number"):
        ControllerSettings(name="dob-rlc-pc", pc_speed_max_rps=math.nan)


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


@pytest.mark.parametrize("speed", [11.4, -11.4])
def test_revolution_stop_counts_complete_revolutions_both_ways(speed):
    plant = LinearPlant(speed_rps=speed, harmonics=(Harmonic(order=2, amplitude=0.3),))
    res = simulate(plant, design_controller(ControllerSettings(name="dob-rlc")), revolutions=5)
    assert len(revolution_bounds(res.q_m)) == 5


def test_ideal_tracking_senses_the_reference():
    res = simulate(PhysicalActuator(), design_controller(ControllerSettings(name="imc")),
                   Reference.quasi_constant(), revolutions=2, ideal_tracking=True)
    assert np.max(np.abs(res.y_true - res.r)) == 0.0


def test_dob_feedback_estimate_has_the_sign_of_eq_6():
    ends = {}
    for name in ("dob-feedback", "dob-rlc"):
        res = simulate(LinearPlant(step=1.0), design_controller(ControllerSettings(name=name)),
                       duration=0.3)
        ends[name] = res.d_hat[-1]
    assert ends["dob-feedback"] == pytest.approx(ends["dob-rlc"], abs=0.05)


def test_reference_cycles_must_be_an_integer():
    for bad in (math.inf, math.nan, 0, 1.5):
        with pytest.raises(ParameterError, match="cycles must be an integer >= 1"):
            Reference(cycles=bad)


def test_multi_cell_jump_sets_the_right_entry_boundary():
    two_pi = 2 * math.pi
    # up through cells 0, 1, a jump back down from cell 2 to cell 0, then up again
    q = two_pi * np.array([0.1, 0.5, 1.2, 2.1, 0.5, 1.5, 2.5, 3.5])
    bounds = revolution_bounds(q)
    # complete: cell 1 (entered at 1, left at 2); after the jump, cell 0 is entered from its
    # upper boundary 1 and left through 1 again: no revolution; then cells 1 and 2
    assert bounds == [(2, 3), (5, 6), (6, 7)]


def test_load_checks_the_orders(tmp_path):
    a = design_controller(ControllerSettings(name="dob-rlc")).controller()
    a.save(tmp_path / "s.npz")
    b = design_controller(ControllerSettings(name="dob-rlc", orders=(4.0,))).controller()
    with pytest.raises(DataError, match="orders"):
        b.load(tmp_path / "s.npz")


def test_cli_edge_cases(tmp_path, capsys):
    assert main(["simulate", "quasi-constant", "--config", str(tmp_path)]) == 2
    assert "cannot be read" in capsys.readouterr().err
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["simulate", "quasi-constant", "--out", str(f),
                 "--set", "scenario.revolutions=1"]) == 2
    assert "--out must be a folder" in capsys.readouterr().err
    assert main(["stability", "--speed-rps", "1:1e9:1e-9", "--json"]) == 2
    err = capsys.readouterr().err
    assert "more than" in err and len(err.strip().splitlines()) == 1
