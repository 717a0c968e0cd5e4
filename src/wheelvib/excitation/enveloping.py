"""Geometric enveloping: the path of the centre of a rigid wheel of finite radius.

A rigid wheel of radius R rolling over a profile h(x) without leaving it has its centre at the
upper envelope of the circles of radius R drawn about every point of the profile:

    c(x) = max_{|u| <= R} [ h(x + u) + sqrt(R^2 - u^2) ] - R,

shifted by -R so that a flat road gives c = h. A small caster therefore dips into a gap that a
large rear wheel bridges; a wheel of radius R centred over a gap of width w < 2R (deeper than
the dip) dips by R - sqrt(R^2 - (w/2)^2), and a step of height H is climbed along a circular
arc starting a horizontal distance sqrt(2 R H - H^2) before the step.

The *slope* of the centre path follows from the contact geometry, not from differencing: if the
maximum is reached at the offset u* (the contact point is x + u*), the circle about that point
is the active one and dc/dx = u* / sqrt(R^2 - u*^2) (envelope theorem; the same expression
holds for contact on a smooth surface, where it equals h'(x + u*), and on an edge). Its
resolution is that of the grid: u* is a multiple of dx.

This is the "geometric" or "rigid-tread" filter (e.g. Schmeitz, Besselink & Jansen 2007,
Vehicle System Dynamics 45(S1), on effective road inputs of tyres); it neglects tread
deformation, which matters little for hard caster wheels.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from wheelvib.errors import ParameterError
from wheelvib.jit import NUMBA_AVAILABLE, njit_exact, numba, warn_fallback

#: Tie tolerance of the scan [m]: a later candidate replaces the best one only if it is
#: higher by more than this (so that of equal heights the nearest contact, and of a
#: symmetric pair the one ahead, is kept).
TIE_M = 1e-15
#: Candidates of one point kept for the exact replay of the scan (more: full scan).
_MAX_KEEP = 256
#: Offsets scanned directly at the leaves of the branch-and-bound.
_LEAF = 8
#: Points per block of the compiled kernel (bounds the sparse table's memory).
_BLOCK = 1 << 15


def _scan_point(padded, i, m, R, rise, dx):  # pragma: no cover - compiled
    """The reference scan for point i: offsets u = 0, +dx, -dx, +2dx, -2dx, ..., each
    replacing the best if higher by more than :data:`TIE_M`. Returns (best, u*)."""
    best = padded[m + i] + R
    bu = 0.0
    for j in range(1, m + 1):
        r = rise[j]
        u = j * dx
        c = padded[m + i + j] + r
        if c > best + TIE_M:
            best = c
            bu = u
        c = padded[m + i - j] + r
        if c > best + TIE_M:
            best = c
            bu = -u
    return best, bu


def _envelope_kernel(padded, N, m, R, rise, dx, best_out, u_out):  # pragma: no cover
    """Branch-and-bound form of the scan, exact by construction (see :func:`envelope`).

    Points are processed in blocks of :data:`_BLOCK` so that the sparse table of interval
    maxima (levels x (block + 2 m) values) stays small whatever the profile length.
    """
    levels = 1
    while (1 << levels) <= m:
        levels += 1
    span = min(N, _BLOCK) + 2 * m
    table = np.empty((levels, span))
    log2 = np.zeros(m + 2, dtype=np.int64)
    for q in range(2, m + 2):
        log2[q] = log2[q // 2] + 1
    stack_s = np.empty(4 * 64, dtype=np.int64)
    stack_a = np.empty(4 * 64, dtype=np.int64)
    stack_b = np.empty(4 * 64, dtype=np.int64)
    keep_c = np.empty(_MAX_KEEP)
    keep_j = np.empty(_MAX_KEEP, dtype=np.int64)
    keep_s = np.empty(_MAX_KEEP, dtype=np.int64)
    order = np.empty(_MAX_KEEP, dtype=np.int64)
    prev_k = -1
    for i0 in range(0, N, _BLOCK):
        i1 = min(N, i0 + _BLOCK)
        # candidates of points i0..i1-1 read padded[i0 .. i1 - 1 + 2 m]: table over those,
        # level l holding max(padded[k .. k + 2^l - 1]) (intervals up to m long)
        width = i1 - i0 + 2 * m
        for k in range(width):
            table[0, k] = padded[i0 + k]
        for lv in range(1, levels):
            half = 1 << (lv - 1)
            for k in range(width - (1 << lv) + 1):
                table[lv, k] = max(table[lv - 1, k], table[lv - 1, k + half])
        _envelope_block(
            padded, i0, i1, m, R, rise, dx, best_out, u_out, table, log2,
            stack_s, stack_a, stack_b, keep_c, keep_j, keep_s, order, prev_k,
        )  # fmt: skip
        prev_k = -1


def _envelope_block(
    padded, i0, i1, m, R, rise, dx, best_out, u_out, table, log2,
    stack_s, stack_a, stack_b, keep_c, keep_j, keep_s, order, prev_k,
):  # fmt: skip  # pragma: no cover - compiled
    """Points i0 .. i1 - 1 of :func:`_envelope_kernel` (``table`` starts at padded[i0])."""
    for i in range(i0, i1):
        c0 = padded[m + i] + R
        best = c0
        # warm start: the previous point's contact, seen from here
        if prev_k >= 0:
            d = prev_k - (m + i)
            if 1 <= abs(d) <= m:
                c = padded[prev_k] + rise[abs(d)]
                if c > best:
                    best = c
        # ---- search: the highest candidate value, keeping every candidate that may lie
        # within 4 TIE_M of it (intervals whose bound is lower cannot hold one)
        nkeep = 0
        overflow = False
        top = 0
        for side in (1, -1):
            stack_s[top] = side
            stack_a[top] = 1
            stack_b[top] = m
            top += 1
        while top > 0:
            top -= 1
            side = stack_s[top]
            ja = stack_a[top]
            jb = stack_b[top]
            if side > 0:
                k0 = m + i + ja
            else:
                k0 = m + i - jb
            length = jb - ja + 1
            lv = log2[length]
            kt = k0 - i0
            pmax = max(table[lv, kt], table[lv, kt + length - (1 << lv)])
            if pmax + rise[ja] < best - 4 * TIE_M:
                continue
            if length <= _LEAF:
                for j in range(ja, jb + 1):
                    c = padded[m + i + side * j] + rise[j]
                    if c >= best - 4 * TIE_M:
                        if c > best:
                            best = c
                        if nkeep == _MAX_KEEP:
                            # compact: drop what the higher best has ruled out
                            w = 0
                            for q in range(nkeep):
                                if keep_c[q] >= best - 4 * TIE_M:
                                    keep_c[w] = keep_c[q]
                                    keep_j[w] = keep_j[q]
                                    keep_s[w] = keep_s[q]
                                    w += 1
                            nkeep = w
                            if nkeep == _MAX_KEEP:
                                overflow = True
                                break
                        keep_c[nkeep] = c
                        keep_j[nkeep] = j
                        keep_s[nkeep] = side
                        nkeep += 1
                if overflow:
                    break
            else:
                mid = (ja + jb) // 2
                # nearer offsets popped first (higher rise: usually the best candidates)
                stack_s[top] = side
                stack_a[top] = mid + 1
                stack_b[top] = jb
                top += 1
                stack_s[top] = side
                stack_a[top] = ja
                stack_b[top] = mid
                top += 1
        if overflow:
            b, u = _scan_point(padded, i, m, R, rise, dx)
            best_out[i] = b
            u_out[i] = u
            prev_k = m + i + int(round(u / dx))
            continue
        # ---- replay the scan over the kept candidates, in scan order
        low = best - 4 * TIE_M
        nk = 0
        for q in range(nkeep):
            if keep_c[q] >= low:
                order[nk] = q
                nk += 1
        # insertion sort by (offset, ahead before behind): the scan order
        for q in range(1, nk):
            cur = order[q]
            key = 2 * keep_j[cur] + (0 if keep_s[cur] > 0 else 1)
            p = q - 1
            while p >= 0 and 2 * keep_j[order[p]] + (0 if keep_s[order[p]] > 0 else 1) > key:
                order[p + 1] = order[p]
                p -= 1
            order[p + 1] = cur
        b = c0
        bu = 0.0
        bk = m + i
        exact = True
        for q in range(nk):
            idx = order[q]
            c = keep_c[idx]
            if b < low and c <= low + TIE_M:
                # the decision could depend on a candidate below `low` that the scan would
                # have taken first: do the full scan for this point
                exact = False
                break
            if c > b + TIE_M:
                b = c
                bu = keep_s[idx] * (keep_j[idx] * dx)
                bk = m + i + keep_s[idx] * keep_j[idx]
        if not exact:
            b, bu = _scan_point(padded, i, m, R, rise, dx)
            bk = m + i + int(round(bu / dx))
        best_out[i] = b
        u_out[i] = bu
        prev_k = bk


def _kink_kernel(vel, cols, radii, speed, threshold, rows_out, cols_out):  # pragma: no cover
    """Rows r and columns c (of ``cols``) where the contact offset u = s R / sqrt(1 + s^2),
    s = vel / speed, changes by more than ``threshold`` between rows r and r + 1, written
    to ``rows_out`` / ``cols_out`` column after column; returns their number. The numpy
    operations of :func:`wheelvib.excitation.wheels.impulse_consistent_velocity`, one pass,
    no temporaries (IEEE operations in the same order: the same decisions). A row whose
    velocity equals the previous one has the same u (a zero change, +0 or -0): skipped."""
    n = vel.shape[0]
    count = 0
    for q in range(cols.size):
        c = cols[q]
        R = radii[q]
        last = vel[0, c]
        s = last / speed
        prev = s * R / math.sqrt(1.0 + s * s)
        for r in range(1, n):
            y = vel[r, c]
            if y == last:  # the same u (level stretches: most rows), no change
                continue
            last = y
            s = y / speed
            u = s * R / math.sqrt(1.0 + s * s)
            if abs(u - prev) > threshold:
                rows_out[count] = r - 1
                cols_out[count] = q
                count += 1
            prev = u
    return count


if NUMBA_AVAILABLE:
    _kink_compiled = njit_exact(_kink_kernel)
    _scan_point = njit_exact(_scan_point)
    _envelope_block = njit_exact(_envelope_block)
    _envelope_compiled = njit_exact(_envelope_kernel)
else:  # pragma: no cover - exercised without numba only
    _envelope_compiled = None
    _kink_compiled = None


def _envelope_reference(h: np.ndarray, dx_m: float, R: float, m: int):
    """The scan as numpy passes over the offsets (cost N m): the fallback without numba."""
    padded = np.concatenate([np.full(m, h[0]), h, np.full(m, h[-1])])
    N = h.size
    best = h + R  # u = 0
    best_u = np.zeros(N)
    for j in range(1, m + 1):
        u = j * dx_m
        rise = math.sqrt(max(R * R - u * u, 0.0))
        for sign in (1, -1):
            cand = padded[m + sign * j : m + sign * j + N] + rise
            better = cand > best + TIE_M
            if np.any(better):
                best = np.where(better, cand, best)
                best_u = np.where(better, sign * u, best_u)
    return best, best_u


def envelope(
    heights_m, dx_m: float, radius_m: float | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centre path of a wheel of radius ``radius_m`` rolling over ``heights_m``.

    Parameters
    ----------
    heights_m : array_like, shape (N,)
        Profile h on a uniform grid [m].
    dx_m : float
        Grid spacing [m].
    radius_m : float or None
        Wheel radius R [m]; ``None`` or 0 means point contact (c = h; slope then not
        available from geometry and returned as NaN).

    Returns
    -------
    centre_m : ndarray, shape (N,)
        c(x) [m] (equal to h on flat ground).
    slope : ndarray, shape (N,)
        dc/dx [-] from the contact offset (module docstring).
    contact_offset_m : ndarray, shape (N,)
        u* [m]: where the wheel touches, relative to its centre.

    Notes
    -----
    Beyond the ends the profile is continued with its end values. The discrete maximum is
    taken over the offsets u = j dx, |j| <= m = floor(R / dx), in the scan order
    0, +dx, -dx, +2 dx, ... with a later offset replacing the best only if higher by more
    than :data:`TIE_M` (so of equal heights the nearest contact, and of a symmetric pair the
    one ahead, is kept). The compiled kernel finds the same result by branch and bound:
    a sparse table of interval maxima of h bounds every interval of offsets by
    max h + sqrt(R^2 - u_min^2), intervals below the best candidate found so far are
    skipped, and the candidates within 4 :data:`TIE_M` of the maximum are replayed in scan
    order (if the replay could depend on a skipped candidate, that point is scanned in full).
    Outputs are identical to the scan (tested bit for bit); the cost per point grows like
    the number of candidates near the maximum, about sqrt(R / dx) on rough profiles and
    O(1) on flat ground, instead of m ~ R / dx. Without numba the scan runs as numpy passes
    (cost N m: about 1200 passes for R = 0.3 m and dx = 0.5 mm).
    """
    h = np.asarray(heights_m, float)
    if h.ndim != 1 or h.size < 2:
        raise ParameterError("heights must be a 1-D array of at least two points")
    if not (math.isfinite(dx_m) and dx_m > 0):
        raise ParameterError(f"dx must be > 0 m, got {dx_m!r}")
    if radius_m is None or radius_m == 0:
        return h.copy(), np.full(h.size, np.nan), np.zeros(h.size)
    if not (math.isfinite(radius_m) and radius_m > 0):
        raise ParameterError(f"wheel radius must be > 0 m, got {radius_m!r}")
    R = float(radius_m)
    m = int(math.floor(R / dx_m + 1e-9))
    if m > 20000:
        raise ParameterError(
            f"wheel radius {R:g} m is {m} grid steps of dx = {dx_m:g} m; use a coarser grid"
        )
    if m == 0:
        best, best_u = h + R, np.zeros(h.size)
        centre = best - R
        slope = best_u / np.sqrt(np.maximum(R * R - best_u**2, (1e-6 * R) ** 2))
        return centre, slope, best_u
    return _envelope_scan(h, float(dx_m), R, m)


def _uneven_intervals(h: np.ndarray, m: int) -> list[tuple[int, int]]:
    """The intervals [a, b) of the points of ``h`` whose window h[i - m .. i + m] (the ends
    continued with the end values, as :func:`envelope` does) is not level: every point
    within m of a change of height, merged."""
    change = np.flatnonzero(h[1:] != h[:-1])  # h[c] != h[c + 1] (NaN: a change)
    if change.size == 0:
        return []
    # the window of i holds both c and c + 1 for c - m + 1 <= i <= c + m
    lo = np.maximum(change - (m - 1), 0)
    hi = np.minimum(change + (m + 1), h.size)
    new = np.flatnonzero(lo[1:] > hi[:-1]) + 1  # a gap before interval k
    starts = np.concatenate([[0], new])
    ends = np.concatenate([new - 1, [lo.size - 1]])
    return list(zip(lo[starts].tolist(), hi[ends].tolist(), strict=True))


def _envelope_scan(h: np.ndarray, dx_m: float, R: float, m: int):
    """The scan (m >= 1), evaluated only where the road is not level
    within one radius. Where the window h[i - m .. i + m] is level at L, every other
    candidate L + sqrt(R^2 - u^2) is lower than the contact under the centre, L + R, by
    at least R - sqrt(R^2 - dx^2) >> :data:`TIE_M`: the scan keeps (L + R, u = 0). The
    others are evaluated on their intervals with a margin of m points (each point reads
    its window only; the ends of the profile stay its ends), so the result is the whole
    scan's bit for bit (tested) at a cost that grows with the uneven stretches only.
    Returns (centre, slope, contact offset) as :func:`envelope`: on level windows
    (L + R) - R, 0 / R = 0 and 0, the numbers the formulas give there."""
    centre = h + R
    centre -= R
    slope = np.zeros(h.size)
    best_u = np.zeros(h.size)
    for a, b in _uneven_intervals(h, m):
        s0, s1 = max(0, a - m), min(h.size, b + m)
        sub = h[s0:s1]
        if _envelope_compiled is None:
            bs, us = _envelope_reference(sub, dx_m, R, m)
        else:
            padded = np.concatenate([np.full(m, sub[0]), sub, np.full(m, sub[-1])])
            # sqrt(max(R^2 - u^2, 0)) at u = j dx, elementwise as the scan computes it
            # (IEEE operations, correctly rounded square root: the same numbers)
            u = np.arange(m + 1) * dx_m
            rise = np.sqrt(np.maximum(R * R - u * u, 0.0))
            bs = np.empty(sub.size)
            us = np.empty(sub.size)
            _envelope_compiled(padded, sub.size, m, R, rise, dx_m, bs, us)
        bu = us[a - s0 : b - s0]
        centre[a:b] = bs[a - s0 : b - s0] - R
        slope[a:b] = bu / np.sqrt(np.maximum(R * R - bu**2, (1e-6 * R) ** 2))
        best_u[a:b] = bu
    return centre, slope, best_u


def gap_dip_m(radius_m: float, width_m: float) -> float:
    """Closed-form dip R - sqrt(R^2 - (w/2)^2) of a wheel over a gap of width w < 2R.

    Parameters
    ----------
    radius_m : float
        Wheel radius R [m].
    width_m : float
        Gap width w [m], < 2 R.
    """
    if width_m >= 2 * radius_m:
        raise ParameterError(
            f"gap width {width_m:g} m is not smaller than the wheel diameter {2 * radius_m:g} m"
        )
    return radius_m - math.sqrt(radius_m**2 - (width_m / 2.0) ** 2)


# --------------------------------------------------------------- exact edges, no grid
# Profiles made of level pieces joined by vertical edges (curbs, drops, rectangular bumps,
# potholes and thresholds, paving joints) have a closed-form envelope: the highest circle of
# radius R drawn about a level piece [lo, hi] of height h is the one about the piece's point
# nearest to the wheel centre x, so
#
#     c(x) = max over pieces within R of  h + sqrt(R^2 - d^2) - R,   d = dist(x, [lo, hi]),
#
# with the contact offset u* = clip(x, lo, hi) - x and the slope u* / sqrt(R^2 - u*^2).
# Evaluated at the wheel's exact position, with the edges at their true positions (no road
# grid: a 20 mm joint is 20 mm wide at every speed and time step).


def _edge_slope(u, R):  # pragma: no cover - compiled
    if u == 0.0:  # the level under the centre
        return 0.0
    q = R * R - u * u
    floor = (1e-6 * R) * (1e-6 * R)  # (1e-6 R)^2 as in envelope(), without a pow call
    return u / math.sqrt(q if q > floor else floor)


def _joints_point(xi, at, width, spacing, depth, R):  # pragma: no cover - compiled
    """(c, slope) at xi over level ground with grooves [at + k s, at + k s + w] of depth D
    (k >= 0): 0 on the level; over a groove the highest of its bottom and the circles about
    its two edges (the edge ahead kept at a tie, i.e. at the kink of a bridged groove)."""
    rel = xi - at
    if rel < 0.0:
        return 0.0, 0.0
    r = rel - math.floor(rel / spacing) * spacing
    if r >= width or r < 0.0:
        return 0.0, 0.0
    best = -depth
    bu = 0.0
    d_ahead = width - r
    if d_ahead <= R:
        cand = math.sqrt(R * R - d_ahead * d_ahead) - R
        if cand > best:
            best = cand
            bu = d_ahead
    if r <= R:
        cand = math.sqrt(R * R - r * r) - R
        if cand > best + TIE_M:
            best = cand
            bu = -r
    return best, _edge_slope(bu, R)


def _lippage_point(xi, at, width, spacing, depth, lip, R):  # pragma: no cover - compiled
    """(c, slope) at xi over paving joints with lippage: the pieces are indexed j = -1 (the
    ground before ``at``, level 0), j = 2 g (groove g, [at + g s, at + g s + w), floor at
    -D), j = 2 p - 1 (paver p >= 1 after groove p - 1, up to the next groove, level
    ``lip`` if p is odd else 0: the road steps up, then down, by the lippage at alternate
    joints). Of the level pieces within R, the highest circle about each piece's nearest
    point is kept, with the rule of :func:`_steps_kernel` (nearest, then ahead, at a tie)."""
    rel = xi - at
    if rel < 0.0:
        j = -1
    else:
        g = math.floor(rel / spacing)
        r = rel - g * spacing
        j = 2 * int(g) if r < width else 2 * int(g) + 1
    # the piece under the centre
    if j < 0:
        best = 0.0
    elif j % 2 == 0:
        best = -depth
    else:
        best = lip if ((j + 1) // 2) % 2 == 1 else 0.0
    bu = 0.0
    bd = 0.0
    jj = j + 1
    while True:  # pieces ahead within R, nearest first
        if jj % 2 == 0:
            lo = at + (jj // 2) * spacing
            lv = -depth
        else:
            p = (jj + 1) // 2
            lo = at + (p - 1) * spacing + width
            lv = lip if p % 2 == 1 else 0.0
        d = lo - xi
        if d > R:
            break
        cand = lv + math.sqrt(R * R - d * d) - R
        if cand > best + TIE_M or (abs(cand - best) <= TIE_M and d < bd):
            best = cand
            bu = d
            bd = d
        jj += 1
    jj = j - 1
    while jj >= -1:  # behind (at equal distance the one ahead is kept)
        if jj < 0:
            hi = at
            lv = 0.0
        elif jj % 2 == 0:
            hi = at + (jj // 2) * spacing + width
            lv = -depth
        else:
            p = (jj + 1) // 2
            hi = at + p * spacing
            lv = lip if p % 2 == 1 else 0.0
        d = xi - hi
        if d > R:
            break
        cand = lv + math.sqrt(R * R - d * d) - R
        if cand > best + TIE_M or (abs(cand - best) <= TIE_M and d < bd):
            best = cand
            bu = -d
            bd = d
        jj -= 1
    return best, _edge_slope(bu, R)


def _steps_kernel(x, lo, hi, level, R, c_out, s_out):  # pragma: no cover - compiled
    """(c, slope) at the points x over pieces ``[lo[k], hi[k])`` of height ``level[k]``
    (sorted, contiguous, the first and last unbounded). Of equal candidates the nearest
    contact, then the one ahead, is kept (the rule of the scan of :func:`envelope`). Written
    as one loop (a helper per point, even inlined, made it three times slower)."""
    K = lo.size
    k = 0
    for i in range(x.size):
        xi = x[i]
        # the piece holding xi (x is usually increasing: walk from the last one)
        while k < K - 1 and xi >= hi[k]:
            k += 1
        while k > 0 and xi < lo[k]:
            k -= 1
        best = level[k]
        bu = 0.0
        bd = 0.0  # distance of the best contact (0: the piece under the centre)
        j = k + 1
        while j < K:  # pieces ahead within R, nearest first
            d = lo[j] - xi
            if d > R:
                break
            cand = level[j] + math.sqrt(R * R - d * d) - R
            if cand > best + TIE_M or (abs(cand - best) <= TIE_M and d < bd):
                best = cand
                bu = d
                bd = d
            j += 1
        j = k - 1
        while j >= 0:  # behind (at equal distance the one ahead is kept)
            d = xi - hi[j]
            if d > R:
                break
            cand = level[j] + math.sqrt(R * R - d * d) - R
            if cand > best + TIE_M or (abs(cand - best) <= TIE_M and d < bd):
                best = cand
                bu = -d
                bd = d
            j -= 1
        c_out[i] = best
        s_out[i] = _edge_slope(bu, R)


def _joints_kernel(x, at, width, spacing, depth, lip, R, c_out, s_out):  # pragma: no cover
    if lip == 0.0:  # level pavers: today's kernel, unchanged
        for i in range(x.size):
            c_out[i], s_out[i] = _joints_point(x[i], at, width, spacing, depth, R)
    else:
        for i in range(x.size):
            c_out[i], s_out[i] = _lippage_point(x[i], at, width, spacing, depth, lip, R)


def _edge_block(kind, prm, lo, hi, level, i0, i1, radii, delay, lag, first, v, dt, exact,
                disp, vel):  # fmt: skip  # pragma: no cover - compiled
    """Inputs of every wheel at samples i0 .. i1 - 1 into ``disp``/``vel`` (n, m): wheel p
    copies wheel first[p] (same radius and lag) or is evaluated at its position (kind 0:
    joints with prm = (at, width, spacing, depth, lippage); kind 1: pieces lo, hi, level). The
    position is v dt (i - d_p) when the delays are whole samples (the rear reads the very
    positions the front read d samples earlier), else v t - lag."""
    m = radii.size
    n = i1 - i0
    step = v * dt
    x = np.empty(n)
    c = np.empty(n)
    s = np.empty(n)
    for p in range(m):
        if first[p] != p:
            continue
        for r in range(n):
            if exact:
                x[r] = step * float(i0 + r - delay[p])
            else:
                x[r] = v * (dt * (i0 + r)) - lag[p]
        if kind == 0:
            _joints_kernel(x, prm[0], prm[1], prm[2], prm[3], prm[4], radii[p], c, s)
        else:
            _steps_kernel(x, lo, hi, level, radii[p], c, s)
        for r in range(n):
            disp[r, p] = c[r]
            vel[r, p] = v * s[r]
    for p in range(m):
        q = first[p]
        if q != p:
            for r in range(n):
                disp[r, p] = disp[r, q]
                vel[r, p] = vel[r, q]


if NUMBA_AVAILABLE:
    # the point functions are inlined in the kernels (IEEE semantics, as njit_exact)
    _inline = numba.njit(cache=True, nogil=True, inline="always")
    _edge_slope = _inline(_edge_slope)
    _joints_point = _inline(_joints_point)
    _lippage_point = _inline(_lippage_point)
    _steps_kernel = njit_exact(_steps_kernel)
    _joints_kernel = njit_exact(_joints_kernel)
    _edge_block = njit_exact(_edge_block)


def _check_radius(radius_m) -> float:
    if not (isinstance(radius_m, (int, float)) and math.isfinite(radius_m) and radius_m > 0):
        raise ParameterError(f"wheel radius must be > 0 m, got {radius_m!r}")
    return float(radius_m)


class EdgeProfile:
    """A profile of level pieces joined by vertical edges, with its exact envelope.

    Either paving joints (``EdgeProfile.joints``) or a finite sequence of pieces
    (``EdgeProfile.steps``). Call it as ``profile(x, R) -> (c, dc/dx)`` at any positions, or
    fill a block of every wheel's inputs at once (:meth:`fill`, one compiled pass).
    """

    def __init__(self, kind: int, prm, lo, hi, level):
        self.kind = kind
        self.prm = np.asarray(prm, float)
        self.lo, self.hi, self.level = (np.asarray(a, float) for a in (lo, hi, level))

    @classmethod
    def joints(cls, at_m, width_m, spacing_m, depth_m, lippage_m=0.0) -> EdgeProfile:
        """Grooves of ``width_m`` and ``depth_m`` (below the lower paver) every
        ``spacing_m`` from ``at_m``; with ``lippage_m`` > 0 the pavers between them are
        alternately raised by it (the first after ``at_m`` raised), so at every joint the
        road steps up or down by the lippage (:func:`_lippage_point`)."""
        if not (0 < width_m < spacing_m and depth_m > 0):
            raise ParameterError("joints: need 0 < width < spacing and depth > 0")
        if not (math.isfinite(lippage_m) and lippage_m >= 0):
            raise ParameterError(f"joints: lippage must be >= 0 m, got {lippage_m!r}")
        e = np.zeros(1)
        return cls(0, (at_m, width_m, spacing_m, depth_m, lippage_m), e, e, e)

    @classmethod
    def steps(cls, breaks_m, levels_m) -> EdgeProfile:
        b = np.asarray(breaks_m, float)
        lv = np.asarray(levels_m, float)
        if b.ndim != 1 or b.size < 1 or lv.shape != (b.size + 1,) or np.any(np.diff(b) <= 0):
            raise ParameterError("steps: give K >= 1 increasing edges and K + 1 levels")
        lo = np.concatenate([[-np.inf], b])
        hi = np.concatenate([b, [np.inf]])
        return cls(1, np.zeros(5), lo, hi, lv)

    def __call__(self, x_m, radius_m: float) -> tuple[np.ndarray, np.ndarray]:
        R = _check_radius(radius_m)
        x = np.ascontiguousarray(x_m, float)
        c = np.empty(x.shape)
        s = np.empty(x.shape)
        if self.kind == 0:
            at, w, sp, d, lip = (float(v) for v in self.prm)
            _joints_kernel(x.ravel(), at, w, sp, d, lip, R, c.reshape(-1), s.reshape(-1))
        else:
            _steps_kernel(x.ravel(), self.lo, self.hi, self.level, R, c.reshape(-1),
                          s.reshape(-1))  # fmt: skip
        return c, s

    def fill(self, i0, i1, radii, delay, lag, first, v, dt, exact, disp, vel) -> None:
        """Every wheel's (c, v dc/dx) at samples i0 .. i1 - 1 into ``disp``, ``vel``."""
        if not NUMBA_AVAILABLE:  # the same loops, interpreted: correct but slow
            warn_fallback()
        _edge_block(
            self.kind, self.prm, self.lo, self.hi, self.level, int(i0), int(i1), radii,
            delay, lag, first, float(v), float(dt), bool(exact), disp, vel,
        )  # fmt: skip


def steps_envelope(x_m, breaks_m, levels_m, radius_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact centre path over a piecewise-constant profile with vertical edges.

    Parameters
    ----------
    x_m : array_like
        Wheel-centre positions [m] (any order; increasing is fastest).
    breaks_m : array_like, shape (K,)
        Positions of the edges [m], strictly increasing.
    levels_m : array_like, shape (K + 1,)
        Heights [m]: ``levels[0]`` before the first edge, ``levels[k]`` between edges k-1
        and k (an edge belongs to the piece after it), ``levels[K]`` after the last.
    radius_m : float
        Wheel radius R [m].

    Returns
    -------
    centre_m, slope : ndarray
        c(x) [m] and dc/dx [-] (section "exact edges" of this module: the highest circle
        about each level piece is the one about its point nearest to x).

    Notes
    -----
    Of equal candidates the nearest contact, then the one ahead, is kept (the rule of
    :func:`envelope`). A wheel centred over a gap narrower than 2R between equal levels is
    at the kink of the path; its slope there is the one of the edge ahead.
    """
    return EdgeProfile.steps(breaks_m, levels_m)(x_m, radius_m)


def joints_envelope(
    x_m,
    at_m: float,
    width_m: float,
    spacing_m: float,
    depth_m: float,
    radius_m: float,
    lippage_m: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Exact centre path over paving joints (grooves of ``width_m`` and ``depth_m`` every
    ``spacing_m`` from ``at_m``): 0 on the level, and over a groove the higher of its
    bottom and the circles about its two edges. A wheel (2R > w) bridges a groove deeper
    than its dip R - sqrt(R^2 - (w/2)^2) (:func:`gap_dip_m`); the path then has a kink at
    the groove's middle (slope -+(w/2) / sqrt(R^2 - (w/2)^2), the edge ahead kept at the
    kink itself). With ``lippage_m`` > 0 the pavers are alternately raised by it
    (:meth:`EdgeProfile.joints`)."""
    return EdgeProfile.joints(at_m, width_m, spacing_m, depth_m, lippage_m)(x_m, radius_m)


# --------------------------------------------------------------- random roads: footprint
# The rigid-wheel envelope above is right for features much deeper than the tyre's static
# deflection (joints, curbs, drops: the tread does not reach into them). The residual
# unevenness of a random road is a fraction of a millimetre, well inside the deflection
# (about 1 mm on a caster, 3 mm on a 24 in rear tyre of the presets): the tyre conforms to
# it over its contact patch and passes on the patch's mean height. That is the "fixed
# footprint" tyre model (Captain, Boghani & Wormley 1979, "Analytical tire models for
# dynamic vehicle simulation", Vehicle System Dynamics 8(1), 1-32: uniform pressure over a
# contact length l), the filter ISO 8608:2016, clause 6, Note 3, names for waves shorter
# than the contact patch, and the one the International Roughness Index builds in as a
# 250 mm moving average for a car tyre (Sayers & Karamihas 1998, "The Little Book of
# Profiling", UMTRI). A moving average over l is linear, with the gain
#
#     H(n) = sin(pi n l) / (pi n l)        (n in cycles/m; 1 for n l -> 0)
#
# on every line of the random road: the time route multiplies the lines of the series by
# it (:func:`enveloped_profile`), the spectral route the input cross-spectra by H_p H_q
# (:func:`footprint_gain`), so the two routes see the same road.
#
# Contact length per wheel radius: the chord of a circle of radius R pressed by delta,
# l = 2 sqrt(2 R delta - delta^2), with delta = FOOTPRINT_DEFLECTION_RATIO * R (a tyre
# deflected by 1 % of its radius, [A]: manual_planar's tyres at their static loads
# deflect 3.0 mm on the 0.305 m rear wheels, 0.98 %, and 0.97 mm on the 0.0762 m casters,
# 1.3 %). It depends on the radius only (not on a tyre stiffness a calibration moves):
# l = 86.1 mm for a 24 in wheel, 21.5 mm for a 6 in caster.

#: Static tyre deflection as a fraction of the wheel radius for the footprint length [-].
FOOTPRINT_DEFLECTION_RATIO = 0.01


def contact_length_m(radius_m: float | None) -> float:
    """Footprint length l = 2 sqrt(2 R d - d^2), d = :data:`FOOTPRINT_DEFLECTION_RATIO` R
    [m] of a wheel of radius ``radius_m`` (0 for point contact: ``None`` or 0)."""
    if not radius_m:
        return 0.0
    R = _check_radius(radius_m)
    d = FOOTPRINT_DEFLECTION_RATIO * R
    return 2.0 * math.sqrt(2.0 * R * d - d * d)


def footprint_gain(n_cycles_per_m, radius_m: float | None) -> np.ndarray:
    """Gain H(n) = sinc(n l) of the tyre footprint on a random road's line at n cycles/m.

    Parameters
    ----------
    n_cycles_per_m : array_like
        Spatial frequencies [cycles/m].
    radius_m : float or None
        Wheel radius [m]; ``None`` or 0 (point contact) gives ones.

    Returns
    -------
    ndarray
        H(n) [-], real, 1 at n = 0, zero at n = k / l, below 1 / (pi n l) in magnitude
        beyond (the comment block above: the fixed-footprint model).
    """
    n = np.asarray(n_cycles_per_m, float)
    length = contact_length_m(radius_m)
    if length == 0.0:
        return np.ones_like(n)
    return np.sinc(n * length)


def enveloped_profile(profile, radius_m: float | None):
    """The random road ``profile`` (a :class:`~wheelvib.excitation.roads.RandomProfile`) as
    a wheel of radius ``radius_m`` feels it: every line times :func:`footprint_gain`.
    Point contact (``None`` or 0) returns ``profile`` itself."""
    if not radius_m:
        return profile
    k = profile.k_first + np.arange(profile.band_spectra.shape[1])
    gain = footprint_gain(k / profile.period_m, radius_m)
    return dataclasses.replace(
        profile,
        band_spectra=profile.band_spectra * gain[None, :],
        description=f"{profile.description}; footprint {contact_length_m(radius_m) * 1e3:.3g} mm",
    )
