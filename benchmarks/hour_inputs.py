"""The hour's inputs (task ``hour``, issue 24): a random road's inputs and summary ride of
10-60 min, timed as ``benchmarks/ride_paths.py``'s long rows and one ride at a time.

``PYTHONPATH=src python benchmarks/hour_inputs.py [--minutes 10 20 35 60] [--reps 3]
[--residues R] [--fft-workers W] [--bump-mib MIB] [--no-slopes] [--no-rides] [--json FILE]``

* the slopes: ``ride_paths.py``'s rows "long ride: inputs only / summary, random road,
  10-60 min" (the slope between a 10-min and a 60-min ride, median of ``--reps``), with the
  textbook loop timed after each repeat (the same statistic) and the ratio to it;
* the rides: one ride of each length (the seed paper's model, 1 m/s, 1 kHz, ``iso8608:B``,
  seed 1), the inputs alone (``RidePlan.road_chunks`` consumed) and
  ``wheelvib.ride(..., summary_only=True)``, timed whole (an upper bound of the margin),
  wall and CPU us/step, and the process's page faults (``ru_minflt``: pocketfft's work
  buffers are fresh pages on every call where glibc gives them back).

``--residues`` sets ``roads.SPLIT_RESIDUES`` and ``--fft-workers`` ``roads.FFT_WORKERS``
(to compare in one tree; main has no ``SPLIT_RESIDUES``: leave it unset there).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


def _faults() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, nargs="+", default=[10, 20, 35, 60])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--residues", type=int)
    ap.add_argument("--fft-workers", type=int)
    ap.add_argument(
        "--bump-mib",
        type=int,
        help="free a malloc'd array of this size first "
        "(glibc's dynamic mmap threshold raised to it; an experiment)",
    )
    ap.add_argument("--no-slopes", action="store_true")
    ap.add_argument("--no-rides", action="store_true")
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args()

    import peers
    import ride_paths

    import wheelvib as wv
    from wheelvib.excitation import roads
    from wheelvib.model import assemble
    from wheelvib.ride import plan_ride

    if args.residues is not None:
        roads.SPLIT_RESIDUES = args.residues
    if args.fft_workers is not None:
        roads.FFT_WORKERS = args.fft_workers
    print(f"wheelvib from {Path(wv.__file__).parent}; SPLIT_RESIDUES = "
          f"{getattr(roads, 'SPLIT_RESIDUES', '-')}, FFT_WORKERS = {roads.FFT_WORKERS}; "
          f"load {os.getloadavg()[0]:.2f}", flush=True)  # fmt: skip
    model = wv.default_model()
    if args.bump_mib:
        import numpy as np

        bump = np.empty(args.bump_mib << 20, np.uint8)
        del bump

    def inputs(T: float) -> None:
        plan = plan_ride(model, "iso8608:B", 1.0, T, seed=1, dt_s=1e-3, summary_only=True)
        for _ in plan.road_chunks():
            pass

    def summary(T: float) -> None:
        wv.ride(model, "iso8608:B", 1.0, T, dt_s=1e-3, summary_only=True, seed=1)

    summary(2.0)  # compile / cache load
    inputs(2.0)
    system = assemble(model)
    problems = {n: peers.make_problem(system, n) for n in (1_000, 4_000)}
    ref = (lambda n: peers.numpy_textbook(problems[n]), 1_000, 4_000)
    ref[0](1_000)
    out: dict = {"load_start": os.getloadavg()[0], "slopes": [], "rides": []}
    if not args.no_slopes:
        for name, func in (("inputs", inputs), ("summary", summary)):
            us, cpu, _, tb, tbc, *_ = ride_paths._slope(func, 600.0, 3600.0, args.reps, ref=ref)
            row = {"what": name, "us_per_step": us, "cpu_us_per_step": cpu,
                   "textbook_us_per_step": tb, "x_textbook": tb / us,
                   "cpu_x_textbook": tbc / cpu}  # fmt: skip
            out["slopes"].append(row)
            print(f"  slope 10-60 min, {name:8s} {us:6.3f} us/step (cpu {cpu:.3f}); textbook "
                  f"{tb:.1f}: {tb / us:5.0f}x (cpu {tbc / cpu:.0f}x)", flush=True)  # fmt: skip
    if not args.no_rides:
        for name, func in (("inputs", inputs), ("summary", summary)):
            for m in args.minutes:
                f0 = _faults()
                t0, c0 = time.perf_counter(), time.process_time()
                func(60.0 * m)
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0
                steps = 60_000.0 * m
                row = {"what": name, "minutes": m, "us_per_step": wall / steps * 1e6,
                       "cpu_us_per_step": cpu / steps * 1e6, "faults": _faults() - f0}  # fmt: skip
                out["rides"].append(row)
                print(f"  ride {m:4.4g} min, {name:8s} {row['us_per_step']:6.3f} us/step (cpu "
                      f"{row['cpu_us_per_step']:.3f}), {row['faults']} page faults",
                      flush=True)  # fmt: skip
    out["load_end"] = os.getloadavg()[0]
    print(
        f"  load {out['load_end']:.2f}; textbook (median of the slopes' repeats) "
        f"{statistics.median([r['textbook_us_per_step'] for r in out['slopes']] or [0]):.1f}"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
