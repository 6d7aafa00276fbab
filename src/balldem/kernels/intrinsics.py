"""LLVM operations that numba has no spelling for, written as numba intrinsics (each one
instruction), for the kernels whose rounding or vectorisation depends on them."""

from llvmlite import ir
from numba import types
from numba.core.extending import intrinsic


@intrinsic
def fused_multiply_add(typingctx, a, b, c):
    """a·b + c rounded once (LLVM's ``llvm.fma``), whatever the caller's fast-math flags: the
    expressions of :mod:`balldem.kernels.cell2d` must round the same in every function that
    inlines them, and a plain a * b + c is fused or not as the compiler decides, function by
    function."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        f64 = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [f64], ir.FunctionType(f64, [f64, f64, f64]))
        return builder.call(fn, [context.cast(builder, v, t, types.float64) for v, t in zip(args, signature.args)])

    return sig, codegen


@intrinsic
def ordered_bits(typingctx, x):
    """The bits of a float64 as an int64 (a bit cast).  For non-negative numbers they are
    ordered as the numbers are (IEEE 754's layout), so the largest of many squares can be
    taken as an integer maximum, which the compiler vectorises (a float maximum it does not,
    without the no-NaN assumption the kernels must not make)."""
    sig = types.int64(types.float64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(context.cast(builder, args[0], signature.args[0], types.float64), ir.IntType(64))

    return sig, codegen


@intrinsic
def float_of_bits(typingctx, b):
    """The inverse of :func:`ordered_bits`."""
    sig = types.float64(types.int64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(context.cast(builder, args[0], signature.args[0], types.int64), ir.DoubleType())

    return sig, codegen
