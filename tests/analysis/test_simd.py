"""The four-lane vector helpers (wheelvib.analysis.simd) inside a compiled loop: what each
operation rounds, that nothing is contracted, NaN in the maximum, and the loads and stores.

References: IEEE 754 (a fused multiply-add rounds once); ``np.maximum`` (NaN propagates).
The probe values: a = 1 + 2^-30, b = -(1 + 2^-29) give a a + b = 2^-60 exactly, which a
product rounded before the sum loses (a a rounds to 1 + 2^-29, and the sum is 0).
"""

from __future__ import annotations

import numpy as np
import pytest

from wheelvib.analysis import simd
from wheelvib.jit import NUMBA_AVAILABLE

pytestmark = pytest.mark.skipif(not NUMBA_AVAILABLE, reason="the helpers compile with numba")


def njit_contract(func):
    """The kernels' flags (wheelvib.jit.njit_contract), without the on-disk cache: a cached
    test kernel would not be recompiled when module simd changes."""
    import numba

    return numba.njit(cache=False, fastmath={"contract"}, nogil=True, error_model="numpy")(func)


A = 1.0 + 2.0**-30
B = -(1.0 + 2.0**-29)


@njit_contract
def _fused_and_not(a, b, out):  # pragma: no cover - compiled
    x = simd.load4(a, 0)
    y = simd.load4(b, 0)
    simd.store4(out, (0, 0), simd.fma4(x, x, y))  # one rounding
    # a product and a sum under the kernels' "contract" flag: never fused by the compiler
    simd.store4(out, (1, 0), simd.add4(simd.mul4(x, x), y))
    simd.store4(out, (2, 0), simd.sub4(simd.mul4(x, x), simd.mul4(-1.0, y)))
    simd.store4(out, (3, 0), simd.fma4(2.0, x, y))  # a scalar broadcast to the lanes


def test_fma_rounds_once_and_products_are_never_contracted():
    a = np.full(4, A)
    b = np.full(4, B)
    out = np.zeros((4, 4))
    _fused_and_not(a, b, out)
    np.testing.assert_array_equal(out[0], 2.0**-60)
    np.testing.assert_array_equal(out[1], 0.0)
    np.testing.assert_array_equal(out[2], 0.0)
    np.testing.assert_array_equal(out[3], 2.0 * A + B)


@njit_contract
def _maxabs(a, b, out):  # pragma: no cover - compiled
    simd.store4(out, 0, simd.maximum4(simd.load4(a, 0), simd.abs4(simd.load4(b, 0))))
    simd.store4(out, 4, simd.maximum4(simd.load4(a, 4), simd.load4(b, 4)))


def test_maximum_and_abs_are_numpy_s():
    a = np.array([1.0, -2.0, np.nan, 0.5, 3.0, np.nan, -np.inf, 1.5])
    b = np.array([-3.0, 1.0, 1.0, np.nan, 2.0, 1.0, -1.0, 2.5])
    out = np.zeros(8)
    _maxabs(a, b, out)
    np.testing.assert_array_equal(out[:4], np.maximum(a[:4], np.abs(b[:4])))
    np.testing.assert_array_equal(out[4:], np.maximum(a[4:], b[4:]))


def test_maximum_of_equal_operands_is_the_first():
    # -0.0 and +0.0 compare equal: the first operand is kept (numba's np.maximum does the
    # same; numpy's own may return the other zero). The kernels never compare signed zeros
    # that matter (peaks of |y|, sums of squares).
    a = np.array([0.0, 0.0, 0.0, 0.0, -0.0, -0.0, -0.0, -0.0])
    b = -a
    out = np.zeros(8)
    _maxabs(a, b, out)  # lanes 4..7: maximum(a, b) = a = -0.0
    assert np.all(np.signbit(out[4:])) and not np.any(np.signbit(out[:4]))


@njit_contract
def _copy_rows(src, dst):  # pragma: no cover - compiled
    for j in range(src.shape[0]):
        for i4 in range(src.shape[1] // 4):
            iu = np.uint64(4 * i4)
            simd.store4(dst, (np.uint64(j), iu), simd.load4(src, (j, iu)))


def test_loads_and_stores_address_rows_and_lanes():
    src = np.arange(3 * 12, dtype=float).reshape(3, 12)
    dst = np.zeros_like(src)
    _copy_rows(src, dst)
    np.testing.assert_array_equal(dst, src)


@njit_contract
def _shifted(a, out):  # pragma: no cover - compiled
    simd.store4(out, 0, simd.load4(a, 1))  # an unaligned address


def test_loads_at_any_offset():
    a = np.arange(8.0)
    out = np.zeros(4)
    _shifted(a, out)
    np.testing.assert_array_equal(out, a[1:5])


@njit_contract
def _float_index(a):  # pragma: no cover - compiled
    return simd.load4(a, 1.5)


@njit_contract
def _store_three(a):  # pragma: no cover - compiled
    simd.store4(a, 0, (1.0, 2.0, 3.0))


@njit_contract
def _fma_of_floats32(a):  # pragma: no cover - compiled
    t = (np.float32(1.0), np.float32(2.0), np.float32(3.0), np.float32(4.0))
    return simd.fma4(t, t, simd.load4(a, 0))


def test_arrays_that_are_not_contiguous_float64_are_refused():
    from numba.core.errors import TypingError

    with pytest.raises(TypingError, match="C-contiguous"):
        _copy_rows(np.zeros((3, 24))[:, ::2], np.zeros((3, 12)))
    with pytest.raises(TypingError, match="float64"):
        _copy_rows(np.zeros((3, 12), dtype=np.float32), np.zeros((3, 12)))
    with pytest.raises(TypingError, match="indices are integers"):
        _float_index(np.zeros(8))
    with pytest.raises(TypingError, match="4-tuple of float64"):
        _store_three(np.zeros(8))
    with pytest.raises(TypingError, match="4-tuples of float64"):
        _fma_of_floats32(np.zeros(8))
