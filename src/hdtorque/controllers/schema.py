"""The layout of a controller program's arrays, declared once as data.

A program is ``(filter bank, ints, floats, state, work)``. This module
declares every fixed index of the bank and of the four flat arrays and the variable-length
blocks that follow the fixed part of ``floats`` and ``state``, each block's
length an expression in the ``ints`` fields. Everything else is generated
from these tables:

* :mod:`hdtorque.controllers.layout`, the module the compiled kernels
  import: plain module-level ``int`` constants (numba folds them) and one
  inlined offset and length function per block (``python -m
  hdtorque.controllers.schema`` rewrites it; a test checks it is current);
* :func:`declarations` and :func:`blocks`, the same tables as records, for
  the C export's header.

Blocks of one array are laid out in the order declared, with no gaps, so an
offset is the fixed size plus the lengths of the blocks before it: it is
computed in exactly one generated function.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

__all__ = ["FixedArray", "Block", "ARRAYS", "BLOCKS", "declarations", "blocks",
           "block_length", "generate_layout", "LAYOUT_PATH"]


@dataclasses.dataclass(frozen=True)
class FixedArray:
    """Fixed part of one program array.

    Attributes
    ----------
    array : str
        ``"bank"`` (filters of the bank), ``"ints"``, ``"floats"``, ``"state"`` or ``"work"``.
    prefix : str
        Prefix of the index constants (``I_``, ``P_``, ``S_``, ``W_``).
    size_name : str
        Name of the constant holding the fixed part's length.
    size : int
        Fixed length (may exceed the number of entries: spare slots).
    entries : tuple of (str, str)
        ``(name, doc)`` in index order.
    """

    array: str
    prefix: str
    size_name: str
    size: int
    entries: tuple


@dataclasses.dataclass(frozen=True)
class Block:
    """A variable-length block after the fixed part of ``floats`` or ``state``.

    ``length`` is a sum of products of integers and names of ``ints``
    entries (``"2*NORD"``, ``"NMAP*2*NORD + NMAP"``).
    """

    array: str
    name: str
    length: str
    doc: str


INTS = FixedArray("ints", "I_", "N_INTS", 20, (
    ("KIND", "index of the controller kind in the registry"),
    ("NORD", "number M of learned orders (Fourier store)"),
    ("NSPEED", "points of the speed grid of the learning-gain table"),
    ("NGRID", "cells N of the angle table over one revolution (table store)"),
    ("LEAD", "phase lead of the table update along the rotation, cells"),
    ("NMAP", "speed bins B of the learned-weight map (0: no map)"),
    ("SCHED", "1: Fourier weights scheduled on speed and torque (schedule_kernel)"),
    ("DOB", "0: no DOB; 1: DOB estimate d_hat beside the IMC loop, eq. (6); "
            "2: DOB inside the real-time loop"),
    ("SIGNAL", "what is learned from: 0 nothing, 1 d_hat, 2 the tracking error r - y"),
    ("STORE", "0: nothing learned; 1: Fourier weights; 2: angle table"),
    ("CONTINUOUS", "1: Fourier weights adapted every sample instead of once per revolution"),
    ("NSUP", "learned units the supervisor watches: NORD (Fourier), 1 (table), 0 (none)"),
    ("NX", "state length of each filter of the bank (its padded order)"),
    ("ONLINE", "1: the learning-loop gain per order is estimated online (gain_est_kernel)"),
    ("NEST", "speed bins of the online loop-gain estimate (NMAP, at least 1; 0: off)"),
    ("DIRW", "1: Fourier weights kept per direction of rotation (weights_other, "
             "weights_steady; the kinds whose map and schedule follow the signed speed, and "
             "with CONTINUOUS their mean over a revolution)"),
    ("NREV", "speed points of the reversal model (0: none, the other direction's store starts "
             "as this one's mirror)"),
    ("NRORD", "orders of the reversal model: the learned orders (Fourier), orders 1..NRORD "
              "(table)"),
))

FLOATS = FixedArray("floats", "P_", "N_FIXED_FLOATS", 40, (
    ("DT", "sample period, s"),
    ("GAIN", "learning gain (table update: dimensionless; continuous Fourier: 1/s)"),
    ("WMAX", "bound of each learned component (cos/sin pair magnitude, table cell), Nm"),
    ("MAP_LO", "lowest speed of the map, rad/s (motor)"),
    ("MAP_HI", "highest speed of the map, rad/s (motor)"),
    ("LEAK", "leakage per update (0: none)"),
    ("SCHED_FORGET", "schedule: forgetting factor of the slopes' least squares, per revolution"),
    ("SCHED_RIDGE", "schedule: ridge of the slopes' least squares (feature units squared)"),
    ("SCHED_SPEED", "schedule: speed feature scale, rad/s (0: no speed feature)"),
    ("SCHED_TORQUE", "schedule: torque feature scale, Nm (0: no torque feature)"),
    ("SPEED_ALPHA", "smoothing factor of the speed estimate per sample, min(dt/tau, 1)"),
    ("MAX_U", "guard: command limit max_command_nm, Nm"),
    ("MAX_Y", "guard: largest valid |y| (max_measurement_nm), Nm; |r| is clipped to it"),
    ("MAX_DQ", "guard: largest possible q_m step per sample, max_speed x dt x 2 pi x 1.5, rad"),
    ("FAULT_N", "guard: consecutive invalid samples that make a fault (fault_ms / dt)"),
    ("STUCK_N", "guard: samples of a bit-identical y (while the command changes) that are "
                "invalid (stuck_ms / dt)"),
    ("STUCK_DU", "guard: command change that counts as changing, Nm"),
    ("RAMP_STEP", "guard: command-scale change per sample of the fault ramp (dt / 10 ms)"),
    ("REHOME_N", "guard: samples of a self-consistent offset q_m before it is taken as the "
                 "new angle"),
    ("SUP_REVS", "supervisor: consecutive bad revolutions that trip an order (0: off)"),
    ("SUP_GROWTH", "supervisor: relative growth per revolution of an error that counts"),
    ("SUP_FLOOR", "supervisor: error below which no growth counts, Nm"),
    ("EST_FORGET", "online gain: forgetting factor of the RLS per informative revolution"),
    ("EST_P0", "online gain: prior covariance of the loop-gain estimate, 1/Nm^2"),
    ("EST_CONF", "online gain: covariance (fraction of EST_P0) below which it is confident"),
    ("EST_MIN_DW", "online gain: smallest weight change per revolution that is excitation, Nm"),
    ("EST_LO", "online gain: lowest |estimate| / |prior|"),
    ("EST_HI", "online gain: highest |estimate| / |prior|"),
    ("EST_PHASE", "online gain: largest change of the estimate's phase per revolution, rad"),
    ("EST_DITHER", "online gain: probing kick added to a converged order's weights, Nm (0: off)"),
    ("EST_DSPEED", "online gain: largest relative speed change between two revolutions it pairs"),
    ("SUP_JUMP", "supervisor: growth factor in one revolution that trips at once (0: off)"),
    ("RAMP_IN_STEP", "guard: phase change per sample of the resume's raised-cosine ramp (K's "
                     "input and the learned feedforward) after a fault (dt / ramp time)"),
    ("SETTLE_N", "guard: samples after the resume's ramp before the learning trusts the "
                 "filters again"),
    ("SUP_FAR", "supervisor: an error above this many times S_SUP_REF that grew trips at once "
                "(0: off)"),
))

STATE = FixedArray("state", "S_", "N_FIXED_STATES", 64, (
    ("ENTRY", "revolution boundary (units of 2 pi) through which the current one was entered"),
    ("ENTRY_VALID", "1 when S_ENTRY is known"),
    ("CELL", "floor(q_m / 2 pi) at the previous sample"),
    ("QPREV", "q_m at the previous sample, rad"),
    ("ACC_LEN", "angle travelled in the current revolution, rad"),
    ("NSAMP", "samples in the current revolution"),
    ("NUPD", "number of learning updates so far"),
    ("INIT", "1 after the first sample"),
    ("LAST_SPEED", "mean speed of the last complete revolution, rad/s"),
    ("PREV_SPEED", "mean speed of the revolution before, rad/s"),
    ("MAP_SIGN", "direction of rotation the speed map was learned in (0: empty)"),
    ("SPEED_EST", "low-passed motor speed, rad/s"),
    ("ACC_V", "integral of |speed estimate| |dq| over the current revolution"),
    ("ACC_R", "integral of r |dq| over the current revolution, Nm rad"),
    ("ANCHOR_V", "schedule: speed feature the live weights hold for"),
    ("ANCHOR_X", "schedule: torque feature the live weights hold for"),
    ("SCHED_HAVE", "schedule: 1 once a revolution's target is stored"),
    ("PREV_ZV", "schedule: speed feature of the last revolution"),
    ("PREV_X", "schedule: torque feature of the last revolution"),
    ("R11", "schedule: information matrix of the features' changes, (1, 1)"),
    ("R12", "schedule: information matrix, (1, 2)"),
    ("R22", "schedule: information matrix, (2, 2)"),
    ("SCHED_SIGN", "schedule: direction of rotation the slopes were learned in"),
    ("HAVE_VALID", "guard: 1 once a valid sample was seen"),
    ("VALID_R", "guard: r of the last valid sample, Nm"),
    ("VALID_Y", "guard: y of the last valid sample, Nm"),
    ("VALID_Q", "guard: q_m of the last valid sample, rad"),
    ("GAP", "guard: consecutive invalid samples"),
    ("FAULT", "guard: 1 while in fault (command ramped to zero, learning frozen)"),
    ("RAMP", "guard: scale of the command in [0, 1] in a fault; the phase in [0, 1] of the "
             "resume's raised cosine after it (1 outside a fault and its ramps)"),
    ("Y_RAW", "guard: y of the previous sample as received"),
    ("STUCK_N", "guard: consecutive samples with a bit-identical y"),
    ("STUCK_ULO", "guard: lowest command since y got stuck, Nm"),
    ("STUCK_UHI", "guard: highest command since y got stuck, Nm"),
    ("Q_RAW", "guard: q_m of the previous sample as received"),
    ("REHOME_N", "guard: consecutive samples of a self-consistent offset q_m"),
    ("SETTLE", "guard: valid samples left before the learning trusts the filters again"),
    ("INVALID", "status: 1 when the last sample was invalid"),
    ("LIMITED", "status: 1 when the last command was limited"),
    ("N_INVALID", "status: invalid samples so far"),
    ("N_FAULTS", "status: fault entries so far"),
    ("N_LIMITED", "status: limited commands so far"),
    ("N_TRIPS", "status: supervisor trips so far"),
    ("N_REHOMED", "status: re-anchorings of the motor angle so far"),
    ("N_EVENTS", "supervisor: events recorded in sup_events"),
    ("EST_HAVE", "online gain: 1 when est_prev holds the last revolution's theta and weights"),
    ("EST_SPEED", "online gain: mean speed of that revolution, rad/s"),
    ("HOLD_D", "guard: disturbance estimate y - y_model of the last valid sample, Nm"),
    ("VALID_DQ", "guard: q_m change per sample at the last valid sample, rad (invalid samples "
                 "use the angle predicted from it)"),
    ("MAP_SPEED", "speed map: |motor speed| the live weights hold for, rad/s (the last "
                  "revolution's, or where the map was last read)"),
    ("MAP_JUMP", "speed map: 1 when the speed left the live weights' bin in this revolution "
                 "(a jump: nothing stored), 2 when the weights were then read from the map "
                 "(nothing updated, the schedule's slopes held)"),
    ("TABLE_DIR", "table store (and DIRW weights): direction of rotation the table (the "
                  "weights) holds, +-1 (table_other, weights_other not learned yet) or +-2 "
                  "(learned in the other direction); 0: none yet"),
    ("TABLE_TURN", "table store (and DIRW weights): motor angle travelled back against that "
                   "direction from the furthest point reached, rad (one table cell, for "
                   "weights DIRW_TURN_RAD: a change of direction)"),
    ("TABLE_SETTLE", "table store (and DIRW weights): 1 after a change of direction until a "
                     "revolution at a steady speed: the revolutions before it are not "
                     "learned"),
    ("TABLE_BLEND", "table store: phase left, in [0, 1], of the raised-cosine blend from "
                    "table_other to table after a change of direction (0: none)"),
    ("HALF_N", "samples of the current revolution when it had travelled half a revolution "
               "(0: not yet)"),
    ("SUP_REF", "supervisor: rms over its units of the first learning update's errors at "
                "this speed, Nm (the disturbance before anything was learned; 0: not yet)"),
    ("SUP_REF_SPEED", "supervisor: |mean speed| of the revolution S_SUP_REF was taken at, "
                      "rad/s (the reference is taken again when the speed leaves it by more "
                      "than SUP_REF_DSPEED)"),
    ("STEADY_SPEED", "table store (and DIRW weights): |mean speed| of the last revolution kept "
                     "as its direction's (table_steady, weights_steady), rad/s"),
))

WORK = FixedArray("work", "W_", "N_WORK", 16, (
    ("UFB", "IMC feedback command u_fb, Nm"),
    ("YM", "internal-model output, Nm"),
    ("E", "IMC feedback signal r - (y - y_model), Nm"),
    ("UFF", "learned feedforward u_ff, Nm"),
    ("DHAT", "DOB estimate of the compensation error, eq. (6), Nm"),
    ("U", "total command, Nm"),
    ("EVENT", "1 when this sample completed a revolution and updated the learning"),
    ("URAW", "command before the limit and the fault ramp (divergence shows here), Nm"),
    ("VALID", "guard: 1 when this sample is valid"),
    ("R", "guard: the r the controller used (the last valid one on an invalid sample), Nm"),
    ("Y", "guard: the y the controller used, Nm"),
    ("Q", "guard: the q_m the controller used, rad"),
    ("UIN", "IMC feedback part of the applied command: drives the internal model and the "
            "DOB (u_fb unless limited or ramped), Nm"),
))

BANK = FixedArray("bank", "F_", "N_FILTERS", 4, (
    ("K", "IMC controller Q_im P_n^-1, eq. (4) and Fig. 2"),
    ("MODEL", "internal model P_n, eq. (1)"),
    ("QU", "Q_do acting on the command, eq. (6)"),
    ("QY", "Q_do P_n^-1 acting on the measured torque, eq. (6)"),
))

ARRAYS = (BANK, INTS, FLOATS, STATE, WORK)

BLOCKS = (
    Block("floats", "orders", "NORD", "learned orders m, cycles/rev"),
    Block("floats", "gain_speeds", "NSPEED", "|motor speed| grid of the gain table, rad/s"),
    Block("floats", "gain_re", "NSPEED*NORD", "real part of the gain per (speed, order)"),
    Block("floats", "gain_im", "NSPEED*NORD", "imaginary part of the gain per (speed, order)"),
    Block("floats", "alpha", "NGRID", "circular convolution kernel of the table's alpha"),
    Block("floats", "est_prior", "NEST*2*NORD", "online gain: prior (nominal) learning-loop "
                                                "gain K G_n per (bin, order), re/im"),
    Block("floats", "bank_dc", "4*NX", "DC steady state per unit input of each bank filter, "
                                       "(I - A)^-1 B"),
    Block("floats", "rev_speeds", "NREV", "|motor speed| grid of the reversal model, rad/s"),
    Block("floats", "rev_model", "8*NREV*NRORD", "reversal model per (speed, order): a0, a1, "
                                                 "b0, b1 (re, im), the other direction's store "
                                                 "is (a0 + tau a1) / (b0 + tau b1) times a "
                                                 "positive direction's"),
    Block("state", "weights", "2*NORD", "learned cos/sin weights per order, Nm"),
    Block("state", "weight_acc", "2*NORD", "their accumulators over the revolution, eq. (12)"),
    Block("state", "weights_other", "DIRW*2*NORD", "the weights of the other direction of "
                                                   "rotation, Nm"),
    Block("state", "weights_steady", "DIRW*2*NORD", "the weights after their last revolution at "
                                                    "a steady speed (kept as this direction's "
                                                    "on a reversal), Nm"),
    Block("state", "weights_mean_acc", "DIRW*CONTINUOUS*2*NORD", "weights adapted every "
                                                                 "sample: their integral over "
                                                                 "the revolution's angle, Nm rad"),
    Block("state", "table", "NGRID", "angle table of the learned feedforward, Nm"),
    Block("state", "table_signal", "NGRID", "accumulated signal |dq| per cell"),
    Block("state", "table_angle", "NGRID", "accumulated angle |dq| per cell, rad"),
    Block("state", "table_scratch", "NGRID", "scratch row of the alpha convolution"),
    Block("state", "table_other", "NGRID", "the angle table of the other direction of "
                                           "rotation, Nm"),
    Block("state", "table_steady", "NGRID", "the table after its last revolution at a steady "
                                            "speed (kept as this direction's on a reversal), Nm"),
    Block("state", "map_weights", "NMAP*2*NORD", "speed map: 2M weights per bin"),
    Block("state", "map_flags", "NMAP", "speed map: 1 where a bin holds weights"),
    Block("state", "sched_speed_slopes", "SCHED*2*NORD", "schedule: speed slopes b_v"),
    Block("state", "sched_torque_slopes", "SCHED*2*NORD", "schedule: torque slopes b_x"),
    Block("state", "sched_targets", "SCHED*2*NORD", "schedule: last revolution's target"),
    Block("state", "sched_speed_cross", "SCHED*2*NORD", "schedule: cross terms of b_v's LSQ"),
    Block("state", "sched_torque_cross", "SCHED*2*NORD", "schedule: cross terms of b_x's LSQ"),
    Block("state", "est_gain", "NEST*2*NORD", "online gain: estimated learning-loop gain K G "
                                              "per (bin, order), re/im"),
    Block("state", "est_cov", "NEST*NORD", "online gain: RLS covariance per (bin, order), 1/Nm^2"),
    Block("state", "est_conf", "NEST*NORD", "online gain: 1 once confident (latched), per "
                                            "(bin, order)"),
    Block("state", "est_prev", "ONLINE*4*NORD", "online gain: last revolution's theta and "
                                                "applied weights per order, re/im"),
    Block("state", "sup_prev", "NSUP", "supervisor: compensation error of the last revolution"),
    Block("state", "sup_count", "NSUP", "supervisor: consecutive bad revolutions"),
    Block("state", "sup_gain", "NSUP", "supervisor: factor on the learning gain (1, 1/2, 0)"),
    Block("state", "sup_events", "6*NSUP", "supervisor: (revolution, unit, action) of each event "
                                          "(at most two per unit)"),
)

_FIXED = {a.array: a for a in ARRAYS}
_INT_NAMES = tuple(name for name, _ in INTS.entries)
_TOKEN = re.compile(r"[A-Z_][A-Z0-9_]*|\d+|[+*]")


def declarations() -> list:
    """Every fixed index as ``(array, constant, index, doc)``, plus each array's size."""
    out = []
    for a in ARRAYS:
        out += [(a.array, a.prefix + name, i, doc) for i, (name, doc) in enumerate(a.entries)]
        out.append((a.array, a.size_name, a.size, f"length of the fixed part of {a.array}"))
    return out


def blocks() -> list:
    """Every variable block as ``(array, name, length expression, doc)``, in layout order."""
    return [(b.array, b.name, b.length, b.doc) for b in BLOCKS]


def _tokens(expr: str) -> list:
    toks = _TOKEN.findall(expr)
    if "".join(toks) != expr.replace(" ", ""):
        raise ValueError(f"block length must be a sum of products of ints names and "
                         f"integers, got {expr!r}")
    for t in toks:
        if t[0].isalpha() and t not in _INT_NAMES:
            raise ValueError(f"block length names unknown ints field {t!r} in {expr!r}")
    return toks


def _monomials(expr: str) -> dict:
    """``expr`` as {sorted tuple of ints names: integer coefficient}."""
    out: dict = {}
    for term in "".join(_tokens(expr)).split("+"):
        coef, names = 1, []
        for factor in term.split("*"):
            if factor.isdigit():
                coef *= int(factor)
            else:
                names.append(factor)
        key = tuple(sorted(names))
        out[key] = out.get(key, 0) + coef
    return out


def _sum(polys) -> dict:
    out: dict = {}
    for p in polys:
        for k, c in p.items():
            out[k] = out.get(k, 0) + c
    return out


def block_length(block: Block, ints) -> int:
    """Length of ``block`` for a program with these ``ints`` (Python side)."""
    env = {name: int(ints[i]) for i, name in enumerate(_INT_NAMES)}
    total = 0
    for names, coef in _monomials(block.length).items():
        for n in names:
            coef *= env[n]
        total += coef
    return total


def _numba_expr(poly: dict, const: str = "") -> str:
    terms = [const] if const else []
    for names, coef in sorted(poly.items(), key=lambda kc: (len(kc[0]), kc[0])):
        factors = ([str(coef)] if coef != 1 or not names else []) + [f"pi[I_{n}]" for n in names]
        if coef:
            terms.append(" * ".join(factors))
    return " + ".join(terms) or "0"


def generate_layout() -> str:
    """Source of :mod:`hdtorque.controllers.layout`."""
    names = []
    lines = []
    for a in ARRAYS:
        lines.append(f"\n# {a.array}")
        for i, (name, doc) in enumerate(a.entries):
            lines += [f"#: {doc}", f"{a.prefix}{name} = {i}"]
            names.append(a.prefix + name)
        if len(a.entries) > a.size:
            raise ValueError(f"{a.array} declares {len(a.entries)} entries in {a.size} slots")
        lines += [f"#: length of the fixed part of {a.array}", f"{a.size_name} = {a.size}"]
        names.append(a.size_name)
    funcs = []
    for array in ("floats", "state"):
        const = _FIXED[array].size_name
        before: list = []
        for b in (b for b in BLOCKS if b.array == array):
            poly = _monomials(b.length)
            funcs += ["", "", _JIT, f"def off_{b.name}(pi):",
                      f'    """Start of {b.name} in {array}: {b.doc}."""',
                      f"    return {_numba_expr(_sum(before), const)}",
                      "", "", _JIT, f"def len_{b.name}(pi):",
                      f'    """Length of {b.name} in {array} ({b.length})."""',
                      f"    return {_numba_expr(poly)}"]
            names += [f"off_{b.name}", f"len_{b.name}"]
            before.append(poly)
        size = "floats_size" if array == "floats" else "state_size"
        funcs += ["", "", _JIT, f"def {size}(pi):",
                  f'    """Length of the {array} array of a program with these ints."""',
                  f"    return {_numba_expr(_sum(before), const)}"]
        names.append(size)
    all_lines = ["__all__ = ["] + [f'    "{n}",' for n in names] + ["]"]
    return "\n".join([_HEADER, "import numba as nb", "", *all_lines, *lines, *funcs]) + "\n"


_JIT = "@nb.njit(cache=True, inline=\"always\")"
_HEADER = '''# ruff: noqa: E501
"""Index constants and block offsets of controller programs (GENERATED, do not edit).

Generated from :mod:`hdtorque.controllers.schema` by
``python -m hdtorque.controllers.schema``; ``tests/controllers/test_schema.py``
fails when this file and the schema disagree. The constants are plain ints
(numba folds them); ``off_<block>(ints)`` and ``len_<block>(ints)`` give each
variable block's start and length, from compiled kernels and Python alike.
"""
'''

#: The generated module.
LAYOUT_PATH = Path(__file__).with_name("layout.py")

if __name__ == "__main__":
    LAYOUT_PATH.write_text(generate_layout())
