"""Fast Newmark/HHT kernel for linear time-invariant models, compiled with numba.

The reference :func:`wheelvib.analysis.newmark.newmark_integrate` factorises the effective
stiffness once and then, every step, assembles a right-hand side from several matrix-vector
products in numpy and back-substitutes (seed paper eqs. 15-27). For a linear time-invariant
model every one of those operations is a fixed linear map, so the whole step can be written as
a handful of precomputed small matrices applied to the previous state and the new input sample.
This module uses the *acceleration (predictor-corrector) form* of the same scheme, which is
algebraically identical to the displacement form of the reference and needs the fewest
operations per step:

    x~ = x_n + dt v_n + dt^2 (1/2 - beta) a_n,        v~ = v_n + dt (1 - gamma) a_n,
    M_eff a_{n+1} = (1 + alpha) (F_{n+1} - C v~ - K x~) - alpha M r_n,
    M_eff = M + (1 + alpha) (gamma dt C + beta dt^2 K),
    x_{n+1} = x~ + beta dt^2 a_{n+1},                 v_{n+1} = v~ + gamma dt a_{n+1},

with r_n = M^-1 (F_n - C v_n - K x_n) the acceleration in equilibrium with the state. The
HHT-alpha equation (Hilber, Hughes & Taylor 1977) quoted in :mod:`wheelvib.analysis.newmark`
gives r_{n+1} = (a_{n+1} + alpha r_n) / (1 + alpha), so r is carried in O(n) without another
product with K and C. For plain Newmark (alpha = 0) equilibrium holds at every step
(r_n = a_n) and the r term vanishes. As in the reference, the acceleration returned is r
(for HHT the algorithm's own a_n obeys the alpha-shifted equation and is only first-order
accurate). For base-excited models the force map is folded into the input: with
u = [y0; y0'] (2 m values per step), F = [K0 C0] u (seed paper eq. 35), so
P_u = M_eff^-1 [K0 C0] is precomputed.

One step costs (for n bodies, m inputs) about n (2 n + 2 m) multiply-adds (plus n^2 more for
HHT) and gives displacement, velocity and acceleration together: about 440 multiply-adds for the
seed paper's 13-DOF model. The solve (:func:`wheelvib.analysis.step.solve`) adds over
independent outputs (one lane per body, 16 lanes in four AVX2 registers), which the compiler
vectorises without reassociating sums; numba's ``fastmath`` is off except for "contract"
(fused multiply-add, which rounds once instead of twice), so results stay within rounding
of the reference (tested to 1e-10). Why the step cost 0.29 us before, and what changed:
:mod:`wheelvib.analysis.step`, "Why the step was slow".

Notes
-----
The state of the HHT scheme is (x, v, a, r): unlike plain Newmark,
equilibrium M a + C v + K x = F does *not* hold at the steps of HHT-alpha, so acceleration is not
a function of (x, v, F) there. :func:`wheelvib.analysis.newmark.recurrence_matrices` assumes it
is, which is exact for alpha = 0 only.

If numba cannot be imported the same algorithm runs as a Python loop over the helpers of
:mod:`wheelvib.analysis.step` with the solve as numpy matrix products (much slower than the
compiled kernel; correct to rounding) and a :class:`RuntimeWarning` says so.

The step itself (predictor, solve, corrector: seed paper eqs. 17 and 20 with the equation
of motion at t_{n+1}) is written once, in :mod:`wheelvib.analysis.step`; the loops here are
composed of it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wheelvib.analysis.modal import as_system
from wheelvib.analysis.newmark import NewmarkScheme, get_scheme
from wheelvib.analysis.responses import TimeResponse
from wheelvib.analysis.step import (
    STEP_ALPHA,
    STEP_ONEP,
    correct,
    finish,
    padded_length,
    predict,
    solve,
    step_coefficients,
)
from wheelvib.errors import InputDataError, ParameterError, TimeStepError
from wheelvib.excitation.base import WheelInputs
from wheelvib.jit import NUMBA_AVAILABLE, njit_contract, njit_inline, warn_fallback
from wheelvib.model.assembly import SystemMatrices
from wheelvib.model.topology import Model

__all__ = [
    "NUMBA_AVAILABLE",
    "OUTPUTS",
    "NewmarkKernel",
    "call_newmark",
    "check_state",
    "unpack_inputs",
    "base_input_array",
    "base_kernel",
    "build_kernel",
    "first_call_seconds",
    "newmark_fast",
    "newmark_force",
    "run_recurrence",
]

OUTPUTS = ("displacement", "velocity", "acceleration")


# the numba set-up (cache folder, import, the "contract"-only compile flags: multiply-add
# pairs may be fused, no reassociation or finite-math shortcuts) lives in wheelvib.jit


# ----------------------------------------------------------------------------- kernels
def _write_sample(k, x, v, a, r, hht, sel, X, V, Acc, direct):  # pragma: no cover - compiled
    """Row k of the outputs: columns ``sel`` of x, v and the acceleration written out, r
    (the equilibrium acceleration, which :func:`wheelvib.analysis.step.finish` keeps equal
    to a for plain Newmark); an output with 0 rows is not written. ``a`` and ``hht`` are
    not needed any more (kept for the callers). With ``direct`` (every output, every body
    in model order: :func:`_direct_output`) the rows are plain copies, which compile to
    vector loads and stores (a third of the stores of the gathers through ``sel``). No
    ``if``: the output counts are products (module :mod:`wheelvib.analysis.step`, "the
    helpers hold no if")."""
    d = sel.shape[0] * int(direct)
    nx = min(X.shape[0], 1) * sel.shape[0]
    nv = min(V.shape[0], 1) * sel.shape[0]
    na = min(Acc.shape[0], 1) * sel.shape[0]
    for i in range(d):
        X[k, i] = x[i]
    for i in range(d):
        V[k, i] = v[i]
    for i in range(d):
        Acc[k, i] = r[i]
    for i in range(d, nx):
        X[k, i] = x[sel[i]]
    for i in range(d, nv):
        V[k, i] = v[sel[i]]
    for i in range(d, na):
        Acc[k, i] = r[sel[i]]


def _direct_output(sel, X, V, Acc, n):  # pragma: no cover - compiled
    """True when all outputs of all bodies are written in model order."""
    direct = X.shape[0] > 0 and V.shape[0] > 0 and Acc.shape[0] > 0 and sel.shape[0] == n
    for i in range(sel.shape[0]):
        if sel[i] != i:
            direct = False
    return direct


_write_sample = njit_inline(_write_sample)
_direct_output = njit_inline(_direct_output)


def _newmark_loop(
    PuT, PsT, PrT, c, U, U2, start, x, v, a, r, sel, X, V, Acc
):  # pragma: no cover - compiled; covered through newmark_fast
    """Advance the acceleration-form Newmark/HHT recurrence over the samples of ``U``.

    Composed of the step of :mod:`wheelvib.analysis.step` (seed paper eqs. 17, 20 and the
    linear solve; single layout): :func:`~wheelvib.analysis.step.predict`,
    :func:`~wheelvib.analysis.step.solve`, :func:`~wheelvib.analysis.step.correct`,
    :func:`~wheelvib.analysis.step.finish`.

    The input sample k is [U[k], U2[k]] (U2 may have 0 columns): y0 and y0' of a base-excited
    model are passed as two arrays, so they need not be copied into one.

    Maps: :meth:`NewmarkKernel.padded` (transposed, zero-padded to ``npad`` >= n lanes, a
    multiple of :data:`~wheelvib.analysis.step.BLOCK`); ``c``: the coefficient record of
    :func:`wheelvib.analysis.step.step_coefficients`. ``x, v, a, r`` (length npad) hold the
    state and are updated in place; ``r`` is the equilibrium acceleration
    M^-1 (F - C v - K x), which for HHT differs from the algorithm's own ``a`` and is the
    acceleration written out (as the reference does). With ``start`` = 1 they are the state
    of sample 0 (input U[0]), written to row 0 first; with ``start`` = 0 they are the state
    of the sample before U[0] (continuing a chunk). Sample k goes to row k, columns ``sel``
    of the bodies; an output array with 0 rows is not written.
    """
    npad = x.shape[0]
    n = PsT.shape[0] // 2
    hht = c[STEP_ALPHA] != 0.0
    direct = _direct_output(sel, X, V, Acc, n)
    xt = np.zeros(npad)
    vt = np.zeros(npad)
    an = np.zeros(npad)
    if start == 1:
        _write_sample(0, x, v, a, r, hht, sel, X, V, Acc, direct)
    for k in range(start, U.shape[0]):
        predict(c, x, v, a, xt, vt, an)
        solve(PuT, PsT, PrT, c, U, U2, k, xt, vt, r, an)
        correct(c, x, v, xt, vt, an)
        finish(c, a, r, an)
        _write_sample(k, x, v, a, r, hht, sel, X, V, Acc, direct)


def _recurrence_loop(AT, B0T, B1T, CT, DT, U, s, u_prev, has_prev, Y):  # pragma: no cover
    """s_{k+1} = A s_k + B0 u_k + B1 u_{k+1}, y_k = C s_k + D u_k (transposed matrices)."""
    ns = s.shape[0]
    p = U.shape[1]
    q = Y.shape[1]
    N = U.shape[0]
    sn = np.empty(ns)
    for k in range(N):
        if k > 0 or has_prev:
            for i in range(ns):
                sn[i] = 0.0
            for j in range(ns):
                sj = s[j]
                for i in range(ns):
                    sn[i] += AT[j, i] * sj
            for j in range(p):
                u0 = U[k - 1, j] if k > 0 else u_prev[j]
                u1 = U[k, j]
                for i in range(ns):
                    sn[i] += B0T[j, i] * u0 + B1T[j, i] * u1
            for i in range(ns):
                s[i] = sn[i]
        for i in range(q):
            Y[k, i] = 0.0
        for j in range(ns):
            sj = s[j]
            for i in range(q):
                Y[k, i] += CT[j, i] * sj
        for j in range(p):
            uj = U[k, j]
            for i in range(q):
                Y[k, i] += DT[j, i] * uj
    if N > 0:
        for j in range(p):
            u_prev[j] = U[N - 1, j]


_newmark_compiled = njit_contract(_newmark_loop)
_recurrence_compiled = njit_contract(_recurrence_loop)


def _newmark_numpy(PuT, PsT, PrT, c, U, U2, start, x, v, a, r, sel, X, V, Acc):
    """numpy fallback of :func:`_newmark_loop`: the same helpers of
    :mod:`wheelvib.analysis.step`, applied to whole vectors (they are elementwise), with
    the solve as numpy matrix products."""
    n = PsT.shape[0] // 2
    Pu, Px, Pv, Pr = PuT.T, PsT[:n].T, PsT[n:].T, PrT.T
    onep, alpha = float(c[STEP_ONEP]), float(c[STEP_ALPHA])
    hht = alpha != 0.0
    xt, vt, an = np.zeros_like(x), np.zeros_like(x), np.zeros_like(x)
    direct = False
    if start == 1:
        _py(_write_sample)(0, x, v, a, r, hht, sel, X, V, Acc, direct)
    for k in range(start, U.shape[0]):
        _py(predict)(c, x, v, a, xt, vt, an)
        an[:] = Pu @ np.concatenate([U[k], U2[k]]) - Px @ xt[:n] - Pv @ vt[:n]
        if hht:
            an[:] = onep * an - Pr @ (alpha * r[:n])
        _py(correct)(c, x, v, xt, vt, an)
        _py(finish)(c, a, r, an)
        _py(_write_sample)(k, x, v, a, r, hht, sel, X, V, Acc, direct)


def _py(func):
    """The Python function of a compiled helper (itself without numba)."""
    return getattr(func, "py_func", func)


def _recurrence_numpy(AT, B0T, B1T, CT, DT, U, s, u_prev, has_prev, Y):
    A, B0, B1, C, D = AT.T, B0T.T, B1T.T, CT.T, DT.T
    for k in range(U.shape[0]):
        if k > 0 or has_prev:
            u0 = U[k - 1] if k > 0 else u_prev
            s[:] = A @ s + B0 @ u0 + B1 @ U[k]
        Y[k] = C @ s + D @ U[k]
    if U.shape[0]:
        u_prev[:] = U[-1]


def call_newmark(*args) -> None:
    if NUMBA_AVAILABLE:
        _newmark_compiled(*args)
    else:
        warn_fallback()
        _newmark_numpy(*args)


# ----------------------------------------------------------------------------- kernel object
@dataclass(frozen=True)
class NewmarkKernel:
    """Precomputed linear maps of one Newmark/HHT step for one model, scheme and dt.

    Attributes
    ----------
    Pu : ndarray, shape (n, p)
        M_eff^-1 B_u: acceleration per input sample (p = 2 m for base inputs u = [y0; y0'],
        or p = n for a force input).
    Px, Pv : ndarray, shape (n, n)
        M_eff^-1 K and M_eff^-1 C.
    Pr : ndarray, shape (n, n)
        M_eff^-1 M (HHT only; zeros otherwise).
    input_map : ndarray, shape (n, p)
        Force per input sample, F = input_map u.
    mass, damping, stiffness : ndarray, shape (n, n)
    dt_s : float
    scheme : NewmarkScheme
    """

    Pu: np.ndarray
    Px: np.ndarray
    Pv: np.ndarray
    Pr: np.ndarray
    input_map: np.ndarray
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    dt_s: float
    scheme: NewmarkScheme

    @property
    def n(self) -> int:
        return int(self.Px.shape[0])

    @property
    def coefficients(self) -> np.ndarray:
        """The step's coefficient record (:func:`wheelvib.analysis.step.step_coefficients`)."""
        s = self.scheme
        return step_coefficients(s.beta, s.gamma, s.alpha, self.dt_s)

    @property
    def npad(self) -> int:
        """Padded length of the compiled loops (a multiple of
        :data:`wheelvib.analysis.step.BLOCK`, >= n)."""
        return padded_length(self.n)

    def padded(self) -> tuple[np.ndarray, ...]:
        """(PuT, PsT, PrT): transposed, zero-padded maps for the compiled loop; PrT has no
        rows for plain Newmark (:func:`wheelvib.analysis.step.solve`)."""
        n, npad = self.n, self.npad

        def pad(m: np.ndarray) -> np.ndarray:
            out = np.zeros((m.shape[1], npad))
            out[:, :n] = m.T
            return out

        PrT = pad(self.Pr) if self.scheme.alpha != 0.0 else np.zeros((0, npad))
        return pad(self.Pu), np.vstack([pad(self.Px), pad(self.Pv)]), PrT

    def padded_state(
        self, x: np.ndarray, v: np.ndarray, a: np.ndarray, r: np.ndarray
    ) -> tuple[np.ndarray, ...]:
        """Copies of the state vectors zero-padded to :attr:`npad`."""
        out = []
        for vec in (x, v, a, r):
            z = np.zeros(self.npad)
            z[: self.n] = vec
            out.append(z)
        return tuple(out)

    def initial_state(
        self, u0: np.ndarray, x0: np.ndarray | None = None, v0: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """State (x, v, a, r) at sample 0: a = r from equilibrium M a = F0 - C v0 - K x0."""
        n = self.n
        x = np.zeros(n) if x0 is None else np.array(x0, float).reshape(n)
        v = np.zeros(n) if v0 is None else np.array(v0, float).reshape(n)
        f = self.input_map @ np.asarray(u0, float) - self.damping @ v - self.stiffness @ x
        a = np.linalg.solve(self.mass, f)
        return x, v, a, a.copy()


def build_kernel(
    mass: np.ndarray,
    damping: np.ndarray,
    stiffness: np.ndarray,
    dt: float,
    method: str | NewmarkScheme = "average",
    input_map: np.ndarray | None = None,
) -> NewmarkKernel:
    """Precompute the step maps of the acceleration form (module docstring).

    Parameters
    ----------
    mass, damping, stiffness : ndarray, shape (n, n)
        M [kg], C [N*s/m], K [N/m].
    dt : float
        Time step [s].
    method : str or NewmarkScheme
    input_map : ndarray, shape (n, p), optional
        F = input_map @ u; identity (u = F) by default, [K0 C0] for base inputs.
    """
    s = get_scheme(method)
    if not (isinstance(dt, (int, float, np.floating)) and math.isfinite(dt) and dt > 0):
        raise TimeStepError(f"time step dt must be a positive number, got {dt!r}")
    M = np.asarray(mass, float)
    C = np.asarray(damping, float)
    K = np.asarray(stiffness, float)
    n = M.shape[0]
    B = np.eye(n) if input_map is None else np.asarray(input_map, float)
    if B.ndim != 2 or B.shape[0] != n:
        raise ParameterError(f"input_map must have shape ({n}, p), got {B.shape}")
    al = s.alpha
    m_eff = M + (1.0 + al) * (s.gamma * dt * C + s.beta * dt * dt * K)
    inv = np.linalg.inv(m_eff)
    Pu = inv @ B
    # for HHT the factor (1 + alpha) is applied in the loop, to all three terms
    Px = inv @ K
    Pv = inv @ C
    Pr = inv @ M if al != 0.0 else np.zeros((n, n))
    return NewmarkKernel(Pu, Px, Pv, Pr, B, M, C, K, float(dt), s)


def _run_kernel(
    kern: NewmarkKernel,
    U: np.ndarray,
    x0=None,
    v0=None,
    outputs: Sequence[str] = OUTPUTS,
    sel: np.ndarray | None = None,
    U2: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    U = np.ascontiguousarray(U, dtype=float)
    N = U.shape[0]
    PuT, PsT, PrT = kern.padded()
    if U2 is None:  # a force input: the solve's input pairs (U[k, j], 0) with zero rows
        u0 = U[0]
        U2 = np.zeros_like(U)
        PuT = np.vstack([PuT, np.zeros_like(PuT)])
    else:
        U2 = np.ascontiguousarray(U2, dtype=float)
        u0 = np.concatenate([U[0], U2[0]])
    n = kern.n
    sel = np.arange(n) if sel is None else np.asarray(sel, np.int64)
    shapes = {o: ((N, sel.size) if o in outputs else (0, sel.size)) for o in OUTPUTS}
    X = np.empty(shapes["displacement"])
    V = np.empty(shapes["velocity"])
    Acc = np.empty(shapes["acceleration"])
    state = kern.padded_state(*kern.initial_state(u0, x0, v0))
    call_newmark(PuT, PsT, PrT, kern.coefficients, U, U2, 1, *state, sel, X, V, Acc)
    check_state(state, kern)
    return X, V, Acc


def check_state(state: tuple[np.ndarray, ...], kern: NewmarkKernel) -> None:
    """Divergence check on the final state only: once a value overflows, inf and nan
    propagate through every later step (products with the zero padding turn inf into nan),
    so a finite final state means a finite history (the inputs are checked finite)."""
    if not all(np.all(np.isfinite(v)) for v in state):
        s = kern.scheme
        raise TimeStepError(
            "the integration diverged (non-finite response); the time step is unstable "
            f"for this scheme (dt = {kern.dt_s:g} s, beta = {s.beta:g}, gamma = {s.gamma:g})"
        )


# ----------------------------------------------------------------------------- public API
def _bodies_index(system: SystemMatrices, bodies: Sequence[str] | None) -> np.ndarray:
    if bodies is None:
        return np.arange(system.n_bodies)
    idx = []
    for b in bodies:
        if b not in system.body_names:
            raise ParameterError(f"unknown body {b!r}; bodies are: {', '.join(system.body_names)}")
        idx.append(system.body_names.index(b))
    return np.asarray(idx, np.int64)


def _check_outputs(outputs: Sequence[str]) -> tuple[str, ...]:
    outs = tuple(outputs)
    for o in outs:
        if o not in OUTPUTS:
            raise ParameterError(f"unknown output {o!r}; use any of {', '.join(OUTPUTS)}")
    return outs


def base_input_array(y0: np.ndarray, y0dot: np.ndarray) -> np.ndarray:
    """u = [y0, y0'] per sample, shape (N, 2 m), C-contiguous."""
    d = np.asarray(y0, float)
    vel = np.asarray(y0dot, float)
    if d.ndim == 1:
        d = d[:, None]
    if vel.ndim == 1:
        vel = vel[:, None]
    if d.shape != vel.shape:
        raise InputDataError(
            f"input displacement and velocity shapes differ: {d.shape} vs {vel.shape}"
        )
    return np.concatenate([d, vel], axis=1)


def unpack_inputs(
    system: SystemMatrices, inputs
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    if isinstance(inputs, WheelInputs):
        if tuple(inputs.input_names) != tuple(system.input_names):
            raise ParameterError(
                f"inputs name {list(inputs.input_names)} but the model's inputs are "
                f"{list(system.input_names)}"
            )
        return inputs.time_s, inputs.displacement_m, inputs.velocity_m_s, inputs.dt_s
    try:
        y0, y0dot, dt = inputs
    except (TypeError, ValueError):
        raise ParameterError("inputs must be WheelInputs or a tuple (y0, y0dot, dt_s)") from None
    d = np.asarray(y0, float)
    vel = np.asarray(y0dot, float)
    if d.ndim == 1:
        d = d[:, None]
    if vel.ndim == 1:
        vel = vel[:, None]
    m = system.n_inputs
    if d.ndim != 2 or d.shape[1] != m or vel.shape != d.shape:
        raise InputDataError(
            f"input displacement and velocity must have shape (N, {m}) for the inputs "
            f"{', '.join(system.input_names)}; got {d.shape} and {vel.shape}"
        )
    if d.shape[0] < 2:
        raise InputDataError(f"inputs need at least two samples, got {d.shape[0]}")
    if not (np.all(np.isfinite(d)) and np.all(np.isfinite(vel))):
        raise InputDataError("wheel inputs contain NaN or infinite values")
    dt = float(dt)
    return dt * np.arange(d.shape[0]), d, vel, dt


def base_kernel(
    system: SystemMatrices, dt: float, method: str | NewmarkScheme = "average"
) -> NewmarkKernel:
    """Kernel of a base-excited model: u = [y0; y0'], F = [K0 C0] u (seed paper eq. 35)."""
    return build_kernel(
        system.mass,
        system.damping,
        system.stiffness,
        dt,
        method,
        np.hstack([system.input_stiffness, system.input_damping]),
    )


def newmark_fast(
    system: Model | SystemMatrices,
    inputs: WheelInputs | tuple[np.ndarray, np.ndarray, float],
    method: str | NewmarkScheme = "average",
    x0=None,
    v0=None,
    outputs: Sequence[str] = OUTPUTS,
    bodies: Sequence[str] | None = None,
) -> TimeResponse:
    """Newmark/HHT response of a base-excited model with the compiled kernel.

    Same results as :func:`wheelvib.analysis.transient.simulate` (within rounding, 1e-10
    relative), without the time-step check (:func:`wheelvib.analysis.transient.simulate`
    checks it and calls this).

    Parameters
    ----------
    system : Model or SystemMatrices
    inputs : WheelInputs or (y0 (N, m), y0dot (N, m), dt_s)
        Base displacement [m] and velocity [m/s] of each input, sampled every dt.
    method : str or NewmarkScheme
        Any scheme of :func:`wheelvib.analysis.newmark.get_scheme`.
    x0, v0 : array_like, shape (n,), optional
        Initial displacement [m] and velocity [m/s] (rest by default).
    outputs : sequence of str
        Which of ``displacement``, ``velocity``, ``acceleration`` to store; the others are
        returned as empty arrays of shape (0, n_selected).
    bodies : sequence of str, optional
        Store only these bodies (columns in this order); all by default.

    Returns
    -------
    TimeResponse
        ``body_names`` lists the stored bodies.
    """
    s = as_system(system)
    scheme = get_scheme(method)
    outs = _check_outputs(outputs)
    sel = _bodies_index(s, bodies)
    t, y0, y0dot, dt = unpack_inputs(s, inputs)
    kern = base_kernel(s, dt, scheme)
    X, V, Acc = _run_kernel(kern, y0, x0, v0, outs, sel, U2=y0dot)
    names = tuple(s.body_names[i] for i in sel)
    return TimeResponse(t, X, V, Acc, names, scheme)


def newmark_force(
    mass: np.ndarray,
    damping: np.ndarray,
    stiffness: np.ndarray,
    force: np.ndarray,
    dt: float,
    method: str | NewmarkScheme = "average",
    x0: np.ndarray | None = None,
    v0: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Compiled counterpart of :func:`wheelvib.analysis.newmark.newmark_integrate`.

    Integrates M x'' + C x' + K x = F(t) for a force history ``force`` (N, n) [N] and returns
    (x, v, a), each (N, n), equal to the reference within rounding.
    """
    F = np.asarray(force, float)
    if F.ndim == 1:
        F = F[:, None]
    M = np.asarray(mass, float)
    if F.ndim != 2 or F.shape[1] != M.shape[0] or F.shape[0] < 1:
        raise ParameterError(f"force must have shape (N, {M.shape[0]}), got {F.shape}")
    scheme = get_scheme(method)
    kern = build_kernel(M, damping, stiffness, dt, scheme)
    return _run_kernel(kern, F, x0, v0)


def run_recurrence(
    A: np.ndarray,
    B0: np.ndarray,
    B1: np.ndarray,
    C: np.ndarray,
    D: np.ndarray,
    u: np.ndarray,
    s0: np.ndarray,
    u_prev: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Run a generic two-sample-input linear recurrence with the compiled loop.

    s_{k+1} = A s_k + B0 u_k + B1 u_{k+1},   y_k = C s_k + D u_k.

    With ``u_prev`` (the input sample before ``u[0]``) the first step is taken from ``s0``
    into sample 0, which continues a previous chunk; otherwise ``s0`` is the state at sample 0.

    Parameters
    ----------
    A : ndarray, shape (ns, ns)
    B0, B1 : ndarray, shape (ns, p)
    C : ndarray, shape (q, ns)
    D : ndarray, shape (q, p)
    u : ndarray, shape (N, p)
    s0 : ndarray, shape (ns,)
    u_prev : ndarray, shape (p,), optional

    Returns
    -------
    y : ndarray, shape (N, q)
    s_last : ndarray, shape (ns,)
        State at the last sample (to continue with the next chunk, with ``u_prev = u[-1]``).
    """
    A = np.asarray(A, float)
    ns = A.shape[0]
    U = np.ascontiguousarray(u, dtype=float)
    if U.ndim == 1:
        U = U[:, None]
    p = U.shape[1]
    mats = [np.asarray(mm, float) for mm in (B0, B1, C, D)]
    if A.shape != (ns, ns) or mats[0].shape != (ns, p) or mats[1].shape != (ns, p):
        raise ParameterError(
            f"recurrence shapes do not match: A {A.shape}, B0 {mats[0].shape}, "
            f"B1 {mats[1].shape}, u {U.shape}"
        )
    q = mats[2].shape[0]
    if mats[2].shape != (q, ns) or mats[3].shape != (q, p):
        raise ParameterError(f"output maps must be C ({q}, {ns}) and D ({q}, {p})")
    s = np.array(s0, float).reshape(ns)
    up = np.zeros(p) if u_prev is None else np.array(u_prev, float).reshape(p)
    Y = np.empty((U.shape[0], q))
    args = tuple(np.ascontiguousarray(mm.T) for mm in (A, *mats)) + (
        U,
        s,
        up,
        u_prev is not None,
        Y,
    )
    if NUMBA_AVAILABLE:
        _recurrence_compiled(*args)
    else:
        warn_fallback()
        _recurrence_numpy(*args)
    return Y, s


def first_call_seconds() -> dict[str, float]:
    """Time the first call of each compiled kernel in this process (compile or cache load).

    Returns ``{"newmark": seconds, "recurrence": seconds}``; both ~0 for the numpy fallback.
    The figure depends on whether numba's on-disk cache is warm: a cold cache compiles.
    """
    out = {}
    n = 2
    kern = build_kernel(np.eye(n), 0.1 * np.eye(n), 4.0 * np.eye(n), 0.01, "average")
    U = np.zeros((4, n))
    t0 = time.perf_counter()
    _run_kernel(kern, U)
    out["newmark"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    run_recurrence(np.eye(n), np.eye(n), np.eye(n), np.eye(n), np.eye(n), U, np.zeros(n))
    out["recurrence"] = time.perf_counter() - t0
    return out
