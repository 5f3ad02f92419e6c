"""Fixtures of the export tests: designs, exports compiled with the strict flags."""

from __future__ import annotations

import pytest
from export_helpers import COMPILERS, program_of

from hdtorque.export.build import STRICT_FLAGS, CController, compile_shared
from hdtorque.export.c_code import LIBRARY_FILES, write_c


@pytest.fixture(scope="session")
def build(tmp_path_factory):
    """``build(kind, precision="double", angle=None, compiler="gcc")`` -> shared library path."""
    cache = {}

    def _build(kind, precision="double", angle=None, compiler=None):
        compiler = compiler or COMPILERS[0]
        key = (kind, precision, angle, compiler)
        if key not in cache:
            d = tmp_path_factory.mktemp(f"{kind}-{precision}-{angle}-{compiler}")
            write_c(program_of(kind), d, precision=precision, angle=angle)
            cache[key] = compile_shared([d / f for f in LIBRARY_FILES], d / "libhdt.so",
                                        compiler=compiler, flags=STRICT_FLAGS)
        return cache[key]

    return _build


@pytest.fixture(scope="session")
def c_controller(build):
    """``c_controller(kind, precision="double", angle=None)`` -> a fresh CController."""

    def _make(kind, precision="double", angle=None):
        return CController(build(kind, precision, angle), precision)

    return _make
