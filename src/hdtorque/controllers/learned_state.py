"""Learned-state files: a versioned ``.npz`` with a fingerprint of the design.

:meth:`Controller.save <hdtorque.controllers.program.Controller.save>` and
``load`` delegate here. A file holds

* ``format`` (``"hdtorque-learned-state"``) and ``version`` (2);
* the design's fingerprint: ``kind``, ``dt``, ``orders``, ``q_do`` (the
  discrete realization of Q_do, eq. (6)), ``gains`` (learning-gain table,
  gain, leakage and the memory forms' alpha kernel; not the reversal model,
  :mod:`.reversal_model`), ``table_cells``,
  ``map_bins``, ``map_range`` and ``bound`` (largest learned component, Nm);
* ``state``, the learning state array.

It is written atomically (:mod:`hdtorque._atomic`): a process killed while
saving leaves the previous file or the new one. :func:`load` checks the
format, every fingerprint field, the finiteness of the state and the bound of
every learned component, and only then changes the controller; any bad file
raises a one-line :class:`~hdtorque.errors.DataError` naming the file and the
field. ``save(p)`` and ``load(p)`` resolve ``p`` the same way
(:func:`resolve_path`: ``.npz`` appended when missing); a folder is refused.
"""

from __future__ import annotations

import io
import os
import zipfile
import zlib
from pathlib import Path

import numpy as np

from .._atomic import atomic_writer
from ..errors import DataError, ParameterError
from ..lti.kernels import transition_matrix
from . import layout as L

__all__ = ["FORMAT", "VERSION", "resolve_path", "fingerprint", "save", "load", "read"]

#: Value of the ``format`` entry of a learned-state file.
FORMAT = "hdtorque-learned-state"
#: Current version of the file format (1: no fingerprint, before the safe-runtime issue).
VERSION = 2
_RTOL = 1e-9      # relative tolerance of the fingerprint's float fields
_BOUND_TOL = 1e-9  # relative slack of the bound (the kernels scale back to exactly the bound)
_FIELDS = ("kind", "dt", "orders", "q_do", "gains", "table_cells", "map_bins", "map_range",
           "bound")


_STATE_BLOCKS = ("weights", "weight_acc", "weights_other", "weights_steady", "table",
                 "table_signal", "table_angle", "table_scratch", "table_other", "table_steady",
                 "map_weights", "map_flags", "sched_speed_slopes",
                 "sched_torque_slopes", "sched_targets", "sched_speed_cross",
                 "sched_torque_cross")


def _block(name, pi) -> tuple[int, int]:
    """Start and length of a state block (the layout's generated offsets, run as Python)."""
    return (int(getattr(L, f"off_{name}").py_func(pi)),
            int(getattr(L, f"len_{name}").py_func(pi)))


def resolve_path(path) -> Path:
    """The file ``save(path)`` writes and ``load(path)`` reads: ``.npz`` appended when missing.

    Raises
    ------
    ParameterError
        ``path`` is (or names, with a trailing separator) a folder.

    Examples
    --------
    >>> str(resolve_path("learned"))
    'learned.npz'
    >>> str(resolve_path("learned.npz"))
    'learned.npz'
    """
    text = os.fspath(path)
    p = Path(text)
    if text.endswith(os.sep) or p.is_dir():
        raise ParameterError(f"path must be a learned-state file, got the folder {text!r}")
    if p.suffix != ".npz":
        p = p.with_name(p.name + ".npz")
    if p.is_dir():
        raise ParameterError(f"path must be a learned-state file, got the folder {str(p)!r}")
    return p


def fingerprint(program) -> dict:
    """The fields of a program that a learned state is only valid for.

    Parameters
    ----------
    program : ControllerProgram

    Returns
    -------
    dict
        ``kind`` (str), ``dt`` (s), ``orders``, ``q_do`` (flattened A, B, C, D
        of Q_do's realization; empty for IMC), ``gains``, ``table_cells``,
        ``map_bins``, ``map_range`` (rad/s) and ``bound`` (Nm), as arrays.
    """
    A, B, C, D, order = program.bank
    if A.shape[0] > L.F_QU:
        n = int(order[L.F_QU])
        q_do = np.concatenate([transition_matrix(A, order, L.F_QU).ravel(), B[L.F_QU, :n],
                               C[L.F_QU, :n],
                               [D[L.F_QU]]])
    else:
        q_do = np.zeros(0)
    pf, pi = program.floats, program.ints
    # gain table, then the alpha kernel (up to the reversal model: it predicts a store at a
    # first reversal and gives none its meaning; files saved before it load)
    tail = pf[int(L.off_gain_speeds.py_func(pi)):int(L.off_rev_speeds.py_func(pi))]
    gains = np.concatenate([[pf[L.P_GAIN], pf[L.P_LEAK], float(pi[L.I_LEAD])], tail])
    return {"kind": str(program.name), "dt": np.float64(program.dt),
            "orders": np.asarray(program.orders, float), "q_do": q_do, "gains": gains,
            "table_cells": np.int64(pi[L.I_NGRID]), "map_bins": np.int64(pi[L.I_NMAP]),
            "map_range": np.array([pf[L.P_MAP_LO], pf[L.P_MAP_HI]]),
            "bound": np.float64(pf[L.P_WMAX])}


def save(controller, path) -> Path:
    """Write ``controller``'s learned state atomically; returns the file written.

    Raises
    ------
    ParameterError
        ``path`` is a folder, or its folder cannot be written.
    """
    target = resolve_path(path)
    fp = fingerprint(controller.program)
    with atomic_writer(target, "wb") as fh:
        np.savez(fh, format=np.str_(FORMAT), version=np.int64(VERSION), state=controller._s,
                 **fp)
    return target


def read(path) -> dict:
    """The entries of a learned-state file (format and version checked), as arrays.

    Raises
    ------
    DataError
        The file is missing, a folder, not an ``.npz`` archive, truncated or
        corrupt, of another format or version, or lacks an entry.
    """
    try:
        p = resolve_path(path)
    except ParameterError as exc:
        raise DataError(f"{os.fspath(path)!r}: {exc}") from None
    where = repr(str(p))
    if not p.exists():
        hint = ""
        if p != Path(os.fspath(path)) and Path(os.fspath(path)).exists():
            hint = (f" ({os.fspath(path)!r} exists, but save and load append .npz to a path "
                    f"without it)")
        raise DataError(f"{where}: no such learned-state file{hint}")
    try:
        f = np.load(io.BytesIO(p.read_bytes()), allow_pickle=False)  # no handle left open
        if not isinstance(f, np.lib.npyio.NpzFile):
            raise DataError(f"{where}: cannot read a learned state: not an .npz archive (a "
                            f".npy array?)")
        with f:
            data = {k: f[k] for k in f.files}
    except DataError:
        raise
    except (OSError, EOFError, ValueError, KeyError, zipfile.BadZipFile, zlib.error) as exc:
        msg = " ".join(str(exc).split()) or exc.__class__.__name__
        raise DataError(f"{where}: cannot read a learned state (truncated or not an .npz "
                        f"file): {msg}") from None
    if "format" not in data:
        if {"name", "state"} <= data.keys():
            raise DataError(f"{where}: format: a version 1 learned state (no design "
                            f"fingerprint) cannot be checked; learn and save it again")
        raise DataError(f"{where}: format: missing, not a hdtorque learned-state file")
    if data["format"].shape != () or str(data["format"]) != FORMAT:
        raise DataError(f"{where}: format must be {FORMAT!r}, got {str(data['format'])!r}")
    version = data.get("version")
    if version is None or version.shape != () or not np.issubdtype(version.dtype, np.integer):
        raise DataError(f"{where}: version must be an integer, got {version!r}")
    if int(version) != VERSION:
        raise DataError(f"{where}: version must be {VERSION}, got {int(version)}")
    for key in (*_FIELDS, "state"):
        if key not in data:
            raise DataError(f"{where}: {key}: missing")
    return data


def load(controller, path) -> None:
    """Check a learned-state file against ``controller`` and load it.

    The controller is changed only when every check passed.

    Raises
    ------
    DataError
        See :func:`read`; a fingerprint field that differs from the
        controller's design, a state of the wrong shape or dtype, a
        non-finite entry, a learned component beyond the bound, a table direction
        or a steady revolution's speed (``S_STEADY_SPEED``) out of range.
    """
    data = read(path)
    where = repr(str(resolve_path(path)))
    program = controller.program
    _check_fingerprint(where, data, program)
    state = data["state"]
    if state.dtype != np.float64 or state.shape != controller._s.shape:
        raise DataError(f"{where}: state must be {controller._s.shape[0]} float64 values, got "
                        f"{state.dtype} of shape {state.shape}")
    bad = np.flatnonzero(~np.isfinite(state))
    if bad.size:
        k = int(bad[0])
        raise DataError(f"{where}: state must be finite, got {state[k]} in {_entry(program, k)} "
                        f"({bad.size} non-finite entries)")
    _check_bounds(where, state, program)
    controller.load_state(state)


def _same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return False
    if a.dtype.kind in "iub" or b.dtype.kind in "iub":
        return bool(np.array_equal(a, b))
    scale = float(np.max(np.abs(b))) if b.size else 0.0
    return bool(np.allclose(a, b, rtol=_RTOL, atol=_RTOL * max(scale, 1e-300)))


def _check_fingerprint(where, data, program) -> None:
    mine = fingerprint(program)
    kind = data["kind"]
    if kind.shape != () or str(kind) != mine["kind"]:
        raise DataError(f"{where}: kind: the file holds the state of {str(kind)!r}, not of "
                        f"{mine['kind']!r}")
    for key in _FIELDS[1:]:
        theirs = data[key]
        if theirs.dtype.kind not in "fi" or not _same(theirs, mine[key]):
            raise DataError(f"{where}: {key}: {_describe(key, theirs, mine[key], program)}")


def _describe(key, theirs, mine, program) -> str:
    if key == "q_do":
        lo, hi = _bandwidth_hz(theirs, program.dt), _bandwidth_hz(mine, program.dt)
        if lo is not None and hi is not None:
            return (f"the file was learned with a Q_do of bandwidth {lo:.4g} Hz, this "
                    f"controller's Q_do has {hi:.4g} Hz")
        return "the file was learned with another Q_do than this controller's"
    if key == "gains":
        return "the file was learned with other learning gains than this controller's"
    show = {"dt": " s", "bound": " Nm", "map_range": " rad/s"}.get(key, "")
    fmt = (lambda v: np.array2string(np.asarray(v), precision=6)) if np.ndim(mine) else \
        (lambda v: f"{np.asarray(v).item():.6g}" if np.asarray(v).size == 1 else str(v))
    return f"the file holds {fmt(theirs)}{show}, this controller has {fmt(mine)}{show}"


def _bandwidth_hz(flat, dt):
    """-3 dB frequency of a discrete filter stored as flattened A, B, C, D (None if none)."""
    flat = np.asarray(flat, float)
    n = int(round((-2 + np.sqrt(4 + 4 * (flat.size - 1))) / 2)) if flat.size else 0
    if flat.size != n * n + 2 * n + 1 or n == 0 or not np.all(np.isfinite(flat)):
        return None
    A = flat[: n * n].reshape(n, n)
    B, C, D = flat[n * n: n * n + n], flat[n * n + n: n * n + 2 * n], flat[-1]
    f = np.geomspace(1e-2, 0.5 / dt, 4000)
    z = np.exp(2j * np.pi * f * dt)
    M = z[:, None, None] * np.eye(n) - A
    try:
        h = np.abs(np.linalg.solve(M, np.broadcast_to(B, (f.size, n))[..., None])[..., 0] @ C
                   + D)
    except np.linalg.LinAlgError:
        return None
    below = np.flatnonzero(h < h[0] / np.sqrt(2))
    return float(f[below[0]]) if below.size else None


def _entry(program, k) -> str:
    """Name of entry ``k`` of the state array, for messages."""
    pi = program.ints
    if k < L.N_FIXED_STATES:
        names = [n for n in dir(L) if n.startswith("S_") and getattr(L, n) == k]
        return f"state[{k}] ({names[0][2:].lower()})" if names else f"state[{k}]"
    for name in _STATE_BLOCKS:
        start, n = _block(name, pi)
        if start <= k < start + n:
            return f"state[{k}] ({name.replace('_', ' ')})"
    return f"state[{k}]"


def _check_bounds(where, state, program) -> None:
    pf, pi = program.floats, program.ints
    wmax = float(pf[L.P_WMAX]) * (1 + _BOUND_TOL)
    pairs = []  # (cos, sin) pairs bounded by the kernels: weights, map, schedule slopes
    for name in ("weights", "weights_other", "weights_steady", "map_weights",
                 "sched_speed_slopes", "sched_torque_slopes"):
        start, n = _block(name, pi)
        pairs += list(range(start, start + n, 2))
    for i in pairs:
        mag = float(np.hypot(state[i], state[i + 1]))
        if mag > wmax:
            raise DataError(f"{where}: {_entry(program, i)} must be within the bound "
                            f"{pf[L.P_WMAX]:g} Nm, got a component of {mag:.4g} Nm")
    toff, n = _block("table", pi)
    if n or pi[L.I_DIRW]:  # a store per direction of rotation
        if float(state[L.S_TABLE_DIR]) not in (-2.0, -1.0, 0.0, 1.0, 2.0):
            raise DataError(f"{where}: {_entry(program, L.S_TABLE_DIR)} must be -2, -1, 0, 1 "
                            f"or 2, got {float(state[L.S_TABLE_DIR]):g}")
        # a revolution's |mean speed|: 0 (none kept, or a file saved before it) up to the
        # fastest the guard lets through (P_MAX_DQ per sample)
        fastest = pf[L.P_MAX_DQ] / pf[L.P_DT] if pf[L.P_MAX_DQ] > 0.0 else np.inf
        speed = float(state[L.S_STEADY_SPEED])
        if not 0.0 <= speed <= fastest:
            raise DataError(f"{where}: {_entry(program, L.S_STEADY_SPEED)} must be within 0 and "
                            f"{fastest:.6g} rad/s, got {speed:g}")
    for name in ("table", "table_other", "table_steady"):  # both directions' tables
        toff, n = _block(name, pi)
        if not n:
            continue
        cells = np.abs(state[toff: toff + n])
        j = int(np.argmax(cells))
        if cells[j] > wmax:
            raise DataError(f"{where}: {_entry(program, toff + j)} must be within the bound "
                            f"{pf[L.P_WMAX]:g} Nm, got a cell of {cells[j]:.4g} Nm")
