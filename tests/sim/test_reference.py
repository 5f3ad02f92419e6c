import math

import numpy as np
import pytest

from hdtorque import paper
from hdtorque.controllers import design_imc
from hdtorque.plant import LinearPlant
from hdtorque.sim import Reference, simulate


@pytest.mark.parametrize("ref", [Reference.quasi_constant(), Reference.variable_speed(),
                                 Reference.variable_speed(cycles=2),
                                 Reference(amp_t=2.0, freq_t_hz=3.0, phase_t=0.4, const=1.0)])
def test_compiled_reference_equals_python(ref):
    res = simulate(LinearPlant(speed_rps=-40.0), design_imc(), ref, duration=0.6)
    assert np.allclose(res.r, ref.value(res.t, res.q_m), rtol=0, atol=1e-12)


def test_eq18_and_its_repetition():
    q = -np.array([0.5, 4.9, 5.1, 9.9, 10.1, 14.9, 15.1, 19.9, 20.1]) * 2 * math.pi
    base = paper.reference_quasi_constant(q)
    single = Reference.variable_speed().value(0.0, q) - base
    assert np.allclose(single, np.where(q >= -10 * math.pi, -1.2, 1.2))
    double = Reference.variable_speed(cycles=2).value(0.0, q) - base
    assert np.allclose(double, [-1.2, -1.2, 1.2, 1.2, -1.2, -1.2, 1.2, 1.2, 1.2])
