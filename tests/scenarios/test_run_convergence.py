"""The paper's dob-rlc on its pendulum: the analysis predicts per speed what the run does.

Issue 13's must-show: quasi-constant, 24 revolutions, the order-2 amplitude over
the last 4. Where :func:`hdtorque.app.stability.run_prediction` predicts that
the learner converges within the run it is at most 0.3 x IMC's; where it
predicts it does not, it is not better than 0.7 x IMC's. The prediction is of
the learner itself, so the runs are made with the supervisor off
(``controller.supervisor_revolutions = 0``); what the supervisor adds is in
``test_the_supervisor_only_stops_what_the_learner_would_not_learn``.

The 28 speeds from 5 to 59 rev/s are ``check_long``; the normal suite has a
converging and a diverging speed, and the drift-limited 19 rev/s the analysis
mispredicts (a strict xfail: it fails loudly once the prediction is right).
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


SHORT = {11.0: "converges", 41.0: "diverges"}
#: Known miss: at 19 rev/s the run is drift-limited (the residual grows from revolution 8 as
#: the torque passes the gear's first breakpoint and the speed the resonance it moves to),
#: the analysis, linearized on the gear's first stiffness segment, predicts convergence.
MISSED = 19.0


@pytest.fixture(scope="module")
def short_prediction():
    return _prediction(sorted([*SHORT, MISSED]))


@pytest.mark.parametrize("speed", sorted(SHORT))
def test_prediction_holds_at_a_converging_and_a_diverging_speed(speed, short_prediction):
    pred = short_prediction[speed]
    assert pred.verdict == SHORT[speed]
    _check(speed, pred)


@pytest.mark.xfail(strict=True, reason="19 rev/s is drift-limited in the run (0.71 x IMC) and "
                                       "predicted to converge: the first-segment linearization "
                                       "misses the ripple's resonance above T1 (issue 13)")
def test_prediction_at_the_drift_limited_speed(short_prediction):
    _check(MISSED, short_prediction[MISSED])


LONG = [float(s) for s in range(5, 61, 2)]
#: Speeds the must-show does not hold at (measured on this branch, 24 revolutions, last 4):
#: 19 rev/s drift-limited (0.71 x IMC) predicted to converge; at 21 and 31 rev/s the run ends
#: in between (0.42 and 0.65 x IMC), so neither a yes nor a no meets both bounds.
LONG_MISSES = {19.0: "drift-limited in the run, predicted to converge",
               21.0: "the run ends at 0.42 x IMC, between the bounds",
               31.0: "the run ends at 0.65 x IMC, between the bounds"}


@pytest.fixture(scope="module")
def long_prediction():
    return _prediction(LONG)


@pytest.mark.check_long
@pytest.mark.parametrize("speed", [
    pytest.param(s, marks=pytest.mark.xfail(strict=True, reason=LONG_MISSES[s]))
    if s in LONG_MISSES else s for s in LONG])
def test_prediction_holds_from_5_to_59_rps(speed, long_prediction):
    _check(speed, long_prediction[speed])


def test_with_a_linear_gear_the_missed_speed_is_predicted_right():
    """The miss at 19 rev/s is the gear's stiffening above T1 = 14 Nm, which the analysis
    linearizes away: with k2 = k3 = k1 the run converges (0.009 x IMC) as predicted (0.005 x),
    and the predicted IMC ripple is the simulated one within 10 % (5.17 and 5.50 Nm)."""
    linear = ("plant.gear_k2=31000", "plant.gear_k3=31000")
    cfg = _config("dob-rlc", MISSED, *linear)
    pred = run_prediction(cfg, build_design(cfg), speeds_rps=[MISSED]).runs[0]
    assert pred.converges
    imc, _ = _order2("imc", MISSED, *linear)
    rlc, _ = _order2("dob-rlc", MISSED, "controller.supervisor_revolutions=0", *linear)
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
