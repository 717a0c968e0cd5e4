"""Issue 24 benchmarks of the paths users run (``./dev bench --only calibrate cli_start
sweep_cli``): ratios within one run, because the machine may be shared.

1. ``calibrate``: one optimiser evaluation of the HERL 2014 training rides (5 rides of 4.9 s,
   unilateral contact) by prepared plans (``RidePlan.with_parameters``, the measured body
   only) against the earlier path, a whole ``ride()`` per ride judging every body; then
   ``wheelvib calibrate`` on the shipped file end to end (default parameters, both contact
   laws, leave-one-out) in a fresh process, and its values against the shipped preset
   ``paper13_herl2014``.
2. ``cli_start``: wall time of fresh processes: ``python -c pass`` (the interpreter alone),
   ``import wheelvib``, ``wheelvib --help``, and ``wheelvib modes`` on a second run (numba's
   cache warm); which heavy modules ``import wheelvib.cli`` loads (none expected).
3. ``sweep_cli``: ``wheelvib sweep`` of 1,000 configurations x 10 s over paving joints,
   ``--route time``, end to end from the command line (fresh process, workers as the CLI
   chooses), per configuration-step against the textbook Newmark loop timed in the same run.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RIDES = ROOT / "examples" / "data" / "herl2014_rides.csv"
#: ``wheelvib calibrate`` in ``--quick`` mode (CI's smoke run, .ci/run): the verb end to end
#: on the same file, one contact law, a few evaluations, no leave-one-out refits (the full
#: run, 2 laws to convergence, took 300 s of the quick run's 750 s at load 17 on 2 cores).
QUICK_CALIBRATE = ["--no-loo", "--contact", "unilateral", "--max-evaluations", "8"]
HEAVY = ("numba", "scipy.signal", "scipy.linalg", "matplotlib")


def _env() -> dict:
    import wheelvib

    src = str(Path(wheelvib.__file__).resolve().parents[1])
    return {**os.environ, "PYTHONPATH": src + os.pathsep + os.environ.get("PYTHONPATH", "")}


def _wall(args: list[str], repeat: int = 1, **kw) -> list[float]:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True, env=_env(), **kw)
        out.append(time.perf_counter() - t0)
    return out


def _children_cpu_s() -> float:
    """User + system CPU time of the waited-for child processes so far (a fresh process's
    CPU time is the difference around it: the figure a loaded machine distorts least; a
    worker pool's workers, grandchildren, are not in it)."""
    import resource

    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


# ----------------------------------------------------------------------------- calibrate
def _earlier_predictions(model, rides, seed: int = 1):
    """The predictions as they were made before issue 24: a whole ``ride()`` per ride,
    every body judged, then the logged record of the measured body."""
    from wheelvib.comfort.band_limited import record_as_logged
    from wheelvib.comfort.verdict import BodyVerdict
    from wheelvib.ride import ride

    out = []
    for r in rides:
        logged = r.sample_rate_hz is not None
        res = ride(model, r.road, r.speed_m_s, r.duration_s, seed=seed, route="time",
                   summary_only=not logged)  # fmt: skip
        v = res.bodies[r.body]
        if logged:
            acc = res.response.acceleration_m_s2[:, res.response.body(r.body)]
            rec, rate = record_as_logged(acc, 1.0 / res.dt_s, r.sample_rate_hz)
            v = BodyVerdict.from_record(rec, rate, res.weighting, band_limited=True)
        out.append((v.a_w_m_s2, v.vdv_m_s1_75))
    return out


def bench_calibrate(quick: bool) -> dict:
    from wheelvib.fitting.calibration import predict_planned, read_rides, ride_plans
    from wheelvib.model import default_model, read_model
    from wheelvib.model.topology import Unevenness

    rides = read_rides(RIDES)
    model = default_model().with_unevenness(Unevenness(1e-6, source="bench"))
    model = model.with_contact("unilateral")
    plans = ride_plans(model, rides)
    k = "k10.stiffness_n_per_m"
    trial = [{k: 3.0e4 * (1.0 + 1e-4 * i), "k11.stiffness_n_per_m": 3.0e4} for i in range(6)]
    reps = 3 if quick else 7
    earlier, planned = [], []
    same = 0.0
    for i in range(reps):
        values = trial[i % len(trial)]
        m = model.with_parameters(values)
        t0 = time.perf_counter()
        a = _earlier_predictions(m, rides)
        t1 = time.perf_counter()
        b = predict_planned([p.with_parameters(values) for p in plans], rides)
        t2 = time.perf_counter()
        earlier.append(t1 - t0)
        planned.append(t2 - t1)
        same = max(same, max(abs(x[0] / y.a_w_m_s2 - 1.0) for x, y in zip(a, b, strict=True)))
    out = {
        "evaluation_earlier_s": statistics.median(earlier),
        "evaluation_planned_s": statistics.median(planned),
        "evaluation_speedup": statistics.median(earlier) / statistics.median(planned),
        "evaluation_max_rel_diff": same,
    }
    with tempfile.TemporaryDirectory() as tmp:
        for label, extra in (("cli_default_s", []), ("cli_one_worker_s", ["--workers", "1"])):
            if quick and label == "cli_one_worker_s":
                continue
            args = [sys.executable, "-m", "wheelvib", "calibrate", str(RIDES), "--name",
                    "paper13_herl2014", "--out", f"{tmp}/{label}", "--json", *extra]  # fmt: skip
            if quick:  # a smoke run of the verb (CI's budget), not the target's run
                args += QUICK_CALIBRATE
            t0, c0 = time.perf_counter(), _children_cpu_s()
            run = subprocess.run(args, check=True, capture_output=True, text=True, env=_env())
            out[label] = time.perf_counter() - t0
            out[label.replace("_s", "_cpu_s")] = _children_cpu_s() - c0  # this process's
            data = json.loads(run.stdout)
        preset = read_model("paper13_herl2014")
        out["max_rel_diff_to_preset"] = max(
            abs(p["value"] / preset.get_parameter(p["name"].split("+")[0]) - 1.0)
            for p in data["parameters"]
        )  # not converged in the quick run: there it is only printed
        out["n_function_evaluations"] = data["n_function_evaluations"]
    out["leave_one_out"] = not quick
    out["cli_quick_arguments"] = QUICK_CALIBRATE if quick else []
    return out


# ----------------------------------------------------------------------------- cli start
def bench_cli_start(quick: bool) -> dict:
    py = sys.executable
    reps = 3 if quick else 7
    _wall([py, "-m", "wheelvib", "modes"])  # the first run fills numba's cache if needed
    rows = {
        "python -c pass": _wall([py, "-c", "pass"], reps),
        "python -c 'import wheelvib'": _wall([py, "-c", "import wheelvib"], reps),
        "wheelvib --help": _wall([py, "-m", "wheelvib", "--help"], reps),
        "wheelvib modes (second run)": _wall([py, "-m", "wheelvib", "modes"], reps),
    }
    probe = f"import sys, wheelvib.cli; print(','.join(m for m in {HEAVY!r} if m in sys.modules))"
    heavy = subprocess.run([py, "-c", probe], check=True, capture_output=True, text=True,
                           env=_env()).stdout.strip()  # fmt: skip
    return {
        "median_s": {k: statistics.median(v) for k, v in rows.items()},
        "repeats_s": rows,
        "heavy_modules_imported_by_cli": heavy,
    }


# ----------------------------------------------------------------------------- sweep
def bench_sweep_cli(quick: bool) -> dict:
    import peers
    import speed

    from wheelvib.model import assemble, default_model

    n = 200 if quick else 1000
    duration = 10.0
    args = [sys.executable, "-m", "wheelvib", "sweep",
            "--param", "k7.stiffness_n_per_m=1.5e4:8e4", "--param", "k7.damping_n_s_per_m=100:1500",
            "--sampling", "lhs", "--n", str(n), "--road", "joints:width=0.02,spacing=0.3",
            "--route", "time", "--duration", f"{duration:g}", "--output", "seat_a_w",
            "--output", "head_a_w", "--json"]  # fmt: skip
    walls, cpus = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(1 if quick else 2):
            c0 = _children_cpu_s()
            walls += _wall([*args, "--out", f"{tmp}/s{i}"])
            cpus.append(_children_cpu_s() - c0)
    system = assemble(default_model())
    tb, _, _ = speed._median_slope(
        lambda k: peers.numpy_textbook(peers.make_problem(system, k)),
        2_000 if quick else 10_000,
        6_000 if quick else 40_000,
        3,
    )
    steps = int(round(duration / 1e-3)) + 1
    wall = min(walls)
    per = wall / (n * steps) * 1e6
    # the steps the sweep computes: over joints the ride's default step is shorter than 1 ms
    # (ride_time_step: 40 samples across a 20 mm joint at 1 m/s, 0.5 ms), so each
    # configuration takes 20,001 steps, not the 10,001 of a 1 ms step counted above
    from wheelvib.ride import plan_ride

    plan = plan_ride(default_model(), "joints:width=0.02,spacing=0.3", 1.0, duration,
                     route="time", summary_only=True)  # fmt: skip
    computed = int(round(duration / plan.dt_s)) + 1
    per_computed = wall / (n * computed) * 1e6
    return {
        "n_config": n,
        "steps": steps,
        "dt_s": plan.dt_s,
        "steps_computed": computed,
        "us_per_computed_configuration_step": per_computed,
        "textbook_over_sweep_computed_steps": tb / per_computed,
        "wall_s": wall,
        "wall_s_repeats": walls,
        "cpu_s_repeats": cpus,  # user + system of the sweep's process (all its threads)
        "us_per_configuration_step": per,
        "textbook_us_per_step": tb,
        "textbook_over_sweep": tb / per,
    }


def report_lines(results: dict) -> list[str]:
    lines: list[str] = []
    if "calibrate" in results:
        c = results["calibrate"]
        lines.append(
            "\ncalibrate (HERL 2014 training rides): one evaluation "
            f"{c['evaluation_planned_s']:.3f} s by prepared plans vs "
            f"{c['evaluation_earlier_s']:.3f} s by whole rides "
            f"({c['evaluation_speedup']:.1f}x, max rel. diff {c['evaluation_max_rel_diff']:.1e}); "
            f"wheelvib calibrate end to end {c['cli_default_s']:.1f} s"
            + (
                f" ({c['cli_one_worker_s']:.1f} s with --workers 1)"
                if "cli_one_worker_s" in c
                else f" ({' '.join(c.get('cli_quick_arguments') or ['--no-loo'])}: a smoke run)"
            )  # fmt: skip
            + f" (target <= 20 s); values vs preset max rel. diff {c['max_rel_diff_to_preset']:.1e}"
            + (
                f"; CPU of the one-process run {c['cli_one_worker_cpu_s']:.1f} s"
                if "cli_one_worker_cpu_s" in c
                else ""
            )
        )
    if "cli_start" in results:
        s = results["cli_start"]
        lines.append("\nCLI start, fresh processes (median wall):")
        for k, v in s["median_s"].items():
            lines.append(f"  {k:32s} {v:6.3f} s")
        lines.append(
            "  targets: --help <= 0.3 s, modes <= 1 s; heavy modules imported by "
            f"wheelvib.cli: {s['heavy_modules_imported_by_cli'] or 'none'}"
        )
    if "sweep_cli" in results:
        w = results["sweep_cli"]
        lines.append(
            f"\nwheelvib sweep {w['n_config']} configurations x {w['steps']} steps over joints, "
            f"--route time, from the CLI: {w['wall_s']:.2f} s = "
            f"{w['us_per_configuration_step']:.3f} us per configuration-step, "
            f"{w['textbook_over_sweep']:.0f}x the textbook loop "
            f"({w['textbook_us_per_step']:.1f} us/step; target >= 100x); counting the "
            f"{w['steps_computed']} steps of dt = {w['dt_s'] * 1e3:g} ms each configuration "
            f"computes: {w['us_per_computed_configuration_step']:.3f} us, "
            f"{w['textbook_over_sweep_computed_steps']:.0f}x; CPU "
            + ", ".join(f"{c:.2f}" for c in w.get("cpu_s_repeats", []))
            + " s"
        )
    return lines


__all__ = ["bench_calibrate", "bench_cli_start", "bench_sweep_cli", "report_lines"]
