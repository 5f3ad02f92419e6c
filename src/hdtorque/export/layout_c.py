"""The one adapter between hdtorque's layout schema and the C header.

Every index, stage flag and block offset of the generated C comes from
:func:`layout_declarations`, which reads the tables of
:mod:`hdtorque.controllers.schema` as data (:func:`~hdtorque.controllers.schema.declarations`
and :func:`~hdtorque.controllers.schema.blocks`), the same tables the numba
kernels' :mod:`hdtorque.controllers.layout` is generated from:

* each fixed index as ``#define HDT_<constant> <index>`` (``HDT_S_NUPD``...);
* each block's length as a C expression over the program's ints
  (``#define HDT_LEN_WEIGHTS (2*HDT_NORD)``) and its offset as the fixed
  size plus the lengths of the blocks before it, in layout order;
* with a program, its ints (``HDT_NORD``, ``HDT_STORE``...) the expressions
  are evaluated with, the bank's sizes, the learned blob's layout and the
  fingerprint.

No C file writes an offset by hand.
"""

from __future__ import annotations

import dataclasses
import re

from ..controllers import layout, learned, schema, stages

__all__ = ["Declaration", "layout_declarations", "block_expressions", "safe_runtime",
           "STAGE_VALUES", "SAFE_RUNTIME_NAMES"]

#: The stage flags' values (:mod:`hdtorque.controllers.stages`) the runtime compares with.
STAGE_VALUES = ("DOB_NONE", "DOB_OBSERVER", "DOB_IN_LOOP", "SIGNAL_NONE", "SIGNAL_DHAT",
                "SIGNAL_ERROR", "STORE_NONE", "STORE_FOURIER", "STORE_TABLE")

#: Entries of the schema the C port of the safe runtime reads (issue 12).
SAFE_RUNTIME_NAMES = ("P_MAX_U", "P_MAX_Y", "P_MAX_DQ", "P_FAULT_N", "P_STUCK_N", "P_STUCK_DU",
                      "P_RAMP_STEP", "P_REHOME_N", "P_SUP_REVS", "P_SUP_GROWTH", "P_SUP_FLOOR",
                      "P_SUP_JUMP", "P_RAMP_IN_STEP", "P_SETTLE_N", "P_SUP_FAR",
                      "S_HAVE_VALID", "S_FAULT", "S_RAMP", "S_SETTLE", "S_N_TRIPS", "S_N_EVENTS",
                      "S_HOLD_D", "S_VALID_DQ", "S_SUP_REF", "S_SUP_REF_SPEED", "S_LAST_SPEED",
                      "W_UIN",
                      "W_URAW", "I_NSUP", "I_NX")

_NAME = re.compile(r"[A-Z_][A-Z0-9_]*")


@dataclasses.dataclass(frozen=True)
class Declaration:
    """One ``#define HDT_<name> <value>`` of the header, with its comment."""

    name: str
    value: int | str
    comment: str = ""

    def c(self) -> str:
        """The C line."""
        note = self.comment.replace("*/", "* /")
        tail = f"  /* {note} */" if note else ""
        return f"#define HDT_{self.name} {self.value}{tail}"


def _c_expr(length: str) -> str:
    """A schema block length (``"NMAP*2*NORD"``) as C over the ints' macros."""
    return "(" + _NAME.sub(lambda m: "HDT_" + m.group(0), length.replace(" ", "")) + ")"


def safe_runtime() -> bool:
    """True when the schema declares the safe runtime's entries (guard, limit, supervisor)."""
    names = {name for _, name, _, _ in schema.declarations()}
    return set(SAFE_RUNTIME_NAMES) <= names and "sup_gain" in {b[1] for b in schema.blocks()}


def _fixed() -> list:
    out = [Declaration(name, int(index), doc) for _, name, index, doc in schema.declarations()]
    out.append(Declaration("SAFE_RUNTIME", int(safe_runtime()),
                           "1: the guard, command limit and supervisor of issue 12 are compiled"))
    out += [Declaration(name, int(getattr(stages, name)), "stage flag value")
            for name in STAGE_VALUES]
    return out


def block_expressions() -> list:
    """``HDT_OFF_<block>``, ``HDT_LEN_<block>`` and the arrays' sizes as C expressions.

    Returns
    -------
    list of (name, C expression, array, block name or None, doc)
        In layout order; the sizes ``N_FLOATS`` and ``N_STATE`` close each array.
    """
    sizes = {a.array: a.size_name for a in schema.ARRAYS}
    out = []
    for array, total in (("floats", "N_FLOATS"), ("state", "N_STATE")):
        prev = "HDT_" + sizes[array]
        for arr, name, length, doc in schema.blocks():
            if arr != array:
                continue
            key = name.upper()
            out.append((f"OFF_{key}", prev, array, name, f"start of {name}: {doc}"))
            out.append((f"LEN_{key}", _c_expr(length), array, name, f"{length}"))
            prev = f"(HDT_OFF_{key} + HDT_LEN_{key})"
        out.append((total, prev, array, None, f"length of the {array} array"))
    return out


def _value(array: str, block: str | None, kind: str, ints) -> int:
    """The expression of :func:`block_expressions` evaluated for ``ints`` (Python side)."""
    fixed = {a.array: a.size for a in schema.ARRAYS}[array]
    total = fixed
    for b in schema.BLOCKS:
        if b.array != array:
            continue
        n = schema.block_length(b, ints)
        if b.name == block:
            return total if kind == "OFF" else n
        total += n
    return total


def _program(program) -> list:
    ints = program.ints
    out = [Declaration(name, int(ints[i]), doc)
           for i, (name, doc) in enumerate(schema.INTS.entries)]
    A, B, C, D, order = program.bank
    if safe_runtime() and int(ints[layout.I_NX]) != int(B.shape[1]):
        raise AssertionError("the bank's padded order must be ints[I_NX]")
    out.append(Declaration("NF", int(D.size), "filters of the bank"))
    out.append(Declaration("NMAX", int(B.shape[1]), "largest filter order (padding)"))
    out.append(Declaration("FILTER_ORDERS", "{" + ", ".join(str(int(n)) for n in order) + "}",
                           "true order of each filter"))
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


def _blocks(program) -> list:
    out = []
    sizes = {"floats": program.floats.size, "state": program.state0.size}
    for name, expr, array, block, doc in block_expressions():
        note = doc
        if program is not None:
            kind = name[:3] if block else "N"
            v = _value(array, block, kind, program.ints)
            if block is None and v != sizes[array]:
                raise AssertionError(f"{array} size from the schema {v} != program's "
                                     f"{sizes[array]}")
            note = f"= {v} here; {doc}"
        out.append(Declaration(name, expr, note))
    return out


def layout_declarations(program=None) -> list:
    """Every ``#define`` of the C header's layout part.

    Parameters
    ----------
    program : ControllerProgram, optional
        With a program, its ints (``HDT_NORD``, ``HDT_STORE``...), bank sizes,
        block expressions (their values for this program in the comments),
        learned-blob layout and fingerprint follow the fixed indices.

    Returns
    -------
    list of Declaration

    Examples
    --------
    >>> d = {x.name: x.value for x in layout_declarations()}
    >>> d["S_NUPD"], d["LEN_WEIGHTS"]
    (6, '(2*HDT_NORD)')
    """
    out = _fixed()
    if program is None:
        return out + [Declaration(n, e, doc) for n, e, _, _, doc in block_expressions()]
    return out + _program(program) + _blocks(program)
