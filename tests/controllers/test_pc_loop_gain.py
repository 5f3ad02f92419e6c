"""dob-rlc-pc's gains from the scenario's own load (issue 13)."""

import math

import numpy as np
import pytest

from hdtorque.controllers.design import design_controller
from hdtorque.controllers.loops import learning_gain_discrete
from hdtorque.controllers.pc_loop_gain import (
    DISAGREE,
    LoadOperatingPoints,
    free_load_slowed,
    gain_table_from_samples,
    loop_gain_table,
    loop_plants,
    operating_points,
    torque_feature_usable,
    warn_left_out,
)
from hdtorque.controllers.settings import ControllerSettings
from hdtorque.errors import LearningWarning, ParameterError
from hdtorque.plant.physical import ActuatorParams
from hdtorque.sim.reference import Reference


@pytest.fixture(scope="module")
def design():
    return design_controller(ControllerSettings(name="dob-rlc-pc", pc_orders=(2.0,)))


@pytest.fixture(scope="module")
def pendulum_plants():
    ops = operating_points("pendulum", Reference.quasi_constant(), speed_rps=20.0,
                           revolutions=150, gear_ratio=100.0, points=8)
    return loop_plants(ActuatorParams(), ops)


def test_operating_points_follow_the_reference_over_the_travel():
    ops = operating_points("pendulum", Reference.quasi_constant(), speed_rps=11.4,
                           revolutions=24, gear_ratio=100.0, points=5)
    assert ops.load_angles_rad[0] == 0.0
    assert ops.load_angles_rad[-1] == pytest.approx(-2 * math.pi * 25 / 100)
    np.testing.assert_allclose(ops.torques_nm, -35.4 * np.sin(ops.load_angles_rad), atol=1e-9)
    clamped = operating_points("clamped", Reference(const=5.0), speed_rps=11.4, revolutions=24,
                               gear_ratio=100.0)
    assert clamped.torques_nm == (5.0,) and clamped.load_angles_rad == (0.0,)


@pytest.mark.parametrize("kw", [{"load": "free"}, {"torques_nm": ()},
                                {"speed_range_rps": (5.0, 1.0)}])
def test_operating_points_reject_bad_values(kw):
    args = {"load": "pendulum", "torques_nm": (0.0,), "load_angles_rad": (0.0,),
            "speed_rps": 10.0, "speed_range_rps": (5.0, 15.0)} | kw
    with pytest.raises(ParameterError):
        LoadOperatingPoints(**args)


def test_clamped_inverse_diverges_on_the_pendulum_where_the_load_gain_contracts(
        design, pendulum_plants):
    """Order 2 at 20 rps (40 Hz, next to the free load's resonance): P_n's inverse gain
    diverges on the free pendulum at some operating point, the minimax gain contracts on all."""
    speeds = 2 * math.pi * np.array([20.0])
    g = np.array([learning_gain_discrete(design, p, 2 * speeds)[0] for p in pendulum_plants])
    k_nominal = 1.0 / learning_gain_discrete(design, design.imc.nominal, 2 * speeds)[0]
    assert np.max(np.abs(1 - k_nominal * g)) > 1.0
    table = loop_gain_table(design, pendulum_plants, speeds, (2.0,), 1.0)
    assert 0 < table.contraction[0, 0] < 0.9
    assert np.max(np.abs(1 - table.gain[0, 0] * g)) == pytest.approx(table.contraction[0, 0])


def test_an_order_no_gain_contracts_is_left_out_with_a_warning():
    # at the first speed the set's gains point in opposite directions: no K contracts both
    g = np.array([[[1.0], [1.0]], [[-1.0], [1.2j]]])  # [plant, speed, order]
    speeds = 2 * math.pi * np.array([5.0, 10.0])
    table = gain_table_from_samples(speeds, (2.0,), g, 1.0)
    assert table.gain[0, 0] == 0 and table.contraction[0, 0] == 1.0
    assert table.gain[1, 0] != 0 and table.contraction[1, 0] < 1.0
    with pytest.warns(LearningWarning, match="order 2 is not learned"):
        warn_left_out(table, (4.0, 11.0))
    assert table.left_out((8.0, 30.0)) == {}


def test_design_on_the_load_uses_the_loop_gain_table(design):
    s = ControllerSettings(name="dob-rlc-pc", pc_orders=(2.0,), pc_speed_min_rps=18.0,
                           pc_speed_max_rps=22.0, pc_speed_points=3)
    ops = operating_points("pendulum", Reference.quasi_constant(), speed_rps=20.0,
                           revolutions=30, gear_ratio=100.0, points=4)
    on_load = design_controller(s, load=ops)
    on_pn = design_controller(s)
    assert not np.allclose(on_load.gain, on_pn.gain, rtol=0.1)
    plants = loop_plants(ActuatorParams(), ops)
    table = loop_gain_table(on_load, plants, on_load.gain_speeds, (2.0,), s.pc_gamma,
                            free_load_gamma=s.pc_free_load_gamma)
    np.testing.assert_allclose(on_load.gain, table.gain)
    # the run's torques (0-34 Nm) cross the gear's 14 Nm breakpoint where order 2's loop
    # gains on the two segments disagree (40 Hz, next to the free resonance): no torque slope
    assert table.disagree((18.0, 22.0)) > DISAGREE
    assert on_load.settings.pc_schedule_torque_nm == 0.0 and s.pc_schedule_torque_nm > 0


def test_torque_slope_kept_across_the_breakpoint_where_the_segments_agree():
    """25 rps: the run's torques cross 14 Nm but orders 1, 2, 4 (25-31, 50-62, 100-125 Hz
    over the run's drift) sit away from the free load's resonance, so the slope stays."""
    s = ControllerSettings(name="dob-rlc-pc", pc_speed_min_rps=20.0, pc_speed_max_rps=35.0,
                           pc_speed_points=16)
    ops = operating_points("pendulum", Reference.quasi_constant(), speed_rps=25.0,
                           revolutions=30, gear_ratio=100.0, points=6)
    assert not torque_feature_usable(ActuatorParams(), ops)  # crosses, segments not looked at
    on_load = design_controller(s, load=ops)
    assert on_load.settings.pc_schedule_torque_nm == s.pc_schedule_torque_nm


def test_free_load_slows_only_the_orders_that_couple_through_the_speed():
    orders = (1.0, 2.0, 4.0)
    spread = np.array([[0.0, 0.1, 0.2], [0.0, 0.5, 0.1]])
    sens = np.array([[0.3, 1.0, 6.0], [0.3, 1.0, 1.0]])
    slowed = free_load_slowed(orders, spread, sens)
    # order 1 always; order 4 where its gain moves fast with the speed; all where the
    # linearizations disagree
    np.testing.assert_array_equal(slowed, [[True, False, True], [True, True, True]])


def test_free_load_gain_contracts_on_every_linearization(design, pendulum_plants):
    speeds = 2 * math.pi * np.array([11.4, 20.0, 40.0])
    table = loop_gain_table(design, pendulum_plants, speeds, (2.0,), 1.0, free_load_gamma=0.5)
    assert np.all(table.contraction < 1.0)
    g = np.array([learning_gain_discrete(design, p, 2 * speeds) for p in pendulum_plants])
    np.testing.assert_allclose(np.max(np.abs(1 - table.gain[:, 0] * g), axis=0),
                               table.contraction[:, 0])
    # 11.4 rps: order 2 away from the resonance, full (spread-floored) gain; 20 rps: slowed
    clamped_like = loop_gain_table(design, pendulum_plants, speeds, (2.0,), 1.0)
    assert abs(table.gain[0, 0]) >= 0.99 * abs(clamped_like.gain[0, 0])
    assert abs(table.gain[1, 0]) < 0.75 * abs(clamped_like.gain[1, 0])


def test_torque_feature_kept_within_one_stiffness_segment_and_on_a_clamped_load():
    act = ActuatorParams()
    within = LoadOperatingPoints("pendulum", (1.0, 10.0), (0.0, -0.3), 10.0, (5.0, 15.0))
    across = LoadOperatingPoints("pendulum", (1.0, 20.0), (0.0, -0.6), 10.0, (5.0, 15.0))
    clamped = LoadOperatingPoints("clamped", (20.0,), (0.0,), 10.0, (5.0, 15.0))
    assert torque_feature_usable(act, within) and torque_feature_usable(act, clamped)
    assert not torque_feature_usable(act, across)


def test_gain_is_slowed_by_the_plant_sets_spread(design, pendulum_plants):
    speeds = 2 * math.pi * np.array([10.0, 17.0])
    one = loop_gain_table(design, pendulum_plants[:1], speeds, (2.0,), 1.0)
    many = loop_gain_table(design, pendulum_plants, speeds, (2.0,), 1.0)
    assert np.all(one.contraction < 0.02)  # one plant: deadbeat
    assert np.all(np.abs(many.gain) < np.abs(one.gain))
    assert np.all(many.contraction < 1.0)
