"""Four-lane vector arithmetic for the compiled kernels, rounded lane by lane as scalar code.

numba runs LLVM without its straight-line (SLP) vectorizer, so four rows of a
matrix-vector product written out as scalar sums stay scalar: per row and term a
load, a product and a sum. These intrinsics give a kernel LLVM's ``<4 x double>``
directly: :func:`load4` reads four consecutive numbers of a C-contiguous array
(``off`` counts elements from its first, whatever its shape),
:func:`mul4` and :func:`mul_add4` multiply them by a scalar (and add), :func:`add4`
adds two vectors, :func:`store4` writes four consecutive numbers. A vector is a
``UniTuple(float64, 4)`` between two calls (LLVM folds the conversions away).

Each lane is the IEEE product and sum of that lane, in the order the calls are
written: the same bits as the scalar expression with the same parentheses
(no fast-math, no contraction into FMA).

The two-lane forms work on pairs (``UniTuple(float64, 2)``, LLVM's ``<2 x double>``):
:func:`load2` reads two consecutive numbers, :func:`mul2`, :func:`add2` and :func:`sub2`
multiply, add and subtract two pairs lane by lane, :func:`swap2` exchanges the lanes. A
pair carried from one iteration of a loop to the next stays in one register.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core.errors import TypingError
from numba.extending import intrinsic

__all__ = ["load4", "mul4", "mul_add4", "add4", "store4", "load2", "mul2", "add2", "sub2",
           "swap2"]

_VEC = ir.VectorType(ir.DoubleType(), 4)
_VEC2 = ir.VectorType(ir.DoubleType(), 2)
_I32 = ir.IntType(32)
_VEC4 = types.UniTuple(types.float64, 4)
_PAIR = types.UniTuple(types.float64, 2)


def _to_vector(builder, tup, n=4):
    vec = ir.Constant(_VEC if n == 4 else _VEC2, ir.Undefined)
    for i in range(n):
        vec = builder.insert_element(vec, builder.extract_value(tup, i), ir.Constant(_I32, i))
    return vec


def _to_tuple(context, builder, vec, n=4):
    tup = context.get_constant_undef(_VEC4 if n == 4 else _PAIR)
    for i in range(n):
        tup = builder.insert_value(tup, builder.extract_element(vec, ir.Constant(_I32, i)), i)
    return tup


def _splat(builder, s):
    one = builder.insert_element(ir.Constant(_VEC, ir.Undefined), s, ir.Constant(_I32, 0))
    return builder.shuffle_vector(one, ir.Constant(_VEC, ir.Undefined),
                                  ir.Constant(ir.VectorType(_I32, 4), [0, 0, 0, 0]))


def _pointer(context, builder, arrtype, arr, off, vec=_VEC):
    ary = context.make_array(arrtype)(context, builder, arr)
    ptr = builder.gep(ary.data, [off], inbounds=True)
    return builder.bitcast(ptr, vec.as_pointer())


_LANES = {2: (_PAIR, "a pair (UniTuple(float64, 2))"), 4: (_VEC4, "a UniTuple(float64, 4)")}


def _check_lanes(n, *args):
    """The tuple type of ``n`` (2 or 4) float64; a TypingError for an argument of another."""
    tup, name = _LANES[n]
    for a in args:
        if a != tup:
            raise TypingError(f"{name} is needed, got {a}")
    return tup


def _lanewise(a, b, op, n=2):
    """The signature and code of the builder's ``op`` (``fmul``, ...) lane by lane on two
    tuples of ``n`` (2 or 4) float64."""
    tup = _check_lanes(n, a, b)

    def codegen(context, builder, sig, args):
        r = getattr(builder, op)(_to_vector(builder, args[0], n), _to_vector(builder, args[1], n))
        return _to_tuple(context, builder, r, n)

    return tup(tup, tup), codegen


def _check_array(arr):
    if not (isinstance(arr, types.Array) and arr.dtype == types.float64 and arr.layout == "C"):
        raise TypingError(f"a C-contiguous float64 array is needed, got {arr}")


@intrinsic
def load4(typingctx, arr, off):
    """``(arr[off], arr[off + 1], arr[off + 2], arr[off + 3])`` in one vector load (no bounds
    check: the caller's offsets are in range)."""
    _check_array(arr)

    def codegen(context, builder, sig, args):
        vptr = _pointer(context, builder, sig.args[0], args[0], args[1])
        return _to_tuple(context, builder, builder.load(vptr, align=8))

    return _VEC4(arr, types.intp), codegen


@intrinsic
def mul4(typingctx, arr, off, s):
    """``arr[off + i] * s`` for i = 0..3."""
    _check_array(arr)

    def codegen(context, builder, sig, args):
        a = builder.load(_pointer(context, builder, sig.args[0], args[0], args[1]), align=8)
        return _to_tuple(context, builder, builder.fmul(a, _splat(builder, args[2])))

    return _VEC4(arr, types.intp, types.float64), codegen


@intrinsic
def mul_add4(typingctx, acc, arr, off, s):
    """``acc[i] + arr[off + i] * s`` for i = 0..3 (the product rounded, then the sum)."""
    _check_array(arr)

    def codegen(context, builder, sig, args):
        a = builder.load(_pointer(context, builder, sig.args[1], args[1], args[2]), align=8)
        r = builder.fadd(_to_vector(builder, args[0]), builder.fmul(a, _splat(builder, args[3])))
        return _to_tuple(context, builder, r)

    return _VEC4(_VEC4, arr, types.intp, types.float64), codegen


@intrinsic
def add4(typingctx, a, b):
    """``a[i] + b[i]`` for i = 0..3."""
    return _lanewise(a, b, "fadd", 4)


@intrinsic
def store4(typingctx, arr, off, vec):
    """``arr[off + i] = vec[i]`` for i = 0..3 in one vector store."""
    _check_array(arr)

    def codegen(context, builder, sig, args):
        vptr = _pointer(context, builder, sig.args[0], args[0], args[1])
        builder.store(_to_vector(builder, args[2]), vptr, align=8)
        return context.get_dummy_value()

    return types.none(arr, types.intp, _VEC4), codegen




@intrinsic
def load2(typingctx, arr, off):
    """``(arr[off], arr[off + 1])`` in one vector load (no bounds check)."""
    _check_array(arr)

    def codegen(context, builder, sig, args):
        ptr = _pointer(context, builder, sig.args[0], args[0], args[1], _VEC2)
        return _to_tuple(context, builder, builder.load(ptr, align=8), 2)

    return _PAIR(arr, types.intp), codegen


@intrinsic
def mul2(typingctx, a, b):
    """``(a[0] * b[0], a[1] * b[1])``."""
    return _lanewise(a, b, "fmul")


@intrinsic
def add2(typingctx, a, b):
    """``(a[0] + b[0], a[1] + b[1])``."""
    return _lanewise(a, b, "fadd")


@intrinsic
def sub2(typingctx, a, b):
    """``(a[0] - b[0], a[1] - b[1])``."""
    return _lanewise(a, b, "fsub")


@intrinsic
def swap2(typingctx, a):
    """``(a[1], a[0])``."""
    _check_lanes(2, a)

    def codegen(context, builder, sig, args):
        v = _to_vector(builder, args[0], 2)
        r = builder.shuffle_vector(v, ir.Constant(_VEC2, ir.Undefined),
                                   ir.Constant(ir.VectorType(_I32, 2), [1, 0]))
        return _to_tuple(context, builder, r, 2)

    return _PAIR(_PAIR), codegen
