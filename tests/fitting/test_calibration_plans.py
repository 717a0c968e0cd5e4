"""An optimiser evaluation's plans (issue 24, fitting/calibration.py ``plans_with``): one
trial model prepared once for all rides, the same predictions as each plan's own
``with_parameters``; and the unevenness level scaled from the plans' stored profile gives
fresh plans' predictions to round-off."""

import pathlib

import pytest

from wheelvib.fitting.calibration import (
    plans_with,
    predict_planned,
    predict_rides,
    read_rides,
    ride_plans,
)
from wheelvib.model import read_model

RIDES = pathlib.Path(__file__).parents[2] / "examples" / "data" / "herl2014_rides.csv"
GD = "unevenness.gd_n0_m3"


@pytest.fixture(scope="module")
def setup():
    rides = read_rides(RIDES)[:3]  # flat and two joint surfaces
    model = read_model("paper13_herl2014").with_contact("unilateral")
    return model, rides, ride_plans(model, rides)


def _values(model, gd_factor):
    return {
        "k10.stiffness_n_per_m": model.get_parameter("k10.stiffness_n_per_m") * 1.1,
        "front_right.wheel_radius_m": 0.045,
        "front_left.wheel_radius_m": 0.045,
        GD: model.get_parameter(GD) * gd_factor,
    }


def test_shared_trial_model_same_predictions(setup):
    model, rides, plans = setup
    values = _values(model, 1.0)
    shared = plans_with(plans, values)
    assert all(p.parts is shared[0].parts for p in shared)  # prepared once
    assert predict_planned(shared, rides) == predict_planned(
        [p.with_parameters(values) for p in plans], rides
    )
    assert predict_planned(shared, rides) == predict_rides(model.with_parameters(values), rides)


def test_scaled_unevenness_round_off(setup):
    model, rides, plans = setup
    values = _values(model, 2.3)
    a = predict_planned(plans_with(plans, values), rides)
    b = predict_rides(model.with_parameters(values), rides)
    for x, y in zip(a, b, strict=True):
        assert x.a_w_m_s2 == pytest.approx(y.a_w_m_s2, rel=1e-12)
        assert x.vdv_m_s1_75 == pytest.approx(y.vdv_m_s1_75, rel=1e-12)


def test_refit_order_longest_step_first(setup):
    from types import SimpleNamespace

    import numpy as np

    from wheelvib.fitting.calibration import refit_order, residual_rows

    _, rides, _ = setup
    n_rows = len(residual_rows(rides, range(len(rides))))
    rng = np.random.default_rng(0)
    J, r = rng.normal(size=(n_rows, 2)), rng.normal(size=n_rows)
    order = refit_order(rides, SimpleNamespace(jacobian=J, residuals=r))
    assert sorted(order) == list(range(len(rides)))
    steps = [
        np.linalg.norm(np.linalg.lstsq(J[rows], -r[rows], rcond=None)[0])
        for rows in (residual_rows(rides, [j for j in range(len(rides)) if j != i])
                     for i in order)
    ]  # fmt: skip
    assert steps == sorted(steps, reverse=True)
    assert refit_order(rides, SimpleNamespace(jacobian=None, residuals=None)) == [0, 1, 2]
