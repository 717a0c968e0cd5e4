"""The spectra's thread on a loaded machine (task ``loaded``, issue 24): the rule that gives
the Welch calls back to the kernel's thread when the second thread does not keep up
(:class:`wheelvib.analysis.streaming.Background` ``adapt``), and the CPU quota check of
:func:`wheelvib.analysis.streaming.default_overlap`. Bit for bit whichever way a ride runs."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest

from wheelvib.analysis import streaming
from wheelvib.analysis.streaming import Background


def _ours() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith("wheelvib-")]


def _clocks(wall, waited, ran, mine):
    return (wall, waited, ran, 0.0, mine, 0)


def test_starved_when_the_waits_cost_more_than_the_calls_in_place():
    starved = Background._starved
    w0 = _clocks(0.0, 0.0, 0.0, 0.0)
    # waited 0.5 s of 1 s; its share of a core while not waiting 0.4 / 0.5: 0.4 s > ran
    assert starved(w0, _clocks(1.0, 0.5, 0.3, 0.4))
    assert not starved(w0, _clocks(1.0, 0.5, 0.5, 0.4))  # the calls would cost as much
    # a loaded machine (the caller gets half a core) but hardly any wait: threads stay
    assert not starved(w0, _clocks(1.0, 0.02, 0.2, 0.49))
    # no wait, no time, no CPU: nothing to judge
    assert not starved(w0, _clocks(1.0, 0.0, 0.0, 0.5))
    assert not starved(w0, _clocks(0.0, 0.0, 0.0, 0.0))
    assert not starved(w0, _clocks(1.0, 1.0, 0.0, 0.0))


def test_a_starved_thread_gives_the_calls_back_in_order():
    """Calls that sleep in the thread (no CPU: ready but not running, what a taken core
    looks like) while the caller waits: after the first judged window the calls run in
    the caller's thread, none lost or reordered."""
    out, where = [], []
    main = threading.current_thread()

    def call(k):
        if threading.current_thread() is not main:
            time.sleep(0.005)
        out.append(k)
        where.append(threading.current_thread() is main)

    with Background(overlap=True, backlog=1, adapt=True) as side:
        for k in range(12):
            side.submit(call, k)
            sum(range(20_000))  # the caller's own work (CPU time)
    assert out == list(range(12))
    assert side.fell_back and side.overlap is False
    assert side.fell_back_after == 2 + streaming.ADAPT_WINDOW
    assert not any(where[: side.fell_back_after]) and all(where[side.fell_back_after :])
    assert not _ours()


def test_without_adapt_the_thread_stays():
    out = []

    def call(k):
        time.sleep(0.002)
        out.append(k)

    with Background(overlap=True, backlog=1) as side:
        for k in range(6):
            side.submit(call, k)
    assert out == list(range(6)) and not side.fell_back


@pytest.fixture(scope="module")
def rides(paper_model):
    """The same spectra ride (12 chunks, with and without contact) in one thread, in two
    threads, and forced to fall back to one thread after the first judged window."""
    from wheelvib.ride import ride

    def run(contact, overlap, force=False):
        starved = Background.__dict__["_starved"]
        if force:
            Background._starved = staticmethod(lambda w, n: True)
        try:
            return ride(paper_model, "sine:f=2", 1.0, 12.0, dt_s=1e-3, summary_only=True,
                        chunk_samples=1000, spectra=True, contact=contact,
                        overlap=overlap)  # fmt: skip
        finally:
            Background._starved = starved

    return {
        (c, how): run(c, how != "one", how == "fell back")
        for c in (None, "unilateral")
        for how in ("one", "threads", "fell back")
    }


@pytest.mark.parametrize("contact", [None, "unilateral"])
def test_a_ride_that_falls_back_equals_the_threaded_and_the_one_thread_ride(rides, contact):
    one = rides[(contact, "one")]
    for how in ("threads", "fell back"):
        got = rides[(contact, how)]
        np.testing.assert_array_equal(got.psd[0], one.psd[0])
        np.testing.assert_array_equal(got.psd[1], one.psd[1])
        assert got.to_dict() == one.to_dict()
    assert not _ours()


def test_the_ride_falls_back_when_forced(paper_model, monkeypatch):
    """The rule is wired into the spectra ride: with the judge forced, the later Welch
    calls run in the kernel's thread."""
    from wheelvib.analysis.spectral import StreamingWelch
    from wheelvib.ride import ride

    names = []
    update = StreamingWelch.update

    def seen(self, chunk):
        names.append(threading.current_thread() is threading.main_thread())
        update(self, chunk)

    monkeypatch.setattr(StreamingWelch, "update", seen)
    monkeypatch.setattr(Background, "_starved", staticmethod(lambda w, n: True))
    ride(paper_model, "sine:f=2", 1.0, 12.0, dt_s=1e-3, summary_only=True,
         chunk_samples=1000, spectra=True, overlap=True)  # fmt: skip
    k = 2 + streaming.ADAPT_WINDOW
    assert len(names) == 12
    assert not any(names[:k]) and all(names[k:])


def test_cpu_quota(monkeypatch, tmp_path):
    files = {}

    def fake_open(path, *a, **k):
        if path not in files:
            raise FileNotFoundError(path)
        p = tmp_path / "f"
        p.write_text(files[path])
        return open(p)  # noqa: SIM115 - the real open, returned to a with

    monkeypatch.setattr(streaming, "open", fake_open, raising=False)
    assert streaming.cpu_quota() == math.inf
    files["/sys/fs/cgroup/cpu.max"] = "max 100000\n"
    assert streaming.cpu_quota() == math.inf
    files["/sys/fs/cgroup/cpu.max"] = "150000 100000\n"
    assert streaming.cpu_quota() == 1.5
    del files["/sys/fs/cgroup/cpu.max"]
    files["/sys/fs/cgroup/cpu/cpu.cfs_quota_us"] = "-1\n"
    files["/sys/fs/cgroup/cpu/cpu.cfs_period_us"] = "100000\n"
    assert streaming.cpu_quota() == math.inf
    files["/sys/fs/cgroup/cpu/cpu.cfs_quota_us"] = "100000\n"
    assert streaming.cpu_quota() == 1.0
    # one CPU's quota on a two-core machine: no spectra thread by default
    monkeypatch.delenv(streaming.OVERLAP_ENV, raising=False)
    monkeypatch.setattr(streaming.multiprocessing, "parent_process", lambda: None)
    monkeypatch.setattr(streaming.os, "sched_getaffinity", lambda pid: {0, 1}, raising=False)
    assert streaming.default_overlap() is False
    files["/sys/fs/cgroup/cpu/cpu.cfs_quota_us"] = "200000\n"
    assert streaming.default_overlap() is True
