"""``hdtorque design imc``: the robust IMC bandwidth from the command line."""

import json

import pytest

from hdtorque.cli import main

BOX = ["--vary", "plant.stiffness_scale=0.8:1.2:2", "--vary", "plant.inertia_scale=0.7:1.3:2"]


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_has_exactly_the_issues_keys_and_the_corner_binds(capsys):
    code, out, err = run(capsys, "design", "imc", *BOX, "--json")
    assert code == 0, err
    d = json.loads(out)
    assert list(d) == ["wc_rad_s", "wc_hz", "nominal_wc_rad_s", "worst_plant", "margin"]
    assert d["worst_plant"] == {"plant.stiffness_scale": 0.8, "plant.inertia_scale": 1.3}
    assert d["margin"] == 0.001 and 0 < d["wc_rad_s"] < d["nominal_wc_rad_s"]


def test_text_says_the_wc_and_how_to_use_it(capsys):
    code, out, _ = run(capsys, "design", "imc", *BOX, "--margin", "0.0005")
    assert code == 0
    assert "binding plant: plant.stiffness_scale=0.8, plant.inertia_scale=1.3" in out
    assert "--set controller.wc=" in out


@pytest.mark.parametrize("args, match", [
    (["--vary", "motor_inertia=0.2:0.3:2"], "--vary expects plant.FIELD=LO:HI:N"),
    (["--vary", "plant.nope=1:2:2"], "unknown ActuatorParams field"),
    (["--margin", "1.5"], "margin must be in"),
])
def test_bad_inputs_are_one_line_and_exit_2(capsys, args, match):
    code, _, err = run(capsys, "design", "imc", *args)
    assert code == 2 and match in err and len(err.strip().splitlines()) == 1
