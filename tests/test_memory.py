"""Scratch arrays on transparent huge pages (hdtorque._memory)."""

import mmap
import resource
from pathlib import Path

import numpy as np
import pytest

from hdtorque import _memory
from hdtorque._memory import HUGE_FROM, HUGE_PAGE, SPARE_MAX, borrowed_scratch, scratch_empty

THP = Path("/sys/kernel/mm/transparent_hugepage/enabled")


def _thp_offered() -> bool:
    try:
        mode = THP.read_text()
    except OSError:
        return False
    return hasattr(mmap, "MADV_HUGEPAGE") and ("[always]" in mode or "[madvise]" in mode)


@pytest.mark.parametrize("shape", [(0, 10), (5, 3), (19531, 10), (HUGE_FROM // 8,), (3, 40000)])
def test_like_np_empty(shape):
    a = scratch_empty(shape)
    assert a.shape == shape and a.dtype == np.float64
    assert a.flags.c_contiguous and a.flags.writeable and a.flags.aligned
    a[...] = 2.5
    assert np.all(a == 2.5)
    b = scratch_empty(shape)  # its own memory
    b[...] = -1.0
    assert np.all(a == 2.5)


def test_other_dtype():
    a = scratch_empty((HUGE_FROM // 4,), np.int32)
    assert a.dtype == np.int32 and a.size == HUGE_FROM // 4
    a[:] = np.arange(a.size, dtype=np.int32)
    assert a[-1] == a.size - 1


@pytest.mark.skipif(not _thp_offered(), reason="no transparent huge pages on this system")
def test_filling_faults_per_huge_page_not_per_page():
    n = 2 * HUGE_PAGE // 8  # 4 MiB: 1024 pages of 4 KiB, 2 huge pages
    a = scratch_empty((n,))
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    a[:] = 1.0
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
    assert faults <= 16  # against 1024 on 4 KiB pages (madvise: the kernel compacts for it)


def test_borrowed_scratch_lends_the_spare_again():
    shape = (19531, 10)  # the traced 2 s bench run: 1.6 MB
    with borrowed_scratch(shape) as a:
        assert a.shape == shape and a.dtype == np.float64 and a.flags.c_contiguous
        a[...] = 3.0
        first = a.ctypes.data
    with borrowed_scratch((19000, 10)) as b:  # shorter: the same memory, not zeroed again
        assert b.ctypes.data == first
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        b[...] = 1.0
        assert resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before <= 2


def test_borrowed_scratch_nested_blocks_get_their_own_memory():
    shape = (HUGE_FROM // 8,)
    with borrowed_scratch(shape) as a, borrowed_scratch(shape) as b:
        a[...] = 1.0
        b[...] = 2.0
        assert not np.shares_memory(a, b) and np.all(a == 1.0)


def test_borrowed_scratch_keeps_the_larger_and_not_beyond_the_cap():
    with borrowed_scratch((HUGE_FROM // 8,)):
        pass
    with borrowed_scratch((3 * HUGE_PAGE // 8,)) as big:
        big_at = big.ctypes.data
    with borrowed_scratch((HUGE_FROM // 8,)) as small:  # the larger spare serves it
        assert small.ctypes.data == big_at
    with borrowed_scratch((SPARE_MAX // 8 + 1,)):  # beyond the cap (mapped, never touched)
        pass
    assert [b.nbytes for b in _memory._spare] == [3 * HUGE_PAGE]  # not kept
    with borrowed_scratch((5, 3)) as tiny:  # below HUGE_FROM: a plain array
        assert tiny.shape == (5, 3)
