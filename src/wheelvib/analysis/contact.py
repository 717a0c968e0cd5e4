"""Wheels that carry no tension and cushion bottoming in the Newmark time route.

The law (docs/contact.md)
-------------------------
The linear model M x'' + C x' + K x = K0 y0 + C0 y0' (seed paper eqs. 34-35) moves about the
static equilibrium under gravity (:mod:`wheelvib.model.statics`), x being each body's
displacement from it. Two kinds of *contact element* make it piecewise linear:

* a **ground link** (a tyre: stiffness k and damping c between body i and input p, static
  compression d_s = f_s / k) under the ``unilateral`` law pushes with

      f = max(0, k (d_s + y0_p - x_i) + c (y0_p' - x_i')),

  so it never pulls. Where the linear force f_lin = k (d_s + y0 - x) + c (y0' - x') is
  positive the equations are exactly the linear model's; otherwise the element adds to the
  linear model's equation of body i the correction max(0, -f_lin), which cancels the tyre's
  pull: the wheel is airborne. A ground link under the ``linear`` law is only monitored.
* a **cushion stop** (the ``[cushion]`` link between occupant body i above and seat body j
  below, static compression delta_s, thickness h, stop stiffness k_b and damping c_b) adds
  the force f_b = max(0, k_b (delta - h) + c_b delta') pushing i up and j down, with
  delta = delta_s + x_j - x_i the link's total compression.

Both have the form ``correction_e = max(0, w_e)`` along a direction u_e (u = e_i - e_j, the
lower node dropped when it is an input), with w_e affine in the state:

    w_e = s_e [k_e (o_e + Delta_e) + c_e Delta_e'],    Delta_e = (x_j or y0_p) - x_i,

s_e = -1, o_e = d_s for a ground link; s_e = +1, o_e = delta_s - h, k_e = k_b, c_e = c_b for
a stop. The right-hand side max(0, .) is continuous in the state (a kink, no jump), so the
equations are a Lipschitz piecewise-linear ODE.

Note what the damper does in this law (stated in the issue and kept): the force of an element
is zero when k (o + Delta) + c Delta' <= 0, so a separating tyre releases while its spring is
still compressed by c/k * (separation speed), and an approaching one engages c/k * (closing
speed) before geometric touch-down (c/k = 8.3 ms for paper13's casters, 83 ms for its rear
tyres). The default cushion stop has no damper (c_b = 0) and engages exactly at h.

The step (docs/contact.md)
--------------------------
The integrator is the project's Newmark/HHT-alpha scheme in the acceleration form of
:mod:`wheelvib.analysis.fast`, with the contact forces G = sum_e u_e g_e treated as part of
the load and resolved implicitly at t_{n+1} (for HHT: (1 + alpha) G_{n+1} - alpha G_n, like
any load). The linear step gives a prediction (x*, v*, a*); the correction of the step is

    a_{n+1} = a* + (1 + alpha) M_eff^-1 U g,   x_{n+1} = x* + beta dt^2 (...),
    v_{n+1} = v* + gamma dt (...),

and, w being affine, w_{n+1} = w* - diag(s lambda) Q g with Q = U^T M_eff^-1 U and
lambda_e = (1 + alpha)(k_e beta dt^2 + c_e gamma dt). So g solves the piecewise-linear system

    g = max(0, w* - (D - I) g),    D = I + diag(s lambda) Q,

a linear complementarity problem whose matrix D is a P-matrix (the step is the minimiser of
a strictly convex function: the contact forces are monotone in the step's acceleration), so
it has exactly one solution. It is found by an active-set iteration: with S the set of
elements whose correction is active (airborne tyres, engaged stops), g_S solves the
|S| x |S| system D_SS g_S = w*_S (through the precomputed columns M_eff^-1 u_e); S is
updated from the signs of g and w until it is consistent (usually one pass; Murty's
least-index principal pivoting, which terminates for P-matrices, takes over after a few
passes). While every correction is zero the step is the linear kernel's arithmetic plus
the evaluation of w. Because the law is continuous the scheme stays second order: the
force has a kink, not a jump, inside the step where an element switches.

The compiled per-step functions
-------------------------------
:func:`contact_correction` and :func:`contact_statistics_update` are standalone numba
functions on one configuration's arrays, so a batch kernel stepping B configurations can call
them for each (the compiled loop here inlines the same code)::

    n_active = contact_correction(x, v, a, U, U2, k, el_int, el_num, McT, Dm,
                                  bx, gv, onep, active, g, w, work_f, work_i)
    contact_statistics_update(k, first, x, U, active, w, el_int, el_num, stats, prev, Fe)

* ``x, v, a`` (npad,) float: the linear step's prediction at t_{n+1} (zero-padded as in
  :mod:`wheelvib.analysis.fast`), corrected in place; for HHT ``a`` is the algorithm's
  acceleration (the caller then updates the equilibrium acceleration r from it).
* ``U, U2`` (N, m) float, ``k`` int: y0 and y0' of every input; row k is t_{n+1}.
* ``el_int`` (ne, 3) int64: upper body, lower body (-1: an input), input index (-1: a body).
* ``el_num`` (ne, 6) float: s_e, k_e, c_e, o_e, static compression, corrected (1.0) or
  monitored only (0.0) (:meth:`ContactElements.packed`).
* ``McT`` (ne, npad) float: rows M_eff^-1 u_e; ``Dm`` (ne, ne) float: D; ``bx, gv, onep``:
  beta dt^2, gamma dt, 1 + alpha (:func:`contact_maps`).
* ``active`` (ne,) int64 out: 1 where the correction is active; ``g, w`` (ne,) float out:
  the corrections [N] and the final w [N].
* ``work_f`` float, length >= ne (2 ne + 3); ``work_i`` int64, length >= ne + 1: scratch
  that also caches the inverse of D_SS of the last active set between steps, so allocate
  them once per configuration (zeros) and keep them with its state.
* Returns the number of active elements, or -1 - that number if the iteration did not
  settle (not seen in practice; counted and reported).
* ``contact_statistics_update`` accumulates sample k into ``stats`` (ne, 6) =
  [flagged samples, switch-ons, max w, min w, max compression, min compression] (initialise
  the extremes to -inf / +inf), ``prev`` (ne,) int64 the previous sample's flags, ``first``
  True for a run's sample 0; ``Fe`` (N or 0, ne) receives the element forces.

:func:`newmark_contact_reference` is the clear, slow reference: the textbook displacement
form of :func:`wheelvib.analysis.newmark.newmark_integrate` with the contact forces solved
by a semismooth Newton iteration on the full n x n system every step. The compiled path
equals it to 1e-10 (tests/analysis/test_contact.py); both are checked against a stiff ODE
solver with event location and against closed forms (tests/verification).

Chunked rides: :class:`ContactStream` carries the state (including the active set and the
statistics) from chunk to chunk, like :class:`wheelvib.analysis.streaming.NewmarkStream`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg

from wheelvib.analysis.contact_law import (
    N_STATS,
    contact_correction,
    contact_settle,
    contact_statistics_update,
    contact_step,
    element_values,
    record_sample,
)
from wheelvib.analysis.fast import (
    NUMBA_AVAILABLE,
    OUTPUTS,
    NewmarkKernel,
    _direct_output,
    _write_sample,
    base_kernel,
    check_state,
    unpack_inputs,
)
from wheelvib.analysis.fused import FusedStream
from wheelvib.analysis.modal import as_system
from wheelvib.analysis.newmark import NewmarkScheme, _coefficients, get_scheme
from wheelvib.analysis.responses import (
    BottomingStatistics,
    ContactStatistics,
    TimeResponse,
    WheelContact,
)
from wheelvib.analysis.step import STEP_ALPHA, correct, finish, predict, solve
from wheelvib.analysis.streaming import (
    ComfortConsumer,
    Consumer,
    FusionPlan,
    PeakRmsConsumer,
    _plan_or_refuse,
    drive_chunks,
    fused_load,
    fused_stream,
)
from wheelvib.analysis.timestep import check_time_step
from wheelvib.errors import InputDataError, ModelError, ParameterError, TimeStepError
from wheelvib.excitation.base import WheelInputs
from wheelvib.jit import njit_contract, warn_fallback
from wheelvib.model.assembly import SystemMatrices
from wheelvib.model.statics import STANDARD_GRAVITY_M_S2, StaticEquilibrium, check_statics
from wheelvib.model.topology import CONTACT_LAWS, Model

__all__ = [
    "BottomingStatistics",
    "ContactElements",
    "ContactStatistics",
    "ContactStream",
    "WheelContact",
    "contact_correction",
    "contact_elements",
    "contact_maps",
    "contact_setup",
    "contact_statistics_update",
    "newmark_contact",
    "newmark_contact_reference",
    "resolve_contact",
    "simulate_contact",
    "simulate_contact_stream",
    "simulate_contact_summary",
    "uses_contact",
]

_N_STATS = N_STATS  # the kernel's per-element statistics (contact_law.N_STATS)


# ----------------------------------------------------------------------------- elements
@dataclass(frozen=True)
class ContactElements:
    """The contact elements of a model (module docstring), in the kernel's order.

    Attributes
    ----------
    names : tuple of str
        Element names: the ground link's name, or ``"<cushion link>:stop"``.
    kinds : tuple of str
        ``"ground"`` or ``"stop"``.
    links : tuple of str
        The link each element belongs to.
    inputs : tuple of (str or None)
        The input of a ground element.
    laws : tuple of str
        ``"linear"`` or ``"unilateral"`` (ground), ``"stop"``.
    upper, lower, input_index : ndarray of int, shape (ne,)
        Upper body; lower body (-1 when the lower node is an input); input (-1 otherwise).
    sign, stiffness, damping, offset, static_compression : ndarray, shape (ne,)
        s_e, k_e [N/m], c_e [N*s/m], o_e [m] and the static compression [m].
    corrected : ndarray of bool, shape (ne,)
        True where the law is applied (unilateral ground links, stops); False where the
        element is only monitored (linear ground links).
    static_force_n : ndarray, shape (ne,)
        Static force of the link [N] (ground links; 0 for a stop).
    thickness_m : float or None
        Cushion thickness h of the stop, if any.
    body_names, input_names : tuple of str
    gravity_m_s2 : float
    """

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    links: tuple[str, ...]
    inputs: tuple[str | None, ...]
    laws: tuple[str, ...]
    upper: np.ndarray
    lower: np.ndarray
    input_index: np.ndarray
    sign: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    offset: np.ndarray
    static_compression: np.ndarray
    corrected: np.ndarray
    static_force_n: np.ndarray
    thickness_m: float | None
    body_names: tuple[str, ...]
    input_names: tuple[str, ...]
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2

    @property
    def n(self) -> int:
        return len(self.names)

    @property
    def nonlinear(self) -> bool:
        """True when some element is corrected (the run differs from the linear model)."""
        return bool(np.any(self.corrected))

    def directions(self) -> np.ndarray:
        """U, shape (n_bodies, ne): column e is u_e = e_upper - e_lower."""
        U = np.zeros((len(self.body_names), self.n))
        for e in range(self.n):
            U[self.upper[e], e] += 1.0
            if self.lower[e] >= 0:
                U[self.lower[e], e] -= 1.0
        return U

    def packed(self) -> tuple[np.ndarray, np.ndarray]:
        """(el_int (ne, 3) int64, el_num (ne, 6) float) for the compiled functions."""
        el_int = np.ascontiguousarray(
            np.stack([self.upper, self.lower, self.input_index], axis=1).astype(np.int64)
        ).reshape(self.n, 3)
        el_num = np.ascontiguousarray(
            np.stack(
                [
                    self.sign,
                    self.stiffness,
                    self.damping,
                    self.offset,
                    self.static_compression,
                    self.corrected.astype(float),
                ],
                axis=1,
            ),
            dtype=float,
        ).reshape(self.n, 6)
        return el_int, el_num

    def evaluate(
        self, x: np.ndarray, v: np.ndarray, y0: np.ndarray, y0dot: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """w and the total compression of every element, for states of shape (..., n)."""
        x = np.asarray(x, float)
        v = np.asarray(v, float)
        y0 = np.asarray(y0, float)
        y0dot = np.asarray(y0dot, float)
        shape = x.shape[:-1] + (self.n,)
        d = np.empty(shape)
        dd = np.empty(shape)
        for e in range(self.n):
            i, j, p = self.upper[e], self.lower[e], self.input_index[e]
            if j >= 0:
                d[..., e] = x[..., j] - x[..., i]
                dd[..., e] = v[..., j] - v[..., i]
            else:
                d[..., e] = y0[..., p] - x[..., i]
                dd[..., e] = y0dot[..., p] - v[..., i]
        w = self.sign * (self.stiffness * (self.offset + d) + self.damping * dd)
        return w, self.static_compression + d

    def engaged(self, w: np.ndarray) -> np.ndarray:
        """The unilateral condition, elementwise over w (..., ne): the law is applied and
        its correction max(0, w) is not zero (numpy counterpart of
        :func:`wheelvib.analysis.contact_law.engaged`)."""
        return self.corrected & (np.asarray(w, float) > 0)

    def flagged(self, w: np.ndarray, active: np.ndarray) -> np.ndarray:
        """Counted samples: the active correction of a corrected element, tension (w > 0)
        of a monitored one (numpy counterpart of :func:`~wheelvib.analysis.contact_law.
        flagged`)."""
        return np.where(self.corrected, np.asarray(active, bool), np.asarray(w, float) > 0)

    def forces(self, w: np.ndarray) -> np.ndarray:
        """Element force [N] from w: tyre force (>= 0 when corrected, f_lin when linear) or
        the stop's force."""
        w = np.asarray(w, float)
        ground = self.sign < 0
        corr = self.corrected
        out = np.where(ground, np.where(corr, np.maximum(0.0, -w), -w), np.maximum(0.0, w))
        return out


def resolve_contact(model_or_system: Model | SystemMatrices, contact: str | None) -> dict[str, str]:
    """The contact law of every input: ``contact`` for all, or the model's own (``None``).

    A :class:`SystemMatrices` carries no law: ``None`` means linear for it.
    """
    if contact is not None and contact not in CONTACT_LAWS:
        raise ParameterError(
            f"contact must be one of {', '.join(map(repr, CONTACT_LAWS))} or None, got {contact!r}"
        )
    if isinstance(model_or_system, Model):
        names = model_or_system.input_names
        if contact is None:
            return {p: model_or_system.contact.law_of(p) for p in names}
        return {p: contact for p in names}
    s = as_system(model_or_system)
    return {p: (contact or "linear") for p in s.input_names}


def uses_contact(model_or_system: Model | SystemMatrices, contact: str | None = None) -> bool:
    """True when a run with ``contact`` differs from the linear model: some input is
    unilateral, or the model has a cushion thickness."""
    laws = resolve_contact(model_or_system, contact)
    if any(law == "unilateral" for law in laws.values()):
        return True
    return isinstance(model_or_system, Model) and model_or_system.cushion is not None


def contact_setup(
    model: Model,
    contact: str | None = None,
    *,
    system: SystemMatrices | None = None,
    equilibrium: StaticEquilibrium | None = None,
) -> tuple[dict[str, str], bool, ContactElements | None]:
    """(:func:`resolve_contact`, :func:`uses_contact`, :func:`contact_elements` when a run
    uses contact, else None) of ``model`` under ``contact``: what a ride's plan holds.

    Parameters
    ----------
    model : Model
    contact : {"linear", "unilateral"}, optional
        ``None``: the model's own laws.
    system, equilibrium : optional
        ``assemble(model)`` and its static equilibrium, if the caller holds them.
    """
    laws = resolve_contact(model, contact)
    with_contact = uses_contact(model, contact)
    elements = (
        contact_elements(model, contact, system=system, equilibrium=equilibrium)
        if with_contact
        else None
    )
    return laws, with_contact, elements


def contact_elements(
    model_or_system: Model | SystemMatrices,
    contact: str | None = None,
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
    *,
    system: SystemMatrices | None = None,
    equilibrium: StaticEquilibrium | None = None,
) -> ContactElements:
    """The contact elements of a model under contact law ``contact``.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
        With a :class:`SystemMatrices` the ground links are read from K0 and C0 (one element
        per body-input pair; parallel links merge), there is no cushion stop, and the
        static state is the unloaded-spring solve K x_s = -g m (m =
        :attr:`~wheelvib.model.assembly.SystemMatrices.gravity_load_kg`, the 1-D models'
        statics). Matrices of a planar model (a pitch DOF) are refused: their static loads
        come from the model file's level-chair statics (docs/planar.md).
    contact : {"linear", "unilateral"} or None
        Law of every ground link; ``None``: the model's own ``[contact]`` law.
    gravity_m_s2 : float
    system : SystemMatrices, optional
        ``assemble(model)`` of a :class:`Model`, if the caller holds it (its static
        equilibrium is solved without assembling again).
    equilibrium : StaticEquilibrium, optional
        ``static_equilibrium(model, gravity_m_s2)``, if the caller holds it (checked, not
        solved again; the contact law does not change it).

    Raises
    ------
    ModelError
        A unilateral ground link statically in tension or without stiffness, or a cushion
        not compressed or compressed beyond its thickness at rest (:func:`check_statics`);
        system matrices with a pitch DOF.
    """
    laws = resolve_contact(model_or_system, contact)
    if isinstance(model_or_system, Model):
        model = model_or_system
        if contact is not None:
            model = model.with_contact(contact)
        eq = check_statics(model, gravity_m_s2, system=system, equilibrium=equilibrium)
        bi = {b: i for i, b in enumerate(model.body_names)}
        ii = {p: i for i, p in enumerate(model.input_names)}
        rows: list[dict[str, Any]] = []
        by_name = {ln.name: ln for ln in model.links}
        for load in eq.links:
            if not load.ground:
                continue
            ln = by_name[load.name]
            law = laws[load.lower]
            k, c = float(ln.stiffness_n_per_m), float(ln.damping_n_s_per_m)
            rows.append(
                dict(
                    name=ln.name,
                    kind="ground",
                    link=ln.name,
                    input=load.lower,
                    law=law,
                    up=bi[load.upper],
                    lo=-1,
                    inp=ii[load.lower],
                    sign=-1.0,
                    k=k,
                    c=c,
                    off=load.compression_m,
                    stat=load.compression_m,
                    corr=law == "unilateral",
                    fs=load.force_n,
                )
            )
        thickness = None
        cu = model.cushion
        if cu is not None:
            load = eq.link(cu.link)
            lower_is_input = load.lower in ii
            rows.append(
                dict(
                    name=f"{cu.link}:stop",
                    kind="stop",
                    link=cu.link,
                    input=None,
                    law="stop",
                    up=bi[load.upper],
                    lo=-1 if lower_is_input else bi[load.lower],
                    inp=ii[load.lower] if lower_is_input else -1,
                    sign=1.0,
                    k=float(cu.bottoming_stiffness_n_per_m),
                    c=float(cu.bottoming_damping_n_s_per_m),
                    off=load.compression_m - cu.thickness_m,
                    stat=load.compression_m,
                    corr=True,
                    fs=0.0,
                )
            )
            thickness = float(cu.thickness_m)
        body_names, input_names, g = model.body_names, model.input_names, eq.gravity_m_s2
    else:
        s = as_system(model_or_system)
        g = float(gravity_m_s2)
        if not (math.isfinite(g) and g > 0):
            raise ModelError(f"gravity must be a positive number of m/s^2, got {gravity_m_s2!r}")
        gravity_kg = s.gravity_load_kg
        pitch = [b for b, m in zip(s.body_names, gravity_kg, strict=True) if m == 0.0]
        pitch += [b for b in s.body_names if b.endswith("_pitch") and b not in pitch]
        if pitch:
            raise ModelError(
                f"contact: the system matrices have pitch DOF {pitch[0]!r} (a planar model); "
                "its static tyre loads follow the level-chair statics of the model file "
                "(the load split from the geometry, docs/planar.md), which bare matrices do "
                "not carry: pass the Model itself"
            )
        xs = np.linalg.solve(s.stiffness, -g * gravity_kg)
        total_weight = float(np.sum(gravity_kg)) * g
        rows = []
        for p, pname in enumerate(s.input_names):
            for i in range(s.n_bodies):
                k, c = float(s.input_stiffness[i, p]), float(s.input_damping[i, p])
                if k == 0.0 and c == 0.0:
                    continue
                law = laws[pname]
                d = float(-xs[i])
                name = f"{s.body_names[i]}-{pname}"
                if law == "unilateral" and (k <= 0.0 or k * d <= 1e-12 * total_weight):
                    raise ModelError(
                        f"contact: ground link {name!r} cannot carry its static load "
                        f"(stiffness {k:g} N/m, static force {k * d:.6g} N); a unilateral "
                        "contact needs a compressed spring"
                    )
                rows.append(
                    dict(
                        name=name,
                        kind="ground",
                        link=name,
                        input=pname,
                        law=law,
                        up=i,
                        lo=-1,
                        inp=p,
                        sign=-1.0,
                        k=k,
                        c=c,
                        off=d,
                        stat=d,
                        corr=law == "unilateral",
                        fs=k * d,
                    )
                )
        thickness, body_names, input_names = None, s.body_names, s.input_names

    def col(key, dtype=float):
        return np.array([r[key] for r in rows], dtype=dtype)

    return ContactElements(
        names=tuple(r["name"] for r in rows),
        kinds=tuple(r["kind"] for r in rows),
        links=tuple(r["link"] for r in rows),
        inputs=tuple(r["input"] for r in rows),
        laws=tuple(r["law"] for r in rows),
        upper=col("up", np.int64),
        lower=col("lo", np.int64),
        input_index=col("inp", np.int64),
        sign=col("sign"),
        stiffness=col("k"),
        damping=col("c"),
        offset=col("off"),
        static_compression=col("stat"),
        corrected=col("corr", bool),
        static_force_n=col("fs"),
        thickness_m=thickness,
        body_names=tuple(body_names),
        input_names=tuple(input_names),
        gravity_m_s2=g,
    )


@dataclass(frozen=True)
class ContactMaps:
    """Everything the compiled loop needs for one model, scheme, dt and element set.

    Attributes
    ----------
    PuT, PsT, PrT : ndarray
        The linear kernel's padded maps (:meth:`wheelvib.analysis.fast.NewmarkKernel.padded`).
    coefficients : ndarray, shape (7,)
        The linear kernel's step coefficients.
    el_int, el_num : ndarray
        The packed elements (:meth:`ContactElements.packed`).
    McT : ndarray, shape (ne, npad)
        Rows M_eff^-1 u_e, zero-padded.
    D : ndarray, shape (ne, ne)
        D = I + diag(s lambda) Q (module docstring).
    factors : tuple of float
        (beta dt^2, gamma dt, 1 + alpha).
    """

    PuT: np.ndarray
    PsT: np.ndarray
    PrT: np.ndarray
    coefficients: np.ndarray
    el_int: np.ndarray
    el_num: np.ndarray
    McT: np.ndarray
    D: np.ndarray
    factors: tuple[float, float, float]


def contact_maps(kernel: NewmarkKernel, elements: ContactElements) -> ContactMaps:
    """The correction's maps for a linear kernel of :func:`wheelvib.analysis.fast.base_kernel`:
    Mc = M_eff^-1 U, Q = U^T Mc, lambda_e = (1 + alpha)(k_e beta dt^2 + c_e gamma dt),
    D = I + diag(s lambda) Q, with M_eff = M + (1 + alpha)(gamma dt C + beta dt^2 K) as in
    :func:`wheelvib.analysis.fast.build_kernel`."""
    s, dt = kernel.scheme, kernel.dt_s
    onep = 1.0 + s.alpha
    m_eff = kernel.mass + onep * (
        s.gamma * dt * kernel.damping + s.beta * dt * dt * kernel.stiffness
    )
    U = elements.directions()
    Mc = np.linalg.solve(m_eff, U) if elements.n else np.zeros((kernel.n, 0))
    Q = U.T @ Mc
    lam = onep * (elements.stiffness * s.beta * dt * dt + elements.damping * s.gamma * dt)
    D = np.eye(elements.n) + (elements.sign * lam)[:, None] * Q
    McT = np.zeros((elements.n, kernel.npad))
    McT[:, : kernel.n] = Mc.T
    el_int, el_num = elements.packed()
    PuT, PsT, PrT = kernel.padded()
    return ContactMaps(
        PuT,
        PsT,
        PrT,
        kernel.coefficients,
        el_int,
        el_num,
        np.ascontiguousarray(McT),
        np.ascontiguousarray(D),
        (s.beta * dt * dt, s.gamma * dt, onep),
    )


# ----------------------------------------------------------------------------- kernel
def _contact_loop(
    PuT, PsT, PrT, c, U, U2, start, x, v, a, r, sel, X, V, Acc,
    el_int, el_num, McT, Dm, active, g, w, stats, prev, diag, Fe,
):  # fmt: skip  # pragma: no cover - compiled; covered through newmark_contact
    """:func:`wheelvib.analysis.fast._newmark_loop` plus the contact correction.

    Every step is the step of :mod:`wheelvib.analysis.step` (predict, solve, correct x and
    v, finish), with :func:`_contact_step` (the law of :mod:`wheelvib.analysis.contact_law`)
    between the corrector and the finish, so that the HHT equilibrium acceleration r is
    updated from the corrected acceleration. ``stats`` (ne, 6), ``prev`` (ne,) and
    ``active`` carry the statistics and the contact state across chunks; ``diag`` =
    [steps whose iteration did not settle, steps with an active correction]; ``Fe`` (N or
    0, ne) receives the element forces.
    """
    npad = x.shape[0]
    n = PsT.shape[0] // 2
    ne = el_int.shape[0]
    hht = c[STEP_ALPHA] != 0.0
    direct = _direct_output(sel, X, V, Acc, n)
    xt = np.zeros(npad)
    vt = np.zeros(npad)
    an = np.zeros(npad)
    work_f = np.zeros(ne * (2 * ne + 3))
    work_i = np.zeros(ne + 1, dtype=np.int64)
    nact = np.zeros(1, dtype=np.int64)
    for e in range(ne):
        if active[e] != 0:
            nact[0] = 1
    if start == 1:
        _write_sample(0, x, v, a, r, hht, sel, X, V, Acc, direct)
        element_values(x, v, U, U2, 0, el_int, el_num, w)
        record_sample(0, True, x, U, active, w, el_int, el_num, stats, prev, Fe)
    for k in range(start, U.shape[0]):
        predict(c, x, v, a, xt, vt, an)
        solve(PuT, PsT, PrT, c, U, U2, k, xt, vt, r, an)
        correct(c, x, v, xt, vt, an)
        if contact_step(
            c, x, v, an, U, U2, k, el_int, el_num, McT, Dm, active, g, w, diag, nact,
            work_f, work_i,
        ):  # fmt: skip
            contact_settle(
                c, x, v, an, U, U2, k, el_int, el_num, McT, Dm, active, g, w, diag, nact,
                work_f, work_i,
            )  # fmt: skip
        finish(c, a, r, an)
        _write_sample(k, x, v, a, r, hht, sel, X, V, Acc, direct)
        record_sample(k, False, x, U, active, w, el_int, el_num, stats, prev, Fe)


_contact_loop_compiled = njit_contract(_contact_loop)


# ----------------------------------------------------------------------------- state
@dataclass
class _RunState:
    """Everything the kernel carries from one chunk to the next."""

    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    r: np.ndarray
    active: np.ndarray
    g: np.ndarray
    w: np.ndarray
    stats: np.ndarray
    prev: np.ndarray
    diag: np.ndarray = field(default_factory=lambda: np.zeros(2))


def _initial_state(
    kernel: NewmarkKernel,
    elements: ContactElements,
    u0: np.ndarray,
    ud0: np.ndarray,
    x0=None,
    v0=None,
) -> _RunState:
    """State at sample 0: the contact forces from (x0, v0, y0(0)), then the acceleration
    from equilibrium M a0 = F0 + U g0 - C v0 - K x0 (so a start above the ground falls)."""
    n = kernel.n
    x = np.zeros(n) if x0 is None else np.array(x0, float).reshape(n)
    v = np.zeros(n) if v0 is None else np.array(v0, float).reshape(n)
    w, _ = elements.evaluate(x, v, u0, ud0)
    active = elements.engaged(w).astype(np.int64)
    g = np.where(active != 0, w, 0.0)
    f = (
        kernel.input_map @ np.concatenate([u0, ud0])
        - kernel.damping @ v
        - kernel.stiffness @ x
        + elements.directions() @ g
    )
    acc = np.linalg.solve(kernel.mass, f)
    xs, vs, as_, rs = kernel.padded_state(x, v, acc, acc.copy())
    ne = elements.n
    stats = np.zeros((ne, _N_STATS))
    stats[:, 2] = -np.inf
    stats[:, 3] = np.inf
    stats[:, 4] = -np.inf
    stats[:, 5] = np.inf
    return _RunState(
        xs, vs, as_, rs, active, g, np.array(w, float), stats, np.zeros(ne, np.int64),
    )  # fmt: skip


def _call_contact(*args) -> None:
    if not NUMBA_AVAILABLE:
        warn_fallback()
    _contact_loop_compiled(*args)


def _advance(
    kernel: NewmarkKernel,
    maps: ContactMaps,
    state: _RunState,
    Y: np.ndarray,
    Yd: np.ndarray,
    start: int,
    sel: np.ndarray,
    X: np.ndarray,
    V: np.ndarray,
    A: np.ndarray,
    Fe: np.ndarray,
) -> None:
    _call_contact(
        maps.PuT, maps.PsT, maps.PrT, maps.coefficients, Y, Yd, start,
        state.x, state.v, state.a, state.r, sel, X, V, A,
        maps.el_int, maps.el_num, maps.McT, maps.D,
        state.active, state.g, state.w, state.stats, state.prev, state.diag, Fe,
    )  # fmt: skip
    check_state((state.x, state.v, state.a, state.r), kernel)


# ----------------------------------------------------------------------------- statistics
def _statistics(
    elements: ContactElements,
    stats: np.ndarray,
    dt: float,
    n_samples: int,
    unconverged: int,
    force_history: np.ndarray | None,
) -> ContactStatistics:
    wheels: dict[str, WheelContact] = {}
    bottoming = None
    per_input: dict[str, int] = {}
    for p in elements.inputs:
        if p is not None:
            per_input[p] = per_input.get(p, 0) + 1
    w_max, w_min = stats[:, 2], stats[:, 3]
    f_a = elements.forces(w_max)
    f_b = elements.forces(w_min)
    f_max, f_min = np.maximum(f_a, f_b), np.minimum(f_a, f_b)  # forces are monotone in w
    for e in range(elements.n):
        st = stats[e]
        if elements.kinds[e] == "ground":
            p = elements.inputs[e]
            uni = elements.laws[e] == "unilateral"
            key = p if per_input[p] == 1 else f"{p}/{elements.links[e]}"
            wheels[key] = WheelContact(
                input_name=p,
                link=elements.links[e],
                law=elements.laws[e],
                airborne_s=float(st[0] * dt) if uni else 0.0,
                lift_offs=int(st[1]) if uni else 0,
                max_force_n=float(f_max[e]),
                min_force_n=float(f_min[e]),
                static_force_n=float(elements.static_force_n[e]),
                tension_s=0.0 if uni else float(st[0] * dt),
                max_compression_m=float(st[4]),
                min_compression_m=float(st[5]),
            )
        else:
            bottoming = BottomingStatistics(
                link=elements.links[e],
                thickness_m=float(elements.thickness_m),
                static_compression_m=float(elements.static_compression[e]),
                bottomed_s=float(st[0] * dt),
                bottomings=int(st[1]),
                max_compression_m=float(st[4]),
                max_stop_force_n=float(f_max[e]),
            )
    return ContactStatistics(
        wheels, bottoming, float(dt), int(n_samples), int(unconverged), elements.names,
        force_history,
    )  # fmt: skip


def statistics_from_history(
    elements: ContactElements,
    w: np.ndarray,
    comp: np.ndarray,
    active: np.ndarray,
    dt: float,
) -> ContactStatistics:
    """:class:`ContactStatistics` from histories (N, ne) of w, compression and the active set
    (the reference path; the kernel accumulates the same counts step by step)."""
    w = np.asarray(w, float)
    comp = np.asarray(comp, float)
    active = np.asarray(active, bool)
    force = elements.forces(w)
    flag = elements.flagged(w, active)
    stats = np.zeros((elements.n, _N_STATS))
    stats[:, 0] = flag.sum(axis=0)
    stats[:, 1] = np.sum(flag[1:] & ~flag[:-1], axis=0)
    stats[:, 2] = w.max(axis=0)
    stats[:, 3] = w.min(axis=0)
    stats[:, 4] = comp.max(axis=0)
    stats[:, 5] = comp.min(axis=0)
    return _statistics(elements, stats, dt, w.shape[0], 0, force)


# ----------------------------------------------------------------------------- reference
def newmark_contact_reference(
    system: SystemMatrices,
    elements: ContactElements,
    y0: np.ndarray,
    y0dot: np.ndarray,
    dt: float,
    method: str | NewmarkScheme = "average",
    x0=None,
    v0=None,
) -> tuple[np.ndarray, ...]:
    """Reference integration with contact: textbook Newmark/HHT + Newton every step.

    The displacement form of :func:`wheelvib.analysis.newmark.newmark_integrate`, with the
    contact forces G(x, v) = sum_e u_e max(0, w_e) of the corrected elements added to the
    load ((1 + alpha) G_{n+1} - alpha G_n for HHT). Each step solves

        K_hat x_{n+1} - (1 + alpha) G(x_{n+1}, v_{n+1}(x_{n+1})) = rhs_n,
        v_{n+1} = a1 (x_{n+1} - x_n) - a4 v_n - a5 a_n,

    by a semismooth Newton iteration on the full n x n system from x_n (residual
    R = K_hat x - (1 + alpha) G - rhs, generalised Jacobian
    K_hat + (1 + alpha) sum_{active} s_e (k_e + a1 c_e) u_e u_e^T with the active set of the
    iterate, one LU per iteration) until the active set no longer changes and the increment
    is at round-off (the residual is piecewise linear: on the right set one step is exact).
    If it has not settled after 50 iterations, every active set is tried (the step's
    solution is unique). Slow and plain: the check of the compiled path.

    Returns
    -------
    x, v, a : ndarray, shape (N, n)
        a is the acceleration in equilibrium with the state, M^-1 (F + G - C v - K x).
    w, compression, active : ndarray, shape (N, ne)
        Each element's w, total compression [m] and whether its correction is active.
    """
    s = get_scheme(method)
    M = np.asarray(system.mass, float)
    C = np.asarray(system.damping, float)
    K = np.asarray(system.stiffness, float)
    Y = np.asarray(y0, float)
    Yd = np.asarray(y0dot, float)
    F = system.force(Y, Yd)
    N, n = F.shape
    ne = elements.n
    U = elements.directions()
    corr = elements.corrected
    al = s.alpha
    a0, a1, a2, a3, a4, a5 = _coefficients(dt, s)
    k_hat = M * a0 + (1.0 + al) * (a1 * C + K)
    jac_w = elements.sign * (elements.stiffness + a1 * elements.damping)  # -dw_e/d(u_e^T x)

    def contact_force(xk, vk, k):
        w, comp = elements.evaluate(xk, vk, Y[k], Yd[k])
        act = elements.engaged(w)
        return U @ np.where(act, w, 0.0), w, comp, act

    x = np.zeros((N, n))
    v = np.zeros((N, n))
    acc = np.zeros((N, n))
    W = np.zeros((N, ne))
    CP = np.zeros((N, ne))
    ACT = np.zeros((N, ne), bool)
    x[0] = 0.0 if x0 is None else np.asarray(x0, float)
    v[0] = 0.0 if v0 is None else np.asarray(v0, float)
    G, W[0], CP[0], ACT[0] = contact_force(x[0], v[0], 0)
    acc[0] = np.linalg.solve(M, F[0] + G - C @ v[0] - K @ x[0])
    a_alg = acc[0].copy()
    for k in range(N - 1):
        xk, vk, ak = x[k], v[k], a_alg
        rhs = (
            (1.0 + al) * F[k + 1]
            - al * F[k]
            + al * (C @ vk + K @ xk)
            + M @ (a0 * xk + a2 * vk + a3 * ak)
            + (1.0 + al) * (C @ (a1 * xk + a4 * vk + a5 * ak))
            - al * G
        )

        def velocity(xn, xk=xk, vk=vk, ak=ak):
            return a1 * (xn - xk) - a4 * vk - a5 * ak

        def newton(x_it, act, rhs=rhs, k=k, velocity=velocity):
            """Semismooth Newton iterations from x_it; the generalised Jacobian of each
            iteration uses the set `act` of its iterate (fixed if `act` is given)."""
            fixed = act is not None
            for _ in range(50):
                w_it, _ = elements.evaluate(x_it, velocity(x_it), Y[k + 1], Yd[k + 1])
                use = act if fixed else elements.engaged(w_it)
                resid = k_hat @ x_it - (1.0 + al) * (U @ np.where(use, w_it, 0.0)) - rhs
                jac = k_hat.copy()
                if np.any(use):
                    ua = U[:, use]
                    jac += (1.0 + al) * (ua * jac_w[use]) @ ua.T
                dx = scipy.linalg.solve(jac, -resid)
                x_it = x_it + dx
                w_new, _ = elements.evaluate(x_it, velocity(x_it), Y[k + 1], Yd[k + 1])
                if fixed or np.array_equal(elements.engaged(w_new), use):
                    # piecewise linear: on the right set one step is exact; one more step
                    # polishes the round-off of the increment
                    if np.max(np.abs(dx)) <= 1e-13 * (1.0 + np.max(np.abs(x_it))):
                        return x_it, use, True
                    act = use if fixed else None
            return x_it, use, False

        xn, act, ok = newton(xk.copy(), None)
        if not ok:  # not settled: the consistent set exists and is unique; find it
            for bits in itertools.product((False, True), repeat=int(corr.sum())):
                trial = np.zeros(ne, bool)
                trial[np.flatnonzero(corr)] = bits
                xn, _, _ = newton(xk.copy(), trial)
                w_new, _ = elements.evaluate(xn, velocity(xn), Y[k + 1], Yd[k + 1])
                if np.array_equal(elements.engaged(w_new), trial):
                    break
            else:
                raise TimeStepError(f"reference contact iteration found no solution at step {k}")
        vn = velocity(xn)
        an = a0 * (xn - xk) - a2 * vk - a3 * ak
        G, W[k + 1], CP[k + 1], ACT[k + 1] = contact_force(xn, vn, k + 1)
        x[k + 1], v[k + 1] = xn, vn
        acc[k + 1] = np.linalg.solve(M, F[k + 1] + G - C @ vn - K @ xn) if al != 0.0 else an
        a_alg = an
    if not np.all(np.isfinite(x)):
        raise TimeStepError(
            "the integration diverged (non-finite response); the time step is unstable for "
            f"this scheme (dt = {dt:g} s, beta = {s.beta:g}, gamma = {s.gamma:g})"
        )
    return x, v, acc, W, CP, ACT


# ----------------------------------------------------------------------------- public API
def _check_contact_time_step(
    system: SystemMatrices,
    elements: ContactElements,
    dt: float,
    scheme: NewmarkScheme,
    f_interest_hz: float,
) -> list[str]:
    """check_time_step on the linear model and, with cushion stops, on the model with every
    stop engaged (the stiffest configuration)."""
    warns = check_time_step(system, dt, scheme, f_interest_hz)
    stops = [e for e in range(elements.n) if elements.kinds[e] == "stop"]
    if not stops:
        return warns
    U = elements.directions()[:, stops]
    kb = elements.stiffness[stops]
    cb = elements.damping[stops]
    bottomed = SystemMatrices(
        system.mass,
        system.damping + (U * cb) @ U.T,
        system.stiffness + (U * kb) @ U.T,
        system.input_stiffness,
        system.input_damping,
        system.body_names,
        system.input_names,
    )
    try:
        extra = check_time_step(bottomed, dt, scheme, f_interest_hz)
    except TimeStepError as exc:
        raise TimeStepError(f"with the cushion bottomed (seat-pan stop engaged): {exc}") from None
    warns += [f"with the cushion bottomed: {w}" for w in extra if w not in warns]
    return warns


def newmark_contact(
    model_or_system: Model | SystemMatrices,
    inputs: WheelInputs | tuple[np.ndarray, np.ndarray, float],
    method: str | NewmarkScheme = "average",
    x0=None,
    v0=None,
    contact: str | None = None,
    outputs: Sequence[str] = OUTPUTS,
    bodies: Sequence[str] | None = None,
    engine: str = "fast",
    force_history: bool = True,
    *,
    system: SystemMatrices | None = None,
    elements: ContactElements | None = None,
) -> TimeResponse:
    """Newmark/HHT response with contact, without the time-step check.

    The contact counterpart of :func:`wheelvib.analysis.fast.newmark_fast` (same arguments
    plus ``contact``, ``engine`` and ``force_history``).

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
    inputs : WheelInputs or (y0 (N, m), y0dot (N, m), dt_s)
    method : str or NewmarkScheme
    x0, v0 : array_like, optional
        Initial displacement [m] and velocity [m/s] from static equilibrium (rest there by
        default).
    contact : {"linear", "unilateral"} or None
        Law of every ground link (``None``: the model's own).
    outputs, bodies
        As for :func:`~wheelvib.analysis.fast.newmark_fast`.
    engine : {"fast", "reference"}
        Compiled kernel or :func:`newmark_contact_reference`.
    force_history : bool
        Keep every element's force history in ``result.contact.element_force_n``.
    system, elements : optional
        ``as_system(model_or_system)`` and ``contact_elements(model_or_system, contact)``,
        if the caller holds them (a :class:`wheelvib.ride.RidePlan`): not derived again.

    Returns
    -------
    TimeResponse
        With ``contact`` set to the run's :class:`ContactStatistics`.
    """
    if engine not in ("fast", "reference"):
        raise ParameterError(f"engine must be 'fast' or 'reference', got {engine!r}")
    s = as_system(model_or_system) if system is None else system
    scheme = get_scheme(method)
    if elements is None:
        elements = contact_elements(model_or_system, contact, system=s)
    outs = tuple(outputs)
    for o in outs:
        if o not in OUTPUTS:
            raise ParameterError(f"unknown output {o!r}; use any of {', '.join(OUTPUTS)}")
    if bodies is None:
        sel = np.arange(s.n_bodies)
    else:
        for b in bodies:
            if b not in s.body_names:
                raise ParameterError(f"unknown body {b!r}; bodies are: {', '.join(s.body_names)}")
        sel = np.asarray([s.body_names.index(b) for b in bodies], np.int64)
    t, y0, y0dot, dt = unpack_inputs(s, inputs)
    names = tuple(s.body_names[i] for i in sel)
    if engine == "reference":
        x, v, a, W, CP, ACT = newmark_contact_reference(s, elements, y0, y0dot, dt, scheme, x0, v0)
        stats = statistics_from_history(elements, W, CP, ACT, dt)
        if not force_history:
            stats = ContactStatistics(
                stats.wheels, stats.bottoming, stats.dt_s, stats.n_samples, 0, elements.names
            )
        arrays = {"displacement": x, "velocity": v, "acceleration": a}
        X, V, A = (arrays[o][:, sel] if o in outs else np.empty((0, sel.size)) for o in OUTPUTS)
        return TimeResponse(t, X, V, A, names, scheme, (), contact=stats)
    kern = base_kernel(s, dt, scheme)
    maps = contact_maps(kern, elements)
    Y = np.ascontiguousarray(y0, dtype=float)
    Yd = np.ascontiguousarray(y0dot, dtype=float)
    N = Y.shape[0]
    X, V, A = (np.empty((N if o in outs else 0, sel.size)) for o in OUTPUTS)
    Fe = np.empty((N if force_history else 0, elements.n))
    state = _initial_state(kern, elements, Y[0], Yd[0], x0, v0)
    _advance(kern, maps, state, Y, Yd, 1, sel, X, V, A, Fe)
    stats = _statistics(
        elements, state.stats, dt, N, int(state.diag[0]), Fe if force_history else None
    )
    return TimeResponse(t, X, V, A, names, scheme, (), contact=stats)


def simulate_contact(
    model_or_system: Model | SystemMatrices,
    inputs: WheelInputs,
    method: str | NewmarkScheme = "average",
    x0=None,
    v0=None,
    f_interest_hz: float = 30.0,
    check: bool = True,
    progress=None,
    contact: str | None = None,
    engine: str = "fast",
    *,
    system: SystemMatrices | None = None,
    elements: ContactElements | None = None,
) -> TimeResponse:
    """Newmark simulation with unilateral ground contact and cushion bottoming.

    Same arguments as :func:`wheelvib.analysis.transient.simulate` (the linear in-memory run)
    plus ``contact`` and ``engine``; this is what
    :func:`wheelvib.analysis.transient.simulate` calls when a run needs contact.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
        A :class:`Model` brings its ``[contact]`` law and ``[cushion]``; a
        :class:`SystemMatrices` has neither (ground links from K0/C0, no stop).
    inputs : WheelInputs
    method : str or NewmarkScheme
    x0, v0 : array_like, optional
        Initial state relative to static equilibrium (default: at rest there).
    f_interest_hz : float
        Highest frequency whose accuracy is checked (warnings in the result).
    check : bool
        Check the time step (on the linear model and, with a cushion stop, on the model
        with the stop engaged).
    progress : callable, optional
        ``progress(done, total)``, at the start and at the end.
    contact : {"linear", "unilateral"} or None
        Law of every ground link (``None``: the model's own).
    engine : {"fast", "reference"}
    system, elements : optional
        As for :func:`newmark_contact` (held by the caller, not derived again).

    Returns
    -------
    TimeResponse
        ``result.contact`` is a :class:`ContactStatistics` (``to_dict()`` gives the JSON
        ``contact`` and ``bottoming`` entries).
    """
    s = as_system(model_or_system) if system is None else system
    scheme = get_scheme(method)
    if tuple(inputs.input_names) != tuple(s.input_names):
        raise ParameterError(
            f"inputs name {list(inputs.input_names)} but the model's inputs are "
            f"{list(s.input_names)}"
        )
    if elements is None:
        elements = contact_elements(model_or_system, contact, system=s)
    warns: list[str] = []
    if check:
        warns = _check_contact_time_step(s, elements, inputs.dt_s, scheme, f_interest_hz)
    if progress is not None:
        progress(0, inputs.n_samples)
    res = newmark_contact(model_or_system, inputs, scheme, x0, v0, contact, engine=engine,
                          system=s, elements=elements)  # fmt: skip
    if progress is not None:
        progress(inputs.n_samples, inputs.n_samples)
    if res.contact is not None and res.contact.unconverged_steps:
        warns.append(
            f"contact: the active-set iteration did not settle at {res.contact.unconverged_steps} "
            "steps (results there are the last iterate's)"
        )
    return TimeResponse(
        res.time_s,
        res.displacement_m,
        res.velocity_m_s,
        res.acceleration_m_s2,
        res.body_names,
        scheme,
        tuple(warns),
        contact=res.contact,
    )


# ----------------------------------------------------------------------------- streams
class ContactStream:
    """Chunk-by-chunk integration with contact, carrying the state between chunks.

    The contact counterpart of :class:`wheelvib.analysis.streaming.NewmarkStream` (same
    arguments plus ``contact``): ``advance(chunk)`` returns (x, v, a) of every body at the
    chunk's samples; :meth:`statistics` gives the contact statistics so far. Chunks must be
    consecutive pieces of one uniformly sampled record.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
    dt_s : float
    method : str or NewmarkScheme
    x0, v0 : array_like, optional
        Initial state relative to static equilibrium.
    contact : {"linear", "unilateral"} or None
    system, elements : optional
        As for :func:`newmark_contact` (held by the caller, not derived again).
    """

    def __init__(
        self,
        model_or_system: Model | SystemMatrices,
        dt_s: float,
        method: str | NewmarkScheme = "average",
        x0=None,
        v0=None,
        contact: str | None = None,
        *,
        system: SystemMatrices | None = None,
        elements: ContactElements | None = None,
    ) -> None:
        self.system = as_system(model_or_system) if system is None else system
        self.scheme = get_scheme(method)
        self.dt_s = float(dt_s)
        self.elements = (
            contact_elements(model_or_system, contact, system=self.system)
            if elements is None
            else elements
        )
        self.kernel = base_kernel(self.system, self.dt_s, self.scheme)
        self.maps = contact_maps(self.kernel, self.elements)
        self._x0 = x0
        self._v0 = v0
        self._state: _RunState | None = None
        self._next_time: float | None = None
        self._sel = np.arange(self.system.n_bodies)
        self._no_force = np.empty((0, self.elements.n))
        self.n_samples = 0

    def advance(self, chunk: WheelInputs) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Integrate over ``chunk``; returns (x, v, a), each (n_chunk, n_bodies)."""
        if tuple(chunk.input_names) != tuple(self.system.input_names):
            raise ParameterError(
                f"chunk inputs name {list(chunk.input_names)} but the model's inputs are "
                f"{list(self.system.input_names)}"
            )
        if not math.isclose(chunk.dt_s, self.dt_s, rel_tol=1e-6):
            raise InputDataError(
                f"chunk time step {chunk.dt_s:g} s differs from the stream's {self.dt_s:g} s"
            )
        t0 = float(chunk.time_s[0])
        if self._next_time is not None and not math.isclose(
            t0, self._next_time, rel_tol=0.0, abs_tol=1e-6 * self.dt_s + 1e-12 * abs(t0)
        ):
            raise InputDataError(
                f"chunk starts at t = {t0:.9g} s but the previous chunk ended one step before "
                f"t = {self._next_time:.9g} s (chunks must be consecutive)"
            )
        Y = np.ascontiguousarray(chunk.displacement_m, dtype=float)
        Yd = np.ascontiguousarray(chunk.velocity_m_s, dtype=float)
        n_chunk = Y.shape[0]
        X = np.empty((n_chunk, self.system.n_bodies))
        V = np.empty_like(X)
        A = np.empty_like(X)
        if self._state is None:
            self._state = _initial_state(
                self.kernel, self.elements, Y[0], Yd[0], self._x0, self._v0
            )
            start = 1
        else:
            start = 0
        _advance(
            self.kernel, self.maps, self._state, Y, Yd, start, self._sel,
            X, V, A, self._no_force,
        )  # fmt: skip
        self._next_time = float(chunk.time_s[-1]) + self.dt_s
        self.n_samples += n_chunk
        return X, V, A

    def initial_state(self, u0: np.ndarray, ud0: np.ndarray, x0, v0) -> _RunState:
        """The state at sample 0 (the contact hook of :class:`wheelvib.analysis.fused.
        FusedStream`)."""
        return _initial_state(self.kernel, self.elements, u0, ud0, x0, v0)

    @property
    def el_int(self) -> np.ndarray:
        return self.maps.el_int

    @property
    def el_num(self) -> np.ndarray:
        return self.maps.el_num

    @property
    def McT(self) -> np.ndarray:
        return self.maps.McT

    @property
    def D(self) -> np.ndarray:
        return self.maps.D

    def fused(self, plan: FusionPlan) -> FusedStream:
        """A :class:`wheelvib.analysis.fused.FusedStream` of this run with this stream as
        its contact hook: the same step and contact correction, the metrics of ``plan``
        (:func:`wheelvib.analysis.streaming.fusion_plan`) fused in. The statistics are
        those of ``FusedStream.contact_state``."""
        if self._state is not None:
            raise InputDataError("the fused stream must start with the record")
        return fused_stream(self.system, self.dt_s, self.scheme, plan, self._x0, self._v0, self)

    def statistics(self) -> ContactStatistics:
        """Contact and bottoming statistics of the samples integrated so far."""
        if self._state is None:
            raise InputDataError("no chunk has been integrated yet")
        return _statistics(
            self.elements, self._state.stats, self.dt_s, self.n_samples,
            int(self._state.diag[0]), None,
        )  # fmt: skip


def simulate_contact_stream(
    model_or_system: Model | SystemMatrices,
    chunks: Iterable[WheelInputs],
    method: str | NewmarkScheme = "average",
    consumers: Mapping[str, Consumer] | None = None,
    x0=None,
    v0=None,
    f_interest_hz: float = 30.0,
    check: bool = True,
    progress=None,
    contact: str | None = None,
    fused: bool | None = None,
    *,
    system: SystemMatrices | None = None,
    elements: ContactElements | None = None,
    overlap: bool | None = None,
) -> dict[str, Any]:
    """:func:`wheelvib.analysis.streaming.simulate_stream` with contact.

    Parameters
    ----------
    fused : bool or None
        As for ``simulate_stream``: None (default) runs the fused kernel
        (:mod:`wheelvib.analysis.fused`, the contact correction in its step) when the
        consumers allow it (:func:`wheelvib.analysis.streaming.fusion_plan`), False the
        reference stream (:class:`ContactStream` feeding the consumers), True requires the
        fused kernel.
    system, elements : optional
        As for :func:`newmark_contact` (held by the caller, not derived again).
    overlap : bool or None
        As for ``simulate_stream``: the streamed spectra of a chunk (None: on with two or
        more CPUs), or without spectra its weighting and metrics (only when True), in a
        thread while the fused kernel advances the next.

    Returns
    -------
    dict
        As ``simulate_stream`` (each consumer's result, ``n_samples``, ``duration_s``,
        ``dt_s``, ``method``, ``warnings``, ``fused``) plus ``"contact"``: the
        :class:`ContactStatistics`.
    """
    s = as_system(model_or_system) if system is None else system
    scheme = get_scheme(method)
    cons = dict(consumers) if consumers is not None else {"summary": PeakRmsConsumer(s.body_names)}
    plan = _plan_or_refuse(cons, s.n_bodies, fused)
    streams: list[ContactStream] = []
    warns: list[str] = []

    def begin(dt_s: float) -> ContactStream | FusedStream:
        stream = ContactStream(model_or_system, dt_s, scheme, x0=x0, v0=v0,
                               contact=contact, system=s, elements=elements)  # fmt: skip
        streams.append(stream)
        if check:
            warns.extend(_check_contact_time_step(s, stream.elements, dt_s, scheme, f_interest_hz))
        return stream if plan is None else stream.fused(plan)

    run = drive_chunks(chunks, begin, plan, cons, overlap, progress)
    stream = streams[0]
    if plan is not None:
        fused_load(cons, run)
        stream.n_samples = run.n_samples
        stream._state = run.contact_state
    out: dict[str, Any] = {name: c.result() for name, c in cons.items()}
    stats = stream.statistics()
    if stats.unconverged_steps:
        warns.append(
            f"contact: the active-set iteration did not settle at {stats.unconverged_steps} "
            "steps (results there are the last iterate's)"
        )
    out["n_samples"] = stream.n_samples
    out["dt_s"] = stream.dt_s
    out["duration_s"] = (stream.n_samples - 1) * stream.dt_s
    out["method"] = scheme.name
    out["warnings"] = warns
    out["fused"] = plan is not None
    out["contact"] = stats
    return out


def simulate_contact_summary(
    model_or_system: Model | SystemMatrices,
    chunks: Iterable[WheelInputs],
    method: str | NewmarkScheme = "average",
    weighting: str | None = "Wk",
    bodies: Sequence[str] | None = None,
    contact: str | None = None,
    x0=None,
    v0=None,
) -> dict[str, Any]:
    """:func:`wheelvib.analysis.streaming.simulate_summary` with contact.

    Returns
    -------
    dict
        The keys of ``simulate_summary`` plus ``"contact"`` (``{input: {airborne_s,
        lift_offs, max_force_n, static_force_n, ...}}``) and ``"bottoming"`` (``{...}`` or
        ``None``).
    """
    s = as_system(model_or_system)
    names = s.body_names if bodies is None else tuple(bodies)
    for b in names:
        if b not in s.body_names:
            raise ParameterError(f"unknown body {b!r}; bodies are: {', '.join(s.body_names)}")
    it = iter(chunks)
    first = next(it, None)
    if first is None:
        raise InputDataError("no input chunks were given")
    cons: dict[str, Consumer] = {"peaks": PeakRmsConsumer(s.body_names)}
    if weighting is not None:
        cons["comfort"] = ComfortConsumer(s.body_names, 1.0 / first.dt_s, weighting, names)

    def chained() -> Iterator[WheelInputs]:
        yield first
        yield from it

    res = simulate_contact_stream(
        model_or_system, chained(), method, cons, x0=x0, v0=v0, contact=contact
    )
    per_body: dict[str, dict[str, Any]] = {}
    for b in names:
        entry: dict[str, Any] = dict(res["peaks"][b])
        if weighting is not None:
            entry.update(res["comfort"][b])
        per_body[b] = entry
    stats = res["contact"].to_dict()
    return {
        "bodies": per_body,
        "weighting": weighting,
        "n_samples": res["n_samples"],
        "duration_s": res["duration_s"],
        "dt_s": res["dt_s"],
        "method": res["method"],
        "warnings": res["warnings"],
        "contact": stats["contact"],
        "bottoming": stats["bottoming"],
    }
