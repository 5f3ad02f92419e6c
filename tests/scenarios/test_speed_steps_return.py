"""``speed-steps`` (issue 14, item 3): back at a learned speed, the map's weights from the start.

The dynamometer holds 10, 30, then 10 rps again, 20 revolutions each (ramps of
0.2 s into the second and third steps). dob-rlc-pc learned 10 rps in the first
step; when the speed comes back the weights come from its speed map from the
first sample after the jump (and, through the ramp, from the map's weights
over the speed squared between the speeds it learned), so the first complete
revolution back at 10 rps already has a fraction of IMC's order-2 ripple, and
revolutions 2-5 back are as good as the last ones before the jump to 30 rps.

That second part holds for a jerk-limited dynamometer (``step_ramp_shape =
"s-curve"``) and with order 3 learned as well: the ramp from 30 to 10 rps ends
where order 3 (10.8 rps) and, before, order 2 (16.3 rps) sweep through the
33 Hz mode, which IMC leaves undamped, and an order not compensated through
the ramp leaves that mode ringing into the revolutions back. With the linear
ramp the acceleration's step at its end is a torque step that rings the mode
by itself, above the 6 dB band (measured below).
"""

import math

import numpy as np
import pytest

from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

pytestmark = pytest.mark.slow

STEPS = ['scenario.name="speed-steps"', "scenario.step_speeds_rps=[10, 30, 10]",
         "scenario.step_revolutions=20"]
S_CURVE = ['scenario.step_ramp_shape="s-curve"']
ORDERS_1_TO_4 = ["controller.pc_orders=[1, 2, 3, 4]"]


def _run(name, *extra):
    run = run_scenario(load_config(overrides=[*STEPS, f'controller.name="{name}"', *extra]))
    return run, run.to_dict()["revolutions"]


@pytest.fixture(scope="module")
def runs():
    return {"imc": _run("imc"), "dob-rlc-pc": _run("dob-rlc-pc")}


@pytest.fixture(scope="module")
def s_curve_runs():
    return {"imc": _run("imc", *S_CURVE), "dob-rlc-pc": _run("dob-rlc-pc", *S_CURVE,
                                                              *ORDERS_1_TO_4)}


def _order2(records, idx):
    return float(np.mean([records[i]["order_amplitude_nm"]["2"] for i in idx]))


def _windows(records):
    """Indices: the last 4 revolutions before the jump to 30 rps, the first complete one
    back at 10 rps (no ramp in it), and revolutions 2-5 back."""
    before = [i for i, r in enumerate(records) if r["step"] == 1][-4:]
    back = [i for i, r in enumerate(records) if r["step"] == 3 and not r["ramp"]]
    return before, back[0], back[1:5]


def test_records_carry_the_step_and_its_speed(runs):
    run, rec = runs["imc"]
    assert len(rec) == 60 and not run.result.diverged
    assert [r["step"] for r in rec] == [1] * 20 + [2] * 20 + [3] * 20
    for r in rec:
        if not r["ramp"]:
            assert r["mean_speed_rps"] == pytest.approx(r["step_speed_rps"], rel=5e-3)
    assert sum(r["ramp"] for r in rec) == 8  # 4 revolutions in each 0.2 s ramp


@pytest.mark.parametrize("which", ["runs", "s_curve_runs"])
def test_first_revolution_back_at_10_rps_has_at_most_half_of_imcs_order_2(which, request):
    """Measured (session 5): linear ramp 0.550 Nm against IMC's 2.253 (0.24x); s-curve,
    orders 1-4, 0.139 Nm against 0.892 (0.16x)."""
    both = request.getfixturevalue(which)
    _, imc = both["imc"]
    _, pc = both["dob-rlc-pc"]
    before, first, later = _windows(pc)
    assert _windows(imc)[1] == first
    assert _order2(pc, [first]) <= 0.5 * _order2(imc, [first])


def test_revolutions_2_to_5_back_within_6_db_with_a_jerk_limited_dynamometer(s_curve_runs):
    """The issue's must-show with the s-curve ramp and order 3 learned (measured, session 5:
    0.0116 Nm over revolutions 46-49 against 0.0071 over 17-20, +4.3 dB)."""
    _, pc = s_curve_runs["dob-rlc-pc"]
    before, _, later = _windows(pc)
    assert not s_curve_runs["dob-rlc-pc"][0].result.diverged
    assert abs(20 * math.log10(_order2(pc, later) / _order2(pc, before))) <= 6.0


def _order2_coefficient(run, m):
    """Complex order-2 Fourier coefficient of the transmitted torque over revolution m."""
    res, rev = run.result, run.revolutions[m]
    q = res.q_m[rev.start:rev.stop + 1]
    dq = np.abs(np.diff(q))
    return 2 * np.sum(res.y_true[rev.start:rev.stop] * np.exp(-2j * q[:-1]) * dq) / np.sum(dq)


def _imc_transient(run, records, idx):
    """Mean |IMC's order-2 coefficient - its steady value (the last 6 revolutions)| over idx."""
    steady = np.mean([_order2_coefficient(run, m)
                      for m in range(len(records) - 6, len(records))])
    return float(np.mean([abs(_order2_coefficient(run, m) - steady) for m in idx]))


def test_the_linear_ramps_own_transient_back_at_10_rps_is_above_the_6_db_band(runs):
    """Why the next test fails: IMC's order-2 coefficient in revolutions 2-5 back differs
    from its steady value by more than twice dob-rlc-pc's level before the jump (measured,
    session 5: 0.176, 0.063, 0.012, 0.0045 Nm, mean 0.064 Nm, against 2 x 0.0053 Nm; of it,
    with the kinematic error off, the ramp's torque step alone: mean 0.033 Nm; with the
    s-curve ramp and the kinematic error off: 0.0035 Nm)."""
    imc_run, imc = runs["imc"]
    _, pc = runs["dob-rlc-pc"]
    before, _, later = _windows(pc)
    assert _imc_transient(imc_run, imc, later) > 2.0 * _order2(pc, before)


@pytest.mark.xfail(strict=True, reason="linear ramp: measured +19.1 dB (0.048 Nm over "
                   "revolutions 46-49 against 0.0053 Nm over 17-20), below the ramp's own "
                   "transient (the test above); the s-curve ramp passes (+4.3 dB)")
def test_revolutions_2_to_5_back_within_6_db_of_the_last_before_the_jump(runs):
    _, pc = runs["dob-rlc-pc"]
    before, _, later = _windows(pc)
    assert abs(20 * math.log10(_order2(pc, later) / _order2(pc, before))) <= 6.0
