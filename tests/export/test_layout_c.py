"""The C header's indices and offsets are the layout schema's, through one adapter."""

from __future__ import annotations

import re

import pytest
from export_helpers import KINDS, program_of

from hdtorque.controllers import layout, learned, schema, stages
from hdtorque.export.c_code import c_sources
from hdtorque.export.layout_c import block_expressions, layout_declarations


def header_defines(text):
    return {m.group(1): m.group(2) for m in re.finditer(r"^#define HDT_(\w+) (.+?)(?:  /\*|$)",
                                                        text, re.M)}


def c_eval(expr, defines):
    """Evaluate a header macro's C expression (sums and products of macros) in Python."""
    def sub(m):
        return "(" + c_eval(defines[m.group(1)], defines) + ")"
    return str(eval(re.sub(r"\bHDT_(\w+)", sub, expr)))  # noqa: S307 (header arithmetic)


def test_every_schema_index_reaches_the_header():
    defines = header_defines(c_sources(program_of("dob-rlc")).files["hdtorque_controller.h"])
    decls = schema.declarations()
    assert len(decls) > 50
    for _, name, index, _ in decls:
        assert int(defines[name]) == index == getattr(layout, name), name
    for name in ("DOB_OBSERVER", "DOB_IN_LOOP", "SIGNAL_DHAT", "SIGNAL_ERROR", "STORE_FOURIER",
                 "STORE_TABLE", "STORE_NONE"):
        assert int(defines[name]) == getattr(stages, name)


def test_every_block_reaches_the_header_as_an_expression():
    names = {n for n, *_ in block_expressions()}
    for _, name, _, _ in schema.blocks():
        assert {f"OFF_{name.upper()}", f"LEN_{name.upper()}"} <= names


@pytest.mark.parametrize("kind", KINDS)
def test_program_offsets_are_the_kernels(kind):
    """The header's block expressions, evaluated, are the numba kernels' offsets."""
    p = program_of(kind)
    defines = header_defines(c_sources(p).files["hdtorque_controller.h"])
    ints = p.ints
    for _, name, _, _ in schema.blocks():
        off = int(c_eval(defines[f"OFF_{name.upper()}"], defines))
        n = int(c_eval(defines[f"LEN_{name.upper()}"], defines))
        assert off == getattr(layout, f"off_{name}").py_func(ints), name
        assert n == getattr(layout, f"len_{name}").py_func(ints), name
    assert int(c_eval(defines["N_STATE"], defines)) == layout.state_size.py_func(ints) \
        == p.state0.size
    assert int(c_eval(defines["N_FLOATS"], defines)) == layout.floats_size.py_func(ints) \
        == p.floats.size
    d = {x.name: x.value for x in layout_declarations(p)}
    assert d["LEARNED_SIZE"] == learned.learned_size(p)
    for i, (name, _) in enumerate(schema.INTS.entries):
        assert int(defines[name]) == int(ints[i]), name


def test_runtime_writes_no_offset_by_hand():
    """Every index into s, pf or work in the runtime is a header name (or a loop variable)."""
    runtime = c_sources(program_of("dob-rlc")).files["hdtorque_controller.c"]
    for m in re.finditer(r"\b(S|PF|W)\[([^\]]+)\]", runtime):
        assert not re.fullmatch(r"\s*\d+\s*", m.group(2)), m.group(0)
        # no literal offset added to a block start either (``off + 3 * n``)
        assert not re.search(r"\b\d+\s*\*\s*n\b", m.group(2)), m.group(0)
    assert "HDT_KIND" not in runtime  # branches on stage flags only, never on the kind
