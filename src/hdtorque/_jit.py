"""Compile flags of every numba kernel (``nb.njit``): the controllers', the plant's, the loop's.

Per-sample stages are :data:`HOT`: compiled once as their own function and
inlined by LLVM into each loop that calls them (the simulator's, ``step()``'s,
the replay's). Per-revolution stages (the learning update, the supervisor, the
map and the schedule updates, the filters' resume after a fault) are
:data:`COLD`: compiled once and called. They run once per motor revolution, so
the call costs nothing per sample, while inlining them into every loop cost
compile time. :mod:`hdtorque._numba_cache` hashes this module with the kernels.
"""

__all__ = ["FASTMATH", "ERROR_MODEL", "COLD", "HOT", "ONCE", "NONNEG"]

#: LLVM fast-math flags of the loops: none. With contraction or reassociation LLVM may round
#: the same inlined stage differently in ``step()``'s loop and in the simulator's (or the
#: plant's in the bench and in the simulator), and they must agree bit for bit (the
#: conformance suite checks it).
FASTMATH: set[str] = set()
#: numba's error model of every kernel: "numpy" (a float division by zero gives inf or nan, as
#: IEEE says, and the loop's divergence check sees it) instead of "python", which tests every
#: divisor and carries a raise of ZeroDivisionError per division: code the loops ran through
#: every sample and that every cold compile typed and lowered.
ERROR_MODEL = "numpy"
#: Flags of a per-revolution stage: cached, no reference counting (it allocates nothing), the
#: loops' fast-math flags, and a call (not inherited ``forceinline`` from a hot caller).
COLD = {"cache": True, "_nrt": False, "fastmath": FASTMATH, "forceinline": False,
        "error_model": ERROR_MODEL}
#: Flags of a per-sample stage: compiled once as its own function (also when Python calls it,
#: e.g. the plant's right-hand side for a linearization), and inlined by LLVM into each loop
#: that calls it (``forceinline``), so it costs neither a call per sample nor a copy of its
#: typing per call site.
HOT = {"cache": True, "_nrt": False, "fastmath": FASTMATH, "forceinline": True,
       "error_model": ERROR_MODEL}
#: Flags of a per-sample stage called from one place only (a part of a hot stage): inlined into
#: its caller in numba's IR, typed there once, and not compiled as a function of its own (which
#: cost a cold compile its own lowering, LLVM optimization, machine code and cache entry, for
#: code only ever run inlined); it runs with its caller's flags.
ONCE = {"cache": True, "inline": "always"}
#: Mask of a runtime array offset that is never negative: numba wraps a negative index around
#: (a compare and a conditional move per access, where the index is not a constant), and
#: ``a[(o & NONNEG) + k]`` shows LLVM that ``o`` is not negative, so it drops that code.
NONNEG = (1 << 62) - 1
