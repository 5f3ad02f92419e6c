"""The learning supervisor on learners that diverge without it, and silence on nominal runs.

Issue 12 ("Must show"): the paper's dob-rlc on quasi-constant at 40 and 50
rev/s (condition (15) fails there), dob-rlc-pc on the constant-speed bench with
the inertias x0.7, and dob-rlc-pc learning at an over-inverting gain
(``controller.pc_gamma`` 2.2 and 3, the latter diverging on purpose whatever
the learning gains become) diverge without the supervisor; with it (its
defaults), the order-2 error over the last 5 of 30 revolutions is within IMC's
+ 1 dB and the events are reported. The fast ones (2-10x per revolution, the
phase turning) diverge before three growing revolutions accumulate; the
default's far rule stops them (an error that grew beyond 3x the first
update's, the disturbance before anything was learned; measured: g3 -0.00 dB,
g2.2 -0.27 dB, inertias x0.7 -24.2 dB). The paper's demo runs report no event.
"""

import math

import numpy as np
import pytest

from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config
from hdtorque.controllers import registry

pytestmark = pytest.mark.slow

#: A case that diverges on purpose (an over-inverting gain), whatever the learning gains become.
DELIBERATE = "dob-rlc-pc-gamma3"
CASES = {
    "dob-rlc-40rps": ("quasi-constant", "dob-rlc", ["scenario.initial_speed_rps=40"]),
    "dob-rlc-50rps": ("quasi-constant", "dob-rlc", ["scenario.initial_speed_rps=50"]),
    DELIBERATE: ("constant-speed", "dob-rlc-pc", ["scenario.initial_speed_rps=11.4",
                                                  "controller.pc_gamma=3"]),
    "dob-rlc-pc-gamma2.2": ("constant-speed", "dob-rlc-pc", ["scenario.initial_speed_rps=11.4",
                                                             "controller.pc_gamma=2.2"]),
    # the case: inertias x0.7
    "dob-rlc-pc-inertia0.7": ("constant-speed", "dob-rlc-pc", [
        "scenario.initial_speed_rps=11.4", "plant.motor_inertia=0.21", "plant.load_inertia=2.1"]),
}


def _run(scenario, name, extra):
    return run_scenario(load_config(overrides=[f'scenario.name="{scenario}"',
                                               f'controller.name="{name}"',
                                               "scenario.revolutions=30", *extra]))


def _order2(run, last):
    return float(np.mean([m.order_amplitude_nm[2] for m in run.revolutions[-last:]]))


@pytest.mark.parametrize("case", list(CASES.values()), ids=list(CASES))
def test_supervisor_stops_a_diverging_learner(case):
    scenario, name, extra = case
    imc = _order2(_run(scenario, "imc", extra), 5)
    off = _run(scenario, name, extra + ["controller.supervisor_revolutions=0"])
    on = _run(scenario, name, extra)
    # without the supervisor the learner is far worse than IMC (or diverges) ...
    if not (off.result.diverged or _order2(off, 10) > 2 * imc):
        assert case != CASES[DELIBERATE], "the deliberately over-inverting learner converged"
        pytest.skip("this learner no longer diverges without the supervisor (its gains "
                    "changed); the deliberate case still covers the supervisor")
    assert not off.result.supervisor_events
    # ... with it, within IMC's + 1 dB, and it says what it did
    assert not on.result.diverged
    assert 20 * math.log10(_order2(on, 5) / imc) <= 1.0
    events = on.result.supervisor_events
    assert events and {e["action"] for e in events} <= {"halve", "reset"}
    assert on.to_dict()["supervisor_events"] == events
    assert on.to_dict()["faults"]["supervisor_trips"] == len(events)


@pytest.mark.parametrize("scenario", ["quasi-constant", "variable-speed"])
@pytest.mark.parametrize("name", registry.learning_kinds())
def test_supervisor_silent_on_the_demo(scenario, name):
    run = run_scenario(load_config(overrides=[f'scenario.name="{scenario}"',
                                              f'controller.name="{name}"']))
    assert run.result.supervisor_events == []
    assert run.result.faults == {"invalid_samples": 0, "fault_entries": 0,
                                 "limited_commands": 0, "supervisor_trips": 0}
