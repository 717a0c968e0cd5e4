"""The one compiled Newmark/HHT-alpha step: coefficient record, predictor, solve, corrector.

Every compiled time loop of wheelvib (:func:`wheelvib.analysis.fast._newmark_loop`, the fused
step + weighting + metrics kernel :func:`wheelvib.analysis.fused._fused_core`, the contact
loop :func:`wheelvib.analysis.contact._contact_loop` and, through the fused kernel, the
batch of :mod:`wheelvib.analysis.batch_time`) is composed of the functions of this module;
the step's arithmetic is written here only (``tests/test_architecture.py`` checks it). The
textbook displacement form :func:`wheelvib.analysis.newmark.newmark_integrate` (seed paper
eqs. 19-27) stays separate, as the independent check.

The scheme (acceleration or predictor-corrector form)
-----------------------------------------------------
Seed paper ("A novel thirteen-degree-of-freedom model employing the Newmark method with
varied wheel inputs ..."), eqs. (15)-(20): the Newmark integrals give

    v_{n+1} = v_n + (1 - gamma) dt a_n + gamma dt a_{n+1}                       (eq. 17)
    x_{n+1} = x_n + dt v_n + dt^2 (1/2 - beta) a_n + beta dt^2 a_{n+1}          (eq. 20)

so, with the *predictors* (the terms known at t_n)

    x~ = x_n + dt v_n + dt^2 (1/2 - beta) a_n,    v~ = v_n + dt (1 - gamma) a_n,

the *correctors* are x_{n+1} = x~ + beta dt^2 a_{n+1}, v_{n+1} = v~ + gamma dt a_{n+1}.
Put into the equation of motion at t_{n+1} (eq. 8; for HHT-alpha, Hilber, Hughes & Taylor
1977, the elastic, damping and load terms are weighted (1 + alpha) at t_{n+1} and -alpha
at t_n) they give one linear *solve* per step for the new acceleration,

    M_eff a_{n+1} = (1 + alpha) (F_{n+1} - C v~ - K x~) - alpha M r_n,
    M_eff = M + (1 + alpha) (gamma dt C + beta dt^2 K),

r_n = M^-1 (F_n - C v_n - K x_n) being the acceleration in equilibrium with the state; the
HHT equation gives r_{n+1} = (a_{n+1} + alpha r_n) / (1 + alpha) (r = a for alpha = 0).
This is algebraically the displacement form of eqs. (21)-(27) (where eq. (25)'s inverse
multiplies the whole right-hand side: README "Errata", item 4). The base-excited load is
F = K0 y0 + C0 y0' (eq. 35), folded into the precomputed map P_u = M_eff^-1 [K0 C0].

The coefficient record
----------------------
:func:`step_coefficients` builds, from (beta, gamma, alpha, dt), the float64 array the
compiled loops read, its entries named by the ``STEP_*`` indices:

=============  =======================  ==========================================
index          value                    role
=============  =======================  ==========================================
STEP_DT        dt                       x~ (eq. 20, the dt v_n term)
STEP_CX        dt^2 (1/2 - beta)        x~ (eq. 20, the a_n term)
STEP_CV        dt (1 - gamma)           v~ (eq. 17, the a_n term)
STEP_BX        beta dt^2                corrector of x (eq. 20)
STEP_GV        gamma dt                 corrector of v (eq. 17)
STEP_ONEP      1 + alpha                HHT weight of t_{n+1}
STEP_ALPHA     alpha                    HHT weight of t_n (0: plain Newmark)
=============  =======================  ==========================================

The precomputed maps
--------------------
Transposed and zero-padded to npad lanes (the body count rounded up to a multiple of
:data:`BLOCK` = 16, :func:`padded_length`), so that the solve is an update of independent
lanes (one lane per body): ``PuT`` (2 p, npad) rows of P_u, ``PsT`` (2 n, npad) =
[P_x^T; P_v^T] with P_x = M_eff^-1 K, P_v = M_eff^-1 C, ``PrT`` (n, npad) = P_r^T,
P_r = M_eff^-1 M, for HHT-alpha and (0, npad) for plain Newmark; state vectors of length
npad. Per lane the solve adds the column pairs (- P_x x~_j - P_v v~_j, two multiply-adds;
the inputs likewise) in order into two sums, one of the even and one of the odd columns
(two independent chains of multiply-adds, half as long as one), holding the 16 lanes of a
block in four register tuples of four while it adds them.

Why the step was slow (0.29 us for ~440 multiply-adds)
------------------------------------------------------
Measured on the 13-DOF model (``benchmarks/speed.py``, ``kernel.inspect_asm``,
``inspect_llvm``): (1) every step called numba's NRT_incref/NRT_decref (atomic reference
counts) several times: numba's IR inlining (``inline="always"``) binds each array argument
of a helper to a new variable, and where a helper held an ``if`` (the HHT branch of the
solve and of the finish, the force/base branch of the input terms, the output selection,
and the ZeroDivisionError check numba puts on every float division) the decrement landed in
another block than the increment, where numba's reference-count pruning cannot pair them.
The helpers hold no ``if`` now (plain Newmark is HHT with alpha = 0: PrT without rows, a
factor 1 + alpha = 1 and r_{n+1} = a_{n+1} exactly; a force input is U2 = 0) and the kernels
use numpy's error model (x / 0 = inf, no exception branch), so no reference count is
touched inside the loop. (2) The solve was not vectorised: with the SLP vectoriser off
(numba's default) and every term added through memory (``an[i] -= ...``, arrays that LLVM
must assume overlap) the loop vectoriser emitted runtime alias checks and scalar
remainders for each of the six short lane loops of a step. The accumulators are register
tuples now and every wheelvib kernel compiles with SLP on (:mod:`wheelvib.jit`).

The configuration-lane helpers
------------------------------
:func:`solve_lanes` is the solve for :data:`LANES` (4) configurations side by side: arrays
(n, LANES) and maps (columns, n, LANES), the configuration the last, contiguous index, so
that each multiply-add is one 4-wide AVX2 instruction over four independent configurations;
the predictor, corrector and finish being elementwise, the batch runs :func:`predict`,
:func:`correct` and :func:`finish` themselves over the flattened (n LANES) state. Every lane
adds the same terms in the same order and the same two sums as :func:`solve`, so each
configuration is bit for bit its single-configuration step (tested). The solve keeps its
accumulators in registers (tuples, not arrays: numba cannot tell LLVM that arrays do not
overlap) for four rows at a time, so each x~_j, v~_j is loaded once per four rows.

Why a lane layout measured slower before (``benchmarks/layout.py``): (1) numba compiles with
the SLP vectoriser off, and with a constant lane count the lane loops are unrolled, so only
SLP could pack them: the code was scalar; (2) every term was added to the result through
memory (``an[t] -= ...``: three loads and a store per multiply-add); (3) the benchmark timed
the state terms alone, repeated with x~, v~ fixed, which is a throughput measurement. A real
step is a chain (predictor -> solve -> corrector -> next predictor) that one configuration's
16 body lanes cannot overlap; four independent configurations in the lanes can.

One schedule, four layouts
--------------------------
The order of the sums is written once, :func:`_column_sums`: a function that returns the
inlined schedule (inputs, then state; even columns into e, odd into o, a last odd column
into e) over two column helpers, one per layout: 16 body lanes of one configuration
(``_in16``/``_st16``: x~_j broadcast to four register tuples of four lanes), one body
lane (``_in1``/``_st1``, the remainder lanes), four rows of LANES configurations
(``_in_rows4``/``_st_rows4``: x~_j a vector of the configurations, loaded once for the
four rows) and one row (``_in_row1``/``_st_row1``). The helpers are closed over (numba
dispatchers, constants of the compiled schedule), so the compiled loops are those of the
schedule written out: the configuration-lane kernel's assembly is instruction for
instruction that of the written-out ``_rows4`` before, and every layout stays bit for bit
the others' (tests/analysis/test_batch_time.py). Changing the order of the sums is one
edit here, for every layout at once.

Index arithmetic. The second map row of a column pair, ``n + j`` (``p + j`` for the
inputs), is formed in unsigned integers: numba's negative-index wraparound (a shift, a
mask and an add per index, and registers for them, in the innermost loop) applies to
signed indices only, and LLVM cannot prove a sum with the run-time n non-negative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wheelvib.jit import njit_inline

__all__ = [
    "BLOCK",
    "LANES",
    "N_STEP",
    "STEP_ALPHA",
    "STEP_BX",
    "STEP_CV",
    "STEP_CX",
    "STEP_DT",
    "STEP_GV",
    "SPARSE_LANES",
    "SPARSE_LANES_SMALL",
    "STEP_ONEP",
    "SparseStepMaps",
    "correct",
    "correct_predict",
    "finish",
    "factor_solve",
    "predict",
    "padded_length",
    "solve",
    "solve_lanes",
    "solve_sparse",
    "solve_sparse_small",
    "sparse_step_maps",
    "step_coefficients",
]

#: Entries of the coefficient record (module docstring table).
STEP_DT, STEP_CX, STEP_CV, STEP_BX, STEP_GV, STEP_ONEP, STEP_ALPHA = range(7)
N_STEP = 7


def step_coefficients(beta: float, gamma: float, alpha: float, dt: float) -> np.ndarray:
    """The coefficient record of one scheme and time step (module docstring table).

    Parameters
    ----------
    beta, gamma : float
        Newmark parameters (seed paper eqs. 15-16).
    alpha : float
        HHT-alpha parameter (0 for plain Newmark; -1/3 <= alpha <= 0).
    dt : float
        Time step [s].

    Returns
    -------
    ndarray, shape (N_STEP,)
    """
    c = np.empty(N_STEP)
    c[STEP_DT] = dt
    c[STEP_CX] = dt * dt * (0.5 - beta)
    c[STEP_CV] = dt * (1.0 - gamma)
    c[STEP_BX] = beta * dt * dt
    c[STEP_GV] = gamma * dt
    c[STEP_ONEP] = 1.0 + alpha
    c[STEP_ALPHA] = alpha
    return c


# ----------------------------------------------------------------------------- padding
#: Lanes of one block of the single-configuration solve (:func:`solve`): four AVX2
#: registers of float64. The padded length ``npad`` of the maps and state vectors is a
#: multiple of it (:func:`padded_length`).
BLOCK = 16


def padded_length(n: int) -> int:
    """The padded lane count of an n-body model: n rounded up to a multiple of BLOCK."""
    return BLOCK * ((int(n) + BLOCK - 1) // BLOCK)


# ----------------------------------------------------------------------------- predictor
# The helpers hold no ``if``: a conditional inside a helper that numba inlines
# (``inline="always"``) makes the array arguments' reference counts live across the
# branch, and numba's reference-count pruning then leaves calls to NRT_incref/NRT_decref
# (atomic operations) in every step (module docstring, "Why the step was slow").
@njit_inline
def predict(c, x, v, a, xt, vt, an):  # pragma: no cover - compiled
    """Predictors x~, v~ (seed paper eqs. 17, 20 without the a_{n+1} terms) into ``xt``,
    ``vt``. Any lane layout (elementwise). ``an`` is not read (the solve writes every
    lane of it)."""
    dt = c[STEP_DT]
    cx = c[STEP_CX]
    cv = c[STEP_CV]
    for i in range(x.shape[0]):
        xt[i] = x[i] + dt * v[i] + cx * a[i]
        vt[i] = v[i] + cv * a[i]


# ----------------------------------------------------------------------------- solve
@njit_inline
def _add4(s, g):  # pragma: no cover - compiled
    return (s[0] + g[0], s[1] + g[1], s[2] + g[2], s[3] + g[3])


@njit_inline
def _sub4(s, g):  # pragma: no cover - compiled
    return (s[0] - g[0], s[1] - g[1], s[2] - g[2], s[3] - g[3])


@njit_inline
def _mul4(s, f):  # pragma: no cover - compiled
    return (s[0] * f, s[1] * f, s[2] * f, s[3] * f)


@njit_inline
def _addpair4(s, P, o, j, i, u, w):  # pragma: no cover - compiled
    """(s + P[j, i:i+4] u) + P[o + j, i:i+4] w: one column pair of :func:`solve`, four
    lanes, as two multiply-adds on the sum."""
    oj = np.uint64(o) + np.uint64(j)
    return (
        (s[0] + P[j, i] * u) + P[oj, i] * w,
        (s[1] + P[j, i + 1] * u) + P[oj, i + 1] * w,
        (s[2] + P[j, i + 2] * u) + P[oj, i + 2] * w,
        (s[3] + P[j, i + 3] * u) + P[oj, i + 3] * w,
    )


@njit_inline
def _subpair4(s, P, o, j, i, x, v):  # pragma: no cover - compiled
    """(s - P[j, i:i+4] x) - P[o + j, i:i+4] v (:func:`_addpair4`)."""
    oj = np.uint64(o) + np.uint64(j)
    return (
        (s[0] - P[j, i] * x) - P[oj, i] * v,
        (s[1] - P[j, i + 1] * x) - P[oj, i + 1] * v,
        (s[2] - P[j, i + 2] * x) - P[oj, i + 2] * v,
        (s[3] - P[j, i + 3] * x) - P[oj, i + 3] * v,
    )


@njit_inline
def _hht4(PrT, r, alpha, i, s):  # pragma: no cover - compiled
    """s - sum_j P_r[j, i:i+4] (alpha r_j), j in order (no rows: plain Newmark)."""
    for j in range(PrT.shape[0]):
        rj = alpha * r[j]
        s = (
            s[0] - PrT[j, i] * rj,
            s[1] - PrT[j, i + 1] * rj,
            s[2] - PrT[j, i + 2] * rj,
            s[3] - PrT[j, i + 3] * rj,
        )
    return s


@njit_inline
def _store4(an, i, s):  # pragma: no cover - compiled
    an[i] = s[0]
    an[i + 1] = s[1]
    an[i + 2] = s[2]
    an[i + 3] = s[3]


def _column_sums(inputs, state):
    """The solve's schedule of sums, written once for every layout: ``inputs`` and
    ``state`` add one column (input pair, state pair) to a set of accumulators (a tuple of
    4-lane tuples, or one float), and this schedule calls them in the order of
    :func:`solve`: the even columns j into one sum e, the odd into o (a last odd column into
    e), inputs first, then the state. Returns (e, o). The layouts differ only in the column
    helpers: 16 body lanes of one configuration (:func:`_in16`, :func:`_st16`), one
    body lane (:func:`_in1`, :func:`_st1`), four rows of LANES configurations
    (:func:`_in_rows4`, :func:`_st_rows4`) or one row (:func:`_in_row1`,
    :func:`_st_row1`). Each helper is a compile-time constant of the returned function
    (a closure over numba dispatchers, inlined like every helper here), so the compiled
    code is that of the schedule written out for each layout."""

    @njit_inline
    def sums(PuT, PsT, U, U2, k, xt, vt, i, zero, n):  # pragma: no cover - compiled
        p = U.shape[1]
        e = zero
        o = zero
        for h in range(p // 2):
            j = 2 * h
            e = inputs(e, PuT, p, n, U[k, j], U2[k, j], j, i)
            o = inputs(o, PuT, p, n, U[k, j + 1], U2[k, j + 1], j + 1, i)
        for j in range(2 * (p // 2), p):
            e = inputs(e, PuT, p, n, U[k, j], U2[k, j], j, i)
        for h in range(n // 2):
            j = 2 * h
            e = state(e, PsT, n, xt, vt, j, i)
            o = state(o, PsT, n, xt, vt, j + 1, i)
        for j in range(2 * (n // 2), n):
            e = state(e, PsT, n, xt, vt, j, i)
        return e, o

    return sums


@njit_inline
def _in1(e, P, p, n, u, w, j, i):  # pragma: no cover - compiled
    """Input column pair j of body lane i onto the sum e (:func:`_addpair4`, one lane)."""
    return (e + P[j, i] * u) + P[np.uint64(p) + np.uint64(j), i] * w


@njit_inline
def _st1(e, P, n, xt, vt, j, i):  # pragma: no cover - compiled
    """State column pair j of body lane i off the sum e (:func:`_subpair4`, one lane)."""
    return (e - P[j, i] * xt[j]) - P[np.uint64(n) + np.uint64(j), i] * vt[j]


@njit_inline
def _in16(e, P, p, n, u, w, j, i):  # pragma: no cover - compiled
    """Input column pair j of body lanes i .. i + 15 onto the four sums e."""
    return (
        _addpair4(e[0], P, p, j, i, u, w),
        _addpair4(e[1], P, p, j, i + 4, u, w),
        _addpair4(e[2], P, p, j, i + 8, u, w),
        _addpair4(e[3], P, p, j, i + 12, u, w),
    )


@njit_inline
def _st16(e, P, n, xt, vt, j, i):  # pragma: no cover - compiled
    """State column pair j of body lanes i .. i + 15 off the four sums e (x~_j, v~_j
    broadcast)."""
    x = xt[j]
    v = vt[j]
    return (
        _subpair4(e[0], P, n, j, i, x, v),
        _subpair4(e[1], P, n, j, i + 4, x, v),
        _subpair4(e[2], P, n, j, i + 8, x, v),
        _subpair4(e[3], P, n, j, i + 12, x, v),
    )


_sums1 = _column_sums(_in1, _st1)
_sums16 = _column_sums(_in16, _st16)
_Z4 = (0.0, 0.0, 0.0, 0.0)
_Z16 = (_Z4, _Z4, _Z4, _Z4)


@njit_inline
def _lane1(PuT, PsT, PrT, U, U2, k, xt, vt, r, onep, alpha, i):  # pragma: no cover - compiled
    """Lane i of :func:`solve` alone, the same terms in the same order (the lanes after
    the blocks of 16)."""
    e, o = _sums1(PuT, PsT, U, U2, k, xt, vt, i, 0.0, PsT.shape[0] // 2)
    s = (e + o) * onep
    for j in range(PrT.shape[0]):
        s = s - PrT[j, i] * (alpha * r[j])
    return s


@njit_inline
def _block16(PuT, PsT, U, U2, k, xt, vt, i):  # pragma: no cover - compiled
    """Input and state terms of lanes i .. i + 15 (:func:`solve`): even columns into
    e0 .. e3, odd columns into o0 .. o3 (two independent chains of additions, half as
    long as one), a last odd column into the even sums (:func:`_column_sums`); returns
    e + o, four lanes a tuple."""
    e, o = _sums16(PuT, PsT, U, U2, k, xt, vt, i, _Z16, PsT.shape[0] // 2)
    return _add4(e[0], o[0]), _add4(e[1], o[1]), _add4(e[2], o[2]), _add4(e[3], o[3])


@njit_inline
def solve(PuT, PsT, PrT, c, U, U2, k, xt, vt, r, an):  # pragma: no cover - compiled
    """The step's linear solve: an = M_eff^-1 [(1 + alpha)(F_{n+1} - C v~ - K x~) -
    alpha M r_n] through the precomputed maps (module docstring), input sample k.

    Maps ``PuT`` (2 p, npad) = [P_y0^T; P_y0'^T] (input pairs U[k, j], U2[k, j]; a force
    input is passed as U2 = 0 with zero rows), ``PsT`` (2 n, npad), ``PrT`` (n, npad) for
    HHT-alpha or (0, npad) for plain Newmark. Every lane of ``an`` is written. Per lane,
    two sums, one of the even and one of the odd columns j (in order; a last odd column
    goes to the even sum), each column pair added as two multiply-adds: s + P_y0[i, j] y0_j
    + P_y0'[i, j] y0'_j for the inputs, then s - P_x[i, j] x~_j - P_v[i, j] v~_j for the
    state; the two sums added, times (1 + alpha) (exactly 1 for plain Newmark), minus
    P_r[i, j] alpha r_j, j in order. The lanes of a block of :data:`BLOCK` are held in
    four register tuples (never in memory) while the columns are added, which the SLP
    vectoriser packs into four AVX2 registers; lanes beyond the last
    whole block one by one (:func:`_lane1`, the same order)."""
    npad = an.shape[0]
    onep = c[STEP_ONEP]
    alpha = c[STEP_ALPHA]
    for blk in range(npad // BLOCK):
        i = blk * BLOCK
        s0, s1, s2, s3 = _block16(PuT, PsT, U, U2, k, xt, vt, i)
        _store4(an, i, _hht4(PrT, r, alpha, i, _mul4(s0, onep)))
        _store4(an, i + 4, _hht4(PrT, r, alpha, i + 4, _mul4(s1, onep)))
        _store4(an, i + 8, _hht4(PrT, r, alpha, i + 8, _mul4(s2, onep)))
        _store4(an, i + 12, _hht4(PrT, r, alpha, i + 12, _mul4(s3, onep)))
    for i in range(BLOCK * (npad // BLOCK), npad):
        an[i] = _lane1(PuT, PsT, PrT, U, U2, k, xt, vt, r, onep, alpha, i)


# ----------------------------------------------------------------------------- corrector
@njit_inline
def correct(c, x, v, xt, vt, an):  # pragma: no cover - compiled
    """Correctors x_{n+1} = x~ + beta dt^2 a_{n+1}, v_{n+1} = v~ + gamma dt a_{n+1} (seed
    paper eqs. 20, 17). A contact correction (:mod:`wheelvib.analysis.contact`) may then
    change x, v and an before :func:`finish`."""
    bx = c[STEP_BX]
    gv = c[STEP_GV]
    for i in range(x.shape[0]):
        x[i] = xt[i] + bx * an[i]
        v[i] = vt[i] + gv * an[i]


@njit_inline
def finish(c, a, r, an):  # pragma: no cover - compiled
    """a_{n+1} = an and the equilibrium acceleration r_{n+1} = (a_{n+1} + alpha r_n) /
    (1 + alpha) (module docstring); for plain Newmark (alpha = 0) that is r_{n+1} = a_{n+1}
    exactly (r_n 0 + a_{n+1} / 1), computed without a branch."""
    onep = c[STEP_ONEP]
    rfac = c[STEP_ALPHA] / onep
    for i in range(a.shape[0]):
        r[i] = r[i] * rfac + an[i] / onep
        a[i] = an[i]


@njit_inline
def correct_predict(c, x, v, a, r, xt, vt, an):  # pragma: no cover - compiled
    """:func:`correct`, :func:`finish` and the next step's :func:`predict` in one pass
    over the lanes: the same expressions, one read of x~, v~, a_{n+1} and r_n per lane
    instead of three passes over the arrays (equal to the three passes to round-off: LLVM
    may contract the multiply-adds of values held in registers otherwise).
    The caller predicts once before its first step, and again after anything that
    changes x, v or a between steps (the denormal flush)."""
    dt = c[STEP_DT]
    cx = c[STEP_CX]
    cv = c[STEP_CV]
    bx = c[STEP_BX]
    gv = c[STEP_GV]
    onep = c[STEP_ONEP]
    rfac = c[STEP_ALPHA] / onep
    for i in range(x.shape[0]):
        ai = an[i]
        xi = xt[i] + bx * ai  # correct
        vi = vt[i] + gv * ai
        x[i] = xi
        v[i] = vi
        r[i] = r[i] * rfac + ai / onep  # finish
        a[i] = ai
        xt[i] = xi + dt * vi + cx * ai  # predict (the next step's)
        vt[i] = vi + cv * ai


# ----------------------------------------------------------------------------- lanes
#: Configurations per vector in the batch's configuration-lane layout (the lane helpers
#: below): one 256-bit AVX2 register of float64.
LANES = 4


#: Lane offsets of the flat configuration-lane maps (unsigned: no wraparound arithmetic).
_Q1 = np.uint64(1)
_Q2 = np.uint64(2)
_Q3 = np.uint64(3)
_QL = np.uint64(LANES)


@njit_inline
def _substate_lanes(s, P, n, j, i, xt, vt):  # pragma: no cover - compiled
    """State column pair j of row i, every lane, off the sums s (:func:`_subpair4`); P
    the flat map (:func:`solve_lanes`): entry (column, row, lane) at (column n + row)
    LANES + lane, so the rows of a pass are constant displacements from one address."""
    un = np.uint64(n)
    bx = (np.uint64(j) * un + np.uint64(i)) * _QL
    bv = ((un + np.uint64(j)) * un + np.uint64(i)) * _QL
    return (
        (s[0] - P[bx] * xt[j, 0]) - P[bv] * vt[j, 0],
        (s[1] - P[bx + _Q1] * xt[j, 1]) - P[bv + _Q1] * vt[j, 1],
        (s[2] - P[bx + _Q2] * xt[j, 2]) - P[bv + _Q2] * vt[j, 2],
        (s[3] - P[bx + _Q3] * xt[j, 3]) - P[bv + _Q3] * vt[j, 3],
    )


@njit_inline
def _addin_lanes(s, P, p, n, j, i, uj, wj):  # pragma: no cover - compiled
    """Input column pair j of row i, every lane, onto the sums s (:func:`_addpair4`; the
    flat map of :func:`_substate_lanes`)."""
    un = np.uint64(n)
    bx = (np.uint64(j) * un + np.uint64(i)) * _QL
    bv = ((np.uint64(p) + np.uint64(j)) * un + np.uint64(i)) * _QL
    return (
        (s[0] + P[bx] * uj) + P[bv] * wj,
        (s[1] + P[bx + _Q1] * uj) + P[bv + _Q1] * wj,
        (s[2] + P[bx + _Q2] * uj) + P[bv + _Q2] * wj,
        (s[3] + P[bx + _Q3] * uj) + P[bv + _Q3] * wj,
    )


@njit_inline
def _store_lanes(an, i, s):  # pragma: no cover - compiled
    an[i, 0] = s[0]
    an[i, 1] = s[1]
    an[i, 2] = s[2]
    an[i, 3] = s[3]


@njit_inline
def _hht_lanes(PrT, r, onep, alpha, i, s):  # pragma: no cover - compiled
    """(1 + alpha) s - sum_j P_r[j, i] (alpha r_j) of row i, every lane (:func:`_hht4`)."""
    s = _mul4(s, onep)
    for j in range(PrT.shape[0]):
        s = (
            s[0] - PrT[j, i, 0] * (alpha * r[j, 0]),
            s[1] - PrT[j, i, 1] * (alpha * r[j, 1]),
            s[2] - PrT[j, i, 2] * (alpha * r[j, 2]),
            s[3] - PrT[j, i, 3] * (alpha * r[j, 3]),
        )
    return s


@njit_inline
def _in_rows4(e, P, p, n, u, w, j, i):  # pragma: no cover - compiled
    """Input column pair j of rows i .. i + 3, every lane, onto the four sums e."""
    return (
        _addin_lanes(e[0], P, p, n, j, i, u, w),
        _addin_lanes(e[1], P, p, n, j, i + 1, u, w),
        _addin_lanes(e[2], P, p, n, j, i + 2, u, w),
        _addin_lanes(e[3], P, p, n, j, i + 3, u, w),
    )


@njit_inline
def _st_rows4(e, P, n, xt, vt, j, i):  # pragma: no cover - compiled
    """State column pair j of rows i .. i + 3, every lane, off the four sums e (each
    x~_j, v~_j loaded once for the four rows)."""
    return (
        _substate_lanes(e[0], P, n, j, i, xt, vt),
        _substate_lanes(e[1], P, n, j, i + 1, xt, vt),
        _substate_lanes(e[2], P, n, j, i + 2, xt, vt),
        _substate_lanes(e[3], P, n, j, i + 3, xt, vt),
    )


@njit_inline
def _in_row1(e, P, p, n, u, w, j, i):  # pragma: no cover - compiled
    return (_addin_lanes(e[0], P, p, n, j, i, u, w),)


@njit_inline
def _st_row1(e, P, n, xt, vt, j, i):  # pragma: no cover - compiled
    return (_substate_lanes(e[0], P, n, j, i, xt, vt),)


_sums_rows4 = _column_sums(_in_rows4, _st_rows4)
_sums_row1 = _column_sums(_in_row1, _st_row1)
_Z1 = (_Z4,)


@njit_inline
def _rows4(PuT, PsT, U, U2, k, xt, vt, i):  # pragma: no cover - compiled
    """Input and state terms of rows i .. i + 3, every lane, in the order and the two
    (even, odd) sums of :func:`solve` (:func:`_column_sums`); one pass over the state
    serves the four rows (each x~_j, v~_j loaded once per pass)."""
    e, o = _sums_rows4(PuT, PsT, U, U2, k, xt, vt, i, _Z16, xt.shape[0])
    return _add4(e[0], o[0]), _add4(e[1], o[1]), _add4(e[2], o[2]), _add4(e[3], o[3])


@njit_inline
def _row1(PuT, PsT, U, U2, k, xt, vt, i):  # pragma: no cover - compiled
    """Input and state terms of row i alone, every lane (the rows after the fours)."""
    e, o = _sums_row1(PuT, PsT, U, U2, k, xt, vt, i, _Z1, xt.shape[0])
    return _add4(e[0], o[0])


@njit_inline
def solve_lanes(PuT, PsT, PrT, c, U, U2, k, xt, vt, r, an):  # pragma: no cover - compiled
    """:func:`solve` of LANES configurations: maps ``PuT`` (2 p, n, LANES), ``PsT``
    (2 n, n, LANES) = [P_x^T; P_v^T], both passed flat (C order, ``PuT.reshape(-1)``:
    reshaped once by the caller, outside its time loop; the row offsets of a pass are
    then constants, not run-time strides held in registers), ``PrT`` (n or 0, n, LANES)
    (HHT or plain Newmark), each configuration's map in its lane; state arrays
    (n, LANES); base inputs U, U2 (N, p) shared by the lanes.

    Every lane adds the terms in the order and groups of :func:`solve` (so each lane is
    bit for bit the single-configuration step), the accumulators held in registers for
    four rows at a time (one load of x~_j, v~_j per four rows); no branch (module
    docstring)."""
    n = an.shape[0]
    onep = c[STEP_ONEP]
    alpha = c[STEP_ALPHA]
    for b in range(n // 4):
        i = 4 * b
        s0, s1, s2, s3 = _rows4(PuT, PsT, U, U2, k, xt, vt, i)
        _store_lanes(an, i, _hht_lanes(PrT, r, onep, alpha, i, s0))
        _store_lanes(an, i + 1, _hht_lanes(PrT, r, onep, alpha, i + 1, s1))
        _store_lanes(an, i + 2, _hht_lanes(PrT, r, onep, alpha, i + 2, s2))
        _store_lanes(an, i + 3, _hht_lanes(PrT, r, onep, alpha, i + 3, s3))
    for i in range(4 * (n // 4), n):
        s0 = _row1(PuT, PsT, U, U2, k, xt, vt, i)
        _store_lanes(an, i, _hht_lanes(PrT, r, onep, alpha, i, s0))


# ----------------------------------------------------------------------------- sparse factor
#: Configurations side by side in the sparse solve (:func:`solve_sparse`): a compile-time
#: constant, so that each update's lane loop is unrolled into 16 AVX2 instructions. The
#: bare step measured 8 ns per configuration-step at 64 lanes, 15 at 32 and 30 at 16, and
#: 46 at 64 lanes counted at run time (the updates of a step are chained through memory:
#: the wider the block, the more independent work per dependent update).
SPARSE_LANES = 64
SPARSE_LANES_SMALL = 16

#: Row counts of a sparse step record (:class:`SparseStepMaps`), by index.
SP_INPUTS, SP_STATE, SP_MASS, SP_FACTOR = range(4)


@dataclass(frozen=True)
class SparseStepMaps:
    """The step's solve by a sparse LDL^T factor of M_eff, for B configurations that share
    the sparsity of M, C, K, K0, C0 (:func:`sparse_step_maps`; read by :func:`solve_sparse`).

    Attributes
    ----------
    index : ndarray of int64, shape (rows, 2)
        (row i, column j) of every entry, natural body (and input) indices, in four groups
        of ``counts``: input terms (i, input j), state terms (i, j), mass terms of the HHT
        term (i, j; none for plain Newmark) and the factor's entries L[i, j] in elimination
        order (column by column of the ordering, each column's rows in order).
    counts : ndarray of int64, shape (4,)
        Entries of each group (``SP_INPUTS``, ``SP_STATE``, ``SP_MASS``, ``SP_FACTOR``).
    values : ndarray, shape (B, n_values)
        Per configuration: (K0, C0) of each input entry, (K, C) of each state entry, M of
        each mass entry, L of each factor entry, then 1 / D of each body (natural order).
    order : tuple of int
        The elimination order (minimum degree on the union pattern of M_eff).
    """

    index: np.ndarray
    counts: np.ndarray
    values: np.ndarray
    order: tuple[int, ...]

    @property
    def n_values(self) -> int:
        return int(self.values.shape[1])


def _minimum_degree(pattern: np.ndarray) -> list[int]:
    """Greedy minimum-degree elimination order of a symmetric pattern (ties: lowest index);
    the graph of the eliminated node's neighbours becomes a clique (the factor's fill)."""
    n = pattern.shape[0]
    adj = [set(np.flatnonzero(pattern[i])) - {i} for i in range(n)]
    alive = set(range(n))
    order = []
    while alive:
        i = min(alive, key=lambda q: (len(adj[q] & alive), q))
        nb = adj[i] & alive
        for a in nb:
            adj[a] |= nb - {a}
        order.append(i)
        alive.remove(i)
    return order


def _ldl(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """LDL^T of a stack of symmetric matrices (B, n, n), unit lower L, without pivoting."""
    nb, n, _ = A.shape
    L = np.zeros_like(A)
    D = np.zeros((nb, n))
    for j in range(n):
        ld = L[:, j, :j] * D[:, :j]
        D[:, j] = A[:, j, j] - np.einsum("bk,bk->b", ld, L[:, j, :j])
        L[:, j, j] = 1.0
        if j + 1 < n:
            t = A[:, j + 1 :, j] - np.einsum("bik,bk->bi", L[:, j + 1 :, :j], ld)
            L[:, j + 1 :, j] = t / D[:, j, None]
    return L, D


def sparse_step_maps(
    mass, damping, stiffness, input_stiffness, input_damping, beta, gamma, alpha, dt
) -> SparseStepMaps | None:
    """The sparse record of :func:`solve_sparse` for a stack of configurations, or None.

    Solves M_eff a_{n+1} = (1 + alpha)(K0 y + C0 y' - C v~ - K x~) - alpha M r_n (module
    docstring) by the LDL^T factor of M_eff = M + (1 + alpha)(gamma dt C + beta dt^2 K) in
    a minimum-degree order of the union of the configurations' patterns: the right-hand side
    by the nonzero entries of K0, C0, K, C (and M for HHT), then forward substitution, the
    diagonal, back substitution. For the 13-DOF model, 39 state, 4 input and 16 factor
    entries: about 190 multiply-adds a step against the dense maps' 13 x 34 = 442, and the
    same count for every configuration, so B configurations run side by side in the vector
    lanes (:func:`solve_sparse`). The result equals the dense solve to round-off (the sums
    are other sums), not bit for bit.

    None (use the dense maps) where the factor does not apply: M_eff not symmetric to
    round-off, or a pivot of the factor not positive and finite (M_eff not positive
    definite), or a check solve off the dense one by more than 1e-10 relative.

    Parameters
    ----------
    mass, damping, stiffness : ndarray, shape (B, n, n)
    input_stiffness, input_damping : ndarray, shape (B, n, p)
    beta, gamma, alpha, dt : float
        Newmark parameters, HHT alpha (0: plain Newmark) and the time step [s].
    """
    M, C, K = (np.asarray(a, dtype=float) for a in (mass, damping, stiffness))
    K0, C0 = np.asarray(input_stiffness, dtype=float), np.asarray(input_damping, dtype=float)
    nb, n, _ = M.shape
    onep = 1.0 + alpha
    meff = M + onep * (gamma * dt * C + beta * dt * dt * K)
    scale = np.max(np.abs(meff), axis=(1, 2), keepdims=True)
    if not np.all(np.isfinite(meff)) or np.any(
        np.abs(meff - np.swapaxes(meff, 1, 2)) > 8 * np.finfo(float).eps * scale
    ):
        return None
    order = _minimum_degree(np.any(meff != 0, axis=0))
    perm = np.array(order)
    Ap = meff[:, perm][:, :, perm]
    low = np.tril(Ap)
    L, D = _ldl(low + np.swapaxes(np.tril(low, -1), 1, 2))  # symmetric from the lower part
    if not (np.all(np.isfinite(L)) and np.all(np.isfinite(D)) and np.all(D > 0)):
        return None
    index: list[tuple[int, int]] = []
    cols: list[np.ndarray] = []
    counts = np.zeros(4, dtype=np.int64)
    for i, j in zip(*np.nonzero(np.any((K0 != 0) | (C0 != 0), axis=0)), strict=True):
        index.append((int(i), int(j)))
        cols += [K0[:, i, j], C0[:, i, j]]
    counts[SP_INPUTS] = len(index)
    for i, j in zip(*np.nonzero(np.any((K != 0) | (C != 0), axis=0)), strict=True):
        index.append((int(i), int(j)))
        cols += [K[:, i, j], C[:, i, j]]
    counts[SP_STATE] = len(index) - counts[SP_INPUTS]
    if alpha != 0.0:
        for i, j in zip(*np.nonzero(np.any(M != 0, axis=0)), strict=True):
            index.append((int(i), int(j)))
            cols.append(M[:, i, j])
        counts[SP_MASS] = len(index) - counts[:2].sum()
    for jj in range(n):
        for ii in range(jj + 1, n):
            if np.any(L[:, ii, jj] != 0.0):
                index.append((int(perm[ii]), int(perm[jj])))
                cols.append(L[:, ii, jj])
    counts[SP_FACTOR] = len(index) - counts[:3].sum()
    dinv = np.empty((nb, n))
    dinv[:, perm] = 1.0 / D
    values = np.concatenate([np.stack(cols, axis=1) if cols else np.zeros((nb, 0)), dinv], axis=1)
    maps = SparseStepMaps(np.array(index, dtype=np.int64).reshape(-1, 2), counts, values,
                          tuple(int(q) for q in order))  # fmt: skip
    rhs = np.random.default_rng(0).normal(size=(nb, n))
    ref = np.linalg.solve(meff, rhs[..., None])[..., 0]
    got = factor_solve(maps, rhs)
    if not np.all(np.abs(got - ref) <= 1e-10 * np.max(np.abs(ref), axis=1, keepdims=True)):
        return None
    return maps


def factor_solve(maps: SparseStepMaps, rhs: np.ndarray) -> np.ndarray:
    """M_eff^-1 rhs of every configuration by the record's factor (numpy; rhs (B, n)): the
    forward substitution, diagonal and back substitution of :func:`solve_sparse`."""
    z = np.array(rhs, dtype=float)
    c = maps.counts
    e0 = int(c[:3].sum())
    v0 = int(2 * c[SP_INPUTS] + 2 * c[SP_STATE] + c[SP_MASS])
    nf = int(c[SP_FACTOR])
    idx, val = maps.index, maps.values
    for t in range(nf):
        i, j = idx[e0 + t]
        z[:, i] -= val[:, v0 + t] * z[:, j]
    z *= val[:, v0 + nf :]
    for t in range(nf - 1, -1, -1):
        i, j = idx[e0 + t]
        z[:, j] -= val[:, v0 + t] * z[:, i]
    return z


def _sparse_solver(width: int):
    """The sparse solve for ``width`` configurations side by side (``width`` a constant of
    the compiled loops): the record of :class:`SparseStepMaps` (``SI`` its index, ``SN``
    its counts, ``SV`` (n_values, width) its values, each configuration in its lane); state
    arrays (n, width), base inputs U, U2 (N, p) shared by the lanes. Right-hand side
    (inputs, then the state, times 1 + alpha, then the HHT mass terms), forward
    substitution, diagonal, back substitution; each an update of ``width`` independent
    lanes (a loop the compiler unrolls and vectorises). No branch (module docstring). Every
    lane does the same operations in the same order whatever the width, so a configuration's
    numbers do not depend on the block it rides in (tested)."""

    @njit_inline
    def solve(SI, SN, SV, c, U, U2, k, xt, vt, r, an):  # pragma: no cover - compiled
        n = an.shape[0]
        w = width  # a compile-time constant: the lane loops unroll (5x faster)
        onep = c[STEP_ONEP]
        alpha = c[STEP_ALPHA]
        for i in range(n):
            for q in range(w):
                an[i, q] = 0.0
        e = 0
        v = 0
        for _ in range(SN[SP_INPUTS]):
            i = SI[e, 0]
            j = SI[e, 1]
            u = U[k, j]
            d = U2[k, j]
            for q in range(w):
                an[i, q] = (an[i, q] + SV[v, q] * u) + SV[v + 1, q] * d
            e += 1
            v += 2
        for _ in range(SN[SP_STATE]):
            i = SI[e, 0]
            j = SI[e, 1]
            for q in range(w):
                an[i, q] = (an[i, q] - SV[v, q] * xt[j, q]) - SV[v + 1, q] * vt[j, q]
            e += 1
            v += 2
        for i in range(n):
            for q in range(w):
                an[i, q] = an[i, q] * onep
        for _ in range(SN[SP_MASS]):
            i = SI[e, 0]
            j = SI[e, 1]
            for q in range(w):
                an[i, q] = an[i, q] - SV[v, q] * (alpha * r[j, q])
            e += 1
            v += 1
        nf = SN[SP_FACTOR]
        for t in range(nf):
            i = SI[e + t, 0]
            j = SI[e + t, 1]
            for q in range(w):
                an[i, q] = an[i, q] - SV[v + t, q] * an[j, q]
        for i in range(n):
            for q in range(w):
                an[i, q] = an[i, q] * SV[v + nf + i, q]
        for t in range(nf - 1, -1, -1):
            i = SI[e + t, 0]
            j = SI[e + t, 1]
            for q in range(w):
                an[j, q] = an[j, q] - SV[v + t, q] * an[i, q]

    return solve


#: The sparse solve of :data:`SPARSE_LANES` configurations (the batch's wide blocks) and of
#: :data:`SPARSE_LANES_SMALL` (batches of fewer than two wide blocks: less padding).
solve_sparse = _sparse_solver(SPARSE_LANES)
solve_sparse_small = _sparse_solver(SPARSE_LANES_SMALL)
