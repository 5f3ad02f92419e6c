"""The C header's indices and offsets are the Python layout's, through one adapter."""

from __future__ import annotations

import re

import pytest
from export_helpers import KINDS, program_of

from hdtorque.controllers import blocks, kernels, layout, learned, schedule_kernel
from hdtorque.export.c_code import c_sources
from hdtorque.export.layout_c import layout_declarations


def header_defines(text):
    return {m.group(1): m.group(2) for m in re.finditer(r"^#define HDT_(\w+) (.+?)(?:  /\*|$)",
                                                        text, re.M)}


def test_every_layout_index_reaches_the_header():
    defines = header_defines(c_sources(program_of("dob-rlc")).files["hdtorque_controller.h"])
    names = [n for n in layout.__all__ if isinstance(getattr(layout, n), int)]
    assert len(names) > 50
    for n in names:
        assert int(defines[n]) == getattr(layout, n), n


@pytest.mark.parametrize("kind", KINDS)
def test_program_offsets_are_the_kernels(kind):
    p = program_of(kind)
    d = {x.name: x.value for x in layout_declarations(p)}
    ints = p.ints
    assert d["TABLE_OFF"] == blocks.table_offset.py_func(ints)
    assert d["MAP_OFF"] == blocks.map_offset.py_func(ints)
    assert d["SCHED_OFF"] == blocks.schedule_offset.py_func(ints)
    assert (d["SLOPE_V_OFF"], d["SLOPE_X_OFF"]) == schedule_kernel.slope_offsets.py_func(ints)
    assert d["PF_ALPHA"] == kernels._alpha_offset.py_func(ints)
    assert d["N_STATE"] == blocks.state_size(ints) == p.state0.size
    assert d["N_FLOATS"] == p.floats.size
    assert d["LEARNED_SIZE"] == learned.learned_size(p)
    for name in ("KIND", "NORD", "NGRID", "NMAP", "SCHED", "NSPEED", "LEAD"):
        assert d[name] == int(ints[getattr(layout, "I_" + name)])


def test_runtime_writes_no_offset_by_hand():
    """Every index into s, pf or work in the runtime is a header name (or a loop variable)."""
    runtime = c_sources(program_of("dob-rlc")).files["hdtorque_controller.c"]
    for m in re.finditer(r"\b(S|PF|W)\[([^\]]+)\]", runtime):
        assert not re.fullmatch(r"\s*\d+\s*", m.group(2)), m.group(0)
