"""Long random rides (task ``long``, issue 24): the whole-period route's bound and memory.

Periods of at most ``RANDOM_WHOLE_MAX_POINTS`` grid points are streamed whole (one inverse
FFT per group, the in-memory route's numbers bit for bit: tests/test_ride_streaming.py,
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
from wheelvib.ride import iter_road_inputs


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
    (about 130 bytes a point), one just over it on the blocks; both within the command
    line's budget. A budget of less is refused with the estimate, before any allocation
    (``require_cost`` is called on the estimate only)."""
    spec = parse_road("iso8608:B")
    under = record_cost(model, spec, 1.0, 0.99 * RANDOM_WHOLE_MAX_POINTS * 1e-3, 1e-3,
                        summary_only=True)  # fmt: skip
    over = record_cost(model, spec, 1.0, 1.01 * RANDOM_WHOLE_MAX_POINTS * 1e-3, 1e-3,
                       summary_only=True)  # fmt: skip
    assert under.memory_bytes > 125.0 * 0.99 * RANDOM_WHOLE_MAX_POINTS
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
    """``roads._workers`` takes the one CPU count (``processes.available_cpus``: the
    affinity mask on Linux) and never asks for fewer than one thread."""
    cpus = available_cpus()
    assert cpus == len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else cpus
    assert roads._workers(10_000) == cpus
    assert roads._workers(0) == roads._workers(-3) == 1
    assert roads._workers(None) == min(roads.FFT_WORKERS, cpus)
