"""Branch-probability hints for the compiled kernels: ``if likely(c):``, ``if unlikely(c):``.

numba gives LLVM no branch probabilities, so LLVM takes every branch of the
loops as even: a path that runs once every few thousand samples (an anchor's
libm sin and cos, a fold of the revolution metrics, a fault, a full buffer) is
laid out in the hot path, and the registers live across its calls are spilled
and reloaded on every sample. :func:`likely` and :func:`unlikely` return their
argument through LLVM's ``llvm.expect.i1``, which LLVM turns into branch weights
(2000 : 1): the rare path moves out of line and pays the spills itself. They
change no value: the machine code computes the same bits, only its layout and
its register allocation follow the weights.
"""

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["likely", "unlikely"]

_I1 = ir.IntType(1)


def _expect(cond, expected: int):
    """The signature and code of ``llvm.expect.i1(cond, expected)`` (None: not a boolean)."""
    if not isinstance(cond, types.Boolean):
        return None

    def codegen(context, builder, sig, args):
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_I1, [_I1, _I1]),
                                            "llvm.expect.i1")
        return builder.call(fn, [args[0], ir.Constant(_I1, expected)])

    return types.boolean(types.boolean), codegen


@intrinsic
def likely(typingctx, cond):
    """``cond`` (a boolean), with LLVM told it is nearly always True."""
    return _expect(cond, 1)


@intrinsic
def unlikely(typingctx, cond):
    """``cond`` (a boolean), with LLVM told it is nearly always False."""
    return _expect(cond, 0)
