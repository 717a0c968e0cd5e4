"""Per-wheel road inputs: wheelbase delay, left/right tracks, wheel radius.

The chair moves at a constant speed v. Road coordinate x: the front contact points start at
x = 0, so at time t the front wheels are at x = v t and the rear wheels at x = v t - L, L the
wheelbase (``model.geometry.wheelbase_m``). Right wheels run in the right track, left wheels
in the left one. A rear wheel therefore sees the front wheel's track delayed by tau = L / v.

Exact delay: :func:`delay_time_step` shortens a requested time step to tau / ceil(tau / dt), so
that the delay is a whole number d of samples. The road is then sampled on a spatial grid on
which both axles fall on grid points, and ``rear[i] == front[i - d]`` holds exactly (bit for
bit) for equal wheel radii. With any other dt the rear wheels are sampled at their exact
positions (Fourier shift for random roads, linear interpolation on a fine grid for events).

Velocities y0'(t) are v times the slope of the wheel-centre path: the exact derivative of the
Fourier series for random roads (point contact), the contact-geometry slope for finite-radius
wheels (:mod:`wheelvib.excitation.enveloping`), or the analytic dh/dx of a smooth event under
point contact. Nothing is differenced in time.

Models without axle/side data (e.g. the one-input ``seated4`` preset) treat an input with no
``axle`` as a front wheel and one with no ``side`` as a right-track wheel.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from wheelvib.errors import ParameterError
from wheelvib.excitation.base import (
    DEFAULT_CHUNK_SAMPLES,
    OutputArena,
    WheelInputs,
    chunk_ranges,
    generated_inputs,
)
from wheelvib.excitation.enveloping import (
    EdgeProfile,
    _kink_compiled,
    envelope,
    enveloped_profile,
)
from wheelvib.excitation.events import RoadEvent, exact_centre_path
from wheelvib.excitation.roads import (
    DEFAULT_WAVINESS,
    MultiBlockSampler,
    RandomProfile,
    class_value_m3,
    generate_profile,
    sample_many,
    sample_many_into,
)
from wheelvib.excitation.sines import n_time_samples, time_vector
from wheelvib.io.profiles import MeasuredProfile
from wheelvib.model.topology import Model

#: ISO 2631-1:1997 frequency band of the weightings [Hz]: the default temporal band.
DEFAULT_BAND_HZ = (0.5, 80.0)


@dataclass(frozen=True)
class WheelLayout:
    """Where each input sits on the chair.

    Attributes
    ----------
    input_names : tuple of str
    lag_m : ndarray, shape (m,)
        Distance behind the front axle [m]: 0 for front wheels, L for rear ones.
    track : ndarray of int, shape (m,)
        0 = right track, 1 = left track.
    radius_m : tuple of (float or None)
    wheelbase_m, track_width_m : float
    """

    input_names: tuple[str, ...]
    lag_m: np.ndarray
    track: np.ndarray
    radius_m: tuple[float | None, ...]
    wheelbase_m: float
    track_width_m: float

    def delays_s(self, speed_m_s: float) -> np.ndarray:
        return self.lag_m / speed_m_s


def wheel_layout(model: Model) -> WheelLayout:
    """The :class:`WheelLayout` of a model (geometry defaults: wheelbase 0, track 0.56 m).

    Parameters
    ----------
    model : Model
        The wheelchair model; its inputs (the wheels: axle, side, radius) and geometry
        (wheelbase, track) place each wheel on the road.

    Returns
    -------
    WheelLayout
        Input names, each wheel's lag behind the front axle [m], track index and radius [m].
    """
    g = model.geometry
    L = 0.0 if g is None else float(g.wheelbase_m)
    B = 0.56 if g is None else float(g.track_width_m)
    lag = np.array([L if w.axle == "rear" else 0.0 for w in model.inputs])
    track = np.array([1 if w.side == "left" else 0 for w in model.inputs], dtype=int)
    return WheelLayout(
        model.input_names, lag, track, tuple(w.wheel_radius_m for w in model.inputs), L, B
    )


def _check_speed(speed_m_s: float) -> float:
    if not (isinstance(speed_m_s, (int, float)) and math.isfinite(speed_m_s) and speed_m_s > 0):
        raise ParameterError(f"speed must be > 0 m/s, got {speed_m_s!r}")
    return float(speed_m_s)


def delay_time_step(
    model: Model, speed_m_s: float, dt_s: float, *, layout: WheelLayout | None = None
) -> float:
    """Largest dt' <= ``dt_s`` making the front-rear delay L/v a whole number of samples.

    Parameters
    ----------
    model : Model
        The wheelchair model; its inputs (the wheels: axle, side, radius) and geometry
        (wheelbase, track) place each wheel on the road.
    speed_m_s : float
        Forward speed [m/s], > 0.
    dt_s : float
        The requested time step [s]; the one returned is at most this.
    layout : WheelLayout, optional
        The model's :func:`wheel_layout`, if the caller holds it (not derived again).
    """
    v = _check_speed(speed_m_s)
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ParameterError(f"dt must be > 0 s, got {dt_s!r}")
    tau = float((layout or wheel_layout(model)).lag_m.max(initial=0.0)) / v
    if tau <= 0:
        return float(dt_s)
    return tau / math.ceil(tau / dt_s - 1e-9)


def _delay_samples(layout: WheelLayout, speed: float, dt: float) -> tuple[np.ndarray, bool]:
    d = layout.lag_m / (speed * dt)
    rounded = np.round(d)
    exact = bool(np.all(np.abs(d - rounded) < 1e-6))
    return (rounded.astype(int) if exact else d), exact


def check_duration(
    model: Model, speed_m_s: float, duration_s: float, *, layout: WheelLayout | None = None
) -> None:
    """Raise if the ride is shorter than the front-rear delay (the rear never sees the road
    the front saw; ``layout``: the model's :func:`wheel_layout`, if the caller holds it)."""
    layout = layout or wheel_layout(model)
    tau = float(layout.lag_m.max(initial=0.0)) / _check_speed(speed_m_s)
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ParameterError(f"duration must be > 0 s, got {duration_s!r}")
    if duration_s <= tau:
        raise ParameterError(
            f"duration {duration_s:g} s is not longer than the front-rear delay wheelbase/speed "
            f"= {layout.wheelbase_m:g} m / {speed_m_s:g} m/s = {tau:g} s"
        )


def check_band(band_hz: Sequence[float], dt_s: float) -> tuple[float, float]:
    """Validate a temporal band against the sample rate 1/dt (Nyquist)."""
    f_lo, f_hi = float(band_hz[0]), float(band_hz[1])
    if not (math.isfinite(f_lo) and math.isfinite(f_hi) and 0 < f_lo < f_hi):
        raise ParameterError(f"band must satisfy 0 < f_min < f_max, got ({f_lo!r}, {f_hi!r}) Hz")
    if f_hi >= 0.5 / dt_s:
        raise ParameterError(
            f"sample rate {1 / dt_s:g} Hz (dt = {dt_s:g} s) is too low for the band up to "
            f"{f_hi:g} Hz: it needs more than {2 * f_hi:g} Hz; use dt < {0.5 / f_hi:.4g} s"
        )
    return f_lo, f_hi


# ---------------------------------------------------------------------------- random roads
def _random_road_plan(model: Model, profile: RandomProfile, speed_m_s: float, duration_s: float,
                      dt_s: float, layout: WheelLayout | None = None):  # fmt: skip
    """Checks and per-wheel sampling plan shared by the in-memory and chunked routes.

    Returns (v, n_samples, layout, exact, groups, wheel): ``groups`` maps (track, shift_m,
    radius_m) to the largest grid offset needed, ``wheel[p] = (key, offset)``: input p at time
    sample i reads grid point i + offset of the series shifted by shift_m, as a wheel of
    radius_m feels it (:func:`~wheelvib.excitation.enveloping.enveloped_profile`).
    """
    v = _check_speed(speed_m_s)
    layout = layout or wheel_layout(model)
    check_duration(model, v, duration_s, layout=layout)
    if not math.isclose(profile.dx_m, v * dt_s, rel_tol=1e-9):
        raise ParameterError(
            f"profile dx = {profile.dx_m:g} m does not equal speed * dt = {v * dt_s:g} m"
        )
    n_t = n_time_samples(duration_s, dt_s)
    needed = n_t + int(math.ceil(layout.lag_m.max(initial=0.0) / profile.dx_m))
    # a profile of the largest period (RANDOM_ROAD_MAX_POINTS) repeats: both routes index it
    # modulo its period
    if needed > profile.n_points and profile.n_points < RANDOM_ROAD_MAX_POINTS:
        raise ParameterError(
            f"profile of {profile.period_m:g} m is too short for {duration_s:g} s at {v:g} m/s "
            "plus the wheelbase"
        )
    L = layout.wheelbase_m
    _, exact = _delay_samples(layout, v, dt_s)
    d_front = int(round(L / profile.dx_m)) if exact else 0
    wheel = []
    groups: dict[tuple[int, float, float], int] = {}
    for p in range(len(layout.input_names)):
        track = int(layout.track[p])
        ahead = float(L - layout.lag_m[p])  # distance ahead of the rear start
        radius = float(layout.radius_m[p] or 0.0)  # the tyre's footprint filter
        if exact:
            key, off = (track, 0.0, radius), (d_front if ahead > 0 else 0)
        else:
            key, off = (track, ahead, radius), 0
        wheel.append((key, off))
        groups[key] = max(groups.get(key, 0), off)
    return v, n_t, layout, exact, groups, wheel


def _random_description(profile: RandomProfile, v: float, L: float, exact: bool) -> str:
    return f"{profile.description}; {v:g} m/s, rear delay {L / v:g} s" + (
        "" if exact else " (Fourier-shifted)"
    )


def random_road_inputs(
    model: Model,
    profile: RandomProfile,
    speed_m_s: float,
    duration_s: float,
    dt_s: float,
    *,
    layout: WheelLayout | None = None,
    samples: dict | None = None,
    scale: float | None = None,
) -> WheelInputs:
    """Sample a :class:`RandomProfile` under every wheel (through its tyre's footprint,
    :func:`~wheelvib.excitation.enveloping.enveloped_profile`; point contact without radius).

    The profile must have been generated with ``dx = speed * dt``; grid point i is the road
    coordinate x = i dx - L (the rear start). Front wheels are at grid i + d, d = L / dx.

    Parameters
    ----------
    layout : WheelLayout, optional
        The model's :func:`wheel_layout`, if the caller holds it (not derived again).
    samples : dict, optional
        A store of this profile's sampled series, keyed by (track, shift, footprint radius),
        read where present and filled where not (issue 24: a calibration changing only the
        caster radius samples the rear wheels' series once; the store belongs to one
        ``profile``, speed and step).
    scale : float, optional
        A factor on every height and slope: the profile's lines scale as sqrt(Gd(n0)), so
        the profile of Gd(n0) = g, sampled, is that of g0 times sqrt(g / g0) to round-off
        (tests/excitation/test_road_input_store.py).
    """
    v, n_t, layout, exact, groups, wheel = _random_road_plan(
        model, profile, speed_m_s, duration_s, dt_s, layout
    )
    t = time_vector(duration_s, dt_s)
    dmax = max((off for _, off in wheel), default=0)
    if samples is None and n_t + dmax <= profile.n_points:
        # no store to fill: the period straight into the record's columns (the same
        # numbers as the group arrays' slices below, in a third of the memory while the
        # profile is about as long as the ride; a short record of a long profile is
        # copied out, so that it does not keep the whole period alive)
        D, V, dmax = _whole_period_columns(profile, wheel, n_t)
        disp, vel = D[dmax : dmax + n_t], V[dmax : dmax + n_t]
        if D.shape[0] > 2 * (n_t + dmax):
            disp, vel = disp.copy(), vel.copy()
            del D, V
        vel *= v
        if scale is not None:
            disp *= scale
            vel *= scale
        return WheelInputs(time_s=t, displacement_m=disp, velocity_m_s=vel,
                           input_names=layout.input_names,
                           description=_random_description(profile, v, layout.wheelbase_m, exact),
                           dt_s=dt_s)  # fmt: skip
    store = {} if samples is None else samples
    cache = {}
    missing = [key for key in groups if key not in store]
    fresh = dict(zip(missing, _sample_groups(profile, missing), strict=True))
    for key in groups:
        got = store.pop(key, None)  # re-inserted: the store's last entries are the latest
        if got is None:
            got = fresh[key]
        store[key] = cache[key] = got
    disp = np.empty((n_t, len(layout.input_names)))
    vel = np.empty_like(disp)
    for p, (key, off) in enumerate(wheel):
        h, dh = cache[key]
        if off + n_t <= profile.n_points:  # the same numbers as the index modulo N
            idx = slice(off, off + n_t)
        else:
            idx = (np.arange(n_t) + off) % profile.n_points
        disp[:, p] = h[idx]
        vel[:, p] = v * dh[idx]
    if scale is not None:
        disp *= scale
        vel *= scale
    return WheelInputs(
        time_s=t,
        displacement_m=disp,
        velocity_m_s=vel,
        input_names=layout.input_names,
        description=_random_description(profile, v, layout.wheelbase_m, exact),
        dt_s=dt_s,
    )


#: Grid points of a random road evaluated per chirp-z block, at least (bounds memory and
#: cost); the block grows with the number of lines K up to RANDOM_BLOCK_MAX_POINTS, so that
#: the cost per point, ~ (K + block) / block FFT work, stays bounded (linear in the ride).
RANDOM_BLOCK_POINTS = 1 << 16
RANDOM_BLOCK_MAX_POINTS = 1 << 20
#: Largest period of a ride's random road [grid points] (8.4 km at dx = 1 mm: 2.3 h at
#: 1 m/s and 1 kHz). Longer rides repeat the profile, which keeps memory and the cost per
#: sample bounded whatever the duration; the spectrum (a_w, VDV) is that of the stationary
#: road, the extremes (MTVV, peaks, crest factor) of a ride longer than one period are
#: those of one period (ride notes say so).
RANDOM_ROAD_MAX_POINTS = 1 << 23
#: Largest period [grid points] that the chunked route evaluates whole, by one inverse FFT
#: per track, footprint and output (heights, slopes) straight into the chunks' columns, as
#: the in-memory route does (the chunks are its inputs bit for bit): 2^22 points, 69.9 min
#: at 1 m/s and 1 kHz (task ``long``; 2^19 before, 8.7 min). The whole period costs a
#: fraction of the chirp-z blocks a point, and more so the longer the ride (a 60-min ride's
#: inputs 0.31-0.32 against 2.5-2.7 us/step), in memory that grows with the period: the
#: columns (2 m doubles a point) and the transforms' work, about 100 bytes a point resident
#: above 2^19 points (``roads._sample_into_split``, every residue of a request in one call
#: since task ``hour``: 96 before; 128 at most 2^19), 365 MB at 1 h,
#: which ``road_spec.record_cost`` estimates before anything is allocated. Longer periods (up to
#: RANDOM_ROAD_MAX_POINTS, which stays above this bound) take the chirp-z blocks: memory
#: bounded by the block, the same numbers to round-off (5e-15 of the r.m.s.).
#: docs/performance.md, "Long random rides (`long`)".
RANDOM_WHOLE_MAX_POINTS = 1 << 22

#: The bound a ride takes instead when its whole period does not fit its memory budget (the
#: bound before task ``long``): longer periods then take the chirp-z blocks, whose memory is
#: bounded by the block (:func:`wheelvib.ride.check_ride`; docs/rides.md).
RANDOM_WHOLE_BUDGET_POINTS = 1 << 19


def _chunk_bounds(n: int, chunk: int):
    return chunk_ranges(n, chunk)  # lazy: any length (a 1-sample tail is merged)


def iter_random_road_inputs(
    model: Model,
    profile: RandomProfile,
    speed_m_s: float,
    duration_s: float,
    dt_s: float,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    *,
    layout: WheelLayout | None = None,
    whole_max_points: int | None = None,
):
    """:func:`random_road_inputs`, generated chunk by chunk in bounded memory.

    A period of at most ``RANDOM_WHOLE_MAX_POINTS`` grid points (70 min at 1 m/s and 1 kHz)
    is evaluated whole, once (:meth:`RandomProfile.sample`, as :func:`random_road_inputs`:
    the chunks are its inputs bit for bit; about 100 bytes a grid point of the period while
    the chunks are read). A longer one is evaluated with :meth:`RandomProfile.sample_block` in
    aligned blocks of ``RANDOM_BLOCK_POINTS`` grid points, each grid point once; the rear
    wheels read the same evaluated numbers as the front ones, so ``rear[i] == front[i - d]``
    holds bit for bit here too. Those samples equal the in-memory ones to round-off (about
    1e-15 of the r.m.s. height; the in-memory route uses one inverse FFT).

    Parameters
    ----------
    model : Model
        The wheelchair model; its inputs (the wheels: axle, side, radius) and geometry
        (wheelbase, track) place each wheel on the road.
    profile : RandomProfile
        The random profile (:func:`iso8608_profile_for`, or
        :class:`wheelvib.excitation.roads.RandomProfile`), each wheel's track sampled from it.
    speed_m_s : float
        Forward speed [m/s], > 0.
    duration_s : float
        Length of the ride [s] (time of the first sample 0).
    dt_s : float
        Time step of the inputs [s].
    chunk_samples : int
        Time samples per yielded :class:`WheelInputs` (default 16,384; the last chunk may be
        shorter).
    layout : WheelLayout, optional
        The model's :func:`wheel_layout`, if the caller holds it (not derived again).
    whole_max_points : int, optional
        The bound of the whole-period route instead of ``RANDOM_WHOLE_MAX_POINTS`` (a ride
        whose budget the whole period would exceed passes ``RANDOM_WHOLE_BUDGET_POINTS``).
    """
    bound = RANDOM_WHOLE_MAX_POINTS if whole_max_points is None else int(whole_max_points)
    v, n_t, layout, exact, groups, wheel = _random_road_plan(
        model, profile, speed_m_s, duration_s, dt_s, layout
    )
    bounds = _chunk_bounds(n_t, chunk_samples)
    desc = _random_description(profile, v, layout.wheelbase_m, exact)
    dmax = max((off for _, off in wheel), default=0)
    if profile.n_points <= bound and n_t + dmax <= profile.n_points:
        yield from _whole_period_chunks(profile, v, wheel, bounds, OutputArena(n_t + 64),
                                        layout, desc, dt_s, n_t)  # fmt: skip
        return
    m = len(layout.input_names)
    arena = OutputArena(n_t * (1 + 2 * m) + 64)
    if profile.n_points <= bound:
        yield from _wrapped_period_chunks(profile, v, groups, wheel, bounds, arena, layout,
                                          desc, dt_s)  # fmt: skip
        return
    yield from _block_chunks(profile, v, groups, wheel, bounds, arena, layout, desc, dt_s)


def _wrapped_period_chunks(profile, v, groups, wheel, bounds, arena, layout, desc, dt_s):
    """The chunks of a ride longer than its (whole-evaluated) period: each group's period
    held (:func:`_sample_groups`) and indexed modulo its length."""
    m, N = len(layout.input_names), profile.n_points
    whole = dict(zip(groups, _sample_groups(profile, list(groups)), strict=True))
    for k0, k1 in bounds:
        disp = arena.empty((k1 - k0, m))
        vel = arena.empty((k1 - k0, m))
        for p, (key, off) in enumerate(wheel):
            h, dh = whole[key]
            if off + k1 <= N:  # the same numbers as the index modulo N
                idx = slice(off + k0, off + k1)
            else:
                idx = (np.arange(k0, k1) + off) % N
            disp[:, p] = h[idx]
            np.multiply(dh[idx], v, out=vel[:, p])
        yield generated_inputs(arena.arange_times(k0, k1, dt_s), disp, vel,
                               layout.input_names, desc, dt_s)  # fmt: skip


def _block_chunks(profile, v, groups, wheel, bounds, arena, layout, desc, dt_s):
    """The chunks of a period longer than ``RANDOM_WHOLE_MAX_POINTS``: the groups' chirp-z
    blocks (:class:`_GridBlocks`), every grid point evaluated once for all wheels."""
    m, keys = len(layout.input_names), list(groups)
    envs = {r: enveloped_profile(profile, r) for r in {k[2] for k in keys}}
    sampler = MultiBlockSampler([(envs[k[2]], k[0], k[1]) for k in keys])
    K = int(profile.band_spectra.shape[1])
    block = int(min(RANDOM_BLOCK_MAX_POINTS, max(RANDOM_BLOCK_POINTS, K // 2)))
    grid = _GridBlocks(sampler, block)
    row = {key: i for i, key in enumerate(keys)}
    for k0, k1 in bounds:
        grid.drop_before(k0)
        disp = arena.empty((k1 - k0, m))
        vel = arena.empty((k1 - k0, m))
        for p, (key, off) in enumerate(wheel):
            h, dh = grid.get(row[key], k0 + off, k1 + off)
            disp[:, p] = h
            np.multiply(dh, v, out=vel[:, p])
        yield generated_inputs(
            arena.arange_times(k0, k1, dt_s), disp, vel, layout.input_names, desc, dt_s
        )


def _whole_period_columns(profile, wheel, n_t):
    """(D, V, dmax): each (track, shift, radius) group's heights and slopes of the whole
    period transformed straight into the columns of two (dmax + N, m) arrays, a wheel's
    column shifted by its grid offset (row dmax + i of wheel p's column is grid point
    i + offset_p of its group), so that the inputs' samples are rows dmax ... dmax + n_t - 1:
    displacements a slice, velocities the slice times v in place (the same numbers as v
    times the slopes' slice). A wheel sharing its group with an earlier one copies that
    column. 64 bytes a grid point; no other array of the period's size."""
    N, m = profile.n_points, len(wheel)
    dmax = max((off for _, off in wheel), default=0)
    rows = dmax + N
    buf = np.empty(2 * rows * m)
    D, V = buf[: rows * m].reshape(rows, m), buf[rows * m :].reshape(rows, m)
    first: dict = {}
    outs = []
    for p, (key, off) in enumerate(wheel):
        if key not in first:
            first[key] = (p, off)
            start = (dmax - off) * m + p  # grid point j of the group at row dmax - off + j
            step = buf.itemsize
            outs.append(
                np.lib.stride_tricks.as_strided(
                    buf[start:], shape=(2, N), strides=(rows * m * step, m * step)
                )
            )
    envs = {r: enveloped_profile(profile, r) for r in {k[2] for k in first}}
    sample_many_into([(envs[k[2]], k[1], k[0]) for k in first], outs)
    for q, (key, off) in enumerate(wheel):
        p, off_p = first[key]
        if p != q:
            a = dmax - off_p + off
            D[dmax : dmax + n_t, q] = D[a : a + n_t, p]
            V[dmax : dmax + n_t, q] = V[a : a + n_t, p]
    return D, V, dmax


def _whole_period_chunks(profile, v, wheel, bounds, arena, layout, desc, dt_s, n_t):
    """The chunks of a period evaluated whole (:func:`_whole_period_columns`: the chunks'
    memory, which a consumer keeping one chunk keeps), :func:`random_road_inputs`' bit
    for bit."""
    D, V, dmax = _whole_period_columns(profile, wheel, n_t)
    for k0, k1 in bounds:
        disp, vel = D[dmax + k0 : dmax + k1], V[dmax + k0 : dmax + k1]
        vel *= v
        yield generated_inputs(arena.arange_times(k0, k1, dt_s), disp, vel,
                               layout.input_names, desc, dt_s)  # fmt: skip


def _sample_groups(profile: RandomProfile, keys) -> list[tuple[np.ndarray, np.ndarray]]:
    """(heights, slopes) of the whole period for each (track, shift, radius) key:
    ``enveloped_profile(profile, radius).sample(shift, track)``, batched (:func:`sample_many`)."""
    envs = {r: enveloped_profile(profile, r) for r in {k[2] for k in keys}}
    return sample_many([(envs[k[2]], k[1], k[0]) for k in keys])


class _GridBlocks:
    """Grid values of every (track, shift, radius) request of a :class:`MultiBlockSampler`,
    evaluated once each in aligned blocks of ``block`` points, all requests together (so
    that front and rear wheels read the very same numbers) and dropped once passed."""

    def __init__(self, sampler: MultiBlockSampler, block: int) -> None:
        self.sampler = sampler
        self.block = max(2, int(block))
        self._blocks: dict[int, list[tuple[np.ndarray, np.ndarray]]] = {}

    def drop_before(self, j: int) -> None:
        """Forget the blocks wholly before grid point ``j``."""
        for b in [b for b in self._blocks if b < j // self.block]:
            del self._blocks[b]

    def get(self, i: int, j0: int, j1: int) -> tuple[np.ndarray, np.ndarray]:
        """(h, dh/dx) of request ``i`` at grid points j0 ... j1 - 1 (views within a block)."""
        B = self.block
        b0, b1 = j0 // B, (j1 - 1) // B
        for b in range(b0, b1 + 1):
            if b not in self._blocks:
                self._blocks[b] = self.sampler.sample(b * B, B)
        parts = [
            (self._blocks[b][i], max(j0 - b * B, 0), min(j1 - b * B, B)) for b in range(b0, b1 + 1)
        ]
        if len(parts) == 1:
            (h, dh), a, e = parts[0]
            return h[a:e], dh[a:e]
        return (
            np.concatenate([h[a:e] for (h, _), a, e in parts]),
            np.concatenate([dh[a:e] for (_, dh), a, e in parts]),
        )


def iso8608_profile_for(
    model: Model,
    road_class: str | None,
    v: float,
    duration_s: float,
    dt_s: float,
    seed: int | None,
    gd_n0_m3: float | None,
    waviness: float,
    band_hz: Sequence[float],
    coherence: str,
    *,
    layout: WheelLayout | None = None,
) -> RandomProfile:
    """The ISO 8608 :class:`RandomProfile` a ride of ``duration_s`` at ``v`` needs (the grid
    dx = v dt, the length v duration + wheelbase; ``layout``: the model's
    :func:`wheel_layout`, if the caller holds it)."""
    layout = layout or wheel_layout(model)
    check_duration(model, v, duration_s, layout=layout)
    f_lo, f_hi = check_band(band_hz, dt_s)
    g = class_value_m3(road_class) if gd_n0_m3 is None else float(gd_n0_m3)
    n_steps = n_time_samples(duration_s, dt_s)
    points = n_steps + math.ceil(layout.wheelbase_m / (v * dt_s)) + 1
    length = min(points, RANDOM_ROAD_MAX_POINTS) * v * dt_s
    desc = (
        f"ISO 8608:2016 class {road_class.upper()} (Gd(n0) = {g:.4g} m^3)"
        if gd_n0_m3 is None
        else f"ISO 8608 spectrum Gd(n0) = {g:.4g} m^3"
    )
    return generate_profile(
        g,
        length,
        v * dt_s,
        seed=seed,
        waviness=waviness,
        band_cycles_per_m=(f_lo / v, f_hi / v),
        coherence=coherence,
        track_width_m=layout.track_width_m,
        description=f"{desc}, w = {waviness:g}, {f_lo:g}-{f_hi:g} Hz, {coherence} tracks, "
        f"seed {seed}",
    )


def iso8608_inputs(
    model: Model,
    road_class: str | None,
    speed_m_s: float,
    duration_s: float,
    dt_s: float,
    seed: int | None = None,
    gd_n0_m3: float | None = None,
    waviness: float = DEFAULT_WAVINESS,
    band_hz: Sequence[float] = DEFAULT_BAND_HZ,
    coherence: str = "isotropic",
    *,
    layout: WheelLayout | None = None,
) -> tuple[WheelInputs, RandomProfile]:
    """ISO 8608 random-road inputs for every wheel.

    The spatial band is ``band_hz / speed`` (0.5-80 Hz by default, the ISO 2631-1 band), the
    grid dx = speed * dt, the profile length speed * duration + wheelbase.

    Parameters
    ----------
    model : Model
        The wheelchair model; its inputs (the wheels: axle, side, radius) and geometry
        (wheelbase, track) place each wheel on the road.
    road_class : str or None
        ISO 8608:2016 class letter "A"-"H" (Table 1, geometric mean Gd(n0)); ignored when
        ``gd_n0_m3`` is given.
    speed_m_s : float
        Forward speed [m/s], > 0.
    duration_s : float
        Length of the ride [s] (time of the first sample 0).
    dt_s : float
        Time step of the inputs [s].
    seed : int, optional
        Seed of the random phases (None: fresh randomness).
    gd_n0_m3 : float, optional
        Displacement PSD at n0 = 0.1 cycles/m [m^3] (ISO 8608:2016, 5.3), instead of a class.
    waviness : float
        Exponent w of Gd(n) = Gd(n0) (n / n0)^-w (default 2, ISO 8608:2016, 5.3).
    band_hz : (float, float)
        Temporal band [Hz] the profile covers at this speed (default 0.5-80 Hz, ISO 2631-1).
    coherence : {"isotropic", "identical", "independent"}
        How the left and right tracks are related (:mod:`wheelvib.excitation.roads`).
    layout : WheelLayout, optional
        The model's :func:`wheel_layout`, if the caller holds it (not derived again).

    Returns
    -------
    inputs : WheelInputs
    profile : RandomProfile
    """
    v = _check_speed(speed_m_s)
    layout = layout or wheel_layout(model)
    profile = iso8608_profile_for(
        model, road_class, v, duration_s, dt_s, seed, gd_n0_m3, waviness, band_hz, coherence,
        layout=layout,
    )  # fmt: skip
    return random_road_inputs(model, profile, v, duration_s, dt_s, layout=layout), profile


# ------------------------------------------------------------------ events and measurements
HeightsFn = Callable[
    [np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray | None, np.ndarray | None]
]


class _SpatialPlan:
    """The fine spatial grid of :func:`spatial_inputs` and how each wheel samples it.

    Grid index j <-> x = x0 + j dx. :meth:`block` returns the inputs at time samples
    [i0, i1): it evaluates the profile and each wheel's envelope only on the grid points those
    samples read, plus a halo of ceil(R_max / dx) + 2 points on either side (clipped at the
    grid's ends, where the envelope continues the profile with its end values, as for the
    whole grid). The envelope at a point only looks R either side, so every block gives the
    values of the whole-grid computation, bit for bit.
    """

    def __init__(self, model, heights, speed_m_s, duration_s, dt_s, smooth, dx_max_m,
                 layout=None):  # fmt: skip
        v = _check_speed(speed_m_s)
        layout = layout or wheel_layout(model)
        check_duration(model, v, duration_s, layout=layout)
        self.v = v
        self.dt_s = float(dt_s)
        self.n_t = n_time_samples(duration_s, dt_s)
        self.layout = layout
        radii = _wheel_radii(layout, smooth)
        dx_target = min([dx_max_m] + [r / 50.0 for r in radii])
        step = v * dt_s
        # m grid steps per time step, so that dx <= dx_target. For a smooth profile (a
        # measured one, or smooth events) ridden slowly (v dt < dx_target) the grid is not
        # refined with the time step: it stays at dx = q v dt <= dx_target and the wheels'
        # positions are interpolated on it (the envelope's cost is per grid point, so a grid
        # tied to v dt made a measured profile at 0.1 m/s ten times dearer than at 1 m/s).
        # Features with vertical edges keep the grid of v dt: their sampled edges move with
        # the grid by up to one step (a joint of width w reads as about w + dx).
        self.m = max(1, int(math.ceil(step / dx_target - 1e-9)))
        coarse = smooth and self.m == 1
        self.q = max(1, int(math.floor(dx_target / step + 1e-9))) if coarse else 1
        self.dx = dx = step * self.q / self.m
        r_max = max(radii, default=0.0)
        L = layout.wheelbase_m
        self.pad = int(math.ceil((r_max + 2 * dx) / dx)) + 2
        self.k_lag = int(round(L / dx))
        self.exact = self.q == 1 and abs(L / dx - self.k_lag) < 1e-6
        # grid index j <-> x = x0 + j dx with x0 = -(k_lag + pad) dx: the rear start is on-grid
        n_path = (self.n_t - 1) * self.m if self.q == 1 else math.ceil((self.n_t - 1) / self.q)
        self.n_grid = n_path + self.k_lag + 2 * self.pad + 2
        if self.exact:
            self.x0 = -(self.k_lag + self.pad) * dx
        elif self.q > 1:
            # x = 0 on the grid, as on the exact grids: features placed at whole multiples of
            # dx (a joint's edges) are sampled alike at every speed
            self.x0 = -(math.ceil(L / dx - 1e-9) + self.pad) * dx
        else:
            self.x0 = -L - self.pad * dx
        self.halo = int(math.ceil(r_max / dx)) + 2
        self.heights = heights
        # the samples at which some wheel is within reach of where the road is not zero
        # (heights.support_m, given by the events): elsewhere every wheel's input is 0
        support = getattr(heights, "support_m", None)
        self.live = None
        if support is not None:
            lo, hi = support
            reach = r_max + (self.halo + 4) * dx
            lags = np.asarray(layout.lag_m, float)
            a = (lo - reach + float(lags.min())) / step if math.isfinite(lo) else -math.inf
            b = (hi + reach + float(lags.max())) / step if math.isfinite(hi) else math.inf
            self.live = (
                max(0, math.floor(a) - 2) if math.isfinite(a) else 0,
                min(self.n_t, math.ceil(b) + 3) if math.isfinite(b) else self.n_t,
            )

    def block(self, i0: int, i1: int, alloc=np.empty) -> tuple[np.ndarray, np.ndarray]:
        """(displacement, velocity), each (i1 - i0, m), at time samples i0 ... i1 - 1
        (``alloc(shape)``: where the two arrays are made, e.g. an :class:`OutputArena`).

        Samples where no wheel is within reach of the support of the heights (the events'
        extent, ``heights.support_m``) are 0, the numbers the envelope gives there (the
        centre over a level road at 0 is (0 + R) - R = 0, its slope 0 / R): they are
        filled, not computed; the others are computed as by :meth:`_block_all`."""
        if self.live is None:
            return self._block_all(i0, i1, alloc)
        a, b = max(i0, self.live[0]), min(i1, self.live[1])
        if a == i0 and b == i1:
            return self._block_all(i0, i1, alloc)
        n = len(self.layout.input_names)
        disp, vel = alloc((i1 - i0, n)), alloc((i1 - i0, n))
        disp.fill(0.0)
        vel.fill(0.0)
        if a < b:
            disp[a - i0 : b - i0], vel[a - i0 : b - i0] = self._block_all(a, b)
        return disp, vel

    def _block_all(self, i0: int, i1: int, alloc=np.empty) -> tuple[np.ndarray, np.ndarray]:
        """(displacement, velocity), each (i1 - i0, m), at time samples i0 ... i1 - 1,
        every sample computed (grid, heights, envelopes)."""
        lay, v, dx, m = self.layout, self.v, self.dx, self.m
        t = self.dt_s * np.arange(i0, i1)
        if self.exact:
            starts = [self.pad + (self.k_lag - int(round(lag / dx))) for lag in lay.lag_m.tolist()]
            j_lo = min(starts) + m * i0
            j_hi = max(starts) + m * (i1 - 1) + 1
        else:
            xs = [v * t[0] - lag for lag in lay.lag_m] + [v * t[-1] - lag for lag in lay.lag_m]
            j_lo = int(math.floor((min(xs) - self.x0) / dx)) - 1
            j_hi = int(math.ceil((max(xs) - self.x0) / dx)) + 2
        e0 = max(0, j_lo - self.halo)
        e1 = min(self.n_grid, j_hi + self.halo)
        x = self.x0 + dx * np.arange(e0, e1)
        hr, hl, dhr, dhl = self.heights(x)
        tracks = ((hr, dhr), (hl, dhl))
        # one track for both sides when they are the same numbers (events, one-track
        # profiles): each wheel radius is enveloped once
        same_tracks = _same_values(hr, hl) and _same_values(dhr, dhl)
        disp = alloc((i1 - i0, len(lay.input_names)))
        vel = alloc((i1 - i0, len(lay.input_names)))
        cache: dict[tuple[int, float | None], tuple[np.ndarray, np.ndarray]] = {}
        for p in range(len(lay.input_names)):
            track, radius = int(lay.track[p]), lay.radius_m[p]
            if same_tracks:
                track = 0
            key = (track, radius)
            if key not in cache:
                h, dh = tracks[track]
                if radius:
                    c, slope, _ = envelope(h, dx, radius)
                else:
                    c, slope = h, dh
                cache[key] = (c, slope)
            c, slope = cache[key]
            # position of this wheel at t_i: x = v t_i - lag
            if self.exact:
                start = self.pad + (self.k_lag - int(round(lay.lag_m[p] / dx)))
                idx = start + m * np.arange(i0, i1) - e0
                disp[:, p] = c[idx]
                vel[:, p] = v * slope[idx]
            else:
                xp = v * t - lay.lag_m[p]
                disp[:, p] = np.interp(xp, x, c)
                vel[:, p] = v * np.interp(xp, x, slope)
        return disp, vel


def _wheel_radii(layout: WheelLayout, smooth: bool) -> list[float]:
    """The finite wheel radii; refuses point contact on a feature with vertical edges."""
    radii = [r for r in layout.radius_m if r]
    if not smooth and len(radii) < len(layout.radius_m):
        missing = [n for n, r in zip(layout.input_names, layout.radius_m, strict=True) if not r]
        raise ParameterError(
            f"input {missing[0]!r} has no wheel_radius_m: a feature with vertical edges "
            "needs a finite wheel radius (set wheel_radius_m in the model)"
        )
    return radii


def impulse_consistent_velocity(
    disp: np.ndarray,
    vel: np.ndarray,
    radii: np.ndarray,
    speed_m_s: float,
    dt_s: float,
    first: int = 0,
    n_total: int | None = None,
) -> np.ndarray:
    """Wheel-input velocities with the sample nearest each kink made impulse-consistent.

    A kink of a wheel-centre path over level pieces (an edge met, a bridged joint's middle,
    a drop's landing) is a jump of y0'. The tyre's damper force c y0' jumps with it inside a
    time step, and the trapezoid rule of the Newmark step then gets that step's impulse
    wrong by up to c |jump y0'| dt / 2: first order in dt. At the sample n nearest the kink
    the velocity is replaced by

        y0'_n = (y0_{n+1} - y0_{n-1}) / dt - (y0'_{n-1} + y0'_{n+1}) / 2,

    with which the trapezoid rule over the two steps around the kink,
    dt / 2 (y0'_{n-1} + 2 y0'_n + y0'_{n+1}), equals the exact y0_{n+1} - y0_{n-1}: the
    damper's impulse is the exact path's, and the scheme is second order again
    (docs/contact.md, "Exact edges"). Everywhere else the velocity is untouched.

    Parameters
    ----------
    disp, vel : ndarray, shape (n, m)
        The closed-form path and its velocity [m, m/s] at consecutive samples.
    radii : ndarray, shape (m,)
        Each wheel's radius [m]: the path's contact offset u = s R / sqrt(1 + s^2) (s its
        slope) moves by at most the position step v dt between two samples on a smooth
        piece of the path; a larger change is a kink (the active edge changed).
    first : int
        Time index of row 0; rows at index 0 and ``n_total - 1`` are never changed (the
        two steps around them are not both in the run). The first and last rows serve only
        as neighbours.

    Returns
    -------
    ndarray
        The velocities (a new array; ``vel`` is not changed).
    """
    out = vel.copy()
    _impulse_fix(disp, out, np.arange(disp.shape[1]), np.asarray(radii, float), speed_m_s,
                 dt_s, first, n_total)  # fmt: skip
    return out


def _kinks(vel, cols, radii, speed_m_s, threshold):
    """(rows, columns of ``cols``) of the kinks of :func:`impulse_consistent_velocity`, in
    numpy's row-major order (the compiled pass where numba is, numpy passes otherwise)."""
    n = vel.shape[0]
    if _kink_compiled is not None:
        vel = np.ascontiguousarray(vel)
        rows_out = np.empty((n - 1) * cols.size, dtype=np.int64)
        cols_out = np.empty_like(rows_out)
        k = _kink_compiled(vel, np.asarray(cols, np.int64), radii, float(speed_m_s),
                           float(threshold), rows_out, cols_out)  # fmt: skip
        rows, q = rows_out[:k], cols_out[:k]
        order = np.lexsort((q, rows))
        return rows[order], q[order]
    slope = vel[:, cols] / speed_m_s
    u = slope * radii / np.sqrt(1.0 + slope * slope)
    jump = np.abs(np.diff(u, axis=0)) > threshold  # a kink between rows r and r + 1
    return np.nonzero(jump)


def _impulse_fix(disp, vel, cols, radii, speed_m_s, dt_s, first=0, n_total=None) -> None:
    """:func:`impulse_consistent_velocity` in place on the columns ``cols`` of ``vel``
    (every corrected value is computed from the uncorrected ones before any is written:
    the same numbers as the copy)."""
    n = disp.shape[0]
    if n < 3:
        return
    step = abs(speed_m_s) * dt_s
    rows, q = _kinks(vel, cols, radii, speed_m_s, 1.5 * step)
    if rows.size == 0:
        return
    cols = np.asarray(cols)[q]
    y0, y1 = disp[rows, cols], disp[rows + 1, cols]
    v0, v1 = vel[rows, cols], vel[rows + 1, cols]
    # the kink's time after row r: where the two tangents meet
    dv = v0 - v1
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = np.where(dv != 0.0, (y1 - y0 - v1 * dt_s) / dv, dt_s)
    near = rows + (tau >= 0.5 * dt_s)
    index = first + near
    ok = (near >= 1) & (near <= n - 2) & (index >= 1)
    if n_total is not None:
        ok &= index <= n_total - 2
    near, cols = near[ok], cols[ok]
    vel[near, cols] = (disp[near + 1, cols] - disp[near - 1, cols]) / dt_s - 0.5 * (
        vel[near - 1, cols] + vel[near + 1, cols]
    )


class _EdgePlan:
    """Inputs over level pieces joined by vertical edges, with no road grid: each wheel's
    centre path is evaluated in closed form at the wheel's exact position x = v t - lag
    (:func:`~wheelvib.excitation.events.exact_centre_path`), so every edge is at its true
    position whatever the speed and time step. The cost is a few floating-point operations
    per sample and distinct wheel (radius, lag), in one compiled pass.

    When the front-rear delay is a whole number d of samples, a wheel at lag L reads the
    positions v dt (i - d) that the front wheels read d samples earlier, so
    ``rear[i] == front[i - d]`` bit for bit for equal radii (as on the grid route).
    """

    def __init__(
        self, model, path: EdgeProfile, speed_m_s, duration_s, dt_s, layout=None,
        impulse_consistent=True,
    ):  # fmt: skip
        self.impulse_consistent = bool(impulse_consistent)
        v = _check_speed(speed_m_s)
        layout = layout or wheel_layout(model)
        check_duration(model, v, duration_s, layout=layout)
        self.v = v
        self.dt_s = float(dt_s)
        self.n_t = n_time_samples(duration_s, dt_s)
        self.layout = layout
        _wheel_radii(layout, smooth=False)
        self.path = path
        d, self.exact = _delay_samples(layout, v, self.dt_s)
        m = len(layout.input_names)
        self.radii = np.array([float(r) for r in layout.radius_m])
        self.delay = np.asarray(d if self.exact else np.zeros(m), dtype=np.int64)
        self.lag = np.asarray(layout.lag_m, float)
        # wheels with the same radius and lag (left and right: events span both tracks)
        # read the same numbers: evaluated once
        first = []
        for p in range(m):
            same = [q for q in range(p) if self.radii[q] == self.radii[p] and
                    self.lag[q] == self.lag[p]]  # fmt: skip
            first.append(same[0] if same else p)
        self.first = np.array(first, dtype=np.int64)

    def block(self, i0: int, i1: int, alloc=np.empty) -> tuple[np.ndarray, np.ndarray]:
        """(displacement, velocity), each (i1 - i0, m), at time samples i0 ... i1 - 1
        (``alloc(shape)``: where the arrays are made, e.g. an :class:`OutputArena`).

        The displacement is the closed-form path; so is the velocity except at the sample
        nearest each kink of the path, where it is the impulse-consistent value of
        :func:`impulse_consistent_velocity` (evaluated with a halo of one sample each side,
        so chunks are bit for bit the whole run)."""
        m = self.radii.size
        lo, hi = i0 - 1, i1 + 1
        disp = alloc((hi - lo, m))
        vel = alloc((hi - lo, m))
        self.path.fill(lo, hi, self.radii, self.delay, self.lag, self.first, self.v,
                       self.dt_s, self.exact, disp, vel)  # fmt: skip
        if self.impulse_consistent:
            # on the distinct wheels only (left and right read the same numbers), in place
            own = np.flatnonzero(self.first == np.arange(m))
            _impulse_fix(disp, vel, own, self.radii[own], self.v, self.dt_s, first=lo,
                         n_total=self.n_t)  # fmt: skip
            for p in np.flatnonzero(self.first != np.arange(m)).tolist():
                vel[:, p] = vel[:, self.first[p]]
        return disp[1:-1], vel[1:-1]


def _same_values(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    """True if ``a`` and ``b`` are the same array or hold the same numbers."""
    return a is b or (a is not None and b is not None and np.array_equal(a, b))


def _spatial_description(plan: _SpatialPlan | _EdgePlan, description: str) -> str:
    L, v = plan.layout.wheelbase_m, plan.v
    return f"{description}; {v:g} m/s" + (f", rear delay {L / v:g} s" if L > 0 else "")


def spatial_inputs(
    model: Model,
    heights: HeightsFn,
    speed_m_s: float,
    duration_s: float,
    dt_s: float,
    smooth: bool,
    description: str,
    dx_max_m: float = 5e-4,
    *,
    layout: WheelLayout | None = None,
) -> WheelInputs:
    """Inputs from a deterministic spatial profile, traversed with each wheel's radius.

    Parameters
    ----------
    model, speed_m_s, duration_s, dt_s
        As for :func:`event_inputs`.
    heights : callable
        ``heights(x) -> (h_right, h_left, dh_right, dh_left)`` at road coordinates x [m]
        (front wheels start at 0); the slopes may be ``None`` when not smooth. It must be
        local (its value at x may depend on the heights within a few grid points only), so
        that :func:`iter_spatial_inputs` can evaluate it block by block.
    smooth : bool
        Whether point contact (a wheel without radius) is allowed.
    description : str
        What the road is, carried into :attr:`WheelInputs.description`.
    dx_max_m : float
        Largest spatial grid step [m] of the enveloping (default 0.5 mm; also <= R_min / 50).
    layout : WheelLayout, optional
        The model's :func:`wheel_layout`, if the caller holds it (not derived again).
    """
    plan = _SpatialPlan(model, heights, speed_m_s, duration_s, dt_s, smooth, dx_max_m, layout)
    disp, vel = plan.block(0, plan.n_t)
    return WheelInputs(
        time_s=time_vector(duration_s, dt_s),
        displacement_m=disp,
        velocity_m_s=vel,
        input_names=plan.layout.input_names,
        description=_spatial_description(plan, description),
        dt_s=dt_s,
    )


def iter_spatial_inputs(
    model: Model,
    heights: HeightsFn,
    speed_m_s: float,
    duration_s: float,
    dt_s: float,
    smooth: bool,
    description: str,
    dx_max_m: float = 5e-4,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    *,
    layout: WheelLayout | None = None,
):
    """:func:`spatial_inputs` chunk by chunk: the grid and the envelopes are computed per
    chunk (with a halo of one wheel radius), so memory does not grow with the duration.

    Parameters
    ----------
    model, heights, speed_m_s, duration_s, dt_s, smooth, description, dx_max_m
        As for :func:`spatial_inputs`.
    chunk_samples : int
        Time samples per yielded :class:`WheelInputs` (default 16,384; the last chunk may be
        shorter).
    layout : WheelLayout, optional
        As for :func:`spatial_inputs`.
    """
    plan = _SpatialPlan(model, heights, speed_m_s, duration_s, dt_s, smooth, dx_max_m, layout)
    desc = _spatial_description(plan, description)
    arena = OutputArena(plan.n_t * (1 + 2 * len(plan.layout.input_names)) + 64)
    for i0, i1 in _chunk_bounds(plan.n_t, chunk_samples):
        disp, vel = plan.block(i0, i1, arena.empty)
        yield generated_inputs(
            arena.arange_times(i0, i1, dt_s), disp, vel, plan.layout.input_names, desc, dt_s
        )


def _check_events(model: Model, events: Sequence[RoadEvent]):
    if not events:
        raise ParameterError("no road events given")
    radii = [w.wheel_radius_m for w in model.inputs if w.wheel_radius_m is not None]
    if radii:
        r_min = min(radii)
        for ev in events:
            # a vertical face: a curb, a square-edged threshold or bump (a beveled, i.e.
            # trapezoid, or rounded threshold is ridden up its slope, whatever its height)
            steep = ev.kind == "curb" or (
                ev.kind in ("bump", "threshold") and ev.shape == "rectangle"
            )
            if steep and ev.height_m >= r_min:
                raise ParameterError(
                    f"{ev.kind}: height {ev.height_m:g} m is not below the smallest wheel radius "
                    f"{r_min:g} m; a wheel cannot roll up a step as high as its radius (it "
                    "strikes the face above its axle), so the ride cannot be modelled"
                )
            if ev.kind == "joints" and ev.lippage_m >= r_min:
                raise ParameterError(
                    f"joints: lippage {ev.lippage_m:g} m is not below the smallest wheel "
                    f"radius {r_min:g} m (a step the wheel cannot roll up), so the ride "
                    "cannot be modelled"
                )

    def heights(x):
        h = np.zeros_like(x)
        dh = np.zeros_like(x)
        for ev in events:
            a, b = ev.heights(x)
            h += a
            dh += b
        return h, h, dh, dh

    heights.support_m = _events_support(events)
    smooth = all(ev.smooth for ev in events)
    path = exact_centre_path(events)
    desc = " + ".join(
        f"{ev.kind} {abs(ev.height_m) * 1e3:g} mm"
        + (f" x {ev.length_m * 1e3:g} mm" if ev.length_m else "")
        + (f" {ev.shape}" if ev.kind in ("bump", "pothole", "threshold") else "")
        + (f" every {ev.spacing_m:g} m" if ev.kind == "joints" else "")
        + (f", lippage {ev.lippage_m * 1e3:g} mm" if ev.lippage_m else "")
        + f" at {ev.at_m:g} m"
        for ev in events
    )
    return heights, smooth, desc, path


def _events_support(events: Sequence[RoadEvent]) -> tuple[float, float]:
    """(lo, hi) [m]: outside it the summed heights of ``events`` are 0 (a bump, pothole or
    threshold spans [at, at + length]; a curb, drop or joints start at ``at`` and go on)."""
    lo, hi = math.inf, -math.inf
    for ev in events:
        lo = min(lo, float(ev.at_m))
        finite = ev.kind in ("bump", "pothole", "threshold")
        hi = max(hi, float(ev.at_m + ev.length_m) if finite else math.inf)
    return lo, hi


def event_inputs(
    model: Model,
    events: Sequence[RoadEvent],
    speed_m_s: float,
    duration_s: float,
    dt_s: float,
    *,
    layout: WheelLayout | None = None,
    impulse_consistent: bool = True,
) -> WheelInputs:
    """Inputs for one or more :class:`RoadEvent` (superposed), same on both tracks.

    Events made of level pieces with vertical edges (curbs, drops, joints, rectangular
    bumps, potholes, thresholds) are evaluated in closed form at each wheel's exact position
    (:class:`_EdgePlan`: edges at their true positions, no road grid); smooth shapes on the
    fine grid of :func:`spatial_inputs`. On the former, ``impulse_consistent`` (default)
    replaces the velocity at the sample nearest each kink of a path by the value that makes
    the time step's impulse exact (:func:`impulse_consistent_velocity`); ``False`` keeps the
    closed-form velocity at every sample (first order in dt for damped tyres over kinks).

    Parameters
    ----------
    model : Model
        The wheelchair model; its inputs (the wheels: axle, side, radius) and geometry
        (wheelbase, track) place each wheel on the road.
    events : sequence of RoadEvent
        The events (:mod:`wheelvib.excitation.events`), superposed, the same on both tracks.
    speed_m_s : float
        Forward speed [m/s], > 0.
    duration_s : float
        Length of the ride [s] (time of the first sample 0).
    dt_s : float
        Time step of the inputs [s].
    layout : WheelLayout, optional
        The model's :func:`wheel_layout`, if the caller holds it (not derived again).
    impulse_consistent : bool
        Impulse-consistent input velocity at the sample nearest each kink of an exact-edge
        path (default True; docs/contact.md, "Exact edges").
    """
    heights, smooth, desc, path = _check_events(model, events)
    if path is None:
        return spatial_inputs(
            model, heights, speed_m_s, duration_s, dt_s, smooth, desc, layout=layout
        )
    plan = _EdgePlan(model, path, speed_m_s, duration_s, dt_s, layout, impulse_consistent)
    disp, vel = plan.block(0, plan.n_t)
    return WheelInputs(
        time_s=time_vector(duration_s, dt_s),
        displacement_m=disp,
        velocity_m_s=vel,
        input_names=plan.layout.input_names,
        description=_spatial_description(plan, desc),
        dt_s=dt_s,
    )


def iter_event_inputs(
    model: Model,
    events: Sequence[RoadEvent],
    speed_m_s: float,
    duration_s: float,
    dt_s: float,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    *,
    layout: WheelLayout | None = None,
    impulse_consistent: bool = True,
):
    """:func:`event_inputs` chunk by chunk (equal to it bit for bit).

    Parameters
    ----------
    model, events, speed_m_s, duration_s, dt_s
        As for :func:`event_inputs`.
    chunk_samples : int
        Time samples per yielded :class:`WheelInputs` (default 16,384; the last chunk may be
        shorter).
    layout : WheelLayout, optional
        As for :func:`event_inputs`.
    impulse_consistent : bool
        As in :func:`event_inputs` (default True).
    """
    heights, smooth, desc, path = _check_events(model, events)
    if path is None:
        return iter_spatial_inputs(
            model, heights, speed_m_s, duration_s, dt_s, smooth, desc,
            chunk_samples=chunk_samples, layout=layout,
        )  # fmt: skip
    return _iter_edge_inputs(
        model, path, speed_m_s, duration_s, dt_s, desc, chunk_samples, layout, impulse_consistent
    )


def _iter_edge_inputs(
    model, path, speed_m_s, duration_s, dt_s, desc, chunk_samples, layout=None,
    impulse_consistent=True,
):  # fmt: skip
    plan = _EdgePlan(model, path, speed_m_s, duration_s, dt_s, layout, impulse_consistent)
    desc = _spatial_description(plan, desc)
    m = len(plan.layout.input_names)
    arena = OutputArena(plan.n_t * (1 + 2 * m) + 4096)  # + the halo rows of each chunk
    for i0, i1 in _chunk_bounds(plan.n_t, chunk_samples):
        disp, vel = plan.block(i0, i1, arena.empty)
        yield generated_inputs(
            arena.arange_times(i0, i1, dt_s), disp, vel, plan.layout.input_names, desc, dt_s
        )


def measured_setup(
    model: Model, profile: MeasuredProfile, speed_m_s, duration_s, dt_s, *, layout=None
):
    """(speed, duration, heights(x), description) of a ride over a measured profile (the
    duration defaults to the front wheels reaching its end; ``layout``: the model's
    :func:`wheel_layout`, if the caller holds it)."""
    v = _check_speed(speed_m_s)
    L = (layout or wheel_layout(model)).wheelbase_m
    t_max = (profile.length_m - L) / v
    if t_max <= 0:
        raise ParameterError(
            f"{profile.source}: profile length {profile.length_m:g} m is not longer than the "
            f"wheelbase {L:g} m"
        )
    if duration_s is None:
        duration_s = math.floor(t_max / dt_s) * dt_s
    if duration_s > t_max + 1e-9:
        raise ParameterError(
            f"{profile.source}: duration {duration_s:g} s runs off the end of the "
            f"{profile.length_m:g} m profile at {v:g} m/s (at most {t_max:.4g} s)"
        )

    def heights(x):
        hr, hl = profile.resample(x + L)
        dx = x[1] - x[0]
        # point contact only: slope of the interpolated profile (central differences on the
        # fine grid; wheels with a radius use the contact geometry instead)
        return hr, hl, np.gradient(hr, dx), np.gradient(hl, dx)

    return v, duration_s, heights, f"measured profile {profile.source}"


def measured_inputs(
    model: Model,
    profile: MeasuredProfile,
    speed_m_s: float,
    duration_s: float | None,
    dt_s: float,
    *,
    layout: WheelLayout | None = None,
) -> WheelInputs:
    """Inputs for a measured profile: the rear wheels start at its first distance.

    ``duration_s`` defaults to the time for the front wheels to reach its end,
    (length - wheelbase) / speed; a longer duration is an error.

    Parameters
    ----------
    model : Model
        The wheelchair model; its inputs (the wheels: axle, side, radius) and geometry
        (wheelbase, track) place each wheel on the road.
    profile : MeasuredProfile
        A measured height profile (:func:`wheelvib.io.read_profile`).
    speed_m_s : float
        Forward speed [m/s], > 0.
    duration_s : float or None
        Length of the ride [s]; None: until the front wheels reach the profile's end.
    dt_s : float
        Time step of the inputs [s].
    layout : WheelLayout, optional
        The model's :func:`wheel_layout`, if the caller holds it (not derived again).
    """
    v, duration_s, heights, desc = measured_setup(
        model, profile, speed_m_s, duration_s, dt_s, layout=layout
    )
    return spatial_inputs(model, heights, v, duration_s, dt_s, True, desc, layout=layout)


def iter_measured_inputs(
    model: Model,
    profile: MeasuredProfile,
    speed_m_s: float,
    duration_s: float | None,
    dt_s: float,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    *,
    layout: WheelLayout | None = None,
):
    """:func:`measured_inputs` chunk by chunk (:func:`iter_spatial_inputs`).

    The profile itself (the file's points) is held; the fine grid is built per chunk.

    Parameters
    ----------
    model, profile, speed_m_s, duration_s, dt_s
        As for :func:`measured_inputs`.
    chunk_samples : int
        Time samples per yielded :class:`WheelInputs` (default 16,384; the last chunk may be
        shorter).
    layout : WheelLayout, optional
        As for :func:`measured_inputs`.
    """
    v, duration_s, heights, desc = measured_setup(
        model, profile, speed_m_s, duration_s, dt_s, layout=layout
    )
    return iter_spatial_inputs(
        model, heights, v, duration_s, dt_s, True, desc, chunk_samples=chunk_samples,
        layout=layout,
    )  # fmt: skip
