"""Sweep specification: keys, grids, samples, case numbering, seeds, reproduce lines."""

import shlex

import pytest

from hdtorque.errors import ConfigError
from hdtorque.sweep.run import make_spec
from hdtorque.sweep.spec import MAX_CASES, key_type, parse_sample_item, parse_vary_item


@pytest.mark.parametrize("key,needle", [
    ("plant.bogus", "unknown key plant.bogus"),
    ("nominal.model_file", "swept key must be plant.KEY, scenario.KEY or controller.KEY"),
    ("stiffness_scale", "swept key must be"),
    ("controller.orders", "controller.orders is a list, not a number"),
    ("scenario.name", "scenario.name is a string, not a number"),
])
def test_only_numeric_known_keys(key, needle):
    with pytest.raises(ConfigError, match=needle):
        key_type(key)


def test_key_types():
    assert key_type("plant.stiffness_scale") is float
    assert key_type("plant.ke_scale") is float
    assert key_type("plant.seed") is int
    assert key_type("scenario.revolutions") is int


@pytest.mark.parametrize("text,needle", [
    ("plant.inertia_scale=beta:1:2", "distribution of plant.inertia_scale must be one of "
                                     "uniform, normal, got 'beta'"),
    ("plant.inertia_scale=uniform:1", "--sample expects KEY=uniform:LO:HI"),
    ("plant.inertia_scale=uniform:2:1", "needs HI >= LO"),
    ("plant.inertia_scale=normal:1:-0.1", "needs SD >= 0"),
    ("plant.inertia_scale=uniform:a:1", "--sample expects KEY=uniform:NUMBER:NUMBER"),
])
def test_bad_samples(text, needle):
    with pytest.raises(ConfigError, match=needle):
        parse_sample_item(text)


@pytest.mark.parametrize("text,needle", [
    ("plant.inertia_scale=0.9:1.1", "--vary expects KEY=LO:HI:N"),
    ("plant.inertia_scale=0.9:1.1:0", "N must be an integer >= 1, got 0"),
    ("plant.inertia_scale=0.9:1.1:2.5", "N must be an integer >= 1"),
    ("plant.inertia_scale=0.9:1.1:1", "N = 1 needs LO == HI"),
    ("scenario.revolutions=2:5:3", "integer key"),
    ("plant.ke_orders=1:2:2", "is a list, not a number"),
])
def test_bad_vary(text, needle):
    with pytest.raises(ConfigError, match=needle):
        parse_vary_item(text)


@pytest.mark.parametrize("kwargs,needle", [
    ({"n": 0}, "--n must be an integer >= 1, got 0"),
    ({"last": 0}, "--last must be an integer >= 1"),
    ({"vary": ["plant.inertia_scale=0.9:1.1:1000"], "n": MAX_CASES // 1000 + 1},
     f"at most {MAX_CASES} cases"),
    ({"vary": ["plant.inertia_scale=1:1:1"], "sample": ["plant.inertia_scale=uniform:1:2"]},
     "swept once"),
    ({"controllers": "dob-rlc,pid"}, "controller"),
    ({"overrides": ["plant.bogus=1"]}, "unknown key plant.bogus"),
])
def test_bad_spec(kwargs, needle):
    with pytest.raises(ConfigError, match=needle):
        make_spec("quasi-constant", **kwargs)


def test_imc_always_first():
    assert make_spec("quasi-constant", controllers="dob-rlc,imc,dob-rlc").controllers == (
        "imc", "dob-rlc")
    assert make_spec("quasi-constant", controllers=[]).controllers == ("imc",)


def test_grid_is_cartesian_last_axis_fastest():
    spec = make_spec("quasi-constant", vary=["plant.stiffness_scale=0.9:1.1:3",
                                             "scenario.revolutions=2:4:2"])
    vals = [dict(c.values) for c in spec.cases()]
    assert spec.cases_total == 6
    assert [(v["plant.stiffness_scale"], v["scenario.revolutions"]) for v in vals] == [
        (0.9, 2), (0.9, 4), (1.0, 2), (1.0, 4), (1.1, 2), (1.1, 4)]
    assert all(isinstance(v["scenario.revolutions"], int) for v in vals)


def test_samples_depend_only_on_seed_and_index():
    kw = {"vary": ["plant.stiffness_scale=0.9:1.1:2"], "seed": 7,
          "sample": ["plant.inertia_scale=uniform:0.9:1.1", "plant.ke_scale=normal:1:0.1"]}
    small = make_spec("quasi-constant", n=3, **kw).cases()
    big = make_spec("quasi-constant", n=5, **kw).cases()
    assert big[:len(small)] == small  # a larger --n extends the sweep
    swapped = make_spec("quasi-constant", n=3, vary=kw["vary"], seed=7,
                        sample=kw["sample"][::-1]).cases()
    assert [dict(c.values) for c in swapped] == [dict(c.values) for c in small]
    other = make_spec("quasi-constant", n=3, **{**kw, "seed": 8}).cases()
    assert [dict(c.values)["plant.inertia_scale"] for c in other] != [
        dict(c.values)["plant.inertia_scale"] for c in small]
    # grid points of one sample share its values; samples differ
    a, b = dict(small[0].values), dict(small[1].values)
    assert a["plant.inertia_scale"] == b["plant.inertia_scale"]
    assert dict(small[2].values)["plant.inertia_scale"] != a["plant.inertia_scale"]
    x = [dict(c.values)["plant.inertia_scale"] for c in big]
    assert all(0.9 <= v <= 1.1 for v in x)


def test_noise_seed_per_case_unless_set_or_swept():
    spec = make_spec("quasi-constant", n=3)
    assert [c.seed for c in spec.cases()] == [1, 2, 3]  # plant.seed (1) + the case number
    assert "plant.seed=3" in spec.case(2).items()
    spec = make_spec("quasi-constant", n=3, overrides=["plant.seed=5"])
    assert [c.seed for c in spec.cases()] == [None] * 3
    spec = make_spec("quasi-constant", vary=["plant.seed=10:12:3"])
    assert [dict(c.values)["plant.seed"] for c in spec.cases()] == [10, 11, 12]
    assert all(c.seed is None for c in spec.cases())


def test_config_file_seed_counts_as_set(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[plant]\nseed = 4\n")
    assert make_spec("quasi-constant", n=2, config=f).case(1).seed is None


def test_reproduce_command_round_trips():
    spec = make_spec("constant-speed", controllers="dob-rlc",
                     sample=["plant.stiffness_scale=uniform:0.9:1.1"], n=2, seed=3,
                     overrides=["scenario.torque_nm=5"])
    case = spec.case(1)
    argv = shlex.split(spec.command(case, "dob-rlc"))
    assert argv[:5] == ["hdtorque", "simulate", "constant-speed", "-c", "dob-rlc"]
    sets = argv[6::2]
    assert sets == ["scenario.torque_nm=5", *case.items()]
    value = dict(case.values)["plant.stiffness_scale"]
    assert f"plant.stiffness_scale={value!r}" in sets  # exact round trip of the float
