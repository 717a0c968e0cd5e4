"""Fused Newmark + ISO 2631-1 weighting + metrics kernel (issue 12, item 1).

Reference: the unfused streaming path (NewmarkStream outputs -> WeightingFilter (scipy
sosfilt) -> StreamingMetrics / PeakRmsConsumer), and for whole records the in-memory route
(reference Newmark ``simulate`` + ``comfort.verdict.evaluate``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheelvib.analysis import fast, fused, streaming
from wheelvib.analysis.transient import simulate
from wheelvib.comfort import metrics, verdict
from wheelvib.comfort.weighting import apply_weighting
from wheelvib.errors import InputDataError, ParameterError
from wheelvib.excitation.base import WheelInputs
from wheelvib.excitation.sines import sine_inputs
from wheelvib.model import assemble
from wheelvib.ride import parse_road, road_inputs

KEYS = (
    "peak_displacement_m",
    "rms_displacement_m",
    "peak_acceleration_m_s2",
    "rms_acceleration_m_s2",
    "a_w_m_s2",
    "vdv_m_s1_75",
    "mtvv_m_s2",
    "crest_factor",
    "peak_m_s2",
    "duration_s",
)


def _record(model, kind):
    if kind == "sine":
        return sine_inputs(model, 2.0, 12.0, 1e-3)
    road = {"random": "iso8608:D", "joints": "joints:width=0.02,spacing=0.3,depth=0.01"}
    road = road.get(kind, kind)
    inputs, _ = road_inputs(model, parse_road(road), 1.0, 12.0, 1e-3, seed=7)
    return inputs


def _both(system, inputs, chunk, method="average", start_s=0.0, x0=None):
    def consumers():
        return {
            "p": streaming.PeakRmsConsumer(system.body_names, start_s=start_s),
            "c": streaming.ComfortConsumer(system.body_names, 1.0 / inputs.dt_s, "Wk"),
        }

    out = []
    for flag in (True, False):
        out.append(
            streaming.simulate_stream(
                system,
                streaming.split_inputs(inputs, chunk),
                method,
                consumers(),
                x0=x0,
                fused=flag,
            )
        )
    return out


def _assert_equal_results(got, ref, rtol):
    for group in ("p", "c"):
        for body, vals in ref[group].items():
            for key, value in vals.items():
                g = got[group][body][key]
                assert g == pytest.approx(value, rel=rtol, abs=0), (group, body, key)


@pytest.mark.parametrize(
    ("kind", "chunk"),
    [
        ("sine", 2),  # every sample pair its own chunk: the state is carried 1500 times
        ("sine", 16_384),  # one chunk
        ("random", 333),  # chunks shorter than the 1000-sample MTVV window
        ("random", 999),
        ("joints", 1000),  # chunk = window
        ("joints", 1001),
        ("curb:height=0.03", 4097),
    ],
)
def test_fused_equals_unfused_streaming(paper_model, paper_system, kind, chunk):
    inputs = _record(paper_model, kind)
    if chunk == 2:  # the first 3 s (past start_s and one MTVV window): 1500 chunks, not 6000
        inputs = next(streaming.split_inputs(inputs, 3001))
    got, ref = _both(paper_system, inputs, chunk, start_s=1.5)
    assert got["fused"] and not ref["fused"]
    # Same step arithmetic; the reductions differ only in summation order (block sums vs
    # numpy's pairwise chunk sums, running window sum vs cumsum differences) and FMA
    # contraction in the weighting: rounding, observed <= 1e-12. Issue target: 1e-10.
    _assert_equal_results(got, ref, 1e-10)
    assert got["n_samples"] == ref["n_samples"] == inputs.n_samples


@pytest.mark.parametrize("method", ["linear", "hht", "fox-goodwin"])
def test_fused_equals_unfused_other_schemes(paper_model, paper_system, method):
    inputs = _record(paper_model, "joints")
    x0 = np.linalg.solve(
        paper_system.stiffness, paper_system.input_stiffness @ inputs.displacement_m[0]
    )
    got, ref = _both(paper_system, inputs, 2500, method, x0=x0)
    _assert_equal_results(got, ref, 1e-10)


@pytest.mark.parametrize("kind", ["sine", "random", "joints"])
def test_fused_equals_in_memory_evaluate(paper_model, paper_system, kind):
    # independent route: the textbook Newmark (LU solve per step), scipy's sosfilt on the
    # whole record and the numpy metrics of comfort.metrics (cumsum running r.m.s.)
    inputs = _record(paper_model, kind)
    res = fused.fused_summary(paper_system, streaming.split_inputs(inputs, 1777))
    hist = simulate(paper_system, inputs, "average")
    fs = 1.0 / inputs.dt_s
    summary = hist.summary(0.0)
    for k, body in enumerate(paper_system.body_names):
        ev = verdict.evaluate(hist.acceleration_m_s2[:, k], fs, "Wk")
        got = res.bodies([body])[body]
        # the two integrators agree to ~1e-11 (tests/analysis/test_fast.py); 1e-9 leaves
        # room for the filter's amplification of that difference at 0.4 Hz
        for key in ("a_w_m_s2", "vdv_m_s1_75", "mtvv_m_s2", "crest_factor", "peak_m_s2"):
            assert got[key] == pytest.approx(getattr(ev, key), rel=1e-9), (body, key)
        for key, value in summary[body].items():
            assert got[key] == pytest.approx(value, rel=1e-9), (body, key)
        assert got["duration_s"] == pytest.approx(ev.duration_s, rel=1e-12)


# ----------------------------------------------------------------------------- white box
def _injector(npad=8):
    """Step maps of a 1-body 'model' whose acceleration is the input sample: a_k = U[k, 0]
    (P_u = [1, 0], P_x = P_v = 0), to feed the reductions any signal."""
    PuT = np.zeros((2, npad))
    PuT[0, 0] = 1.0
    PsT = np.zeros((2, npad))
    PrT = np.zeros((1, npad))
    c = np.array([1e-3, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0])
    return PuT, PsT, PrT, c


def _run_signal(signal, chunks, sos, window, npad=8):
    PuT, PsT, PrT, c = _injector(npad)
    x, v, a, r = (np.zeros(npad) for _ in range(4))
    a[0] = signal[0]
    zf, ring, acc, ist = fused.new_metric_state(npad, sos.shape[0], window, True)
    k0 = 0
    for size in chunks:
        U = np.ascontiguousarray(signal[k0 : k0 + size, None])
        fused._fused_chunk(
            PuT, PsT, PrT, c, U, np.zeros_like(U), int(k0 == 0), x, v, a, r,
            sos, zf, ring, acc, ist, 0,
        )  # fmt: skip
        k0 += size
    assert k0 == signal.size
    return fused.accumulators_from_state(acc, ist, 1, signal.size, window), acc


def test_reductions_equal_comfort_metrics_on_shocks():
    # shocky record: Gaussian noise with rare large spikes, chunked so that the MTVV window
    # (m = 250) straddles chunk boundaries in every possible position
    rng = np.random.default_rng(5)
    n = 20_000
    sig = rng.normal(0.0, 0.2, n)
    spikes = rng.choice(n, 30, replace=False)
    sig[spikes] += rng.normal(0.0, 40.0, 30)
    fs = 1000.0
    sos = fused.weighting_sections("Wk", fs)
    sizes = list(rng.integers(1, 400, 200))
    sizes.append(n - sum(sizes))
    acc, _ = _run_signal(sig, sizes, sos, 250)
    weighted = apply_weighting(sig, fs, "Wk")
    out = fused.finalize(acc, fs, True)
    # a_w, VDV (clause 6.1 eq. 1, 6.3.2 eq. 5), MTVV with tau = 0.25 s (6.3.1 eq. 2, 4),
    # peak: against the numpy functions on scipy's weighted record; rounding only
    assert out["a_w_m_s2"][0] == pytest.approx(metrics.weighted_rms(weighted), rel=1e-12)
    assert out["vdv_m_s1_75"][0] == pytest.approx(metrics.vdv(weighted, fs), rel=1e-12)
    assert out["mtvv_m_s2"][0] == pytest.approx(metrics.mtvv(weighted, fs, 0.25), rel=1e-12)
    assert out["peak_m_s2"][0] == pytest.approx(np.max(np.abs(weighted)), rel=1e-12)
    assert out["peak_acceleration_m_s2"][0] == np.max(np.abs(sig))  # exact: max of the samples
    assert acc.n_samples == n and acc.n_stat == n


def test_window_sum_has_no_drift_after_loud_part():
    # 60 loud windows (|a| ~ 1e3) then quiet ones (|a| ~ 1e-3): a running sum updated by
    # S += a_k^2 - a_{k-m}^2 only would keep an absolute error of ~eps * 1e6 * sqrt(steps)
    # from the loud part, i.e. ~1e-5 relative to the quiet window's sum of ~1e-3. The sum is
    # recomputed from the ring every m samples, so it equals the exact window sum (fsum).
    rng = np.random.default_rng(11)
    m = 500
    loud = rng.normal(0.0, 1e3, 60 * m)
    quiet = rng.normal(0.0, 1e-3, 7 * m + 123)
    sig = np.concatenate([loud, quiet])
    identity = np.array([[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]])  # weighted = raw
    _, raw = _run_signal(sig, [4000] * (sig.size // 4000) + [sig.size % 4000], identity, m)
    exact = math.fsum((sig[-m:] ** 2).tolist())
    # the window sum at the end: at most m - 1 running updates since the last fresh sum,
    # each rounding at the quiet sum's own scale -> ~m eps relative
    assert raw[fused.W_WIN, 0] == pytest.approx(exact, rel=1e-12)


def test_sums_over_many_samples_do_not_lose_precision():
    # 3e6 samples of the same value: sequential summation into one double loses ~N eps/2
    # relative (1.7e-10 here); block sums of FLUSH_SAMPLES keep it near 1e-13
    n = 3_000_000
    sig = np.full(n, 0.1)
    identity = np.array([[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]])
    acc, _ = _run_signal(sig, [n], identity, 1000)
    exact = n * 0.1**2
    assert acc.sum2[0] == pytest.approx(exact, rel=1e-12)
    assert acc.sum2_acceleration[0] == pytest.approx(exact, rel=1e-12)
    assert acc.sum4[0] == pytest.approx(n * 0.1**4, rel=1e-12)


# ----------------------------------------------------------------------------- interface
def test_fused_summary_result_keys_and_errors(paper_model, paper_system):
    res = fused.fused_summary(
        paper_system, streaming.sine_chunks(paper_model, 2.0, 3.0, 1e-3), start_s=1.0
    )
    d = res.to_dict()
    assert set(d["bodies"]["head"]) == set(KEYS)
    assert d["n_samples"] == 3001 and d["duration_s"] == pytest.approx(3.0)
    assert res.accumulators.n_stat == 2001
    with pytest.raises(InputDataError, match="shorter than the running"):
        fused.fused_summary(paper_system, streaming.sine_chunks(paper_model, 2.0, 0.5, 1e-3))
    with pytest.raises(ParameterError, match="no samples at or after"):
        fused.fused_summary(
            paper_system, streaming.sine_chunks(paper_model, 2.0, 2.0, 1e-3), start_s=5.0
        )
    with pytest.raises(InputDataError, match="too low for weighting"):
        fused.FusedStream(paper_system, 1e-2)
    with pytest.raises(InputDataError, match="no input chunks"):
        fused.fused_summary(paper_system, [])
    no_w = fused.fused_summary(
        paper_system, streaming.sine_chunks(paper_model, 2.0, 0.5, 1e-3), weighting=None
    )
    assert "a_w_m_s2" not in no_w.bodies()["head"]


def test_fused_chunks_must_be_consecutive(paper_model, paper_system):
    parts = list(streaming.split_inputs(sine_inputs(paper_model, 3.0, 2.0, 1e-3), 300))
    with pytest.raises(InputDataError, match="consecutive"):
        fused.fused_summary(paper_system, [parts[0], parts[2]])
    other = WheelInputs(
        parts[1].time_s, parts[1].displacement_m, parts[1].velocity_m_s, ("a", "b", "c", "d")
    )
    with pytest.raises(ParameterError, match="inputs"):
        fused.fused_summary(paper_system, [parts[0], other])


def test_stream_falls_back_for_other_consumers(paper_model, paper_system):
    inputs = sine_inputs(paper_model, 3.0, 2.0, 1e-3)
    hist = streaming.HistoryConsumer(paper_system.body_names, ["head"])
    out = streaming.simulate_stream(
        paper_system, streaming.split_inputs(inputs, 500), consumers={"h": hist}
    )
    assert out["fused"] is False and out["h"]["acceleration"].shape == (inputs.n_samples, 1)
    with pytest.raises(ParameterError, match="fused kernel serves only"):
        streaming.simulate_stream(
            paper_system,
            streaming.split_inputs(inputs, 500),
            consumers={"h": streaming.HistoryConsumer(paper_system.body_names, ["head"])},
            fused=True,
        )
    # default consumers (peaks only) run fused
    out = streaming.simulate_stream(paper_system, streaming.split_inputs(inputs, 500))
    assert out["fused"] is True


def test_divergence_is_reported(paper_model, paper_system):
    # linear acceleration far beyond its stability limit (dt = 50 ms > 8.9 ms, README):
    # the response overflows within the record and the final-state check says so
    inputs = sine_inputs(paper_model, 3.0, 200.0, 5e-2)
    stream = fused.FusedStream(paper_system, 5e-2, "linear", weighting=None)
    with pytest.raises(fast.TimeStepError, match="diverged"):
        for chunk in streaming.split_inputs(inputs, 100):
            stream.advance(chunk)


def test_summary_only_cli_uses_fused_and_matches_reference(paper_model, paper_system):
    fused_out = streaming.simulate_summary(
        paper_system, streaming.sine_chunks(paper_model, 2.0, 4.0, 1e-3)
    )
    ref_out = streaming.simulate_summary(
        paper_system, streaming.sine_chunks(paper_model, 2.0, 4.0, 1e-3), fused=False
    )
    for body, vals in ref_out["bodies"].items():
        for key, value in vals.items():
            assert fused_out["bodies"][body][key] == pytest.approx(value, rel=1e-10)


def test_sine_chunks_with_distinct_phases_equal_sine_inputs(paper_model):
    phases = (0.0, 30.0, 0.0, -45.0)
    full = sine_inputs(paper_model, 3.0, 1.0, 1e-3, phases_deg=phases)
    parts = list(streaming.sine_chunks(paper_model, 3.0, 1.0, 1e-3, 300, phases_deg=phases))
    for name in ("displacement_m", "velocity_m_s"):
        got = np.concatenate([getattr(p, name) for p in parts])
        np.testing.assert_array_equal(got, getattr(full, name))


def test_decaying_response_is_flushed_to_zero_not_subnormal(paper_model):
    # a stiff, well-damped oscillator (omega 200 rad/s, zeta 0.5: decay 100 /s) kicked by
    # a 0.1-s half-sine and then left on a flat road for 7 s: its response falls by
    # e^-700, into the subnormal range (< 2.2e-308) where arithmetic is ~100x slower.
    # The fused kernel zeroes values below 1e-60 instead; the metrics are unchanged.
    model = (
        __import__("wheelvib")
        .read_model("sdof")
        .with_parameters(
            {"suspension.stiffness_n_per_m": 4e5, "suspension.damping_n_s_per_m": 2000.0}
        )
    )
    dt = 1e-3
    t = dt * np.arange(7_201)  # ends while an unflushed response would be subnormal
    on = t < 0.1
    y = np.where(on, 0.01 * np.sin(np.pi * t / 0.1), 0.0)[:, None]
    yd = np.where(on, 0.01 * np.pi / 0.1 * np.cos(np.pi * t / 0.1), 0.0)[:, None]
    inputs = WheelInputs(t, y, yd, model.input_names, "half-sine kick")
    system = assemble(model)
    got, ref = _both(system, inputs, 4000)
    _assert_equal_results(got, ref, 1e-10)
    stream = fused.FusedStream(system, dt)
    for chunk in streaming.split_inputs(inputs, 4000):
        stream.advance(chunk)
    x, v, a, r = stream._state
    assert np.all(x == 0.0) and np.all(v == 0.0) and np.all(a == 0.0)
    # the weighting's 0.4 Hz high pass decays more slowly (1.8 /s): its states are still
    # normal numbers; none is subnormal
    zf = stream._zf
    assert np.all((zf == 0.0) | (np.abs(zf) >= fused.TINY))


def test_flush_tiny_is_the_branch_it_replaces_bit_for_bit():
    """The branch-free TINY flush (one helper for the fused and the lanes kernel) gives
    exactly what ``if abs(z) < TINY: z = 0.0`` gave: +0.0 (not -0.0) for the flushed
    values, every other value (inf and NaN included) unchanged, bit for bit; compiled and
    interpreted alike."""
    tiny = fused.TINY
    z = np.array(
        [-1e-70, 1e-70, -0.0, 0.0, 5e-324, -tiny / 2, tiny, -tiny, 2 * tiny, -1.5,
         3e300, np.inf, -np.inf, np.nan]
    )  # fmt: skip
    want = z.copy()
    for i in range(z.size):  # the loop the helper replaced
        if abs(want[i]) < tiny:
            want[i] = 0.0
    for flush in (fused.flush_tiny, getattr(fused.flush_tiny, "py_func", fused.flush_tiny)):
        got = z.copy()
        flush(got)
        np.testing.assert_array_equal(got.view(np.int64), want.view(np.int64))
