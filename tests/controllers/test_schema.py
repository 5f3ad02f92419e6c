"""The layout schema: the generated layout module is current; offsets come from one place."""

import numpy as np
import pytest

from hdtorque.controllers import (
    ControllerSettings,
    design_controller,
    layout,
    program,
    registry,
    schema,
)


def test_layout_module_is_generated_from_the_schema():
    assert schema.LAYOUT_PATH.read_text() == schema.generate_layout(), (
        "run: python -m hdtorque.controllers.schema")


def test_fixed_indices_are_distinct_plain_ints_within_their_arrays():
    for a in schema.ARRAYS:
        idx = [getattr(layout, a.prefix + name) for name, _ in a.entries]
        assert idx == list(range(len(a.entries)))
        assert all(type(i) is int for i in idx)
        assert len(idx) <= getattr(layout, a.size_name)


def test_declarations_and_blocks_are_data_for_a_c_header():
    decl = schema.declarations()
    assert ("state", "S_NUPD", layout.S_NUPD, "number of learning updates so far") in decl
    assert all(isinstance(i, int) for _, _, i, _ in decl)
    names = [n for _, n, _, _ in schema.blocks()]
    assert names[:5] == ["orders", "gain_speeds", "gain_re", "gain_im", "alpha"]
    assert ("state", "map_flags", "NMAP", "speed map: 1 where a bin holds weights") in \
        schema.blocks()


def test_a_block_length_names_only_ints_fields():
    with pytest.raises(ValueError, match="unknown ints field"):
        schema.block_length(schema.Block("state", "x", "2*NOPE", ""), np.zeros(layout.N_INTS, int))
    with pytest.raises(ValueError, match="sum of products"):
        schema.block_length(schema.Block("state", "x", "NORD-1", ""), np.zeros(layout.N_INTS, int))


@pytest.mark.parametrize("name", registry.names())
def test_blocks_tile_each_array_without_gaps(name):
    prog = design_controller(ControllerSettings(name=name)).program()
    ints = prog.ints
    for array, size, total in (("floats", layout.N_FIXED_FLOATS, prog.floats.size),
                               ("state", layout.N_FIXED_STATES, prog.state0.size)):
        pos = size
        for b in schema.BLOCKS:
            if b.array != array:
                continue
            assert getattr(layout, "off_" + b.name)(ints) == pos
            n = getattr(layout, "len_" + b.name)(ints)
            assert n == schema.block_length(b, ints)
            # program.py builds with the same functions run as Python: they agree
            assert getattr(program.layout, "off_" + b.name)(ints) == pos
            assert getattr(program.layout, "len_" + b.name)(ints) == n
            pos += n
        assert pos == total
    assert program.floats_size(ints) == layout.floats_size(ints) == prog.floats.size
    assert program.state_size(ints) == layout.state_size(ints) == prog.state0.size
    assert not hasattr(program.layout.off_weights, "py_func")  # the wrapper hands out Python


def test_the_program_places_its_float_blocks_where_the_kernels_read_them():
    prog = design_controller(ControllerSettings(name="dob-rlc-pc")).program()
    pi, pf = prog.ints, prog.floats
    o = layout.off_orders(pi)
    assert pf[o:o + layout.len_orders(pi)].tolist() == [1.0, 2.0, 4.0]
    sp = pf[layout.off_gain_speeds(pi):layout.off_gain_speeds(pi) + layout.len_gain_speeds(pi)]
    assert np.all(np.diff(sp) > 0) and sp[0] == pytest.approx(2 * np.pi)
