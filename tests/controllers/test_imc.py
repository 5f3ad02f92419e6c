import math

import control as ct
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.controllers import DEFAULT_WC, ImcParams, design_imc
from hdtorque.errors import DesignError, ParameterError
from hdtorque.lti import discretize
from hdtorque.plant import LinearPlant
from hdtorque.sim import Reference, simulate


def test_nominal_loop_gives_q_im():
    design = design_imc(ImcParams(method="tustin"))
    ref = Reference(amp_t=2.0, freq_t_hz=7.0, const=0.5)
    res = simulate(LinearPlant(method="tustin"), design, ref, duration=0.3)
    q = discretize(design.q_im_zpk(), paper.TS, method="tustin").to_control()
    _, yq = ct.forced_response(q, res.t, res.r)
    assert np.max(np.abs(res.y - yq)) < 1e-9


def test_step_disturbance_is_rejected():
    res = simulate(LinearPlant(step=2.0, step_time=0.05), design_imc(), duration=1.5)
    assert np.max(np.abs(res.e)) > 0.5  # the step did disturb the loop
    assert abs(res.e[-1]) < 1e-6        # integrator hidden in (1 - Q_im)^-1


def _closed_loop_radius(wc):
    design = design_imc(ImcParams(wc=wc))
    k = design.k.to_control()
    m = design.model.to_control()
    c = ct.feedback(k, m, sign=+1)
    p = discretize(paper.nominal_plant(), paper.TS, method="zoh").to_control()
    return np.max(np.abs(ct.feedback(p * c, 1).poles()))


def test_stable_range_of_wc_with_zoh_plant():
    """With P = ZOH(P_n) and the Tustin controller, IMC is stable for every wc in
    [2 pi 1 Hz, 2 pi 4000 Hz] (all closed-loop poles inside the unit circle)."""
    for f in (1, 10, 40, 100, 300, 1000, 2000, 4000):
        assert _closed_loop_radius(2 * math.pi * f) < 1.0


def test_default_wc_is_documented():
    assert math.isclose(DEFAULT_WC, 2 * math.pi * 40)


@pytest.mark.parametrize("kw,msg", [
    ({"wc": 0.0}, "wc must be > 0 rad/s, got 0.0"),
    ({"wc": -3.0}, "wc must be > 0 rad/s, got -3.0"),
    ({"wc": 2 * math.pi * 6000}, "Nyquist"),
    ({"dt": 0.0}, "dt must be > 0 s, got 0.0"),
    ({"method": "euler"}, "method must be one of"),
    ({"wc": float("nan")}, "wc must be a finite number"),
])
def test_bad_params(kw, msg):
    with pytest.raises(ParameterError, match=msg):
        ImcParams(**kw)


def test_non_invertible_plants():
    with pytest.raises(DesignError, match="unstable"):
        design_imc(nominal=ct.tf([1.0], [1.0, -2.0]))
    with pytest.raises(DesignError, match="non-minimum-phase"):
        design_imc(nominal=ct.tf([-1.0, 1.0], [1.0, 3.0, 2.0]))
    with pytest.raises(DesignError, match="relative degree 5"):
        design_imc(nominal=ct.zpk([], [-1, -2, -3, -4, -5], 120))
    with pytest.raises(DesignError, match="finite"):
        design_imc(nominal=ct.tf([1.0], [1.0, np.inf]))


def test_step_from_python_equals_simulation():
    design = design_imc()
    res = simulate(LinearPlant(step=1.0, step_time=0.01), design, Reference(amp_t=1, freq_t_hz=3),
                   duration=0.05)
    ctrl = design.controller()
    u = np.array([ctrl.step(r, y, q) for r, y, q in zip(res.r, res.y, res.q_m, strict=True)])
    assert np.array_equal(u, res.u)
