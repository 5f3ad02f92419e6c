"""Compile flags shared by the controller kernels (``nb.njit``).

Per-sample stages are ``inline="always"``: numba inlines them into each loop
(the simulator's, ``step()``'s, the replay's). Per-revolution stages (the
learning update, the supervisor, the map and the schedule updates, the filter
re-initialization after a fault) are :data:`COLD`: compiled once as their own
function and called. They run once per motor revolution, so the call costs
nothing per sample, while inlining them into every loop cost compile time.
"""

__all__ = ["FASTMATH", "COLD", "HOT"]

#: LLVM fast-math flags of the loops: none. With contraction or reassociation LLVM may round
#: the same inlined stage differently in ``step()``'s loop and in the simulator's, and the
#: two must give the same commands bit for bit (the conformance suite checks it).
FASTMATH: set[str] = set()
#: Flags of a per-revolution stage: cached, no reference counting (it allocates nothing), the
#: loops' fast-math flags, and a call (not inherited ``forceinline`` from a hot caller).
COLD = {"cache": True, "_nrt": False, "fastmath": FASTMATH, "forceinline": False}
#: Flags of a per-sample stage: compiled once as its own function, and inlined by LLVM into
#: each loop that calls it (``forceinline``), so it costs neither a call per sample nor a copy
#: of its typing per call site.
HOT = {"cache": True, "_nrt": False, "fastmath": FASTMATH, "forceinline": True}
