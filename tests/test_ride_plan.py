"""The prepared ride (issue 24 item 1): a :class:`RidePlan` built once, run by its route,
re-run with new parameter values; every route equals ``ride()`` of the same model."""

from __future__ import annotations

import ast
import inspect

import numpy as np
import pytest

import wheelvib.ride as ride_module
from wheelvib.errors import ParameterError
from wheelvib.model import default_model
from wheelvib.model.topology import Unevenness
from wheelvib.ride import ROUTE_FUNCTIONS, check_ride, plan_ride, ride

JOINTS = "joints:width=0.02,spacing=0.3,depth=0.019,at=0.3"


def _verdicts(res):
    return {b: v.to_dict() for b, v in res.bodies.items()}


@pytest.mark.parametrize(
    "road, kw",
    [
        ("iso8608:C", {"route": "spectral", "duration_s": 30.0}),
        ("sine:f=3,amplitude=0.002", {"route": "spectral", "duration_s": 20.0}),
        (JOINTS, {"duration_s": 3.0}),
        (JOINTS, {"duration_s": 3.0, "summary_only": True, "contact": "unilateral"}),
        ("iso8608:B", {"duration_s": 3.0, "summary_only": True, "seed": 4, "spectra": True}),
    ],
)
def test_plan_runs_each_route_as_ride_does(road, kw):
    m = default_model()
    plan = plan_ride(m, road, 1.0, **kw)
    assert plan.prepared and plan.system is not None and plan.layout is not None
    assert plan.route == ("spectral" if kw.get("route") == "spectral" else
                          "streamed" if kw.get("summary_only") else "time")  # fmt: skip
    a, b = plan.run(), ride(m, road, 1.0, **kw)
    assert _verdicts(a) == _verdicts(b)
    assert a.to_dict() == b.to_dict()


def test_with_parameters_equals_ride_of_the_changed_model_and_reuses_inputs():
    m = default_model().with_unevenness(Unevenness(2e-6, source="test"))
    plan = plan_ride(m, JOINTS, 1.0, 2.0, seed=1)
    base_inputs, _ = plan.road_inputs()
    # a stiffness: the system changes, the road inputs are the same object (not rebuilt)
    stiff = {"k7.stiffness_n_per_m": 2.5 * m.get_parameter("k7.stiffness_n_per_m")}
    p2 = plan.with_parameters(stiff)
    assert p2.road_inputs()[0] is base_inputs
    assert not np.array_equal(p2.system.stiffness, plan.system.stiffness)
    assert _verdicts(p2.run()) == _verdicts(
        ride(m.with_parameters(stiff), JOINTS, 1.0, 2.0, seed=1)
    )
    # a wheel radius or the unevenness: the inputs are rebuilt, and equal a fresh ride's
    for values in ({"front_right.wheel_radius_m": 0.05}, {"unevenness.gd_n0_m3": 8e-6}):
        p3 = plan.with_parameters(values)
        assert p3.road_inputs()[0] is not base_inputs
        fresh = ride(m.with_parameters(values), JOINTS, 1.0, 2.0, seed=1)
        np.testing.assert_array_equal(p3.road_inputs()[0].displacement_m,
                                      fresh.inputs.displacement_m)  # fmt: skip
        assert _verdicts(p3.run()) == _verdicts(fresh)
    # back to the first values: the cached inputs again
    assert plan.with_parameters({}).road_inputs()[0] is base_inputs


def test_response_only_equals_the_time_route_record():
    m = default_model()
    plan = plan_ride(m, JOINTS, 1.0, 2.0, bodies=["seat"])
    res = ride(m, JOINTS, 1.0, 2.0)
    np.testing.assert_array_equal(plan.response().acceleration_m_s2, res.response.acceleration_m_s2)
    assert list(plan.run().bodies) == ["seat"]


def test_checked_plan_is_not_runnable_and_errors_name_the_field():
    plan = check_ride(default_model(), JOINTS, 1.0, 2.0)
    # the default step over joints is chosen from their width (analysis.timestep.ride_time_step)
    assert not plan.prepared and plan.dt_s == pytest.approx(plan.time_step.dt_s, rel=0.1)
    assert plan.dt_s <= 1e-3
    with pytest.raises(ParameterError, match="only checked"):
        plan.run()
    with pytest.raises(ParameterError, match="unknown body 'nose'"):
        plan_ride(default_model(), JOINTS, 1.0, 2.0, bodies=["nose"])
    with pytest.raises(ParameterError, match="spectral route is linear"):
        plan_ride(default_model(), "iso8608:C", 1.0, route="spectral", contact="unilateral")


def test_ride_and_route_functions_are_short_and_take_the_plan():
    """No function of the ride and route code is over 80 lines (issue 24); every route is a
    function of the plan alone (and a progress callback)."""
    tree = ast.parse(inspect.getsource(ride_module))
    long = [
        f"{fn.name}: {fn.end_lineno - fn.lineno + 1} lines"
        for fn in ast.walk(tree)
        if isinstance(fn, ast.FunctionDef)
        and fn.end_lineno - fn.lineno + 1 > 80
        and fn.name != "ride"  # its docstring is the public reference (code: 25 lines)
    ]
    assert not long, long
    ride_fn = next(f for f in ast.walk(tree) if isinstance(f, ast.FunctionDef) and f.name == "ride")
    body = ride_fn.body[1:]  # after the docstring
    assert body[-1].end_lineno - body[0].lineno + 1 <= 30
    for route in ROUTE_FUNCTIONS.values():
        assert list(inspect.signature(route).parameters) == ["plan", "progress"]


def test_streamed_plan_keeps_a_short_roads_chunks_and_equals_a_fresh_ride():
    m = default_model()
    plan = plan_ride(m, JOINTS, 1.0, 2.0, summary_only=True, chunk_samples=500)
    first = list(plan.road_chunks())
    again = list(plan.road_chunks())
    assert len(first) > 1 and all(a is b for a, b in zip(first, again, strict=True))
    stiff = {"k7.stiffness_n_per_m": 4.0e4}
    p2 = plan.with_parameters(stiff)
    assert list(p2.road_chunks())[0] is first[0]
    fresh = ride(m.with_parameters(stiff), JOINTS, 1.0, 2.0, summary_only=True, chunk_samples=500)
    assert _verdicts(p2.run()) == _verdicts(fresh)
    assert _verdicts(plan.run()) == _verdicts(ride(m, JOINTS, 1.0, 2.0, summary_only=True,
                                                   chunk_samples=500))  # fmt: skip


def test_a_short_roads_chunks_are_built_as_consumed_and_kept_once_complete():
    """The kept chunks are built as they are consumed (not all before the ride starts),
    and kept only when the last one was built."""
    plan = plan_ride(default_model(), JOINTS, 1.0, 2.0, summary_only=True, chunk_samples=500)
    partial = plan.road_chunks()
    head = next(partial)  # abandoned: nothing kept
    first = list(plan.road_chunks())
    assert first[0] is not head
    assert np.array_equal(first[0].displacement_m, head.displacement_m)
    assert list(plan.road_chunks())[0] is first[0]


# ------------------------------------------------------------- the call path (issue 24)
def _count_calls(monkeypatch, targets):
    """Wrap each (module, name) function in every loaded ``wheelvib`` module that holds it
    (``from x import f`` copies the name); return the call log: name -> list of first
    arguments."""
    import importlib
    import sys

    log: dict[str, list] = {name: [] for _, name in targets}
    for modname, name in targets:
        original = getattr(importlib.import_module(modname), name)

        def counted(*args, __f=original, __name=name, **kwargs):
            log[__name].append(args[0] if args else None)
            return __f(*args, **kwargs)

        for mname, mod in list(sys.modules.items()):
            if mname.startswith("wheelvib") and mod is not None and vars(mod).get(name) is original:
                monkeypatch.setattr(mod, name, counted)
    return log


@pytest.mark.parametrize(
    "road, kw, layouts",
    [
        (JOINTS, {"duration_s": 2.0}, 1),
        (JOINTS, {"duration_s": 2.0, "summary_only": True}, 1),
        (JOINTS, {"duration_s": 2.0, "contact": "unilateral"}, 1),
        (JOINTS, {"duration_s": 2.0, "summary_only": True, "contact": "unilateral"}, 1),
        ("sine:f=3,amplitude=0.002", {"duration_s": 2.0, "summary_only": True}, 1),
        ("sine:f=3,amplitude=0.002", {"duration_s": 2.0, "contact": "unilateral"}, 1),
        # random roads: the plan's layout is handed to the random-road builders too
        # (excitation/wheels.py iso8608_*, the cost, analysis/stationary.py; before: 7 and 3)
        ("iso8608:B", {"duration_s": 2.0, "seed": 1}, 1),
        ("iso8608:B", {"duration_s": 2.0, "seed": 1, "summary_only": True}, 1),
        ("iso8608:C", {"route": "spectral", "duration_s": 20.0}, 1),
        ("bump:height=0.02,length=0.3", {"summary_only": True}, 1),
    ],
)
def test_a_ride_assembles_lays_out_and_builds_contact_once(monkeypatch, road, kw, layouts):
    """Issue 24, "the model followed from ride() enters each module once per stage": one
    ride assembles its model once, lays out its wheels once, solves its static equilibrium
    once and builds its contact elements at most once; every later stage is handed the
    plan's system (``as_system`` never sees the Model). Fails if a stage re-derives them
    (before this change: wheel_layout 4, assemble up to 7 and contact elements twice per
    contact ride)."""
    from wheelvib.model.topology import Model

    m = default_model()
    ride(m, road, 1.0, **kw)  # warm: imports every module of the path before patching
    log = _count_calls(
        monkeypatch,
        [
            ("wheelvib.model.assembly", "assemble"),
            ("wheelvib.excitation.wheels", "wheel_layout"),
            ("wheelvib.model.statics", "static_equilibrium"),
            ("wheelvib.analysis.contact", "contact_elements"),
            ("wheelvib.analysis.modal", "as_system"),
        ],
    )
    res = ride(m, road, 1.0, **kw)
    assert res.bodies
    assert len(log["assemble"]) == 1
    assert len(log["wheel_layout"]) <= layouts
    assert len(log["static_equilibrium"]) == 1
    assert len(log["contact_elements"]) == (1 if "contact" in kw else 0)
    assert not [a for a in log["as_system"] if isinstance(a, Model)]
