"""The streamed route's stages on two cores (issue 24): :class:`Prefetch` (the road's next
chunk in a thread), :class:`Background` (the spectra beside the kernel) and the switch."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from wheelvib.analysis import streaming
from wheelvib.analysis.streaming import Background, Prefetch
from wheelvib.errors import InputDataError


def _ours() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith("wheelvib-")]


def test_prefetch_yields_the_source_in_order_and_joins_its_thread():
    with Prefetch(iter(range(7)), overlap=True) as it:
        assert list(it) == list(range(7))
    assert not _ours()
    assert list(Prefetch(range(3), overlap=False)) == [0, 1, 2]


def test_prefetch_raises_the_source_error_in_the_caller():
    def source():
        yield 1
        raise InputDataError("the road broke at chunk 2")

    got = []
    with pytest.raises(InputDataError, match="the road broke at chunk 2"):
        with Prefetch(source(), overlap=True) as it:
            for x in it:
                got.append(x)
    assert got == [1]
    assert not _ours()


def test_prefetch_stops_its_producer_when_the_caller_fails():
    """An error (or Ctrl-C) in the caller's loop: the producer, blocked one chunk ahead on
    an endless source, is stopped and joined."""
    produced = []

    def endless():
        k = 0
        while True:
            produced.append(k)
            yield k
            k += 1

    with pytest.raises(KeyboardInterrupt):
        with Prefetch(endless(), overlap=True) as it:
            for x in it:
                if x == 3:
                    raise KeyboardInterrupt
    assert not _ours()
    assert len(produced) <= 6  # one chunk ahead (and the one being built)


def test_background_runs_calls_in_order_and_raises_their_error():
    out = []
    with Background(overlap=True) as side:
        for k in range(20):
            side.submit(out.append, k)
    assert out == list(range(20))
    assert not _ours()

    def boom(k):
        if k == 2:
            raise ValueError("segment 2 failed")
        out.append(k)

    out.clear()
    with pytest.raises(ValueError, match="segment 2 failed"):
        with Background(overlap=True) as side:
            for k in range(50):
                side.submit(boom, k)
    assert out == [0, 1]  # nothing after the failed call
    assert not _ours()
    with Background(overlap=False) as side:  # in place
        side.submit(out.append, 9)
        assert out[-1] == 9


def test_default_overlap_switch(monkeypatch):
    monkeypatch.setenv(streaming.OVERLAP_ENV, "0")
    assert streaming.default_overlap() is False
    monkeypatch.setenv(streaming.OVERLAP_ENV, "1")
    assert streaming.default_overlap() is True
    monkeypatch.delenv(streaming.OVERLAP_ENV)
    monkeypatch.setattr(streaming.multiprocessing, "parent_process", lambda: object())
    assert streaming.default_overlap() is False  # a worker process: the cores are taken
    monkeypatch.setattr(streaming.multiprocessing, "parent_process", lambda: None)
    monkeypatch.setattr(streaming.os, "sched_getaffinity", lambda pid: {0}, raising=False)
    assert streaming.default_overlap() is False
    monkeypatch.setattr(streaming.os, "sched_getaffinity", lambda pid: {0, 1}, raising=False)
    assert streaming.default_overlap() is True
    assert streaming.resolve_overlap(False) is False


def test_the_weighting_thread_only_when_asked(monkeypatch):
    """Unlike the spectra's thread (on by default with two CPUs), the weighting's thread
    runs only for overlap=True or WHEELVIB_OVERLAP set on (docs/rides.md)."""
    monkeypatch.delenv(streaming.OVERLAP_ENV, raising=False)
    monkeypatch.setattr(streaming.os, "sched_getaffinity", lambda pid: {0, 1}, raising=False)
    monkeypatch.setattr(streaming.multiprocessing, "parent_process", lambda: None)
    assert streaming.resolve_overlap(None) is True
    assert streaming.weighting_overlap(None) is False
    assert streaming.weighting_overlap(True) is True
    assert streaming.weighting_overlap(False) is False
    for value, expected in (("1", True), ("on", True), ("0", False), ("off", False)):
        monkeypatch.setenv(streaming.OVERLAP_ENV, value)
        assert streaming.weighting_overlap(None) is expected
    monkeypatch.setenv(streaming.OVERLAP_ENV, "1")
    assert streaming.weighting_overlap(False) is False


@pytest.mark.parametrize(
    ("contact", "spectra"),
    [(None, True), ("unilateral", True), (None, False), ("unilateral", False)],
)
def test_overlapped_ride_equals_the_serial_ride_bit_for_bit(paper_model, contact, spectra):
    """Threads change where the work runs, not the arithmetic: metrics, spectra and contact
    statistics are equal arrays with and without them (12 chunks; with spectra the Welch
    pass runs in the thread, without them the weighting and its metrics)."""
    from wheelvib.ride import ride

    def run(overlap):
        return ride(paper_model, "sine:f=2", 1.0, 12.0, dt_s=1e-3, summary_only=True,
                    chunk_samples=1000, spectra=spectra, contact=contact,
                    overlap=overlap)  # fmt: skip

    a, b = run(False), run(True)
    assert not _ours()
    if spectra:
        np.testing.assert_array_equal(a.psd[0], b.psd[0])
        np.testing.assert_array_equal(a.psd[1], b.psd[1])
    assert a.to_dict() == b.to_dict()


@pytest.mark.parametrize("spectra", [True, False])
def test_a_failing_progress_callback_leaves_no_thread(paper_model, spectra):
    """The web cancels a ride by raising from its progress callback between chunks (the
    spectra's thread, or the weighting's)."""
    from wheelvib.ride import ride

    seen = []

    def progress(done, total):
        seen.append(done)
        if len(seen) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        ride(paper_model, "sine:f=2", 1.0, 12.0, dt_s=1e-3, summary_only=True,
             chunk_samples=1000, spectra=spectra, overlap=True, progress=progress)  # fmt: skip
    assert len(seen) == 3
    assert not _ours()


def test_a_failing_spectra_thread_raises_its_error_in_the_ride(paper_model, monkeypatch):
    from wheelvib.analysis.spectral import StreamingWelch
    from wheelvib.ride import ride

    calls = []
    update = StreamingWelch.update

    def failing(self, chunk):
        calls.append(len(chunk))
        if len(calls) == 3:
            raise FloatingPointError("segment 3 overflowed")
        update(self, chunk)

    monkeypatch.setattr(StreamingWelch, "update", failing)
    with pytest.raises(FloatingPointError, match="segment 3 overflowed"):
        ride(paper_model, "sine:f=2", 1.0, 12.0, dt_s=1e-3, summary_only=True,
             chunk_samples=1000, spectra=True, overlap=True)  # fmt: skip
    assert len(calls) == 3  # nothing after the failed call
    assert not _ours()


def test_a_failing_weighting_pass_raises_its_error_in_the_ride(paper_model, monkeypatch):
    """The deferred weighting (summary ride, overlap on): the pass's own exception reaches
    the caller, no pass runs after it, no thread is left."""
    from wheelvib.analysis.fused import FusedStream
    from wheelvib.ride import ride

    calls = []
    weigh = FusedStream._weigh

    def failing(self, buf, nrows, sf):
        calls.append(nrows)
        if len(calls) == 3:
            raise FloatingPointError("weighting pass 3 overflowed")
        weigh(self, buf, nrows, sf)

    monkeypatch.setattr(FusedStream, "_weigh", failing)
    with pytest.raises(FloatingPointError, match="weighting pass 3 overflowed"):
        ride(paper_model, "sine:f=2", 1.0, 12.0, dt_s=1e-3, summary_only=True,
             chunk_samples=1000, overlap=True)  # fmt: skip
    assert len(calls) == 3
    assert not _ours()


def test_cli_summary_ride_with_the_weighting_thread_is_the_one_thread_ride(capsys, monkeypatch):
    """What the README says: ``WHEELVIB_OVERLAP=1`` puts a CLI summary-only ride's weighting
    on the second thread (its passes run), with the same JSON as ``WHEELVIB_OVERLAP=0``."""
    import json

    from wheelvib.analysis import fused
    from wheelvib.cli import main

    calls = []
    weigh = fused.FusedStream._weigh

    def counted(self, *args):
        calls.append(threading.current_thread().name)
        return weigh(self, *args)

    monkeypatch.setattr(fused.FusedStream, "_weigh", counted)
    argv = ["ride", "--road", "sine:f=3", "--duration", "40", "--summary-only", "--json"]
    out = {}
    for env in ("0", "1"):
        monkeypatch.setenv(streaming.OVERLAP_ENV, env)
        calls.clear()
        assert main(argv) == 0
        out[env] = json.loads(capsys.readouterr().out)
        out[env].pop("provenance", None)
        assert bool(calls) is (env == "1"), calls[:3]
    assert out["0"] == out["1"]
    assert not _ours()
