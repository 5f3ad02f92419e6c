"""Scratch arrays on transparent huge pages (hdtorque._memory)."""

import mmap
import resource
from pathlib import Path

import numpy as np
import pytest

from hdtorque._memory import HUGE_FROM, HUGE_PAGE, scratch_empty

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
