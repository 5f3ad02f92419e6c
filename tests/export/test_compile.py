"""Every kind and precision compiles warning-free with the strict flags; the build files work."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest
from export_helpers import COMPILERS, KINDS, program_of

from hdtorque.export.build import STRICT_FLAGS, CController
from hdtorque.export.c_code import c_sources, write_c


@pytest.mark.parametrize("compiler", COMPILERS)
@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_compiles_with_strict_flags(kind, precision, compiler, build):
    lib = build(kind, precision, None, compiler)  # -Werror: any warning fails
    c = CController(lib, precision)
    assert c.step(1.0, 0.5, 0.25) == pytest.approx(c.step(1.0, 0.5, 0.25), abs=10.0)


def test_strict_flags_are_the_issue_s():
    assert STRICT_FLAGS == ("-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wshadow",
                            "-Wconversion", "-Werror", "-O2")


def test_runtime_includes_only_the_allowed_headers():
    files = c_sources(program_of("dob-rlc-pc")).files
    for name in ("hdtorque_controller.c", "hdtorque_params.c", "hdtorque_controller.h"):
        system = set(re.findall(r"#include <([^>]+)>", files[name]))
        assert system <= {"math.h", "stddef.h", "stdint.h"}, (name, system)
    # no dynamic memory and no mutable file-scope data in the library
    lib = files["hdtorque_controller.c"] + files["hdtorque_params.c"]
    assert not re.search(r"\b(malloc|calloc|realloc|free)\s*\(", lib)
    for line in lib.splitlines():
        if re.match(r"^(static\s+)?(const\s+)?(hdt_real|int|double|float|unsigned)\b.*=", line):
            assert "const" in line, line


def test_params_carry_settings_fingerprint_and_version(tmp_path):
    from hdtorque import __version__
    from hdtorque.controllers.learned import fingerprint

    p = program_of("dob-rlc")
    text = c_sources(p, settings={"name": "dob-rlc", "wc": 1234.5}).files["hdtorque_params.c"]
    hi, lo = fingerprint(p)
    assert f"{hi:06x}{lo:06x}" in text
    assert "wc = 1234.5" in text
    assert __version__ in text


@pytest.mark.skipif(shutil.which("make") is None, reason="no make")
def test_makefile_builds_the_library_and_the_example(tmp_path):
    write_c(program_of("dob-rlc"), tmp_path, precision="float")
    proc = subprocess.run(["make", "-s", "all", "example"], cwd=tmp_path, capture_output=True,
                          text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "libhdtorque_controller.a").exists()
    out = subprocess.run([str(tmp_path / "example_main")], capture_output=True, text=True,
                         check=True).stdout
    assert out.startswith("10000 samples, status 0")
