"""The learned blob: what a controller has learned, exchangeable between Python and C.

The blob is a flat float array:

1. the design's fingerprint, two integers of 24 bits (exact in float32 and
   float64), so a blob is refused by a controller of another design;
2. the fixed states that belong to what was learned (:data:`LEARNED_FIXED_STATES`:
   the update count, the last speeds, the map's and the schedule's anchors);
3. every variable-length block of the state array (weights, tables, map,
   schedule; the state blocks of :mod:`hdtorque.controllers.schema`).

The revolution tracking (entry boundary, previous angle, accumulated length)
is not part of it: setting a blob restarts the filters and the tracking, as
after :meth:`Controller.reset`, with the learned values in place.
The generated C library (``hdt_get_learned`` / ``hdt_set_learned``) exchanges the
same array.
"""

from __future__ import annotations

import hashlib

import numpy as np

from . import layout
from .layout import F_QU, F_QY, N_FIXED_FLOATS, N_FIXED_STATES

__all__ = ["LEARNED_FIXED_STATES", "fingerprint", "learned_fixed_indices", "learned_size"]

#: Names (in :mod:`.layout`) of the fixed states a learned blob carries.
LEARNED_FIXED_STATES = ("S_NUPD", "S_LAST_SPEED", "S_PREV_SPEED", "S_MAP_SIGN", "S_ANCHOR_V",
                        "S_ANCHOR_X", "S_SCHED_HAVE", "S_PREV_ZV", "S_PREV_X", "S_R11", "S_R12",
                        "S_R22", "S_SCHED_SIGN", "S_MAP_SPEED", "S_TABLE_DIR",
                        "S_STEADY_SPEED")


def learned_fixed_indices() -> tuple:
    """Indices of :data:`LEARNED_FIXED_STATES` in the state array."""
    return tuple(int(getattr(layout, name)) for name in LEARNED_FIXED_STATES)


def learned_size(program) -> int:
    """Length of the learned blob of ``program``."""
    return 2 + len(LEARNED_FIXED_STATES) + program.state0.size - N_FIXED_STATES


def fingerprint(program) -> tuple:
    """The design's fingerprint as two 24-bit integers ``(hi, lo)``.

    A SHA-256 hash of the kind, dt, the learned orders, Q_do (both DOB filters
    of the bank), the learning gains and kernels (the float parameters after
    the fixed ones) and the table and map sizes (the integer parameters).
    """
    h = hashlib.sha256()
    h.update(program.name.encode())
    h.update(np.float64(program.dt).tobytes())
    h.update(np.asarray(program.orders, "<f8").tobytes())
    A, B, C, D, order = program.bank
    for f in (F_QU, F_QY):
        if f < D.size:
            for a in (A[f].T, B[f], C[f], D[f:f + 1]):  # (A by columns: hashed by rows)
                h.update(np.ascontiguousarray(a, "<f8").tobytes())
    h.update(np.asarray(program.floats[N_FIXED_FLOATS:], "<f8").tobytes())
    h.update(np.asarray(program.ints, "<i8").tobytes())
    v = int.from_bytes(h.digest()[:6], "big")
    return v >> 24, v & 0xFFFFFF


def get_blob(program, state) -> np.ndarray:
    """The learned blob of a controller in ``state``."""
    hi, lo = fingerprint(program)
    return np.concatenate([[float(hi), float(lo)], state[list(learned_fixed_indices())],
                           state[N_FIXED_STATES:]])


def state_from_blob(program, blob) -> np.ndarray:
    """The state a controller of ``program`` takes from ``blob``.

    Raises
    ------
    ParameterError
        When the blob has the wrong length, another design's fingerprint or
        non-finite values.
    """
    from ..errors import ParameterError

    a = np.asarray(blob, float).ravel()
    n = learned_size(program)
    if a.size != n:
        raise ParameterError(f"learned blob must have {n} values, got {a.size}")
    hi, lo = fingerprint(program)
    if a[0] != hi or a[1] != lo:
        raise ParameterError(f"learned blob must carry this design's fingerprint ({hi}, {lo}), "
                             f"got ({a[0]:.0f}, {a[1]:.0f})")
    if not np.all(np.isfinite(a)):
        raise ParameterError("learned blob must be finite, got non-finite values")
    s = program.state0.copy()
    k = len(LEARNED_FIXED_STATES)
    s[list(learned_fixed_indices())] = a[2:2 + k]
    s[N_FIXED_STATES:] = a[2 + k:]
    return s
