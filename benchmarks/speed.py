"""Issue 12 figures for ``benchmarks/run.py``: per-step cost of every path, ride-length
scaling of the road inputs, the batch time route against loops of single rides.

Every timing is the median of repeats, interleaved where two lengths give a slope, because
the two cores are shared with other jobs.
"""

from __future__ import annotations

import contextlib
import io
import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np


def _median_slope(func, n1: int, n2: int, reps: int) -> tuple[float, list[float], float]:
    """Median over ``reps`` of (t(n2) - t(n1)) / (n2 - n1) [us per unit], wall clock; the
    repeats; and the same slope in process CPU time (all threads), which other jobs on the
    shared cores inflate much less than the wall clock."""
    slopes, cpu = [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        func(n1)
        t1, c1 = time.perf_counter(), time.process_time()
        func(n2)
        t2, c2 = time.perf_counter(), time.process_time()
        slopes.append(((t2 - t1) - (t1 - t0)) / (n2 - n1) * 1e6)
        cpu.append(((c2 - c1) - (c1 - c0)) / (n2 - n1) * 1e6)
    return statistics.median(slopes), slopes, statistics.median(cpu)


#: Issue 24 floors: the batch kernel [us per configuration-step] and the latency chain of
#: one 13-DOF step (predict -> solve -> correct -> next predict) [us per step].
BATCH_FLOOR_US = 0.05
STEP_FLOOR_US = (0.03, 0.05)


# ----------------------------------------------------------------------------- paths
def _cli_simulate(duration_s: float) -> dict:
    from wheelvib.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(
            [
                "simulate",
                "--sine",
                "2",
                "--duration",
                repr(duration_s),
                "--dt",
                "0.001",
                "--summary-only",
                "--json",
            ]
        )
    if code != 0:
        raise RuntimeError(f"wheelvib simulate failed with exit code {code}")
    return json.loads(buf.getvalue())


def bench_paths(quick: bool) -> dict:
    """us/step of each way of running the 13-DOF model at 1 kHz, in one process."""
    import peers

    from wheelvib.analysis import batch, batch_time, fast, fused, streaming
    from wheelvib.excitation.base import WheelInputs
    from wheelvib.model import assemble, default_model

    model = default_model()
    system = assemble(model)
    fast.first_call_seconds()
    reps = 3 if quick else 5
    big = (100_000, 400_000) if quick else (500_000, 2_000_000)
    slow = (2_000, 6_000) if quick else (10_000, 40_000)
    problems: dict[int, peers.Problem] = {}

    def problem(n: int) -> peers.Problem:
        if n not in problems:
            problems[n] = peers.make_problem(system, n)
        return problems[n]

    chunk_cache: dict[int, list] = {}

    def chunks(n: int) -> list:
        if n not in chunk_cache:
            p = problem(n)
            inp = WheelInputs(
                p.dt * np.arange(n), p.y0, p.y0dot, system.input_names, "1 - cos 5 Hz"
            )
            chunk_cache[n] = list(streaming.split_inputs(inp))
        return chunk_cache[n]

    def unfused(n: int) -> None:
        streaming.simulate_stream(
            system,
            chunks(n),
            consumers={
                "p": streaming.PeakRmsConsumer(system.body_names),
                "c": streaming.ComfortConsumer(system.body_names, 1000.0, "Wk"),
            },
            check=False,
            fused=False,
        )

    n_cfg = 64 if quick else 256
    rng = np.random.default_rng(0)
    stack = batch.stack_systems(
        model,
        {
            "k7.stiffness_n_per_m": rng.uniform(1.5e4, 8e4, n_cfg),
            "k7.damping_n_s_per_m": rng.uniform(100.0, 1500.0, n_cfg),
        },
    )
    prealloc = peers.PreallocatedKernel()
    rows = []

    def with_outputs(n: int) -> None:
        peers.wheelvib_fast(problem(n))

    def compute_only(n: int) -> None:
        prealloc(problem(n))

    def fused_only(n: int) -> None:
        fused.fused_summary(system, chunks(n), check=False)

    def batched(n: int) -> None:
        batch_time.batch_ride_metrics(stack, chunks(n), check=False)

    def textbook(n: int) -> None:
        peers.numpy_textbook(problem(n))

    batch_lengths = (2_000, 8_000) if quick else (5_000, 20_000)
    candidates = [
        ("kernel, all outputs stored (newmark_fast)", with_outputs, big, 1),
        ("kernel, compute only (outputs preallocated)", compute_only, big, 1),
        ("fused summary-only (fused_summary, Wk + all metrics)", fused_only, big, 1),
        ("streaming unfused (simulate_stream fused=False)", unfused, big, 1),
        (f"batch, per configuration-step (B = {n_cfg})", batched, batch_lengths, n_cfg),
        ("textbook numpy loop (LU solve per step)", textbook, slow, 1),
    ]
    for name, func, (n1, n2), per in candidates:
        func(n2)  # warm-up: compilation, first touch of memory
        us, repeats, cpu = _median_slope(func, n1, n2, reps)
        rows.append(
            {
                "name": name,
                "us_per_step": us / per,
                "us_per_step_repeats": [r / per for r in repeats],
                "cpu_us_per_step": cpu / per,
                "lengths": [n1, n2],
                "configurations": per,
            }
        )
        print(f"  {name:55s} {us / per:9.3f} us/step (cpu {cpu / per:.3f})", flush=True)
    # the CLI of the issue: process-internal slope between two durations
    d1, d2 = (60.0, 360.0) if quick else (600.0, 3600.0)
    _cli_simulate(2.0)
    cli_slopes, cli_cpu = [], []
    out: dict = {}
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        _cli_simulate(d1)
        t1, c1 = time.perf_counter(), time.process_time()
        out = _cli_simulate(d2)
        t2, c2 = time.perf_counter(), time.process_time()
        cli_slopes.append(((t2 - t1) - (t1 - t0)) / ((d2 - d1) * 1000.0) * 1e6)
        cli_cpu.append(((c2 - c1) - (c1 - c0)) / ((d2 - d1) * 1000.0) * 1e6)
    cli = statistics.median(cli_slopes)
    rows.append(
        {
            "name": "CLI simulate --sine 2 --dt 0.001 --summary-only --json (in process)",
            "us_per_step": cli,
            "us_per_step_repeats": cli_slopes,
            "cpu_us_per_step": statistics.median(cli_cpu),
            "lengths": [d1, d2],
            "configurations": 1,
        }
    )
    print(
        f"  {'CLI simulate --summary-only (margin)':55s} {cli:9.3f} us/step "
        f"(cpu {statistics.median(cli_cpu):.3f})",
        flush=True,
    )
    textbook = rows[5]["us_per_step"]
    for r in rows:
        r["textbook_over_this"] = textbook / r["us_per_step"]
    # agreement of the fused and unfused paths on the longest record timed
    n = big[0]
    a = fused.fused_summary(system, chunks(n), check=False).bodies()
    b = streaming.simulate_summary(system, chunks(n), fused=False)["bodies"]
    diff = max(abs(a[k][m] / b[k][m] - 1.0) for k in b for m in b[k] if b[k][m] != 0.0)
    return {
        "rows": rows,
        "cli_durations_s": [d1, d2],
        "cli_head": {k: v for k, v in out["bodies"]["head"].items() if k.endswith(("s2", "75"))},
        "fused_vs_unfused_max_rel_diff": diff,
    }


# ----------------------------------------------------------------------------- scaling
def _write_profile(path: Path, length_m: float) -> None:
    """An ISO 8608 class C profile at 5 mm spacing, 0.05-50 cycles/m (a measured-profile
    stand-in, like the `wheelvib road` output)."""
    from wheelvib.excitation.roads import class_value_m3, generate_profile
    from wheelvib.io import write_csv

    prof = generate_profile(
        class_value_m3("C"), length_m, 0.005, seed=1, band_cycles_per_m=(0.05, 50.0)
    )
    h, _ = prof.sample(0.0, 0)
    x = prof.dx_m * np.arange(h.size)
    write_csv(path, {"distance_m": x, "height_m": h})


def bench_scaling(quick: bool) -> dict:
    """Cost of the road inputs and of a summary-only ride against ride length and speed."""
    from wheelvib.excitation import enveloping
    from wheelvib.excitation.wheels import delay_time_step
    from wheelvib.model import default_model
    from wheelvib.ride import iter_road_inputs, ride

    model = default_model()
    lengths = (10.0, 30.0, 100.0) if quick else (10.0, 30.0, 100.0, 300.0, 1000.0)
    speeds = (0.1, 0.3, 1.0)
    tmp = tempfile.TemporaryDirectory(prefix="wheelvib-bench-")
    prof = Path(tmp.name) / "profile.csv"
    _write_profile(prof, max(lengths) + 2.0)
    roads = {
        "measured profile (ISO C, 5 mm)": f"profile:{prof}",
        "paving joints 20 mm / 0.3 m": "joints:width=0.02,spacing=0.3",
        "bump 20 mm x 0.1 m": "bump:height=0.02,length=0.1",
    }
    list(iter_road_inputs(model, roads["paving joints 20 mm / 0.3 m"], 1.0, 1.0, 1e-3))
    rows = []
    for label, road in roads.items():
        for v in speeds:
            dt = delay_time_step(model, v, 1e-3)
            for L in lengths:
                duration = L / v
                t0 = time.perf_counter()
                n = sum(c.n_samples for c in iter_road_inputs(model, road, v, duration, dt))
                t_in = time.perf_counter() - t0
                t0 = time.perf_counter()
                ride(model, road, v, duration, summary_only=True)
                t_ride = time.perf_counter() - t0
                rows.append(
                    {
                        "road": label,
                        "speed_m_s": v,
                        "length_m": L,
                        "samples": n,
                        "inputs_s": t_in,
                        "ride_s": t_ride,
                        "inputs_us_per_sample": t_in / n * 1e6,
                        "ride_us_per_sample": t_ride / n * 1e6,
                    }
                )
                print(
                    f"  {label:32s} v={v:3.1f} L={L:6.0f} m: inputs {t_in:7.2f} s, "
                    f"ride {t_ride:7.2f} s ({t_ride / n * 1e6:5.2f} us/sample)",
                    flush=True,
                )
    # the envelope itself, before (numpy scan over every offset) and after, per grid point
    env = []
    x_len = 2.0
    xs = np.arange(0.0, x_len + 0.01, 0.005)
    hs = np.random.default_rng(2).normal(0.0, 2e-3, xs.size)
    for v in speeds:
        step = v * delay_time_step(model, v, 1e-3)
        sub = max(1, int(np.ceil(step / (0.0635 / 50.0) - 1e-9)))  # the ride's grid rule
        sub = max(sub, int(np.ceil(step / 5e-4 - 1e-9)))
        dx = step / sub
        h = np.interp(dx * np.arange(int(x_len / dx)), xs, hs)
        m = int(np.floor(0.305 / dx + 1e-9))
        t0 = time.perf_counter()
        enveloping._envelope_reference(h, dx, 0.305, m)
        t_old = time.perf_counter() - t0
        enveloping.envelope(h, dx, 0.305)
        t0 = time.perf_counter()
        enveloping.envelope(h, dx, 0.305)
        t_new = time.perf_counter() - t0
        env.append(
            {
                "speed_m_s": v,
                "dx_m": dx,
                "offsets": 2 * m,
                "scan_us_per_point": t_old / h.size * 1e6,
                "branch_and_bound_us_per_point": t_new / h.size * 1e6,
            }
        )
    tmp.cleanup()
    return {"rows": rows, "envelope_rear_wheel": env, "lengths_m": list(lengths)}


# ----------------------------------------------------------------------------- batch
def _batch_time_split(stack, chunks, cs: int, reps: int = 3) -> dict:
    """Where ``batch_ride_metrics``'s time goes (us per configuration-step, 13 bodies
    weighted, median of ``reps``): the whole call, the lanes kernel alone on all threads
    and on one (``numba.set_num_threads(1)``; wall and CPU), and the rest (maps, initial
    state, time-step check, metrics: the call minus the kernel). The kernel is timed by
    wrapping ``_LaneRun.advance`` (the call that runs it) for the duration of the calls."""
    from wheelvib.analysis import batch_time

    try:
        import numba
    except ImportError:  # pragma: no cover - the pure-Python fallback: no threads to split
        numba = None
    orig = batch_time._LaneRun.advance
    kernel: list[tuple[float, float]] = []

    def timed_advance(self, *args):
        t0, c0 = time.perf_counter(), time.process_time()
        orig(self, *args)
        kernel.append((time.perf_counter() - t0, time.process_time() - c0))

    rows: dict[str, list[float]] = {}
    batch_time._LaneRun.advance = timed_advance
    try:
        for _ in range(reps):
            for threads in ("all", "one"):
                old = numba.get_num_threads() if numba else 1
                if numba and threads == "one":
                    numba.set_num_threads(1)
                kernel.clear()
                t0, c0 = time.perf_counter(), time.process_time()
                batch_time.batch_ride_metrics(stack, chunks, x0="static")
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0
                if numba:
                    numba.set_num_threads(old)
                kw, kc = (sum(k[i] for k in kernel) for i in (0, 1))
                for key, val in (
                    (f"total_wall_{threads}", wall),
                    (f"total_cpu_{threads}", cpu),
                    (f"kernel_wall_{threads}", kw),
                    (f"kernel_cpu_{threads}", kc),
                    (f"outside_kernel_wall_{threads}", wall - kw),
                ):
                    rows.setdefault(key, []).append(val / cs * 1e6)
    finally:
        batch_time._LaneRun.advance = orig
    out = {k: statistics.median(v) for k, v in rows.items()}
    out["threads"] = numba.get_num_threads() if numba else 1
    return out


def bench_batch_time(quick: bool) -> dict:
    """B configurations x 10 s at 1 kHz over paving joints in one call, against loops."""
    import peers

    from wheelvib.analysis import batch, batch_time, fused
    from wheelvib.model import assemble, default_model
    from wheelvib.ride import iter_road_inputs, ride

    model = default_model()
    road = "joints:width=0.02,spacing=0.3"
    n_cfg = 200 if quick else 1000
    n_loop = 5 if quick else 20
    rng = np.random.default_rng(1)
    k7 = rng.uniform(1.5e4, 8e4, n_cfg)
    c7 = rng.uniform(100.0, 1500.0, n_cfg)
    stack = batch.stack_systems(model, {"k7.stiffness_n_per_m": k7, "k7.damping_n_s_per_m": c7})
    t0 = time.perf_counter()
    chunks = list(iter_road_inputs(model, road, 1.0, 10.0, 1e-3))
    t_road = time.perf_counter() - t0
    n = sum(c.n_samples for c in chunks)
    # the layouts interleaved, so that a shared machine's load hits them alike: the
    # default (layout="auto": the sparse factor's 64 configuration lanes for these 1,000),
    # the dense configuration lanes, body lanes (each configuration by the single-run
    # fused kernel), and the default and dense lanes weighting two bodies (what the
    # sweep's seat_a_w/head_a_w outputs need)
    variants = {
        "default": {},
        "lanes": {"layout": "lanes"},
        "bodies": {"layout": "bodies"},
        "two_bodies": {"bodies": ["seat", "head"]},
        "lanes_two_bodies": {"layout": "lanes", "bodies": ["seat", "head"]},
        # what `wheelvib sweep --output seat_a_w --output head_a_w` runs: two bodies
        # weighted, no unweighted statistics (design.sweep._batch_time_outputs)
        "sweep_kernel": {"bodies": ["seat", "head"], "unweighted_bodies": []},
    }
    for kw in variants.values():  # compile / cache load
        batch_time.batch_ride_metrics(stack, chunks[:1], x0="static", **kw)
    runs: dict[str, list[float]] = {k: [] for k in variants}
    for _ in range(3):
        for name, kw in variants.items():
            t0 = time.perf_counter()
            out = batch_time.batch_ride_metrics(stack, chunks, x0="static", **kw)
            runs[name].append(time.perf_counter() - t0)
            if name == "default":
                res = out
    times = runs["default"]
    t_batch = statistics.median(times)
    t_variant = {k: statistics.median(v) for k, v in runs.items()}
    # Python loops over single runs of the same configurations
    idx = np.linspace(0, n_cfg - 1, n_loop).astype(int)
    models = [
        model.with_parameters({"k7.stiffness_n_per_m": k7[i], "k7.damping_n_s_per_m": c7[i]})
        for i in idx
    ]
    # the batch's 1 ms step (a ride over joints defaults to a finer one: ride_time_step)
    ride(models[0], road, 1.0, 10.0, dt_s=1e-3, summary_only=True)
    t0 = time.perf_counter()
    rides = [ride(m, road, 1.0, 10.0, dt_s=1e-3, summary_only=True) for m in models]
    t_rides = (time.perf_counter() - t0) / n_loop
    systems = [assemble(m) for m in models]
    t0 = time.perf_counter()
    for s in systems:
        x0 = np.linalg.solve(s.stiffness, s.input_stiffness @ chunks[0].displacement_m[0])
        fused.fused_summary(s, chunks, x0=x0)
    t_fused = (time.perf_counter() - t0) / n_loop
    worst = 0.0
    for j, i in enumerate(idx):
        row = res.row(int(i))
        for body, vals in rides[j].bodies.items():
            for key in ("a_w_m_s2", "vdv_m_s1_75", "mtvv_m_s2"):
                worst = max(worst, abs(row[body][key] / getattr(vals, key) - 1.0))
    system = assemble(model)
    tb, _, _ = _median_slope(
        lambda k: peers.numpy_textbook(peers.make_problem(system, k)),
        2_000 if quick else 10_000,
        6_000 if quick else 40_000,
        3,
    )
    per_cs = t_batch / (n_cfg * n) * 1e6
    split = _batch_time_split(stack, chunks, n_cfg * n)
    return {
        "split_us_per_configuration_step": split,
        "n_config": n_cfg,
        "n_samples": n,
        "road": road,
        "road_inputs_s": t_road,
        "batch_s": t_batch,
        "batch_s_repeats": times,
        "us_per_configuration_step": per_cs,
        "textbook_us_per_step": tb,
        "textbook_over_batch": tb / per_cs,
        "loop_of_rides_s_per_config": t_rides,
        "loop_of_fused_s_per_config": t_fused,
        "batch_s_per_config": t_batch / n_cfg,
        "speedup_vs_loop_of_rides": t_rides * n_cfg / t_batch,
        "speedup_vs_loop_of_fused": t_fused * n_cfg / t_batch,
        "max_rel_diff_to_ride": worst,
        "layouts_us_per_configuration_step": {
            k: v / (n_cfg * n) * 1e6 for k, v in t_variant.items()
        },
        "layouts_s_repeats": runs,
        "default_layout": res.layout,
        "textbook_over_layouts": {k: tb / (v / (n_cfg * n) * 1e6) for k, v in t_variant.items()},
        "loop_configs": int(n_loop),
    }


def report_lines(results: dict) -> list[str]:
    lines: list[str] = []
    if "paths" in results:
        p = results["paths"]
        lines.append("\nper-step cost of each path, 13 DOF at 1 kHz (median slope)")
        lines.append(f"{'path':72s} {'us/step':>9s} {'cpu':>7s} {'textbook/x':>10s}")
        for r in p["rows"]:
            lines.append(
                f"{r['name']:72s} {r['us_per_step']:9.3f} {r['cpu_us_per_step']:7.3f} "
                f"{r['textbook_over_this']:10.0f}"
            )
        step_rows = {r["name"]: r for r in p["rows"]}
        comp = step_rows.get("kernel, compute only (outputs preallocated)")
        fus = step_rows.get("fused summary-only (fused_summary, Wk + all metrics)")
        if comp and fus:
            lines.append(
                f"floor (issue 24): the step's dependency chain, ~{STEP_FLOOR_US[0]}-"
                f"{STEP_FLOOR_US[1]} us/step (13 DOF); compute only {comp['us_per_step']:.3f} "
                f"(cpu {comp['cpu_us_per_step']:.3f}), fused summary {fus['us_per_step']:.3f} "
                f"(cpu {fus['cpu_us_per_step']:.3f}) us/step"
            )
        lines.append(
            "targets (issue 12): CLI summary-only <= 0.2 us/step and >= 100x the textbook loop; "
            f"fused vs unfused max rel. diff {p['fused_vs_unfused_max_rel_diff']:.1e} "
            "(target 1e-10)"
        )
    if "scaling" in results:
        s = results["scaling"]
        lines.append("\nride length scaling (summary-only ride, library call, us per sample)")
        for r in s["rows"]:
            lines.append(
                f"  {r['road']:32s} v={r['speed_m_s']:3.1f} m/s L={r['length_m']:6.0f} m "
                f"{r['samples']:9d} samples: inputs {r['inputs_us_per_sample']:5.2f}, "
                f"ride {r['ride_us_per_sample']:5.2f} us/sample, ride {r['ride_s']:7.2f} s"
            )
        for e in s["envelope_rear_wheel"]:
            lines.append(
                f"  envelope R = 0.305 m at v = {e['speed_m_s']:.1f} m/s (dx {e['dx_m']:.2e} m, "
                f"{e['offsets']} offsets): scan {e['scan_us_per_point']:.2f} us/point, "
                f"branch and bound {e['branch_and_bound_us_per_point']:.3f} us/point"
            )
    if "batch_time" in results:
        b = results["batch_time"]
        lines.append(
            f"\nbatch time route: {b['n_config']} configurations x {b['n_samples']} samples "
            f"({b['road']}): {b['batch_s']:.2f} s = {b['us_per_configuration_step']:.3f} us per "
            f"configuration-step, {b['textbook_over_batch']:.0f}x the textbook loop "
            f"({b['textbook_us_per_step']:.1f} us/step; target >= 100x); "
            f"loop of single rides {b['loop_of_rides_s_per_config']:.3f} s/config "
            f"({b['speedup_vs_loop_of_rides']:.0f}x slower), loop of single fused runs "
            f"{b['loop_of_fused_s_per_config']:.4f} s/config "
            f"({b['speedup_vs_loop_of_fused']:.1f}x); max rel. diff to ride "
            f"{b['max_rel_diff_to_ride']:.1e} (target 1e-6)"
        )
        lay = b.get("layouts_us_per_configuration_step", {})
        if lay:
            lines.append(
                "  layouts (us per configuration-step, x textbook): "
                + ", ".join(
                    f"{k} {v:.3f} ({b['textbook_over_layouts'][k]:.0f}x)" for k, v in lay.items()
                )
                + f"; body lanes / configuration lanes {lay['bodies'] / lay['lanes']:.2f}"
                + f"; the default is {b.get('default_layout', 'lanes')}"
            )
        sp = b.get("split_us_per_configuration_step")
        if sp:
            lines.append(
                f"  split (13 bodies, us per configuration-step, median): {sp['threads']} "
                f"threads: call {sp['total_wall_all']:.3f} wall = kernel "
                f"{sp['kernel_wall_all']:.3f} (cpu {sp['kernel_cpu_all']:.3f}) + outside the "
                f"kernel {sp['outside_kernel_wall_all']:.3f}; one thread: call "
                f"{sp['total_wall_one']:.3f}, kernel {sp['kernel_wall_one']:.3f} (cpu "
                f"{sp['kernel_cpu_one']:.3f}); kernel scaling "
                f"{sp['kernel_wall_one'] / sp['kernel_wall_all']:.2f}x"
            )
        per = b["us_per_configuration_step"]
        sweep = lay.get("sweep_kernel")
        tail = (
            f"; the sweep's kernel (two bodies weighted, no unweighted statistics) {sweep:.3f} "
            f"{'ok' if sweep <= BATCH_FLOOR_US else 'no'}"
            if sweep is not None
            else ""
        )
        lines.append(
            f"  floor (issue 24): batch <= {BATCH_FLOOR_US} us per configuration-step: "
            f"13 bodies {per:.3f} {'ok' if per <= BATCH_FLOOR_US else 'no'}{tail}"
        )
    return lines
