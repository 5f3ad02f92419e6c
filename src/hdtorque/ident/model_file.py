"""Fitted plant models on disk, as TOML.

A model file holds the continuous transfer function in descending powers of
s (rad/s), like the coefficients of eq. (1) of the paper, plus metadata::

    format = "hdtorque-model"
    version = 1
    num = [48371000000.0]
    den = [1.0, 998.95, 1227200.0, 72805000.0, 48480000000.0]

    [metadata]
    order = 4
    max_error = 0.012

It is written with ``tomli_w`` and read with the standard library's
``tomllib``; a file that cannot be used raises a one-line
:class:`~hdtorque.errors.DataError` naming the file and the problem.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import control
import numpy as np
import tomli_w

from .._atomic import atomic_write
from ..errors import DataError, ParameterError
from .fit import RationalFit

__all__ = ["FORMAT", "StoredModel", "save_model", "read_model", "load_model"]

#: Value of the ``format`` key of a model file.
FORMAT = "hdtorque-model"
_VERSION = 1


@dataclasses.dataclass(frozen=True, eq=False)
class StoredModel:
    """A model read from a file.

    Attributes
    ----------
    num, den : tuple of float
        Descending powers of s (rad/s).
    metadata : dict
        Whatever the ``[metadata]`` table holds.
    path : str
        The file read.
    """

    num: tuple
    den: tuple
    metadata: dict
    path: str

    @property
    def sys(self) -> control.TransferFunction:
        """The model as a continuous python-control transfer function."""
        return control.tf(list(self.num), list(self.den), name=Path(self.path).stem,
                          inputs="u", outputs="y")


def _coefficients(model) -> tuple[list, list, dict]:
    if isinstance(model, RationalFit):
        meta = {"order": model.order, "num_order": model.num_order,
                "dc_gain": model.dc_gain if math.isfinite(model.dc_gain) else "inf",
                "max_error": model.max_error, "rms_error": model.rms_error,
                "weighted_rms": model.weighted_rms, "weighting": model.weighting,
                "freq_range_hz": [float(model.freq_hz[0]), float(model.freq_hz[-1])],
                "n_points": int(model.freq_hz.size),
                "poles": [[float(p.real), float(p.imag)] for p in model.poles]}
        return model.num.tolist(), model.den.tolist(), meta
    if isinstance(model, control.TransferFunction):
        if not model.issiso() or not model.isctime(strict=True):
            raise ParameterError("model must be a continuous SISO transfer function, got "
                                 f"{model.ninputs}x{model.noutputs}, dt={model.dt}")
        return (np.asarray(model.num[0][0], float).tolist(),
                np.asarray(model.den[0][0], float).tolist(), {})
    raise ParameterError("model must be a RationalFit or a python-control TransferFunction, "
                         f"got {type(model).__name__}")


def save_model(path, model, *, metadata: dict | None = None) -> Path:
    """Write a fitted model as TOML.

    Parameters
    ----------
    path : str or Path
        File to write (overwritten).
    model : RationalFit or control.TransferFunction
        A fit's metadata (orders, errors, band, poles) are stored with it.
    metadata : dict, optional
        More metadata (TOML-serializable values), merged over the fit's.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from hdtorque import paper
    >>> from hdtorque.ident import load_model, save_model
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "pn.toml"
    >>> _ = save_model(path, paper.nominal_plant(), metadata={"source": "eq. (1)"})
    >>> round(float(load_model(path).dcgain()), 5)
    0.99775
    """
    num, den, meta = _coefficients(model)
    if metadata:
        meta.update(metadata)
    doc = {"format": FORMAT, "version": _VERSION, "num": num, "den": den, "metadata": meta}
    path = Path(path)
    try:
        text = tomli_w.dumps(doc)
    except TypeError as exc:
        raise ParameterError(f"metadata must hold TOML values only: {exc}") from None
    return atomic_write(path, text)


def _numbers(path, doc, key) -> tuple:
    if key not in doc:
        raise DataError(f"{path}: missing key '{key}' (a model file needs num and den)")
    v = doc[key]
    if (not isinstance(v, list) or not v
            or not all(isinstance(c, int | float) and not isinstance(c, bool) for c in v)):
        raise DataError(f"{path}: {key} must be a non-empty list of numbers, got {v!r}")
    if not all(math.isfinite(c) for c in v):
        raise DataError(f"{path}: {key} must be finite numbers, got {v!r}")
    return tuple(float(c) for c in v)


def read_model(path) -> StoredModel:
    """Read a model file written by :func:`save_model` (or by hand).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    StoredModel

    Raises
    ------
    DataError
        The file is missing or unreadable, is not valid TOML, lacks ``num``
        or ``den``, has non-numeric or non-finite coefficients, a zero
        denominator or an improper model.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"{path}: cannot read: {exc}") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = " ".join(str(exc).split())
        raise DataError(f"{path}: not a valid TOML file: {msg}") from None
    if "format" in doc and doc["format"] != FORMAT:
        raise DataError(f"{path}: format must be '{FORMAT}', got {doc['format']!r}")
    num = _numbers(path, doc, "num")
    den = _numbers(path, doc, "den")
    den_t = np.trim_zeros(np.asarray(den), "f")
    num_t = np.trim_zeros(np.asarray(num), "f")
    if den_t.size == 0:
        raise DataError(f"{path}: den must not be all zeros, got {list(den)!r}")
    if num_t.size > den_t.size:
        raise DataError(f"{path}: the model must be proper (deg num <= deg den), got degrees "
                        f"{num_t.size - 1} > {den_t.size - 1}")
    meta = doc.get("metadata", {})
    if not isinstance(meta, dict):
        raise DataError(f"{path}: metadata must be a table, got {meta!r}")
    return StoredModel(num=num, den=den, metadata=meta, path=str(path))


def load_model(path) -> control.TransferFunction:
    """The continuous transfer function stored in a model file.

    Parameters
    ----------
    path : str or Path
        A TOML file with ``num`` and ``den`` (descending powers of s).

    Returns
    -------
    control.TransferFunction

    Raises
    ------
    DataError
        See :func:`read_model`.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from hdtorque.ident import load_model
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "bad.toml"
    >>> _ = path.write_text("num = [1.0]\\n")
    >>> load_model(path)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.DataError: .../bad.toml: missing key 'den' (a model file needs num and den)
    """
    return read_model(path).sys
