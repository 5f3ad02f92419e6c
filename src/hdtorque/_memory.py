"""Scratch arrays that the compiled loop fills once, backed by transparent huge pages.

A fresh ``np.empty`` of a few megabytes is mapped lazily: the loop's first write to
each 4 KiB page is a page fault (about 1 us with the kernel zeroing the page), which
for a traced run is one fault per 51 samples, several per cent of the loop's time.
numpy asks for huge pages (``madvise(MADV_HUGEPAGE)``) from 4 MiB only. Here an
anonymous mapping of a whole number of 2 MiB pages is advised the same way from
:data:`HUGE_FROM` bytes on: 512 times fewer faults for the same zeroed memory.
Elsewhere (no ``MADV_HUGEPAGE``, the kernel says no) it is a plain ``np.empty``.
"""

from __future__ import annotations

import mmap

import numpy as np

__all__ = ["HUGE_FROM", "HUGE_PAGE", "scratch_empty"]

#: Size of a transparent huge page (x86-64, arm64 with 4 KiB pages), bytes.
HUGE_PAGE = 1 << 21
#: Arrays from this size on get huge pages, bytes (below, the rounding up to a whole
#: huge page would waste more than it saves).
HUGE_FROM = 1 << 20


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
