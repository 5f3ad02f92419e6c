"""Every registered controller kind passes every check of :mod:`conformance`."""

import inspect

import pytest
from conformance import CHECKS

from hdtorque.controllers import registry


@pytest.mark.parametrize("check", CHECKS, ids=lambda c: c.__name__.removeprefix("check_"))
@pytest.mark.parametrize("name", registry.names())
def test_kind_conforms(name, check, tmp_path):
    if "tmp_path" in inspect.signature(check).parameters:
        check(name, tmp_path)
    else:
        check(name)
