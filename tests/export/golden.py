"""Golden traces for the back-to-back tests: closed-loop runs on the physical actuator.

A trace is the (r, y, q_m) a controller saw in a simulated closed loop
(:func:`hdtorque.app.scenario.run_scenario`), replayed open loop through
Python's ``Controller.step`` and through the compiled C export.
"""

from __future__ import annotations

import functools
import json

import numpy as np

from hdtorque.app.scenario import run_scenario
from hdtorque.config import load_config

#: Revolutions of each scenario: short (make test) and long (>= 2e5 samples, make check-long).
SHORT = {"quasi-constant": ["scenario.revolutions=12"],
         "variable-speed": ["scenario.max_revolutions=15"]}
LONG = {"quasi-constant": ["scenario.revolutions=250"],
        "variable-speed": ["scenario.cycles=30", "scenario.max_revolutions=1000"]}


@functools.lru_cache(maxsize=64)
def golden_trace(kind: str, scenario: str, long: bool = False, faults: bool = False):
    """(r, y, q_m) of ``kind`` in ``scenario``; ``faults`` adds the runtime's fault cases.

    The fault cases: the angle non-finite (NaN) for 5 samples and then +inf for 3
    (an encoder fault: never learned from), and the torque sensor stuck for 2000
    samples.
    """
    items = [f"controller.name={json.dumps(kind)}", f"scenario.name={json.dumps(scenario)}"]
    items += (LONG if long else SHORT)[scenario]
    run = run_scenario(load_config(None, items))
    res = run.result
    r, y, q = res.r.copy(), res.y.copy(), res.q_m.copy()
    if faults:
        n = r.size
        k = n // 3
        q[k:k + 5] = np.nan
        q[k + 5:k + 8] = np.inf
        j = n // 2
        y[j:j + 2000] = y[j]
    return r, y, q
