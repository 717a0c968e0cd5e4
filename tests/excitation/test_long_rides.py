"""Long random rides (task ``long``, issue 24): the whole-period route's bound and memory.

Periods of at most ``RANDOM_WHOLE_MAX_POINTS`` grid points are streamed whole (one inverse
FFT per group, or above ``SPLIT_MIN_POINTS`` D interleaved ones; the in-memory route's
numbers bit for bit: tests/test_ride_streaming.py,
tests/excitation/test_road_inputs_margin.py); longer ones take the chirp-z blocks, equal to
round-off (the same files, with the bound patched to 0).
"""

from __future__ import annotations

import os
import tracemalloc
from dataclasses import replace

import numpy as np
import pytest

from wheelvib.errors import ParameterError
from wheelvib.excitation import roads, wheels
from wheelvib.excitation.road_spec import parse_road, record_cost
from wheelvib.excitation.wheels import (
    RANDOM_ROAD_MAX_POINTS,
    RANDOM_WHOLE_MAX_POINTS,
    iso8608_profile_for,
)
from wheelvib.limits import CLI_LIMITS, require_cost, time_route_cost
from wheelvib.model.io import default_model
from wheelvib.processes import available_cpus
from wheelvib.ride import iter_road_inputs, road_inputs


@pytest.fixture(scope="module")
def model():
    return default_model()


def test_an_hour_at_walking_pace_is_evaluated_whole(model):
    """The bound covers a 1-h ride at 1 m/s and 1 kHz (the period: the ride plus the
    wheelbase, FFT-friendly), and stays below the largest period (a ride longer than its
    period, which repeats, takes the blocks; it would hold the whole capped period)."""
    prof = iso8608_profile_for(model, "B", 1.0, 3600.0, 1e-3, 1, None, 2.0, (0.5, 80.0),
                               "isotropic")  # fmt: skip
    assert 3_600_000 < prof.n_points <= RANDOM_WHOLE_MAX_POINTS < RANDOM_ROAD_MAX_POINTS


def test_whole_route_estimate_bounds_its_traced_peak(model):
    """The streamed whole period's memory (the inputs' columns of the period, the spectra
    work array, the line spectra) as :func:`record_cost` estimates it, before anything is
    allocated: the traced peak of the generator under the estimate, and not far under it
    (an estimate that forgot the period's columns, 64 bytes a point, would fail)."""
    spec = parse_road("iso8608:B")
    T = 120.0
    cost = record_cost(model, spec, 1.0, T, 1e-3, summary_only=True)
    # the road's part: the estimate less the streamed chunk's (one chunk of every series)
    chunk = time_route_cost(120_001, len(model.bodies), len(model.inputs), streamed=True)
    road = cost.memory_bytes - chunk.memory_bytes
    tracemalloc.start()
    chunks = iter_road_inputs(model, spec, 1.0, T, 1e-3, 1, 16384)
    n = sum(c.n_samples for c in chunks)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert n == 120_001
    N = chunks.profile.n_points
    # traced 94 bytes a point of the period, the estimate 129 (it adds pocketfft's own
    # buffer and plan, 36 bytes a point, which tracemalloc does not see)
    assert 80 * N < peak < road < 1.5 * peak
    assert road > 125 * N


def test_whole_route_estimate_refuses_before_allocating(model):
    """A streamed ride of a period just under the bound is estimated on the whole route
    (about 100 bytes a point: the split transforms), one just over it on the blocks; both
    within the command line's budget. A budget of less is refused with the estimate,
    before any allocation (``require_cost`` is called on the estimate only)."""
    spec = parse_road("iso8608:B")
    under = record_cost(model, spec, 1.0, 0.99 * RANDOM_WHOLE_MAX_POINTS * 1e-3, 1e-3,
                        summary_only=True)  # fmt: skip
    over = record_cost(model, spec, 1.0, 1.01 * RANDOM_WHOLE_MAX_POINTS * 1e-3, 1e-3,
                       summary_only=True)  # fmt: skip
    assert under.memory_bytes > 90.0 * 0.99 * RANDOM_WHOLE_MAX_POINTS
    assert over.memory_bytes < 0.5 * under.memory_bytes
    require_cost(under, CLI_LIMITS, what="a 70-min ride")
    small = replace(CLI_LIMITS, max_memory_bytes=int(0.9 * under.memory_bytes))
    with pytest.raises(ParameterError, match="memory"):
        require_cost(under, small, what="a 70-min ride")


def test_the_blocks_above_the_bound_agree_with_the_whole_period(model, monkeypatch):
    """The same ride through both routes: equal to round-off (max |difference| measured at
    5e-15 of the r.m.s. height at 10 and 35 min; 1e-13 allowed), so moving the bound
    changes a ride's numbers by round-off only."""
    spec = parse_road("iso8608:B")

    def cat(bound):
        monkeypatch.setattr(wheels, "RANDOM_WHOLE_MAX_POINTS", bound)
        parts = list(iter_road_inputs(model, spec, 1.0, 6.0, 1e-3, 2, 2000))
        return (np.concatenate([c.displacement_m for c in parts]),
                np.concatenate([c.velocity_m_s for c in parts]))  # fmt: skip

    (d_whole, v_whole), (d_blk, v_blk) = cat(RANDOM_WHOLE_MAX_POINTS), cat(0)
    for a, b in ((d_whole, d_blk), (v_whole, v_blk)):
        rms = np.sqrt(np.mean(a**2, axis=0))
        assert not np.array_equal(a, b)  # two algorithms
        assert np.max(np.abs(a - b) / rms) < 1e-13


def test_fft_threads_are_bounded_by_the_cpus_this_process_may_use():
    """``roads.fft_workers`` takes the one CPU count (``processes.available_cpus``: the
    affinity mask on Linux) and never asks for fewer than one thread."""
    cpus = available_cpus()
    assert cpus == len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else cpus
    assert roads.fft_workers(10_000) == cpus
    assert roads.fft_workers(0) == roads.fft_workers(-3) == 1
    assert roads.fft_workers(None) == min(roads.FFT_WORKERS, cpus)


def test_split_factor_keeps_every_line_below_the_sub_nyquist():
    """D divides N, at most 6, and the band's last line stays below (N / D) // 2; periods
    of at most SPLIT_MIN_POINTS keep one transform (main's numbers, bit for bit)."""
    big = roads.SPLIT_MIN_POINTS * 3 * 5 * 4  # divisible by 2, 3, 4, 5 and 6
    assert roads._split_factor(roads.SPLIT_MIN_POINTS, 10) == 1
    assert roads._split_factor(big, int(0.08 * big)) == 6
    assert roads._split_factor(big, int(0.09 * big)) == 5  # 6 would alias
    assert roads._split_factor(big, int(0.26 * big)) == 1  # the band too wide to split
    assert roads._split_factor(big + 1, 10) in (1, 2, 3, 4, 5, 6)
    for N in (big + 1, 3_645_000, 2_109_375, 1_310_720):
        D = roads._split_factor(N, int(0.08 * N))
        assert N % D == 0 and int(0.08 * N) <= (N // D) // 2


@pytest.mark.parametrize("shift", [0.0, 0.37e-3])
def test_split_transform_is_the_series_to_round_off(monkeypatch, shift):
    """The D interleaved transforms give the one transform's samples to round-off (5e-16 of
    the largest value measured; 1e-14 allowed) for both tracks, heights and slopes, and a
    Fourier-shifted request (the lines above the band, zero, are left out)."""
    prof = roads.generate_profile(1e-4, 60.0, 2e-3, seed=6, band_cycles_per_m=(0.5, 40.0))
    N = prof.n_points
    reqs = [(prof, shift, 0), (prof, shift, 1)]
    monkeypatch.setattr(roads, "SPLIT_MIN_POINTS", 0)
    top = prof.k_first + prof.band_spectra.shape[1]
    assert roads._split_factor(N, top) > 1
    split = [np.full((2, N), np.nan) for _ in reqs]
    roads.sample_many_into(reqs, split, workers=1)
    for (p, s, track), got in zip(reqs, split, strict=True):
        h, dh = p.sample(s, track)
        assert np.max(np.abs(got[0] - h)) < 1e-14 * np.max(np.abs(h))
        assert np.max(np.abs(got[1] - dh)) < 1e-14 * np.max(np.abs(dh))


def test_split_route_chunks_are_the_in_memory_inputs_bit_for_bit(model, monkeypatch):
    """Both routes transform the period through ``sample_many_into``: with the split on,
    the chunks are still the in-memory inputs bit for bit."""
    monkeypatch.setattr(roads, "SPLIT_MIN_POINTS", 0)
    spec = parse_road("iso8608:C")
    ref, prof = road_inputs(model, spec, 1.0, 8.0, 1e-3, seed=4)
    top = prof.k_first + prof.band_spectra.shape[1]
    assert roads._split_factor(prof.n_points, top) > 1
    parts = list(iter_road_inputs(model, spec, 1.0, 8.0, 1e-3, 4, 3000))
    assert np.array_equal(np.concatenate([c.displacement_m for c in parts]), ref.displacement_m)
    assert np.array_equal(np.concatenate([c.velocity_m_s for c in parts]), ref.velocity_m_s)


@pytest.mark.parametrize("dt", [1e-3, 2.5e-3])
def test_split_route_estimate_bounds_its_traced_peak(model, monkeypatch, dt):
    """The split transforms' estimate (periods above SPLIT_MIN_POINTS, forced here on a
    2-min ride by setting the bound to 0 in both modules that read it) bounds the traced
    peak, at 1 ms (D = 6 sub-transforms) and at 2.5 ms (D = 2: more work a point; the
    review found the first estimate 3 % under its trace there)."""
    from wheelvib.excitation import road_spec, roads

    monkeypatch.setattr(roads, "SPLIT_MIN_POINTS", 0)
    monkeypatch.setattr(road_spec, "SPLIT_MIN_POINTS", 0)
    spec = parse_road("iso8608:B")
    T = 120.0
    n_t = int(round(T / dt)) + 1
    cost = record_cost(model, spec, 1.0, T, dt, summary_only=True)
    chunk = time_route_cost(n_t, len(model.bodies), len(model.inputs), streamed=True)
    road = cost.memory_bytes - chunk.memory_bytes
    tracemalloc.start()
    chunks = iter_road_inputs(model, spec, 1.0, T, dt, 1, 16384)
    n = sum(c.n_samples for c in chunks)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert n == n_t
    assert peak < road < 2.0 * peak


def test_a_ride_whose_whole_period_exceeds_its_budget_takes_the_blocks(model):
    """A streamed random ride whose whole period would exceed the ride's memory budget (the
    web server's 256 MiB refused rides of 44.5-70 min that the chirp-z blocks had run in
    bounded memory; found by the review) takes the blocks instead of being refused: the
    plan says so, its estimate fits, and its numbers equal the whole route's to round-off.
    With no room even for the blocks the ride is still refused before allocating."""
    from dataclasses import replace as dc_replace

    from wheelvib.excitation.wheels import RANDOM_WHOLE_BUDGET_POINTS
    from wheelvib.limits import DEFAULT_LIMITS
    from wheelvib.ride import plan_ride, ride

    spec = parse_road("iso8608:B")
    T = 600.0  # 600,000 grid points at 1 m/s and 1 kHz: above 2^19
    whole = record_cost(model, spec, 1.0, T, 1e-3, summary_only=True)
    blocks = record_cost(model, spec, 1.0, T, 1e-3, summary_only=True,
                         whole_max_points=RANDOM_WHOLE_BUDGET_POINTS)  # fmt: skip
    assert blocks.memory_bytes < whole.memory_bytes
    budget = (blocks.memory_bytes + whole.memory_bytes) // 2
    tight = dc_replace(DEFAULT_LIMITS, max_memory_bytes=int(budget))
    kw = dict(route="time", summary_only=True, seed=3)
    assert plan_ride(model, "iso8608:B", 1.0, T, **kw).random_whole_max_points is None
    plan = plan_ride(model, "iso8608:B", 1.0, T, limits=tight, **kw)
    assert plan.random_whole_max_points == RANDOM_WHOLE_BUDGET_POINTS
    assert plan.cost.memory_bytes <= budget
    a = ride(model, "iso8608:B", 1.0, T, limits=tight, **kw)
    b = ride(model, "iso8608:B", 1.0, T, **kw)
    for body in ("seat", "head"):
        assert a.bodies[body].a_w_m_s2 == pytest.approx(b.bodies[body].a_w_m_s2, rel=1e-12)
    none = dc_replace(DEFAULT_LIMITS, max_memory_bytes=int(blocks.memory_bytes // 2))
    with pytest.raises(ParameterError, match="memory"):
        plan_ride(model, "iso8608:B", 1.0, T, limits=none, **kw)


def test_split_residues_in_one_call_are_one_call_a_residue_bit_for_bit(monkeypatch):
    """Task ``hour``: the residues of a request given to pocketfft in one call (a (2, R, M)
    strided view of the output) give the samples of one call a residue bit for bit, for
    any block of residues (R = 1, 2, 4, 6; a last block shorter than R) and D = 3-6, on
    one and two FFT threads; and equal the one transform to round-off."""
    prof = roads.generate_profile(1e-4, 60.0, 2e-3, seed=7, band_cycles_per_m=(0.5, 40.0))
    N = prof.n_points
    reqs = [(prof, 0.0, 0), (prof, 0.0, 1), (prof, 0.37e-3, 0)]
    ref = [prof.sample(s, track) for _, s, track in reqs]
    one_call_a_residue = {}
    for D in (6, 5, 4, 3):
        assert N % D == 0 and prof.k_first + prof.band_spectra.shape[1] <= (N // D) // 2
        got = {}
        for R in (1, 2, 4, 6):
            monkeypatch.setattr(roads, "SPLIT_RESIDUES", R)
            cols = np.full((N, 2, len(reqs) + 1), np.nan)  # strided columns, as a ride's
            roads._sample_into_split(reqs, [cols[:, :, i].T for i in range(len(reqs))], D)
            assert np.isnan(cols[:, :, -1]).all()  # nothing written outside the views
            got[R] = cols[:, :, :-1]
        for R in (2, 4, 6):
            assert np.array_equal(got[R], got[1])
        for i, (h, dh) in enumerate(ref):
            assert np.max(np.abs(got[1][:, 0, i] - h)) < 1e-14 * np.max(np.abs(h))
            assert np.max(np.abs(got[1][:, 1, i] - dh)) < 1e-14 * np.max(np.abs(dh))
        one_call_a_residue[D] = got[1]
    monkeypatch.setattr(roads, "SPLIT_MIN_POINTS", 0)
    monkeypatch.setattr(roads, "SPLIT_RESIDUES", 6)
    threads = []
    for workers in (1, 2):
        cols = np.full((N, 2, len(reqs)), np.nan)
        roads.sample_many_into(reqs, [cols[:, :, i].T for i in range(len(reqs))], workers)
        threads.append(cols)
    assert np.array_equal(threads[0], threads[1])
    assert np.array_equal(threads[0], one_call_a_residue[6])  # D = 6, the rule's choice


def test_residue_view_is_a_view_of_the_output():
    """``_residue_view`` is the samples r0 + i + D j of a strided (2, N) view, in place."""
    buf = np.zeros((24, 3))
    out = buf[:, 1:3].T  # (2, 24), strides (8, 24)
    v = roads._residue_view(out, 6, 2, 3)
    assert v.shape == (2, 3, 4) and np.shares_memory(v, buf)
    v[...] = np.arange(24).reshape(2, 3, 4) + 1.0
    for h in range(2):
        for i in range(3):
            assert np.array_equal(out[h, 2 + i :: 6], v[h, i])
    assert np.count_nonzero(out) == 2 * 3 * 4 and not buf[:, 0].any()


def test_residue_view_and_sample_many_into_refuse_what_would_be_written_past_an_array():
    """pocketfft does not check the shape of its output and as_strided checks nothing: a
    short output or residues beyond D would be written past the array (the review of
    ``hour``), so both are refused before any transform."""
    out = np.zeros((2, 24))
    with pytest.raises(ValueError, match="residues 4..7 of 6"):
        roads._residue_view(out, 6, 4, 4)
    with pytest.raises(ValueError, match=r"shape \(1, 24\)"):
        roads._residue_view(np.zeros((1, 24)), 6, 0, 6)
    with pytest.raises(ValueError, match=r"shape \(2, 25\)"):
        roads._residue_view(np.zeros((2, 25)), 6, 0, 6)
    prof = roads.generate_profile(1e-4, 6.0, 2e-3, seed=7, band_cycles_per_m=(0.5, 40.0))
    N = prof.n_points
    with pytest.raises(ValueError, match=rf"output 0 .*\(2, {N - 1}\), not float64 \(2, {N}\)"):
        roads.sample_many_into([(prof, 0.0, 0)], [np.zeros((2, N - 1))])
    with pytest.raises(ValueError, match="1 requests, 2 outputs"):
        roads.sample_many_into([(prof, 0.0, 0)], [np.zeros((2, N))] * 2)


def test_split_requests_of_narrower_bands_zero_their_lines_above(monkeypatch):
    """Requests whose bands end below the others' (the work array's lines t .. top of a
    narrower request must be zeroed: the review found that line untested, every test
    request sharing one band) still give their own profile's samples."""
    wide = roads.generate_profile(1e-4, 60.0, 2e-3, seed=7, band_cycles_per_m=(0.5, 40.0))
    narrow = roads.generate_profile(1e-4, 60.0, 2e-3, seed=8, band_cycles_per_m=(0.5, 20.0))
    assert wide.n_points == narrow.n_points
    N = wide.n_points
    reqs = [(wide, 0.0, 0), (narrow, 0.0, 1)]
    cols = np.full((N, 2, 2), np.nan)
    roads._sample_into_split(reqs, [cols[:, :, i].T for i in range(2)], 6)
    for i, (p, s, track) in enumerate(reqs):
        h, dh = p.sample(s, track)
        assert np.max(np.abs(cols[:, 0, i] - h)) < 1e-14 * np.max(np.abs(h))
        assert np.max(np.abs(cols[:, 1, i] - dh)) < 1e-14 * np.max(np.abs(dh))


def test_the_estimate_counts_the_models_unevenness_and_the_fft_threads(monkeypatch):
    """A model with its own unevenness rides a second random road (its floor) beside any
    road: the estimate holds it (a herl2014 preset's server ride went over its budget,
    the review of ``hour``); a second FFT thread's work array is counted too."""
    from wheelvib.model.io import preset_path, read_model

    uneven = read_model(preset_path("herl2014_iso5982"))
    assert uneven.unevenness is not None
    smooth = replace(uneven, unevenness=None)
    spec = parse_road("iso8608:B")
    T = 600.0
    a = record_cost(smooth, spec, 1.0, T, 1e-3, summary_only=True).memory_bytes
    b = record_cost(uneven, spec, 1.0, T, 1e-3, summary_only=True).memory_bytes
    assert 1.8 * a < b < 2.2 * a
    sine = parse_road("sine:f=2")
    on_sine = [record_cost(mo, sine, 1.0, T, 1e-3, summary_only=True).memory_bytes
               for mo in (smooth, uneven)]  # fmt: skip
    assert on_sine[1] > on_sine[0] + 0.5 * a
    monkeypatch.setattr(roads, "FFT_WORKERS", 2)
    monkeypatch.setattr(roads, "available_cpus", lambda: 2)
    two = record_cost(smooth, spec, 1.0, T, 1e-3, summary_only=True).memory_bytes
    assert two == pytest.approx(a + 32.0 * (T / 1e-3), rel=0.01)
