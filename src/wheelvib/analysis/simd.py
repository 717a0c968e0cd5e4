"""Four-lane vector arithmetic for the compiled loops: loads, stores and lane-wise operations
on 4-tuples of float64, emitted as LLVM vector instructions.

Why
---
The per-sample reductions of the fused kernel (the ISO 2631-1 weighting sections, a_w^2,
a_w^4, peak |a_w|, the running window; the peaks and sums of squares of x and a) were
written lane by lane, four lanes at a time, for numba's SLP vectoriser to pack, and which
multiply-adds the "contract" flag fused was LLVM's choice, which depended on the shape of
the code around them, lane by lane (docs/performance.md, "Deferred weighting": one lane of
four left unfused in a block loop). Here every operation is one LLVM vector instruction on
``<4 x double>``:

* the values a kernel computes are fixed by the code, not by the vectoriser: a
  multiply-add is :func:`fma4` (``llvm.fma.v4f64``, one rounding, on any target), a product
  :func:`mul4` and a sum :func:`add4` (``fmul``, ``fadd`` without fast-math flags: never
  contracted), so two kernels that use the same helpers agree bit for bit whatever their
  loop structure (the fused kernel and the deferred pass of
  :mod:`wheelvib.analysis.weigh_pass`);
* the weighting of one sample (16 lanes, four sections) takes 31 ns instead of 50 on the
  2-core AMD Zen 3 VM (docs/performance.md, "Vector weighting (`vw`)"): mostly because a
  call now takes sixteen lanes, reading each section's coefficients once for four
  independent recursions, and because the terms of a state that do not wait for y are
  added first.

A 4-tuple (``UniTuple(float64, 4)``) is the value type: each helper builds the vector from
the tuple's elements and returns its lanes as a tuple; LLVM folds these element moves, so
a chain of helpers stays in vector registers. :func:`load4` and :func:`store4` read and
write four adjacent elements of a C-contiguous array at ``[i]`` or ``[j, i]``
(``i`` .. ``i + 3`` in bounds: the caller's loop guarantees it; no bounds check, even
with ``NUMBA_BOUNDSCHECK``, and no wraparound of negative indices: pass non-negative
integers). Anything but a C-contiguous float64 array, integer indices and 4-tuples of
float64 (or scalars, broadcast) is refused when the kernel is compiled (``TypingError``).

A target without FMA instructions (x86 before Haswell / Piledriver, or
``NUMBA_CPU_NAME=generic``) computes ``llvm.fma`` by a call to libm's ``fma`` per lane:
the same numbers, about 3x the fused kernel's time (0.71 against 0.13-0.15 us/step, the
review of `vw`).

Without numba, the same functions work on Python tuples with Python floats (an fma then
rounds twice, in every caller alike).
"""

from __future__ import annotations

from wheelvib.jit import NUMBA_AVAILABLE

__all__ = [
    "abs4",
    "add4",
    "fma4",
    "load4",
    "maximum4",
    "mul4",
    "store4",
    "sub4",
]

if NUMBA_AVAILABLE:  # pragma: no cover - compiled; exercised through the kernels' tests
    from llvmlite import ir
    from numba.core import cgutils, types
    from numba.core.errors import TypingError
    from numba.extending import intrinsic

    _D = ir.DoubleType()
    _V4 = ir.VectorType(_D, 4)
    _T4 = types.UniTuple(types.float64, 4)
    _I32 = ir.IntType(32)

    def _vector(builder, ty, value):
        """The <4 x double> of a 4-tuple, or a scalar broadcast to four lanes."""
        v = ir.Constant(_V4, ir.Undefined)
        for k in range(4):
            lane = builder.extract_value(value, k) if isinstance(ty, types.UniTuple) else value
            v = builder.insert_element(v, lane, ir.Constant(_I32, k))
        return v

    def _tuple(context, builder, vec):
        lanes = [builder.extract_element(vec, ir.Constant(_I32, k)) for k in range(4)]
        return context.make_tuple(builder, _T4, lanes)

    def _pointer(context, builder, aryty, ary, indices):
        a = context.make_array(aryty)(context, builder, ary)
        p = cgutils.get_item_pointer2(
            context, builder, a.data, cgutils.unpack_tuple(builder, a.shape),
            cgutils.unpack_tuple(builder, a.strides), aryty.layout, indices,
            wraparound=False, boundscheck=False,
        )  # fmt: skip
        return builder.bitcast(p, _V4.as_pointer())

    def _check_index(idx):
        """The number of indices of ``idx`` (an integer, or a tuple of integers)."""
        parts = tuple(idx) if isinstance(idx, types.BaseTuple) else (idx,)
        if not all(isinstance(t, types.Integer) for t in parts):
            raise TypingError(f"simd: indices are integers, not {idx}")
        return len(parts)

    def _check_array(ary, nidx):
        if not (isinstance(ary, types.Array) and ary.dtype == types.float64):
            raise TypingError(f"simd: a float64 array is needed, not {ary}")
        if ary.ndim != nidx or ary.layout != "C":
            raise TypingError(f"simd: a C-contiguous {nidx}-D array is needed, not {ary}")

    @intrinsic
    def _load(typingctx, ary, idx):
        nidx = _check_index(idx)
        _check_array(ary, nidx)

        def codegen(context, builder, signature, args):
            inds = cgutils.unpack_tuple(builder, args[1]) if nidx > 1 else [args[1]]
            inds = [context.cast(builder, v, t, types.intp)
                    for v, t in zip(inds, idx if nidx > 1 else (idx,), strict=True)]  # fmt: skip
            p = _pointer(context, builder, ary, args[0], inds)
            return _tuple(context, builder, builder.load(p, align=8))

        return _T4(ary, idx), codegen

    @intrinsic
    def _store(typingctx, ary, idx, value):
        nidx = _check_index(idx)
        _check_array(ary, nidx)
        if value != _T4:
            raise TypingError(f"simd: the value stored is a 4-tuple of float64, not {value}")

        def codegen(context, builder, signature, args):
            inds = cgutils.unpack_tuple(builder, args[1]) if nidx > 1 else [args[1]]
            inds = [context.cast(builder, v, t, types.intp)
                    for v, t in zip(inds, idx if nidx > 1 else (idx,), strict=True)]  # fmt: skip
            p = _pointer(context, builder, ary, args[0], inds)
            builder.store(_vector(builder, value, args[2]), p, align=8)
            return context.get_dummy_value()

        return types.void(ary, idx, value), codegen

    def _lanes(typ):
        if typ == _T4 or isinstance(typ, (types.Float, types.Integer)):
            return True
        raise TypingError(f"simd: operands are 4-tuples of float64 or scalars, not {typ}")

    #: numba's fast-math pass gives every float instruction *without* flags the kernel's
    #: flags ("contract": the product and the sum could then be fused by LLVM); "arcp"
    #: (reciprocals may replace a division) means nothing to a sum or a product, and being a
    #: flag it keeps numba's pass from adding "contract" (tests/analysis/test_simd.py)
    _NO_CONTRACT = ("arcp",)

    def _declare(builder, name, nargs):
        fnty = ir.FunctionType(_V4, [_V4] * nargs)
        return cgutils.get_or_insert_function(builder.module, fnty, name)

    def _operands(context, builder, signature, args):
        out = []
        for ty, v in zip(signature.args, args, strict=True):
            if not isinstance(ty, types.UniTuple):
                v = context.cast(builder, v, ty, types.float64)
            out.append(_vector(builder, ty, v))
        return out

    @intrinsic
    def _fma(typingctx, a, b, c):
        for t in (a, b, c):
            _lanes(t)

        def codegen(context, builder, signature, args):
            fn = _declare(builder, "llvm.fma.v4f64", 3)
            ops = _operands(context, builder, signature, args)
            return _tuple(context, builder, builder.call(fn, ops))

        return _T4(a, b, c), codegen

    def _binary(op):
        @intrinsic
        def _op(typingctx, a, b):
            _lanes(a)
            _lanes(b)

            def codegen(context, builder, signature, args):
                x, y = _operands(context, builder, signature, args)
                return _tuple(context, builder, getattr(builder, op)(x, y, flags=_NO_CONTRACT))

            return _T4(a, b), codegen

        return _op

    _mul = _binary("fmul")
    _add = _binary("fadd")
    _sub = _binary("fsub")

    @intrinsic
    def _maximum(typingctx, a, b):
        _lanes(a)
        _lanes(b)

        def codegen(context, builder, signature, args):
            x, y = _operands(context, builder, signature, args)
            nan = builder.fcmp_unordered("uno", x, y)
            keep = builder.fcmp_ordered(">=", x, y)
            m = builder.select(keep, x, y)
            either = builder.fadd(x, y, flags=_NO_CONTRACT)  # NaN where one is NaN
            return _tuple(context, builder, builder.select(nan, either, m))

        return _T4(a, b), codegen

    @intrinsic
    def _abs(typingctx, a):
        _lanes(a)

        def codegen(context, builder, signature, args):
            fn = _declare(builder, "llvm.fabs.v4f64", 1)
            ops = _operands(context, builder, signature, args)
            return _tuple(context, builder, builder.call(fn, ops))

        return _T4(a), codegen

    from wheelvib.jit import njit_inline

    @njit_inline
    def load4(ary, idx):
        """(a[idx], a[idx + 1], a[idx + 2], a[idx + 3]) along the last axis; ``idx`` is i
        (1-D) or (j, i) (2-D). One vector load."""
        return _load(ary, idx)

    @njit_inline
    def store4(ary, idx, value):
        """Write the 4-tuple ``value`` at ``idx`` (as :func:`load4`). One vector store."""
        _store(ary, idx, value)

    @njit_inline
    def fma4(a, b, c):
        """a b + c lane by lane, rounded once (``llvm.fma.v4f64``); a scalar is broadcast."""
        return _fma(a, b, c)

    @njit_inline
    def mul4(a, b):
        """a b lane by lane (never contracted into a multiply-add)."""
        return _mul(a, b)

    @njit_inline
    def add4(a, b):
        """a + b lane by lane (never contracted)."""
        return _add(a, b)

    @njit_inline
    def sub4(a, b):
        """a - b lane by lane (never contracted)."""
        return _sub(a, b)

    @njit_inline
    def maximum4(a, b):
        """``np.maximum(a, b)`` lane by lane: the larger, NaN if either is NaN (a select, no
        branch)."""
        return _maximum(a, b)

    @njit_inline
    def abs4(a):
        """|a| lane by lane."""
        return _abs(a)

else:

    def _t(a):
        return a if isinstance(a, tuple) else (a, a, a, a)

    def load4(ary, idx):
        """(a[idx], ..., a[idx + 3]) along the last axis (``idx``: i or (j, i))."""
        if isinstance(idx, tuple):
            j, i = idx
            return tuple(float(ary[j, i + k]) for k in range(4))
        return tuple(float(ary[idx + k]) for k in range(4))

    def store4(ary, idx, value):
        """Write the 4-tuple ``value`` at ``idx``."""
        for k in range(4):
            if isinstance(idx, tuple):
                ary[idx[0], idx[1] + k] = value[k]
            else:
                ary[idx + k] = value[k]

    def fma4(a, b, c):
        """a b + c lane by lane (rounded twice without numba)."""
        return tuple(x * y + z for x, y, z in zip(_t(a), _t(b), _t(c), strict=True))

    def mul4(a, b):
        """a b lane by lane."""
        return tuple(x * y for x, y in zip(_t(a), _t(b), strict=True))

    def add4(a, b):
        """a + b lane by lane."""
        return tuple(x + y for x, y in zip(_t(a), _t(b), strict=True))

    def sub4(a, b):
        """a - b lane by lane."""
        return tuple(x - y for x, y in zip(_t(a), _t(b), strict=True))

    def maximum4(a, b):
        """np.maximum lane by lane (NaN if either is NaN)."""
        return tuple(x + y if (x != x or y != y) else (x if x >= y else y)
                     for x, y in zip(_t(a), _t(b), strict=True))  # fmt: skip

    def abs4(a):
        """|a| lane by lane."""
        return tuple(abs(x) for x in _t(a))
