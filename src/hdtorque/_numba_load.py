"""Load hdtorque's cached kernels without numba's full refresh of its target.

Before every load from its on-disk cache (``Cache.load_overload``) numba
refreshes its CPU target: the first refresh imports and registers every typing
and lowering implementation numba has (``BaseContext.refresh``: 0.3-0.5 s of
every command line on a 2-core machine, a fifth of a warm ``hdtorque simulate``).
Only a compilation uses them, and numba's compiler refreshes the target itself
before it compiles (``CompilerBase``). Loading machine code from the cache needs
the runtime's symbols (NRT, ``rtsys.initialize``), which every cached kernel that
reference-counts links against.

:func:`install` makes the loads of hdtorque's own kernels take that path; every
other function's cache loads as numba does it (a third-party extension's entry
points, for one, are still initialized before its code loads). A light load
that fails (a symbol only the refresh would have registered) is done again
numba's way. On a numba without these internals nothing changes.
"""

from __future__ import annotations

__all__ = ["install", "is_light"]

_PACKAGE = __name__.rpartition(".")[0] + "."  # "hdtorque."


def is_light(cache) -> bool:
    """Whether ``cache`` (a dispatcher's ``_cache``) belongs to one of hdtorque's kernels."""
    func = getattr(cache, "_py_func", None)
    return str(getattr(func, "__module__", "")).startswith(_PACKAGE)


def install() -> bool:
    """Route the cache loads of hdtorque's kernels past the full refresh (once per process).

    Returns
    -------
    bool
        True when the light load is in place, False on a numba whose caching or
        runtime internals differ (loads then stay numba's own).
    """
    try:
        from numba.core import caching
        from numba.core.runtime import rtsys
    except ImportError:  # pragma: no cover - another numba layout
        return False
    cache_class = getattr(caching, "Cache", None)
    original = getattr(cache_class, "load_overload", None)
    if original is None or not hasattr(cache_class, "_load_overload") or not hasattr(
            cache_class, "_guard_against_spurious_io_errors"):  # pragma: no cover
        return False
    if getattr(original, "_hdtorque_light", False):
        return True

    def load_overload(self, sig, target_context):
        if not is_light(self):
            return original(self, sig, target_context)
        try:
            rtsys.initialize(target_context)  # (what the refresh's first step does)
            with self._guard_against_spurious_io_errors():
                return self._load_overload(sig, target_context)
        except Exception:  # e.g. a symbol only the refresh registers: numba's own way
            return original(self, sig, target_context)

    load_overload._hdtorque_light = True
    load_overload.__doc__ = original.__doc__
    load_overload.__wrapped__ = original
    cache_class.load_overload = load_overload
    return True
