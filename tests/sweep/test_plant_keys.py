"""plant.stiffness_scale, plant.inertia_scale and plant.ke_scale as ordinary --set keys."""

import dataclasses

import numpy as np
import pytest

from hdtorque.config import load_config
from hdtorque.errors import ConfigError
from hdtorque.plant.physical import ActuatorParams, PhysicalActuator


def _arrays(params):
    act = PhysicalActuator(params)
    return act.parameter_array(), act.initial_state()


def test_scales_act_on_top_of_explicit_values():
    cfg = load_config(overrides=["plant.gear_k1=30000", "plant.motor_inertia=0.25",
                                 "plant.stiffness_scale=1.1", "plant.inertia_scale=0.8",
                                 "plant.ke_scale=1.5"])
    p = cfg.plant
    assert p.gear_k1 == 30000 and p.motor_inertia == 0.25  # explicit values kept
    explicit = dataclasses.replace(
        p, stiffness_scale=1.0, inertia_scale=1.0, ke_scale=1.0,
        gear_k1=30000 * 1.1, gear_k2=p.gear_k2 * 1.1, gear_k3=p.gear_k3 * 1.1,
        sensor_stiffness=p.sensor_stiffness * 1.1, motor_inertia=0.25 * 0.8,
        load_inertia=p.load_inertia * 0.8,
        ke_amplitudes=tuple(1.5 * a for a in p.ke_amplitudes))
    for a, b in zip(_arrays(p), _arrays(explicit), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-14, atol=0)
    np.testing.assert_allclose(p.stiffness_segments()[0], explicit.stiffness_segments()[0],
                               rtol=1e-14)
    assert PhysicalActuator(p).params.motor_inertia == pytest.approx(0.2)


@pytest.mark.parametrize("key", ["stiffness_scale", "inertia_scale"])
def test_each_scale_changes_the_plant(key):
    base = _arrays(ActuatorParams())[0]
    assert not np.array_equal(base, _arrays(ActuatorParams(**{key: 1.2}))[0])


def test_ke_scale_zero_removes_the_ripple():
    p = PhysicalActuator(ActuatorParams(ke_scale=0.0)).params
    assert p.ke_amplitudes == (0.0, 0.0, 0.0, 0.0)


@pytest.mark.parametrize("item,needle", [
    ("plant.stiffness_scale=0", "plant.stiffness_scale must be > 0"),
    ("plant.inertia_scale=-1", "plant.inertia_scale must be > 0"),
    ("plant.ke_scale=-0.5", "plant.ke_scale must be >= 0"),
])
def test_bad_scales(item, needle):
    with pytest.raises(ConfigError, match=needle):
        load_config(overrides=[item])
