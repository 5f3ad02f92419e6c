import math

import control
import numpy as np
import pytest

from hdtorque import paper
from hdtorque.errors import DataError
from hdtorque.ident import (
    FrfData,
    TimeData,
    fit_rational,
    load_model,
    read_csv,
    read_model,
    save_model,
    write_csv,
)

PN = paper.nominal_plant()
F = np.geomspace(1.0, 500.0, 50)


def write(tmp_path, text, name="data.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def one_line_error(exc_info, *parts):
    msg = str(exc_info.value)
    assert "\n" not in msg
    for part in parts:
        assert part in msg, msg
    return msg


def test_csv_round_trips(tmp_path):
    frf = FrfData(F, PN(2j * np.pi * F))
    back = read_csv(write_csv(tmp_path / "h.csv", frf))
    assert isinstance(back, FrfData) and np.allclose(back.response, frf.response, rtol=1e-15)
    t = np.arange(100) * paper.TS
    data = TimeData(t, np.sin(t), np.cos(t), paper.TS)
    back = read_csv(write_csv(tmp_path / "t.csv", data))
    assert isinstance(back, TimeData) and back.dt == pytest.approx(paper.TS, rel=1e-12)
    assert np.array_equal(back.y, data.y)


def test_csv_polar_any_column_order_comments_and_spaces(tmp_path):
    path = write(tmp_path, "# measured 2026-01-01\n Phase_deg , freq_hz, MAG_DB\n"
                           "0, 1, 0\n\n-90, 10, -20\n")
    frf = read_csv(path)
    assert np.allclose(frf.response, [1.0, -0.1j])
    assert frf.freq_hz.tolist() == [1.0, 10.0]


def test_csv_time_data_written_with_few_digits(tmp_path):
    rows = "\n".join(f"{k * paper.TS:.6g},{math.sin(k):.4f},{math.cos(k):.4f}" for k in range(5000))
    data = read_csv(write(tmp_path, "t,u,y\n" + rows + "\n"))
    assert data.dt == pytest.approx(paper.TS, rel=1e-6)


@pytest.mark.parametrize(("text", "parts"), [
    ("freq_hz,re,im\n1,1,0\n2,nan,0\n3,1,0\n", ("line 3: re must be finite, got nan",)),
    ("t,u,y\n0,1,0\n1e-4,1,inf\n", ("line 3: y must be finite, got inf",)),
    ("freq_hz,re,im\n1,1,0\n3,1,0\n2,1,0\n",
     ("line 4: freq_hz must be strictly increasing, got 2 after 3",)),
    ("freq_hz,re,im\n1,1,0\n1,1,0\n", ("line 3: freq_hz must be strictly increasing",)),
    ("freq_hz,mag_db,phase_deg\n-1,0,0\n2,0,0\n", ("line 2: freq_hz must be >= 0 Hz, got -1",)),
    ("time,input,output\n0,1,1\n", ("line 1: header must be t,u,y or freq_hz,re,im or "
                                    "freq_hz,mag_db,phase_deg, got 'time,input,output'",)),
    ("freq_hz,re\n1,1\n", ("header must be",)),
    ("freq_hz,re,im,extra\n1,1,0,0\n", ("header must be",)),
    ("", ("empty file",)),
    ("freq_hz,re,im\n1,1\n", ("line 2: expected 3 fields, got 2",)),
    ("freq_hz,re,im\n1,abc,0\n", ("line 2: re must be a number, got 'abc'",)),
    ("t,u,y\n0,0,0\n2,0,0\n1,0,0\n", ("line 4: t must be strictly increasing",)),
    ("t,u,y\n0,0,0\n1,0,0\n2,0,0\n3.5,0,0\n", ("t must be uniformly sampled",)),
])
def test_bad_csv_is_a_clear_one_line_error(tmp_path, text, parts):
    path = write(tmp_path, text)
    with pytest.raises(DataError) as exc_info:
        read_csv(path, min_points=1)
    one_line_error(exc_info, str(path), *parts)


def test_fewer_points_than_parameters(tmp_path):
    path = write(tmp_path, "freq_hz,re,im\n1,1,0\n2,1,0\n")
    with pytest.raises(DataError) as exc_info:
        read_csv(path, min_points=8)
    one_line_error(exc_info, str(path), "need at least 8 data rows, got 2")
    with pytest.raises(DataError, match="need at least 4 frequency points to fit 2 poles and 2 "
                                        "numerator coefficients, got 2"):
        fit_rational(read_csv(path), 2)


def test_missing_csv(tmp_path):
    with pytest.raises(DataError, match="no such file"):
        read_csv(tmp_path / "nope.csv")


def test_model_file_round_trip(tmp_path):
    f = np.geomspace(1.0, 500.0, 200)
    fit = fit_rational(FrfData(f, PN(2j * np.pi * f)), 4)
    path = save_model(tmp_path / "model.toml", fit, metadata={"operator": "me"})
    sys = load_model(path)
    assert isinstance(sys, control.TransferFunction)
    assert np.allclose(sys(2j * np.pi * f), fit.fitted, rtol=1e-12)
    stored = read_model(path)
    assert stored.metadata["order"] == 4 and stored.metadata["operator"] == "me"
    assert stored.metadata["poles"][0] == [fit.poles[0].real, fit.poles[0].imag]
    path2 = save_model(tmp_path / "pn.toml", PN)
    assert np.allclose(load_model(path2).den[0][0], paper.PN_DEN)


@pytest.mark.parametrize(("text", "part"), [
    ("num = [1.0\nden = [1.0]\n", "not a valid TOML file"),
    ("num = = 1\n", "not a valid TOML file"),
    ("den = [1.0, 2.0]\n", "missing key 'num'"),
    ("num = [1.0]\n", "missing key 'den'"),
    ("num = [1.0]\nden = [1.0, nan]\n", "den must be finite numbers, got [1.0, nan]"),
    ("num = [inf]\nden = [1.0, 1.0]\n", "num must be finite numbers"),
    ("num = ['a']\nden = [1.0]\n", "num must be a non-empty list of numbers"),
    ("num = []\nden = [1.0]\n", "num must be a non-empty list of numbers"),
    ("num = [1.0]\nden = [0.0, 0.0]\n", "den must not be all zeros"),
    ("num = [1.0, 0.0, 0.0]\nden = [1.0, 1.0]\n", "the model must be proper"),
    ("format = 'other'\nnum = [1.0]\nden = [1.0]\n", "format must be 'hdtorque-model'"),
])
def test_bad_model_file_is_a_clear_one_line_error(tmp_path, text, part):
    path = write(tmp_path, text, "model.toml")
    with pytest.raises(DataError) as exc_info:
        load_model(path)
    one_line_error(exc_info, str(path), part)


def test_missing_model_file(tmp_path):
    with pytest.raises(DataError, match="no such file"):
        load_model(tmp_path / "nope.toml")
