"""wheelvib.analysis.contact: the compiled contact kernel against its references.

The independent checks of the law itself (stiff ODE solver, closed forms, convergence order)
are in tests/verification/test_verif_contact.py; here: compiled path = Python reference,
contact path = linear path where nothing switches, streams = in-memory runs, the API.
"""

from __future__ import annotations

import dataclasses
import itertools
import json

import numpy as np
import pytest

from wheelvib.analysis import contact as C
from wheelvib.analysis.fast import base_kernel, newmark_fast
from wheelvib.analysis.streaming import simulate_summary, split_inputs
from wheelvib.analysis.transient import simulate
from wheelvib.errors import ModelError, ParameterError, TimeStepError
from wheelvib.excitation.events import drop
from wheelvib.excitation.sines import sine_inputs
from wheelvib.excitation.wheels import event_inputs
from wheelvib.model import Body, CushionBottoming, Link, Model, WheelInput, assemble
from wheelvib.model.statics import static_equilibrium

#: compiled vs reference: both solve the same discrete equations exactly (the active set of
#: each step is unique and the law continuous), so they differ by round-off only; 1e-10 is
#: the project's bar for compiled kernels (observed ~4e-12)
RTOL = 1e-10


def _rel(a, b):
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b))


@pytest.fixture(scope="module")
def drop_inputs(paper_model):
    return event_inputs(paper_model, [drop(0.05)], 1.0, 2.0, 1e-3)


@pytest.fixture(scope="module")
def thin_cushion(paper_model):
    """paper13 with a cushion 2.7 mm thicker than its 31.3 mm static compression and a
    damped stop: it bottoms on the 50 mm drop."""
    return dataclasses.replace(
        paper_model.with_contact("unilateral"),
        cushion=CushionBottoming("k7", 0.034, bottoming_damping_n_s_per_m=500.0),
    )


# ----------------------------------------------------------------------------- equivalences
def test_never_losing_contact_equals_linear_route(paper_model):
    """A 2 Hz sine at the paper's amplitudes never unloads a tyre: the unilateral run is the
    linear kernel's arithmetic (the brief asks <= 1e-9; it is bit for bit)."""
    inputs = sine_inputs(paper_model, 2.0, 5.0, 1e-3)
    lin = newmark_fast(paper_model, inputs)
    uni = C.newmark_contact(paper_model, inputs, contact="unilateral")
    assert all(w.airborne_s == 0.0 and w.lift_offs == 0 for w in uni.contact.wheels.values())
    for a, b in (
        (uni.displacement_m, lin.displacement_m),
        (uni.velocity_m_s, lin.velocity_m_s),
        (uni.acceleration_m_s2, lin.acceleration_m_s2),
    ):
        assert _rel(a, b) <= 1e-9
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("method", ["average", "linear", "hht"])
def test_linear_law_is_the_linear_kernel(paper_model, drop_inputs, method):
    """contact='linear' monitors the tyres without changing a bit of the response, even on
    the drop where the linear tyres pull (tension_s > 0)."""
    lin = newmark_fast(paper_model, drop_inputs, method)
    mon = C.newmark_contact(paper_model, drop_inputs, method, contact="linear")
    np.testing.assert_array_equal(mon.displacement_m, lin.displacement_m)
    np.testing.assert_array_equal(mon.acceleration_m_s2, lin.acceleration_m_s2)
    fr = mon.contact.wheels["front_right"]
    assert fr.law == "linear" and fr.tension_s > 0 and fr.min_force_n < 0
    # the monitored force is the linear tyre force, k (d_s + y0 - x) + c (y0' - x')
    k = paper_model.body_index("front_right_wheel")
    ln = paper_model.link("k10")
    f = ln.stiffness_n_per_m * (
        fr.static_force_n / ln.stiffness_n_per_m
        + drop_inputs.displacement_m[:, 0]
        - lin.displacement_m[:, k]
    ) + ln.damping_n_s_per_m * (drop_inputs.velocity_m_s[:, 0] - lin.velocity_m_s[:, k])
    np.testing.assert_allclose(mon.contact.element_force_n[:, 0], f, rtol=0, atol=1e-9 * 400)
    assert fr.min_force_n == pytest.approx(f.min(), abs=1e-9) and fr.max_force_n == pytest.approx(
        f.max(), abs=1e-9
    )


def test_never_bottoming_equals_plain_model(paper_model, drop_inputs):
    """A cushion thicker than any compression of the ride changes nothing (bit for bit)."""
    plain = C.newmark_contact(paper_model.with_contact("unilateral"), drop_inputs)
    thick = dataclasses.replace(
        paper_model.with_contact("unilateral"), cushion=CushionBottoming("k7", 0.2)
    )
    res = C.newmark_contact(thick, drop_inputs)
    np.testing.assert_array_equal(res.displacement_m, plain.displacement_m)
    np.testing.assert_array_equal(res.acceleration_m_s2, plain.acceleration_m_s2)
    b = res.contact.bottoming
    assert b.bottomed_s == 0.0 and b.bottomings == 0 and b.max_stop_force_n == 0.0
    assert b.static_compression_m < b.max_compression_m < b.thickness_m
    # the cushion's compression history is static compression + x_seat - x_pelvis
    i, j = paper_model.body_index("pelvis"), paper_model.body_index("seat")
    comp = b.static_compression_m + plain.displacement_m[:, j] - plain.displacement_m[:, i]
    assert b.max_compression_m == pytest.approx(comp.max(), abs=1e-15)


# ----------------------------------------------------------------------------- reference
@pytest.mark.parametrize("method", ["average", "linear", "hht", "newmark:0.3,0.6"])
def test_compiled_equals_reference_on_the_drop(paper_model, drop_inputs, method):
    fast = C.newmark_contact(paper_model, drop_inputs, method, contact="unilateral")
    ref = C.newmark_contact(
        paper_model, drop_inputs, method, contact="unilateral", engine="reference"
    )
    assert fast.contact.wheels["front_right"].lift_offs >= 1  # it does switch
    for a, b in (
        (fast.displacement_m, ref.displacement_m),
        (fast.velocity_m_s, ref.velocity_m_s),
        (fast.acceleration_m_s2, ref.acceleration_m_s2),
        (fast.contact.element_force_n, ref.contact.element_force_n),
    ):
        assert _rel(a, b) < RTOL
    _same_statistics(fast.contact, ref.contact)


def _same_statistics(a, b):
    da, db = a.to_dict(), b.to_dict()
    assert da.keys() == db.keys()
    for key in da["contact"]:
        for field, va in da["contact"][key].items():
            vb = db["contact"][key][field]
            if isinstance(va, float):
                assert va == pytest.approx(vb, rel=1e-9, abs=1e-9), (key, field)
            else:
                assert va == vb, (key, field)
    if da["bottoming"] is not None:
        for field, va in da["bottoming"].items():
            vb = db["bottoming"][field]
            assert (va == pytest.approx(vb, rel=1e-9)) if isinstance(va, float) else va == vb


@pytest.mark.parametrize("method", ["average", "hht"])
def test_compiled_equals_reference_with_bottoming(thin_cushion, drop_inputs, method):
    fast = C.newmark_contact(thin_cushion, drop_inputs, method)
    ref = C.newmark_contact(thin_cushion, drop_inputs, method, engine="reference")
    assert fast.contact.bottoming.bottomings >= 1
    for a, b in (
        (fast.displacement_m, ref.displacement_m),
        (fast.acceleration_m_s2, ref.acceleration_m_s2),
        (fast.contact.element_force_n, ref.contact.element_force_n),
    ):
        assert _rel(a, b) < RTOL
    _same_statistics(fast.contact, ref.contact)


def test_random_models_compiled_equals_reference():
    """Random 3-body models on two unilateral wheels with a damped stop, random schemes,
    inputs that lift the wheels often: the compiled path equals the reference.

    States (x, v) agree to 1e-10, or to 20 times the reference's own sensitivity where that
    is larger: a body that bounces repeatedly (some of these move 25 cm) is sensitive to
    round-off, so two correct implementations drift apart at the rate at which the
    reference drifts from itself when its input is perturbed by 1e-15 (measured here, for
    the trials whose states miss 1e-10: the perturbed run is skipped where it cannot matter).
    Accelerations follow from the state through the stiffest link, so they are checked
    against the bound ||M^-1 (K + K_stop)|| |dx| + ||M^-1 (C + C_stop)|| |dv| that the state
    difference implies (on a 1.3 kg body on a stiff stop that is ~1e-10 of the peak).
    """
    rng = np.random.default_rng(7)
    for trial in range(6):
        masses = rng.uniform(1.0, 30.0, 3)
        k = rng.uniform(2e3, 8e4, 4)
        c = rng.uniform(0.0, 800.0, 4)
        model = Model(
            name=f"rand{trial}",
            bodies=tuple(
                Body(n, m) for n, m in zip(("top", "mid_a", "mid_b"), masses, strict=True)
            ),
            links=(
                Link("ta", "top", "mid_a", k[0], c[0]),
                Link("tb", "top", "mid_b", k[1], c[1]),
                Link("ga", "mid_a", "ga_in", k[2], c[2]),
                Link("gb", "mid_b", "gb_in", k[3], c[3]),
            ),
            inputs=(WheelInput("ga_in"), WheelInput("gb_in")),
        ).with_contact("unilateral")
        # the stop goes on the compressed one of ta, tb (the other may hang in tension)
        eq = static_equilibrium(model)
        stop_link = max(("ta", "tb"), key=lambda n: eq.link(n).compression_m)
        d_static = eq.link(stop_link).compression_m
        model = dataclasses.replace(
            model,
            cushion=CushionBottoming(
                stop_link,
                thickness_m=float(rng.uniform(1.05, 1.5) * d_static),
                bottoming_stiffness_n_per_m=float(rng.uniform(1e4, 2e5)),
                bottoming_damping_n_s_per_m=float(rng.uniform(0.0, 500.0)),
            ),
        )
        dt, n = 1e-3, 1500
        t = dt * np.arange(n)
        f = rng.uniform(3, 12, 2)
        y = 0.03 * np.sin(2 * np.pi * f * t[:, None]) * (t[:, None] > 0.1)
        yd = 0.03 * 2 * np.pi * f * np.cos(2 * np.pi * f * t[:, None]) * (t[:, None] > 0.1)
        method = ["average", "linear", "hht:-0.2", "fox-goodwin"][trial % 4]
        fast = C.newmark_contact(model, (y, yd, dt), method)
        ref = C.newmark_contact(model, (y, yd, dt), method, engine="reference")
        assert sum(w.lift_offs for w in fast.contact.wheels.values()) > 0
        ref2 = None  # the perturbed reference: run only where 1e-10 is not met (same check)
        for out in ("displacement_m", "velocity_m_s"):
            a, b = getattr(fast, out), getattr(ref, out)
            if _rel(a, b) < RTOL:
                continue
            if ref2 is None:
                ref2 = C.newmark_contact(
                    model, (y * (1 + 1e-15), yd, dt), method, engine="reference"
                )
            assert _rel(a, b) < 20 * _rel(getattr(ref2, out), b), (trial, method, out)
        s = assemble(model)
        el = C.contact_elements(model)
        Ud = el.directions()
        minv = np.linalg.inv(s.mass)
        k_all = s.stiffness + (Ud * el.stiffness) @ Ud.T  # every element engaged: the bound
        c_all = s.damping + (Ud * el.damping) @ Ud.T
        dx = np.max(np.abs(fast.displacement_m - ref.displacement_m))
        dv = np.max(np.abs(fast.velocity_m_s - ref.velocity_m_s))
        bound = np.abs(minv @ k_all).sum(1).max() * dx + np.abs(minv @ c_all).sum(1).max() * dv
        da = np.max(np.abs(fast.acceleration_m_s2 - ref.acceleration_m_s2))
        assert da <= max(bound, RTOL * np.max(np.abs(ref.acceleration_m_s2))), (trial, method)
        _same_statistics(fast.contact, ref.contact)


# ----------------------------------------------------------------------------- the step
def test_active_set_solves_random_complementarity_problems():
    """The compiled correction on physically structured LCPs (D = I + diag(s lambda) Q from
    a random SPD M_eff holding the tyres' own lambda) equals the solution found by trying
    every active set; sizes up to 7, mixed tyres (s = -1) and stops (s = +1)."""
    rng = np.random.default_rng(3)
    for _ in range(300):
        ne = int(rng.integers(1, 8))
        sign = np.where(rng.random(ne) < 0.7, -1.0, 1.0)
        lam = rng.uniform(0.1, 5.0, ne)
        B = rng.normal(size=(ne, ne))
        A = B @ B.T + 0.1 * np.eye(ne)
        m_eff = A + np.diag(np.where(sign < 0, lam, 0.0))  # M_eff holds the tyres' own lambda
        Q = np.linalg.inv(m_eff)
        D = np.eye(ne) + (sign * lam)[:, None] * Q
        w_star = rng.normal(scale=3.0, size=ne)
        # elements on their own bodies with k = 1, c = 0, offset w*/s: w = s k (o - x) = w*
        el_int = np.stack([np.arange(ne), -np.ones(ne, int), np.arange(ne)], 1).astype(np.int64)
        el_num = np.zeros((ne, 6))
        el_num[:, 0] = sign
        el_num[:, 1] = 1.0
        el_num[:, 3] = w_star * sign
        el_num[:, 5] = 1.0
        npad = 8 * ((ne + 7) // 8)
        x, v, a = np.zeros(npad), np.zeros(npad), np.zeros(npad)
        McT = np.zeros((ne, npad))  # the state is not moved: only g is checked here
        U = np.zeros((1, ne))
        active = np.zeros(ne, np.int64)
        g, w = np.zeros(ne), np.zeros(ne)
        work_f, work_i = np.zeros(ne * (2 * ne + 3)), np.zeros(ne + 1, np.int64)
        res = C.contact_correction(
            x, v, a, U, U, 0, el_int, el_num, McT, D, 1.0, 1.0, 1.0, active, g, w, work_f, work_i
        )
        assert res >= 0
        # brute force: the set whose solution is consistent
        for bits in itertools.product((False, True), repeat=ne):
            S = np.flatnonzero(bits)
            gb = np.zeros(ne)
            if S.size:
                gb[S] = np.linalg.solve(D[np.ix_(S, S)], w_star[S])
            wb = w_star - (D - np.eye(ne)) @ gb
            if np.all(gb[S] >= -1e-12) and np.all(wb[~np.array(bits)] <= 1e-12):
                break
        np.testing.assert_allclose(g, gb, rtol=1e-10, atol=1e-10)


def test_contact_correction_standalone_reproduces_a_kernel_step(paper_model, drop_inputs):
    """The public per-step function, called on the linear prediction of one step taken from
    the kernel's own history, returns the kernel's next state (the batch-kernel contract)."""
    res = C.newmark_contact(paper_model, drop_inputs, contact="unilateral")
    F = res.contact.element_force_n
    k = int(np.flatnonzero(F[:, 0] == 0.0)[3])  # a step with a caster airborne
    s = assemble(paper_model)
    kern = base_kernel(s, drop_inputs.dt_s, "average")
    el = C.contact_elements(paper_model, "unilateral")
    maps = C.contact_maps(kern, el)
    dt, beta, gamma = kern.dt_s, 0.25, 0.5
    xn, vn, an = (res.displacement_m[k - 1], res.velocity_m_s[k - 1], res.acceleration_m_s2[k - 1])
    xt = xn + dt * vn + dt * dt * (0.5 - beta) * an
    vt = vn + dt * (1 - gamma) * an
    u = np.concatenate([drop_inputs.displacement_m[k], drop_inputs.velocity_m_s[k]])
    a_lin = np.linalg.solve(
        s.mass + gamma * dt * s.damping + beta * dt * dt * s.stiffness,
        kern.input_map @ u - s.damping @ vt - s.stiffness @ xt,
    )
    pad = np.zeros(kern.npad)
    x, v, a = pad.copy(), pad.copy(), pad.copy()
    x[:13], v[:13], a[:13] = xt + beta * dt * dt * a_lin, vt + gamma * dt * a_lin, a_lin
    ne = el.n
    active = np.zeros(ne, np.int64)
    g, w = np.zeros(ne), np.zeros(ne)
    work_f, work_i = np.zeros(ne * (2 * ne + 3)), np.zeros(ne + 1, np.int64)
    U, U2 = drop_inputs.displacement_m, drop_inputs.velocity_m_s
    bx, gv, onep = maps.factors
    n_act = C.contact_correction(
        x, v, a, U, U2, k, maps.el_int, maps.el_num, maps.McT, maps.D, bx, gv, onep,
        active, g, w, work_f, work_i,
    )  # fmt: skip
    assert n_act == 2  # both casters
    # the history is one recurrence; rebuilding the step in numpy changes rounding only
    np.testing.assert_allclose(x[:13], res.displacement_m[k], rtol=0, atol=1e-12)
    np.testing.assert_allclose(a[:13], res.acceleration_m_s2[k], rtol=1e-9, atol=1e-9)
    assert np.all(g[:2] > 0) and np.all(g[2:] == 0)
    # the statistics update on that sample: flags, w extremes and compressions
    stats = np.zeros((ne, 6))
    stats[:, 2:5:2], stats[:, 3:6:2] = -np.inf, np.inf
    prev = np.zeros(ne, np.int64)
    C.contact_statistics_update(
        k, True, x, U, active, w, maps.el_int, maps.el_num, stats, prev, np.empty((0, ne))
    )
    assert stats[:, 0].tolist() == [1.0, 1.0, 0.0, 0.0] and stats[:, 1].sum() == 0
    w_ref, comp_ref = el.evaluate(x[:13], v[:13], U[k], U2[k])
    np.testing.assert_allclose(stats[:, 4], comp_ref, rtol=0, atol=1e-15)
    np.testing.assert_allclose(stats[:, 2], w, rtol=0, atol=0)


# ----------------------------------------------------------------------------- streams
@pytest.mark.parametrize("chunk", [97, 1000])
def test_stream_equals_in_memory(thin_cushion, drop_inputs, chunk):
    whole = C.newmark_contact(thin_cushion, drop_inputs)
    stream = C.ContactStream(thin_cushion, drop_inputs.dt_s)
    parts = [stream.advance(c) for c in split_inputs(drop_inputs, chunk)]
    X = np.concatenate([p[0] for p in parts])
    A = np.concatenate([p[2] for p in parts])
    np.testing.assert_array_equal(X, whole.displacement_m)
    np.testing.assert_array_equal(A, whole.acceleration_m_s2)
    assert stream.statistics().to_dict() == whole.contact.to_dict()
    assert stream.statistics().element_force_n is None


def test_stream_refuses_gaps(paper_model, drop_inputs):
    stream = C.ContactStream(paper_model, drop_inputs.dt_s, contact="unilateral")
    chunks = list(split_inputs(drop_inputs, 500))
    stream.advance(chunks[0])
    with pytest.raises(Exception, match="consecutive"):
        stream.advance(chunks[2])


def test_summary_matches_streamed_linear_summary_when_in_contact(paper_model):
    """simulate_contact_summary = streaming.simulate_summary where nothing switches (the
    same kernel arithmetic; streaming's fused reductions sum in another order: 1e-12),
    plus the contact entries."""
    inputs = sine_inputs(paper_model, 3.0, 4.0, 1e-3)
    a = simulate_summary(paper_model, split_inputs(inputs, 1000))
    b = C.simulate_contact_summary(paper_model, split_inputs(inputs, 1000), contact="unilateral")
    assert a["bodies"].keys() == b["bodies"].keys()
    for body, vals in a["bodies"].items():
        for key, v in vals.items():
            assert b["bodies"][body][key] == pytest.approx(v, rel=1e-12, abs=1e-300), (body, key)
    assert set(b["contact"]) == set(paper_model.input_names)
    assert b["bottoming"] is None
    json.dumps(b)


# ----------------------------------------------------------------------------- API
def test_simulate_routes(paper_model, paper_system, drop_inputs):
    plain = simulate(paper_model, drop_inputs)
    assert plain.contact is None  # the seed paper's model stays linear by default
    uni = simulate(paper_model, drop_inputs, contact="unilateral")
    assert set(uni.contact.wheels) == set(paper_model.input_names)
    assert uni.contact.wheels["front_left"].airborne_s > 0.015
    # a model file's own law is used with contact=None, and the flag overrides it
    m_uni = paper_model.with_contact("unilateral")
    np.testing.assert_array_equal(
        simulate(m_uni, drop_inputs).acceleration_m_s2, uni.acceleration_m_s2
    )
    lin = simulate(m_uni, drop_inputs, contact="linear")
    np.testing.assert_array_equal(lin.acceleration_m_s2, plain.acceleration_m_s2)
    # assembled matrices: the ground links come from K0 / C0
    sys_uni = simulate(paper_system, drop_inputs, contact="unilateral")
    assert _rel(sys_uni.acceleration_m_s2, uni.acceleration_m_s2) < 1e-12
    # the reference engine through simulate
    ref = simulate(paper_model, drop_inputs, contact="unilateral", engine="reference")
    assert _rel(ref.acceleration_m_s2, uni.acceleration_m_s2) < RTOL
    # time-history columns gain the contact forces
    cols = uni.columns()
    assert "k10_force_n" in cols and cols["k10_force_n"].shape == uni.time_s.shape


def test_per_input_override(paper_model, drop_inputs):
    model = dataclasses.replace(
        paper_model,
        contact=dataclasses.replace(
            paper_model.contact, law="unilateral", inputs=(("rear_right", "linear"),)
        ),
    )
    res = simulate(model, drop_inputs)
    laws = {k: w.law for k, w in res.contact.wheels.items()}
    assert laws == {
        "front_right": "unilateral",
        "front_left": "unilateral",
        "rear_right": "linear",
        "rear_left": "unilateral",
    }
    assert res.contact.wheels["rear_right"].airborne_s == 0.0


def test_statistics_to_dict_is_json(thin_cushion, drop_inputs):
    res = simulate(thin_cushion, drop_inputs)
    d = res.contact.to_dict()
    json.dumps(d)
    assert set(d["contact"]["front_right"]) >= {
        "airborne_s",
        "lift_offs",
        "max_force_n",
        "static_force_n",
    }
    assert set(d["bottoming"]) >= {"bottomed_s", "bottomings", "max_compression_m", "thickness_m"}
    assert d["contact"]["front_right"]["static_force_n"] == pytest.approx(376.09, abs=0.01)


def test_bad_contact_arguments(paper_model, drop_inputs):
    with pytest.raises(ParameterError, match="contact must be one of"):
        simulate(paper_model, drop_inputs, contact="sticky")
    with pytest.raises(ParameterError, match="engine"):
        C.newmark_contact(paper_model, drop_inputs, engine="gpu")
    # a damper-only ground link cannot carry a static load
    bad = paper_model.with_parameters(
        {"k12.stiffness_n_per_m": 0.0, "k9r_right.stiffness_n_per_m": 74600.0}
    )
    with pytest.raises(ModelError, match="k12.*stiffness_n_per_m = 0"):
        simulate(bad, drop_inputs, contact="unilateral")


def test_bottomed_stop_checked_for_stability(paper_model):
    """A stiff stop makes the bottomed model's highest mode fast: with the conditionally
    stable linear-acceleration scheme the time-step check refuses it and says why."""
    model = dataclasses.replace(
        paper_model, cushion=CushionBottoming("k7", 0.05, bottoming_stiffness_n_per_m=1e9)
    )
    inputs = sine_inputs(model, 2.0, 0.5, 1e-3)
    with pytest.raises(TimeStepError, match="cushion bottomed"):
        simulate(model, inputs, "linear")
    simulate(model, inputs, "average")  # unconditionally stable: runs


# ----------------------------------------------------------------------------- fused path
def _stream_consumers(model, dt, n_total):
    from wheelvib.analysis.streaming import ComfortConsumer, PeakRmsConsumer, WelchConsumer

    names = model.body_names
    return {
        "peaks": PeakRmsConsumer(names),
        "comfort": ComfortConsumer(names, 1.0 / dt, "Wk"),
        "psd": WelchConsumer(n_total, dt),
    }


@pytest.mark.parametrize("method", ["average", "hht"])
def test_fused_contact_stream_equals_reference_stream(thin_cushion, drop_inputs, method):
    """Contact rides run in the fused kernel (the contact hook): metrics, streamed spectra
    and contact statistics equal the reference stream (ContactStream feeding the
    consumers) to 1e-10 relative (the project's bar for the fused reductions), on a ride
    where the casters lift off and the cushion bottoms."""
    dt, n = drop_inputs.dt_s, drop_inputs.n_samples
    runs = {}
    for fused in (None, False):
        runs[fused] = C.simulate_contact_stream(
            thin_cushion, split_inputs(drop_inputs, 700), method,
            _stream_consumers(thin_cushion, dt, n), fused=fused,
        )  # fmt: skip
    got, ref = runs[None], runs[False]
    assert got["fused"] is True and ref["fused"] is False
    assert got["contact"].bottoming.bottomings >= 1
    assert got["contact"].wheels["front_right"].lift_offs >= 1
    for group in ("peaks", "comfort"):
        for body, vals in ref[group].items():
            for key, value in vals.items():
                assert got[group][body][key] == pytest.approx(value, rel=1e-10, abs=1e-300), (
                    group, body, key,
                )  # fmt: skip
    f, psd = got["psd"]
    f_ref, psd_ref = ref["psd"]
    np.testing.assert_array_equal(f, f_ref)
    assert _rel(psd, psd_ref) < 1e-10
    _same_statistics(got["contact"], ref["contact"])
    assert got["contact"].unconverged_steps == ref["contact"].unconverged_steps == 0


def test_fused_contact_history_is_the_contact_kernel(thin_cushion, drop_inputs):
    """The fused kernel's acceleration output is the contact loop's history (the same step
    and correction; the fused kernel only flushes values below 1e-60)."""
    from wheelvib.analysis.streaming import fusion_plan

    stream = C.ContactStream(thin_cushion, drop_inputs.dt_s)
    plan = fusion_plan(_stream_consumers(thin_cushion, drop_inputs.dt_s, 10), 13)
    fs = stream.fused(plan)
    A = np.concatenate([fs.advance(c) for c in split_inputs(drop_inputs, 333)])
    whole = C.newmark_contact(thin_cushion, drop_inputs)
    assert _rel(A, whole.acceleration_m_s2) < 1e-12


def test_bare_matrices_of_a_planar_model_are_refused():
    """The system-matrix set-up solves K x_s = -g m for the static state. On a planar model
    diag(M) holds the pitch inertia on the pitch DOF (weighing kg m^2 as kg) and the static
    loads follow the level-chair statics of the file, which the matrices do not carry: the
    set-up refuses pitch DOFs with a message, and the Model route gives the geometry's split."""
    from wheelvib.model.io import read_model

    model = read_model("manual_planar")
    system = assemble(model)
    assert "frame_pitch" in system.body_names
    with pytest.raises(ModelError, match="pitch DOF 'frame_pitch'.*pass the Model"):
        C.contact_elements(system, "unilateral")
    # a system without the gravity vector is recognised by its pitch DOF's name
    bare = dataclasses.replace(system, gravity_mass_kg=None)
    with pytest.raises(ModelError, match="frame_pitch"):
        C.contact_elements(bare, "linear")
    el = C.contact_elements(model, "unilateral")
    loads = static_equilibrium(model).static_load
    for name, fs in zip(el.inputs, el.static_force_n, strict=True):
        assert fs == pytest.approx(loads[name]["newtons"], rel=1e-9)
    # 1-D matrices: the set-up weighs SystemMatrices.gravity_load_kg (diag(M) there)
    p13 = read_model("paper13")
    s13 = assemble(p13)
    np.testing.assert_allclose(
        C.contact_elements(s13, "unilateral").static_force_n,
        C.contact_elements(p13, "unilateral").static_force_n,
        rtol=1e-12,
    )


def test_scalar_law_is_the_elements_law(thin_cushion):
    """contact_law's law on scalars (what the compiled loops call: law_w, engaged_w,
    flagged_w, force_w) is ContactElements' numpy law, element by element, for tyres and the
    stop, every sign of w, active and not."""
    from wheelvib.analysis import contact_law as law

    s = assemble(thin_cushion)
    el = C.contact_elements(thin_cushion, "unilateral", system=s)
    assert el.n >= 5  # four tyres and the cushion stop
    rng = np.random.default_rng(7)
    x = rng.normal(scale=1e-2, size=s.n_bodies)
    v = rng.normal(scale=1e-1, size=s.n_bodies)
    y0 = rng.normal(scale=1e-2, size=len(s.input_names))
    y0d = rng.normal(scale=1e-1, size=len(s.input_names))
    w, comp = el.evaluate(x, v, y0, y0d)
    el_int, el_num = el.packed()
    for e in range(el.n):
        i, j = el_int[e, law.EL_UPPER], el_int[e, law.EL_LOWER]
        p = el_int[e, law.EL_INPUT]
        d = (x[j] if j >= 0 else y0[p]) - x[i]
        dd = (v[j] if j >= 0 else y0d[p]) - v[i]
        sign, corr = el_num[e, law.EL_SIGN], el_num[e, law.EL_CORRECTED]
        we = law.law_w(sign, el_num[e, law.EL_STIFFNESS], el_num[e, law.EL_DAMPING],
                       el_num[e, law.EL_OFFSET], d, dd)  # fmt: skip
        assert we == pytest.approx(w[e], rel=1e-12, abs=1e-9)
        assert el_num[e, law.EL_STATIC] + d == pytest.approx(comp[e], rel=1e-12, abs=1e-15)
        for trial in (we, -abs(we) - 1.0, abs(we) + 1.0):
            t = np.full(el.n, trial)
            assert law.engaged_w(corr, trial) == el.engaged(t)[e]
            assert law.force_w(sign, corr, trial) == el.forces(t)[e]
            for act in (0, 1):
                assert law.flagged_w(corr, trial, act) == el.flagged(t, np.full(el.n, act))[e]
