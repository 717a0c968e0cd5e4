"""Newmark step, ISO 2631-1 weighting and metric reductions fused in one compiled loop.

The streaming path of :mod:`wheelvib.analysis.streaming` writes each chunk's displacement,
velocity and acceleration of every body into arrays, then weights the accelerations with
``scipy.signal.sosfilt`` (:class:`wheelvib.comfort.weighting.WeightingFilter`) and reduces
them with numpy (:class:`wheelvib.comfort.metrics.StreamingMetrics`,
:class:`~wheelvib.analysis.streaming.PeakRmsConsumer`). Here the same arithmetic runs per
step inside the compiled loop (:func:`_fused_chunk`), on a few small state arrays; nothing
is written per step but one row of the running-r.m.s. ring buffer.

Per sample k of a chunk the loop does, for every body (the lanes of one vector):

1. the Newmark/HHT step of :mod:`wheelvib.analysis.step` (acceleration form, seed paper
   eqs. 17 and 20): the predictor (x~, v~), the linear solve for the new acceleration
   ``an``, the corrector (x, v, a, and r for HHT) -- the same helpers as the linear loop of
   :mod:`wheelvib.analysis.fast` and the contact loop, so the histories are the same;
2. peak |x|, sum of x^2, peak |a|, sum of a^2 from the sample ``stat_from`` on (the keys of
   :meth:`wheelvib.analysis.transient.TimeResponse.summary`), a being the acceleration the
   kernel writes out (r for HHT);
3. the frequency weighting: the second-order sections of
   :func:`wheelvib.comfort.weighting.weighting_sos` in direct form II transposed, operation
   for operation as ``scipy.signal.sosfilt`` runs them (state carried between chunks);
4. on the weighted value a_w(t): the sum of a_w^2 (a_w, ISO 2631-1:1997 clause 6.1 eq. 1),
   the sum of a_w^4 (VDV, clause 6.3.2 eq. 5), peak |a_w| (crest factor, clause 6.2.1) and
   the running r.m.s. of clause 6.3.1 eq. (2) with linear integration over
   m = round(tau fs) samples, as :func:`wheelvib.comfort.metrics.running_rms` defines it, and
   its maximum over every window lying wholly inside the record (MTVV, eq. 4).

Exactness (the reference is the unfused path, tested to 1e-10 relative):

* The window sum is updated as S += a_k^2 - a_{k-m}^2 with the squares kept in a ring buffer
  of m rows, and recomputed from the ring (a fresh sum of its m values) every time the ring
  wraps, i.e. every m samples: the rounding of the running update cannot drift over a long
  record (1e8 samples), its error stays below about 2 m eps of the largest window sum.
* Sums of squares and fourth powers go into block accumulators that are added to the totals
  every :data:`FLUSH_SAMPLES` samples, so their rounding error grows with
  FLUSH_SAMPLES + N / FLUSH_SAMPLES instead of N (sequential summation of 1e8 terms could
  lose 1e-8 relative in the worst case).
* Maxima are exact. The step is that of :mod:`fast` (the same helpers).
* State values below :data:`TINY` (1e-60) are set to zero every :data:`TINY_EVERY` samples,
  so that a response decaying on a long flat stretch (after a bump) never computes with
  subnormal numbers (about 100x slower per operation); the metrics do not change.

Contact hook. The step of sample k is :mod:`wheelvib.analysis.step`'s predict -> solve ->
correct -> finish. With contact elements (:class:`FusedStream` ``contact=``, e.g.
:meth:`wheelvib.analysis.contact.ContactStream.fused`, which
:func:`wheelvib.analysis.contact.simulate_contact_stream` uses whenever its consumers allow
the fused path) the unilateral-contact and cushion-bottoming correction
(:func:`wheelvib.analysis.contact_law.contact_step`, which evaluates the law at the
corrected x, v and the input sample and says whether a correction acts or ends; then
:func:`~wheelvib.analysis.contact_law.contact_settle` modifies x, v and the new acceleration
``an`` in place) runs between the corrector and the finish, exactly as in
:func:`wheelvib.analysis.contact._contact_loop`. The contact statistics of each sample are
kept (:func:`~wheelvib.analysis.contact_law.record_defer`: stores only) and added to the
statistics every :data:`~wheelvib.analysis.contact_law.DEFER_SAMPLES` samples and at the end
of the chunk (:func:`~wheelvib.analysis.contact_law.record_flush`, in sample order: the same
statistics bit for bit as accumulating them every sample, which cost 0.09 us a step).
While no contact force acts the correction leaves the step unchanged. The kernel can also
write the acceleration of every sample (``Aout``), which the streamed spectra of a ride
(:class:`wheelvib.analysis.streaming.WelchConsumer`) take, so a ride with spectra stays in
the fused kernel too.

Weighting on the second core. With ``defer_weighting`` (:class:`FusedStream`; a streamed
ride without spectra on two cores) the kernel runs without sections and statistics and
writes ``out`` and x of every lane into a buffer (``Aout`` of 2 npad columns);
:func:`wheelvib.analysis.weigh_pass.weigh_rows` then runs steps 2 to 4 over the buffer in
another thread while the kernel steps the next piece, the same operations in the same order
per lane (bit for bit; docs/performance.md, "Weighting on the second core (`wkt`)").
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from wheelvib.analysis.contact_law import (
    DEFER_SAMPLES,
    contact_settle,
    contact_step,
    element_values,
    record_defer,
    record_flush,
    record_statistics,
)
from wheelvib.analysis.fast import (
    NUMBA_AVAILABLE,
    NewmarkKernel,
    base_kernel,
    check_state,
)
from wheelvib.analysis.modal import as_system
from wheelvib.analysis.newmark import NewmarkScheme, get_scheme
from wheelvib.analysis.simd import load4, maximum4, store4
from wheelvib.analysis.step import STEP_ALPHA, correct, finish, predict, solve
from wheelvib.analysis.timestep import check_time_step
from wheelvib.analysis.weigh_pass import (
    FLUSH_SAMPLES,
    L_AB2,
    L_APK,
    L_AT2,
    L_XB2,
    L_XPK,
    L_XT2,
    TINY,
    TINY_EVERY,
    V_B2,
    V_B4,
    V_MAX,
    V_PK,
    V_T2,
    V_T4,
    V_WIN,
    deferral_is_exact,
    flush_tiny,
    moments4_into,
    new_weigh_state,
    section4,
    stat4_into,
    weigh_rows,
)
from wheelvib.comfort.weighting import min_record_rate_hz, min_sample_rate_hz, weighting_sos
from wheelvib.errors import InputDataError, ParameterError
from wheelvib.excitation.base import WheelInputs
from wheelvib.jit import njit_contract, njit_inline, warn_fallback
from wheelvib.model.assembly import SystemMatrices
from wheelvib.model.topology import Model

__all__ = [
    "FLUSH_SAMPLES",
    "TINY",
    "FusedAccumulators",
    "FusedStream",
    "FusedSummary",
    "accumulators_from_state",
    "check_chunk",
    "finalize",
    "fused_summary",
    "new_metric_state",
    "weighting_sections",
    "window_samples",
]

# rows of the float accumulator array (n_acc, npad)
W_SUM2, W_SUM4, W_PEAK, W_WIN, W_WINMAX = 0, 1, 2, 3, 4
X_PEAK, X_SUM2, A_PEAK, A_SUM2 = 5, 6, 7, 8
B_W_SUM2, B_W_SUM4, B_X_SUM2, B_A_SUM2 = 9, 10, 11, 12
N_ACC = 13
# entries of the integer state (n_ist,)
I_POS, I_SEEN, I_STAT, I_BLOCK = 0, 1, 2, 3
N_IST = 4
#: A deferred run checks every FALLBACK_AFTER + 1 pieces whether the weighting thread ran
#: beside the step over them (:meth:`FusedStream._behind`); if not (its core taken by
#: other jobs), the rest of the run goes back to the fused kernel (docs/performance.md,
#: "Weighting on the second core (`wkt`)").
FALLBACK_AFTER = 3
#: The least share of the weighting thread's CPU time that must overlap the step's for the
#: run to stay deferred: a deferred run costs about 1.2-1.5x the fused kernel's CPU (the
#: buffers written and read on the other core), so it is faster only when nearly all of
#: the pass runs beside the step.
OVERLAP_MIN = 0.85
#: Samples the step advances before its buffered accelerations and displacements are handed
#: to the deferred pass (:class:`FusedStream` ``defer_weighting``): 4096 x 2 x 16 lanes,
#: 1 MiB a buffer (docs/performance.md, "Weighting on the second core").
PIPE_SAMPLES = 4096


# ----------------------------------------------------------------------------- kernels
# The per-sample reductions, sixteen lanes a call as four vectors of four (npad is a
# multiple of step.BLOCK = 16): the per-lane arithmetic is weigh_pass.section4, moments4 and
# stat4 (explicit vector operations, module simd), shared with the deferred pass, which
# therefore gives these numbers bit for bit. Each section's coefficients are read once for
# the sixteen lanes and its four recursions are independent (docs/performance.md, "Vector
# weighting (`vw`)"). The coefficients' indices are unsigned (numba wraps a negative signed
# index around, a select per load); load4 and store4 never wrap (non-negative indices only).
@njit_inline
def _weigh16(out, sos, z1, z2, ring, pos, wb2, wb4, wpk, wwin, i):  # pragma: no cover
    """Lanes i .. i + 15 of one sample: the weighting sections (``sos`` (n_sec, 6), states
    ``z1``, ``z2`` (n_sec, npad)) on out[i:i+16], then a_w^2, a_w^4, peak |a_w| and the
    running window sum into ``wb2``, ``wb4``, ``wpk``, ``wwin``, the squares into
    ring[pos] (``i``, ``pos`` >= 0)."""
    u0 = np.uint64(i)
    u4, u8, u12 = u0 + np.uint64(4), u0 + np.uint64(8), u0 + np.uint64(12)
    y0, y1, y2, y3 = load4(out, u0), load4(out, u4), load4(out, u8), load4(out, u12)
    for s in range(sos.shape[0]):
        su = np.uint64(s)
        b0, b1, b2, a1, a2 = sos[su, 0], sos[su, 1], sos[su, 2], sos[su, 4], sos[su, 5]
        y0, p0, q0 = section4(y0, load4(z1, (su, u0)), load4(z2, (su, u0)), b0, b1, b2, a1, a2)
        y1, p1, q1 = section4(y1, load4(z1, (su, u4)), load4(z2, (su, u4)), b0, b1, b2, a1, a2)
        y2, p2, q2 = section4(y2, load4(z1, (su, u8)), load4(z2, (su, u8)), b0, b1, b2, a1, a2)
        y3, p3, q3 = section4(y3, load4(z1, (su, u12)), load4(z2, (su, u12)), b0, b1, b2, a1, a2)
        store4(z1, (su, u0), p0)
        store4(z1, (su, u4), p1)
        store4(z1, (su, u8), p2)
        store4(z1, (su, u12), p3)
        store4(z2, (su, u0), q0)
        store4(z2, (su, u4), q1)
        store4(z2, (su, u8), q2)
        store4(z2, (su, u12), q3)
    pu = np.uint64(pos)
    moments4_into(y0, u0, pu, ring, wb2, wb4, wpk, wwin)
    moments4_into(y1, u4, pu, ring, wb2, wb4, wpk, wwin)
    moments4_into(y2, u8, pu, ring, wb2, wb4, wpk, wwin)
    moments4_into(y3, u12, pu, ring, wb2, wb4, wpk, wwin)


@njit_inline
def _weigh4(out, sos, z1, z2, ring, pos, wb2, wb4, wpk, wwin, i):  # pragma: no cover
    """:func:`_weigh16` of the four lanes i .. i + 3 (a remainder of npad / 16)."""
    iu = np.uint64(i)
    y = load4(out, iu)
    for s in range(sos.shape[0]):
        su = np.uint64(s)
        b0, b1, b2, a1, a2 = sos[su, 0], sos[su, 1], sos[su, 2], sos[su, 4], sos[su, 5]
        y, p, q = section4(y, load4(z1, (su, iu)), load4(z2, (su, iu)), b0, b1, b2, a1, a2)
        store4(z1, (su, iu), p)
        store4(z2, (su, iu), q)
    moments4_into(y, iu, np.uint64(pos), ring, wb2, wb4, wpk, wwin)


@njit_inline
def _stat16(x, out, xpk, xb2, apk, ab2, i):  # pragma: no cover - compiled
    """:func:`~wheelvib.analysis.weigh_pass.stat4_into` of lanes i .. i + 15."""
    stat4_into(x, out, xpk, xb2, apk, ab2, i)
    stat4_into(x, out, xpk, xb2, apk, ab2, i + 4)
    stat4_into(x, out, xpk, xb2, apk, ab2, i + 8)
    stat4_into(x, out, xpk, xb2, apk, ab2, i + 12)


@njit_inline
def _max4(wmax, wwin, i):  # pragma: no cover - compiled
    """wmax[i:i+4] = np.maximum(wmax, wwin) lane by lane."""
    iu = np.uint64(i)
    store4(wmax, iu, maximum4(load4(wmax, iu), load4(wwin, iu)))


def _fused_core(
    PuT, PsT, PrT, c, U, U2, start, x, v, a, r, sos, zf, ring, acc, ist, stat_from,
    Aout, el_int, el_num, McT, Dm, active, g, w, stats, prev, diag,
):  # fmt: skip  # pragma: no cover - compiled
    """Advance one configuration over the samples of a chunk and reduce them.

    ``PuT``, ``PsT``, ``PrT``, ``c``: the transposed, zero-padded step maps and the
    coefficient record (:meth:`wheelvib.analysis.fast.NewmarkKernel.padded` /
    ``coefficients``). ``U``, ``U2``
    (N, m): wheel displacement and velocity samples. With ``start`` = 1 the state
    (x, v, a, r) is that of sample 0, which is reduced first; with 0 it is the state of the
    sample before U[0] (a continued chunk). Samples k >= ``stat_from`` enter the peak and
    r.m.s. of x and a; every sample enters the weighting (``sos`` (n_sec, 6), 0 rows: no
    weighting) and its metrics. ``zf`` (n_sec, 2, npad) filter state, ``ring``
    (m, npad) squared weighted values of the last window, ``acc`` (N_ACC, npad) and
    ``ist`` (N_IST,) the reductions; all state arrays are updated in place.

    ``Aout`` (N or 0, q): the acceleration written out (r for HHT) of the first q lanes at
    every sample (for streamed spectra); with q > npad the displacement of the first
    q - npad lanes after them (columns npad ..: the deferred pass,
    :func:`wheelvib.analysis.weigh_pass.weigh_rows`); 0 rows: nothing is written per step.

    Contact: ``el_int`` ... ``diag`` are the packed elements, maps and
    contact state of :func:`wheelvib.analysis.contact._contact_loop` (0 elements: the
    linear step); the correction (:func:`wheelvib.analysis.contact_law.contact_step`)
    runs between the corrector and the finish of the step, where the module docstring's
    contact hook stands, and the statistics (:func:`~wheelvib.analysis.contact_law.
    record_defer` / ``record_flush``) are added every DEFER_SAMPLES samples and at the end
    of the chunk.

    The step is :mod:`wheelvib.analysis.step` (predict, solve, correct, finish).
    """
    npad = x.shape[0]
    hht = c[STEP_ALPHA] != 0.0
    out = r if hht else a  # the acceleration written out (module fast)
    nsec = sos.shape[0]
    m = ring.shape[0]
    ne = el_int.shape[0]
    wa = Aout.shape[0] > 0
    q = Aout.shape[1]
    qa = min(q, npad)
    qx = q - npad if q > npad else 0
    xt = np.zeros(npad)
    vt = np.zeros(npad)
    an = np.zeros(npad)
    nq = npad // 4  # groups of four lanes (npad: a multiple of step.BLOCK = 16, or of 4)
    nb16 = npad // 16  # blocks of sixteen
    work_f = np.zeros(ne * (2 * ne + 3))
    work_i = np.zeros(ne + 1, dtype=np.int64)
    nact = np.zeros(1, dtype=np.int64)
    ebuf = np.empty((DEFER_SAMPLES if ne > 0 else 0, 3 * ne))
    kb = 0
    for e in range(ne):
        if active[e] != 0:
            nact[0] = 1
    if ne > 0 and start == 1:
        element_values(x, v, U, U2, 0, el_int, el_num, w)
        record_statistics(0, True, x, U, active, w, el_int, el_num, stats, prev)
    # working copies of the reductions and the filter state (separate arrays, which the
    # compiler can keep apart from the step's arrays); written back at the end
    z1 = np.empty((nsec, npad))
    z2 = np.empty((nsec, npad))
    for s in range(nsec):
        for i in range(npad):
            z1[s, i] = zf[s, 0, i]
            z2[s, i] = zf[s, 1, i]
    z1f = z1.reshape(nsec * npad)  # flat views for the TINY flush
    z2f = z2.reshape(nsec * npad)
    x_peak = acc[X_PEAK].copy()
    x_blk2 = acc[B_X_SUM2].copy()
    a_peak = acc[A_PEAK].copy()
    a_blk2 = acc[B_A_SUM2].copy()
    w_blk2 = acc[B_W_SUM2].copy()
    w_blk4 = acc[B_W_SUM4].copy()
    w_peak = acc[W_PEAK].copy()
    w_win = acc[W_WIN].copy()
    w_max = acc[W_WINMAX].copy()
    for k in range(U.shape[0]):
        if k > 0 or start == 0:
            # ---- the step (module step); the contact hook between corrector and finish
            predict(c, x, v, a, xt, vt, an)
            solve(PuT, PsT, PrT, c, U, U2, k, xt, vt, r, an)
            correct(c, x, v, xt, vt, an)
            if ne > 0:
                if contact_step(
                    c, x, v, an, U, U2, k, el_int, el_num, McT, Dm, active, g, w, diag,
                    nact, work_f, work_i,
                ):  # fmt: skip
                    contact_settle(
                        c, x, v, an, U, U2, k, el_int, el_num, McT, Dm, active, g, w, diag,
                        nact, work_f, work_i,
                    )  # fmt: skip
            finish(c, a, r, an)
            if ne > 0:
                # the statistics of the sample: its values kept, added every DEFER_SAMPLES
                record_defer(kb, k, x, U, active, w, el_int, el_num, ebuf)
                kb += 1
                if kb == DEFER_SAMPLES:
                    record_flush(kb, ebuf, stats, prev)
                    kb = 0
        if wa:
            for i in range(qa):
                Aout[k, i] = out[i]
            for i in range(qx):  # q > npad: x after the acceleration (the deferred pass)
                Aout[k, npad + i] = x[i]
        # ---- sample k: peak and sum of squares of x and a
        if k >= stat_from:
            for i16 in range(nb16):
                _stat16(x, out, x_peak, x_blk2, a_peak, a_blk2, 16 * i16)
            for i4 in range(4 * nb16, nq):
                stat4_into(x, out, x_peak, x_blk2, a_peak, a_blk2, 4 * i4)
            ist[I_STAT] += 1
        if nsec > 0:
            # ---- frequency weighting, direct form II transposed as scipy.signal.sosfilt,
            # ---- then a_w^2, a_w^4, peak |a_w|, running window sum of a_w^2
            pos = ist[I_POS]
            for i16 in range(nb16):
                _weigh16(out, sos, z1, z2, ring, pos, w_blk2, w_blk4, w_peak, w_win, 16 * i16)
            for i4 in range(4 * nb16, nq):
                _weigh4(out, sos, z1, z2, ring, pos, w_blk2, w_blk4, w_peak, w_win, 4 * i4)
            pos += 1
            if pos == m:
                # a fresh sum of the window every m samples: no drift of the running update
                pos = 0
                for i in range(npad):
                    w_win[i] = 0.0
                for j in range(m):
                    for i in range(npad):
                        w_win[i] += ring[j, i]
            ist[I_POS] = pos
            ist[I_SEEN] += 1
            if ist[I_SEEN] >= m:
                for i4 in range(nq):
                    _max4(w_max, w_win, 4 * i4)
        ist[I_BLOCK] += 1
        if (ist[I_BLOCK] & (TINY_EVERY - 1)) == 0:
            # values below TINY are set to zero: a response decaying on a flat road would
            # otherwise reach subnormal numbers, whose arithmetic is ~100x slower
            flush_tiny(x)
            flush_tiny(v)
            flush_tiny(a)
            flush_tiny(r)
            flush_tiny(z1f)
            flush_tiny(z2f)
        if ist[I_BLOCK] == FLUSH_SAMPLES:
            # block sums into the totals (bounded rounding growth of long sums)
            for i in range(npad):
                acc[W_SUM2, i] += w_blk2[i]
                acc[W_SUM4, i] += w_blk4[i]
                acc[X_SUM2, i] += x_blk2[i]
                acc[A_SUM2, i] += a_blk2[i]
                w_blk2[i] = 0.0
                w_blk4[i] = 0.0
                x_blk2[i] = 0.0
                a_blk2[i] = 0.0
            ist[I_BLOCK] = 0
    if kb > 0:
        record_flush(kb, ebuf, stats, prev)
    for s in range(nsec):
        for i in range(npad):
            zf[s, 0, i] = z1[s, i]
            zf[s, 1, i] = z2[s, i]
    for i in range(npad):
        acc[X_PEAK, i] = x_peak[i]
        acc[B_X_SUM2, i] = x_blk2[i]
        acc[A_PEAK, i] = a_peak[i]
        acc[B_A_SUM2, i] = a_blk2[i]
        acc[B_W_SUM2, i] = w_blk2[i]
        acc[B_W_SUM4, i] = w_blk4[i]
        acc[W_PEAK, i] = w_peak[i]
        acc[W_WIN, i] = w_win[i]
        acc[W_WINMAX, i] = w_max[i]


_fused_core = njit_contract(_fused_core)


@njit_contract
def _fused_chunk(
    PuT, PsT, PrT, c, U, U2, start, x, v, a, r, sos, zf, ring, acc, ist, stat_from
):  # pragma: no cover - compiled
    """:func:`_fused_core` for one configuration without contact or per-sample output."""
    _fused_core(
        PuT, PsT, PrT, c, U, U2, start, x, v, a, r, sos, zf, ring, acc, ist, stat_from,
        np.zeros((0, 0)), np.zeros((0, 3), np.int64), np.zeros((0, 6)),
        np.zeros((0, x.shape[0])), np.zeros((0, 0)), np.zeros(0, np.int64), np.zeros(0),
        np.zeros(0), np.zeros((0, 6)), np.zeros(0, np.int64), np.zeros(2),
    )  # fmt: skip


# ----------------------------------------------------------------------------- state
def check_chunk(
    chunk: WheelInputs,
    system: SystemMatrices,
    dt_s: float,
    next_time_s: float | None,
) -> None:
    """Raise unless ``chunk`` continues a stream of ``system`` sampled every ``dt_s``.

    Checks the input names, the time step (1e-6 relative) and that the chunk starts one
    ``dt_s`` after the previous chunk ended (``next_time_s``; None for the first chunk).
    """
    if tuple(chunk.input_names) != tuple(system.input_names):
        raise ParameterError(
            f"chunk inputs name {list(chunk.input_names)} but the model's inputs are "
            f"{list(system.input_names)}"
        )
    if not math.isclose(chunk.dt_s, dt_s, rel_tol=1e-6):
        raise InputDataError(
            f"chunk time step {chunk.dt_s:g} s differs from the stream's {dt_s:g} s"
        )
    t0 = float(chunk.time_s[0])
    if next_time_s is not None and not math.isclose(
        t0, next_time_s, rel_tol=0.0, abs_tol=1e-6 * dt_s + 1e-12 * abs(t0)
    ):
        raise InputDataError(
            f"chunk starts at t = {t0:.9g} s but the previous chunk ended one step before "
            f"t = {next_time_s:.9g} s (chunks must be consecutive)"
        )


def weighting_sections(weighting: str | None, sample_rate_hz: float) -> np.ndarray:
    """The (n_sec, 6) sections the fused loop runs: :func:`weighting_sos` (0 rows: none).

    Streaming runs the direct filter only, so the rate must be at least
    :func:`~wheelvib.comfort.weighting.min_sample_rate_hz` (as for
    :class:`~wheelvib.comfort.weighting.WeightingFilter`).
    """
    if weighting is None:
        return np.zeros((0, 6))
    fmin = min_sample_rate_hz(weighting)
    if sample_rate_hz < fmin:
        raise InputDataError(
            f"sample rate {sample_rate_hz:g} Hz is too low for weighting {weighting} in "
            f"streaming (the direct filter needs >= {fmin:g} Hz); weight the whole record "
            f"with apply_weighting, which upsamples records of "
            f">= {min_record_rate_hz(weighting):g} Hz"
        )
    sos = np.ascontiguousarray(weighting_sos(weighting, sample_rate_hz), dtype=float)
    if not np.all(sos[:, 3] == 1.0):  # pragma: no cover - weighting_sos normalises
        raise ParameterError("weighting sections must have a0 = 1")
    return sos


def window_samples(tau_s: float, sample_rate_hz: float) -> int:
    """m = round(tau fs), the running r.m.s. window (ISO 2631-1 clause 6.3.1)."""
    if not (math.isfinite(tau_s) and tau_s > 0):
        raise ParameterError(f"integration time tau must be > 0 s, got {float(tau_s):g}")
    m = int(round(tau_s * sample_rate_hz))
    if m < 1:
        raise ParameterError(f"tau = {tau_s:g} s is shorter than one sample")
    return m


@dataclass(frozen=True)
class FusedAccumulators:
    """Raw reductions of a fused run, per body (model order), before the final formulas.

    The fields are those :class:`wheelvib.comfort.metrics.StreamingMetrics` and
    :class:`wheelvib.analysis.streaming.PeakRmsConsumer` accumulate, so that either can be
    loaded with them and report through its own ``result()``.

    Attributes
    ----------
    n_samples : int
        Samples reduced by the weighting metrics (all of the record).
    n_stat : int
        Samples in the peak/r.m.s. of x and a (those at or after ``start_s``).
    sum2, sum4 : ndarray, shape (n,)
        Sum of a_w^2 [m^2/s^4] and of a_w^4 [m^4/s^8] of the weighted acceleration.
    peak_weighted : ndarray, shape (n,)
        Peak |a_w| [m/s^2].
    max_window_mean_square : ndarray, shape (n,)
        Largest mean of a_w^2 over a window of m samples [m^2/s^4] (-inf if the record is
        shorter than one window).
    peak_displacement, sum2_displacement, peak_acceleration, sum2_acceleration : ndarray
        Peak |x| [m], sum of x^2 [m^2], peak |a| [m/s^2], sum of a^2 [m^2/s^4].
    """

    n_samples: int
    n_stat: int
    sum2: np.ndarray
    sum4: np.ndarray
    peak_weighted: np.ndarray
    max_window_mean_square: np.ndarray
    peak_displacement: np.ndarray
    sum2_displacement: np.ndarray
    peak_acceleration: np.ndarray
    sum2_acceleration: np.ndarray


def accumulators_from_state(
    acc: np.ndarray, ist: np.ndarray, n: int, n_samples: int, window: int
) -> FusedAccumulators:
    """:class:`FusedAccumulators` from one configuration's raw state (block sums flushed)."""
    tot = acc[:, :n]
    seen = int(ist[I_SEEN])
    return FusedAccumulators(
        n_samples=int(n_samples),
        n_stat=int(ist[I_STAT]),
        sum2=tot[W_SUM2] + tot[B_W_SUM2],
        sum4=tot[W_SUM4] + tot[B_W_SUM4],
        peak_weighted=tot[W_PEAK].copy(),
        max_window_mean_square=(
            tot[W_WINMAX] / window if seen >= window else np.full(n, -math.inf)
        ),
        peak_displacement=tot[X_PEAK].copy(),
        sum2_displacement=tot[X_SUM2] + tot[B_X_SUM2],
        peak_acceleration=tot[A_PEAK].copy(),
        sum2_acceleration=tot[A_SUM2] + tot[B_A_SUM2],
    )


def new_metric_state(npad: int, n_sections: int, window: int, weighted: bool, lead=()):
    """Zeroed (zf, ring, acc, ist) for ``lead`` configurations (``()``: one).

    The ring buffer holds the last m squared weighted values of every lane (one row when
    there is no weighting).
    """
    zf = np.zeros(lead + (n_sections, 2, npad))
    ring = np.zeros(lead + ((window if weighted else 1), npad))
    acc = np.zeros(lead + (N_ACC, npad))
    acc[..., W_WINMAX, :] = -math.inf
    ist = np.zeros(lead + (N_IST,), dtype=np.int64)
    return zf, ring, acc, ist


def finalize(
    acc: FusedAccumulators, sample_rate_hz: float, weighted: bool
) -> dict[str, np.ndarray]:
    """Final formulas, per body (arrays of shape (n,)).

    The same expressions as :meth:`wheelvib.comfort.metrics.StreamingMetrics.result`
    (a_w = sqrt(sum a_w^2 / N), VDV = (sum a_w^4 / fs)^(1/4), MTVV = sqrt(max window mean
    square), crest factor = peak / a_w, NaN for a_w = 0) and
    :meth:`wheelvib.analysis.streaming.PeakRmsConsumer.result`.
    """
    out: dict[str, np.ndarray] = {}
    ns = max(acc.n_stat, 1)
    out["peak_displacement_m"] = acc.peak_displacement
    out["rms_displacement_m"] = np.sqrt(acc.sum2_displacement / ns)
    out["peak_acceleration_m_s2"] = acc.peak_acceleration
    out["rms_acceleration_m_s2"] = np.sqrt(acc.sum2_acceleration / ns)
    if weighted:
        a_w = np.sqrt(acc.sum2 / acc.n_samples)
        out["a_w_m_s2"] = a_w
        out["vdv_m_s1_75"] = (acc.sum4 / sample_rate_hz) ** 0.25
        out["mtvv_m_s2"] = np.sqrt(np.maximum(acc.max_window_mean_square, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            out["crest_factor"] = np.where(a_w > 0, acc.peak_weighted / a_w, math.nan)
        out["peak_m_s2"] = acc.peak_weighted
    return out


# ----------------------------------------------------------------------------- the stream
@dataclass(frozen=True)
class FusedSummary:
    """Per-body summary of a fused run.

    Attributes
    ----------
    body_names : tuple of str
    weighting : str or None
    tau_s : float
        Running r.m.s. integration time (ISO 2631-1 clause 6.3.1; 1 s recommended).
    n_samples : int
    dt_s : float
    sample_rate_hz : float
        Rate of the weighting and the metrics (1 / dt_s unless given).
    method : str
        Newmark scheme name.
    start_s : float
        Peak/r.m.s. of x and a cover t >= start_s; the ISO metrics cover the whole record.
    values : dict of str to ndarray
        Per metric (:func:`finalize` keys), one value per body.
    accumulators : FusedAccumulators
    warnings : tuple of str
    """

    body_names: tuple[str, ...]
    weighting: str | None
    tau_s: float
    n_samples: int
    dt_s: float
    sample_rate_hz: float
    method: str
    start_s: float
    values: dict[str, np.ndarray]
    accumulators: FusedAccumulators = field(repr=False)
    warnings: tuple[str, ...] = ()

    @property
    def duration_s(self) -> float:
        """(N - 1) dt, the span of the record's sample times [s]."""
        return (self.n_samples - 1) * self.dt_s

    def bodies(self, names: Sequence[str] | None = None) -> dict[str, dict[str, float]]:
        """``{body: {metric: value}}`` with the keys of
        :func:`wheelvib.analysis.streaming.simulate_summary` (``duration_s`` of the ISO
        metrics is N / fs, as :class:`~wheelvib.comfort.metrics.StreamingMetrics` has it)."""
        sel = self.body_names if names is None else tuple(names)
        out = {}
        for b in sel:
            k = self.body_names.index(b)
            entry = {key: float(val[k]) for key, val in self.values.items()}
            if self.weighting is not None:
                entry["duration_s"] = self.n_samples / self.sample_rate_hz
            out[b] = entry
        return out

    def to_dict(self) -> dict:
        return {
            "bodies": self.bodies(),
            "weighting": self.weighting,
            "tau_s": self.tau_s,
            "n_samples": self.n_samples,
            "duration_s": self.duration_s,
            "dt_s": self.dt_s,
            "sample_rate_hz": self.sample_rate_hz,
            "method": self.method,
            "start_s": self.start_s,
            "warnings": list(self.warnings),
        }


class ContactHook(Protocol):
    """What :class:`FusedStream` needs of a run's contact elements (module docstring,
    "Contact hook"): the packed elements and maps of
    :func:`wheelvib.analysis.contact.contact_maps` and the state at sample 0."""

    el_int: np.ndarray
    el_num: np.ndarray
    McT: np.ndarray
    D: np.ndarray

    def initial_state(self, u0: np.ndarray, ud0: np.ndarray, x0, v0) -> Any:
        """State at sample 0 with attributes x, v, a, r (padded), active, g, w, stats,
        prev, diag (:class:`wheelvib.analysis.contact._RunState`)."""
        ...


@dataclass
class _NoContact:
    """The (empty) contact state of a linear run."""

    active: np.ndarray
    g: np.ndarray
    w: np.ndarray
    stats: np.ndarray
    prev: np.ndarray
    diag: np.ndarray


def _no_contact(npad: int) -> _NoContact:
    return _NoContact(
        np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros((0, 6)),
        np.zeros(0, np.int64), np.zeros(2),
    )  # fmt: skip


_NO_ELEMENTS = (np.zeros((0, 3), np.int64), np.zeros((0, 6)), np.zeros((0, 0)), np.zeros((0, 0)))


class FusedStream:
    """Chunk-by-chunk Newmark/HHT integration with the ISO 2631-1 reductions fused in.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
    dt_s : float
        Time step of the chunks [s].
    method : str or NewmarkScheme
    weighting : str or None
        ISO 2631-1 weighting (``"Wk"``: vertical, seat; ISO 2631-1:1997 Table 1); None: only
        peak and r.m.s. of x and a.
    tau_s : float
        Running r.m.s. integration time [s] (clause 6.3.1; 1 s).
    x0, v0 : array_like, shape (n,), optional
        Initial displacement [m] and velocity [m/s] (rest by default).
    start_s : float
        Peak and r.m.s. of x and a from this time on (the ISO metrics cover every sample, as
        a meter started with the record would).
    sample_rate_hz : float, optional
        Rate the weighting filter is designed for and the metrics use (VDV's dt, the
        window m = round(tau fs)); default 1 / ``dt_s``.
    contact : ContactHook, optional
        The contact elements of the run (:meth:`wheelvib.analysis.contact.ContactStream.
        fused_hook`): the step gets the contact correction and the statistics are kept in
        ``contact_state``; None: the linear model.
    record_acceleration : bool
        ``advance`` returns the chunk's acceleration of every body (n_chunk, n), e.g. for
        streamed spectra (:class:`wheelvib.analysis.streaming.WelchConsumer`); otherwise
        nothing is written per sample.
    defer_weighting : bool or None
        Run the weighting and its metrics out of the step loop
        (:mod:`wheelvib.analysis.weigh_pass`, over the buffered output accelerations of
        every :data:`PIPE_SAMPLES` samples), in the ``background`` given to
        :meth:`advance` (a second core) or in place: the same results bit for bit. None
        (default): deferred when ``advance`` is given a ``Background`` that runs a thread;
        never without a weighting or with ``record_acceleration`` (the pass runs the
        kernel's own vector arithmetic, so it is bit for bit on every target:
        :func:`~wheelvib.analysis.weigh_pass.deferral_is_exact`). Memory: ``backlog + 2``
        buffers of PIPE_SAMPLES x 2 npad doubles (4 MiB for the 13-body model with the
        default backlog of 2), the window's ring and a 64-row block.

    Notes
    -----
    ``advance(chunk)`` integrates and reduces one chunk; :meth:`result` gives the
    :class:`FusedSummary` at any time. The results equal those of
    :class:`~wheelvib.analysis.streaming.NewmarkStream` feeding
    :class:`~wheelvib.analysis.streaming.PeakRmsConsumer` and
    :class:`~wheelvib.analysis.streaming.ComfortConsumer` (tested to 1e-10 relative).
    """

    def __init__(
        self,
        model_or_system: Model | SystemMatrices,
        dt_s: float,
        method: str | NewmarkScheme = "average",
        weighting: str | None = "Wk",
        tau_s: float = 1.0,
        x0=None,
        v0=None,
        start_s: float = 0.0,
        sample_rate_hz: float | None = None,
        contact: ContactHook | None = None,
        record_acceleration: bool = False,
        defer_weighting: bool | None = None,
    ) -> None:
        self.system = as_system(model_or_system)
        self.defer_weighting = defer_weighting
        self._deferred: bool | None = None  # decided by the first chunk
        self._pass: tuple[np.ndarray, ...] | None = None
        self._bufs: list[np.ndarray] = []
        self._next_buf = 0
        self._jobs = [0, 0]  # weighting passes submitted, finished
        self._waited_s = 0.0  # time the step waited in Background.submit
        self._passed_s = 0.0  # time the passes took in the thread
        self._passed_cpu_s = 0.0  # the thread's CPU time in the passes
        self._threads_off = False  # the thread fell behind: the run is fused again
        self._window: tuple | None = None  # clocks and counts at the start of a check
        self.contact = contact
        self.contact_state = None
        self.record_acceleration = bool(record_acceleration)
        self.scheme = get_scheme(method)
        self.dt_s = float(dt_s)
        self.kernel: NewmarkKernel = base_kernel(self.system, self.dt_s, self.scheme)
        fs = 1.0 / self.dt_s if sample_rate_hz is None else float(sample_rate_hz)
        if not (math.isfinite(fs) and fs > 0):
            raise ParameterError(f"sample rate must be > 0 Hz, got {sample_rate_hz!r}")
        self.sample_rate_hz = fs
        self.weighting = weighting
        self.tau_s = float(tau_s)
        self.window = window_samples(self.tau_s, self.sample_rate_hz)
        self.start_s = float(start_s)
        if not math.isfinite(self.start_s):
            raise ParameterError(f"start_s must be finite, got {start_s!r}")
        self._sos = weighting_sections(weighting, self.sample_rate_hz)
        self._maps = self.kernel.padded()
        self._coef = self.kernel.coefficients
        npad = self.kernel.npad
        self._zf, self._ring, self._acc, self._ist = new_metric_state(
            npad, self._sos.shape[0], self.window, weighting is not None
        )
        self._x0, self._v0 = x0, v0
        self._state: tuple[np.ndarray, ...] | None = None
        self._next_time: float | None = None
        self.n_samples = 0

    def advance(self, chunk: WheelInputs, background=None) -> np.ndarray | None:
        """Integrate over ``chunk`` and add its samples to the reductions; returns the
        chunk's acceleration (n_chunk, n) with ``record_acceleration``, else None.

        ``background``: a :class:`wheelvib.analysis.streaming.Background` in which the
        weighting and its metrics of the chunk run (:attr:`deferred`, decided by the
        first chunk: pieces of :data:`PIPE_SAMPLES`, :func:`wheelvib.analysis.weigh_pass.
        weigh_rows` submitted there while the step goes on); call its ``finish()`` before
        :meth:`accumulators` or :meth:`result`.
        """
        check_chunk(chunk, self.system, self.dt_s, self._next_time)
        if self._deferred is None:
            self._deferred = self._decide_deferral(background)
        if not NUMBA_AVAILABLE:  # the same loop, interpreted: correct but very slow
            warn_fallback()
        Y = np.ascontiguousarray(chunk.displacement_m, dtype=float)
        Yd = np.ascontiguousarray(chunk.velocity_m_s, dtype=float)
        hook = self.contact
        if self._state is None:
            if hook is None:
                self._state = self.kernel.padded_state(
                    *self.kernel.initial_state(np.concatenate([Y[0], Yd[0]]), self._x0, self._v0)
                )
                self.contact_state = _no_contact(self.kernel.npad)
            else:
                cs = hook.initial_state(Y[0], Yd[0], self._x0, self._v0)
                self._state = (cs.x, cs.v, cs.a, cs.r)
                self.contact_state = cs
            start = 1
        else:
            start = 0
        t = np.asarray(chunk.time_s, float)
        stat_from = int(np.searchsorted(t, self.start_s, side="left"))
        n = self.system.n_bodies
        A = np.empty((Y.shape[0], n) if self.record_acceleration else (0, n))
        cs = self.contact_state
        el = (hook.el_int, hook.el_num, hook.McT, hook.D) if hook is not None else _NO_ELEMENTS
        tail = (*el, cs.active, cs.g, cs.w, cs.stats, cs.prev, cs.diag)
        k = 0  # the samples advanced by the deferred path (all, unless it fell back)
        if self._deferred:
            k = self._advance_deferred(Y, Yd, start, stat_from, tail, background)
        if k < Y.shape[0]:
            _fused_core(
                *self._maps, self._coef, Y[k:], Yd[k:], start if k == 0 else 0, *self._state,
                self._sos, self._zf, self._ring, self._acc, self._ist, max(stat_from - k, 0),
                A, *tail,
            )  # fmt: skip
        check_state(self._state, self.kernel)
        self._next_time = float(t[-1]) + self.dt_s
        self.n_samples += Y.shape[0]
        return A if self.record_acceleration else None

    @property
    def deferred(self) -> bool:
        """Whether the weighting runs out of the step loop (:func:`wheelvib.analysis.
        weigh_pass.weigh_rows`; False until the first chunk)."""
        return bool(self._deferred)

    def _decide_deferral(self, background) -> bool:
        """Deferred when asked (``defer_weighting=True``), or by default when a
        ``background`` that runs threads is given; never without a weighting or with
        ``record_acceleration`` (a spectra ride weights in the kernel, its Welch pass takes
        the second core)."""
        if self._sos.shape[0] == 0 or self.record_acceleration or not deferral_is_exact():
            return False  # (deferral_is_exact: the pass runs the kernel's own arithmetic)
        if self.defer_weighting is not None:
            return bool(self.defer_weighting)
        return background is not None and bool(getattr(background, "overlap", False))

    def _advance_deferred(self, Y, Yd, start, stat_from, tail, background) -> int:
        """The step (and the TINY flush, the contact hook) by :func:`_fused_core` without
        sections and statistics, which writes each sample's output acceleration and
        displacement of every lane into a pooled buffer; each piece of :data:`PIPE_SAMPLES`
        rows is then reduced by :func:`~wheelvib.analysis.weigh_pass.weigh_rows` (the
        statistics of x and a, the weighting and its metrics), in ``background`` (in order)
        or here. The pool holds ``backlog + 2`` buffers used in
        turn: when ``submit`` returns at most ``backlog`` passes wait and one runs, so the
        next buffer is free. Returns the samples advanced (fewer than the chunk's when the
        thread fell behind and the run went back to the fused kernel: :func:`_undefer`)."""
        npad = self.kernel.npad
        if self._pass is None:
            self._pass = new_weigh_state(
                npad, self._sos.shape[0], self.window, int(self._ist[I_BLOCK])
            )
            self._nosec = (np.zeros((0, 6)), np.zeros((0, 2, npad)), np.zeros((1, npad)))
        threads = background is not None and bool(getattr(background, "overlap", False))
        n_bufs = int(getattr(background, "backlog", 1)) + 2 if threads else 1
        threads = threads and not self._threads_off
        rows = min(PIPE_SAMPLES, Y.shape[0])
        if len(self._bufs) != n_bufs or self._bufs[0].shape[0] < rows:
            # one allocation: from 4 MiB on numpy backs it by transparent huge pages,
            # whose first touch costs a fifth of 4 kB pages' (excitation.base.OutputArena)
            self._bufs = list(np.empty((n_bufs, rows, 2 * npad)))
            self._next_buf = 0
        for k0 in range(0, Y.shape[0], PIPE_SAMPLES):
            k1 = min(k0 + PIPE_SAMPLES, Y.shape[0])
            buf = self._bufs[self._next_buf]
            self._next_buf = (self._next_buf + 1) % n_bufs
            _fused_core(
                *self._maps, self._coef, Y[k0:k1], Yd[k0:k1], start if k0 == 0 else 0,
                *self._state, *self._nosec, self._acc, self._ist, k1 - k0, buf[: k1 - k0],
                *tail,
            )  # fmt: skip
            self._jobs[0] += 1
            sf = min(max(stat_from - k0, 0), k1 - k0)  # rows before stat_from
            if threads:
                t0 = time.perf_counter()
                background.submit(self._weigh, buf, k1 - k0, sf)
                self._waited_s += time.perf_counter() - t0
                if self._window is None:  # from the second piece on (the thread started)
                    self._window = self._clocks()
                elif self._jobs[0] - self._window[5] > FALLBACK_AFTER and self._behind():
                    # the thread's core is taken (other jobs): the rest of the run is fused
                    # again (a deferred run costs more CPU: it pays only beside the step)
                    self._threads_off = True
                    # the passes already queued (raises their error); the thread stays
                    # the caller's (it may share it: drain, not finish)
                    background.drain()
                    self._undefer()
                    return k1
            else:
                self._weigh(buf, k1 - k0, sf)
        return Y.shape[0]

    def _clocks(self) -> tuple:
        return (time.perf_counter(), self._passed_cpu_s, time.thread_time(),
                self._waited_s, self._passed_s, self._jobs[0])  # fmt: skip

    def _behind(self) -> bool:
        """Whether the weighting thread did not run beside the step over the last
        FALLBACK_AFTER + 1 pieces (then a new window starts): the step waited for it
        longer than its passes took, or less than :data:`OVERLAP_MIN` of its CPU time in
        the passes finished meanwhile (its own thread clock) overlapped the step's (wall
        time minus this thread's CPU: what the two threads took together beyond the step
        alone)."""
        w0, h0, m0, waited0, passed0, _ = self._window
        now = self._clocks()
        self._window = now
        if now[3] - waited0 > now[4] - passed0:
            return True
        wall = now[0] - w0
        mine = now[2] - m0
        helper = now[1] - h0
        if helper <= 0.0 or helper < 0.1 * mine:  # too little finished to judge (or a
            # coarse thread clock that has not ticked: no division by zero)
            return False
        return (mine + helper - wall) < OVERLAP_MIN * helper

    def _undefer(self) -> None:
        """Back to the fused kernel (weighting in the step loop) from here on: the pass's
        filter states, ring and accumulators become the kernel's, which continues them
        with the same operations (bit for bit)."""
        acc, ist = self._merged_state()
        self._acc[...] = acc
        self._ist[...] = ist
        z1, z2, ring = self._pass[:3]
        self._zf[:, 0, :] = z1
        self._zf[:, 1, :] = z2
        self._ring[...] = ring
        self._deferred = False
        self._pass = None
        self._bufs = []

    def _weigh(self, buf: np.ndarray, nrows: int, sf: int) -> None:
        """The deferred pass of one buffered piece (any thread, in order)."""
        t0 = time.perf_counter()
        c0 = time.thread_time()
        weigh_rows(buf, nrows, sf, self._sos, *self._pass)
        self._passed_cpu_s += time.thread_time() - c0
        self._passed_s += time.perf_counter() - t0
        self._jobs[1] += 1

    def _merged_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(acc, ist) of the run: with deferred weighting the kernel's rows of x and a and
        the pass's weighted rows and counts in the fused layout."""
        if not self._deferred or self._pass is None:
            return self._acc, self._ist
        if self._jobs[0] != self._jobs[1]:
            raise RuntimeError(
                f"{self._jobs[0] - self._jobs[1]} weighting passes still run: call the "
                "Background's finish() before reading the results"
            )
        _, _, _, la, wa, wist = self._pass
        acc = self._acc.copy()
        for row, vrow in ((W_SUM2, V_T2), (B_W_SUM2, V_B2), (W_SUM4, V_T4), (B_W_SUM4, V_B4),
                          (W_PEAK, V_PK), (W_WIN, V_WIN), (W_WINMAX, V_MAX)):  # fmt: skip
            acc[row] = wa[vrow]
        for row, lrow in ((X_PEAK, L_XPK), (B_X_SUM2, L_XB2), (X_SUM2, L_XT2),
                          (A_PEAK, L_APK), (B_A_SUM2, L_AB2), (A_SUM2, L_AT2)):  # fmt: skip
            acc[row] = la[lrow]
        ist = self._ist.copy()
        ist[I_POS], ist[I_SEEN], ist[I_STAT] = wist[I_POS], wist[I_SEEN], wist[I_STAT]
        return acc, ist

    def accumulators(self) -> FusedAccumulators:
        """The raw reductions so far (block sums included)."""
        acc, ist = self._merged_state()
        return accumulators_from_state(acc, ist, self.system.n_bodies, self.n_samples, self.window)

    def result(self, warnings: Sequence[str] = ()) -> FusedSummary:
        """The :class:`FusedSummary` of the samples advanced so far.

        Raises
        ------
        InputDataError
            No sample yet, or (with a weighting) fewer samples than one running r.m.s.
            window (as :class:`~wheelvib.comfort.metrics.StreamingMetrics`).
        ParameterError
            No sample at or after ``start_s`` (as
            :class:`~wheelvib.analysis.streaming.PeakRmsConsumer`).
        """
        if self.n_samples == 0:
            raise InputDataError("no samples were given")
        acc = self.accumulators()
        if acc.n_stat == 0:
            raise ParameterError(f"no samples at or after start_s = {self.start_s:g} s")
        if self.weighting is not None and self.n_samples < self.window:
            raise InputDataError(
                f"record of {self.n_samples} samples is shorter than the running r.m.s. "
                f"window ({self.window} samples, tau = {self.tau_s:g} s)"
            )
        return FusedSummary(
            body_names=tuple(self.system.body_names),
            weighting=self.weighting,
            tau_s=self.tau_s,
            n_samples=self.n_samples,
            dt_s=self.dt_s,
            sample_rate_hz=self.sample_rate_hz,
            method=self.scheme.name,
            start_s=self.start_s,
            values=finalize(acc, self.sample_rate_hz, self.weighting is not None),
            accumulators=acc,
            warnings=tuple(warnings),
        )


def fused_summary(
    model_or_system: Model | SystemMatrices,
    chunks: Iterable[WheelInputs],
    method: str | NewmarkScheme = "average",
    weighting: str | None = "Wk",
    tau_s: float = 1.0,
    x0=None,
    v0=None,
    start_s: float = 0.0,
    f_interest_hz: float = 30.0,
    check: bool = True,
    progress=None,
) -> FusedSummary:
    """Summary-only Newmark run with the ISO 2631-1 metrics fused into the compiled step.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
    chunks : iterable of WheelInputs
        Consecutive chunks of one record (any length).
    method : str or NewmarkScheme
    weighting : str or None
        ISO 2631-1 weighting of the accelerations (None: peak/r.m.s. only).
    tau_s : float
        Running r.m.s. integration time [s] (clause 6.3.1).
    x0, v0 : array_like, optional
        Initial state (rest by default).
    start_s : float
        Peak/r.m.s. of x and a from this time on.
    f_interest_hz : float
        Highest frequency of interest of the time-step check.
    check : bool
        Check the time step of the first chunk (raises if unstable, warnings kept).
    progress : callable, optional
        ``progress(done_samples, 0)`` after each chunk.

    Returns
    -------
    FusedSummary
    """
    s = as_system(model_or_system)
    scheme = get_scheme(method)
    stream: FusedStream | None = None
    warns: list[str] = []
    for chunk in chunks:
        if stream is None:
            if check:
                warns = check_time_step(s, chunk.dt_s, scheme, f_interest_hz)
            stream = FusedStream(s, chunk.dt_s, scheme, weighting, tau_s, x0, v0, start_s)
        stream.advance(chunk)
        if progress is not None:
            progress(stream.n_samples, 0)
    if stream is None:
        raise InputDataError("no input chunks were given")
    return stream.result(warns)
