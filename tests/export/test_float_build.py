"""The float32 build in the loop: order 2 reduced within 1 dB of the double build.

The angle starts at 1e7 rad, where a float32 multi-turn angle has a resolution
of 1 rad; the float build takes the angle within the turn (computed in double,
as an encoder's single-turn reading) and counts the turns itself.
"""

from __future__ import annotations

import numpy as np
from closed_loop import run_closed_loop

from hdtorque import paper
from hdtorque.analysis.orders import revolution_metrics
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator
from hdtorque.sim.reference import Reference

Q0 = 1e7
REVOLUTIONS = 16


def order2(kind, precision, angle, c_controller):
    act = PhysicalActuator(ActuatorParams(), initial_speed_rps=-paper.INITIAL_SPEED_RPS, q0=Q0)
    dt = paper.TS
    n = int(REVOLUTIONS * 2 * np.pi / abs(act.initial_speed) / dt)
    t, q, e = run_closed_loop(c_controller(kind, precision, angle), act,
                              Reference.quasi_constant(), n, dt, wrapped=angle == "wrapped")
    revs = revolution_metrics(t, q, e)
    return float(np.mean([m.order_amplitude_nm[2] for m in revs[-4:]]))


def test_float_build_reduces_order_2_within_1_db_of_double(c_controller):
    imc = order2("imc", "double", "unwrapped", c_controller)
    double = order2("dob-rlc", "double", "unwrapped", c_controller)
    single = order2("dob-rlc", "float", "wrapped", c_controller)
    red_double = 20 * np.log10(imc / double)
    red_float = 20 * np.log10(imc / single)
    print(f"FLOAT order 2 at q0=1e7: imc {imc:.4f} Nm, double {double:.4f} Nm "
          f"({red_double:.2f} dB), float {single:.4f} Nm ({red_float:.2f} dB)")
    assert red_double > 6.0  # the learning works at all
    assert abs(red_float - red_double) <= 1.0
