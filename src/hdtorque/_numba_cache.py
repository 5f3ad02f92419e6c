"""Keep numba's on-disk cache consistent across the compiled kernels.

numba re-compiles a cached function when *its own* source file changes, not
when a kernel it inlines from another module does; after such an edit the
cache would serve machine code built with stale array layouts. On import, a
hash of every kernel module is compared with the one the cache was built
from, and the package's cache files are dropped when they differ.
"""

import hashlib
from pathlib import Path

__all__ = ["guard_cache"]

_ROOT = Path(__file__).parent
_KERNEL_DIRS = ("lti", "controllers", "plant", "sim")


def guard_cache() -> None:
    """Delete the package's numba cache files if any kernel source changed."""
    digest = hashlib.sha256()
    for d in _KERNEL_DIRS:
        for f in sorted((_ROOT / d).glob("*.py")):
            source = f.read_bytes()
            if b"njit" not in source and "layout" not in f.name:  # no kernel, no constants
                continue
            digest.update(f.name.encode())
            digest.update(source)
    stamp_dir = _ROOT / "__pycache__"
    stamp = stamp_dir / "numba-kernels.sha256"
    value = digest.hexdigest()
    try:
        if stamp.read_text() == value:
            return
    except OSError:
        pass
    for d in _KERNEL_DIRS:
        for f in (_ROOT / d / "__pycache__").glob("*.nb[ic]"):
            try:
                f.unlink()
            except OSError:
                pass
    try:
        stamp_dir.mkdir(exist_ok=True)
        stamp.write_text(value)
    except OSError:  # read-only install: numba then cannot cache either
        pass


guard_cache()
