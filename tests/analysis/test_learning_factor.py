"""hdtorque.analysis.learning_factor and gear_stiffness: the learner's factor with transients,
the stiffness a ripple meets on the piecewise gear."""

import numpy as np
import pytest

from hdtorque import paper
from hdtorque.analysis.condition_15 import condition_15
from hdtorque.analysis.gear_stiffness import equivalent_stiffness, spring_torque
from hdtorque.analysis.learning_factor import learning_factor
from hdtorque.analysis.loop_models import discrete_plant
from hdtorque.analysis.revolution_map import revolution_map
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator

RLC = design_controller()


def _clamped(**kw):
    act = PhysicalActuator(ActuatorParams(**kw), initial_speed_rps=-19.0, load="constant-speed")
    return act.linearize(load="clamped", operating_torque=20.0)


def test_factor_is_the_revolution_maps_where_condition_15_is_wrong():
    """The dynamometer with the gear's second stiffness at 18-21 rev/s: (15) says 1.06-1.43
    (diverges), the exact map 0.87-0.94, the closed form within 0.02 of it."""
    plant = _clamped(gear_k1=50000.0)
    speeds = [17.0, 19.0, 21.0, 25.0]
    exact = revolution_map(RLC, plant, speeds_rps=speeds, revolutions=1).rho
    fast = np.abs(learning_factor(RLC, discrete_plant(plant, RLC.dt, "zoh"), speeds))
    c15 = condition_15(RLC, plant, speeds_rps=speeds).rho[:, 0]
    assert fast == pytest.approx(exact, abs=0.02)
    assert c15[1] > 1.3 and fast[1] < 0.95


def test_away_from_the_resonance_it_is_the_maps_too():
    """5 and 10 rev/s on the first segment: above (15) by Q_do's delay, as the exact map."""
    plant = _clamped()
    speeds = [5.0, 10.0]
    fast = np.abs(learning_factor(RLC, discrete_plant(plant, RLC.dt, "zoh"), speeds))
    exact = revolution_map(RLC, plant, speeds_rps=speeds, revolutions=1).rho
    assert fast == pytest.approx(exact, abs=0.02)
    assert np.all(fast > condition_15(RLC, plant, speeds_rps=speeds).rho[:, 0])


def test_factor_needs_a_fourier_learner():
    pd = discrete_plant(paper.nominal_plant(), RLC.dt, "zoh")
    with pytest.raises(ValueError, match="Fourier-form"):
        learning_factor(design_controller(ControllerSettings(name="imc")), pd, [10.0])


def test_equivalent_stiffness_is_the_springs_first_harmonic():
    """Local slope for a small ripple, a blend across a breakpoint; the first harmonic of the
    spring's torque for the twist amplitude it implies."""
    p = ActuatorParams()
    k, _, _ = p.stiffness_segments()
    assert float(equivalent_stiffness(p, 10.0, 1e-6)) == pytest.approx(k[0])
    assert float(equivalent_stiffness(p, 30.0, 1.0)) == pytest.approx(k[1])
    keq = equivalent_stiffness(p, np.array([12.0, 14.0, 16.0]), 6.0)
    assert np.all((keq > k[0]) & (keq < k[1])) and np.all(np.diff(keq) > 0)
    # check the fixed point: the ripple of amplitude A has the twist amplitude A / k_eq
    x = 6.0 / float(keq[1])
    d0 = p.gear_t1 / k[0]
    phi = np.linspace(0, 2 * np.pi, 4001)[:-1]
    f = spring_torque(p, d0 + x * np.sin(phi))
    assert 2 * np.mean(f * np.sin(phi)) == pytest.approx(6.0, rel=1e-3)
    assert float(spring_torque(p, -d0)) == pytest.approx(-p.gear_t1)
