"""Chunked simulation: same results as in memory, memory bounded (issue 5, item 2)."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

from wheelvib.analysis import fast, streaming
from wheelvib.comfort.verdict import evaluate
from wheelvib.errors import InputDataError, ParameterError
from wheelvib.excitation.base import WheelInputs
from wheelvib.excitation.sines import sine_inputs


@pytest.mark.parametrize("method", ["average", "hht"])
@pytest.mark.parametrize("chunk", [2, 777, 4001])
def test_stream_equals_in_memory(paper_model, paper_system, method, chunk):
    # 4001 samples: chunk 4001 is one chunk, chunk 2 has 2000 chunks plus a remainder of 1
    # folded into the last; histories must be identical (same recurrence, same arithmetic).
    inp = sine_inputs(paper_model, 5.0, 4.0, 1e-3)
    ref = fast.newmark_fast(paper_system, inp, method)
    hist = streaming.HistoryConsumer(
        paper_system.body_names, ["head", "seat"], ("displacement", "velocity", "acceleration")
    )
    peaks = streaming.PeakRmsConsumer(paper_system.body_names, start_s=1.0)
    out = streaming.simulate_stream(
        paper_system,
        streaming.split_inputs(inp, chunk),
        method,
        {"h": hist, "p": peaks},
    )
    cols = [paper_system.body_names.index(b) for b in ("head", "seat")]
    h = out["h"]
    np.testing.assert_array_equal(h["time_s"], inp.time_s)
    # identical up to the last bit is expected; 1e-12 relative leaves room for FMA contraction
    # differences between the two call paths on other CPUs
    for key, arr in (
        ("displacement", ref.displacement_m),
        ("velocity", ref.velocity_m_s),
        ("acceleration", ref.acceleration_m_s2),
    ):
        np.testing.assert_allclose(h[key], arr[:, cols], rtol=0, atol=1e-12 * np.abs(arr).max())
    summary = ref.summary(start_s=1.0)
    for body, vals in summary.items():
        for k, v in vals.items():
            # reductions summed chunk by chunk vs in one pass: rounding only
            assert out["p"][body][k] == pytest.approx(v, rel=1e-12)
    assert out["n_samples"] == inp.n_samples
    assert out["duration_s"] == pytest.approx(4.0)


def test_sine_chunks_equal_sine_inputs(paper_model):
    full = sine_inputs(paper_model, 3.0, 2.0, 1e-3)
    parts = list(streaming.sine_chunks(paper_model, 3.0, 2.0, 1e-3, chunk_samples=300))
    assert sum(p.n_samples for p in parts) == full.n_samples
    for field in ("time_s", "displacement_m", "velocity_m_s"):
        np.testing.assert_array_equal(
            np.concatenate([getattr(p, field) for p in parts]), getattr(full, field)
        )
    with pytest.raises(ParameterError, match="Nyquist"):
        next(streaming.sine_chunks(paper_model, 600.0, 1.0, 1e-3))


def test_chunks_must_be_consecutive(paper_model, paper_system):
    inp = sine_inputs(paper_model, 3.0, 1.0, 1e-3)
    parts = list(streaming.split_inputs(inp, 200))
    with pytest.raises(InputDataError, match="consecutive"):
        streaming.simulate_stream(paper_system, [parts[0], parts[2]])
    other = WheelInputs(
        parts[1].time_s, parts[1].displacement_m, parts[1].velocity_m_s, ("a", "b", "c", "d")
    )
    with pytest.raises(ParameterError, match="inputs"):
        streaming.simulate_stream(paper_system, [parts[0], other])
    with pytest.raises(InputDataError, match="no input chunks"):
        streaming.simulate_stream(paper_system, [])
    with pytest.raises(ParameterError, match="chunk_samples"):
        next(streaming.split_inputs(inp, 1))


def _peak_traced_bytes(model, duration_s: float) -> int:
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        streaming.simulate_stream(
            model, streaming.sine_chunks(model, 5.0, duration_s, 1e-3, 20_000), "average"
        )
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_memory_is_bounded_independent_of_length(paper_model):
    # 2e5 vs 2e6 steps of the 13-DOF model. In memory, the longer run would need
    # 2e6 x 39 x 8 B = 624 MB for its outputs alone; streamed, the peak is set by one chunk
    # of 20,000 samples (inputs, state histories: a few MB) and must not grow with length.
    short = _peak_traced_bytes(paper_model, 200.0)
    long = _peak_traced_bytes(paper_model, 2000.0)
    assert long < 20e6
    assert long < 1.2 * short + 1e6


def test_summary_matches_in_memory_comfort_metrics(paper_model, paper_system):
    dt = 1e-3
    inp = sine_inputs(paper_model, 4.0, 12.0, dt)
    res = fast.newmark_fast(paper_system, inp, "average")
    out = streaming.simulate_summary(
        paper_system, streaming.split_inputs(inp, 3001), "average", "Wk", ["head", "pelvis"]
    )
    assert set(out["bodies"]) == {"head", "pelvis"}
    for body in ("head", "pelvis"):
        ev = evaluate(res.acceleration_m_s2[:, res.body(body)], 1.0 / dt, "Wk")
        got = out["bodies"][body]
        # chunked filter states and sums: rounding-level differences only
        assert got["a_w_m_s2"] == pytest.approx(ev.a_w_m_s2, rel=1e-9)
        assert got["vdv_m_s1_75"] == pytest.approx(ev.vdv_m_s1_75, rel=1e-9)
        assert got["mtvv_m_s2"] == pytest.approx(ev.mtvv_m_s2, rel=1e-9)
        assert got["peak_acceleration_m_s2"] == pytest.approx(
            np.abs(res.acceleration_m_s2[:, res.body(body)]).max(), rel=1e-12
        )
    assert out["weighting"] == "Wk"
    assert out["n_samples"] == inp.n_samples
    with pytest.raises(ParameterError, match="unknown body"):
        streaming.simulate_summary(paper_system, streaming.split_inputs(inp), bodies=["hip"])


@pytest.mark.parametrize("n", [50, 8192, 20_001, 40_000])
@pytest.mark.parametrize("chunk", [1, 997, 16_384])
def test_streaming_welch_equals_welch_of_the_whole_record(n, chunk):
    """The segments, windows and scaling are those of welch_psd on the whole record; only
    the order of the mean's sum differs: rtol 1e-12."""
    from wheelvib.analysis.spectral import StreamingWelch, welch_psd

    if chunk == 1 and n > 8192:
        pytest.skip("one-sample chunks of a long record only cost time")
    rng = np.random.default_rng(n + chunk)
    x = rng.normal(size=(n, 3)) + 0.5  # an offset: each segment's mean is removed
    dt = 1e-3
    w = StreamingWelch(n, dt)
    for i in range(0, n, chunk):
        w.update(x[i : i + chunk])
    f, p = w.result()
    f_ref, p_ref = welch_psd(x, dt)
    np.testing.assert_array_equal(f, f_ref)
    np.testing.assert_allclose(p, p_ref, rtol=1e-12)


def test_streaming_welch_compiled_segments_equal_the_numpy_expressions(monkeypatch):
    """The compiled segment passes (_welch_rows, _welch_add) do numpy's operations in
    numpy's order: the spectra of every chunking (segments inside a chunk and straddling
    two) equal the numpy fallback's bit for bit, and a 1-D record gives a 1-D PSD (numpy
    sums a single column's mean pairwise, the compiled pass in time order as for several:
    the 1-D record is checked against its column of the compiled run)."""
    from wheelvib.analysis import spectral

    rng = np.random.default_rng(5)
    n = 20_001
    x = rng.normal(size=(n, 4)) + 0.25

    def psd(chunk):
        w = spectral.StreamingWelch(n, 1e-3)
        for i in range(0, n, chunk):
            w.update(x[i : i + chunk])
        return w.result()[1]

    compiled = {chunk: psd(chunk) for chunk in (997, 5000, 16_384, n)}
    w = spectral.StreamingWelch(n, 1e-3)  # one channel: each mean summed in time order too
    w.update(x[:7000, 0])
    w.update(x[7000:, 0])
    np.testing.assert_array_equal(w.result()[1], compiled[n][:, 0])
    monkeypatch.setattr(spectral, "NUMBA_AVAILABLE", False)
    reference = psd(n)
    for chunk, p in compiled.items():
        np.testing.assert_array_equal(p, reference, err_msg=f"chunks of {chunk}")


def test_streaming_welch_needs_the_whole_first_segment():
    from wheelvib.analysis.spectral import StreamingWelch

    w = StreamingWelch(100, 1e-3)
    w.update(np.zeros(40))
    with pytest.raises(InputDataError, match="needs 100 samples; 40 of 100"):
        w.result()


def test_streaming_welch_takes_empty_chunks_and_a_refilled_buffer():
    """An empty chunk adds nothing, and a caller that refills one buffer for every chunk
    gets the spectra of the record (the estimator keeps a copy of what it still needs, not
    a view of the caller's array)."""
    from wheelvib.analysis.spectral import StreamingWelch, welch_psd

    rng = np.random.default_rng(11)
    n, chunk = 20_000, 3_000
    x = rng.normal(size=(n, 3))
    w = StreamingWelch(n, 1e-3)
    w.update(np.zeros((0, 3)))
    buffer = np.empty((chunk, 3))
    for i in range(0, n, chunk):
        part = x[i : i + chunk]
        buffer[: len(part)] = part
        w.update(buffer[: len(part)])
        w.update(np.zeros((0, 3)))
    np.testing.assert_allclose(w.result()[1], welch_psd(x, 1e-3)[1], rtol=1e-12)
