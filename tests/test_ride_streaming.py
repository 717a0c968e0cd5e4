"""Long rides in bounded memory: chunked road inputs and ``ride(..., summary_only=True)``."""

from __future__ import annotations

import dataclasses
import json
import tracemalloc

import numpy as np
import pytest

from wheelvib.cli import main
from wheelvib.excitation import roads
from wheelvib.excitation.roads import BlockSampler, generate_profile
from wheelvib.excitation.wheels import delay_time_step
from wheelvib.model.io import read_model
from wheelvib.ride import iter_road_inputs, parse_road, ride, road_inputs

METRICS = ("a_w_m_s2", "vdv_m_s1_75", "mtvv_m_s2")


def _concat(chunks):
    parts = list(chunks)
    t = np.concatenate([c.time_s for c in parts])
    d = np.concatenate([c.displacement_m for c in parts])
    v = np.concatenate([c.velocity_m_s for c in parts])
    return parts, t, d, v


def _pairs(model):
    names = model.input_names
    return [(names.index(f"rear_{s}"), names.index(f"front_{s}")) for s in ("right", "left")]


@pytest.mark.parametrize("coherence", ["isotropic", "independent"])
def test_random_road_chunks_equal_in_memory(paper_model, coherence, monkeypatch):
    # the chirp-z blocks (not the whole period), small, so that a 4-s ride spans several
    # blocks and chunks
    monkeypatch.setattr("wheelvib.excitation.wheels.RANDOM_WHOLE_MAX_POINTS", 0)
    monkeypatch.setattr("wheelvib.excitation.wheels.RANDOM_BLOCK_POINTS", 1500)
    spec = parse_road("iso8608:C")
    dt = delay_time_step(paper_model, 1.0, 1e-3)
    ref, prof = road_inputs(paper_model, spec, 1.0, 4.0, dt, seed=3, coherence=coherence)
    chunks = iter_road_inputs(paper_model, spec, 1.0, 4.0, dt, 3, 700, coherence)
    parts, t, d, v = _concat(chunks)
    assert len(parts) > 5 and chunks.n_samples == ref.n_samples
    assert np.array_equal(t, ref.time_s)
    # in memory: one inverse FFT; chunks: chirp-z sums of the same lines. Both are the same
    # finite Fourier series, so they agree to round-off: 1e-12 of the largest value
    assert np.max(np.abs(d - ref.displacement_m)) < 1e-12 * np.max(np.abs(ref.displacement_m))
    assert np.max(np.abs(v - ref.velocity_m_s)) < 1e-12 * np.max(np.abs(ref.velocity_m_s))
    # rear = front delayed by wheelbase / speed, bit for bit, in the chunked route too, for
    # wheels that feel the road through the same footprint (equal radii): the seed's casters
    # (63.5 mm) and rear wheels (305 mm) filter it differently, so they are made equal here
    same = dataclasses.replace(
        paper_model,
        inputs=tuple(dataclasses.replace(w, wheel_radius_m=0.305) for w in paper_model.inputs),
    )
    _, _, d_same, v_same = _concat(iter_road_inputs(same, spec, 1.0, 4.0, dt, 3, 700, coherence))
    k = int(round(paper_model.geometry.wheelbase_m / dt))
    for rear, front in _pairs(paper_model):
        assert np.array_equal(d_same[k:, rear], d_same[:-k, front])
        assert np.array_equal(v_same[k:, rear], v_same[:-k, front])
        # the rear wheel's inputs do not depend on the caster's radius
        assert np.array_equal(d_same[:, rear], d[:, rear])
        # and through the caster's smaller footprint the front wheel feels more of the road
        assert np.std(d[:, front]) > np.std(d_same[:, front])
    # left/right coherence carried over: the tracks differ unless 'identical'
    assert not np.allclose(d[:, 0], d[:, 1])
    assert chunks.profile.seed == prof.seed == 3


@pytest.mark.parametrize("dt", [None, 0.73e-3])
def test_short_random_road_chunks_are_the_in_memory_inputs_bit_for_bit(paper_model, dt):
    # a period of at most RANDOM_WHOLE_MAX_POINTS is evaluated whole, by the in-memory
    # route's inverse FFT: the chunks are its inputs to the bit (whole and Fourier-shifted
    # delays)
    spec = parse_road("iso8608:C")
    dt = delay_time_step(paper_model, 1.0, 1e-3) if dt is None else dt
    ref, _ = road_inputs(paper_model, spec, 1.0, 3.0, dt, seed=5)
    parts, t, d, v = _concat(iter_road_inputs(paper_model, spec, 1.0, 3.0, dt, 5, 700))
    assert len(parts) > 3
    assert np.array_equal(t, ref.time_s)
    assert np.array_equal(d, ref.displacement_m) and np.array_equal(v, ref.velocity_m_s)


def test_fourier_shifted_chunks_when_delay_is_not_whole_samples(paper_model, monkeypatch):
    # dt = 0.73 ms: L / v / dt is not whole; the rear wheels take the Fourier shift (of the
    # chirp-z blocks)
    monkeypatch.setattr("wheelvib.excitation.wheels.RANDOM_WHOLE_MAX_POINTS", 0)
    spec = parse_road("iso8608:C")
    ref, _ = road_inputs(paper_model, spec, 1.0, 1.0, 0.73e-3, seed=9, band_hz=(0.5, 80.0))
    _, _, d, v = _concat(
        iter_road_inputs(paper_model, spec, 1.0, 1.0, 0.73e-3, 9, 128, band_hz=(0.5, 80.0))
    )
    assert np.max(np.abs(d - ref.displacement_m)) < 1e-12 * np.max(np.abs(ref.displacement_m))
    assert np.max(np.abs(v - ref.velocity_m_s)) < 1e-12 * np.max(np.abs(ref.velocity_m_s))


def test_block_sampler_equals_inverse_fft_anywhere():
    prof = generate_profile(1e-4, 20.0, 0.002, seed=4, band_cycles_per_m=(0.3, 200.0))
    s = BlockSampler(prof)
    for track in (0, 1):
        h, dh = prof.sample(0.0, track)
        for start, count in ((0, 5), (3001, 4000), (prof.n_points - 7, 20)):
            idx = (start + np.arange(count)) % prof.n_points
            hb, dhb = s.sample(start, count, track)
            # round-off of two FFT-based sums: 1e-12 of the largest value
            assert np.max(np.abs(hb - h[idx])) < 1e-12 * np.max(np.abs(h))
            assert np.max(np.abs(dhb - dh[idx])) < 1e-12 * np.max(np.abs(dh))


def test_blockwise_random_draws_equal_one_big_draw(monkeypatch):
    """The profile must not depend on how the generator's draws are split."""
    monkeypatch.setattr(roads, "_DRAW_BLOCK", 37)
    small = generate_profile(1e-4, 10.0, 0.002, seed=8, band_cycles_per_m=(0.3, 100.0))
    monkeypatch.setattr(roads, "_DRAW_BLOCK", 1 << 20)
    big = generate_profile(1e-4, 10.0, 0.002, seed=8, band_cycles_per_m=(0.3, 100.0))
    assert np.array_equal(small.band_spectra, big.band_spectra)
    # and the phases are those of one rng.uniform(0, 2 pi, (2, N/2 + 1)) call, the seed's
    rng = np.random.default_rng(8)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=(2, big.n_bins))
    k = big.k_first + np.arange(big.band_spectra.shape[1])
    assert np.allclose(np.angle(big.band_spectra[0]), np.angle(np.exp(1j * phase[0, k])))


@pytest.mark.parametrize(
    "road, duration",
    [
        ("bump:height=0.02,length=0.1,shape=rectangle", None),
        ("joints:width=0.01,spacing=0.3", 2.0),
        ("curb:height=0.03", None),
        ("sine:f=3", 2.0),
    ],
)
def test_event_and_sine_chunks_equal_in_memory_bit_for_bit(paper_model, road, duration):
    spec = parse_road(road)
    dt = delay_time_step(paper_model, 1.0, 1e-3)
    ref, _ = road_inputs(paper_model, spec, 1.0, duration, dt)
    parts, t, d, v = _concat(iter_road_inputs(paper_model, spec, 1.0, duration, dt, None, 333))
    assert len(parts) > 3
    # the envelope at a point only looks one wheel radius either side; each chunk's grid has
    # that halo, so the values are the whole-grid ones exactly
    assert np.array_equal(t, ref.time_s)
    assert np.array_equal(d, ref.displacement_m)
    assert np.array_equal(v, ref.velocity_m_s)


@pytest.mark.parametrize("preset", ["paper13", "seated4"])  # wheels with radius / point contact
def test_measured_profile_chunks_equal_in_memory(preset, tmp_path):
    model = read_model(preset)
    x = np.linspace(0.0, 3.0, 601)
    rng = np.random.default_rng(1)
    h = np.cumsum(rng.normal(0.0, 2e-4, x.size))
    path = tmp_path / "p.csv"
    path.write_text(
        "distance_m,height_m\n" + "".join(f"{a:.17g},{b:.17g}\n" for a, b in zip(x, h, strict=True))
    )
    spec = parse_road(f"profile:{path}")
    dt = delay_time_step(model, 1.0, 1e-3)
    ref, _ = road_inputs(model, spec, 1.0, None, dt)
    _, t, d, v = _concat(iter_road_inputs(model, spec, 1.0, None, dt, None, 500))
    assert np.array_equal(t, ref.time_s)
    # a point-contact wheel's finite-difference slope takes dx from each block's coordinates
    # (one ulp apart at most); wheels with a radius use the contact geometry: 1e-12 bound
    assert np.array_equal(d, ref.displacement_m)
    assert np.max(np.abs(v - ref.velocity_m_s)) <= 1e-12 * np.max(np.abs(ref.velocity_m_s))


@pytest.mark.parametrize(
    "road, duration",
    [
        ("iso8608:C", 12.0),
        ("bump:height=0.02,length=0.1", None),
        ("joints:width=0.01,spacing=0.3", 3.0),
        ("sine:f=50", 3.0),  # steady-state start of line spectra
        ("multisine:f=2+4+8,amplitude=0.002,phases=schroeder", 3.0),
    ],
)
def test_summary_only_ride_equals_in_memory_ride(paper_model, road, duration):
    full = ride(paper_model, road, 1.0, duration, seed=2, daily_exposure_s=4 * 3600)
    summ = ride(
        paper_model,
        road,
        1.0,
        duration,
        seed=2,
        daily_exposure_s=4 * 3600,
        summary_only=True,
        chunk_samples=1000,
    )
    assert summ.summary_only and summ.response is None and summ.inputs is None
    assert summ.duration_s == full.duration_s and summ.dt_s == full.dt_s
    for b, verdict in full.bodies.items():
        ref, got = verdict.to_dict(), summ.bodies[b].to_dict()
        assert got.keys() == ref.keys()
        # same kernel, same filter from rest, same start (initial_state); only the
        # summation order (and, for random roads, 1e-15 in the inputs) differ: 1e-9
        for key in METRICS + ("peak_displacement_m", "rms_acceleration_m_s2"):
            assert got[key] == pytest.approx(ref[key], rel=1e-9), (b, key)
        assert got["comfort"] == ref["comfort"]
        assert got["basic_method_sufficient"] == ref["basic_method_sufficient"]
        for key in ("zone_eq_b1", "zone_eq_b2"):
            assert got["health"][key] == ref["health"][key]
        assert got["health"]["lower_bound_exposure_h_eq_b1"] == pytest.approx(
            ref["health"]["lower_bound_exposure_h_eq_b1"], rel=1e-8
        )


def test_chunked_random_road_memory_does_not_grow_with_duration(paper_model, monkeypatch):
    """Peak allocation of the chunk generator grows with the duration only by the line
    spectrum (about 9 bytes per sample), not by the record (4 inputs x 2 x 8 = 64 bytes per
    sample, what the in-memory inputs alone need): the chirp-z blocks of a period above
    RANDOM_WHOLE_MAX_POINTS (set to 0 here; a shorter period is evaluated whole, in the
    bound tests/excitation/test_long_rides.py checks)."""
    monkeypatch.setattr("wheelvib.excitation.wheels.RANDOM_WHOLE_MAX_POINTS", 0)
    spec = parse_road("iso8608:C")
    peaks, records = {}, {}
    for T in (400.0, 1600.0):
        tracemalloc.start()
        n = 0
        for c in iter_road_inputs(paper_model, spec, 1.0, T, 1e-3, 1, 8192):
            n += c.n_samples
        peaks[T] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        records[T] = n * 4 * 2 * 8
    # growth under 0.3 of the record's growth (observed: a quarter, both rides on the blocks,
    # whose length and work arrays grow with the lines, K / 2; when the 400-s ride was
    # evaluated whole, a seventh)
    assert peaks[1600.0] - peaks[400.0] < 0.3 * (records[1600.0] - records[400.0])
    # each wheel radius has its own footprint-filtered line spectrum (casters and rear wheels:
    # two), so the peak is about half the in-memory record (observed 0.51), never all of it
    assert peaks[1600.0] < 0.6 * records[1600.0]


def test_summary_only_cli_json_and_files(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["ride", "--road", "iso8608:C", "--duration", "5", "--seed", "1", "--json"]
    assert main(argv + ["--summary-only", "--out", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["summary_only"] is True and data["method"] == "time"
    assert sorted(p.name for p in out.iterdir()) == ["ride.json"]
    assert json.loads((out / "ride.json").read_text())["bodies"].keys() == data["bodies"].keys()
    assert main(argv) == 0
    full = json.loads(capsys.readouterr().out)
    assert full["summary_only"] is False
    for b in full["bodies"]:
        assert data["bodies"][b].keys() == full["bodies"][b].keys()
        for key in METRICS:
            assert data["bodies"][b][key] == pytest.approx(full["bodies"][b][key], rel=1e-9)
    assert main(["ride", "--road", "iso8608:C", "--duration", "5", "--summary-only"]) == 0
    assert "summary only" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--road", "iso8608:C", "--speed", "-1"], "--speed: must be > 0"),
        (["--road", "iso8608:C", "--duration", "0.2"], "front-rear delay"),
        (["--road", "iso8608:C", "--dt", "0.005"], "too low"),
        (["--road", "iso8608:C", "--method", "spectral"], "drop --summary-only"),
        (["--road", "bump:height=0.5,length=0.1,shape=rectangle"], "wheel radius"),
    ],
)
def test_summary_only_bad_input_writes_nothing(tmp_path, capsys, argv, match):
    out = tmp_path / "never"
    rc = main(["ride", *argv, "--summary-only", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert match in err, err
    assert not out.exists()


@pytest.mark.parametrize("road", ["joints:width=0.01,spacing=0.3", "curb:height=0.04"])
def test_summary_only_ride_streams_the_spectra_of_the_in_memory_ride(paper_model, road):
    """RideResult.spectra() of the streamed route is the Welch PSD of the whole history
    (chunked Welch, rtol 1e-9 as the metrics: same kernel, another summation order)."""
    full = ride(paper_model, road, 1.0, 8.0 if "joints" in road else None, seed=2)
    duration = 8.0 if "joints" in road else None
    summ = ride(
        paper_model, road, 1.0, duration, seed=2, summary_only=True, chunk_samples=1500,
        spectra=True,
    )  # fmt: skip
    # without spectra asked for, the streamed ride keeps none (it runs the fused kernel) and
    # its verdicts are the same
    plain = ride(paper_model, road, 1.0, duration, seed=2, summary_only=True, chunk_samples=1500)
    assert plain.spectra() is None
    for b, v in plain.bodies.items():
        assert v.a_w_m_s2 == pytest.approx(summ.bodies[b].a_w_m_s2, rel=1e-9)
        assert v.vdv_m_s1_75 == pytest.approx(summ.bodies[b].vdv_m_s1_75, rel=1e-9)
    f, p, _ = full.spectra()
    fs, ps, source = summ.spectra()
    assert "streamed" in source
    np.testing.assert_array_equal(fs, f)
    np.testing.assert_allclose(ps, p, rtol=1e-9, atol=1e-12 * p.max())


def test_events_per_day_counts_one_event_instead_of_scaling_it_to_the_day(paper_model):
    """One curb a day: the daily VDV is the record's own VDV (N = 1; (N VDV^4)^(1/4)), and
    the daily exposure N times the record, not the record stretched to hours."""
    once = ride(paper_model, "curb:height=0.05", 1.0, events_per_day=1)
    six = ride(paper_model, "curb:height=0.05", 1.0, events_per_day=6, summary_only=True)
    two_h = ride(paper_model, "curb:height=0.05", 1.0, daily_exposure_s=7200)
    for b in ("seat", "pelvis"):
        v1, v6, v2h = once.bodies[b], six.bodies[b], two_h.bodies[b]
        assert v1.health.vdv_daily_m_s1_75 == pytest.approx(v1.vdv_m_s1_75, rel=1e-12)
        assert v6.health.vdv_daily_m_s1_75 == pytest.approx(6**0.25 * v1.vdv_m_s1_75, rel=1e-9)
        assert v1.health.daily_exposure_s == pytest.approx(v1.duration_s, rel=1e-12)
        assert v6.health.events_per_day == 6
        # the stationary scaling makes the 4 s record 2 h long: (7200 / T)^(1/4) = 6.4 x
        scale = (7200 / v2h.duration_s) ** 0.25
        assert v2h.health.vdv_daily_m_s1_75 == pytest.approx(scale * v1.vdv_m_s1_75, rel=1e-12)
    assert once.to_dict()["events_per_day"] == 1


def test_events_per_day_bad_input(paper_model):
    from wheelvib.errors import ParameterError

    with pytest.raises(ParameterError, match="use the time route"):
        ride(paper_model, "iso8608:C", 1.0, route="spectral", events_per_day=3)
    with pytest.raises(ParameterError, match="events per day must be > 0"):
        ride(paper_model, "curb:height=0.05", 1.0, events_per_day=0)


@pytest.mark.parametrize("summary_only", [False, True])
def test_ride_judges_only_the_bodies_asked_for(paper_model, summary_only):
    """bodies= leaves the other bodies without a verdict; the judged ones are unchanged."""
    road = "joints:width=0.01,spacing=0.3"
    full = ride(paper_model, road, 1.0, 3.0, summary_only=summary_only)
    two = ride(paper_model, road, 1.0, 3.0, summary_only=summary_only, bodies=["pelvis", "seat"])
    assert list(two.bodies) == ["pelvis", "seat"]  # model order
    for b in two.bodies:
        assert two.bodies[b].to_dict() == full.bodies[b].to_dict()
    spec = ride(paper_model, "iso8608:C", 1.0, 60.0, route="spectral", bodies=["head"])
    assert list(spec.bodies) == ["head"]
    from wheelvib.errors import ParameterError

    with pytest.raises(ParameterError, match="unknown body 'tail'"):
        ride(paper_model, road, 1.0, 3.0, bodies=["tail"])


@pytest.mark.parametrize("summary_only", [False, True])
def test_spectra_columns_follow_the_judged_bodies(paper_model, summary_only):
    """ride(bodies=...) simulates every body but judges some: spectra() gives the columns of
    the judged bodies, in their order (not the first columns of the model)."""
    kw = {"summary_only": summary_only, "spectra": True} if summary_only else {}
    full = ride(paper_model, "curb:height=0.04", 1.0, **kw)
    sub = ride(paper_model, "curb:height=0.04", 1.0, bodies=["seat", "head"], **kw)
    assert list(sub.bodies) == ["head", "seat"]  # model order
    assert sub.body_names == full.body_names == tuple(full.bodies)
    f, p, _ = full.spectra()
    fs, ps, _ = sub.spectra()
    names = list(full.bodies)
    np.testing.assert_array_equal(fs, f)
    for k, b in enumerate(sub.bodies):
        np.testing.assert_array_equal(ps[:, k], p[:, names.index(b)])
