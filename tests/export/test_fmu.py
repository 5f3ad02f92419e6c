"""The FMU through FMPy, an independent FMI 3.0 client."""

from __future__ import annotations

import dataclasses
import zipfile

import numpy as np
import pytest
from export_helpers import program_of
from golden import golden_trace

from hdtorque.controllers import Controller, ControllerSettings
from hdtorque.export.fmu import build_fmu, platform_tuple

fmpy = pytest.importorskip("fmpy")
from fmpy.validation import validate_fmu  # noqa: E402

#: fmpy's input handling costs O(n) per step for discrete inputs: keep the trace short.
N_SHORT = 2500


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    path = tmp_path_factory.mktemp("fmu") / "controller.fmu"
    settings = dataclasses.asdict(ControllerSettings(name="dob-rlc"))
    return build_fmu(program_of("dob-rlc"), path, settings=settings)


def fmpy_vs_python(fmu, kind, n):
    r, y, q = (a[:n] for a in golden_trace(kind, "quasi-constant"))
    dt = program_of(kind).dt
    sig = np.zeros(n, dtype=[("time", float), ("r", float), ("y", float), ("q_m", float)])
    sig["time"] = np.arange(n) * dt
    sig["r"], sig["y"], sig["q_m"] = r, y, q
    res = fmpy.simulate_fmu(str(fmu), start_time=0.0, stop_time=(n - 1) * dt,
                            output_interval=dt, input=sig, output=["u", "status"])
    ctrl = Controller(program_of(kind))
    u_py = np.array([ctrl.step(a, b, c) for a, b, c in zip(r, y, q, strict=True)])
    # the FMU holds over each step the command of the inputs at the step's start
    u_fmu = res["u"][1:]
    m = u_fmu.size
    assert m >= n - 1
    assert ctrl.revolutions_learned >= 1
    assert np.all(res["status"] == 0)
    return float(np.max(np.abs(u_fmu - u_py[:m])) / np.max(np.abs(u_py[:m])))


def test_fmu_layout_and_validation(fmu):
    names = zipfile.ZipFile(fmu).namelist()
    assert "modelDescription.xml" in names
    assert f"binaries/{platform_tuple()}/hdtorque_controller.so" in names
    for f in ("buildDescription.xml", "hdtorque_controller.c", "hdtorque_params.c",
              "fmu_wrapper.c", "fmi3Functions.h"):
        assert f"sources/{f}" in names
    assert validate_fmu(str(fmu)) == []
    md = fmpy.read_model_description(str(fmu))
    assert md.coSimulation.canGetAndSetFMUstate  # (fmpy spells it so)
    kinds = {v.name: (v.causality, v.type) for v in md.modelVariables}
    assert kinds["status"] == ("output", "UInt32")
    assert kinds["q_m"] == ("input", "Float64")
    assert kinds["wc"][0] == "calculatedParameter"


def test_fmpy_simulation_equals_python(fmu):
    rel = fmpy_vs_python(fmu, "dob-rlc", N_SHORT)
    print(f"FMPY dob-rlc n={N_SHORT} max rel {rel:.3e}")
    assert rel <= 1e-9


def test_fmu_state_get_and_set(fmu, tmp_path):
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(str(fmu))
    d = extract(str(fmu), unzipdir=tmp_path / "x")
    s = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="a")
    s.instantiate()
    s.enterInitializationMode()
    s.exitInitializationMode()
    r, y, q = golden_trace("dob-rlc", "quasi-constant")
    dt = program_of("dob-rlc").dt

    def steps(k0, k1):
        out = []
        for k in range(k0, k1):
            s.setFloat64([1, 2, 3], [r[k], y[k], q[k]])
            s.doStep(k * dt, dt)
            out.append(s.getFloat64([4])[0])
        return np.array(out)

    steps(0, 1500)
    state = s.getFMUState()
    first = steps(1500, 2500)
    s.setFMUState(state)
    again = steps(1500, 2500)
    s.freeFMUState(state)
    s.terminate()
    s.freeInstance()
    np.testing.assert_array_equal(first, again)


@pytest.mark.long
def test_fmpy_simulation_equals_python_long(fmu):
    rel = fmpy_vs_python(fmu, "dob-rlc", 9000)
    print(f"FMPY dob-rlc n=9000 max rel {rel:.3e}")
    assert rel <= 1e-9
