"""The paper's dob-rlc on its pendulum: the analysis predicts per speed what the run does.

Issue 13's must-show: quasi-constant, 24 revolutions, the order-2 amplitude over
the last 4. Where :func:`hdtorque.app.stability.run_prediction` predicts that
the learner converges within the run it is at most 0.3 x IMC's; where it
predicts it does not, it is not better than 0.7 x IMC's. The prediction is of
the learner itself, so the runs are made with the supervisor off
(``controller.supervisor_revolutions = 0``); what the supervisor adds is in
``test_the_supervisor_only_stops_what_the_learner_would_not_learn``.

The 28 speeds from 5 to 59 rev/s are ``check_long``; the normal suite has a
converging and a diverging speed and 19 rev/s, where the run meets the gear's
second stiffness segment and its learner grows again (predicted since the
analysis follows the stiffness the ripple meets and the loop's transients).
"""

import pytest

from hdtorque.analysis import mean_order_amplitude
from hdtorque.app.scenario import build_design, run_scenario
from hdtorque.app.stability import run_prediction
from hdtorque.config import load_config

REVOLUTIONS = 24
WINDOW = 4
CONVERGED, NOT_CONVERGED = 0.3, 0.7


def _config(name, speed, *extra):
    return load_config(overrides=['scenario.name="quasi-constant"', f'controller.name="{name}"',
                                  f"scenario.initial_speed_rps={speed}",
                                  f"scenario.revolutions={REVOLUTIONS}", *extra])


def _order2(name, speed, *extra):
    run = run_scenario(_config(name, speed, *extra), trace=False)
    m = run.revolutions
    # a run stops early only when it diverges (35 rev/s without the supervisor: |y| > 120 Nm
    # in revolution 22); its last 4 revolutions are then the ones before
    assert len(m) == REVOLUTIONS or run.result.diverged
    return mean_order_amplitude(m, 2, len(m) - WINDOW), run


def _prediction(speeds):
    cfg = _config("dob-rlc", speeds[0])
    conv = run_prediction(cfg, build_design(cfg), speeds_rps=speeds)
    return {r.speed_rps: r for r in conv.runs}


def _check(speed, pred):
    imc, _ = _order2("imc", speed)
    rlc, _ = _order2("dob-rlc", speed, "controller.supervisor_revolutions=0")
    ratio = rlc / imc
    if pred.converges:
        assert ratio <= CONVERGED, (speed, pred.verdict, pred.ratio, ratio)
    else:
        assert ratio >= NOT_CONVERGED, (speed, pred.verdict, pred.ratio, ratio)
    return ratio


SHORT = {11.0: True, 19.0: False, 41.0: False}


@pytest.fixture(scope="module")
def short_prediction():
    return _prediction(sorted(SHORT))


@pytest.mark.parametrize("speed", sorted(SHORT))
def test_prediction_holds_at_a_converging_and_two_diverging_speeds(speed, short_prediction):
    """19 rev/s: the torque passes T1 = 14 Nm in revolution 7, the learner's factor on the
    second segment is 1.12-1.15 per revolution (transients included), the run ends at 0.71 x
    IMC (predicted 0.96 x)."""
    pred = short_prediction[speed]
    assert pred.converges is SHORT[speed]
    _check(speed, pred)


LONG = [float(s) for s in range(5, 61, 2)]
#: Speeds the must-show does not hold at (measured on this branch, 24 revolutions, last 4).
#: From revolution ~7 the torque is above T1 and the learner's factor on the gear's second
#: segment exceeds 1 from about 18 to 24 and 31 to 36 rev/s (1.01-1.15 per revolution): the
#: residual, converged by revolution ~8, grows again ~1.1x per revolution (as predicted), so
#: the ratio at 24 revolutions depends on the level it grows from. 21 and 31 rev/s end between
#: the bounds (no verdict can meet both). 17 rev/s is predicted right but at the bound (0.30 x
#: IMC, run 0.069 x: the residual is over-predicted 2.6x in revolution 8). Over 60 revolutions
#: the torque comes back below T1 and the learner reconverges (simulated/predicted: 17:
#: 0.089/0.066, 21: 0.027/0.070, 31: 0.30/2.2 x IMC).
LONG_MISSES = {21.0: "the run ends at 0.42 x IMC, between the bounds (predicted 0.36 x)",
               31.0: "the run ends at 0.65 x IMC, between the bounds (predicted 1.04 x)"}


@pytest.fixture(scope="module")
def long_prediction():
    return _prediction(LONG)


@pytest.mark.check_long
@pytest.mark.parametrize("speed", [
    pytest.param(s, marks=pytest.mark.xfail(strict=True, reason=LONG_MISSES[s]))
    if s in LONG_MISSES else s for s in LONG])
def test_prediction_holds_from_5_to_59_rps(speed, long_prediction):
    _check(speed, long_prediction[speed])


def test_with_a_linear_gear_19_rps_converges_as_predicted():
    """What 19 rev/s does is the gear's stiffening above T1 = 14 Nm: with k2 = k3 = k1 the
    run converges (0.009 x IMC) as predicted (0.005 x), and the predicted IMC ripple is the
    simulated one within 10 % (5.17 and 5.50 Nm)."""
    linear = ("plant.gear_k2=31000", "plant.gear_k3=31000")
    cfg = _config("dob-rlc", 19.0, *linear)
    pred = run_prediction(cfg, build_design(cfg), speeds_rps=[19.0]).runs[0]
    assert pred.converges
    imc, _ = _order2("imc", 19.0, *linear)
    rlc, _ = _order2("dob-rlc", 19.0, "controller.supervisor_revolutions=0", *linear)
    assert rlc / imc <= CONVERGED
    assert pred.imc_amplitude_nm[REVOLUTIONS - WINDOW:REVOLUTIONS].mean() == pytest.approx(
        imc, rel=0.1)


def test_the_supervisor_only_stops_what_the_learner_would_not_learn():
    """Converging (11 rev/s): the supervisor never acts, the run is the learner's. Diverging
    (41 rev/s): it halves then resets order 2, and the run ends at IMC's level (0.99 x)
    instead of the learner's 4.6 x."""
    off, _ = _order2("dob-rlc", 11.0, "controller.supervisor_revolutions=0")
    on, run = _order2("dob-rlc", 11.0)
    assert on == off and not run.result.supervisor_events
    imc, _ = _order2("imc", 41.0)
    off, _ = _order2("dob-rlc", 41.0, "controller.supervisor_revolutions=0")
    on, run = _order2("dob-rlc", 41.0)
    assert [e["action"] for e in run.result.supervisor_events][:2] == ["halve", "reset"]
    assert off / imc >= 3.0 and 0.7 <= on / imc <= 1.3


@pytest.mark.check_long
def test_in_between_at_21_rps_is_a_slow_divergence_that_reconverges():
    """21 rev/s: at 24 revolutions the run is between the bounds (0.42 x IMC) because its
    residual grows again on the gear's second segment; over 60 revolutions the reference's
    torque comes back below T1 and the learner reconverges, as predicted (0.027 x simulated,
    0.070 x predicted)."""
    cfg = load_config(overrides=['scenario.name="quasi-constant"', 'controller.name="dob-rlc"',
                                 "scenario.initial_speed_rps=21", "scenario.revolutions=60"])
    pred = run_prediction(cfg, build_design(cfg), speeds_rps=[21.0]).runs[0]
    assert pred.converges and max(pred.rho[7:40]) > 1.0 > max(pred.rho[:5])
    runs = {}
    for name, extra in (("imc", ()), ("dob-rlc", ("controller.supervisor_revolutions=0",))):
        c = load_config(overrides=['scenario.name="quasi-constant"', f'controller.name="{name}"',
                                   "scenario.initial_speed_rps=21", "scenario.revolutions=60",
                                   *extra])
        runs[name] = mean_order_amplitude(run_scenario(c, trace=False).revolutions, 2, 56)
    assert runs["dob-rlc"] / runs["imc"] <= CONVERGED


#: Off the nominal actuator (the model and the run on the same varied actuator): the speeds
#: whose run ends between the bounds (stiffness x0.9: 31 rev/s at 0.37 x IMC, predicted 0.51 x);
#: every other speed predicted right.
VARIANTS = {"plant.stiffness_scale=0.9": {31.0}, "plant.stiffness_scale=1.1": set()}


@pytest.mark.check_long
@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_prediction_on_a_varied_actuator(variant):
    cfg = _config("dob-rlc", LONG[0], variant)
    conv = run_prediction(cfg, build_design(cfg), speeds_rps=LONG)
    wrong = set()
    for pred in conv.runs:
        imc, _ = _order2("imc", pred.speed_rps, variant)
        rlc, _ = _order2("dob-rlc", pred.speed_rps, "controller.supervisor_revolutions=0",
                         variant)
        ok = rlc / imc <= CONVERGED if pred.converges else rlc / imc >= NOT_CONVERGED
        if not ok:
            wrong.add(pred.speed_rps)
    assert wrong == VARIANTS[variant]
