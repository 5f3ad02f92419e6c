"""Compile an export with the system's C compiler and load it with ctypes.

Used by ``hdtorque export fmu`` (the FMU's binary) and by the back-to-back tests.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from ..errors import HdtorqueError

__all__ = ["STRICT_FLAGS", "CompilerError", "find_compiler", "compile_shared", "CController"]

#: The warning flags every export compiles warning-free with.
STRICT_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wshadow", "-Wconversion",
                "-Werror", "-O2")


class CompilerError(HdtorqueError, RuntimeError):
    """No C compiler, or the generated C did not compile."""


def find_compiler(name: str | None = None) -> str:
    """Path of a C compiler: ``name``, else ``$CC``, else cc, gcc or clang on the PATH.

    Raises
    ------
    CompilerError
        When none is found.
    """
    candidates = [name] if name else [os.environ.get("CC"), "cc", "gcc", "clang"]
    for c in candidates:
        if c and shutil.which(c):
            return shutil.which(c)
    wanted = name or "$CC, cc, gcc or clang"
    raise CompilerError(f"a C compiler must be on the PATH to build the binary ({wanted}), "
                        f"found none")


def compile_shared(sources, output, *, compiler: str | None = None, flags=STRICT_FLAGS,
                   include=(), defines=()) -> Path:
    """Compile C ``sources`` into the shared library ``output`` (``-fPIC -shared``, ``-lm``).

    Raises
    ------
    CompilerError
        When no compiler is found or compilation fails (its first lines of output).
    """
    cc = find_compiler(compiler)
    output = Path(output)
    cmd = [cc, *flags, "-fPIC", "-shared", *[f"-I{p}" for p in include],
           *[f"-D{d}" for d in defines], *map(str, sources), "-o", str(output), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        first = (proc.stderr or proc.stdout).strip().splitlines()[:3]
        raise CompilerError(f"the C compiler {cc} failed: {' | '.join(first)}")
    return output


class CController:
    """One instance of a compiled export, through ctypes (for tests and checks).

    Parameters
    ----------
    library : path
        A shared library built from an export's library files.
    precision : {"double", "float"}
        The export's precision.
    """

    def __init__(self, library, precision: str = "double"):
        self.lib = ctypes.CDLL(str(library))
        real = ctypes.c_float if precision == "float" else ctypes.c_double
        self.real = real
        self.dtype = np.float32 if precision == "float" else np.float64
        lib = self.lib
        for name in ("hdt_step", "hdt_output"):
            getattr(lib, name).restype = real
            getattr(lib, name).argtypes = [ctypes.c_void_p, real, real, real]
        lib.hdt_update.restype = None
        lib.hdt_update.argtypes = [ctypes.c_void_p, real, real, real]
        for name in ("hdt_init", "hdt_reset"):
            getattr(lib, name).restype = None
            getattr(lib, name).argtypes = [ctypes.c_void_p]
        lib.hdt_status.restype = ctypes.c_uint
        lib.hdt_status.argtypes = [ctypes.c_void_p]
        lib.hdt_learned_size.restype = ctypes.c_size_t
        lib.hdt_learned_size.argtypes = []
        lib.hdt_get_learned.restype = None
        lib.hdt_get_learned.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.hdt_set_learned.restype = ctypes.c_int
        lib.hdt_set_learned.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t]
        lib.hdt_work.restype = real
        lib.hdt_work.argtypes = [ctypes.c_void_p, ctypes.c_int]
        lib.hdt_counters.restype = None
        lib.hdt_counters.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.hdt_controller_size.restype = ctypes.c_size_t
        self._mem = ctypes.create_string_buffer(int(lib.hdt_controller_size()))
        self.ptr = ctypes.cast(self._mem, ctypes.c_void_p)
        lib.hdt_init(self.ptr)

    def step(self, r: float, y: float, q_m: float) -> float:
        """``hdt_step``."""
        return self.lib.hdt_step(self.ptr, r, y, q_m)

    def reset(self) -> None:
        """``hdt_reset``."""
        self.lib.hdt_reset(self.ptr)

    def status(self) -> int:
        """``hdt_status``."""
        return int(self.lib.hdt_status(self.ptr))

    def counters(self) -> dict:
        """``hdt_counters`` as a dict."""
        names = ("samples", "invalid_samples", "faults", "limited_samples",
                 "supervisor_events", "learning_updates", "rehomings")
        buf = (ctypes.c_uint32 * len(names))()
        self.lib.hdt_counters(self.ptr, ctypes.cast(buf, ctypes.c_void_p))
        return dict(zip(names, (int(v) for v in buf), strict=True))

    def work(self, index: int) -> float:
        """``hdt_work``: an intermediate value of the last sample (``W_*`` index)."""
        return float(self.lib.hdt_work(self.ptr, index))

    def learned(self) -> np.ndarray:
        """``hdt_get_learned``."""
        out = np.zeros(int(self.lib.hdt_learned_size()), self.dtype)
        self.lib.hdt_get_learned(self.ptr, out.ctypes.data)
        return out

    def set_learned(self, blob) -> int:
        """``hdt_set_learned``: 0 ok, < 0 refused."""
        a = np.ascontiguousarray(blob, self.dtype)
        return int(self.lib.hdt_set_learned(self.ptr, a.ctypes.data, a.size))

    def run(self, r, y, q) -> np.ndarray:
        """``hdt_step`` over arrays (a Python loop: for checks, not for speed)."""
        step = self.lib.hdt_step
        p = self.ptr
        return np.array([step(p, float(a), float(b), float(c)) for a, b, c in zip(r, y, q,
                                                                                  strict=True)])
