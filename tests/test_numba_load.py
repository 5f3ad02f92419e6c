"""hdtorque's kernels load from numba's cache without the target's full refresh."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numba as nb

from hdtorque import _numba_load
from hdtorque.plant.normal_kernel import standard_normal_fill

SRC = str(Path(__file__).resolve().parents[1] / "src")

# a child: count numba's target refreshes, draw from a cached hdtorque kernel (it
# reference-counts its array argument: the runtime's symbols must be there), then compile a
# function of its own
_CHILD = """
import json, sys
import numpy as np
import numba as nb
import numba.core.base as base
calls = []
original = base.BaseContext.refresh
base.BaseContext.refresh = lambda self: (calls.append(1), original(self))[1]
if sys.argv[1] == "numba":
    import hdtorque._numba_load as load
    load.install = lambda: False
from hdtorque.plant.normal_kernel import standard_normal_fill
out = np.empty(5)
standard_normal_fill(7, out)
loaded = sum(standard_normal_fill.stats.cache_hits.values())
before = len(calls)
own = nb.njit(lambda a: np.cumsum(a * 2.0))(np.arange(4.0))
print(json.dumps({"draws": out.tolist(), "loaded": loaded, "refreshes": before,
                  "after_compile": len(calls), "own": own.tolist()}))
"""


def _child(tmp_path, mode):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"),
               PYTHONPATH=os.pathsep.join([SRC, os.environ.get("PYTHONPATH", "")]))
    out = subprocess.run([sys.executable, "-c", _CHILD, mode], env=env, capture_output=True,
                         text=True, timeout=300, check=True)
    return json.loads(out.stdout.splitlines()[-1])


def test_a_cached_kernel_loads_without_a_refresh_and_compiling_still_works(tmp_path):
    first = _child(tmp_path, "numba")  # empty cache: compiles (and refreshes) and saves
    assert first["loaded"] == 0 and first["refreshes"] > 0
    light = _child(tmp_path, "light")
    assert light["loaded"] == 1
    assert light["refreshes"] == 0  # the load took no refresh
    assert light["after_compile"] > 0  # numba's compiler refreshed before it compiled
    assert light["draws"] == first["draws"]
    assert light["own"] == [0.0, 2.0, 6.0, 12.0]
    numba_way = _child(tmp_path, "numba")  # the same cache loaded numba's way
    assert numba_way["loaded"] == 1 and numba_way["refreshes"] > 0
    assert numba_way["draws"] == first["draws"]


def test_only_hdtorques_kernels_take_the_light_load():
    assert _numba_load.install()  # installed on import; a second call changes nothing
    from numba.core import caching

    assert caching.Cache.load_overload._hdtorque_light
    assert _numba_load.is_light(standard_normal_fill._cache)

    @nb.njit(cache=True)
    def outside(x):  # defined in the tests, not in hdtorque
        return x + 1.0

    assert not _numba_load.is_light(outside._cache)
    assert not _numba_load.is_light(object())
