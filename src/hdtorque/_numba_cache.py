"""Keep numba's on-disk cache consistent across the compiled kernels.

numba re-compiles a cached function when *its own* source file changes, not
when a kernel it inlines from another module does; after such an edit the
cache would serve machine code built with stale array layouts. On import, a
hash of every kernel module is compared with the one the cache was built
from, and the package's cache files are dropped when they differ.

numba keeps a module's cache in the first of these places that works: the
folder ``NUMBA_CACHE_DIR`` names (``<dir>/<folder>_<sha1 of its path>``, when
set), the ``__pycache__`` beside the source, the user-wide cache
(``~/.cache/numba/...``, when the source folder is read-only). Each place
gets its own stamp, so a cache in any of them is checked.

The kernels then load from the cache without numba's full refresh of its
target (:mod:`hdtorque._numba_load`), which only a compilation needs.
"""

import hashlib
from pathlib import Path

from . import _numba_load

__all__ = ["guard_cache", "cache_places"]

_ROOT = Path(__file__).parent
_KERNEL_DIRS = ("lti", "controllers", "plant", "sim")
_SHARED = ("_jit.py", "_simd.py", "_branch.py")  # the kernels' flags, vectors and hints
_STAMP = "numba-kernels.sha256"


def _digest() -> str:
    digest = hashlib.sha256()
    for f in _SHARED:
        digest.update((_ROOT / f).read_bytes())
    for d in _KERNEL_DIRS:
        for f in sorted((_ROOT / d).glob("*.py")):
            source = f.read_bytes()
            if b"njit" not in source and "layout" not in f.name:  # no kernel, no constants
                continue
            digest.update(f.name.encode())
            digest.update(source)
    return digest.hexdigest()


def cache_places() -> list:
    """``(stamp file, [cache folder of each kernel package], create)`` of every place numba
    may keep the kernels' caches; ``create``: write the stamp even if the folder is new."""
    places = [(_ROOT / "__pycache__" / _STAMP, [_ROOT / d / "__pycache__" for d in _KERNEL_DIRS],
               True)]
    try:
        from numba.core import config
        from numba.core.caching import _CacheLocator
        from numba.misc.appdirs import AppDirs
    except ImportError:  # pragma: no cover - another numba layout: the in-tree place only
        return places

    def sub(folder: Path) -> str:  # numba's name of a source folder's cache folder
        return _CacheLocator.get_suitable_cache_subpath(str(folder / "x.py"))

    bases = []
    if config.CACHE_DIR:
        bases.append((Path(config.CACHE_DIR), True))
    bases.append((Path(AppDirs(appname="numba", appauthor=False).user_cache_dir), False))
    for base, create in bases:
        places.append((base / sub(_ROOT) / _STAMP, [base / sub(_ROOT / d) for d in _KERNEL_DIRS],
                       create))
    return places


def guard_cache() -> None:
    """Delete the package's numba cache files wherever numba keeps them, if any kernel source
    changed since they were built."""
    value = _digest()
    for stamp, folders, create in cache_places():
        try:
            if stamp.read_text() == value:
                continue
        except OSError:
            pass
        if not create and not any(f.is_dir() for f in folders):
            continue  # nothing cached there
        for folder in folders:
            for f in folder.glob("*.nb[ic]"):
                try:
                    f.unlink()
                except OSError:
                    pass
        try:
            stamp.parent.mkdir(parents=True, exist_ok=True)
            stamp.write_text(value)
        except OSError:  # read-only: numba then cannot cache there either
            pass


guard_cache()
_numba_load.install()
