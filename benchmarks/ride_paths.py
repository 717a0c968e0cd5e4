"""Issue 24 figures: us/step at the margin of every ride path, against the textbook loop.

``python benchmarks/ride_paths.py [--quick]`` (also run by ``benchmarks/run.py`` as
``ride_paths``). Each path is :func:`wheelvib.ride` with ``summary_only=True`` (ISO 2631-1
Wk a_w, VDV, MTVV of every body, constant memory), the seed paper's model at dt = 1 ms:

* linear ride over a sine road, an ISO 8608 random road, paving joints, a curb and a
  smooth bump (the road's inputs included, as a user runs it), and for each road its
  inputs alone (``RidePlan.road_chunks`` consumed: the split of a ride's cost between the
  wheels' inputs and the dynamics and metrics), and the random road's between 9 and 11 min
  (inputs alone) and between 10 and 60 min (inputs alone and the summary ride; not with
  ``--quick``; the chirp-z blocks before task ``long``, the whole period since:
  ``RANDOM_WHOLE_MAX_POINTS``; the long rows are not the floor's ``summary, `` rows);
* the same sine ride under the unilateral contact law (``contact="unilateral"``; the tyres
  never lift off on this road, so every step pays the evaluation of the law), and the
  curb under it (the rear tyres lift off once: the law's correction runs);
* the sine ride with streamed spectra (``spectra=True``, what the web page's time route
  asks) and with contact and spectra together;
* the sine rides with the weighting's thread asked for (``overlap=True``: the weighting
  and metrics beside the step; not the default, which runs them in the kernel);
* the sine rides with spectra in one thread (``overlap=False``: the Welch segments not
  transformed beside the kernel; the other spectra rows use the default, the spectra's
  thread on two or more CPUs, which cuts wall time, not CPU time);
* the textbook Newmark loop (numpy, LU solve per step: ``peers.numpy_textbook``), timed
  after every repeat of every row (1,000 and 4,000 steps; 250 and 1,000 with ``--quick``).

Cost per step = slope between two ride durations (median of interleaved repeats), so
imports, compilation and set-up do not count. The machine is shared: compare the ratios
of one run (``textbook_over_this``, ``over_summary``), not seconds between runs. Each
row's ``textbook_over_this`` is the median of the textbook slopes timed between its own
repeats over the median of its slopes (the same statistic, the same minutes);
``textbook_us_per_step`` of the run is the median of all those textbook slopes.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

ROADS = {
    "sine": "sine:f=2",
    "random": "iso8608:B",
    "joints": "joints:width=0.02,spacing=0.3",
    "curb": "curb:height=0.03",
    "bump": "bump:height=0.02,length=0.3",
}
#: Row labels of the roads.
LABELS = {
    "sine": "sine road",
    "random": "random road (ISO 8608 B)",
    "joints": "paving joints",
    "curb": "curb 30 mm",
    "bump": "smooth bump 20 x 300 mm",
}


def _slope(func, d1: float, d2: float, reps: int, per: float = 1000.0, ref=None):
    """Median (wall, cpu) slope [us per step] between runs of length d1 and d2 (``per``
    steps per unit) and the wall repeats. The process CPU time is much less inflated by
    other jobs on shared cores than the wall clock (single-threaded paths).

    ``ref`` = (func, n1, n2): the textbook loop, timed the same way (slope between n1 and
    n2 steps) right after each repeat of ``func``, so that both figures of a row come from
    the same minutes; then also returns the reference's (wall, cpu) medians and repeats."""
    slopes, cpu, rslopes, rcpu = [], [], [], []
    for _ in range(reps):
        w, c = _pair(func, d1, d2, per)
        slopes.append(w)
        cpu.append(c)
        if ref is not None:
            w, c = _pair(ref[0], ref[1], ref[2], 1.0)
            rslopes.append(w)
            rcpu.append(c)
    out = statistics.median(slopes), statistics.median(cpu), slopes
    if ref is None:
        return out
    return (*out, statistics.median(rslopes), statistics.median(rcpu), rslopes, rcpu)


def _pair(func, d1: float, d2: float, per: float) -> tuple[float, float]:
    """One (wall, cpu) slope [us per step] of ``func`` between d1 and d2."""
    t0, c0 = time.perf_counter(), time.process_time()
    func(d1)
    t1, c1 = time.perf_counter(), time.process_time()
    func(d2)
    t2, c2 = time.perf_counter(), time.process_time()
    wall = ((t2 - t1) - (t1 - t0)) / ((d2 - d1) * per) * 1e6
    return wall, ((c2 - c1) - (c1 - c0)) / ((d2 - d1) * per) * 1e6


def bench_ride_paths(quick: bool) -> dict:
    import peers

    import wheelvib as wv
    from wheelvib.model import assemble
    from wheelvib.ride import plan_ride

    model = wv.default_model()
    system = assemble(model)
    reps = 3 if quick else 5
    d1, d2 = (5.0, 20.0) if quick else (20.0, 120.0)

    def path(road: str, **kw):
        def run(duration: float) -> None:
            wv.ride(model, road, 1.0, duration, dt_s=1e-3, summary_only=True, seed=1, **kw)

        return run

    def inputs(road: str):
        def run(duration: float) -> None:
            plan = plan_ride(model, road, 1.0, duration, seed=1, dt_s=1e-3, summary_only=True)
            for _ in plan.road_chunks():
                pass

        return run

    # a curb or a bump is one event: its default duration is the traversal + 3 s; here
    # every road is ridden for the same durations (level road after the event)
    paths = [(f"summary, {LABELS[k]}", path(ROADS[k])) for k in ROADS]
    paths += [
        ("contact (unilateral), sine road", path(ROADS["sine"], contact="unilateral")),
        ("contact (unilateral), curb 30 mm", path(ROADS["curb"], contact="unilateral")),
        ("spectra, sine road", path(ROADS["sine"], spectra=True)),
        ("contact + spectra, sine road", path(ROADS["sine"], contact="unilateral", spectra=True)),
        # the weighting's thread, asked for (overlap=True; not the default)
        ("weighting thread: summary, sine road", path(ROADS["sine"], overlap=True)),
        (
            "weighting thread: contact (unilateral), sine road",
            path(ROADS["sine"], contact="unilateral", overlap=True),
        ),
        # the spectra rides without the second thread (overlap=False): wall = CPU
        ("one thread: spectra, sine road", path(ROADS["sine"], spectra=True, overlap=False)),
        (
            "one thread: contact + spectra, sine road",
            path(ROADS["sine"], contact="unilateral", spectra=True, overlap=False),
        ),
    ]
    paths += [(f"inputs only, {LABELS[k]}", inputs(ROADS[k])) for k in ROADS]
    if not quick:  # periods of 0.54-0.66 M points: evaluated whole since task `long`
        paths.append(("inputs only, random road, 9-11 min", inputs(ROADS["random"]), 540, 660))
        # 10 min to 1 h (task `long`): the whole period's transform is not linear in the
        # period (its cost a point depends on the length's factors: 9-11 min differences
        # one length against another), so the long rows take the slope over 10-60 min
        paths.append(
            ("long ride: inputs only, random road, 10-60 min", inputs(ROADS["random"]), 600, 3600)
        )
        paths.append(
            ("long ride: summary, random road, 10-60 min", path(ROADS["random"]), 600, 3600)
        )
    # the textbook loop is timed after every repeat of every row (interleaved, the same
    # statistic: median of the slopes), and each row's ratio is taken against the textbook
    # repeats of its own minutes: on a loaded machine (other jobs coming and going) a
    # textbook figure timed once at the end was measured under other conditions than the
    # rows (docs/performance.md, "Loaded machine (`loaded`)")
    n1, n2 = (250, 1_000) if quick else (1_000, 4_000)
    problems = {n: peers.make_problem(system, n) for n in (n1, n2)}
    ref = (lambda n: peers.numpy_textbook(problems[n]), n1, n2)
    ref[0](n1)  # first call: scipy's LU imported, caches warm
    rows, tb_wall, tb_cpu = [], [], []
    for name, func, *durations in paths:
        func(2.0)  # compile / cache load, first touch
        us, cpu, repeats, tb, tbc, tbs, tbcs = _slope(func, *(durations or (d1, d2)), reps, ref=ref)
        tb_wall += tbs
        tb_cpu += tbcs
        rows.append({
            "name": name, "us_per_step": us, "cpu_us_per_step": cpu, "repeats": repeats,
            "textbook_us_per_step": tb, "textbook_cpu_us_per_step": tbc,
        })  # fmt: skip
        print(f"  {name:42s} {us:8.3f} us/step (cpu {cpu:.3f}; textbook {tb:.1f})", flush=True)
    textbook, textbook_cpu = statistics.median(tb_wall), statistics.median(tb_cpu)
    print(f"  {'textbook numpy loop':42s} {textbook:8.3f} us/step (cpu {textbook_cpu:.3f})")
    base, base_cpu = rows[0]["us_per_step"], rows[0]["cpu_us_per_step"]
    for r in rows:
        r["textbook_over_this"] = r["textbook_us_per_step"] / r["us_per_step"]
        r["over_summary"] = r["us_per_step"] / base
        r["extra_us_per_step"] = r["us_per_step"] - base  # what the path adds per step
        r["cpu_textbook_over_this"] = r["textbook_cpu_us_per_step"] / r["cpu_us_per_step"]
        r["cpu_over_summary"] = r["cpu_us_per_step"] / base_cpu
    return {
        "rows": rows,
        "textbook_us_per_step": textbook,
        "textbook_cpu_us_per_step": textbook_cpu,
        "durations_s": [d1, d2],
        "textbook_steps": [n1, n2],
        "load_average_end": list(os.getloadavg()),
    }


def report_lines(res: dict) -> list[str]:
    out = ["ride paths (wheelvib.ride summary_only, 13 DOF, 1 kHz; margin per step):"]
    for r in res["rows"]:
        out.append(
            f"  {r['name']:42s} {r['us_per_step']:8.3f} us/step (cpu {r['cpu_us_per_step']:.3f})"
            f"  {r['over_summary']:5.2f}x summary (cpu {r['cpu_over_summary']:.2f}x)  "
            f"{r['textbook_over_this']:6.0f}x the textbook loop (cpu "
            f"{r['cpu_textbook_over_this']:.0f}x)"
        )
    out.append(
        f"  textbook numpy loop {res['textbook_us_per_step']:.2f} us/step "
        f"(cpu {res['textbook_cpu_us_per_step']:.2f})"
    )
    out.extend(floor_lines(res))
    return out


#: Issue 24 floors: a summary-only ride (any road, its inputs included) [us/step], and the
#: contact and spectra rides relative to it.
SUMMARY_FLOOR_US = 0.15
OTHER_OVER_SUMMARY = 1.5
#: ... and every ride path against the textbook loop (the inputs-only rows are not rides).
RIDE_OVER_TEXTBOOK = 100.0


def floor_lines(res: dict) -> list[str]:
    """The issue 24 per-step floors against this run's figures (wall and CPU)."""
    rows = {r["name"]: r for r in res["rows"]}
    out = []
    for key in ("us_per_step", "cpu_us_per_step"):
        summ = [r[key] for n, r in rows.items() if n.startswith("summary, ")]
        worst = max(summ)
        base = rows[f"summary, {LABELS['sine']}"][key]
        others = [
            rows[n][key] / base
            for n in rows
            if n.startswith(("contact", "spectra")) and not n.startswith("contact + spectra")
        ]
        ok = "ok" if worst <= SUMMARY_FLOOR_US else "no"
        ok2 = "ok" if others and max(others) <= OTHER_OVER_SUMMARY else "no"
        label = "wall" if key == "us_per_step" else "cpu "
        out.append(
            f"  floor ({label}): summary-only ride (2-min rides; the long rides are judged by "
            f"the 100x floor) <= {SUMMARY_FLOOR_US} us/step on every road: "
            f"worst {worst:.3f} {ok}; contact, spectra <= {OTHER_OVER_SUMMARY}x the sine "
            f"summary: worst {max(others) if others else float('nan'):.2f}x {ok2}"
        )
    # every ride path (not the inputs-only rows) >= 100x the textbook loop of its minutes
    for key, label in (("textbook_over_this", "wall"), ("cpu_textbook_over_this", "cpu ")):
        worst = min(rows.values(), key=lambda r, k=key: r[k] if "inputs" not in r["name"] else 1e9)
        ok = "ok" if worst[key] >= RIDE_OVER_TEXTBOOK else "no"
        out.append(
            f"  floor ({label}): every ride path >= {RIDE_OVER_TEXTBOOK:g}x the textbook loop: "
            f"lowest {worst[key]:.0f}x ({worst['name']}) {ok}"
        )
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args()
    res = bench_ride_paths(args.quick)
    print("\n".join(report_lines(res)))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
