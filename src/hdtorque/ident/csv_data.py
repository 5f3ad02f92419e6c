"""Measured data from CSV files: time records or frequency responses.

The header row names the columns and so the kind of data (any column order,
case and surrounding spaces ignored; lines starting with ``#`` and blank
lines are skipped):

=================================  ==============================================
header                             meaning
=================================  ==============================================
``t,u,y``                          time record: s, command Nm, measured torque Nm
``freq_hz,re,im``                  frequency response y/u as real and imaginary parts
``freq_hz,mag_db,phase_deg``       frequency response as 20 log10|y/u| dB and degrees
=================================  ==============================================

Bad data raise a one-line :class:`~hdtorque.errors.DataError` that names the
file, the line and the rule.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..errors import DataError, ParameterError
from .frf import FrfData, TimeData

__all__ = ["HEADERS", "MAX_ABS", "read_csv", "write_csv"]

#: The accepted header forms, each a tuple of column names.
HEADERS = {
    "time": ("t", "u", "y"),
    "frf_complex": ("freq_hz", "re", "im"),
    "frf_polar": ("freq_hz", "mag_db", "phase_deg"),
}
#: Largest magnitude of a value in a data file: squares and sums over a million samples
#: stay finite in float64 (1e300 would overflow the FFT's power).
MAX_ABS = 1e100
_UNIFORM_TOL = 0.01  # relative spread of the time steps accepted as uniform sampling


def _rows(path: Path):
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            lines = [(i + 1, row) for i, row in enumerate(csv.reader(fh))]
    except FileNotFoundError:
        raise DataError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise DataError(f"{path}: cannot read: {' '.join(str(exc).split())}") from None
    return [(n, row) for n, row in lines
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#")]


def read_csv(path, *, min_points: int = 2) -> TimeData | FrfData:
    """Read a CSV file of time data or frequency-response data.

    Parameters
    ----------
    path : str or Path
        The file; its header row is ``t,u,y``, ``freq_hz,re,im`` or
        ``freq_hz,mag_db,phase_deg`` (see the module docstring).
    min_points : int
        Fewest data rows accepted, e.g. the number of parameters of the fit
        that follows.

    Returns
    -------
    TimeData or FrfData
        Time data must be uniformly sampled (steps within 1 % of their
        mean); frequencies must be >= 0 Hz and strictly increasing.

    Raises
    ------
    DataError
        Missing file, a header that is none of the three forms, a row with the
        wrong number of fields or a non-number, NaN or infinite values, values
        beyond +-:data:`MAX_ABS`, fewer
        than ``min_points`` rows, time not uniformly increasing, frequencies
        negative or not increasing.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from hdtorque.ident import read_csv
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "frf.csv"
    >>> _ = path.write_text("freq_hz,mag_db,phase_deg\\n1,0,0\\n10,-20,-90\\n")
    >>> frf = read_csv(path)
    >>> frf.response.round(12).tolist()
    [(1+0j), -0.1j]
    """
    path = Path(path)
    rows = _rows(path)
    if not rows:
        raise DataError(f"{path}: empty file, expected a header row such as t,u,y")
    line0, header = rows[0]
    names = tuple(c.strip().lower() for c in header)
    kind = next((k for k, cols in HEADERS.items() if sorted(cols) == sorted(names)), None)
    if kind is None:
        forms = " or ".join(",".join(cols) for cols in HEADERS.values())
        raise DataError(f"{path}: line {line0}: header must be {forms}, got "
                        f"{','.join(c.strip() for c in header)!r}")
    data = np.empty((len(rows) - 1, len(names)))
    for i, (n, row) in enumerate(rows[1:]):
        if len(row) != len(names):
            raise DataError(f"{path}: line {n}: expected {len(names)} fields, got {len(row)}")
        for j, cell in enumerate(row):
            try:
                data[i, j] = float(cell)
            except ValueError:
                raise DataError(f"{path}: line {n}: {names[j]} must be a number, got "
                                f"{cell.strip()!r}") from None
    bad = ~np.isfinite(data)
    if np.any(bad):
        i, j = np.argwhere(bad)[0]
        raise DataError(f"{path}: line {rows[i + 1][0]}: {names[j]} must be finite, got "
                        f"{rows[i + 1][1][j].strip()}")
    big = np.abs(data) > MAX_ABS
    if np.any(big):
        i, j = np.argwhere(big)[0]
        raise DataError(f"{path}: line {rows[i + 1][0]}: {names[j]} must be within "
                        f"+-{MAX_ABS:g} (larger values overflow the spectra), got "
                        f"{rows[i + 1][1][j].strip()}")
    if data.shape[0] < min_points:
        raise DataError(f"{path}: need at least {min_points} data rows, got {data.shape[0]}")
    col = {name: data[:, j] for j, name in enumerate(names)}
    lines = [n for n, _ in rows[1:]]
    if kind == "time":
        return _time_data(path, col, lines)
    f = col["freq_hz"]
    if np.any(f < 0):
        i = int(np.flatnonzero(f < 0)[0])
        raise DataError(f"{path}: line {lines[i]}: freq_hz must be >= 0 Hz, got {f[i]:g}")
    steps = np.diff(f)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise DataError(f"{path}: line {lines[i]}: freq_hz must be strictly increasing, got "
                        f"{f[i]:g} after {f[i - 1]:g}")
    if kind == "frf_complex":
        h = col["re"] + 1j * col["im"]
    else:
        db_max = 20 * np.log10(MAX_ABS)
        big = np.abs(col["mag_db"]) > db_max
        if np.any(big):
            i = int(np.flatnonzero(big)[0])
            raise DataError(f"{path}: line {lines[i]}: mag_db must be within +-{db_max:g} dB, "
                            f"got {col['mag_db'][i]:g}")
        h = 10.0 ** (col["mag_db"] / 20.0) * np.exp(1j * np.deg2rad(col["phase_deg"]))
    return FrfData(f, h, method="given")


def _time_data(path, col, lines) -> TimeData:
    t = col["t"]
    if t.size < 2:
        raise DataError(f"{path}: time data need at least 2 rows, got {t.size}")
    steps = np.diff(t)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise DataError(f"{path}: line {lines[i]}: t must be strictly increasing, got "
                        f"{t[i]:g} after {t[i - 1]:g}")
    dt = (t[-1] - t[0]) / (t.size - 1)
    spread = np.max(np.abs(steps - dt))
    if spread > _UNIFORM_TOL * dt:
        i = int(np.argmax(np.abs(steps - dt))) + 1
        raise DataError(f"{path}: line {lines[i]}: t must be uniformly sampled (steps within "
                        f"{100 * _UNIFORM_TOL:g} % of dt = {dt:g} s), got a step of "
                        f"{steps[i - 1]:g} s")
    return TimeData(t, col["u"], col["y"], float(dt))


def write_csv(path, data: TimeData | FrfData) -> Path:
    """Write time data (``t,u,y``) or a frequency response (``freq_hz,re,im``) as CSV.

    Parameters
    ----------
    path : str or Path
    data : TimeData or FrfData

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from hdtorque.ident import FrfData, read_csv, write_csv
    >>> path = write_csv(pathlib.Path(tempfile.mkdtemp()) / "h.csv", FrfData([1.0, 2.0], [1, 1j]))
    >>> read_csv(path).response.tolist()
    [(1+0j), 1j]
    """
    path = Path(path)
    if isinstance(data, TimeData):
        header, cols = "t,u,y", (data.t, data.u, data.y)
    elif isinstance(data, FrfData):
        header, cols = "freq_hz,re,im", (data.freq_hz, data.response.real, data.response.imag)
    else:
        raise ParameterError(f"data must be TimeData or FrfData, got {type(data).__name__}")
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=header, comments="",
               fmt="%.17g")
    return path
