"""The road inputs at the margin (issue 24, "Road inputs at the margin" in
docs/performance.md): each shortcut gives the numbers of the route it replaces, bit for
bit, except the sine's angle addition, which is held to its documented bound."""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest

import wheelvib as wv
from wheelvib.errors import InputDataError
from wheelvib.excitation import enveloping, roads, sines, wheels
from wheelvib.excitation.base import OutputArena, generated_inputs
from wheelvib.excitation.events import bump, curb
from wheelvib.excitation.road_spec import iter_road_inputs, parse_road, road_event, road_inputs

EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def model():
    return wv.default_model()


@pytest.mark.parametrize(
    ("f_hz", "phases_deg", "duration_s"),
    [
        (2.0, None, 60.0),
        (37.0, [0.0, 90.0, -33.3, 180.0], 20.0),
        (499.0, None, 5.0),
        # large phases: w t + phi near zero while w t and phi are not (review of 9ecd17d)
        (2.0, [-3600.0, -1800.0, 1080.0, -36000.0], 60.0),
    ],
)
def test_sine_angle_addition_within_its_bound(model, f_hz, phases_deg, duration_s):
    """|y - A sin(w t + phi)| <= A eps (4 (|w t| + |phi|) + 16), against the sample-by-sample
    formula (main's) and an extended-precision evaluation of the same argument; the
    velocity likewise with A w."""
    dt = 1e-3
    x = sines.sine_inputs(model, f_hz, duration_s, dt, phases_deg=phases_deg)
    a = np.asarray(model.input_amplitudes_m, float)
    ph = np.deg2rad(np.asarray(model.input_phases_deg if phases_deg is None else phases_deg))
    w = 2 * np.pi * f_hz
    arg = w * x.time_s[:, None] + ph[None, :]
    bound = a * EPS * (4 * (np.abs(w * x.time_s)[:, None] + np.abs(ph)[None, :]) + 16)
    assert np.all(np.abs(x.displacement_m - a * np.sin(arg)) <= bound)
    assert np.all(np.abs(x.velocity_m_s - a * w * np.cos(arg)) <= w * bound)
    # extended precision (x87 long double where numpy has it; float64 rounding otherwise)
    L = np.longdouble
    k = np.arange(x.n_samples)
    arg_l = L(w) * (L(dt) * k.astype(L))[:, None] + ph.astype(L)[None, :]
    ref = (a.astype(L) * np.sin(arg_l)).astype(float)
    assert np.all(np.abs(x.displacement_m - ref) <= bound)
    # the anchors are the sample-by-sample formula's samples, bit for bit
    K = sines.SINE_ANCHOR_SAMPLES
    np.testing.assert_array_equal(x.displacement_m[::K], (a * np.sin(arg))[::K])


@pytest.mark.parametrize("chunk", [257, 1000, 4096])
def test_sine_chunks_of_any_size_are_the_record(model, chunk):
    whole = sines.sine_inputs(model, 13.0, 3.0, 1e-3, phases_deg=[0, 10, 20, 10])
    parts = list(sines.sine_chunks(model, 13.0, 3.0, 1e-3, chunk, phases_deg=[0, 10, 20, 10]))
    np.testing.assert_array_equal(np.concatenate([p.time_s for p in parts]), whole.time_s)
    for name in ("displacement_m", "velocity_m_s"):
        got = np.concatenate([getattr(p, name) for p in parts])
        np.testing.assert_array_equal(got, getattr(whole, name))


def _full_scan(h, dx, R):
    """The envelope of every point by the compiled kernel (or the numpy scan): the route
    before level windows were skipped."""
    m = int(math.floor(R / dx + 1e-9))
    if enveloping._envelope_compiled is None:
        best, bu = enveloping._envelope_reference(h, dx, R, m)
    else:
        padded = np.concatenate([np.full(m, h[0]), h, np.full(m, h[-1])])
        u = np.arange(m + 1) * dx
        rise = np.sqrt(np.maximum(R * R - u * u, 0.0))
        best, bu = np.empty(h.size), np.empty(h.size)
        enveloping._envelope_compiled(padded, h.size, m, R, rise, dx, best, bu)
    slope = bu / np.sqrt(np.maximum(R * R - bu**2, (1e-6 * R) ** 2))
    return best - R, slope, bu


def _level_profiles(dx):
    x = np.arange(6000) * dx - 0.5
    out = []
    for ev in (bump(0.02, 0.3, at_m=1.0), curb(0.03, at_m=0.8)):
        out.append(ev.heights(x)[0])
    h = out[0] + 7.25  # a level that (L + R) - R does not return exactly
    out.append(h)
    h = np.zeros_like(x)
    h[:3], h[-2:] = 0.01, -0.004  # changes at the very ends
    out.append(h)
    out.append(np.zeros_like(x))
    rng = np.random.default_rng(3)
    out.append(np.where(rng.random(x.size) < 0.002, 1e-3 * rng.standard_normal(x.size), 0.0))
    return out


@pytest.mark.parametrize("R", [0.3, 0.0635, 0.004])
def test_envelope_skips_level_windows_bit_for_bit(R):
    dx = 5e-4
    for h in _level_profiles(dx):
        got, ref = enveloping.envelope(h, dx, R), _full_scan(h, dx, R)
        for a, b in zip(got, ref, strict=True):
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize(
    "events",
    [[bump(0.02, 0.3, at_m=2.0)], [bump(0.02, 0.1, "cosine", at_m=1.5), curb(0.01, at_m=3.0)]],
)
def test_spatial_plan_support_fill_is_the_computed_block(model, events):
    """Samples out of reach of the events are filled with 0: the numbers the grid and the
    envelope give there."""
    heights, smooth, _, path = wheels._check_events(model, events)
    assert path is None and heights.support_m[0] >= 0.2
    plan = wheels._SpatialPlan(model, heights, 0.8, 8.0, 1e-3, smooth, 5e-4)
    assert plan.live is not None and plan.live[1] - plan.live[0] < plan.n_t
    for i0, i1 in [(0, plan.n_t), (0, 700), (2000, 5000), (6000, plan.n_t)]:
        d, v = plan.block(i0, i1)
        d0, v0 = plan._block_all(i0, i1)
        np.testing.assert_array_equal(d, d0)
        np.testing.assert_array_equal(v, v0)


def test_kinks_compiled_and_numpy_agree(model, monkeypatch):
    """The compiled kink pass finds the rows and columns numpy's passes find (the same
    inputs bit for bit either way), and the public function leaves its input alone."""
    road = "joints:width=0.02,spacing=0.3"
    ref = [np.concatenate([c.velocity_m_s for c in iter_road_inputs(model, road, 1.3, 4.0, 1e-3)])]
    monkeypatch.setattr(wheels, "_kink_compiled", None)
    ref.append(
        np.concatenate([c.velocity_m_s for c in iter_road_inputs(model, road, 1.3, 4.0, 1e-3)])
    )
    np.testing.assert_array_equal(ref[0], ref[1])
    ev = road_event(parse_road(road))
    x = wheels.event_inputs(model, [ev], 1.3, 4.0, 1e-3, impulse_consistent=False)
    vel = x.velocity_m_s.copy()
    radii = np.array([w.wheel_radius_m for w in model.inputs])
    fixed = wheels.impulse_consistent_velocity(x.displacement_m, vel, radii, 1.3, 1e-3)
    np.testing.assert_array_equal(vel, x.velocity_m_s)
    assert 0 < np.count_nonzero(fixed != vel) < vel.size // 50


def test_sample_many_is_sample(model):
    p = wheels.iso8608_profile_for(
        model, "C", 1.0, 6.0, 1e-3, 5, None, 2.0, (0.5, 80.0), "isotropic"
    )
    envs = [p, enveloping.enveloped_profile(p, 0.3)]
    unshifted = [(envs[0], 0.0, 0), (envs[1], 0.0, 1), (envs[0], 0.0, 1)]
    shifted = [(envs[0], 0.0, 0), (envs[1], 0.0, 1), (envs[1], 0.01234, 0), (envs[0], -0.3, 1)]
    for reqs in (unshifted, shifted):
        for (h, dh), (q, s, t) in zip(roads.sample_many(reqs), reqs, strict=True):
            h0, dh0 = q.sample(s, t)
            np.testing.assert_array_equal(h, h0)
            np.testing.assert_array_equal(dh, dh0)
    # written into strided views (the chunked route's columns), on one and two threads
    reqs = unshifted[:1] + shifted[2:] + unshifted[1:]
    for workers in (1, 2):
        cols = np.full((p.n_points, 2, len(reqs)), np.nan)
        roads.sample_many_into(reqs, [cols[:, :, i].T for i in range(len(reqs))], workers)
        for i, (q, s, t) in enumerate(reqs):
            h0, dh0 = q.sample(s, t)
            np.testing.assert_array_equal(cols[:, 0, i], h0)
            np.testing.assert_array_equal(cols[:, 1, i], dh0)


def test_an_error_in_the_second_fft_thread_reaches_the_caller(model, monkeypatch):
    """With two threads, a failure in the other thread's half (here a MemoryError) is
    raised in the caller, not printed by the thread and lost with its outputs unwritten."""
    p = wheels.iso8608_profile_for(
        model, "C", 1.0, 2.0, 1e-3, 5, None, 2.0, (0.5, 80.0), "isotropic"
    )
    reqs = [(p, 0.0, 0), (p, 0.0, 1)]
    inner = roads._sample_into

    def failing(requests, outs):
        if threading.current_thread() is not threading.main_thread():
            raise MemoryError("no memory for the work array")
        inner(requests, outs)

    monkeypatch.setattr(roads, "_sample_into", failing)
    cols = np.full((p.n_points, 2, 2), np.nan)
    with pytest.raises(MemoryError, match="work array"):
        roads.sample_many_into(reqs, [cols[:, :, i].T for i in range(2)], 2)


def test_output_arena_views_and_generated_inputs():
    arena = OutputArena(1000)
    a, b = arena.empty((100, 4)), arena.empty((10, 4))
    a.fill(1.0)
    b.fill(2.0)
    assert a.flags.c_contiguous and b.flags.c_contiguous and np.all(a == 1.0)
    big = arena.empty((2000,))  # above the buffer: its own array
    assert big.base is None or big.base is not a.base
    t = arena.arange_times(5, 15, 1e-3)
    np.testing.assert_array_equal(t, 1e-3 * np.arange(5, 15))
    d = np.zeros((10, 1))
    x = generated_inputs(t, d, d, ("w",), "x", 1e-3)
    assert x.dt_s == 1e-3 and x.n_samples == 10
    d[3, 0] = np.nan
    with pytest.raises(InputDataError):
        generated_inputs(t, d, np.zeros((10, 1)), ("w",), "x", 1e-3)
    with pytest.raises(InputDataError):
        generated_inputs(t, np.zeros((9, 1)), np.zeros((9, 1)), ("w",), "x", 1e-3)


@pytest.mark.parametrize(("n_total", "k0", "k1"), [(1000, 0, 1000), (60751, 61, 9721), (50, 7, 8)])
def test_draw_band_skips_the_draws_outside_the_band(monkeypatch, n_total, k0, k1):
    """The band's draws by advancing PCG64 past the others are the slice of one big draw,
    and the stream goes on as after it."""
    monkeypatch.setattr(roads, "_DRAW_BLOCK", 4096)
    a, b = np.random.default_rng(11), np.random.default_rng(11)
    got = roads._draw_band(a, n_total, k0, k1, 2.0 * np.pi)
    ref = b.uniform(0.0, 2.0 * np.pi, size=n_total)[k0:k1]
    np.testing.assert_array_equal(got, ref)
    np.testing.assert_array_equal(a.uniform(0.0, 1.0, 5), b.uniform(0.0, 1.0, 5))


@pytest.mark.parametrize("dt", [float("nan"), 0.0, -1e-3, float("inf")])
def test_generated_inputs_checks_its_time_step(dt):
    """The generators' shortcut skips the uniform-time check, not the time step's."""
    z = np.zeros((3, 1))
    with pytest.raises(wv.errors.ParameterError, match="dt_s"):
        generated_inputs(np.arange(3) * 1e-3, z, z, ("w",), "", dt)


@pytest.mark.parametrize("dt", [0.0, float("nan"), -1e-3])
def test_road_inputs_refuse_a_bad_time_step_by_name(model, dt):
    """dt = 0 through the excitation API raised a bare ZeroDivisionError (review of 9ecd17d,
    an older fault): both builders name the time step now."""
    for build in (road_inputs, iter_road_inputs):
        with pytest.raises(wv.errors.ParameterError, match="dt must be > 0 s"):
            build(model, "iso8608:C", 1.0, 5.0, dt)


@pytest.mark.parametrize("waviness", [2.0, 1.3, 3.1])
def test_same_phase_is_the_comparison_with_the_coherence(waviness):
    """The left track's coherent lines, the Bessel function evaluated only under the group
    bounds, are ``pick < track_coherence(n)`` of every line: uniform draws, and draws just
    at, below and above each line's rho (the bound's margin is what makes these equal)."""
    rng = np.random.default_rng(5)
    for width, period in ((0.56, 120.0), (0.0, 30.0), (2.0, 7.3), (0.05, 500.0)):
        n = np.arange(1, 20_001) / period
        rho = roads.track_coherence(n, width, "isotropic", waviness)
        picks = [rng.uniform(0.0, 1.0, n.size), rho, np.nextafter(rho, 0), np.nextafter(rho, 1)]
        picks.append(np.where(rng.random(n.size) < 0.5, 0.0, rho))
        for pick in picks:
            got = roads._same_phase(n, pick, width, "isotropic", waviness)
            np.testing.assert_array_equal(got, pick < rho)
    for model in ("identical", "independent"):
        pick = rng.uniform(0.0, 1.0, 100)
        ref = pick < roads.track_coherence(n[:100], 0.5, model)
        np.testing.assert_array_equal(roads._same_phase(n[:100], pick, 0.5, model, 2.0), ref)


def test_irfft_over_the_spectra_is_irfft():
    """The batched inverse transform written over its input (and on two threads) gives
    scipy.fft.irfft's numbers row by row, for even and odd lengths."""
    import scipy.fft

    rng = np.random.default_rng(2)
    for N, rows in ((20480, 8), (12_005, 3), (6_075, 1)):
        X = rng.standard_normal((rows, N // 2 + 1)) + 1j * rng.standard_normal((rows, N // 2 + 1))
        ref = [scipy.fft.irfft(X[r], n=N) for r in range(rows)]
        for workers in (1, 2):
            got = roads._irfft_rows_over(X.copy(), N, workers)
            for r in range(rows):
                np.testing.assert_array_equal(got[r], ref[r])


def test_multi_block_sampler_is_block_sampler():
    """The chirp-z blocks of several tracks, radii and shifts in one batched transform are
    each request's BlockSampler.sample, bit for bit (any start, odd counts)."""
    p = roads.generate_profile(1e-4, 9.0, 0.002, seed=4, band_cycles_per_m=(0.3, 200.0))
    env = enveloping.enveloped_profile(p, 0.05)
    reqs = [(p, 0, 0.0), (env, 1, 0.0), (env, 0, 0.0123), (p, 1, -0.3)]
    multi = roads.MultiBlockSampler(reqs)
    for start, count in (
        (0, 5),
        (3001, 1999),
        (p.n_points - 7, 20),
        (3 * p.n_points + 11, 801),
    ):
        for (h, dh), (q, track, shift) in zip(multi.sample(start, count), reqs, strict=True):
            h0, dh0 = roads.BlockSampler(q).sample(start, count, track, shift)
            np.testing.assert_array_equal(h, h0)
            np.testing.assert_array_equal(dh, dh0)


@pytest.mark.parametrize("dt", [1e-3, 1.1e-3])  # an exact and a Fourier-shifted rear delay
def test_chunked_chirp_z_route_is_the_blocks_of_each_wheel(monkeypatch, model, dt):
    """A period above RANDOM_WHOLE_MAX_POINTS: every chunk is each wheel's BlockSampler
    blocks (aligned on RANDOM_BLOCK_POINTS), as before the blocks were batched."""
    monkeypatch.setattr(wheels, "RANDOM_WHOLE_MAX_POINTS", 1000)
    monkeypatch.setattr(wheels, "RANDOM_BLOCK_POINTS", 1500)
    v, T = 0.77, 3.0
    p = wheels.iso8608_profile_for(model, "C", v, T, dt, 3, None, 2.0, (0.5, 80.0), "isotropic")
    _, n_t, _, _, groups, wheel = wheels._random_road_plan(model, p, v, T, dt)
    B = int(max(1500, p.band_spectra.shape[1] // 2))
    nblk = (n_t + max(groups.values())) // B + 1
    ref = {}
    for key in groups:
        s = roads.BlockSampler(enveloping.enveloped_profile(p, key[2]))
        parts = [s.sample(b * B, B, key[0], key[1]) for b in range(nblk)]
        ref[key] = [np.concatenate([q[i] for q in parts]) for i in (0, 1)]
    chunks = list(wheels.iter_random_road_inputs(model, p, v, T, dt, 701))
    d = np.concatenate([c.displacement_m for c in chunks])
    vel = np.concatenate([c.velocity_m_s for c in chunks])
    for col, (key, off) in enumerate(wheel):
        np.testing.assert_array_equal(d[:, col], ref[key][0][off : off + n_t])
        np.testing.assert_array_equal(vel[:, col], ref[key][1][off : off + n_t] * v)


def _with_radii(model, front, rear):
    import dataclasses

    inputs = tuple(
        dataclasses.replace(w, wheel_radius_m=front if w.axle == "front" else rear)
        for w in model.inputs
    )
    return dataclasses.replace(model, inputs=inputs)


@pytest.mark.parametrize(
    ("radii", "v", "T", "dt", "coherence"),
    [
        (None, 1.0, 2.0, 1e-3, "isotropic"),  # the model's casters and rear wheels
        ((None, None), 1.7, 3.0037, 1e-3, "independent"),  # point contact: shared groups
        ((0.2, 0.2), 0.5, 2.0, 2e-3, "identical"),  # equal radii: shared groups
        (None, 0.77, 3.3, 1.1e-3, "isotropic"),  # a Fourier-shifted rear delay
        ("seated4", 1.0, 2.5, 1e-3, "isotropic"),  # one input
    ],
)
def test_chunked_whole_period_is_the_in_memory_inputs(model, radii, v, T, dt, coherence):
    """The period transformed straight into the inputs' columns (chunked, and in memory
    without a store) gives the store route's inputs (each group's whole arrays by
    sample_many, then sliced: main's route) bit for bit, for chunks of any size."""
    if radii == "seated4":
        m = wv.read_model(wv.model.io.preset_path("seated4"))
    else:
        m = model if radii is None else _with_radii(model, *radii)
    p = wheels.iso8608_profile_for(m, "C", v, T, dt, 7, None, 2.0, (0.5, 80.0), coherence)
    ref = wheels.random_road_inputs(m, p, v, T, dt, samples={})
    direct = wheels.random_road_inputs(m, p, v, T, dt)
    for name in ("time_s", "displacement_m", "velocity_m_s"):
        np.testing.assert_array_equal(getattr(direct, name), getattr(ref, name))
    scaled = wheels.random_road_inputs(m, p, v, T, dt, scale=1.7)
    ref_scaled = wheels.random_road_inputs(m, p, v, T, dt, samples={}, scale=1.7)
    np.testing.assert_array_equal(scaled.velocity_m_s, ref_scaled.velocity_m_s)
    for chunk in (997, 16384):
        parts = list(wheels.iter_random_road_inputs(m, p, v, T, dt, chunk))
        for name in ("time_s", "displacement_m", "velocity_m_s"):
            got = np.concatenate([getattr(c, name) for c in parts])
            np.testing.assert_array_equal(got, getattr(ref, name))


def test_a_short_record_of_a_long_profile_holds_only_itself(model):
    """In memory without a store, a 2-s record of a 40-s profile is copied out of the
    period's columns (it kept the whole period alive: 20x its own size), with the store
    route's numbers bit for bit."""
    p = wheels.iso8608_profile_for(model, "C", 1.0, 40.0, 1e-3, 3, None, 2.0, (0.5, 80.0),
                                   "isotropic")  # fmt: skip
    direct = wheels.random_road_inputs(model, p, 1.0, 2.0, 1e-3)
    ref = wheels.random_road_inputs(model, p, 1.0, 2.0, 1e-3, samples={})
    for name in ("displacement_m", "velocity_m_s"):
        got = getattr(direct, name)
        np.testing.assert_array_equal(got, getattr(ref, name))
        held = got if got.base is None else got.base
        assert held.nbytes <= 2 * got.nbytes, (name, held.nbytes, got.nbytes)


def test_without_the_private_transform_the_public_irfft(monkeypatch, model):
    """scipy's private pocketfft found and checked once per process; without it (another
    scipy) irfft and copies give the same inputs."""
    assert roads._pocketfft_c2r() is not None  # this scipy: checked bit for bit on use
    p = wheels.iso8608_profile_for(
        model, "C", 1.0, 2.0, 1e-3, 3, None, 2.0, (0.5, 80.0), "isotropic"
    )
    ref = wheels.random_road_inputs(model, p, 1.0, 2.0, 1e-3)
    parts = list(wheels.iter_random_road_inputs(model, p, 1.0, 2.0, 1e-3, 777))
    monkeypatch.setattr(roads, "_pocketfft_c2r", lambda: None)
    for x in (wheels.random_road_inputs(model, p, 1.0, 2.0, 1e-3),
              wheels.random_road_inputs(model, p, 1.0, 2.0, 1e-3, samples={})):  # fmt: skip
        np.testing.assert_array_equal(x.displacement_m, ref.displacement_m)
        np.testing.assert_array_equal(x.velocity_m_s, ref.velocity_m_s)
    again = list(wheels.iter_random_road_inputs(model, p, 1.0, 2.0, 1e-3, 777))
    for a, b in zip(parts, again, strict=True):
        np.testing.assert_array_equal(a.displacement_m, b.displacement_m)
        np.testing.assert_array_equal(a.velocity_m_s, b.velocity_m_s)
