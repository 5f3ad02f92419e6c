"""Compile flags shared by the plant kernels (``nb.njit``); see :mod:`hdtorque.controllers.jit`."""

__all__ = ["FASTMATH", "HOT"]

#: The LLVM fast-math flags of the hot loops, as the controller kernels': none (the bench and
#: the simulator must advance the plant bit for bit alike).
FASTMATH: set[str] = set()
#: A piece of the plant's right-hand side: compiled once as its own function (also when Python
#: calls it, for the linearization) and inlined by LLVM into every kernel that calls it.
HOT = {"cache": True, "_nrt": False, "fastmath": FASTMATH, "forceinline": True}
