import json

import numpy as np
import pytest

from hdtorque import paper
from hdtorque.cli import main
from hdtorque.ident import (
    FrfData,
    MultisineParams,
    load_model,
    multisine,
    nominal_realization,
    simulate_experiment,
    write_csv,
)

PN = paper.nominal_plant()
PN_POLES = paper.nominal_plant_zpk()[1]


def run_json(capsys, argv):
    assert main(argv) == 0
    out = capsys.readouterr().out
    return json.loads(out)  # only one JSON object on stdout


def max_pole_error(poles):
    poles = np.array([complex(*p) for p in poles])
    return max(np.min(np.abs(poles - p)) / abs(p) for p in PN_POLES)


def test_simulate_json(capsys):
    # P_n with the former defaults (--simulate now runs the actuator model and picks the
    # numerator order: see test_ident_actuator.py)
    res = run_json(capsys, ["identify", "--simulate", "--plant", "nominal", "--num-order", "3",
                            "--json"])
    for key in ("num", "den", "poles", "dc_gain", "max_error", "rms_error", "error"):
        assert key in res
    assert len(res["den"]) == 5 and len(res["num"]) == 4
    assert max_pole_error(res["poles"]) < 0.03
    assert res["dc_gain"] == pytest.approx(float(PN.dcgain()), rel=0.03)
    assert res["reference"]["max_pole_error_pct"] < 3.0
    assert res["source"]["kind"] == "simulate"


def test_frf_file_to_model_file_and_plot(tmp_path, capsys):
    f = np.geomspace(1.0, 500.0, 200)
    csv = write_csv(tmp_path / "frf.csv", FrfData(f, PN(2j * np.pi * f)))
    model = tmp_path / "model.toml"
    res = run_json(capsys, ["identify", str(csv), "--order", "4", "--num-order", "0", "--json",
                            "--out", str(model), "--plot", "--plot-dir", str(tmp_path / "p")])
    assert np.allclose(res["den"], paper.PN_DEN, rtol=1e-8)
    assert np.allclose(load_model(model).den[0][0], res["den"])
    png = tmp_path / "p" / "frf_bode.png"
    assert res["plot"] == str(png) and png.read_bytes()[:4] == b"\x89PNG"


def test_time_file_text_output(tmp_path, capsys):
    ex = multisine(MultisineParams(f_lo_hz=1.0, f_hi_hz=500.0, period_samples=8192,
                                   periods=5, amplitude=5.0))
    data = simulate_experiment(nominal_realization(), ex, noise_std=0.01, seed=2)
    csv = write_csv(tmp_path / "run.csv", data)
    assert main(["identify", str(csv), "--period-samples", "8192", "--f-hi-hz", "500"]) == 0
    out = capsys.readouterr().out
    assert "Identified 4 poles, numerator order 0" in out  # P_n's form, chosen by default
    assert "32.5" in out and "171" in out  # the two pairs of P_n, Hz
    res = run_json(capsys, ["identify", str(csv), "--json"])  # H1 with Welch averaging
    assert res["source"]["estimator"] == "h1"
    assert max_pole_error(res["poles"]) < 0.03


@pytest.mark.parametrize(("argv", "message"), [
    (["identify"], "hdtorque: error: give either a CSV FILE or --simulate, got neither"),
    (["identify", "x.csv", "--simulate"],
     "hdtorque: error: give either a CSV FILE or --simulate, got both"),
    (["identify", "--simulate", "--order", "0"],
     "hdtorque: error: order must be an integer >= 1, got 0"),
    (["identify", "--simulate", "--noise-std", "-1"],
     "hdtorque: error: noise_std must be >= 0 Nm, got -1.0"),
    (["identify", "--simulate", "--f-hi-hz", "9000"],
     "hdtorque: error: f_hi_hz must be below the Nyquist frequency"),
])
def test_errors_are_one_line_exit_2(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(message)


@pytest.mark.parametrize(("text", "message"), [
    ("freq,re,im\n1,1,0\n", "header must be t,u,y or freq_hz,re,im or freq_hz,mag_db,phase_deg"),
    ("freq_hz,re,im\n1,1,0\n2,nan,0\n", "line 3: re must be finite, got nan"),
    ("freq_hz,re,im\n1,1,0\n2,1,0\n3,1,0\n", "need at least 8 data rows, got 3"),
    ("freq_hz,re,im\n" + "".join(f"{10 - k},1,0\n" for k in range(9)),
     "freq_hz must be strictly increasing"),
])
def test_bad_files_are_one_line_exit_2(tmp_path, capsys, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    assert main(["identify", str(path), "--json"]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert captured.out == "" and len(err) == 1
    assert err[0].startswith(f"hdtorque: error: {path}") and message in err[0]


def test_missing_file_exit_2(tmp_path, capsys):
    assert main(["identify", str(tmp_path / "none.csv")]) == 2
    assert capsys.readouterr().err.strip().endswith("none.csv: no such file")
