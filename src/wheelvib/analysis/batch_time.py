"""Many parameter sets stepped together over one road: ISO 2631-1 ride metrics per configuration.

A design sweep, an optimiser or a calibration runs the same ride (the same wheel inputs)
for many parameter sets. :func:`batch_ride_metrics` takes B configurations (a
:class:`~wheelvib.analysis.batch.SystemStack` or a list of systems with the same bodies and
inputs: any M, C, K, K0, C0) and the road as an iterable of
:class:`~wheelvib.excitation.base.WheelInputs` chunks (roads of any length stream), and
steps every configuration through each chunk with the fused kernel of
:mod:`wheelvib.analysis.fused` (Newmark/HHT step, ISO 2631-1 weighting, a_w, VDV, MTVV,
peaks), in parallel over configurations (numba ``prange``; the configurations are
independent: with the dense layouts each is bit for bit the single-configuration fused run,
with the sparse one equal to it to round-off; "Layouts" below).

Memory is constant in the ride length: per configuration the step maps (about
n (3 n + 2 m) values), the state, the filter state and the running-r.m.s. ring buffer of
m = round(tau fs) squared values per weighted body (B x m x n doubles: 104 MB for 1,000
configurations of the 13-DOF model at 1 kHz, 16 MB when two bodies are weighted), plus one
chunk of wheel inputs shared by all. No (B, N, n) array exists.

Layouts. From SPARSE_MIN_CONFIGS (48) configurations the default (``layout=None``) is
``"auto"``, i.e. ``"sparse"`` where it applies: 64 configurations side by side (16 when
asked for fewer), the step's solve by the sparse LDL^T factor of M_eff shared in pattern by
all of them (:func:`wheelvib.analysis.step.solve_sparse`: about 190 multiply-adds a step for
the 13-DOF model against the dense maps' 442, each one update of the block's lanes), the
rest of the kernel that of the dense lanes below (the same :func:`_lanes_core`). A
configuration's sparse numbers do not depend on the others in the call nor on the block
width, given the elimination order (``structure=``; tested bit for bit), and equal the dense
layouts' to round-off (tested to 5e-12), not bit for bit. Where the factor does not apply
(M_eff not symmetric positive definite in some configuration) ``"auto"`` is ``"lanes"``.
The dense kernel
(:func:`_lanes_core`, ``layout="lanes"``) steps LANES = 4
configurations side by side, the configuration the innermost, contiguous axis of every
array: the step by the lane helpers of :mod:`wheelvib.analysis.step`, then the weighting and
metric reductions of :func:`wheelvib.analysis.fused._fused_core`; the solve's multiply-adds
compile to packed AVX2 instructions over the four configurations (SLP vectoriser, on for
every wheelvib kernel: :mod:`wheelvib.jit`), four independent recursions overlapping; the
step holds no branch (:mod:`wheelvib.analysis.step`, "Why the step was slow"); blocks of
four run in parallel (numba ``prange``).
Per lane the operations and their order are those of the single-configuration fused kernel,
so every configuration's numbers are bit for bit those of ``layout="bodies"`` (each
configuration by ``_fused_core``, one lane per body), tested. ``bodies=`` restricts the
frequency weighting and its metrics to the bodies a caller needs (a sweep's outputs). The
batch is linear (:mod:`wheelvib.design.sweep` steps only linear rows together).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from wheelvib.analysis.batch import SystemStack
from wheelvib.analysis.fast import (
    NUMBA_AVAILABLE,
)
from wheelvib.analysis.fused import (
    A_PEAK,
    A_SUM2,
    B_A_SUM2,
    B_W_SUM2,
    B_W_SUM4,
    B_X_SUM2,
    FLUSH_SAMPLES,
    I_BLOCK,
    I_POS,
    I_SEEN,
    I_STAT,
    N_ACC,
    N_IST,
    TINY_EVERY,
    W_PEAK,
    W_SUM2,
    W_SUM4,
    W_WIN,
    W_WINMAX,
    X_PEAK,
    X_SUM2,
    FusedAccumulators,
    _fused_core,
    accumulators_from_state,
    check_chunk,
    finalize,
    flush_tiny,
    new_metric_state,
    weighting_sections,
    window_samples,
)
from wheelvib.analysis.modal import as_system
from wheelvib.analysis.newmark import NewmarkScheme, get_scheme, spectral_radius
from wheelvib.analysis.simd import load4, maximum4, store4
from wheelvib.analysis.step import (
    LANES,
    SPARSE_LANES,
    SPARSE_LANES_SMALL,
    STEP_ALPHA,
    correct,
    correct_predict,
    finish,
    padded_length,
    predict,
    solve_lanes,
    solve_sparse,
    solve_sparse_small,
    sparse_step_maps,
    step_coefficients,
)
from wheelvib.analysis.timestep import check_time_step
from wheelvib.analysis.weigh_pass import moments4_into, section4, stat4_into
from wheelvib.errors import InputDataError, ParameterError, TimeStepError
from wheelvib.excitation.base import WheelInputs
from wheelvib.jit import njit_contract, njit_inline, njit_parallel, prange, warn_fallback
from wheelvib.model.assembly import SystemMatrices
from wheelvib.model.topology import Model

__all__ = ["BatchRideMetrics", "batch_ride_metrics", "stacked_matrices"]

#: Per-body metrics of :class:`BatchRideMetrics` (arrays of shape (B, n)).
METRICS = (
    "a_w_m_s2",
    "vdv_m_s1_75",
    "mtvv_m_s2",
    "crest_factor",
    "peak_m_s2",
    "peak_displacement_m",
    "rms_displacement_m",
    "peak_acceleration_m_s2",
    "rms_acceleration_m_s2",
)


# ----------------------------------------------------------------------------- kernel
def _batch_chunk(
    PuT, PsT, PrT, c, U, U2, start, X, V, A, R, sos, ZF, RING, ACC, IST, stat_from
):  # pragma: no cover - compiled
    """One chunk for every configuration b (leading axis of the per-configuration arrays),
    each by :func:`wheelvib.analysis.fused._fused_core` (the step of
    :mod:`wheelvib.analysis.step`); configurations run in parallel."""
    el_int = np.zeros((0, 3), np.int64)
    el_num = np.zeros((0, 6))
    none2 = np.zeros((0, 0))
    for b in prange(PuT.shape[0]):
        _fused_core(
            PuT[b], PsT[b], PrT[b], c, U, U2, start, X[b], V[b], A[b], R[b],
            sos, ZF[b], RING[b], ACC[b], IST[b], stat_from,
            none2, el_int, el_num, none2, none2, np.zeros(0, np.int64), np.zeros(0),
            np.zeros(0), np.zeros((0, 6)), np.zeros(0, np.int64), np.zeros(2),
        )  # fmt: skip


_batch_compiled = njit_parallel(_batch_chunk)


@njit_inline
def _weigh_lanes(wv, sos, z1, z2, ringf, pos, w_blk2, w_blk4, w_peak, w_win):  # pragma: no cover
    """The weighting sections and a_w^2, a_w^4, peak |a_w|, the running window sum of the
    flat lanes ``wv`` (a multiple of four), four at a time: the per-lane arithmetic of the
    fused kernel (:func:`wheelvib.analysis.weigh_pass.section4`, ``moments4``)."""
    for s in range(sos.shape[0]):
        su = np.uint64(s)
        b0, b1, b2, a1, a2 = sos[su, 0], sos[su, 1], sos[su, 2], sos[su, 4], sos[su, 5]
        for t4 in range(wv.shape[0] // 4):
            tu = np.uint64(4 * t4)
            y, p, q = section4(
                load4(wv, tu), load4(z1, (su, tu)), load4(z2, (su, tu)), b0, b1, b2, a1, a2
            )
            store4(z1, (su, tu), p)
            store4(z2, (su, tu), q)
            store4(wv, tu, y)
    pu = np.uint64(pos)
    for t4 in range(wv.shape[0] // 4):
        tu = np.uint64(4 * t4)
        moments4_into(load4(wv, tu), tu, pu, ringf, w_blk2, w_blk4, w_peak, w_win)


def _lanes_core(
    PuT, PsT, PrT, SI, SN, SV, c, U, U2, start, x, v, a, r, sos, wb, sb, zf, ring, acc, ist,
    stat_from,
):  # pragma: no cover - compiled  # fmt: skip
    """:func:`wheelvib.analysis.fused._fused_core` (linear) for a block of configurations side
    by side: every array's last axis is the configuration (lane), LANES of them with the
    dense maps, SPARSE_LANES or SPARSE_LANES_SMALL with the sparse record (``SI``,
    ``SN``, ``SV`` (n_values, SPARSE_LANES) of
    :class:`wheelvib.analysis.step.SparseStepMaps`; empty for the dense maps, whose
    ``PuT``, ``PsT`` are then empty). The description below is the dense one's.

    Step maps ``PuT`` (2 p, n, LANES), ``PsT`` (2 n, n, LANES), ``PrT`` (n or 0, n, LANES);
    state (n, LANES); ``wb`` the bodies whose weighted acceleration is reduced (nw of them: ``zf``
    (n_sec, 2, nw, LANES), ``ring`` (m, nw, LANES)); ``acc`` (N_ACC, n, LANES) with the
    weighted rows at the bodies' indices; ``ist`` (N_IST,) shared by the lanes.

    Per lane the operations and their order are those of ``_fused_core``: the solve by
    :func:`wheelvib.analysis.step.solve_lanes`, the elementwise predictor, corrector and
    finish by the step's own helpers over the flattened (n LANES) state, and the weighting
    and reductions as flat loops over (body, lane), four lanes a vector, of the fused
    kernel's per-lane arithmetic (:func:`wheelvib.analysis.weigh_pass.section4`,
    ``moments4``, ``stat4``), so every configuration is bit for bit its single run."""
    n = x.shape[0]
    width = x.shape[1]  # LANES (dense maps) or the sparse record's width
    sparse = SI.shape[0] > 0
    nl = n * width
    hht = c[STEP_ALPHA] != 0.0
    nsec = sos.shape[0]
    m = ring.shape[0]
    nw = wb.shape[0]
    nwl = nw * width
    # flat views of the state (index i LANES + q) for the elementwise parts
    xf = x.reshape(nl)
    vf = v.reshape(nl)
    af = a.reshape(nl)
    rf = r.reshape(nl)
    out = rf if hht else af
    PuTf = PuT.reshape(PuT.size)  # the flat maps of step.solve_lanes
    PsTf = PsT.reshape(PsT.size)
    xt = np.zeros((n, width))
    vt = np.zeros((n, width))
    an = np.zeros((n, width))
    xtf = xt.reshape(nl)
    vtf = vt.reshape(nl)
    anf = an.reshape(nl)
    wv = np.zeros(nwl)
    z1 = np.empty((nsec, nwl))
    z2 = np.empty((nsec, nwl))
    ringf = ring.reshape((m, nwl))
    z1f = z1.reshape(nsec * nwl)  # flat views for the TINY flush
    z2f = z2.reshape(nsec * nwl)
    for s in range(nsec):
        for t in range(nwl):
            z1[s, t] = zf[s, 0].reshape(nwl)[t]
            z2[s, t] = zf[s, 1].reshape(nwl)[t]
    x_peak = acc[X_PEAK].copy().reshape(nl)
    x_blk2 = acc[B_X_SUM2].copy().reshape(nl)
    a_peak = acc[A_PEAK].copy().reshape(nl)
    a_blk2 = acc[B_A_SUM2].copy().reshape(nl)
    w_blk2 = np.empty(nwl)
    w_blk4 = np.empty(nwl)
    w_peak = np.empty(nwl)
    w_win = np.empty(nwl)
    w_max = np.empty(nwl)
    for w in range(nw):
        for q in range(width):
            t = w * width + q
            w_blk2[t] = acc[B_W_SUM2, wb[w], q]
            w_blk4[t] = acc[B_W_SUM4, wb[w], q]
            w_peak[t] = acc[W_PEAK, wb[w], q]
            w_win[t] = acc[W_WIN, wb[w], q]
            w_max[t] = acc[W_WINMAX, wb[w], q]
    # the sparse blocks predict once here, then in the corrector's pass (correct_predict:
    # one pass over the lanes for three, 16 % of the bare step; not bit for bit the three
    # passes, whose order of contraction LLVM may choose otherwise, so the dense lanes
    # keep the passes of the single-configuration kernel, bit for bit its numbers)
    predict(c, xf, vf, af, xtf, vtf, anf)
    for k in range(U.shape[0]):
        if k > 0 or start == 0:
            if sparse and width == SPARSE_LANES:
                solve_sparse(SI, SN, SV, c, U, U2, k, xt, vt, r, an)
                correct_predict(c, xf, vf, af, rf, xtf, vtf, anf)
            elif sparse:
                solve_sparse_small(SI, SN, SV, c, U, U2, k, xt, vt, r, an)
                correct_predict(c, xf, vf, af, rf, xtf, vtf, anf)
            else:
                predict(c, xf, vf, af, xtf, vtf, anf)
                solve_lanes(PuTf, PsTf, PrT, c, U, U2, k, xt, vt, r, an)
                correct(c, xf, vf, xtf, vtf, anf)
                finish(c, af, rf, anf)
        if k >= stat_from:
            # explicit vector operations (module simd): a select for the maxima, stored
            # unconditionally (the builtin max's branch had LLVM store with vmaskmovpd,
            # microcoded on this AMD Zen 3: 20 % of the kernel with 13 bodies weighted)
            if sb.shape[0] == n:  # every body: one flat loop (the lanes of a body are few)
                for t4 in range(nl // 4):
                    stat4_into(xf, out, x_peak, x_blk2, a_peak, a_blk2, 4 * t4)
            else:  # the bodies with unweighted statistics (unweighted_bodies)
                for h in range(sb.shape[0]):
                    o = sb[h] * width
                    for q4 in range(width // 4):
                        stat4_into(xf, out, x_peak, x_blk2, a_peak, a_blk2, o + 4 * q4)
            ist[I_STAT] += 1
        if nsec > 0:
            for w in range(nw):
                o = wb[w] * width
                for q in range(width):
                    wv[w * width + q] = out[o + q]
            pos = ist[I_POS]
            _weigh_lanes(wv, sos, z1, z2, ringf, pos, w_blk2, w_blk4, w_peak, w_win)
            pos += 1
            if pos == m:
                pos = 0
                for t in range(nwl):
                    w_win[t] = 0.0
                for j in range(m):
                    for t in range(nwl):
                        w_win[t] += ringf[j, t]
            ist[I_POS] = pos
            ist[I_SEEN] += 1
            if ist[I_SEEN] >= m:
                for t4 in range(nwl // 4):
                    tu = np.uint64(4 * t4)
                    store4(w_max, tu, maximum4(load4(w_max, tu), load4(w_win, tu)))
        ist[I_BLOCK] += 1
        if (ist[I_BLOCK] & (TINY_EVERY - 1)) == 0:
            flush_tiny(xf)
            flush_tiny(vf)
            flush_tiny(af)
            flush_tiny(rf)
            flush_tiny(z1f)
            flush_tiny(z2f)
            predict(c, xf, vf, af, xtf, vtf, anf)  # from the flushed state (sparse blocks)
        if ist[I_BLOCK] == FLUSH_SAMPLES:
            for i in range(n):
                for q in range(width):
                    acc[X_SUM2, i, q] += x_blk2[i * width + q]
                    acc[A_SUM2, i, q] += a_blk2[i * width + q]
            for t in range(nl):
                x_blk2[t] = 0.0
                a_blk2[t] = 0.0
            for w in range(nw):
                for q in range(width):
                    acc[W_SUM2, wb[w], q] += w_blk2[w * width + q]
                    acc[W_SUM4, wb[w], q] += w_blk4[w * width + q]
            for t in range(nwl):
                w_blk2[t] = 0.0
                w_blk4[t] = 0.0
            ist[I_BLOCK] = 0
    for s in range(nsec):
        for w in range(nw):
            for q in range(width):
                zf[s, 0, w, q] = z1[s, w * width + q]
                zf[s, 1, w, q] = z2[s, w * width + q]
    for i in range(n):
        for q in range(width):
            t = i * width + q
            acc[X_PEAK, i, q] = x_peak[t]
            acc[B_X_SUM2, i, q] = x_blk2[t]
            acc[A_PEAK, i, q] = a_peak[t]
            acc[B_A_SUM2, i, q] = a_blk2[t]
    for w in range(nw):
        for q in range(width):
            t = w * width + q
            acc[B_W_SUM2, wb[w], q] = w_blk2[t]
            acc[B_W_SUM4, wb[w], q] = w_blk4[t]
            acc[W_PEAK, wb[w], q] = w_peak[t]
            acc[W_WIN, wb[w], q] = w_win[t]
            acc[W_WINMAX, wb[w], q] = w_max[t]


_lanes_core = njit_contract(_lanes_core)


def _lanes_chunk(
    PuT, PsT, PrT, SI, SN, SV, c, U, U2, start, X, V, A, R, sos, wb, sb, ZF, RING, ACC, IST,
    stat_from,
):  # pragma: no cover - compiled  # fmt: skip
    """One chunk for every block of configurations (leading axis: LANES or the sparse
    width), each by :func:`_lanes_core`; the blocks run in parallel."""
    for blk in prange(PuT.shape[0]):
        _lanes_core(
            PuT[blk], PsT[blk], PrT[blk], SI, SN, SV[blk], c, U, U2, start, X[blk], V[blk],
            A[blk], R[blk], sos, wb, sb, ZF[blk], RING[blk], ACC[blk], IST[blk], stat_from,
        )  # fmt: skip


_lanes_compiled = njit_parallel(_lanes_chunk)


# ----------------------------------------------------------------------------- inputs
def stacked_matrices(
    systems: SystemStack | Sequence[SystemMatrices | Model] | SystemMatrices | Model,
) -> tuple[dict[str, np.ndarray], tuple[str, ...], tuple[str, ...]]:
    """Stacked M, C, K (B, n, n) and K0, C0 (B, n, m) of a batch, and its body/input names.

    ``systems`` is a :class:`~wheelvib.analysis.batch.SystemStack` (low-rank changes of a
    base model, :func:`~wheelvib.analysis.batch.stack_systems`), or a sequence of
    :class:`~wheelvib.model.assembly.SystemMatrices` or :class:`~wheelvib.model.topology.Model`
    with the same bodies and inputs (any matrices), or a single one.
    """
    if isinstance(systems, SystemStack):
        return dict(systems.matrices()), systems.body_names, systems.input_names
    if isinstance(systems, (SystemMatrices, Model)):
        systems = [systems]
    items = [as_system(s) for s in systems]
    if not items:
        raise ParameterError("no configurations given: systems is empty")
    bodies, inputs = items[0].body_names, items[0].input_names
    for i, s in enumerate(items):
        if s.body_names != bodies or s.input_names != inputs:
            raise ParameterError(
                f"configuration {i} has bodies {list(s.body_names)} and inputs "
                f"{list(s.input_names)}; configuration 0 has {list(bodies)} and "
                f"{list(inputs)} (a batch shares one topology)"
            )
    keys = ("mass", "damping", "stiffness", "input_stiffness", "input_damping")
    mats = {k: np.stack([np.asarray(getattr(s, k), float) for s in items]) for k in keys}
    return mats, tuple(bodies), tuple(inputs)


def _per_config(value, n_config: int, n: int, name: str) -> np.ndarray:
    arr = np.asarray(value, float)
    if arr.shape == (n,):
        arr = np.broadcast_to(arr, (n_config, n))
    if arr.shape != (n_config, n):
        raise ParameterError(f"{name} must have shape ({n},) or ({n_config}, {n}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} contains NaN or infinite values")
    return np.array(arr)


def _step_maps(mats: dict[str, np.ndarray], dt: float, s: NewmarkScheme):
    """Padded, transposed step maps of every configuration (as
    :func:`wheelvib.analysis.fast.build_kernel` and ``NewmarkKernel.padded``)."""
    M, C, K = mats["mass"], mats["damping"], mats["stiffness"]
    B = np.concatenate([mats["input_stiffness"], mats["input_damping"]], axis=2)
    n_config, n, _ = M.shape
    al = s.alpha
    m_eff = M + (1.0 + al) * (s.gamma * dt * C + s.beta * dt * dt * K)
    try:
        inv = np.linalg.inv(m_eff)
    except np.linalg.LinAlgError:
        raise ParameterError("a configuration has a singular effective mass matrix") from None
    npad = padded_length(n)

    def pad(m: np.ndarray) -> np.ndarray:
        out = np.zeros((n_config, m.shape[2], npad))
        out[:, :, :n] = np.transpose(m, (0, 2, 1))
        return out

    PuT = pad(inv @ B)
    PsT = np.concatenate([pad(inv @ K), pad(inv @ C)], axis=1)
    PrT = pad(inv @ M) if al != 0.0 else np.zeros((n_config, 0, npad))
    coef = step_coefficients(s.beta, s.gamma, al, dt)
    return PuT, PsT, PrT, coef, npad


def _initial_states(mats, u0: np.ndarray, x0, v0, npad: int):
    """Padded (x, v, a, r), each (B, npad), with a = r from M a = F0 - C v0 - K x0."""
    M, C, K = mats["mass"], mats["damping"], mats["stiffness"]
    B = np.concatenate([mats["input_stiffness"], mats["input_damping"]], axis=2)
    n_config, n, _ = M.shape
    m = mats["input_stiffness"].shape[2]
    if isinstance(x0, str):
        if x0 != "static":
            raise ParameterError(f"x0 must be None, 'static' or an array, got {x0!r}")
        # quasi-static start x0 = K^-1 K0 y0(0) (the ride's time route for non-periodic roads)
        x = np.linalg.solve(K, (mats["input_stiffness"] @ u0[:m])[..., None])[..., 0]
    elif x0 is None:
        x = np.zeros((n_config, n))
    else:
        x = _per_config(x0, n_config, n, "x0")
    v = np.zeros((n_config, n)) if v0 is None else _per_config(v0, n_config, n, "v0")
    f = (B @ u0) - np.einsum("bij,bj->bi", C, v) - np.einsum("bij,bj->bi", K, x)
    a = np.linalg.solve(M, f[..., None])[..., 0]
    out = []
    for vec in (x, v, a, a.copy()):
        z = np.zeros((n_config, npad))
        z[:, :n] = vec
        out.append(z)
    return tuple(out)


def _highest_w2(M: np.ndarray, K: np.ndarray) -> np.ndarray:
    """The highest eigenvalue omega^2 of M^-1 K of every configuration, (B,).

    Only the configuration with the largest is used (:func:`_check_batch_time_step`), so
    the symmetric form is enough where it exists: for a symmetric K and a diagonal M
    (lumped masses, as assembled) the eigenvalues of D^-1/2 K D^-1/2 by ``eigvalsh``, 3
    times faster than the general ``eigvals`` of M^-1 K for 1,000 configurations of the
    13-DOF model (the same eigenvalues to rounding, 4e-15 relative measured); otherwise
    the general problem."""
    d = np.einsum("bii->bi", M)
    diagonal = np.count_nonzero(M) == np.count_nonzero(d)
    if diagonal and np.all(d > 0.0) and np.array_equal(K, np.swapaxes(K, 1, 2)):
        s = 1.0 / np.sqrt(d)
        return np.linalg.eigvalsh(K * s[:, :, None] * s[:, None, :])[:, -1]
    return np.linalg.eigvals(np.linalg.solve(M, K)).real.max(axis=1)


def _check_batch_time_step(mats, body_names, input_names, dt, s, f_interest_hz) -> list[str]:
    """Stability of every configuration (exact spectral radius) for conditionally stable
    schemes; accuracy warnings of :func:`check_time_step` for the configuration with the
    highest natural frequency (the other warnings do not depend on the configuration)."""
    M, C, K = mats["mass"], mats["damping"], mats["stiffness"]
    if not s.unconditionally_stable:
        for b in range(M.shape[0]):
            if spectral_radius(M[b], C[b], K[b], dt, s) > 1.0 + 1e-9:
                raise TimeStepError(
                    f"configuration {b}: dt = {dt:g} s is unstable for the {s.name} scheme "
                    f"(beta = {s.beta:g}, gamma = {s.gamma:g}); use a smaller dt"
                )
    worst = int(np.argmax(_highest_w2(M, K)))
    system = SystemMatrices(
        M[worst],
        C[worst],
        K[worst],
        mats["input_stiffness"][worst],
        mats["input_damping"][worst],
        tuple(body_names),
        tuple(input_names),
    )
    warns = check_time_step(system, dt, s, f_interest_hz)
    return [f"configuration {worst} (highest mode): {w}" for w in warns]


# ----------------------------------------------------------------------------- result
@dataclass(frozen=True)
class BatchRideMetrics:
    """ISO 2631-1 ride metrics of B configurations over one road, per configuration and body.

    Attributes
    ----------
    body_names : tuple of str
    n_samples : int
        Samples of the ride (every configuration).
    dt_s : float
    method : str
        Newmark scheme.
    weighting : str or None
        ISO 2631-1 weighting of a_w, VDV, MTVV (Table 1: Wk vertical, seat).
    tau_s : float
        Running r.m.s. integration time (clause 6.3.1).
    start_s : float
        Peak and r.m.s. of displacement and acceleration cover t >= start_s; the ISO metrics
        cover the whole ride.
    a_w_m_s2, vdv_m_s1_75, mtvv_m_s2, crest_factor, peak_m_s2 : ndarray, shape (B, n)
        Weighted r.m.s. (clause 6.1 eq. 1), VDV (6.3.2 eq. 5), MTVV (6.3.1 eq. 4), crest
        factor (6.2.1) and peak |a_w| of each configuration's bodies.
    peak_displacement_m, rms_displacement_m : ndarray, shape (B, n)
        Unweighted peak and r.m.s. of displacement [m].
    peak_acceleration_m_s2, rms_acceleration_m_s2 : ndarray, shape (B, n)
        Unweighted peak and r.m.s. of acceleration [m/s^2].
    warnings : tuple of str
        Time-step warnings.
    layout : str
        The kernel layout that ran (:func:`batch_ride_metrics`: ``"sparse"``, ``"lanes"``
        or ``"bodies"``).
    """

    body_names: tuple[str, ...]
    n_samples: int
    dt_s: float
    method: str
    weighting: str | None
    tau_s: float
    start_s: float
    a_w_m_s2: np.ndarray = field(repr=False)
    vdv_m_s1_75: np.ndarray = field(repr=False)
    mtvv_m_s2: np.ndarray = field(repr=False)
    crest_factor: np.ndarray = field(repr=False)
    peak_m_s2: np.ndarray = field(repr=False)
    peak_displacement_m: np.ndarray = field(repr=False)
    rms_displacement_m: np.ndarray = field(repr=False)
    peak_acceleration_m_s2: np.ndarray = field(repr=False)
    rms_acceleration_m_s2: np.ndarray = field(repr=False)
    warnings: tuple[str, ...] = ()
    layout: str = "lanes"

    @property
    def n_config(self) -> int:
        return int(self.peak_displacement_m.shape[0])

    @property
    def duration_s(self) -> float:
        """(N - 1) dt [s]."""
        return (self.n_samples - 1) * self.dt_s

    def _metric_names(self) -> tuple[str, ...]:
        return METRICS if self.weighting is not None else METRICS[5:]

    def metric(self, name: str) -> np.ndarray:
        """The (B, n) array of one metric (a :data:`METRICS` name)."""
        if name not in self._metric_names():
            raise ParameterError(
                f"unknown metric {name!r}; use one of {', '.join(self._metric_names())}"
            )
        return getattr(self, name)

    def row(self, index: int) -> dict[str, dict[str, float]]:
        """``{body: {metric: value}}`` of configuration ``index`` (the keys of
        :func:`wheelvib.analysis.streaming.simulate_summary`, without ``duration_s``)."""
        if not 0 <= index < self.n_config:
            raise ParameterError(f"configuration index {index} out of range 0..{self.n_config - 1}")
        return {
            b: {k: float(getattr(self, k)[index, j]) for k in self._metric_names()}
            for j, b in enumerate(self.body_names)
        }

    def to_dict(self) -> dict:
        """JSON-able: metadata and ``bodies{body: {metric: [value per configuration]}}``."""
        return {
            "n_config": self.n_config,
            "n_samples": self.n_samples,
            "duration_s": self.duration_s,
            "dt_s": self.dt_s,
            "method": self.method,
            "weighting": self.weighting,
            "tau_s": self.tau_s,
            "start_s": self.start_s,
            "warnings": list(self.warnings),
            "layout": self.layout,
            "bodies": {
                b: {k: getattr(self, k)[:, j].tolist() for k in self._metric_names()}
                for j, b in enumerate(self.body_names)
            },
        }


# ----------------------------------------------------------------------------- runs
class _BodyRun:
    """The batch in the body-lane layout: each configuration by the single-run fused
    kernel (``_batch_chunk``); ``wb`` and ``sb`` are ignored (every body is weighted and
    has its statistics; the caller blanks what was not asked for)."""

    def __init__(self, mats, dt, scheme, u0, x0, v0, sos, window, weighted, wb, sb=None):
        n_config = mats["mass"].shape[0]
        self.PuT, self.PsT, self.PrT, self.coef, npad = _step_maps(mats, dt, scheme)
        self.xs = _initial_states(mats, u0, x0, v0, npad)
        self.metric_state = new_metric_state(npad, sos.shape[0], window, weighted, lead=(n_config,))

    def advance(self, Y, Yd, start, sos, stat_from):
        _batch_compiled(
            self.PuT, self.PsT, self.PrT, self.coef, Y, Yd, start, *self.xs, sos,
            *self.metric_state, stat_from,
        )  # fmt: skip

    def finite(self) -> np.ndarray:
        return np.all(np.isfinite(np.concatenate(self.xs, axis=1)), axis=1)

    def n_stat(self) -> int:
        return int(self.metric_state[3][0, I_STAT])

    def ist_shared(self) -> np.ndarray:
        return self.metric_state[3][0]

    def state_of(self, b: int):
        return self.metric_state[2][b], self.metric_state[3][b]

    def acc_all(self) -> np.ndarray:
        """Every configuration's accumulators, (N_ACC, npad, B) (a view)."""
        return np.moveaxis(self.metric_state[2], 0, -1)


def _to_lanes(arr: np.ndarray, n_blocks: int, width: int = LANES) -> np.ndarray:
    """(B', ...) with B' = n_blocks width -> (n_blocks, ..., width), contiguous."""
    out = arr.reshape((n_blocks, width) + arr.shape[1:])
    return np.ascontiguousarray(np.moveaxis(out, 1, -1))


#: Fewest configurations for which the default layout (``layout=None``) is ``"auto"``
#: (the sparse factor where it applies) and the sparse blocks are 64 lanes wide: below it
#: the dense lanes are faster (measured: 16 configurations 120 against 88 ns per
#: configuration-step of CPU, 100 in blocks of 64 69 against 82; one thread, two bodies).
SPARSE_MIN_CONFIGS = 48


def sparse_block_width(n_config: int) -> tuple[int, int]:
    """(blocks, lanes) of the sparse layout for ``n_config`` configurations: blocks of
    :data:`~wheelvib.analysis.step.SPARSE_LANES` (64) from :data:`SPARSE_MIN_CONFIGS` on,
    else of SPARSE_LANES_SMALL (16: less padding); the last block padded with copies of
    the last configuration. The width does not change a configuration's numbers
    (:func:`wheelvib.analysis.step._sparse_solver`)."""
    width = SPARSE_LANES if n_config >= SPARSE_MIN_CONFIGS else SPARSE_LANES_SMALL
    return -(-n_config // width), width


class _LaneRun:
    """The batch in the configuration-lane layout (:func:`_lanes_core`): the
    configurations padded to a multiple of the block width (copies of the last one,
    dropped from the results), a block of them side by side, the blocks in parallel. With
    the dense maps (``layout="lanes"``) the width is LANES; with the sparse record
    (``sparse=``, ``layout="sparse"``) :func:`sparse_block_width`."""

    def __init__(
        self, mats, dt, scheme, u0, x0, v0, sos, window, weighted, wb, sb=None, sparse=None
    ):
        n_config, n, _ = mats["mass"].shape
        self.n_config = n_config
        if sparse is None:
            nb, width = -(-n_config // LANES), LANES
        else:
            nb, width = sparse_block_width(n_config)
        self.n_blocks, self.width = nb, width
        pad = nb * width - n_config

        def lanes(arr: np.ndarray) -> np.ndarray:
            if pad:
                arr = np.concatenate([arr, np.repeat(arr[-1:], pad, axis=0)])
            return _to_lanes(arr, nb, width)

        if sparse is None:
            PuT, PsT, PrT, self.coef, npad = _step_maps(mats, dt, scheme)
            self.PuT, self.PsT = lanes(PuT[..., :n]), lanes(PsT[..., :n])
            self.PrT = lanes(PrT[..., :n]) if scheme.alpha != 0.0 else np.zeros((nb, 0, n, LANES))
            self.SI, self.SN = np.zeros((0, 2), np.int64), np.zeros(4, np.int64)
            self.SV = np.zeros((nb, 0, width))
        else:
            self.coef = step_coefficients(scheme.beta, scheme.gamma, scheme.alpha, dt)
            npad = padded_length(n)
            self.PuT = self.PsT = self.PrT = np.zeros((nb, 0, n, width))
            self.SI, self.SN, self.SV = sparse.index, sparse.counts, lanes(sparse.values)
        xs = _initial_states(mats, u0, x0, v0, npad)
        self.xs = tuple(lanes(z[..., :n]) for z in xs)
        self.wb = wb if weighted else np.zeros(0, np.int64)
        self.sb = np.arange(n, dtype=np.int64) if sb is None else sb
        nw = self.wb.size
        self.zf = np.zeros((nb, sos.shape[0], 2, nw, width))
        self.ring = np.zeros((nb, window if weighted else 1, nw, width))
        self.acc = np.zeros((nb, N_ACC, n, width))
        self.acc[:, W_WINMAX] = -math.inf
        self.ist = np.zeros((nb, N_IST), dtype=np.int64)

    def advance(self, Y, Yd, start, sos, stat_from):
        _lanes_compiled(
            self.PuT, self.PsT, self.PrT, self.SI, self.SN, self.SV, self.coef, Y, Yd, start,
            *self.xs, sos, self.wb, self.sb, self.zf, self.ring, self.acc, self.ist, stat_from,
        )  # fmt: skip

    def finite(self) -> np.ndarray:
        ok = np.all(np.isfinite(np.concatenate(self.xs, axis=1)), axis=1)  # (nb, width)
        return ok.reshape(-1)[: self.n_config]

    def n_stat(self) -> int:
        return int(self.ist[0, I_STAT])

    def ist_shared(self) -> np.ndarray:
        return self.ist[0]

    def state_of(self, b: int):
        blk, q = divmod(b, self.width)
        return self.acc[blk, :, :, q], self.ist[blk]

    def acc_all(self) -> np.ndarray:
        """Every configuration's accumulators, (N_ACC, n, B) (a copy; padding dropped)."""
        acc = np.moveaxis(self.acc, 0, -2)  # (N_ACC, n, nb, width)
        return acc.reshape(acc.shape[:2] + (-1,))[:, :, : self.n_config]


def _body_indices(names: Sequence[str] | None, body_names, field: str) -> np.ndarray:
    """Sorted indices of ``names`` among ``body_names`` (every body for None); an unknown
    name is refused with the field that gave it."""
    if names is None:
        return np.arange(len(body_names), dtype=np.int64)
    if isinstance(names, str):
        names = [names]
    unknown = [b for b in names if b not in body_names]
    if unknown:
        raise ParameterError(
            f"unknown bodies {unknown} in {field}=; the model's bodies are {list(body_names)}"
        )
    return np.array(sorted({body_names.index(b) for b in names}), dtype=np.int64)


#: The layouts of :func:`batch_ride_metrics`.
LAYOUTS = ("auto", "sparse", "lanes", "bodies")


def _choose_layout(layout: str | None, mats, dt: float, scheme: NewmarkScheme, structure):
    """(layout that runs, sparse record or None) for the ``layout`` asked for (None: the
    default, ``"auto"`` from :data:`SPARSE_MIN_CONFIGS` configurations with numba, else
    ``"lanes"``)."""
    if layout is None:
        big = mats["mass"].shape[0] >= SPARSE_MIN_CONFIGS
        layout = "auto" if big and NUMBA_AVAILABLE else "lanes"
    if layout in ("lanes", "bodies"):
        return layout, None
    sparse = _sparse_maps(mats, dt, scheme, structure)
    if sparse is not None:
        return "sparse", sparse
    if layout == "sparse":
        raise ParameterError(
            "layout='sparse' needs a symmetric positive definite effective mass matrix "
            "M + (1 + alpha)(gamma dt C + beta dt^2 K) in every configuration; use "
            "layout='lanes' (dense maps) for these matrices"
        )
    return "lanes", None


def _sparse_maps(mats, dt: float, scheme: NewmarkScheme, structure=None):
    """The sparse step record of the stack (:func:`wheelvib.analysis.step.sparse_step_maps`),
    or None where the factor does not apply."""
    return sparse_step_maps(
        mats["mass"], mats["damping"], mats["stiffness"], mats["input_stiffness"],
        mats["input_damping"], scheme.beta, scheme.gamma, scheme.alpha, dt,
        pattern=structure,
    )  # fmt: skip


# ----------------------------------------------------------------------------- public API
def batch_ride_metrics(
    systems: SystemStack | Sequence[SystemMatrices | Model] | SystemMatrices | Model,
    chunks: Iterable[WheelInputs],
    method: str | NewmarkScheme = "average",
    weighting: str | None = "Wk",
    x0=None,
    v0=None,
    tau_s: float = 1.0,
    start_s: float = 0.0,
    check: bool = True,
    f_interest_hz: float = 30.0,
    progress=None,
    bodies: Sequence[str] | None = None,
    layout: str | None = None,
    unweighted_bodies: Sequence[str] | None = None,
    structure: np.ndarray | None = None,
) -> BatchRideMetrics:
    """ISO 2631-1 metrics of B configurations ridden over the same road, in one kernel call.

    Parameters
    ----------
    systems : SystemStack or sequence of SystemMatrices/Model
        The configurations (:func:`stacked_matrices`): anything that changes M, C, K, K0,
        C0; all share the bodies and inputs.
    chunks : iterable of WheelInputs
        Consecutive chunks of the road's wheel inputs (e.g.
        :func:`wheelvib.ride.iter_road_inputs`, :func:`wheelvib.excitation.wheels.
        iter_event_inputs`, :func:`wheelvib.analysis.streaming.split_inputs`), shared by all
        configurations; read once.
    method : str or NewmarkScheme
        Newmark scheme (:func:`wheelvib.analysis.newmark.get_scheme`).
    weighting : str or None
        ISO 2631-1 weighting of the accelerations (None: peaks and r.m.s. only).
    x0 : None, "static" or array_like of shape (n,) or (B, n)
        Initial displacement [m]: rest (None), the quasi-static state K^-1 K0 y0(0) of each
        configuration (``"static"``, the start of the ride's time route for non-periodic
        roads, :func:`wheelvib.ride.initial_state`), or given.
    v0 : None or array_like of shape (n,) or (B, n)
        Initial velocity [m/s] (rest by default).
    tau_s : float
        Running r.m.s. integration time of the MTVV [s] (ISO 2631-1 clause 6.3.1: 1 s).
    start_s : float
        Peak and r.m.s. of x and a from this time on.
    check : bool
        Time-step check (:func:`_check_batch_time_step`); divergence of any configuration
        is reported in any case.
    f_interest_hz : float
        Highest frequency of interest of the accuracy check.
    progress : callable, optional
        ``progress(done_samples, total_samples)`` after each chunk (total 0 when the chunks
        do not say, i.e. have no ``n_samples`` attribute).
    bodies : sequence of str, optional
        Bodies whose weighted metrics (a_w, VDV, MTVV, crest factor, peak |a_w|) are
        computed; the others' are NaN (their weighting filter does not run). Default: every
        body. The unweighted peaks and r.m.s. cover every body in any case.
    unweighted_bodies : sequence of str, optional
        Bodies whose unweighted peaks and r.m.s. of displacement and acceleration are
        computed; the others' are NaN (their statistics are not gathered: about 15 % of a
        sparse block's step). Default: every body. A sweep passes the bodies of its
        ``<body>_rms_acceleration`` outputs.
    layout : {None, "auto", "sparse", "lanes", "bodies"}
        ``"sparse"``: 64 configurations side by side in the vector lanes (16 for fewer
        than :data:`SPARSE_MIN_CONFIGS`), the step's solve by the sparse LDL^T factor of
        M_eff (:func:`wheelvib.analysis.step.solve_sparse`; a ParameterError where it does
        not apply: M_eff not symmetric positive definite); ``"lanes"``: LANES
        configurations side by side with the dense step maps (:func:`_lanes_core`);
        ``"bodies"``: each configuration by the single-run fused kernel (one lane per body,
        :func:`wheelvib.analysis.fused._fused_core`); ``"auto"``: ``"sparse"`` where it
        applies to every configuration, else ``"lanes"``; None (default): ``"auto"`` from
        SPARSE_MIN_CONFIGS configurations when numba is installed, else ``"lanes"``.
        ``"lanes"`` and ``"bodies"`` give the same numbers bit for bit (tested);
        ``"sparse"`` adds other sums and equals them to round-off (tested to 5e-12), and a
        configuration's sparse numbers do not depend on the other configurations of the
        call given ``structure`` (tested bit for bit). So a caller that needs a row's numbers
        independent of the rows it is batched with fixes the layout (the sweep does: once
        per sweep, from its row count) and passes ``structure``. The layout that ran is the
        result's ``layout``.
    structure : ndarray of bool, shape (n, n), optional
        The entries of M_eff that any configuration of the model may have nonzero
        (:func:`wheelvib.model.assembly.structural_pattern`): the sparse factor's
        elimination order comes from it joined with the configurations' own nonzeros.
        Without it, a link whose stiffness and damping are both zero in every configuration
        of the call changes the order, and so the last bits of every number.

    Returns
    -------
    BatchRideMetrics
        Each configuration's row equals a single run of :func:`wheelvib.analysis.fused.
        fused_summary` with its matrices (tested to 1e-12) and the reference simulate +
        :func:`wheelvib.comfort.metrics.evaluate` (tested to 1e-6).

    Examples
    --------
    >>> from wheelvib.analysis.batch import stack_systems
    >>> from wheelvib.ride import iter_road_inputs
    >>> stack = stack_systems(model, {"k7.stiffness_n_per_m": np.linspace(2e4, 6e4, 1000)})
    >>> road = iter_road_inputs(model, "joints:width=0.02,spacing=0.3", 1.0, 10.0, 0.001)
    >>> res = batch_ride_metrics(stack, road, x0="static")            # doctest: +SKIP
    >>> res.a_w_m_s2[:, res.body_names.index("pelvis")]                # doctest: +SKIP
    """
    mats, body_names, input_names = stacked_matrices(systems)
    scheme = get_scheme(method)
    n_config, n = mats["mass"].shape[0], len(body_names)
    if not math.isfinite(float(start_s)):
        raise ParameterError(f"start_s must be finite, got {start_s!r}")
    if layout is not None and layout not in LAYOUTS:
        raise ParameterError(f"layout must be one of {', '.join(LAYOUTS)}, got {layout!r}")
    wb = _body_indices(bodies, body_names, "bodies")
    sb = _body_indices(unweighted_bodies, body_names, "unweighted_bodies")
    total = int(getattr(chunks, "n_samples", 0) or 0)
    names_holder = SystemMatrices(
        mats["mass"][0],
        mats["damping"][0],
        mats["stiffness"][0],
        mats["input_stiffness"][0],
        mats["input_damping"][0],
        body_names,
        input_names,
    )
    if not NUMBA_AVAILABLE:
        warn_fallback()
    warns: list[str] = []
    run = None
    next_time = None
    done = 0
    for chunk in chunks:
        if run is None:
            dt = chunk.dt_s
            if check:
                warns = _check_batch_time_step(
                    mats, body_names, input_names, dt, scheme, f_interest_hz
                )
            fs = 1.0 / dt
            window = window_samples(tau_s, fs)
            sos = weighting_sections(weighting, fs)
            u0 = np.concatenate([chunk.displacement_m[0], chunk.velocity_m_s[0]])
            ran, sparse = _choose_layout(layout, mats, dt, scheme, structure)
            make = _BodyRun if ran == "bodies" else _LaneRun
            args = (mats, dt, scheme, u0, x0, v0, sos, window, weighting is not None, wb)
            run = make(*args, sb=sb, sparse=sparse) if sparse is not None else make(*args, sb=sb)
            start = 1
        else:
            start = 0
        check_chunk(chunk, names_holder, dt, next_time)
        Y = np.ascontiguousarray(chunk.displacement_m, dtype=float)
        Yd = np.ascontiguousarray(chunk.velocity_m_s, dtype=float)
        stat_from = int(np.searchsorted(np.asarray(chunk.time_s), float(start_s), side="left"))
        run.advance(Y, Yd, start, sos, stat_from)
        next_time = float(chunk.time_s[-1]) + dt
        done += Y.shape[0]
        if progress is not None:
            progress(done, total)
    if run is None:
        raise InputDataError("no input chunks were given")
    bad = np.flatnonzero(~run.finite())
    if bad.size:
        raise TimeStepError(
            f"configuration {int(bad[0])} diverged (non-finite response) with dt = {dt:g} s "
            f"and the {scheme.name} scheme ({bad.size} of {n_config} configurations)"
        )
    if weighting is not None and done < window:
        raise InputDataError(
            f"record of {done} samples is shorter than the running r.m.s. window "
            f"({window} samples, tau = {tau_s:g} s)"
        )
    if run.n_stat() == 0:
        raise ParameterError(f"no samples at or after start_s = {float(start_s):g} s")
    # every configuration at once: the accumulators as (n, B) arrays, through the same
    # elementwise expressions as one configuration's (accumulators_from_state, finalize),
    # so each value is the one a per-configuration loop gives (the ist counters are
    # shared: every configuration saw the same samples)
    fa: FusedAccumulators = accumulators_from_state(
        run.acc_all(), run.ist_shared(), n, done, window
    )
    per = finalize(fa, fs, weighting is not None)
    # a writable C-order copy always (ascontiguousarray would hand back the read-only
    # broadcast view where v.T is contiguous already: the bodies layout)
    values = {k: np.array(np.broadcast_to(v.T, (n_config, n)), order="C") for k, v in per.items()}
    if weighting is not None and wb.size < n:
        skipped = np.setdiff1d(np.arange(n), wb)
        for k in METRICS[:5]:
            values[k][:, skipped] = math.nan
    if sb.size < n:
        skipped = np.setdiff1d(np.arange(n), sb)
        for k in METRICS[5:]:
            values[k][:, skipped] = math.nan
    nan = np.full((n_config, n), math.nan)
    return BatchRideMetrics(
        body_names=tuple(body_names),
        n_samples=done,
        dt_s=float(dt),
        method=scheme.name,
        weighting=weighting,
        tau_s=float(tau_s),
        start_s=float(start_s),
        a_w_m_s2=values.get("a_w_m_s2", nan),
        vdv_m_s1_75=values.get("vdv_m_s1_75", nan),
        mtvv_m_s2=values.get("mtvv_m_s2", nan),
        crest_factor=values.get("crest_factor", nan),
        peak_m_s2=values.get("peak_m_s2", nan),
        peak_displacement_m=values["peak_displacement_m"],
        rms_displacement_m=values["rms_displacement_m"],
        peak_acceleration_m_s2=values["peak_acceleration_m_s2"],
        rms_acceleration_m_s2=values["rms_acceleration_m_s2"],
        warnings=tuple(warns),
        layout=ran,
    )
