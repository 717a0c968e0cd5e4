"""Which memory layout vectorises the Newmark step's solve best (issue 24, item 3).

``python benchmarks/layout.py`` compiles the solve's state terms, an -= P_x x~ + P_v v~
(2 n^2 multiply-adds, n = 13: the seed paper's model), in two layouts and times them in one
process, alternating, so that the load of a shared machine affects both alike:

* ``body lanes`` (what wheelvib runs, :mod:`wheelvib.analysis.step`): one configuration,
  one lane per body (padded to 16), the state value x~_j broadcast from a register: one load
  per multiply-add;
* ``configuration lanes``: LANES configurations side by side as the innermost contiguous
  dimension (lane i * LANES + l: body i of configuration l), as a batch across
  configurations would run; every multiply-add loads a map entry and a state entry.

It prints ns per configuration-step of each and the count of packed (ymm/zmm) versus
scalar multiply-adds in the compiled code of the configuration-lanes loop. Measured on the
2-core development machine (loaded): body lanes 120-310 ns, configuration lanes 540-730 ns
(LANES = 4 or 8, numba's SLP vectoriser on or off), the latter compiled to scalar code:
numba cannot tell LLVM that the arrays do not overlap, and the constant-length lane loop is
unrolled before the loop vectoriser sees it. With a run-time lane count of 64 a vector loop
is emitted but is still 1.5-2x slower than body lanes (two loads per multiply-add).

Why this did not carry over to the batch (issue 24, batch-simd): the loop timed here repeats
the state terms with x~, v~ fixed, a throughput measurement; the real step is a chain of
dependent operations (predictor -> solve -> corrector -> next step) that one configuration
cannot overlap, and numba leaves LLVM's SLP vectoriser off (``NUMBA_SLP_VECTORIZE``), which
is what packs an unrolled constant-length lane loop. The batch's lane kernel
(``analysis/step.py`` ``*_lanes`` helpers, ``analysis/batch_time.py`` ``_lanes_core``) keeps
its accumulators in registers, compiles with SLP on, and is measured as the whole step by
``benchmarks/speed.py`` ``batch_time`` (``layouts_us_per_configuration_step``).

``python benchmarks/layout.py --step`` times the step itself as the kernels compose it
(:mod:`wheelvib.analysis.step`: predict, solve, correct, finish; no outputs, no metrics)
on the 13-DOF model over a 5 Hz 1 - cos road, in both layouts: one configuration (16 body
lanes) and LANES configurations side by side (``solve_lanes``), CPU time, median of the
repeats (docs/performance.md, "The solve, third round").
"""

from __future__ import annotations

import os
import re
import time

import numba
import numpy as np

LANES = int(os.environ.get("LANES", "8"))


@numba.njit(fastmath={"contract"})
def config_lanes(PsT, xt, vt, an, reps):  # pragma: no cover - benchmark
    n = PsT.shape[0] // 2
    for _ in range(reps):
        for j in range(n):
            o = j * LANES
            for i in range(n):
                oi = i * LANES
                for q in range(LANES):
                    t = oi + q
                    an[t] -= PsT[j, t] * xt[o + q] + PsT[n + j, t] * vt[o + q]


@numba.njit(fastmath={"contract"})
def body_lanes(PsT, xt, vt, an, reps):  # pragma: no cover - benchmark
    n = PsT.shape[0] // 2
    for _ in range(reps):
        for j in range(n):
            xj = xt[j]
            vj = vt[j]
            for i in range(an.shape[0]):
                an[i] -= PsT[j, i] * xj + PsT[n + j, i] * vj


def _step_loops():
    """The bare step loops of both layouts, compiled as the wheelvib kernels are."""
    from wheelvib.analysis.step import correct, finish, predict, solve, solve_lanes
    from wheelvib.jit import njit_contract

    def single(PuT, PsT, PrT, c, U, U2, x, v, a, r):  # pragma: no cover - benchmark
        xt = np.zeros(x.shape[0])
        vt = np.zeros(x.shape[0])
        an = np.zeros(x.shape[0])
        for k in range(1, U.shape[0]):
            predict(c, x, v, a, xt, vt, an)
            solve(PuT, PsT, PrT, c, U, U2, k, xt, vt, r, an)
            correct(c, x, v, xt, vt, an)
            finish(c, a, r, an)

    def lanes(PuT, PsT, PrT, c, U, U2, x, v, a, r):  # pragma: no cover - benchmark
        n, nq = x.shape
        xf, vf, af, rf = x.reshape(n * nq), v.reshape(n * nq), a.reshape(n * nq), r.reshape(n * nq)
        PuTf = PuT.reshape(PuT.size)
        PsTf = PsT.reshape(PsT.size)
        xt = np.zeros((n, nq))
        vt = np.zeros((n, nq))
        an = np.zeros((n, nq))
        xtf, vtf, anf = xt.reshape(n * nq), vt.reshape(n * nq), an.reshape(n * nq)
        for k in range(1, U.shape[0]):
            predict(c, xf, vf, af, xtf, vtf, anf)
            solve_lanes(PuTf, PsTf, PrT, c, U, U2, k, xt, vt, r, an)
            correct(c, xf, vf, xtf, vtf, anf)
            finish(c, af, rf, anf)

    return njit_contract(single), njit_contract(lanes)


def step_main(steps: int = 200_000, repeats: int = 7) -> None:
    """ns per step of one configuration and per configuration-step of the lanes."""
    import statistics

    from peers import make_problem

    from wheelvib.analysis import batch, batch_time, fast
    from wheelvib.analysis.newmark import get_scheme
    from wheelvib.analysis.step import LANES as Q
    from wheelvib.model import assemble, default_model

    model = default_model()
    system = assemble(model)
    n = system.n_bodies
    p = make_problem(system, steps)
    U, U2 = np.ascontiguousarray(p.y0), np.ascontiguousarray(p.y0dot)
    kern = fast.base_kernel(system, p.dt, "average")
    s_args = (*kern.padded(), kern.coefficients, U, U2)
    s_state = kern.padded_state(*kern.initial_state(np.concatenate([U[0], U2[0]])))
    k7 = np.random.default_rng(0).uniform(1.5e4, 8e4, Q)
    mats, _, _ = batch_time.stacked_matrices(
        batch.stack_systems(model, {"k7.stiffness_n_per_m": k7})
    )
    PuT, PsT, _, coef, npad = batch_time._step_maps(mats, p.dt, get_scheme("average"))
    n_lane = steps // Q

    def lane(arr):  # (Q, ..., npad) -> (..., n, Q)
        return np.ascontiguousarray(np.moveaxis(arr[..., :n], 0, -1))

    l_args = (lane(PuT), lane(PsT), np.zeros((0, n, Q)), coef, U[:n_lane], U2[:n_lane])
    u0 = np.concatenate([U[0], U2[0]])
    l_state = tuple(lane(z) for z in batch_time._initial_states(mats, u0, None, None, npad))
    single, lanes = _step_loops()
    runs = {"one configuration (ns/step)": [], f"lanes of {Q} (ns/configuration-step)": []}
    for rep in range(repeats + 1):
        for out, (f, args, state, per) in zip(
            runs.values(),
            ((single, s_args, s_state, steps), (lanes, l_args, l_state, n_lane * Q)),
            strict=True,
        ):
            st = [z.copy() for z in state]
            t0 = time.process_time()
            f(*args, *st)
            if rep:  # the first call compiles
                out.append((time.process_time() - t0) / per * 1e9)
    for name, out in runs.items():
        print(f"step alone, {name}: median {statistics.median(out):.1f}, min {min(out):.1f}")


def main() -> None:
    n, npad = 13, 16
    rng = np.random.default_rng(0)
    body = (rng.random((2 * n, npad)), rng.random(npad), rng.random(npad), np.zeros(npad))
    lanes = (
        rng.random((2 * n, n * LANES)),
        rng.random(n * LANES),
        rng.random(n * LANES),
        np.zeros(n * LANES),
    )
    body_lanes(*body, 1)
    config_lanes(*lanes, 1)
    steps = 200_000
    for _ in range(3):
        t0 = time.perf_counter()
        body_lanes(*body, steps)
        t_body = (time.perf_counter() - t0) / steps
        t0 = time.perf_counter()
        config_lanes(*lanes, steps // LANES)
        t_conf = (time.perf_counter() - t0) / (steps // LANES) / LANES
        print(
            f"body lanes {t_body * 1e9:7.1f} ns/config-step   "
            f"configuration lanes (LANES={LANES}) {t_conf * 1e9:7.1f} ns/config-step"
        )
    asm = config_lanes.inspect_asm(config_lanes.signatures[0])
    packed = len(re.findall(r"vfn?madd\w+pd\s+[^\n]*%[yz]mm", asm))
    scalar = len(re.findall(r"vfn?madd\w+sd", asm))
    print(f"configuration lanes: {packed} packed and {scalar} scalar multiply-adds in the code")


if __name__ == "__main__":
    import sys

    step_main() if "--step" in sys.argv[1:] else main()
