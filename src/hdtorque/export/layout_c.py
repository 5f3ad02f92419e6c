"""The one adapter between hdtorque's layout declarations and the C header.

Every index and block offset of the generated C comes from
:func:`layout_declarations`: the fixed indices of
:mod:`hdtorque.controllers.layout`, the block offsets of
:mod:`hdtorque.controllers.blocks` (evaluated by the same functions the
compiled kernels call, through their pure-Python ``py_func``), and the offsets
of the float parameters' variable tail. When the layout becomes one
declarative schema, only this module changes.
"""

from __future__ import annotations

import dataclasses
import inspect
import re

from ..controllers import blocks, kernels, layout, learned, schedule_kernel

__all__ = ["Declaration", "layout_declarations", "FIXED_PREFIXES"]

#: Prefixes of the fixed index constants of :mod:`hdtorque.controllers.layout` sent to C.
FIXED_PREFIXES = ("KIND_", "F_", "I_", "P_", "S_", "W_", "N_")


@dataclasses.dataclass(frozen=True)
class Declaration:
    """One ``#define HDT_<name> <value>`` of the header, with its comment."""

    name: str
    value: int | str
    comment: str = ""

    def c(self) -> str:
        """The C line."""
        tail = f"  /* {self.comment} */" if self.comment else ""
        return f"#define HDT_{self.name} {self.value}{tail}"


def _comments() -> dict:
    """Trailing comments of ``NAME = value  # comment`` lines of the layout module."""
    out = {}
    for line in inspect.getsource(layout).splitlines():
        m = re.match(r"^([A-Z][A-Z0-9_]*)\s*=\s*[-0-9]+\s*#\s*(.*)$", line)
        if m:
            out[m.group(1)] = m.group(2).replace("*/", "* /").strip()
    return out


def _fixed() -> list:
    notes = _comments()
    out = []
    for name in layout.__all__:
        value = getattr(layout, name)
        if isinstance(value, int) and name.startswith(FIXED_PREFIXES):
            out.append(Declaration(name, int(value), notes.get(name, "")))
    out.append(Declaration("WEIGHTS", blocks.WEIGHTS, "start of the learned weights"))
    out.append(Declaration("SCHEDULE_PER_ORDER", blocks.SCHEDULE_PER_ORDER,
                           "schedule block length per learned order"))
    return out


def _float_tail(ints) -> list:
    """Offsets of the variable tail of the float parameters (see ``build_program``).

    The orders, then the gain table's speeds, real and imaginary parts (as
    ``kernels._gain_at_speed`` reads them), then the alpha kernel at
    ``kernels._alpha_offset``.
    """
    nord = int(ints[layout.I_NORD])
    ns = int(ints[layout.I_NSPEED])
    orders = layout.N_FIXED_FLOATS
    speeds = orders + nord
    re_ = speeds + ns
    im = re_ + ns * nord
    alpha = int(kernels._alpha_offset.py_func(ints))
    return [Declaration("PF_ORDERS", orders, "learned orders"),
            Declaration("PF_SPEEDS", speeds, "speed grid of the learning-gain table, rad/s"),
            Declaration("PF_GAIN_RE", re_, "real parts of the gain table (speed, order)"),
            Declaration("PF_GAIN_IM", im, "imaginary parts of the gain table"),
            Declaration("PF_ALPHA", alpha, "alpha kernel of the memory forms")]


def _program(program) -> list:
    ints = program.ints
    out = []
    notes = _comments()
    for name in layout.__all__:
        if name.startswith("I_"):
            key = name[2:]
            out.append(Declaration(key, int(ints[getattr(layout, name)]),
                                   notes.get(name, "")))
    kind = int(ints[layout.I_KIND])
    fourier = kind in (layout.KIND_DOB_RLC, layout.KIND_DOB_AFC, layout.KIND_DOB_RLC_PC)
    out.append(Declaration("FOURIER", int(fourier), "1: learns Fourier weights"))
    A, B, C, D, order = program.bank
    out.append(Declaration("NF", int(D.size), "filters of the bank"))
    out.append(Declaration("NMAX", int(B.shape[1]), "largest filter order (padding)"))
    out.append(Declaration("FILTER_ORDERS", "{" + ", ".join(str(int(n)) for n in order) + "}",
                           "true order of each filter"))
    out.append(Declaration("N_FLOATS", int(program.floats.size), "float parameters"))
    out.append(Declaration("N_STATE", int(program.state0.size), "learning state"))
    out += _float_tail(ints)
    _, _, acc = kernels._fourier_offsets.py_func(ints)
    sv, sx = schedule_kernel.slope_offsets.py_func(ints)
    out += [Declaration("ACC_OFF", int(acc), "Fourier accumulators"),
            Declaration("TABLE_OFF", int(blocks.table_offset.py_func(ints)), "memory table"),
            Declaration("MAP_OFF", int(blocks.map_offset.py_func(ints)), "speed map"),
            Declaration("SCHED_OFF", int(blocks.schedule_offset.py_func(ints)), "schedule"),
            Declaration("SLOPE_V_OFF", int(sv), "schedule: speed slopes"),
            Declaration("SLOPE_X_OFF", int(sx), "schedule: torque slopes")]
    fixed = learned.learned_fixed_indices()
    out += [Declaration("N_LEARNED_FIXED", len(fixed), "fixed states in the learned blob"),
            Declaration("LEARNED_FIXED", "{" + ", ".join(map(str, fixed)) + "}",
                        ", ".join(learned.LEARNED_FIXED_STATES)),
            Declaration("LEARNED_SIZE", learned.learned_size(program),
                        "length of the learned blob")]
    hi, lo = learned.fingerprint(program)
    out += [Declaration("FINGERPRINT_HI", hi, "design fingerprint, high 24 bits"),
            Declaration("FINGERPRINT_LO", lo, "design fingerprint, low 24 bits")]
    return out


def layout_declarations(program=None) -> list:
    """Every ``#define`` of the C header's layout part.

    Parameters
    ----------
    program : ControllerProgram, optional
        With a program, its integer parameters (as ``HDT_NORD``, ``HDT_NGRID``...),
        bank sizes, block offsets, learned-blob layout and fingerprint follow
        the fixed indices.

    Returns
    -------
    list of Declaration
    """
    out = _fixed()
    if program is not None:
        out += _program(program)
    return out
