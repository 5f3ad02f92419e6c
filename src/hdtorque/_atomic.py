"""Atomic file writes and the checks of output paths made before long work.

:func:`atomic_write` writes to a temporary file in the target's directory,
flushes and ``fsync``\\ s it, then renames it over the target (and syncs the
directory): a reader, or a process killed at any moment, sees either the old
file or the new one, never a truncated mix. :func:`check_output_file` and
:func:`check_output_dir` tell, before a command starts hours of work, whether
its outputs can be written at all.

Every failure is a one-line :class:`~hdtorque.errors.ParameterError` naming
the path and the reason.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from .errors import ParameterError

__all__ = ["atomic_write", "atomic_writer", "check_output_file", "check_output_dir"]


def _reason(exc: OSError) -> str:
    return exc.strerror or exc.__class__.__name__


def _probe(folder: Path, what: str) -> None:
    """Create and remove a file in ``folder``: the only test that also holds for root."""
    try:
        fd, name = tempfile.mkstemp(dir=folder, prefix=".hdtorque-probe-")
    except OSError as exc:
        raise ParameterError(f"{what}: cannot write in the folder {str(folder)!r}: "
                             f"{_reason(exc)}") from None
    os.close(fd)
    os.unlink(name)


def check_output_file(path, *, what: str = "output file") -> Path:
    """Refuse an output file that cannot be written, before any work is done.

    Parameters
    ----------
    path : str or Path
        The file to be written (it may exist: it will be replaced).
    what : str
        How the path is named in the message (e.g. ``"--out"``).

    Returns
    -------
    Path

    Raises
    ------
    ParameterError
        ``path`` is a folder, its parent folder is missing or not a folder, or
        the parent folder is not writable.

    Examples
    --------
    >>> import tempfile
    >>> check_output_file(tempfile.gettempdir())  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    hdtorque.errors.ParameterError: output file must be a file, got the folder '...'
    """
    path = Path(path)
    if path.is_dir() or str(path).endswith(os.sep):
        raise ParameterError(f"{what} must be a file, got the folder {str(path)!r}")
    parent = path.parent
    if not parent.exists():
        raise ParameterError(f"{what} must be in an existing folder, {str(parent)!r} does not "
                             f"exist")
    if not parent.is_dir():
        raise ParameterError(f"{what} must be in a folder, {str(parent)!r} is a file")
    _probe(parent, what)
    return path


def check_output_dir(path, *, what: str = "output folder", create: bool = True) -> Path:
    """Make sure ``path`` is (or can be made) a writable folder, before any work is done.

    Parameters
    ----------
    path : str or Path
    what : str
        How the path is named in the message (e.g. ``"--out"``).
    create : bool
        Create the folder (and its parents) when missing.

    Returns
    -------
    Path

    Raises
    ------
    ParameterError
        A file stands at ``path`` or on its way, the folder cannot be created
        or is not writable.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ParameterError(f"{what} must be a folder, but {str(path)!r} is a file")
    if not path.exists():
        if not create:
            raise ParameterError(f"{what} must be an existing folder, {str(path)!r} does not "
                                 f"exist")
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ParameterError(f"{what}: cannot create the folder {str(path)!r}: "
                                 f"{_reason(exc)}") from None
    _probe(path, what)
    return path


@contextlib.contextmanager
def atomic_writer(path, mode: str = "wb", *, encoding: str | None = None):
    """Context manager yielding a file object whose content replaces ``path`` atomically.

    The content goes to a temporary file in the same folder; on a clean exit it
    is flushed, ``fsync``\\ ed and renamed over ``path``; on an exception the
    temporary file is removed and ``path`` is untouched.

    Parameters
    ----------
    path : str or Path
        Target file, used exactly as given (no suffix added).
    mode : {"wb", "w"}
    encoding : str, optional
        Text mode: the encoding (default UTF-8).

    Raises
    ------
    ParameterError
        The target is a folder or its folder cannot be written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "a.txt"
    >>> with atomic_writer(p, "w") as fh:
    ...     _ = fh.write("hello")
    >>> p.read_text()
    'hello'
    """
    if mode not in ("wb", "w"):
        raise ParameterError(f"mode must be 'wb' or 'w', got {mode!r}")
    path = Path(path)
    if path.is_dir():
        raise ParameterError(f"cannot write {str(path)!r}: it is a folder")
    folder = path.parent
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise ParameterError(f"cannot write {str(path)!r}: {_reason(exc)}") from None
    try:
        kwargs = {"encoding": encoding or "utf-8", "newline": ""} if mode == "w" else {}
        with os.fdopen(fd, mode, **kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise ParameterError(f"cannot write {str(path)!r}: {_reason(exc)}") from None
        raise
    _sync_dir(folder)


def _sync_dir(folder: Path) -> None:
    """Make the rename durable (POSIX); silently skipped where folders cannot be opened."""
    try:
        dfd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)


def atomic_write(path, data: bytes | str, *, encoding: str = "utf-8") -> Path:
    """Write ``data`` (bytes or text) to ``path`` atomically (see :func:`atomic_writer`).

    Returns
    -------
    Path
    """
    path = Path(path)
    if isinstance(data, str):
        with atomic_writer(path, "w", encoding=encoding) as fh:
            fh.write(data)
    else:
        with atomic_writer(path, "wb") as fh:
            fh.write(data)
    return path
