"""The paper's dob-rlc on its pendulum: the analysis predicts per speed what the run does.

Issue 13's must-show: quasi-constant, 24 revolutions, the order-2 amplitude over
the last 4. Where :func:`hdtorque.app.stability.run_prediction` predicts that
the learner converges within the run it is at most 0.3 x IMC's; where it
predicts it does not, it is not better than 0.7 x IMC's. The prediction is of
the learner itself, so the runs are made with the supervisor off
(``controller.supervisor_revolutions = 0``); what the supervisor adds is in
``test_the_supervisor_only_stops_what_the_learner_would_not_learn``.

The 28 speeds from 5 to 59 rev/s are ``check_long``; the normal suite has a
converging, a diverging and a drift-limited speed.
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
    assert len(m) == REVOLUTIONS
    return mean_order_amplitude(m, 2, REVOLUTIONS - WINDOW), run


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


SHORT = {11.0: "converges", 19.0: "drift-limited", 41.0: "diverges"}


@pytest.fixture(scope="module")
def short_prediction():
    return _prediction(sorted(SHORT))


@pytest.mark.parametrize("speed", sorted(SHORT))
def test_prediction_holds_at_three_speeds(speed, short_prediction):
    pred = short_prediction[speed]
    assert pred.verdict == SHORT[speed]
    _check(speed, pred)


@pytest.mark.check_long
def test_prediction_holds_from_5_to_59_rps():
    speeds = [float(s) for s in range(5, 61, 2)]
    pred = _prediction(speeds)
    wrong = []
    for s in speeds:
        try:
            _check(s, pred[s])
        except AssertionError as exc:
            wrong.append(str(exc))
    assert not wrong, wrong
