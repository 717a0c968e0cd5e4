"""Exact edges: closed-form wheel-centre paths over level pieces, at the wheels' exact
positions (no road grid), against closed forms, the grid envelope and each other."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheelvib.errors import ParameterError
from wheelvib.excitation.enveloping import (
    EdgeProfile,
    envelope,
    gap_dip_m,
    joints_envelope,
    steps_envelope,
)
from wheelvib.excitation.events import (
    bump,
    curb,
    drop,
    exact_centre_path,
    joints,
    pothole,
    shortest_piece_m,
    threshold,
)
from wheelvib.excitation.wheels import event_inputs, iter_event_inputs
from wheelvib.model.io import read_model


@pytest.mark.parametrize("radius", [0.038, 0.0635, 0.305])
@pytest.mark.parametrize("width", [0.02032, 0.03175])
def test_joint_dip_is_the_closed_form_without_grid(radius, width):
    """The deepest point is R - sqrt(R^2 - (w/2)^2) exactly, at the joint's middle, and the
    wheel is below the level for exactly the joint's width (a 20.32 mm joint is 20.32 mm)."""
    at, spacing = 0.3048, 0.3048
    x = at + width * np.linspace(0.0, 1.0, 20001)
    c, slope = joints_envelope(x, at, width, spacing, 0.019, radius)
    assert -c.min() == pytest.approx(gap_dip_m(radius, width), rel=1e-12)
    assert x[np.argmin(c)] == pytest.approx(at + width / 2, abs=width / 20000)
    below = x[c < 0]
    assert below.min() > at and below.max() < at + width
    assert c[0] == 0.0 and c[-1] == 0.0  # the edges themselves are on the level
    half = width / 2
    # the kink in the middle: slope -(w/2)/sqrt(R^2-(w/2)^2) just before, + just after
    tan = half / math.sqrt(radius**2 - half**2)
    c2, s2 = joints_envelope(np.array([at + half - 1e-9, at + half + 1e-9]), at, width,
                             spacing, 0.019, radius)  # fmt: skip
    assert s2[0] == pytest.approx(-tan, rel=1e-6) and s2[1] == pytest.approx(tan, rel=1e-6)


def test_joints_converge_to_the_grid_envelope():
    """The grid envelope (the brute-force scan's result) differs from the exact path by
    less than one grid step times the slope: its edges move with the grid."""
    dx, R = 1e-5, 0.038
    x = dx * np.arange(int(1.0 / dx) + 1)
    ev = joints(0.02032, 0.3048, 0.019, at_m=0.3048)
    h, _ = ev.heights(x)
    c_grid, _, _ = envelope(h, dx, R)
    c, _ = exact_centre_path([ev])(x, R)
    assert np.max(np.abs(c - c_grid)) < dx
    assert np.max(np.abs(c - c_grid)) > 0  # the grid's edge is off (the check can fail)


def test_wide_groove_touches_the_bottom():
    """A groove wider than 2 sqrt(2 R D - D^2) lets the wheel reach its bottom."""
    R, D, w = 0.038, 0.01, 0.1
    x = np.linspace(0.0, w, 1001) + 0.5
    c, s = joints_envelope(x, 0.5, w, 1.0, D, R)
    assert c.min() == -D
    assert np.all(s[c == -D] == 0.0)


def test_curb_drop_and_rectangles_against_closed_forms():
    R, H, at = 0.0635, 0.03, 0.5
    x = np.linspace(0.3, 0.7, 40001)
    # step up: the centre circles the corner (at, H) from sqrt(2 R H - H^2) before it
    c, s = steps_envelope(x, [at], [0.0, H], R)
    lead = math.sqrt(2 * R * H - H * H)
    u = at - x
    arc = (u > 0) & (u < lead)
    np.testing.assert_allclose(c[arc], H - R + np.sqrt(R**2 - u[arc] ** 2), atol=1e-15)
    np.testing.assert_allclose(s[arc], u[arc] / np.sqrt(R**2 - u[arc] ** 2), rtol=1e-12)
    assert np.all(c[u >= lead] == 0.0) and np.all(c[x >= at] == H)
    # step down: circles the corner (at, 0) until it meets the lower level
    c, s = exact_centre_path([drop(H, at)])(x, R)
    q = x - at
    reach = math.sqrt(R**2 - (R - H) ** 2)
    arc = (q > 0) & (q < reach)
    np.testing.assert_allclose(c[arc], np.sqrt(R**2 - q[arc] ** 2) - R, atol=1e-15)
    assert np.all(c[q <= 0] == 0.0) and np.all(c[q >= reach] == -H)
    # a rectangular bump, pothole and threshold: their pieces and heights
    for ev, levels in (
        (bump(0.02, 0.1, "rectangle", at), [0.0, 0.02, 0.0]),
        (pothole(0.03, 0.2, "rectangle", at), [0.0, -0.03, 0.0]),
        (threshold(0.02, 0.05, "rectangle", at), [0.0, 0.02, 0.0]),
    ):
        c, s = exact_centre_path([ev])(x, R)
        c_ref, s_ref = steps_envelope(x, [at, at + ev.length_m], levels, R)
        assert np.array_equal(c, c_ref) and np.array_equal(s, s_ref)


def test_superposed_steps_and_smooth_shapes():
    a = exact_centre_path([curb(0.02, 0.5), drop(0.02, 0.8)])  # a 0.3 m plateau
    x = np.array([0.4, 0.65, 0.95])
    c, _ = a(x, 0.0635)
    assert list(c) == [0.0, 0.02, 0.0]
    assert exact_centre_path([bump(0.02, 0.1)]) is None  # halfsine: the grid envelope
    assert exact_centre_path([joints(0.02, 0.3, 0.01), curb(0.02)]) is None
    assert shortest_piece_m([joints(0.02, 0.3, 0.01)]) == pytest.approx(0.02)
    assert shortest_piece_m([curb(0.02)]) == math.inf
    assert shortest_piece_m([threshold(0.02, 0.05, "rectangle", 0.5)]) == pytest.approx(0.05)
    with pytest.raises(ParameterError):
        EdgeProfile.steps([0.5, 0.4], [0, 1, 0])
    with pytest.raises(ParameterError, match="wheel radius"):
        joints_envelope([0.0], 0.1, 0.02, 0.3, 0.01, -1.0)


@pytest.mark.parametrize("ev", [joints(0.02032, 0.3048, 0.019, 0.3048), curb(0.03, 0.5)])
def test_inputs_are_the_exact_paths_and_chunks_are_bit_identical(ev):
    model = read_model("paper13_herl2014")
    dt, v = 5e-4, 1.0
    w = event_inputs(model, [ev], v, 2.0, dt)
    chunks = list(iter_event_inputs(model, [ev], v, 2.0, dt, chunk_samples=997))
    assert np.array_equal(np.concatenate([c.displacement_m for c in chunks]), w.displacement_m)
    assert np.array_equal(np.concatenate([c.velocity_m_s for c in chunks]), w.velocity_m_s)
    path = exact_centre_path([ev])
    for p, inp in enumerate(model.inputs):
        lag = model.geometry.wheelbase_m if inp.axle == "rear" else 0.0
        R = inp.wheel_radius_m
        x = v * w.time_s - lag
        c, s = path(x, R)
        np.testing.assert_allclose(w.displacement_m[:, p], c, rtol=0, atol=1e-15)
        # the velocity is the closed form's except at the sample nearest each kink of the
        # path (a bridged joint's middle; the foot of a step up), where it is the
        # impulse-consistent value (docs/contact.md, "Exact edges")
        if ev.kind == "joints":
            kinks = ev.at_m + ev.spacing_m * np.arange(10) + ev.length_m / 2
        else:
            kinks = np.array([ev.at_m - math.sqrt(2 * R * ev.height_m - ev.height_m**2)])
        kinks = kinks[(kinks > x[0]) & (kinks < x[-1])]
        assert kinks.size >= 1
        near = np.unique(np.rint((kinks - x[0]) / (v * dt)).astype(int))
        other = np.setdiff1d(np.arange(x.size), near)
        np.testing.assert_allclose(w.velocity_m_s[other, p], v * s[other], rtol=0, atol=1e-12)
        vn = w.velocity_m_s[near, p]
        assert np.all(np.abs(vn - v * s[near]) > 1e-3)  # changed where it matters
        # the trapezoid rule over the two steps around the kink is the exact rise
        trap = dt / 2 * (v * s[near - 1] + 2 * vn + v * s[near + 1])
        np.testing.assert_allclose(trap, c[near + 1] - c[near - 1], rtol=0, atol=1e-15)
    # the same road position at another step reads the same numbers
    w2 = event_inputs(model, [ev], v, 2.0, 2 * dt)
    np.testing.assert_allclose(w2.displacement_m, w.displacement_m[::2], rtol=0, atol=1e-15)


# ------------------------------------------------------------------ lippage (issue 22)
def _lippage_pieces(at, w, s, depth, lip, n):
    """Explicit pieces of ``n`` joints between pavers alternately raised by ``lip``."""
    breaks, levels = [], [0.0]
    for g in range(n):
        breaks += [at + g * s, at + g * s + w]
        levels += [-depth, lip if (g + 1) % 2 == 1 else 0.0]
    return breaks, levels


@pytest.mark.parametrize("radius", [0.0635, 0.305])  # a caster, and a wheel > 3 pavers long
def test_lippage_joints_equal_their_explicit_pieces(radius):
    at, w, s, depth, lip = 0.5, 0.01, 0.101, 0.005, 0.003
    x = np.linspace(0.2, 1.3, 30001)
    c, sl = EdgeProfile.joints(at, w, s, depth, lip)(x, radius)
    b, lv = _lippage_pieces(at, w, s, depth, lip, 20)
    c_ref, s_ref = steps_envelope(x, b, lv, radius)
    np.testing.assert_allclose(c, c_ref, rtol=0, atol=1e-15)
    np.testing.assert_allclose(sl, s_ref, rtol=0, atol=1e-12)
    # the road steps up and down by the lippage: the centre reaches lip on raised pavers,
    # and a 10 mm groove beside a 3 mm step is bridged from the raised edge (the circle
    # about it stays above the lower paver for sqrt(2 R lip - lip^2) > 10 mm)
    assert c.max() == pytest.approx(lip) and c.min() == 0.0


def test_lippage_with_vanishing_depth_is_alternating_curbs_in_closed_form():
    R, at, w, s, lip = 0.0635, 0.5, 0.004, 0.2, 0.004
    x = np.linspace(0.3, 1.4, 40001)
    c, _ = joints_envelope(x, at, w, s, 1e-12, R, lip)
    # alternating curbs of height lip: up at the raised paver's edge, down after it
    ups = [at + w + 2 * k * s for k in range(3)]
    downs = [at + (2 * k + 1) * s for k in range(3)]
    b = sorted(ups + downs)
    c_ref, _ = steps_envelope(x, b, [0.0, lip, 0.0, lip, 0.0, lip, 0.0], R)
    np.testing.assert_allclose(c, c_ref, rtol=0, atol=1e-11)
    # before the first step up: the circle over the corner (at + w, lip)
    u = ups[0] - x
    lead = math.sqrt(2 * R * lip - lip**2)
    arc = (u > 0) & (u < lead)
    np.testing.assert_allclose(c[arc], lip - R + np.sqrt(R**2 - u[arc] ** 2), atol=1e-11)


def test_zero_lippage_is_todays_joints_bit_for_bit():
    model = read_model("paper13_herl2014")
    a = event_inputs(model, [joints(0.01, 0.101, 0.005, 0.3)], 1.0, 1.0, 1e-3)
    b = event_inputs(model, [joints(0.01, 0.101, 0.005, 0.3, lippage_m=0.0)], 1.0, 1.0, 1e-3)
    assert np.array_equal(a.displacement_m, b.displacement_m)
    assert np.array_equal(a.velocity_m_s, b.velocity_m_s)
    assert "lippage_m" not in joints(0.01, 0.101, 0.005).to_dict()
    lip = event_inputs(model, [joints(0.01, 0.101, 0.005, 0.3, lippage_m=0.003)], 1.0, 1.0, 1e-3)
    assert lip.displacement_m.max() == pytest.approx(0.003) and "lippage 3 mm" in lip.description
    # the grid heights agree with the pieces
    h, _ = joints(0.01, 0.101, 0.005, 0.3, lippage_m=0.003).heights(np.array([0.2, 0.35, 0.45]))
    assert list(h) == [0.0, 0.003, 0.0]
    with pytest.raises(ParameterError, match="lippage"):
        joints(0.01, 0.101, 0.005, lippage_m=-0.001)
    with pytest.raises(ParameterError, match="lippage 0.1 m"):
        event_inputs(model, [joints(0.01, 0.101, 0.005, lippage_m=0.1)], 1.0, 1.0, 1e-3)


def test_lippage_point_interpreted_equals_compiled():
    from wheelvib.excitation import enveloping as env

    point = getattr(env._lippage_point, "py_func", env._lippage_point)  # without numba
    args = (0.5, 0.01, 0.101, 0.005, 0.003)
    x = np.linspace(0.3, 1.0, 701)
    for R in (0.0635, 0.305):
        ref = np.array([point(xi, *args, R) for xi in x])
        c, s = EdgeProfile.joints(*args[:4], args[4])(x, R)
        np.testing.assert_allclose(c, ref[:, 0], rtol=0, atol=1e-15)
        np.testing.assert_allclose(s, ref[:, 1], rtol=0, atol=1e-12)


def test_only_vertical_faces_are_refused_as_higher_than_the_wheel():
    """A square-edged threshold as high as the smallest wheel radius cannot be rolled up
    (its face strikes above the axle) and is refused naming the event; the same height
    beveled 1:2 (trapezoid) or rounded is ridden up its slope."""
    model = read_model("paper13")
    r_min = min(w.wheel_radius_m for w in model.inputs if w.wheel_radius_m is not None)
    h = 1.05 * r_min
    with pytest.raises(ParameterError, match="threshold: height"):
        event_inputs(model, [threshold(h, 0.5, "rectangle")], 1.0, 1.0, 1e-3)
    for shape in ("trapezoid", "halfsine"):
        inputs = event_inputs(model, [threshold(h, 0.5, shape)], 1.0, 1.0, 1e-3)
        assert np.all(np.isfinite(inputs.displacement_m))
        assert inputs.displacement_m.max() == pytest.approx(h, rel=1e-6)
