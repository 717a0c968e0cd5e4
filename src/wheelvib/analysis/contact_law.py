"""The contact law of :mod:`wheelvib.analysis.contact`, compiled: written here once.

Every element (a tyre's ground link, the cushion stop) has the affine value

    w_e = s_e [k_e (o_e + Delta_e) + c_e Delta_e'],    Delta_e = (x_lower or y0_p) - x_upper,

and, where its law is applied (``corrected``: a unilateral tyre, a stop), the correction
max(0, w_e) along u_e = e_upper - e_lower (docs/contact.md). :func:`law_w`,
:func:`engaged_w`, :func:`flagged_w` and :func:`force_w` are that law on scalars (what the
compiled loops call), :func:`law_value`, :func:`engaged`, :func:`flagged`,
:func:`element_force` and :func:`total_compression` the same for element e of the packed
arrays; :func:`element_values`, :func:`resolve` (the active-set solution of the step's
linear complementarity problem) and :func:`record_sample` (the statistics) are built on
them and are called by the compiled step loops of :mod:`wheelvib.analysis.contact`
(histories) and :mod:`wheelvib.analysis.fused` (fused metrics), between the corrector of
x, v and the finish of the step (:mod:`wheelvib.analysis.step`).

Packed elements (:meth:`wheelvib.analysis.contact.ContactElements.packed`): ``el_int``
(ne, 3) int64 columns :data:`EL_UPPER`, :data:`EL_LOWER` (-1: an input), :data:`EL_INPUT`
(-1: a body); ``el_num`` (ne, 6) float columns :data:`EL_SIGN`, :data:`EL_STIFFNESS`,
:data:`EL_DAMPING`, :data:`EL_OFFSET`, :data:`EL_STATIC`, :data:`EL_CORRECTED`.
"""

from __future__ import annotations

from wheelvib.analysis.step import STEP_BX, STEP_GV, STEP_ONEP
from wheelvib.jit import njit_contract, njit_inline

__all__ = [
    "EL_CORRECTED",
    "EL_DAMPING",
    "EL_INPUT",
    "EL_LOWER",
    "EL_OFFSET",
    "EL_SIGN",
    "EL_STATIC",
    "EL_STIFFNESS",
    "EL_UPPER",
    "N_STATS",
    "contact_correction",
    "contact_statistics_update",
    "contact_step",
    "element_force",
    "element_values",
    "engaged",
    "engaged_w",
    "flagged",
    "flagged_w",
    "force_w",
    "law_value",
    "law_w",
    "record_sample",
    "resolve",
    "total_compression",
]

EL_UPPER, EL_LOWER, EL_INPUT = 0, 1, 2
EL_SIGN, EL_STIFFNESS, EL_DAMPING, EL_OFFSET, EL_STATIC, EL_CORRECTED = 0, 1, 2, 3, 4, 5
#: Columns of the per-element statistics accumulated by the kernel.
N_STATS = 6  # flagged samples, switch-ons, max w, min w, max compression, min compression
#: Active-set passes before Murty's least-index pivoting takes over.
_NEWTON_PASSES = 6


# ----------------------------------------------------------------------------- the law
# The law on scalars: these are what the per-element loops call. A helper that takes
# arrays and is inlined into a loop body leaves numba's reference counting of those arrays
# (calls to NRT_incref / NRT_decref, atomic operations) in every pass of the loop, which
# cost more than the law itself (issue 24: 0.45 of the contact ride's 0.75 us per step);
# on scalars nothing is counted. The array forms below are the same law for one element.
@njit_inline
def law_w(sign, stiffness, damping, offset, d, dd):  # pragma: no cover - compiled
    """w_e = s_e [k_e (o_e + Delta_e) + c_e Delta_e'] (module docstring) from the element's
    numbers and its relative displacement ``d`` and velocity ``dd``."""
    return sign * (stiffness * (offset + d) + damping * dd)


@njit_inline
def engaged_w(corrected, we):  # pragma: no cover - compiled
    """The unilateral condition: the element's law is applied (``corrected`` != 0) and its
    correction max(0, w_e) is not zero (an airborne tyre, an engaged stop)."""
    return corrected != 0.0 and we > 0.0


@njit_inline
def flagged_w(corrected, we, act):  # pragma: no cover - compiled
    """The sample counts for the element's statistics: its correction active (``act``) for
    a corrected element, tension (w_e > 0) for a monitored tyre."""
    if corrected != 0.0:
        return act != 0
    return we > 0.0


@njit_inline
def force_w(sign, corrected, we):  # pragma: no cover - compiled
    """Element force [N] from w_e: a tyre's force (max(0, -w) under the unilateral law,
    the linear -w when monitored), a stop's max(0, w)."""
    if sign < 0.0:  # ground link
        if corrected != 0.0:
            return -we if -we > 0.0 else 0.0
        return -we
    return we if we > 0.0 else 0.0


@njit_inline
def law_value(x, v, U, U2, k, el_int, el_num, e):  # pragma: no cover - compiled
    """w_e at state (x, v) and input sample k (module docstring): :func:`law_w` of
    element e."""
    i = el_int[e, EL_UPPER]
    j = el_int[e, EL_LOWER]
    if j >= 0:
        d = x[j] - x[i]
        dd = v[j] - v[i]
    else:
        p = el_int[e, EL_INPUT]
        d = U[k, p] - x[i]
        dd = U2[k, p] - v[i]
    return law_w(
        el_num[e, EL_SIGN], el_num[e, EL_STIFFNESS], el_num[e, EL_DAMPING],
        el_num[e, EL_OFFSET], d, dd,
    )  # fmt: skip


@njit_inline
def engaged(el_num, e, we):  # pragma: no cover - compiled
    """:func:`engaged_w` of element e."""
    return engaged_w(el_num[e, EL_CORRECTED], we)


@njit_inline
def flagged(el_num, e, we, act):  # pragma: no cover - compiled
    """:func:`flagged_w` of element e."""
    return flagged_w(el_num[e, EL_CORRECTED], we, act)


@njit_inline
def element_force(el_num, e, we):  # pragma: no cover - compiled
    """:func:`force_w` of element e."""
    return force_w(el_num[e, EL_SIGN], el_num[e, EL_CORRECTED], we)


@njit_inline
def total_compression(x, U, k, el_int, el_num, e):  # pragma: no cover - compiled
    """Static compression + (x_lower or y0_p) - x_upper [m]."""
    i = el_int[e, EL_UPPER]
    j = el_int[e, EL_LOWER]
    lower = x[j] if j >= 0 else U[k, el_int[e, EL_INPUT]]
    return el_num[e, EL_STATIC] + (lower - x[i])


# ----------------------------------------------------------------------------- per step
def element_values(x, v, U, U2, k, el_int, el_num, w):  # pragma: no cover - compiled
    """w_e of every element at state (x, v), inputs U[k], U2[k]; True when a corrected
    element has w_e > 0 (the step needs a correction). The element's ends are read here
    and the scalar law called (the note above :func:`law_w`)."""
    need = False
    for e in range(el_int.shape[0]):
        i = el_int[e, EL_UPPER]
        j = el_int[e, EL_LOWER]
        if j >= 0:
            d = x[j] - x[i]
            dd = v[j] - v[i]
        else:
            p = el_int[e, EL_INPUT]
            d = U[k, p] - x[i]
            dd = U2[k, p] - v[i]
        we = law_w(
            el_num[e, EL_SIGN], el_num[e, EL_STIFFNESS], el_num[e, EL_DAMPING],
            el_num[e, EL_OFFSET], d, dd,
        )  # fmt: skip
        w[e] = we
        if engaged_w(el_num[e, EL_CORRECTED], we):
            need = True
    return need


def _solve_small(A, o, ld, ob, m):  # pragma: no cover - compiled
    """Solve the m x m system stored row-major at A[o + i * ld + j] with right-hand side
    A[ob:ob + m], in place (Gaussian elimination with partial pivoting; m is a handful of
    contact elements)."""
    for col in range(m):
        piv = col
        best = abs(A[o + col * ld + col])
        for r in range(col + 1, m):
            if abs(A[o + r * ld + col]) > best:
                best = abs(A[o + r * ld + col])
                piv = r
        if piv != col:
            for cc in range(m):
                t = A[o + col * ld + cc]
                A[o + col * ld + cc] = A[o + piv * ld + cc]
                A[o + piv * ld + cc] = t
            t = A[ob + col]
            A[ob + col] = A[ob + piv]
            A[ob + piv] = t
        inv = 1.0 / A[o + col * ld + col]
        for r in range(col + 1, m):
            f = A[o + r * ld + col] * inv
            if f != 0.0:
                for cc in range(col + 1, m):
                    A[o + r * ld + cc] -= f * A[o + col * ld + cc]
                A[ob + r] -= f * A[ob + col]
    for col in range(m - 1, -1, -1):
        s = A[ob + col]
        for cc in range(col + 1, m):
            s -= A[o + col * ld + cc] * A[ob + cc]
        A[ob + col] = s / A[o + col * ld + col]


def _contact_correction(
    x, v, a, U, U2, k, el_int, el_num, McT, Dm, bx, gv, onep, active, g, w, work_f, work_i
):  # pragma: no cover - compiled; covered through the kernel and the tests
    """Per-step contact correction of one configuration (module docstring: signature)."""
    ne = el_int.shape[0]
    need = element_values(x, v, U, U2, k, el_int, el_num, w)
    if not need:
        for e in range(ne):
            g[e] = 0.0
            active[e] = 0
        return 0
    return resolve(
        x, v, a, U, U2, k, el_int, el_num, McT, Dm, bx, gv, onep, active, g, w, work_f, work_i
    )


def resolve(
    x, v, a, U, U2, k, el_int, el_num, McT, Dm, bx, gv, onep, active, g, w, work_f, work_i
):  # pragma: no cover - compiled
    """The active-set iteration and the update, once ``w`` holds the linear prediction's w
    and some corrected element has w_e > 0.

    Scratch layout (ne elements): work_f[0:ne] = w*, [ne:2ne] = right-hand side / solution
    of the |S| x |S| system, [2ne:3ne] = g of the current set, [3ne:3ne + ne^2] = that
    system's matrix, [3ne + ne^2 : 3ne + 2 ne^2] = the inverse of D_SS for the set cached in
    work_i[ne] (a bit mask; 0 = none), both row-major with stride ne; work_i[:ne] = S.
    The set usually persists from step to step (a wheel stays airborne for many steps), so
    the first guess S = {w* > 0} is solved with the cached inverse (|S|^2 operations) and is
    normally consistent at once; otherwise the block active-set iteration (then Murty's
    least-index rule) runs with Gaussian elimination.
    """
    ne = el_int.shape[0]
    npad = x.shape[0]
    ob = ne
    og = 2 * ne
    oa = 3 * ne
    oi = 3 * ne + ne * ne
    mask = 0
    m = 0
    for e in range(ne):
        work_f[e] = w[e]
        work_f[og + e] = 0.0
        if engaged_w(el_num[e, EL_CORRECTED], w[e]):
            active[e] = 1
            work_i[m] = e
            m += 1
            if e < 62:
                mask |= 1 << e
        else:
            active[e] = 0
    cacheable = ne <= 62
    if not (cacheable and work_i[ne] == mask):
        # invert D_SS (Gauss-Jordan with partial pivoting) and cache it for this set
        for q in range(m):
            for r in range(m):
                work_f[oa + q * ne + r] = Dm[work_i[q], work_i[r]]
                work_f[oi + q * ne + r] = 1.0 if q == r else 0.0
        for col in range(m):
            piv = col
            best = abs(work_f[oa + col * ne + col])
            for r in range(col + 1, m):
                if abs(work_f[oa + r * ne + col]) > best:
                    best = abs(work_f[oa + r * ne + col])
                    piv = r
            if piv != col:
                for cc in range(m):
                    t = work_f[oa + col * ne + cc]
                    work_f[oa + col * ne + cc] = work_f[oa + piv * ne + cc]
                    work_f[oa + piv * ne + cc] = t
                    t = work_f[oi + col * ne + cc]
                    work_f[oi + col * ne + cc] = work_f[oi + piv * ne + cc]
                    work_f[oi + piv * ne + cc] = t
            inv = 1.0 / work_f[oa + col * ne + col]
            for cc in range(m):
                work_f[oa + col * ne + cc] *= inv
                work_f[oi + col * ne + cc] *= inv
            for r in range(m):
                if r != col:
                    f = work_f[oa + r * ne + col]
                    if f != 0.0:
                        for cc in range(m):
                            work_f[oa + r * ne + cc] -= f * work_f[oa + col * ne + cc]
                            work_f[oi + r * ne + cc] -= f * work_f[oi + col * ne + cc]
        work_i[ne] = mask if cacheable else 0
    for q in range(m):  # g_S = D_SS^-1 w*_S
        s = 0.0
        for r in range(m):
            s += work_f[oi + q * ne + r] * work_f[work_i[r]]
        work_f[og + work_i[q]] = s
    consistent = True
    for e in range(ne):  # w = w* - (D - I) g
        s = work_f[e] + work_f[og + e]
        for q in range(m):
            f = work_i[q]
            s -= Dm[e, f] * work_f[og + f]
        w[e] = s
        if active[e] != 0:
            if work_f[og + e] < 0.0:
                consistent = False
        elif engaged_w(el_num[e, EL_CORRECTED], s):
            consistent = False
    settled = True
    if not consistent:
        settled = False
        max_passes = _NEWTON_PASSES + 4 * (1 << min(ne, 16))
        for it in range(max_passes):
            changed = False
            block = it < _NEWTON_PASSES  # else Murty's least-index rule: flip the first only
            for e in range(ne):
                if active[e] != 0:
                    if work_f[og + e] < 0.0:
                        active[e] = 0
                        changed = True
                elif engaged_w(el_num[e, EL_CORRECTED], w[e]):
                    active[e] = 1
                    changed = True
                if changed and not block:
                    break
            if not changed:
                settled = True
                break
            m = 0
            for e in range(ne):
                if active[e] != 0:
                    work_i[m] = e
                    m += 1
            for q in range(m):
                eq = work_i[q]
                work_f[ob + q] = work_f[eq]
                for r in range(m):
                    work_f[oa + q * ne + r] = Dm[eq, work_i[r]]
            _solve_small(work_f, oa, ne, ob, m)
            for e in range(ne):
                work_f[og + e] = 0.0
            for q in range(m):
                work_f[og + work_i[q]] = work_f[ob + q]
            for e in range(ne):
                s = work_f[e] + work_f[og + e]
                for q in range(m):
                    f = work_i[q]
                    s -= Dm[e, f] * work_f[og + f]
                w[e] = s
    for e in range(ne):
        ge = work_f[og + e]
        if active[e] != 0 and ge > 0.0:
            g[e] = ge
            ge *= onep  # a_{n+1} += (1 + alpha) M_eff^-1 u_e g_e; x, v by beta dt^2, gamma dt
            for i in range(npad):
                t = ge * McT[e, i]
                x[i] += bx * t
                v[i] += gv * t
                a[i] += t
        else:
            g[e] = 0.0
    return m if settled else -1 - m


def record_sample(k, first, x, U, active, w, el_int, el_num, stats, prev, Fe):  # pragma: no cover
    """Accumulate sample k into the per-element statistics (and the force history).

    stats[e] = [flagged samples, switch-ons, max w, min w, max compression, min compression]
    (flagged: the correction active for a corrected element, w > 0, i.e. tension, for a
    monitored one); the forces follow from w (:meth:`ContactElements.forces` is monotone in
    w), so the extremes of w give the force extremes (:func:`_statistics`). The total
    compression is el_num[e, 4] + (x_lower or U[k, p]) - x_upper.
    """
    for e in range(el_num.shape[0]):
        we = w[e]
        if flagged_w(el_num[e, EL_CORRECTED], we, active[e]):
            stats[e, 0] += 1.0
            if prev[e] == 0 and not first:
                stats[e, 1] += 1.0
            prev[e] = 1
        else:
            prev[e] = 0
        i = el_int[e, EL_UPPER]
        j = el_int[e, EL_LOWER]
        lower = x[j] if j >= 0 else U[k, el_int[e, EL_INPUT]]
        ce = el_num[e, EL_STATIC] + (lower - x[i])  # the total compression
        stats[e, 2] = max(stats[e, 2], we)
        stats[e, 3] = min(stats[e, 3], we)
        stats[e, 4] = max(stats[e, 4], ce)
        stats[e, 5] = min(stats[e, 5], ce)
    if Fe.shape[0] > 0:
        for e in range(el_num.shape[0]):
            Fe[k, e] = force_w(el_num[e, EL_SIGN], el_num[e, EL_CORRECTED], w[e])


def contact_step(
    c, x, v, an, U, U2, k, el_int, el_num, McT, Dm, active, g, w, diag, nact, work_f, work_i
):  # pragma: no cover - compiled
    """The contact correction of one step, between :func:`wheelvib.analysis.step.correct`
    and :func:`~wheelvib.analysis.step.finish`: w of every element at the linear
    prediction (x, v) of sample k; where some corrected element is engaged, the step's
    complementarity problem (:func:`resolve`) corrects x, v and ``an`` in place. While no
    element is engaged the step is the linear one plus the evaluation of w (no element:
    nothing at all). ``diag`` = [unsettled steps, corrected steps] is counted; ``nact``
    (1,) int64 says whether the previous step had an active correction."""
    ne = el_int.shape[0]
    if ne == 0:
        return
    if element_values(x, v, U, U2, k, el_int, el_num, w):
        res = resolve(
            x, v, an, U, U2, k, el_int, el_num, McT, Dm,
            c[STEP_BX], c[STEP_GV], c[STEP_ONEP], active, g, w, work_f, work_i,
        )  # fmt: skip
        diag[1] += 1.0
        if res < 0:
            diag[0] += 1.0
        nact[0] = 1 if res != 0 else 0
    elif nact[0] != 0:
        for e in range(ne):
            g[e] = 0.0
            active[e] = 0
        nact[0] = 0


element_values = njit_inline(element_values)
record_sample = njit_inline(record_sample)
contact_statistics_update = njit_contract(getattr(record_sample, "py_func", record_sample))
_solve_small = njit_inline(_solve_small)
resolve = njit_contract(resolve)  # a call: the rare in-contact path stays out of the step loop
contact_step = njit_inline(contact_step)
contact_correction = njit_contract(_contact_correction)
