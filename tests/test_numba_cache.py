"""The kernel-cache guard also covers a NUMBA_CACHE_DIR (numba then caches there, not in-tree)."""

from pathlib import Path

from numba.core import config

from hdtorque import _numba_cache


def test_a_stale_cache_in_numba_cache_dir_is_dropped(tmp_path, monkeypatch):
    monkeypatch.setattr(config, "CACHE_DIR", str(tmp_path))
    places = _numba_cache.cache_places()
    ours = [p for p in places if Path(tmp_path) in p[0].parents]
    assert len(ours) == 1
    stamp, folders, create = ours[0]
    assert create and len(folders) == len(_numba_cache._KERNEL_DIRS)
    # numba's own name of the folder it caches sim/core.py's kernels in
    from numba.core.caching import UserProvidedCacheLocator

    from hdtorque.sim import core

    loc = UserProvidedCacheLocator.from_function(core.run_loop.py_func, core.__file__)
    assert Path(loc.get_cache_path()) in folders
    stale = folders[0] / "kernel.py.run-1.nbi"
    folders[0].mkdir(parents=True, exist_ok=True)  # (numba makes it when its kernels import here)
    stale.write_text("stale")
    stamp.parent.mkdir(parents=True, exist_ok=True)
    stamp.write_text("another source")
    _numba_cache.guard_cache()
    assert not stale.exists() and stamp.read_text() == _numba_cache._digest()
    kept = folders[0] / "kernel.py.run-2.nbi"
    kept.write_text("current")
    _numba_cache.guard_cache()  # the stamp matches: nothing is dropped
    assert kept.exists()


def test_the_stamp_covers_the_modules_every_kernel_compiles_with(tmp_path, monkeypatch):
    import shutil

    root = Path(_numba_cache.__file__).parent
    for name in _numba_cache._SHARED:
        shutil.copy(root / name, tmp_path / name)
    for d in _numba_cache._KERNEL_DIRS:  # one kernel module each
        (tmp_path / d).mkdir()
        shutil.copy(next(f for f in sorted((root / d).glob("*.py")) if b"njit" in f.read_bytes()),
                    tmp_path / d)
    monkeypatch.setattr(_numba_cache, "_ROOT", tmp_path)
    before = _numba_cache._digest()
    for name in ("_jit.py", "_simd.py", "_branch.py"):  # the flags, the vectors, the hints
        assert name in _numba_cache._SHARED
        path = tmp_path / name
        text = path.read_text()
        path.write_text(text + "\n# edited\n")
        assert _numba_cache._digest() != before, name
        path.write_text(text)
    assert _numba_cache._digest() == before
