"""The package's face: ``import hdtorque`` is light, every public name is there on use."""

import pytest

import hdtorque


@pytest.mark.parametrize("name", hdtorque.__all__)
def test_every_public_name_resolves(name):
    obj = getattr(hdtorque, name)
    assert getattr(obj, "__name__", name).rsplit(".", 1)[-1] == name
    assert name in dir(hdtorque)


@pytest.mark.parametrize("name", ["plant", "sim", "controllers", "lti", "analysis", "app"])
def test_subpackages_are_attributes(name):
    import importlib

    assert getattr(hdtorque, name) is importlib.import_module(f"hdtorque.{name}")


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        hdtorque.nothing  # noqa: B018
    assert not hasattr(hdtorque, "__wrapped__")
