"""Cost of an ISO 8608 random road's inputs (issue 24, task ``rnd``), us per time step.

``PYTHONPATH=src .venv/bin/python benchmarks/random_road.py [--quick]``

The ``ride_paths`` "inputs only" row (a plan's ``road_chunks`` consumed: the seed paper's
model, class B, 1 m/s, 1 kHz), at the margin between a 20 s and a 120 s ride, and its
parts: the profile (the seeded draws, coherence and line amplitudes) and the rest (the
footprint spectra, the whole period's transforms, the chunks); the inputs on one and two
threads (``roads.FFT_WORKERS``); and a 10-min ride per step (a period above
``RANDOM_WHOLE_MAX_POINTS``: the chirp-z blocks). Each figure: the best of the repeats of
each duration, differenced (the least disturbed by other jobs on a shared machine), wall
and CPU. Compare with main by running this script with main's sources on the path.
"""

from __future__ import annotations

import sys
import time

import wheelvib as wv
from wheelvib.excitation import roads, wheels
from wheelvib.ride import plan_ride


def _best(func, duration: float, reps: int) -> tuple[float, float]:
    wall, cpu = [], []
    for _ in range(reps):
        t, c = time.perf_counter(), time.process_time()
        func(duration)
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return min(wall), min(cpu)


def margin(func, d1: float, d2: float, reps: int) -> tuple[float, float]:
    """(wall, cpu) us per step between rides of d1 and d2 s at 1 kHz (best of ``reps``)."""
    func(2.0)
    a, b = _best(func, d1, reps), _best(func, d2, reps)
    per = (d2 - d1) * 1e3 / 1e6
    return (b[0] - a[0]) / per, (b[1] - a[1]) / per


def main(quick: bool = False) -> None:
    model = wv.default_model()
    layout = wheels.wheel_layout(model)
    reps = 3 if quick else 9
    d1, d2 = (5.0, 20.0) if quick else (20.0, 120.0)

    def inputs(duration: float) -> None:
        plan = plan_ride(model, "iso8608:B", 1.0, duration, seed=1, dt_s=1e-3, summary_only=True)
        for _ in plan.road_chunks():
            pass

    def profile(duration: float) -> None:
        wheels.iso8608_profile_for(model, "B", 1.0, duration, 1e-3, 1, None, 2.0,
                                   wheels.DEFAULT_BAND_HZ, "isotropic", layout=layout)  # fmt: skip

    workers = getattr(roads, "FFT_WORKERS", None)
    rows = [("profile (draws, coherence, amplitudes)", profile, d1, d2)]
    rows += [("inputs only, one thread", inputs, d1, d2)]
    if workers is not None:
        rows += [("inputs only, two threads", inputs, d1, d2)]
    if not quick:
        rows += [("inputs only, 10 min (chirp-z blocks), per step", inputs, 0.0, 600.0)]
    print(f"ISO 8608 B random road inputs, us/step (best of {reps}; wall, cpu):")
    for name, func, a, b in rows:
        if workers is not None:
            roads.FFT_WORKERS = 2 if "two threads" in name else 1
        if a == 0.0:
            func(2.0)
            w, c = _best(func, b, 3)
            w, c = w / (b * 1e-3), c / (b * 1e-3)
        else:
            w, c = margin(func, a, b, reps)
        print(f"  {name:48s} {w:7.4f} {c:7.4f}", flush=True)
    if workers is not None:
        roads.FFT_WORKERS = workers


if __name__ == "__main__":
    main("--quick" in sys.argv)
