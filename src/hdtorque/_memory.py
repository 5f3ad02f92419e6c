"""Scratch arrays that the compiled loop fills once, backed by transparent huge pages.

A fresh ``np.empty`` of a few megabytes is mapped lazily: the loop's first write to
each 4 KiB page is a page fault (about 1 us with the kernel zeroing the page), which
for a traced run is one fault per 51 samples, several per cent of the loop's time.
numpy asks for huge pages (``madvise(MADV_HUGEPAGE)``) from 4 MiB only. Here an
anonymous mapping of a whole number of 2 MiB pages is advised the same way from
:data:`HUGE_FROM` bytes on: 512 times fewer faults for the same zeroed memory.
Elsewhere (no ``MADV_HUGEPAGE``, the kernel says no) it is a plain ``np.empty``.

Even on huge pages a fresh mapping costs its zeroing at the first write (a traced
2 s run of ``make bench``: 1.6 MB, about 10 % of the loop's time) and writes to lines
that are in no cache. :func:`borrowed_scratch` lends one spare buffer instead, kept
from the last call that gave it back (up to :data:`SPARE_MAX` bytes): a process that
simulates again and again (a script, the experiments, a plot) zeroes its trace once.
"""

from __future__ import annotations

import contextlib
import mmap
import threading

import numpy as np

__all__ = ["HUGE_FROM", "HUGE_PAGE", "SPARE_MAX", "borrowed_scratch", "scratch_empty"]

#: Size of a transparent huge page (x86-64, arm64 with 4 KiB pages), bytes.
HUGE_PAGE = 1 << 21
#: Arrays from this size on get huge pages, bytes (below, the rounding up to a whole
#: huge page would waste more than it saves).
HUGE_FROM = 1 << 20
#: Largest buffer kept as the spare between calls, bytes (a larger one is released).
SPARE_MAX = 1 << 28

_spare: list = []  # at most one flat uint8 buffer, not lent
_spare_lock = threading.Lock()


def scratch_empty(shape, dtype=np.float64) -> np.ndarray:
    """An uninitialized C-ordered array like ``np.empty(shape, dtype)``, on huge pages when
    it is at least :data:`HUGE_FROM` bytes and the system offers them.

    The mapping is released with the array (its buffer keeps the mapping alive).
    """
    dtype = np.dtype(dtype)
    n_bytes = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    advice = getattr(mmap, "MADV_HUGEPAGE", None)
    if n_bytes < HUGE_FROM or advice is None:
        return np.empty(shape, dtype)
    length = -(-n_bytes // HUGE_PAGE) * HUGE_PAGE  # a whole number: the kernel aligns it
    try:
        mapping = mmap.mmap(-1, length, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
        mapping.madvise(advice)
    except (OSError, ValueError):
        return np.empty(shape, dtype)
    return np.frombuffer(mapping, dtype=dtype, count=n_bytes // dtype.itemsize).reshape(shape)


@contextlib.contextmanager
def borrowed_scratch(shape, dtype=np.float64):
    """:func:`scratch_empty` lent for a ``with`` block: the spare buffer of an earlier block
    when it is large enough (no new mapping, no zeroing), a new one otherwise.

    The array's content is undefined; it must not be used after the block (the
    next block may lend the same memory). Threads each get their own buffer.
    """
    dtype = np.dtype(dtype)
    n_bytes = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    if n_bytes < HUGE_FROM or n_bytes > SPARE_MAX:
        yield scratch_empty(shape, dtype)
        return
    with _spare_lock:
        flat = _spare.pop() if _spare and _spare[0].nbytes >= n_bytes else None
    if flat is None:  # the whole mapping, so that a slightly longer run reuses it
        flat = scratch_empty((-(-n_bytes // HUGE_PAGE) * HUGE_PAGE,), np.uint8)
    try:
        yield flat[:n_bytes].view(dtype).reshape(shape)
    finally:
        with _spare_lock:  # keep the larger of the spare and this one
            if not _spare or _spare[0].nbytes < flat.nbytes:
                _spare[:] = [flat]
