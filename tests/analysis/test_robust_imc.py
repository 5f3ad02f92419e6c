"""The robust IMC bandwidth (issue 14, item 2): condition (8) over a box, and by simulation.

On the box stiffness_scale 0.8..1.2 x inertia_scale 0.7..1.3 (clamped plant), the
paper's wc = 2 pi 40 rad/s fails (8) on the softest-heaviest corner; the robust wc
is checked here twice: by condition (8) on every plant of the box at wc and just
above it, and by simulation of IMC alone on the binding plant (its linearization
sampled by the simulator, no command limit, no measurement bound), which must
settle at wc and grow at 1.2 wc.
"""

import math

import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis.condition_8 import condition_8
from hdtorque.analysis.robust_imc import robust_imc_bandwidth
from hdtorque.controllers.imc import DEFAULT_WC, ImcParams, design_imc
from hdtorque.errors import DesignError, ParameterError
from hdtorque.plant.linear import LinearPlant
from hdtorque.plant.physical import PhysicalActuator
from hdtorque.sim.run import simulate

BOX = {"stiffness_scale": (0.8, 1.2, 3), "inertia_scale": (0.7, 1.3, 3)}
DYNO = PhysicalActuator(initial_speed_rps=-12.0, load="constant-speed")


@pytest.fixture(scope="module")
def robust():
    return robust_imc_bandwidth(BOX, actuator=DYNO, points=32, rtol=1e-3)


def test_the_papers_wc_fails_on_the_box_and_the_robust_one_is_lower(robust):
    assert robust.wc < DEFAULT_WC
    assert robust.wc_fail is not None and robust.wc_fail / robust.wc - 1 <= 1e-3
    assert robust.plant.varied == {"stiffness_scale": 0.8, "inertia_scale": 1.3}


def test_condition_8_holds_with_the_margin_on_every_plant_at_wc_and_fails_above(robust):
    at = design_imc(ImcParams(wc=robust.wc))
    above = design_imc(ImcParams(wc=robust.wc_fail))
    res = [condition_8(at, p) for p in robust.plants]
    assert all(r.holds and r.max_pole_radius <= 1 - robust.margin for r in res)
    bad = condition_8(above, robust.plant)
    assert not (bad.holds and bad.max_pole_radius <= 1 - robust.margin)


def test_a_smaller_margin_gives_a_higher_wc_and_too_large_a_margin_none(robust):
    loose = robust_imc_bandwidth(BOX, actuator=DYNO, points=32, rtol=1e-3, margin=0.0005)
    assert loose.wc > robust.wc
    # the heaviest plants' own lightly damped mode has a radius near 0.9989 at every wc
    with pytest.raises(DesignError, match="no wc in .* radius <= 1 - 0.002 on all 9 plants"):
        robust_imc_bandwidth(BOX, actuator=DYNO, points=32, margin=0.002)


def test_json_keys_are_the_issues(robust):
    d = robust.to_dict(DEFAULT_WC)
    assert list(d) == ["wc_rad_s", "wc_hz", "nominal_wc_rad_s", "worst_plant", "margin"]
    assert d["worst_plant"] == {"plant.stiffness_scale": 0.8, "plant.inertia_scale": 1.3}
    assert d["wc_hz"] == pytest.approx(d["wc_rad_s"] / (2 * math.pi))


@pytest.mark.parametrize("margin", [-0.1, 1.0, float("nan")])
def test_bad_margins_are_refused(margin):
    with pytest.raises(ParameterError, match="margin"):
        robust_imc_bandwidth(paper.nominal_plant(), margin=margin)


#: the theory is linear: no command limit, no measurement bound
UNGUARDED = {"max_command_nm": 1e9, "max_measurement_nm": 1e12}


def _growth(plant_sys, wc, seconds=1.0):
    """max |y| over the last fifth of a run with an input-disturbance step, over the first
    fifth's: IMC alone on the linear plant, r = 0."""
    from hdtorque.controllers.design import design_controller
    from hdtorque.controllers.settings import ControllerSettings

    design = design_controller(ControllerSettings(name="imc", wc=wc, **UNGUARDED))
    lp = LinearPlant(sys=plant_sys, speed_rps=12.0, step=1.0)
    res = simulate(lp, design, duration=seconds, y_limit=1e12)
    y = np.abs(res.y_true)
    n = y.size // 5
    return float(y[-n:].max() / y[:n].max())


def test_simulation_imc_settles_at_the_robust_wc_and_grows_above_the_bound_of_8(robust):
    """Fails if a wc were wrong by 20 %: 1.2 x the robust wc (margin 0.001) still settles, but
    by a factor 0.05, not 0.01; 1.2 x the bound of (8) itself (margin 0) grows, by 28 in 1 s and
    more, where 1.0 x it would not."""
    assert _growth(robust.plant.sys, robust.wc) < 0.01
    bound = robust_imc_bandwidth(BOX, actuator=DYNO, points=32, rtol=1e-3, margin=0.0)
    assert bound.plant.varied == robust.plant.varied and bound.wc > 1.2 * robust.wc
    assert _growth(bound.plant.sys, 1.2 * bound.wc) > 10.0


def test_the_binding_pole_is_the_worst_plants_own_resonance_not_the_internal_models(robust):
    """Which pole the margin binds (measured, session 5, 5 x 5 box: at wc = 162.5 rad/s the
    loop's slowest pair is -9.77 +- 150.9j rad/s, the 0.8/1.3 plant's clamped resonance moved
    from its open-loop -10.68 +- 160.1j; the internal model's P_n pair -13.88 +- 204.1j stays in
    the loop at radius 0.99858 whatever wc). That plant's mode decays at 10.7 1/s, the margin
    0.001 asks 9.8 1/s: a small shift binds it, so wc x 1.2 is still stable (instability near
    1.45x, the margin-0 bound 236 rad/s)."""
    z = np.asarray(robust.at_wc.discrete_poles, complex)
    slow = np.log(z[np.argmax(np.abs(z))]) / paper.TS
    worst = robust.plant.varied  # the binding plant (0.8 / 1.3, the first test)
    own = PhysicalActuator(DYNO.params.scaled(worst["stiffness_scale"], worst["inertia_scale"]),
                           load="pendulum").linearize(load="clamped")
    p = np.asarray(own.poles(), complex)
    res = p[np.argmin(-p.real / np.abs(p))]  # its lightly damped pair
    assert abs(abs(slow.imag) - abs(res.imag)) / abs(res.imag) < 0.1
    assert -slow.real < -res.real  # moved toward the margin by the loop
    assert np.max(np.abs(z)) == pytest.approx(1 - robust.margin, abs=2e-6)
    pn = np.asarray(design_imc(ImcParams(wc=robust.wc)).nominal[1], complex)
    pn_res = pn[np.argmin(-pn.real / np.abs(pn))]
    assert abs(np.exp(pn_res * paper.TS)) < 1 - robust.margin  # not binding
