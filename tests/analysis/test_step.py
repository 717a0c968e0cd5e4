"""wheelvib.analysis.step: the one Newmark step, its coefficient record, and the compiled
kernels' cache.

* the coefficient record holds the values its names say (seed paper eqs. 17, 20);
* no copy of the step: the step's arithmetic (predictor, corrector, the coefficient record)
  is written in analysis/step.py only, every compiled time loop calls the helpers, and the
  unilateral condition is written in analysis/contact_law.py only (an ast check, so a
  re-inlined copy fails here with its module and line);
* the textbook loop (analysis/newmark.py) stays independent of the helpers;
* the compiled kernels load from numba's on-disk cache in a second process without
  recompiling (numba's own per-dispatcher cache statistics, not timings).
"""

from __future__ import annotations

import ast
import json
import os
import pathlib
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import wheelvib
from wheelvib import jit
from wheelvib.analysis import fast, step
from wheelvib.analysis.newmark import get_scheme

ANALYSIS = pathlib.Path(wheelvib.__file__).parent / "analysis"

#: Modules holding the step (the helpers) and the independent textbook reference.
STEP_MODULE = "step.py"
REFERENCE_MODULE = "newmark.py"
LAW_MODULE = "contact_law.py"
#: The compiled time loops and the helpers each must call.
LOOPS = {
    ("fast.py", "_newmark_loop"): {"predict", "solve", "correct", "finish"},
    ("fused.py", "_fused_core"): {"predict", "solve", "correct", "finish", "contact_step"},
    ("contact.py", "_contact_loop"): {"predict", "solve", "correct", "finish", "contact_step"},
    ("batch_time.py", "_batch_chunk"): {"_fused_core"},
    ("batch_time.py", "_lanes_core"): {
        "predict",
        "solve_lanes",
        "correct",
        "finish",
        "solve_sparse",
        "correct_predict",
    },
}
#: The predictor's coefficients, by name: nothing outside step.py may read them.
PREDICTOR_NAMES = {"STEP_DT", "STEP_CX", "STEP_CV"}
#: Local names the written-out steps used for the record's entries.
STEP_LOCALS = {"cx", "cv", "bx", "gv", "rfac"}
#: Modules where such names are not a copy of the step: the textbook reference, and the
#: contact law, whose solution moves x, v by beta dt^2 and gamma dt times the correction of
#: the acceleration (docs/contact.md, "The step") -- the law's own formula, not the step.
LOCALS_OK = {REFERENCE_MODULE, LAW_MODULE}


def _tree(name: str) -> ast.Module:
    return ast.parse((ANALYSIS / name).read_text(), filename=name)


def _other_modules() -> list[str]:
    return sorted(p.name for p in ANALYSIS.glob("*.py") if p.name not in (STEP_MODULE,))


# ----------------------------------------------------------------------------- record
@pytest.mark.parametrize("method", ["average", "linear", "hht", "newmark:0.3,0.6"])
def test_step_coefficients_are_named_values(method):
    s = get_scheme(method)
    dt = 2.5e-3
    c = step.step_coefficients(s.beta, s.gamma, s.alpha, dt)
    assert c.shape == (step.N_STEP,)
    assert c[step.STEP_DT] == dt
    assert c[step.STEP_CX] == pytest.approx(dt * dt * (0.5 - s.beta), rel=1e-15)
    assert c[step.STEP_CV] == pytest.approx(dt * (1.0 - s.gamma), rel=1e-15)
    assert c[step.STEP_BX] == pytest.approx(s.beta * dt * dt, rel=1e-15)
    assert c[step.STEP_GV] == pytest.approx(s.gamma * dt, rel=1e-15)
    assert c[step.STEP_ONEP] == 1.0 + s.alpha and c[step.STEP_ALPHA] == s.alpha
    # the kernels' record is this function's
    kern = fast.build_kernel(np.eye(2), 0.1 * np.eye(2), 4.0 * np.eye(2), dt, s)
    np.testing.assert_array_equal(kern.coefficients, c)


def test_predictor_and_corrector_reproduce_the_newmark_integrals():
    """One step of the helpers on a 1-DOF oscillator equals seed paper eqs. (17) and (20)
    solved with the equation of motion (8) at t_{n+1} by hand."""
    m, c_, k, dt = 2.0, 3.0, 50.0, 0.01
    s = get_scheme("average")
    kern = fast.build_kernel(np.eye(1) * m, np.eye(1) * c_, np.eye(1) * k, dt, s)
    x, v = 0.01, -0.2
    f1 = 1.5
    U = np.array([[0.0], [f1]])
    X, V, A = fast._run_kernel(kern, U, x0=[x], v0=[v])
    a0 = -(c_ * v + k * x) / m  # equilibrium at sample 0 with F0 = 0
    assert A[0, 0] == pytest.approx(a0, rel=1e-14)
    # eq. (20) and (17) with a_{n+1} from eq. (8)
    b, g = s.beta, s.gamma
    xt = x + dt * v + dt * dt * (0.5 - b) * a0
    vt = v + dt * (1 - g) * a0
    a1 = (f1 - c_ * vt - k * xt) / (m + g * dt * c_ + b * dt * dt * k)
    assert X[1, 0] == pytest.approx(xt + b * dt * dt * a1, rel=1e-14)
    assert V[1, 0] == pytest.approx(vt + g * dt * a1, rel=1e-14)
    assert A[1, 0] == pytest.approx(a1, rel=1e-13)


# ----------------------------------------------------------------------------- no copy
def test_no_copy_of_the_newmark_step():
    """Outside analysis/step.py no module reads the predictor's coefficients, names the
    record's entries as the written-out loops did, indexes a coefficient record by number,
    or assigns the predictor's x~ / v~ (``xt[...]``, ``vt[...]``)."""
    offences = []
    for name in _other_modules():
        for node in ast.walk(_tree(name)):
            where = f"{name}:{getattr(node, 'lineno', '?')}"
            if isinstance(node, ast.Name) and node.id in PREDICTOR_NAMES:
                offences.append(f"{where} reads {node.id}")
            if isinstance(node, ast.Name) and node.id in STEP_LOCALS and name not in LOCALS_OK:
                offences.append(f"{where} names a step coefficient {node.id!r}")
            if (
                isinstance(node, ast.Subscript)
                and isinstance(node.value, ast.Name)
                and node.value.id in ("c", "coefficients")
                and isinstance(node.slice, ast.Constant)
            ):
                offences.append(f"{where} indexes the coefficient record by number")
            if isinstance(node, (ast.Assign, ast.AugAssign)):
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                for t in targets:
                    if (
                        isinstance(t, ast.Subscript)
                        and isinstance(t.value, ast.Name)
                        and t.value.id in ("xt", "vt")
                    ):
                        offences.append(f"{where} writes the predictor {t.value.id}[...]")
    assert not offences, "the Newmark step is written out again:\n" + "\n".join(offences)


@pytest.mark.parametrize(("module", "func"), sorted(LOOPS))
def test_every_compiled_loop_is_composed_of_the_helpers(module, func):
    tree = _tree(module)
    defs = [n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef) and n.name == func]
    assert len(defs) == 1, f"{module} has no single {func}"
    called = {
        n.func.id
        for n in ast.walk(defs[0])
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)
    }
    missing = LOOPS[(module, func)] - called
    assert not missing, f"{module}:{func} does not call {sorted(missing)}"


def test_the_unilateral_law_is_written_once():
    """The 'corrected' flag of an element (column 5 of the packed elements) is read in
    analysis/contact_law.py only; the kernels call its engaged/flagged/element_force."""
    offences = []
    for name in _other_modules():
        if name == LAW_MODULE:
            continue
        for node in ast.walk(_tree(name)):
            if isinstance(node, ast.Name) and node.id == "EL_CORRECTED":
                offences.append(f"{name}:{node.lineno} reads EL_CORRECTED")
            if (
                isinstance(node, ast.Subscript)
                and isinstance(node.value, ast.Name)
                and node.value.id == "el_num"
            ):
                offences.append(f"{name}:{node.lineno} indexes the packed elements")
    assert not offences, "the contact law is written out again:\n" + "\n".join(offences)


def test_textbook_reference_is_independent_of_the_helpers():
    """analysis/newmark.py (the displacement form of seed paper eqs. 19-27) imports
    neither the step helpers nor the compiled kernels: it stays the independent check."""
    imported = set()
    for node in ast.walk(_tree(REFERENCE_MODULE)):
        if isinstance(node, ast.ImportFrom) and node.module:
            imported.add(node.module)
        if isinstance(node, ast.Import):
            imported.update(a.name for a in node.names)
    kernels = {
        f"wheelvib.analysis.{m}" for m in ("step", "fast", "fused", "contact", "contact_law")
    }
    assert not imported & kernels


# ----------------------------------------------------------------------------- cache
_PROBE = textwrap.dedent(
    """
    import json
    import wheelvib as wv
    from wheelvib.analysis import fast, fused, streaming
    m = wv.read_model("sdof")
    inp = wv.sine_inputs(m, 2.0, 1.5, 1e-3)
    fast.newmark_fast(m, inp)
    fused.fused_summary(m, streaming.split_inputs(inp, 500))
    out = {}
    for name, d in [("newmark", fast._newmark_compiled), ("fused", fused._fused_core)]:
        st = d.stats
        out[name] = [sum(st.cache_hits.values()), sum(st.cache_misses.values())]
    print(json.dumps(out))
    """
)


@pytest.mark.skipif(not jit.NUMBA_AVAILABLE, reason="numba is not installed")
def test_kernels_load_from_the_cache_in_a_second_process(tmp_path):
    """First process: compiled and saved (cache misses); second process: loaded from the
    index (hits, no miss: nothing recompiled). numba's dispatcher statistics say so."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    src = str(pathlib.Path(wheelvib.__file__).parent.parent)
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    runs = []
    for _ in range(2):
        out = subprocess.run(
            [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, timeout=900
        )
        assert out.returncode == 0, out.stderr[-2000:]
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    first, second = runs
    for name in ("newmark", "fused"):
        assert first[name][1] >= 1, (name, first)  # compiled in the first process
        assert second[name] == [first[name][1], 0], (name, second)  # loaded, not compiled
    assert any((tmp_path / "cache").rglob("*.nbi"))  # numba's index files


@pytest.mark.skipif(not jit.NUMBA_AVAILABLE, reason="numba is not installed")
def test_kernel_cache_is_keyed_on_every_kernel_source():
    """numba keys a cached function on its own file; the kernels inline helpers of other
    files (step.py), so wheelvib's locators add the stamp of every kernel source: editing
    step.py cannot leave a stale fast.py kernel in the cache."""
    from numba.core.caching import FunctionCache

    locator = FunctionCache(fast._newmark_loop)._impl.locator
    stamp = locator.get_source_stamp()
    assert getattr(locator, "_wheelvib", False)
    assert stamp[1] == jit.kernel_sources_stamp()
    assert {"analysis/step.py", "analysis/contact_law.py"} <= set(jit.KERNEL_SOURCES)
    for rel in jit.KERNEL_SOURCES:
        assert (pathlib.Path(wheelvib.__file__).parent / rel).is_file(), rel
    # every module that compiles or inlines a kernel is in the stamp (weigh_pass.py, whose
    # helpers fused.py and batch_time.py inline, was missing once: an edit of it left
    # their cached kernels stale)
    root = pathlib.Path(wheelvib.__file__).parent
    uses = re.compile(r"\bnjit_(contract|inline|exact|parallel)\b|\bnumba\.(njit|jit)\b")
    compiled = {
        p.relative_to(root).as_posix()
        for p in root.rglob("*.py")
        if uses.search(p.read_text(encoding="utf-8"))
    }
    assert compiled <= set(jit.KERNEL_SOURCES), sorted(compiled - set(jit.KERNEL_SOURCES))


# ----------------------------------------------------------------------------- sparse factor
def _stack(system, n_config=3):
    return tuple(
        np.repeat(getattr(system, k)[None], n_config, axis=0)
        for k in ("mass", "damping", "stiffness", "input_stiffness", "input_damping")
    )


def test_sparse_step_maps_of_the_13_dof_model(paper_model):
    """The 13-DOF model's record: K0/C0 one entry per wheel, K/C the 39 nonzeros (13
    diagonal + 2 x 13 springs between bodies), and the factor's 16 entries (13 for the
    springs' tree plus the fill of the body chain's one loop, back-torso-...-pelvis-back);
    the solve equals np.linalg.solve to round-off (1e-13: LDL^T of an SPD matrix is
    backward stable, M_eff's condition number here ~1e3)."""
    from wheelvib.model import assemble

    s = assemble(paper_model)
    mats = _stack(s)
    maps = step.sparse_step_maps(*mats, 0.25, 0.5, 0.0, 1e-3)
    assert maps is not None
    assert maps.counts.tolist() == [4, 39, 0, 16]
    assert maps.n_values == 2 * 4 + 2 * 39 + 16 + 13
    assert sorted(maps.order) == list(range(13))
    meff = mats[0] + 0.5e-3 * mats[1] + 0.25e-6 * mats[2]
    rhs = np.random.default_rng(1).normal(size=(3, 13))
    ref = np.linalg.solve(meff, rhs[..., None])[..., 0]
    np.testing.assert_allclose(step.factor_solve(maps, rhs), ref, rtol=1e-13, atol=1e-16)
    hht = step.sparse_step_maps(*mats, 0.3025, 0.6, -0.1, 1e-3)
    assert hht.counts[step.SP_MASS] == 13  # the lumped mass's diagonal: HHT's r term


@pytest.mark.parametrize("seed", range(6))
def test_factor_solve_random_spd_stacks(seed):
    """Random symmetric positive definite M, C, K with random sparsity (chains, stars,
    dense): the factor (minimum-degree order, fill included) solves M_eff to 1e-11."""
    rng = np.random.default_rng(seed)
    n, B = int(rng.integers(2, 9)), 4
    mask = rng.random((n, n)) < rng.uniform(0.1, 0.9)
    mask = np.triu(mask, 1)
    mask = mask | mask.T
    K = np.zeros((B, n, n))
    for b in range(B):
        k = rng.uniform(1.0, 100.0, (n, n)) * mask
        k = (k + k.T) / 2
        K[b] = np.diag(k.sum(axis=1) + rng.uniform(1.0, 10.0, n)) - k
    C = 0.01 * K
    M = np.stack([np.diag(rng.uniform(0.5, 5.0, n)) for _ in range(B)])
    K0 = np.zeros((B, n, 1))
    K0[:, 0, 0] = 3.0
    maps = step.sparse_step_maps(M, C, K, K0, 0 * K0, 0.25, 0.5, 0.0, 0.01)
    assert maps is not None
    meff = M + 0.005 * C + 0.25e-4 * K
    rhs = rng.normal(size=(B, n))
    ref = np.linalg.solve(meff, rhs[..., None])[..., 0]
    np.testing.assert_allclose(step.factor_solve(maps, rhs), ref, rtol=1e-11, atol=1e-14)


def test_sparse_step_maps_refuses_what_it_cannot_factor(paper_model):
    from wheelvib.model import assemble

    M, C, K, K0, C0 = _stack(assemble(paper_model))
    bent = C.copy()
    bent[:, 0, 1] += 10.0  # not symmetric
    assert step.sparse_step_maps(M, bent, K, K0, C0, 0.25, 0.5, 0.0, 1e-3) is None
    neg = M.copy()
    neg[:, 3, 3] = -50.0  # not positive definite: a negative pivot
    assert step.sparse_step_maps(neg, C, K, K0, C0, 0.25, 0.5, 0.0, 1e-3) is None
