"""The ISO 2631-1 weighting, its metrics and the statistics of x and a over a buffered block of
a fused run's samples, out of the step loop: the second stage of a streamed ride on two
cores (task ``wkt``).

:func:`wheelvib.analysis.fused._fused_core` weights and reduces every sample right after its
step, through state arrays in memory. :class:`wheelvib.analysis.fused.FusedStream` with
``defer_weighting`` runs it without the weighting and the statistics (the step, the contact
hook, the TINY flush of x, v, a, r: unchanged) and has it write the output acceleration and
the displacement of every lane and sample into a buffer (n, 2 npad); :func:`weigh_rows` then
runs, over time, the statistics of x and a, the weighting and its metrics on that buffer, in
blocks of :data:`DEFER` samples, sixteen lanes at a time, the filter states, the block sums,
the peaks and the window sum held in local scalars across a block:

* peak |x|, sum of x^2, peak |a|, sum of a^2 (:func:`stats_block`);
* the weighting sections, one section over the block at a time, sixteen lanes together so
  that four independent recursions overlap (:func:`weigh_block`, in place in the buffer);
* a_w^2, a_w^4, peak |a_w|, the running window sum and its maximum (:func:`moments_block`).

Per lane the operations and their order are exactly those of the per-sample loop they
replace (sample after sample, the sections in order, the window's fresh sum every m samples
at the same sample, the :data:`TINY` flush of the filter states and the
:data:`FLUSH_SAMPLES` block sums at the same sample counts; the arithmetic of a lane is
:func:`section4`, :func:`moments4` and :func:`stat4`, which the fused kernel runs too:
explicit vector operations of :mod:`wheelvib.analysis.simd`, no multiply-add left to the
compiler), so every result is bit for bit the fused kernel's
(tests/analysis/test_fused_deferred.py). The lanes are independent,
so running them over time instead of sample by sample changes no value. Written first on
branch ``wk`` (deferred weighting inside the step loop: bit for bit, not faster in one
thread, docs/performance.md "Deferred weighting"); here the pass runs on the second core
(:class:`wheelvib.analysis.streaming.Background`) while the step advances the next block.

The TINY flush (:func:`flush_tiny`) is defined here once, for this pass and the fused and
batch kernels.
"""

from __future__ import annotations

import numpy as np

from wheelvib.analysis.simd import abs4, add4, fma4, load4, maximum4, mul4, store4, sub4
from wheelvib.jit import njit_contract, njit_inline

__all__ = [
    "DEFER",
    "FLUSH_SAMPLES",
    "N_LA",
    "N_WA",
    "TINY",
    "TINY_EVERY",
    "flush_tiny",
    "moments4",
    "moments4_into",
    "new_weigh_state",
    "section4",
    "stat4",
    "stat4_into",
    "weigh_rows",
]

#: Samples summed into the block accumulators before they are added to the totals.
FLUSH_SAMPLES = 1024
#: State values (x, v, a, r, filter states) below this magnitude are set to zero every
#: TINY_EVERY samples. A response that decays on a flat stretch of road would otherwise
#: sink into subnormal numbers (below 2.2e-308), whose arithmetic is ~100x slower; 1e-60
#: keeps every square and fourth power of the reductions normal (1e-240), and changes the
#: metrics by nothing representable (a change of at most 1e-60 in a state of a stable
#: linear system). Not a physical threshold: 1e-60 (SI units) is far below any resolution.
TINY = 1e-60
TINY_EVERY = 16  # a power of two dividing FLUSH_SAMPLES
#: Rows of a chunk weighted together by :func:`weigh_rows` (16 lanes: 8 kB, L1-resident).
DEFER = 64

# rows of the lane accumulators la (N_LA, npad): peak |x|, block and total sum of x^2, the
# same of the output acceleration a
L_XPK, L_XB2, L_XT2, L_APK, L_AB2, L_AT2 = 0, 1, 2, 3, 4, 5
N_LA = 6
# rows of the weighted accumulators wa (N_WA, npad): block and total sums of a_w^2 and
# a_w^4, peak |a_w|, the running window sum and its maximum
V_B2, V_B4, V_T2, V_T4, V_PK, V_WIN, V_MAX = 0, 1, 2, 3, 4, 5, 6
N_WA = 7
# entries of the pass's integer state (N_IST,): ring position, samples weighted, samples in
# the statistics of x and a, samples since the last block-sum flush (the fused kernel's)
I_POS, I_SEEN, I_STAT, I_BLOCK = 0, 1, 2, 3
N_IST = 4


# ----------------------------------------------------------------------------- scalars
@njit_inline
def _tiny1(z):  # pragma: no cover - compiled
    """z, or +0.0 where |z| < TINY, without a branch: (|z| >= TINY) z + 0.0 is z itself for
    every other z (NaN and inf included) and +0.0 (not -0.0) for the flushed ones, exactly
    the value the ``if abs(z) < TINY: z = 0.0`` it replaces gives."""
    return (abs(z) >= TINY) * z + 0.0


@njit_inline
def flush_tiny(z):  # pragma: no cover - compiled
    """z[i] = 0.0 where |z[i]| < TINY (1-D ``z``), branch-free (:func:`_tiny1`)."""
    for i in range(z.shape[0]):
        z[i] = _tiny1(z[i])


@njit_inline
def _tiny4(p):  # pragma: no cover - compiled
    return _tiny1(p[0]), _tiny1(p[1]), _tiny1(p[2]), _tiny1(p[3])


@njit_inline
def _get4(A, j, i):  # pragma: no cover - compiled
    return A[j, i], A[j, i + 1], A[j, i + 2], A[j, i + 3]


@njit_inline
def _put4(A, j, i, t):  # pragma: no cover - compiled
    A[j, i], A[j, i + 1], A[j, i + 2], A[j, i + 3] = t[0], t[1], t[2], t[3]


@njit_inline
def _add4(s, t):  # pragma: no cover - compiled
    return s[0] + t[0], s[1] + t[1], s[2] + t[2], s[3] + t[3]


# The per-lane arithmetic of the weighting and the reductions, written once for the fused
# kernel (wheelvib.analysis.fused, per sample) and this pass (over time): four lanes as one
# vector (module simd), every multiply-add an explicit fma4 and every other operation one
# that is never contracted, so the values are those of this code on any loop structure.
@njit_inline
def section4(x, p, q, b0, b1, b2, a1, a2):  # pragma: no cover - compiled
    """One second-order section, direct form II transposed (``scipy.signal.sosfilt``'s
    recursion), on four lanes: (y, new z1, new z2) of input x and state (p, q), 4-tuples:

        y = b0 x + z1,    z1' = b1 x - a1 y + z2,    z2' = b2 x - a2 y,

    as y = fma(b0, x, p), z1' = fma(-a1, y, fma(b1, x, q)), z2' = fma(-a2, y, b2 x) (the
    terms that do not wait for y first: one multiply-add after y on each state)."""
    y = fma4(b0, x, p)
    return y, fma4(-a1, y, fma4(b1, x, q)), fma4(-a2, y, mul4(b2, x))


@njit_inline
def moments4(y, b2, b4, pk, win, old):  # pragma: no cover - compiled
    """a_w^2 and a_w^4 block sums, peak |a_w| and the running window sum (with the square
    ``old`` leaving the window) after the weighted value y, four lanes; also returns y^2:
    (b2 + y^2, fma(y^2, y^2, b4), max(pk, |y|), win + (y^2 - old), y^2)."""
    sq = mul4(y, y)
    return add4(b2, sq), fma4(sq, sq, b4), maximum4(pk, abs4(y)), add4(win, sub4(sq, old)), sq


@njit_inline
def stat4(x, y, xp, x2, ap, a2):  # pragma: no cover - compiled
    """Peak |x|, sum of x^2, peak |a|, sum of a^2 after the sample (x, a) = (x, y), four
    lanes: (max(xp, |x|), fma(x, x, x2), max(ap, |y|), fma(y, y, a2))."""
    return maximum4(xp, abs4(x)), fma4(x, x, x2), maximum4(ap, abs4(y)), fma4(y, y, a2)


@njit_inline
def moments4_into(y, iu, pu, ring, wb2, wb4, wpk, wwin):  # pragma: no cover - compiled
    """:func:`moments4` of the weighted values ``y`` of lanes iu .. iu + 3 into the 1-D
    sums ``wb2``, ``wb4``, ``wpk``, ``wwin`` and ring row ``pu`` (the fused kernel's and
    the batch lanes' per-sample pass)."""
    b2, b4, pk, win, sq = moments4(
        y, load4(wb2, iu), load4(wb4, iu), load4(wpk, iu), load4(wwin, iu), load4(ring, (pu, iu))
    )
    store4(wb2, iu, b2)
    store4(wb4, iu, b4)
    store4(wpk, iu, pk)
    store4(wwin, iu, win)
    store4(ring, (pu, iu), sq)


@njit_inline
def stat4_into(x, out, xpk, xb2, apk, ab2, i):  # pragma: no cover - compiled
    """:func:`stat4` of lanes i .. i + 3 of the 1-D arrays ``x``, ``out`` into ``xpk``,
    ``xb2``, ``apk``, ``ab2`` (the fused kernel's and the batch lanes' per-sample pass)."""
    iu = np.uint64(i)
    xp, x2, ap, a2 = stat4(
        load4(x, iu), load4(out, iu), load4(xpk, iu), load4(xb2, iu), load4(apk, iu),
        load4(ab2, iu),
    )  # fmt: skip
    store4(xpk, iu, xp)
    store4(xb2, iu, x2)
    store4(apk, iu, ap)
    store4(ab2, iu, a2)


def deferral_is_exact() -> bool:
    """Whether this pass gives the fused kernel's numbers bit for bit: always, since both
    run the same explicit vector operations (:func:`section4`, :func:`moments4`,
    :func:`stat4`: no multiply-add is left to the compiler's contraction, whose choice
    depended on the code's shape and, on a target without FMA instructions, was absent).
    Kept as the one place :class:`wheelvib.analysis.fused.FusedStream` asks."""
    return True


# ----------------------------------------------------------------------------- block passes
@njit_inline
def _stats_run(xbuf, obuf, j0, j1, i, xp, x2, ap, a2):  # pragma: no cover - compiled
    """:func:`stat4` of lanes i .. i + 3 over the buffered samples j0 .. j1 - 1 (a loop
    without a branch)."""
    for j in range(j0, j1):
        xp, x2, ap, a2 = stat4(_get4(xbuf, j, i), _get4(obuf, j, i), xp, x2, ap, a2)
    return xp, x2, ap, a2


@njit_inline
def stats_block(xbuf, obuf, nb, js, jf, la):  # pragma: no cover - compiled
    """Peak |x|, sum of x^2, peak |a|, sum of a^2 of the buffered samples js .. nb - 1 (the
    earlier ones are before ``stat_from``), four lanes at a time, over time; after sample
    ``jf`` (the FLUSH_SAMPLES-th sample of the flush block, -1: none in this block) the
    block sums are added to the totals and restart at zero."""
    e1 = jf + 1  # samples 0 .. jf before the flush (none if jf = -1)
    for i in range(0, la.shape[1], 4):
        xp = _get4(la, L_XPK, i)
        x2 = _get4(la, L_XB2, i)
        ap = _get4(la, L_APK, i)
        a2 = _get4(la, L_AB2, i)
        if jf >= 0:
            xp, x2, ap, a2 = _stats_run(xbuf, obuf, min(js, e1), e1, i, xp, x2, ap, a2)
            _put4(la, L_XT2, i, _add4(_get4(la, L_XT2, i), x2))
            _put4(la, L_AT2, i, _add4(_get4(la, L_AT2, i), a2))
            x2 = (0.0, 0.0, 0.0, 0.0)
            a2 = (0.0, 0.0, 0.0, 0.0)
        xp, x2, ap, a2 = _stats_run(xbuf, obuf, max(js, e1), nb, i, xp, x2, ap, a2)
        _put4(la, L_XPK, i, xp)
        _put4(la, L_XB2, i, x2)
        _put4(la, L_APK, i, ap)
        _put4(la, L_AB2, i, a2)


@njit_inline
def _sections16(ybuf, j0, j1, i, p, q, b0, b1, b2, a1, a2):  # pragma: no cover - compiled
    """One section over samples j0 .. j1 - 1 of lanes i .. i + 15 in place (states ``p``,
    ``q``: four 4-tuples each), without a branch."""
    p0, p1, p2, p3 = p
    q0, q1, q2, q3 = q
    for j in range(j0, j1):
        y0, p0, q0 = section4(_get4(ybuf, j, i), p0, q0, b0, b1, b2, a1, a2)
        y1, p1, q1 = section4(_get4(ybuf, j, i + 4), p1, q1, b0, b1, b2, a1, a2)
        y2, p2, q2 = section4(_get4(ybuf, j, i + 8), p2, q2, b0, b1, b2, a1, a2)
        y3, p3, q3 = section4(_get4(ybuf, j, i + 12), p3, q3, b0, b1, b2, a1, a2)
        _put4(ybuf, j, i, y0)
        _put4(ybuf, j, i + 4, y1)
        _put4(ybuf, j, i + 8, y2)
        _put4(ybuf, j, i + 12, y3)
    return (p0, p1, p2, p3), (q0, q1, q2, q3)


@njit_inline
def _sections4(ybuf, j0, j1, i, p0, q0, b0, b1, b2, a1, a2):  # pragma: no cover - compiled
    """:func:`_sections16` for the four lanes i .. i + 3."""
    for j in range(j0, j1):
        y0, p0, q0 = section4(_get4(ybuf, j, i), p0, q0, b0, b1, b2, a1, a2)
        _put4(ybuf, j, i, y0)
    return p0, q0


@njit_inline
def weigh_block(ybuf, nb, cnt0, sos, z1, z2):  # pragma: no cover - compiled
    """The weighting sections (``sos`` (n_sec, 6)) over the buffered samples, in place in
    ``ybuf`` (DEFER, Lw): one section at a time over the block, sixteen lanes together
    (four independent recursions in flight), then the remaining groups of four; the states
    ``z1``, ``z2`` (n_sec, Lw) held in locals and set to zero below TINY after every sample
    whose count (``cnt0`` + j + 1) is a multiple of TINY_EVERY, as the per-sample loop did
    (the block is run in stretches ending at those samples)."""
    lw = ybuf.shape[1]
    for s in range(sos.shape[0]):
        b0, b1, b2, a1, a2 = sos[s, 0], sos[s, 1], sos[s, 2], sos[s, 4], sos[s, 5]
        i = 0
        while i + 16 <= lw:
            p = (_get4(z1, s, i), _get4(z1, s, i + 4), _get4(z1, s, i + 8), _get4(z1, s, i + 12))
            q = (_get4(z2, s, i), _get4(z2, s, i + 4), _get4(z2, s, i + 8), _get4(z2, s, i + 12))
            j = 0
            while j < nb:
                e = min(nb, j + TINY_EVERY - ((cnt0 + j) & (TINY_EVERY - 1)))
                p, q = _sections16(ybuf, j, e, i, p, q, b0, b1, b2, a1, a2)
                if ((cnt0 + e) & (TINY_EVERY - 1)) == 0:
                    p = (_tiny4(p[0]), _tiny4(p[1]), _tiny4(p[2]), _tiny4(p[3]))
                    q = (_tiny4(q[0]), _tiny4(q[1]), _tiny4(q[2]), _tiny4(q[3]))
                j = e
            for h in range(4):
                _put4(z1, s, i + 4 * h, p[h])
                _put4(z2, s, i + 4 * h, q[h])
            i += 16
        while i < lw:
            p0 = _get4(z1, s, i)
            q0 = _get4(z2, s, i)
            j = 0
            while j < nb:
                e = min(nb, j + TINY_EVERY - ((cnt0 + j) & (TINY_EVERY - 1)))
                p0, q0 = _sections4(ybuf, j, e, i, p0, q0, b0, b1, b2, a1, a2)
                if ((cnt0 + e) & (TINY_EVERY - 1)) == 0:
                    p0 = _tiny4(p0)
                    q0 = _tiny4(q0)
                j = e
            _put4(z1, s, i, p0)
            _put4(z2, s, i, q0)
            i += 4


@njit_inline
def _moments_run(ybuf, ring, j0, j1, pos, i, b2, b4, pk, win, mx, domax):  # pragma: no cover
    """:func:`moments4` of lanes i .. i + 3 over samples j0 .. j1 - 1 (ring rows pos ..,
    no wrap inside), and with ``domax`` the window maximum after each: two loops without
    a branch."""
    if domax:
        for j in range(j0, j1):
            r = pos + (j - j0)
            b2, b4, pk, win = _moments_row(ybuf, ring, j, r, i, b2, b4, pk, win)
            mx = maximum4(mx, win)
    else:
        for j in range(j0, j1):
            r = pos + (j - j0)
            b2, b4, pk, win = _moments_row(ybuf, ring, j, r, i, b2, b4, pk, win)
    return b2, b4, pk, win, mx


@njit_inline
def _moments_row(ybuf, ring, j, r, i, b2, b4, pk, win):  # pragma: no cover - compiled
    """:func:`moments4` of lanes i .. i + 3 at sample j (ring row r, overwritten with the
    new squares): the new (b2, b4, pk, win) 4-tuples."""
    b2, b4, pk, win, sq = moments4(_get4(ybuf, j, i), b2, b4, pk, win, _get4(ring, r, i))
    _put4(ring, r, i, sq)
    return b2, b4, pk, win


@njit_inline
def moments_block(ybuf, nb, jf, pos0, seen0, ring, wa):  # pragma: no cover - compiled
    """a_w^2, a_w^4 block sums, peak |a_w|, the running window sum (the squares in
    ``ring`` (m, Lw) at row ``pos``, a fresh sum of the ring every time it wraps) and, once
    ``seen`` >= m samples, its maximum, four lanes at a time over the buffered samples;
    after sample ``jf`` the block sums go to the totals. The block runs in stretches that
    end where the ring wraps, where the maximum starts and after sample ``jf``."""
    m = ring.shape[0]
    for i in range(0, wa.shape[1], 4):
        b2 = _get4(wa, V_B2, i)
        b4 = _get4(wa, V_B4, i)
        pk = _get4(wa, V_PK, i)
        win = _get4(wa, V_WIN, i)
        mx = _get4(wa, V_MAX, i)
        pos = pos0
        seen = seen0
        j = 0
        while j < nb:
            e = min(nb, j + m - pos)  # the ring wraps after sample e - 1
            if jf >= j:
                e = min(e, jf + 1)
            domax = seen + 1 >= m
            if not domax:
                e = min(e, j + m - 1 - seen)  # samples before the first whole window
            wrap = pos + (e - j) == m
            # the sample at which the ring wraps takes its maximum after the fresh sum
            ew = e - 1 if wrap else e
            b2, b4, pk, win, mx = _moments_run(
                ybuf, ring, j, ew, pos, i, b2, b4, pk, win, mx, domax
            )
            if wrap:
                b2, b4, pk, win, mx = _moments_run(
                    ybuf, ring, ew, e, pos + (ew - j), i, b2, b4, pk, win, mx, False
                )
                # a fresh sum of the window every m samples: no drift of the running update
                w0 = w1 = w2 = w3 = 0.0
                for r in range(m):
                    w0 += ring[r, i]
                    w1 += ring[r, i + 1]
                    w2 += ring[r, i + 2]
                    w3 += ring[r, i + 3]
                win = (w0, w1, w2, w3)
                if domax:
                    mx = maximum4(mx, win)
            pos += e - j
            seen += e - j
            if pos == m:
                pos = 0
            if e - 1 == jf:
                _put4(wa, V_T2, i, _add4(_get4(wa, V_T2, i), b2))
                _put4(wa, V_T4, i, _add4(_get4(wa, V_T4, i), b4))
                b2 = (0.0, 0.0, 0.0, 0.0)
                b4 = (0.0, 0.0, 0.0, 0.0)
            j = e
        _put4(wa, V_B2, i, b2)
        _put4(wa, V_B4, i, b4)
        _put4(wa, V_PK, i, pk)
        _put4(wa, V_WIN, i, win)
        _put4(wa, V_MAX, i, mx)


def weigh_rows(A, nrows, sf, sos, z1, z2, ring, la, wa, ist):  # pragma: no cover - compiled
    """Reduce rows 0 .. ``nrows`` - 1 of ``A`` (n, 2 npad: the output acceleration of
    every lane, then the displacement): peak |x|, sum of x^2, peak |a|, sum of a^2 of the
    rows from ``sf`` on (the earlier ones are before ``stat_from``), and the weighting and
    its metrics of every row.

    ``A`` is only read: each block of :data:`DEFER` rows is copied to L1-resident buffers
    first, so no line of ``A`` is written on this core (the step's core, refilling ``A``,
    would have to fetch it back). ``sos`` (n_sec >= 1, 6) the sections, ``z1``, ``z2``
    (n_sec, npad) their states, ``ring`` (m, npad) the squares of the last window, ``la``
    (:data:`N_LA`, npad) and ``wa`` (:data:`N_WA`, npad) the accumulators and ``ist``
    (:data:`N_IST`,) the counts, all updated in place."""
    m = ring.shape[0]
    npad = A.shape[1] // 2
    ob = np.empty((DEFER, npad))
    xb = np.empty((DEFER, npad))
    j0 = 0
    while j0 < nrows:
        nb = min(DEFER, nrows - j0)
        for j in range(nb):
            for i in range(npad):
                ob[j, i] = A[j0 + j, i]
                xb[j, i] = A[j0 + j, npad + i]
        cnt0 = ist[I_BLOCK]
        jf = FLUSH_SAMPLES - 1 - cnt0  # the row after which the block sums are flushed
        if jf >= nb:
            jf = -1
        js = min(max(sf - j0, 0), nb)
        stats_block(xb, ob, nb, js, jf, la)
        ist[I_STAT] += nb - js
        weigh_block(ob, nb, cnt0, sos, z1, z2)
        moments_block(ob, nb, jf, ist[I_POS], ist[I_SEEN], ring, wa)
        ist[I_POS] = (ist[I_POS] + nb) % m
        ist[I_SEEN] += nb
        cnt = cnt0 + nb
        if cnt >= FLUSH_SAMPLES:
            cnt -= FLUSH_SAMPLES
        ist[I_BLOCK] = cnt
        j0 += nb


weigh_rows = njit_contract(weigh_rows)


def new_weigh_state(npad: int, n_sections: int, window: int, block: int = 0):
    """Zeroed (z1, z2, ring, la, wa, ist) of :func:`weigh_rows` (``block``: the samples
    since the last block-sum flush, the fused kernel's ``ist[I_BLOCK]`` at the start)."""
    z1 = np.zeros((n_sections, npad))
    z2 = np.zeros((n_sections, npad))
    ring = np.zeros((window, npad))
    la = np.zeros((N_LA, npad))
    wa = np.zeros((N_WA, npad))
    wa[V_MAX] = -np.inf
    ist = np.zeros(N_IST, dtype=np.int64)
    ist[I_BLOCK] = block
    return z1, z2, ring, la, wa, ist
