"""The garbage collector held off while the package's dependencies are imported.

Importing numpy, numba and scipy allocates some 120k container objects that live as long
as the interpreter, and the cyclic collector, triggered every 700 allocations, scans
them again and again: about 300 collections, 0.15 s of a command line run, that free
some 850 objects. :func:`collections_paused` turns automatic collection off for a block.
On leaving it, the block's objects are put straight into the oldest generation (where
the collections they skipped would have promoted them): re-enabled with them all still
in the youngest one, the collector's next allocation would scan them at once (50 ms).
"""

from __future__ import annotations

import contextlib
import gc

__all__ = ["collections_paused"]


@contextlib.contextmanager
def collections_paused():
    """Disable automatic garbage collection inside the ``with`` block.

    On leaving (also on an exception) the collector's previous state is restored: a
    collector disabled by the caller stays disabled. The objects the block left are
    moved to the oldest generation (``gc.freeze`` then ``gc.unfreeze``; not when the
    caller has frozen objects of its own, which stay frozen): they are collected, if
    garbage, by the next full collection.

    Examples
    --------
    >>> import gc
    >>> with collections_paused():
    ...     gc.isenabled()
    False
    >>> gc.isenabled()
    True
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            if gc.get_freeze_count() == 0:
                gc.freeze()  # every generation into the permanent one, counts reset ...
                gc.unfreeze()  # ... and back into the oldest: no scan, nothing lost
            gc.enable()
