"""The weighting out of the step loop (task ``wkt``): :mod:`wheelvib.analysis.weigh_pass`
after :class:`~wheelvib.analysis.fused.FusedStream`'s step, in place or on a second thread,
gives the fused kernel's accumulators bit for bit (assert_array_equal, not a tolerance)."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from wheelvib.analysis import fused, streaming
from wheelvib.analysis.contact import ContactStream
from wheelvib.analysis.fused import FusedStream
from wheelvib.analysis.streaming import Background, FusionPlan
from wheelvib.excitation.base import split_inputs
from wheelvib.excitation.sines import sine_inputs
from wheelvib.ride import parse_road, road_inputs

FIELDS = (
    "n_samples", "n_stat", "sum2", "sum4", "peak_weighted", "max_window_mean_square",
    "peak_displacement", "sum2_displacement", "peak_acceleration", "sum2_acceleration",
)  # fmt: skip


@pytest.fixture(autouse=True)
def _no_fallback(monkeypatch):
    """The thread keeps its passes however loaded the machine (the fallback has its test)."""
    monkeypatch.setattr(fused, "FALLBACK_AFTER", 10**9)


def _ours() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith("wheelvib-")]


@pytest.fixture(scope="module")
def records(paper_model):
    sine = sine_inputs(paper_model, 2.0, 9.0, 1e-3)
    # a bump, then 6 s of level road: the response decays towards the TINY flush
    bump, _ = road_inputs(paper_model, parse_road("bump:height=0.02,length=0.3"), 1.0, 9.0,
                          1e-3, seed=1)  # fmt: skip
    return {"sine": sine, "bump": bump}


def _run(system, record, chunk, mode, method="average", weighting="Wk", start_s=0.0,
         contact=None, sample_rate_hz=None):  # fmt: skip
    """Accumulators and contact statistics of one fused run: ``mode`` "fused" (weighting in
    the step loop), "inline" (deferred, same thread) or "thread" (deferred, Background)."""
    hook = None
    if contact is not None:
        hook = ContactStream(system, record.dt_s, method, contact=contact, system=system)
    stream = FusedStream(system, record.dt_s, method, weighting, 1.0, start_s=start_s,
                         sample_rate_hz=sample_rate_hz, contact=hook,
                         defer_weighting=(mode != "fused"))  # fmt: skip
    with Background(overlap=(mode == "thread")) as side:
        for c in split_inputs(record, chunk):
            stream.advance(c, side)
    assert stream.deferred == (mode != "fused" and weighting is not None)
    stats = None if contact is None else np.array(stream.contact_state.stats)
    return stream.accumulators(), stats


def _assert_same(a, b):
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f)


@pytest.mark.parametrize(
    ("road", "chunk", "method", "weighting", "start_s"),
    [
        ("sine", 1000, "average", "Wk", 0.0),
        ("sine", 777, "hht", "Wd", 1.5),
        ("sine", 5003, "average", "Wk", 2.25),  # pieces of PIPE_SAMPLES inside a chunk
        ("bump", 9001, "hht", "Wk", 0.0),  # the decaying level stretch: TINY flushes
        ("bump", 613, "average", None, 0.5),  # no weighting: nothing deferred
    ],
)
def test_deferred_weighting_is_the_fused_kernel_bit_for_bit(
    paper_system, records, road, chunk, method, weighting, start_s
):
    rec = records[road]
    ref, _ = _run(paper_system, rec, chunk, "fused", method, weighting, start_s)
    for mode in ("inline", "thread"):
        got, _ = _run(paper_system, rec, chunk, mode, method, weighting, start_s)
        _assert_same(got, ref)
    assert not _ours()


def test_deferred_weighting_with_contact_and_another_rate(paper_system, records):
    rec = records["bump"]
    ref, st_ref = _run(paper_system, rec, 1500, "fused", contact="unilateral",
                       sample_rate_hz=1200.0)  # fmt: skip
    got, st = _run(paper_system, rec, 1500, "thread", contact="unilateral",
                   sample_rate_hz=1200.0)  # fmt: skip
    _assert_same(got, ref)
    np.testing.assert_array_equal(st, st_ref)


@pytest.mark.parametrize("chunk", [1000, 333])
def test_the_tiny_flush_at_the_same_samples(paper_model, paper_system, chunk):
    """A level road from a state just above TINY: the states sink below it within the
    record, some filter states are flushed to zero and others not yet (a flush one sample
    early or late, in the step or in the pass, would change the sums' last bits)."""
    rec = sine_inputs(paper_model, 2.0, 3.0, 1e-3, amplitudes_m=np.zeros(4))
    n = paper_system.n_bodies
    out = {}
    for mode in ("fused", "inline", "thread"):
        stream = FusedStream(paper_system, 1e-3, "hht", "Wk", x0=np.full(n, 1e-58),
                             defer_weighting=(mode != "fused"))  # fmt: skip
        with Background(overlap=(mode == "thread")) as side:
            for c in split_inputs(rec, chunk):
                stream.advance(c, side)
        z = stream._zf[:, :, :n] if mode == "fused" else np.stack(stream._pass[:2], 1)[..., :n]
        out[mode] = (stream.accumulators(), z)
    ref, zref = out["fused"]
    assert 0 < np.count_nonzero(zref == 0.0) < zref.size  # some flushed, some not
    for mode in ("inline", "thread"):
        _assert_same(out[mode][0], ref)
        np.testing.assert_array_equal(out[mode][1], zref)


def test_results_are_refused_while_a_pass_runs(paper_system, records):
    stream = FusedStream(paper_system, 1e-3, defer_weighting=True)
    gate = threading.Event()
    with Background(overlap=True) as side:
        side.submit(gate.wait)  # holds the thread: the weighting pass waits behind it
        stream.advance(next(split_inputs(records["sine"], 2000)), side)
        with pytest.raises(RuntimeError, match="still run"):
            stream.accumulators()
        gate.set()
    assert stream.accumulators().n_samples == 2000


def test_drive_chunks_defers_only_with_threads_and_without_spectra(
    paper_system, records, monkeypatch
):
    monkeypatch.delenv(streaming.OVERLAP_ENV, raising=False)
    summary = FusionPlan("Wk", None, 1.0, 0.0, False)
    spectra = summary._replace(acceleration=True)
    comfort = {"c": streaming.ComfortConsumer(paper_system.body_names, 1000.0, "Wk")}
    welch = {"w": streaming.WelchConsumer(9001, 1e-3), **comfort}
    for plan, cons, overlap, deferred in (
        (summary, comfort, True, True),
        (summary, comfort, False, False),
        (summary, comfort, None, False),  # the weighting's thread only when asked
        (spectra, welch, True, False),  # a spectra ride weights in the kernel
    ):

        def begin(dt_s, plan=plan):
            return streaming.fused_stream(paper_system, dt_s, "average", plan, None, None)

        chunks = split_inputs(records["sine"], 3000)
        run = streaming.drive_chunks(chunks, begin, plan, cons, overlap, None)
        assert run.deferred is deferred
    assert not _ours()


def test_a_thread_that_falls_behind_hands_the_passes_back(paper_system, records, monkeypatch):
    """The thread's core taken by other jobs (here: each pass starts 20 ms late): once the
    step has waited for it longer than its passes took, the rest of the run goes back to the
    fused kernel (the pass's state handed over), with the same numbers bit for bit."""
    import time

    ref, _ = _run(paper_system, records["sine"], 1000, "fused")
    monkeypatch.setattr(fused, "FALLBACK_AFTER", 3)
    weigh = FusedStream._weigh
    where = []

    def late(self, *args):
        where.append(threading.current_thread().name)
        time.sleep(0.02)
        weigh(self, *args)

    monkeypatch.setattr(FusedStream, "_weigh", late)
    stream = FusedStream(paper_system, 1e-3, defer_weighting=True)
    with Background(overlap=True) as side:
        for c in split_inputs(records["sine"], 1000):
            stream.advance(c, side)
    assert stream._threads_off and not stream.deferred  # the fused kernel again
    assert set(where) == {"wheelvib-background"} and len(where) == 5
    _assert_same(stream.accumulators(), ref)
    assert not _ours()
    # a Background the caller shares keeps running its calls after the fallback (the
    # stream waits for its own passes only: it used to end the caller's thread, whose
    # next submits then hung)
    where.clear()
    stream = FusedStream(paper_system, 1e-3, defer_weighting=True)
    mine = []
    chunks = list(split_inputs(records["sine"], 1000))
    with Background(overlap=True) as side:
        for k, c in enumerate(chunks):
            stream.advance(c, side)
            side.submit(mine.append, k)
    assert stream._threads_off
    assert mine == list(range(len(chunks)))
    _assert_same(stream.accumulators(), ref)
    assert not _ours()


def test_a_thread_clock_that_has_not_ticked_is_no_division_by_zero(paper_system, monkeypatch):
    """A coarse thread clock (15.6 ms ticks on Windows) can read the same before and after
    a window of passes: the fallback rule then does not judge (it divided by zero)."""
    stream = FusedStream(paper_system, 1e-3, defer_weighting=True)
    stream._window = (0.0, 0.0, 0.0, 0.0, 0.0, 0)
    monkeypatch.setattr(stream, "_clocks", lambda: (0.5, 0.0, 0.0, 0.0, 0.0, 4))
    assert stream._behind() is False


def test_the_pass_is_deferred_only_where_it_is_exact(paper_system, records, monkeypatch):
    """The pass and the kernel run the same explicit vector operations (module simd), so
    the deferral is exact on every target; were it not, the stream would keep the
    weighting in the kernel even when asked, so its numbers stay the fused kernel's."""
    from wheelvib.analysis import weigh_pass

    assert weigh_pass.deferral_is_exact() is True
    monkeypatch.setattr(fused, "deferral_is_exact", lambda: False)
    stream = FusedStream(paper_system, 1e-3, defer_weighting=True)
    with Background(overlap=True) as side:
        for c in split_inputs(records["sine"], 1000):
            stream.advance(c, side)
    assert not stream.deferred
    ref, _ = _run(paper_system, records["sine"], 1000, "fused")
    _assert_same(stream.accumulators(), ref)
