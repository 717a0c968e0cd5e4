"""Long random rides (task ``long``, issue 24): us/step of 10-60 min ISO 8608 rides.

``PYTHONPATH=src python benchmarks/long_rides.py [--minutes 10 20 35 60] [--what inputs
summary memory] [--rss] [--json FILE]``

Each figure is one ride of the seed paper's model at 1 m/s and dt = 1 ms over ``iso8608:B``
(seed 1), timed whole (profile, set-up and every chunk: no differencing, so it is an upper
bound of the margin), divided by its steps:

* ``inputs``: the wheels' inputs alone, streamed (``RidePlan.road_chunks`` consumed);
* ``summary``: ``wheelvib.ride(..., summary_only=True)`` (the inputs included);
* ``memory``: ``wheelvib.ride(...)`` in memory (the record held; 1.8 GB at 1 h).

``--rss`` runs each ride in a fresh process under ``/usr/bin/time -v`` and reports its
peak resident memory (the process's import and compiled kernels included: compare with the
``--what none`` baseline). The textbook Newmark loop (``peers.numpy_textbook``) is timed in
the same process as ``benchmarks/ride_paths.py`` does (slope between 10,000 and 40,000
steps), and each row's ratio to it is printed.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


def one(what: str, minutes: float, whole_max: int | None = None) -> tuple[float, float]:
    """(wall, cpu) seconds of one ride (``whole_max``: ``RANDOM_WHOLE_MAX_POINTS`` set
    for it, to compare bounds in one tree)."""
    import wheelvib as wv
    from wheelvib.excitation import wheels
    from wheelvib.ride import plan_ride

    if whole_max is not None:
        wheels.RANDOM_WHOLE_MAX_POINTS = int(whole_max)

    model = wv.default_model()
    T = 60.0 * minutes
    t0, c0 = time.perf_counter(), time.process_time()
    if what == "inputs":
        plan = plan_ride(model, "iso8608:B", 1.0, T, seed=1, dt_s=1e-3, summary_only=True)
        for _ in plan.road_chunks():
            pass
    elif what == "summary":
        wv.ride(model, "iso8608:B", 1.0, T, dt_s=1e-3, summary_only=True, seed=1)
    elif what == "memory":
        wv.ride(model, "iso8608:B", 1.0, T, dt_s=1e-3, seed=1)
    elif what != "none":
        raise SystemExit(f"unknown --what {what!r}")
    return time.perf_counter() - t0, time.process_time() - c0


def textbook_us(reps: int = 3) -> tuple[float, float]:
    import peers

    import wheelvib as wv
    from wheelvib.model import assemble

    system = assemble(wv.default_model())
    probs = {n: peers.make_problem(system, n) for n in (10_000, 40_000)}
    wall, cpu = [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        peers.numpy_textbook(probs[10_000])
        t1, c1 = time.perf_counter(), time.process_time()
        peers.numpy_textbook(probs[40_000])
        t2, c2 = time.perf_counter(), time.process_time()
        wall.append(((t2 - t1) - (t1 - t0)) / 30_000 * 1e6)
        cpu.append(((c2 - c1) - (c1 - c0)) / 30_000 * 1e6)
    return statistics.median(wall), statistics.median(cpu)


def rss_mb(what: str, minutes: float, whole_max: int | None = None) -> float:
    """Peak RSS [MB] of one ride in a fresh process (``/usr/bin/time -v``)."""
    code = (
        f"import sys; sys.path.insert(0, {str(HERE)!r}); import long_rides; "
        f"long_rides.one('inputs', 0.05); long_rides.one({what!r}, {minutes!r}, {whole_max!r})"
    )
    out = subprocess.run(
        ["/usr/bin/time", "-v", sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=os.environ,
        check=True,
    ).stderr
    kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", out).group(1))
    return kb / 1024.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, nargs="+", default=[10, 20, 35, 60])
    ap.add_argument("--what", nargs="+", default=["inputs", "summary"])
    ap.add_argument("--rss", action="store_true", help="peak RSS in a fresh process")
    ap.add_argument("--whole-max", type=int, help="RANDOM_WHOLE_MAX_POINTS for the rides")
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args()
    import wheelvib
    from wheelvib.excitation import wheels

    if args.whole_max is not None:
        wheels.RANDOM_WHOLE_MAX_POINTS = args.whole_max

    print(f"wheelvib from {Path(wheelvib.__file__).parent}; RANDOM_WHOLE_MAX_POINTS = "
          f"{wheels.RANDOM_WHOLE_MAX_POINTS}", flush=True)  # fmt: skip
    one("summary", 0.05)  # compile / cache load
    tb, tb_cpu = textbook_us()
    print(f"textbook numpy loop {tb:.2f} us/step (cpu {tb_cpu:.2f})", flush=True)
    rows = []
    for what in args.what:
        for m in args.minutes:
            if args.rss:
                row = {"what": what, "minutes": m, "rss_mb": rss_mb(what, m, args.whole_max)}
                print(f"  {what:8s} {m:5.1f} min  peak RSS {row['rss_mb']:8.1f} MB", flush=True)
            else:
                wall, cpu = one(what, m)
                steps = 60_000.0 * m
                row = {"what": what, "minutes": m, "us_per_step": wall / steps * 1e6,
                       "cpu_us_per_step": cpu / steps * 1e6}  # fmt: skip
                row["textbook_over_this"] = tb / row["us_per_step"]
                row["cpu_textbook_over_this"] = tb_cpu / row["cpu_us_per_step"]
                print(
                    f"  {what:8s} {m:5.1f} min  {row['us_per_step']:7.3f} us/step (cpu "
                    f"{row['cpu_us_per_step']:.3f})  {row['textbook_over_this']:5.0f}x the "
                    f"textbook loop (cpu {row['cpu_textbook_over_this']:.0f}x)",
                    flush=True,
                )
            rows.append(row)
    if args.json:
        Path(args.json).write_text(json.dumps({"textbook_us_per_step": tb, "rows": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
