"""The speed above which order-2 learning stops converging: condition (15) vs the simulator.

The physical actuator runs the constant-speed scenario (load driven by the
dynamometer at -v rev/s, r = 0, kinematic-error ripple as in ActuatorParams)
with the paper's dob-rlc design; the prediction uses the clamped
linearization, the plant that scenario runs on. Sensor noise, resolution and
D/A quantization are switched off for a clean trend (with them on the
bisection ends at the same speeds to 0.1 rev/s). The learned-weight bound is
raised to 1000 Nm so that divergence shows as growth.

Measured with this file (rev/s; gear ratio 100, all well below 100 rev/s):

=============  =========  ==============  =========
motor inertia  (15) G_d   revolution map  simulated
=============  =========  ==============  =========
0.3 kg m^2     35.83      34.05           32.87
0.2 kg m^2     17.26      17.44           16.70
=============  =========  ==============  =========

The remaining 2-4 % between the revolution map and the simulation come from
the kinematic error itself, which modulates the gear ratio along the angle (a
periodically time-varying plant): with the ripple amplitudes scaled by 0.1 the
simulated limits move to 33.9 and 17.45 rev/s.
"""

import dataclasses
import math

import numpy as np
import pytest
import scipy.optimize

from hdtorque.analysis.orders import revolution_metrics
from hdtorque.analysis.revolution_map import revolution_map
from hdtorque.analysis.stability import condition_8, convergence_limit_rps
from hdtorque.controllers.design import design_controller
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator
from hdtorque.sim.reference import Reference
from hdtorque.sim.run import simulate

#: the theory is linear: no command limit, no measurement bound, no supervisor
UNGUARDED = {"max_command_nm": 1e9, "max_measurement_nm": 1e12, "supervisor_revolutions": 0}

QUIET = {"sensor_noise": 0.0, "sensor_resolution": 0.0, "dac_bits": 0}


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc", max_feedforward_nm=1e3,
                                                **UNGUARDED))


def order2_trend(design, params, speed_rps, revolutions=40):
    """Per-revolution factor of the order-2 error: exp of the slope of log(amplitude),
    from revolution 2 until the amplitude has tripled (before the gear stiffens)."""
    act = PhysicalActuator(params, initial_speed_rps=-speed_rps, load="constant-speed")
    res = simulate(act, design, Reference(const=0.0), revolutions=revolutions, y_limit=1e5)
    a = np.array([m.order_amplitude_nm[2]
                  for m in revolution_metrics(res.t, res.q_m, res.e, orders=[2])])
    k = [2]
    for i in range(3, len(a)):
        if a[i] > 3 * a[2]:
            break
        k.append(i)
    x = np.asarray(k, float)
    if x.size < 3:  # tripled within two revolutions: clearly diverging
        return math.inf
    slope = np.linalg.lstsq(np.c_[x, np.ones_like(x)], np.log(a[k]), rcond=None)[0][0]
    return math.exp(slope)


def simulated_limit(design, params, lo, hi, iterations=7):
    assert order2_trend(design, params, lo) < 1.0 < order2_trend(design, params, hi)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if order2_trend(design, params, mid) < 1.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@pytest.fixture(scope="module")
def limits(design):
    out = {}
    for jm in (0.3, 0.2):
        params = dataclasses.replace(ActuatorParams(motor_inertia=jm), **QUIET)
        plant = PhysicalActuator(params, initial_speed_rps=-20.0,
                                 load="constant-speed").linearize(load="clamped")
        assert condition_8(design, plant).holds
        pred = convergence_limit_rps(design, plant, lo_rps=1.0, hi_rps=120.0, step_rps=0.5)

        def map_minus_one(v, plant=plant):
            return revolution_map(design, plant, speeds_rps=[v], revolutions=2).rho[0] - 1.0

        lifted = scipy.optimize.brentq(map_minus_one, 0.8 * pred, 1.1 * pred, xtol=0.01)
        sim = simulated_limit(design, params, 0.75 * pred, 1.15 * pred)
        out[jm] = {"predicted_15": pred, "revolution_map": lifted, "simulated": sim}
    return out


def test_predicted_limit_matches_simulation(limits):
    for jm, r in limits.items():
        assert r["simulated"] == pytest.approx(r["predicted_15"], rel=0.10), (jm, r)
        assert r["simulated"] == pytest.approx(r["revolution_map"], rel=0.05), (jm, r)
        assert r["predicted_15"] < 100.0  # order 2 at well under 200 Hz


def test_motor_inertia_moves_both(limits):
    """0.3 -> 0.2 kg m^2 raises the clamped resonance (32.6 -> 39.7 Hz) into the order-2
    band and halves the limit, in the prediction and in the simulation alike."""
    a, b = limits[0.3], limits[0.2]
    assert b["predicted_15"] < 0.6 * a["predicted_15"]
    assert b["simulated"] < 0.6 * a["simulated"]
    ratio_pred = b["predicted_15"] / a["predicted_15"]
    ratio_sim = b["simulated"] / a["simulated"]
    assert ratio_sim == pytest.approx(ratio_pred, rel=0.1)


def test_noise_and_quantization_do_not_move_the_verdict(design):
    params = ActuatorParams(motor_inertia=0.3)  # noise, resolution, 12-bit D/A on
    assert order2_trend(design, params, 32.0) < 1.0 < order2_trend(design, params, 34.0)
