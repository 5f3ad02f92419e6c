"""The collector held off while the package imports (hdtorque._gc)."""

import gc
import subprocess
import sys

import pytest

from hdtorque._gc import collections_paused


def test_disabled_inside_and_restored_after():
    assert gc.isenabled()
    with collections_paused():
        assert not gc.isenabled()
    assert gc.isenabled()


def test_restored_after_an_exception():
    with pytest.raises(RuntimeError), collections_paused():
        raise RuntimeError("inside")
    assert gc.isenabled()


def test_a_collector_the_caller_disabled_stays_disabled():
    gc.disable()
    try:
        with collections_paused():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()


# The two checks below run in a fresh interpreter: in the test process other threads (a Dask
# client's, a cluster's) allocate, free frozen objects and call gc.collect() of their own.
_PRELUDE = """
import gc, weakref
from hdtorque._gc import collections_paused
class _Node:
    pass
def _cycle():
    a, b = _Node(), _Node()
    a.other, b.other = b, a
    return a
"""


def _in_child(body):
    proc = subprocess.run([sys.executable, "-c", _PRELUDE + body], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_the_blocks_objects_go_to_the_oldest_generation_and_garbage_is_still_collected():
    _in_child("""
with collections_paused():
    kept = [_Node() for _ in range(5000)]  # more than a young collection's threshold
    dropped = weakref.ref(_cycle())
assert gc.get_count()[0] < 700  # no young collection pending over the block's objects
assert dropped() is not None  # nothing collected yet ...
assert any(o is kept for o in gc.get_objects(generation=2))
gc.collect()
assert dropped() is None  # ... but not leaked: a full collection frees the cycle
""")


def test_objects_the_caller_froze_stay_frozen():
    _in_child("""
gc.freeze()
frozen = gc.get_freeze_count()
with collections_paused():
    _ = [_Node() for _ in range(100)]
assert gc.get_freeze_count() == frozen
""")


_CHILD = """
import gc
n = [0]
gc.callbacks.append(lambda phase, info: n.__setitem__(0, n[0] + (phase == "start")))
import hdtorque
hdtorque.simulate  # the package's numerics load on first use (numpy, numba, scipy)
print(n[0], gc.isenabled())
"""


def test_loading_the_package_runs_no_collection():
    proc = subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    collections, enabled = proc.stdout.split()
    assert enabled == "True"
    # a few while the light part compiles, before the pause; ~170 without it
    assert int(collections) < 20, f"{collections} collections during the import"
