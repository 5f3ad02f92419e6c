"""The registry: every kind list is derived from it; a kind registered in a test conforms."""

import dataclasses

import pytest
from conformance import CHECKS

from hdtorque.analysis import stability
from hdtorque.analysis.loop_models import FOURIER_KINDS, MEMORY_KINDS
from hdtorque.cli.demo import DEFAULT_CONTROLLERS
from hdtorque.controllers import CONTROLLER_NAMES, ControllerSettings, registry
from hdtorque.controllers.kinds.base import ControllerKind, FourierParams
from hdtorque.controllers.kinds.dob_rlc import learner_program
from hdtorque.controllers.stages import Stages
from hdtorque.errors import ParameterError


def _half_gain_program(design):
    """dob-rlc's update with half its gain: w <- w + theta / 2."""
    return learner_program(design, orders=design.orders, gain_re=[0.5] * len(design.orders))


#: A trivial learner defined here only: no other module knows it.
HALF = ControllerKind(name="half-gain-rlc", summary="dob-rlc at half gain (a test kind)",
                      params=FourierParams, stages=Stages(learns_from="d_hat", store="fourier"),
                      program=_half_gain_program, orders=lambda s: s.orders)


def test_every_kind_list_comes_from_the_registry():
    assert CONTROLLER_NAMES == registry.names() == DEFAULT_CONTROLLERS
    assert len(registry.names()) == 7
    assert FOURIER_KINDS == ("dob-rlc", "dob-rlc-pc")
    assert MEMORY_KINDS == ("dob-rlc-memory",)
    assert registry.learning_kinds() == ("dob-rlc", "dob-rlc-memory", "rlc-error", "dob-afc",
                                         "dob-rlc-pc")
    assert "dob-feedback" not in registry.imc_loop_kinds()
    assert stability.FOURIER_KINDS is FOURIER_KINDS


def test_the_settings_record_is_the_union_of_the_kinds_parameters():
    fields = {f.name: f for f in dataclasses.fields(ControllerSettings)}
    for name in registry.names():
        for f in dataclasses.fields(registry.kind(name).params):
            assert f.name in fields
            assert fields[f.name].metadata["constraints"] == f.metadata["constraints"]
    assert fields["pc_gamma"].metadata["doc"].startswith("dob-rlc-pc: ")
    assert fields["rlc_gain"].metadata["kind"] == "rlc-error"


def test_an_unknown_kind_is_refused():
    with pytest.raises(ParameterError, match="controller.name must be one of"):
        registry.kind("pid")


def test_a_kind_registered_in_a_test_is_known_everywhere_while_registered():
    with registry.registered(HALF):
        assert "half-gain-rlc" in registry.names()
        assert "half-gain-rlc" in registry.learning_kinds()
        assert ControllerSettings(name="half-gain-rlc").name == "half-gain-rlc"
    assert "half-gain-rlc" not in registry.names()
    with pytest.raises(ParameterError, match="controller.name must be one of"):
        ControllerSettings(name="half-gain-rlc")


def test_a_kind_needs_its_parameters_in_the_controller_section():
    @dataclasses.dataclass(frozen=True, kw_only=True)
    class Extra(FourierParams):
        not_a_field: float = 1.0

    with pytest.raises(ValueError, match="outside \\[controller\\]"):
        registry.register(dataclasses.replace(HALF, name="extra", params=Extra))


@pytest.mark.parametrize("check", CHECKS, ids=lambda c: c.__name__.removeprefix("check_"))
def test_a_trivial_learner_registered_here_passes_the_conformance_suite(check, tmp_path):
    with registry.registered(HALF):
        if check.__code__.co_argcount == 2:
            check(HALF.name, tmp_path)
        else:
            check(HALF.name)
