"""The road-input store of a family of rides (issue 24, excitation/road_spec.py
``RoadInputStore``): the same inputs as :func:`road_inputs` bit for bit where the unevenness
level is the first one built, to round-off at another level (sqrt(Gd(n0)) scaling), and
the rear wheels' samples reused when only the caster radius changes."""

import numpy as np
import pytest

from wheelvib.excitation import wheels
from wheelvib.excitation.road_spec import RoadInputStore, parse_road, road_inputs
from wheelvib.model import read_model

JOINTS = "joints:width=0.02032,spacing=0.3048,depth=0.019,at=0.3048"
CASTERS = "front_right.wheel_radius_m"


@pytest.fixture(scope="module")
def model():
    return read_model("paper13_herl2014")


def _inputs(m, store=None):
    return road_inputs(m, parse_road(JOINTS), 1.0, 0.8, 5e-4, 1, store=store)[0]


def _same(a, b):
    assert np.array_equal(a.displacement_m, b.displacement_m)
    assert np.array_equal(a.velocity_m_s, b.velocity_m_s)
    assert a.description == b.description


def test_first_level_bit_for_bit(model):
    store = RoadInputStore()
    _same(_inputs(model, store), _inputs(model))
    _same(_inputs(model, store), _inputs(model))  # from the store


def test_other_level_round_off(model):
    store = RoadInputStore()
    _inputs(model, store)
    for factor in (0.31, 1.7):
        m = model.with_parameters({"unevenness.gd_n0_m3": model.unevenness.gd_n0_m3 * factor})
        a, b = _inputs(m, store), _inputs(m)
        for x, y in ((a.displacement_m, b.displacement_m), (a.velocity_m_s, b.velocity_m_s)):
            assert np.max(np.abs(x - y)) <= 1e-13 * np.max(np.abs(y))
        assert a.description == b.description


def test_caster_radius_resamples_the_front_only(model, monkeypatch):
    store = RoadInputStore()
    _inputs(model, store)
    calls = []
    real = wheels.enveloped_profile
    monkeypatch.setattr(wheels, "enveloped_profile",
                        lambda p, r: calls.append(r) or real(p, r))  # fmt: skip
    m = model.with_parameters({CASTERS: 0.05, "front_left.wheel_radius_m": 0.05})
    a = _inputs(m, store)
    assert calls and set(calls) == {0.05}  # the rear wheels' samples were kept
    monkeypatch.setattr(wheels, "enveloped_profile", real)
    _same(a, _inputs(m))


def test_bounded(model, monkeypatch):
    monkeypatch.setattr(RoadInputStore, "MAX_BYTES", 1000)  # less than one ride's inputs
    store = RoadInputStore()
    _same(_inputs(model, store), _inputs(model))
    assert not store._road
    assert not any(samples for _, samples in store._profiles.values())
