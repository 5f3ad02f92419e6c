"""The learned blob moves between Python and C, and a foreign one is refused."""

from __future__ import annotations

import numpy as np
import pytest
from export_helpers import program_of
from golden import golden_trace

from hdtorque.controllers import Controller, ControllerSettings, design_controller
from hdtorque.errors import ParameterError


@pytest.mark.parametrize("kind", ["dob-rlc", "dob-rlc-memory", "dob-rlc-pc"])
def test_blob_moves_from_c_to_python_and_back(kind, c_controller):
    r, y, q = golden_trace(kind, "quasi-constant")
    half = r.size // 2
    c = c_controller(kind)
    c.run(r[:half], y[:half], q[:half])
    blob = c.learned()
    assert blob.size == Controller(program_of(kind)).learned_blob().size
    py = Controller(program_of(kind))
    py.set_learned_blob(blob)
    c2 = c_controller(kind)
    assert c2.set_learned(py.learned_blob()) == 0
    u_py = np.array([py.step(a, b, cc) for a, b, cc in zip(r[half:], y[half:], q[half:],
                                                            strict=True)])
    u_c = c2.run(r[half:], y[half:], q[half:])
    assert py.revolutions_learned > 0
    assert np.max(np.abs(u_c - u_py)) <= 1e-9 * np.max(np.abs(u_py))
    # what was learned is used: a fresh controller commands otherwise
    fresh = c_controller(kind).run(r[half:half + 2000], y[half:half + 2000], q[half:half + 2000])
    assert np.max(np.abs(fresh - u_c[:2000])) > 1e-3


def test_foreign_or_broken_blob_is_refused(c_controller):
    c = c_controller("dob-rlc")
    good = c.learned()
    other = design_controller(ControllerSettings(name="dob-rlc", orders=(2.0, 4.0))).program()
    foreign = Controller(other).learned_blob()
    assert c.set_learned(foreign) == -1  # another length
    same_length = good.copy()
    same_length[0] += 1.0
    assert c.set_learned(same_length) == -2  # another fingerprint
    bad = good.copy()
    bad[-1] = np.nan
    assert c.set_learned(bad) == -3
    assert c.set_learned(good) == 0
    py = Controller(program_of("dob-rlc"))
    other_gain = design_controller(ControllerSettings(name="dob-rlc", q_do_cutoff_hz=150.0))
    with pytest.raises(ParameterError, match="fingerprint"):
        py.set_learned_blob(Controller(other_gain.program()).learned_blob())
    with pytest.raises(ParameterError, match="values"):
        py.set_learned_blob(good[:-1])
