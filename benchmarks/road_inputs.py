"""Cost of the wheels' inputs over joints and events (issue 24), before and after exact edges.

``.venv/bin/python benchmarks/road_inputs.py [--quick]``

In one process, on paper13 at 1 kHz (60 s rides), the best of 7 interleaved repeats:

* inputs only, us per time step: the former route (a 0.5 mm road grid and the enveloping
  kernel per chunk, ``wheels.iter_spatial_inputs``), kept for smooth shapes, against the
  exact-edge route (``wheels._EdgePlan``: each wheel's centre path in closed form at its
  exact position), for paving joints, a curb, a drop and a threshold; a sine, an
  ISO 8608 road and a smooth bump (the grid route, level stretches skipped) for reference;
* a summary-only ride with ISO metrics (``ride(..., summary_only=True)``), marginal us per
  step between 20 s and 120 s, over a sine, joints, a curb and a random road.

The machine is shared: compare ratios within one run.
"""

from __future__ import annotations

import sys
import time

from wheelvib.excitation import wheels as W
from wheelvib.excitation.road_spec import iter_road_inputs, parse_road, road_event
from wheelvib.excitation.sines import sine_chunks
from wheelvib.model.io import read_model
from wheelvib.ride import ride

J = "joints:width=0.02032,spacing=0.3048,depth=0.019,at=0.3048"
EVENTS = {
    "joints 20.32 mm / 304.8 mm": J,
    "curb 30 mm": "curb:height=0.03,at=0.5",
    "drop 50 mm": "drop:height=0.05",
    "threshold 20 x 50 mm": "threshold:height=0.02,length=0.05",
}


def main(quick: bool = False) -> None:
    model = read_model("paper13")
    dt, v, T = 1e-3, 1.0, 20.0 if quick else 60.0
    n = int(round(T / dt)) + 1
    reps = 3 if quick else 7

    def consume(make):
        best = 1e9
        for _ in range(reps):
            t = time.perf_counter()
            for _chunk in make():
                pass
            best = min(best, time.perf_counter() - t)
        return best / n * 1e6

    print(f"inputs only, us/step (best of {reps}, {T:g} s at 1 ms, paper13):")
    for name, s in EVENTS.items():
        ev = road_event(parse_road(s))
        heights, smooth, desc, _ = W._check_events(model, [ev])
        grid = consume(
            lambda h=heights, s=smooth, d=desc: W.iter_spatial_inputs(model, h, v, T, dt, s, d)
        )
        exact = consume(lambda e=ev: W.iter_event_inputs(model, [e], v, T, dt))
        print(f"  {name:28s} grid (before) {grid:7.4f}  exact (after) {exact:7.4f}  "
              f"ratio {grid / exact:5.1f}")  # fmt: skip
    sine = consume(lambda: sine_chunks(model, 3.0, T, dt, 16384))
    rnd = consume(lambda: iter_road_inputs(model, "iso8608:C", v, T, dt, seed=1))
    bump = consume(lambda: iter_road_inputs(model, "bump:height=0.02,length=0.3", v, T, dt))
    print(f"  {'sine 3 Hz':28s} {sine:7.4f}\n  {'iso8608:C':28s} {rnd:7.4f}\n"
          f"  {'bump 20 x 300 mm (grid)':28s} {bump:7.4f}")  # fmt: skip

    def ride_cost(road):
        lengths = (10.0, 40.0) if quick else (20.0, 120.0)
        best = {}
        for Tr in lengths:
            best[Tr] = min(
                _timed(lambda: ride(model, road, 1.0, duration_s=Tr, dt_s=dt, summary_only=True))  # noqa: B023
                for _ in range(3 if quick else 5)
            )
        return (best[lengths[1]] - best[lengths[0]]) / ((lengths[1] - lengths[0]) / dt) * 1e6

    for road in ("sine:f=3", J):
        ride(model, road, 1.0, duration_s=2.0, summary_only=True)
    print("summary-only ride with ISO metrics, marginal us/step (dt 1 ms, paper13):")
    for name, road in (("sine 3 Hz", "sine:f=3"), ("joints", J), ("curb", EVENTS["curb 30 mm"]),
                       ("iso8608:C", "iso8608:C")):  # fmt: skip
        print(f"  {name:12s} {ride_cost(road):.4f}")


def _timed(f) -> float:
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


if __name__ == "__main__":
    main("--quick" in sys.argv)
