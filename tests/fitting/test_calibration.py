"""Calibration to measured rides (fitting/calibration.py) and the calibrate verb."""

from __future__ import annotations

import io
import json

import pytest

from wheelvib.cli import main
from wheelvib.errors import InputDataError, ParameterError
from wheelvib.fitting.calibration import (
    calibrate,
    default_parameters,
    predict_rides,
    read_rides,
    ride_residuals,
)
from wheelvib.fitting.parameters import make_spec

HEADER = "ride_id,road,speed_m_s,duration_s,body,a_w_m_s2,a_w_sd_m_s2\n"
ROADS = [
    "joints:width=0.02,spacing=0.3,depth=0.019",
    "joints:width=0.03,spacing=0.3,depth=0.019",
    "joints:width=0.03,spacing=0.15,depth=0.019",
]
TRUE = {"k10.stiffness_n_per_m": 2.0e5, "k11.stiffness_n_per_m": 2.0e5}


def _rides_text(values):
    return HEADER + "".join(
        f'r{i},"{road}",1.0,2.0,seat,{a:.10g},{0.3 * a:.10g}\n'
        for i, (road, a) in enumerate(zip(ROADS, values, strict=True))
    )


@pytest.fixture(scope="module")
def synthetic(paper_model_module):
    """'Measured' rides made by a model with stiffer casters: the truth to recover."""
    truth = paper_model_module.with_parameters(TRUE)
    rides = read_rides(io.StringIO(_rides_text([0.1, 0.1, 0.1])), name="tmp")
    preds = predict_rides(truth, rides)
    return read_rides(io.StringIO(_rides_text([p.a_w_m_s2 for p in preds])), name="synthetic")


@pytest.fixture(scope="module")
def paper_model_module():
    from wheelvib.model.io import default_model

    return default_model()


def test_calibration_recovers_a_known_caster_stiffness(paper_model_module, synthetic):
    """Three rides made with caster tyres of 2e5 N/m; from the paper's 3e4 N/m the fit finds
    the value the rides were made with (the predictions are deterministic, so the minimum is
    exact up to the optimiser's tolerance: 1 %) and then predicts every ride to 1e-3."""
    spec = make_spec("k10.stiffness_n_per_m+k11.stiffness_n_per_m", 1e4, 1e6)
    res = calibrate(paper_model_module, synthetic, [spec], leave_one_out=False, source="synthetic")
    assert res.fit.values[0] == pytest.approx(2.0e5, rel=0.01)
    for m, p in zip(res.rides, res.predicted, strict=True):
        assert p.a_w_m_s2 == pytest.approx(m.a_w_m_s2, rel=1e-3)
    assert res.model.get_parameter("k11.stiffness_n_per_m") == res.fit.values[0]
    assert "calibrated on synthetic" in res.model.link("k10").source
    d = res.to_dict()
    assert d["summary"]["within_sd"] == 3 and d["parameters"][0]["ci95_lower"] < 2.0e5


def test_residuals_are_in_units_of_the_riders_sd(synthetic):
    preds = [p.__class__(p.ride_id, p.body, 2 * p.a_w_m_s2, p.vdv_m_s1_75) for p in
             predict_rides_cached(synthetic)]  # fmt: skip
    r = ride_residuals(synthetic, preds)
    # predicted twice the measured mean, SD = 0.3 x mean: residual (2a - a) / 0.3a = 3.33
    assert r == pytest.approx([1 / 0.3] * 3, rel=1e-9)  # the file holds 10 digits


def predict_rides_cached(rides):
    from wheelvib.fitting.calibration import RidePrediction

    return [RidePrediction(r.ride_id, r.body, r.a_w_m_s2, 0.0) for r in rides]


def test_default_parameters_are_the_physical_chair_set(paper_model):
    names = [s.name for s in default_parameters(paper_model)]
    assert names == [
        "k10.stiffness_n_per_m+k11.stiffness_n_per_m",
        "k12.stiffness_n_per_m+k13.stiffness_n_per_m",
        "front_right.wheel_radius_m+front_left.wheel_radius_m",
        "unevenness.gd_n0_m3",
    ]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("ride_id,road\nx,flat\n", "missing column 'speed_m_s'"),
        (HEADER + "a,flat,1,5,seat,0.5,0.1\na,flat,1,5,seat,0.6,0.1\n", "already given on line 2"),
        (HEADER + "a,bogus:1,1,5,seat,0.5,0.1\n", "line 2, column 'road'"),
        (HEADER + "a,flat,fast,5,seat,0.5,0.1\n", "line 2, column 'speed_m_s': 'fast'"),
        (HEADER + "a,flat,1,0,seat,0.5,0.1\n", "line 2, column 'duration_s': '0' must be > 0"),
        (HEADER + "a,flat,1,5,saddle,0.5,0.1\n", "column 'body': 'saddle' is not a body"),
        (HEADER + "a,flat,1,5,seat,-1,0.1\n", "column 'a_w_m_s2': '-1' must be >= 0"),
        (HEADER + "a,flat,1,5,seat,0.5,0\n", "column 'a_w_sd_m_s2': '0' must be > 0"),
        (HEADER + "a,flat,1,5,seat,0.5,0.1,extra\n", "line 2: 8 cells, expected 7"),
        (HEADER.replace("\n", ",colour\n") + "a,flat,1,5,seat,0.5,0.1,red\n", "unknown column"),
        (HEADER + "a,flat,1,5000,seat,0.5,0.1\n", "longer than the 600 s"),
    ],
)
def test_bad_rides_name_row_column_and_value(paper_model, text, expected):
    with pytest.raises(InputDataError, match=expected):
        read_rides(io.StringIO(text), name="rides.csv", model=paper_model)


def test_bad_parameters_are_refused(paper_model):
    rides = read_rides(io.StringIO(HEADER + "a,flat,1,2,seat,0.5,0.1\n"))
    with pytest.raises(ParameterError, match="unknown parameter"):
        calibrate(paper_model, rides, [make_spec("k99.stiffness_n_per_m", 1, 2)])
    with pytest.raises(ParameterError, match="same kind"):
        calibrate(paper_model, rides, [make_spec("k10.stiffness_n_per_m+head.mass_kg", 1, 2)])


def test_calibrate_cli_writes_all_or_nothing(tmp_path, capsys, synthetic):
    p = tmp_path / "rides.csv"
    p.write_text(
        "# synthetic\n"
        + HEADER
        + "".join(
            f'{r.ride_id},"{r.road.text}",1.0,2.0,seat,{r.a_w_m_s2!r},{r.a_w_sd_m_s2!r}\n'
            for r in synthetic
        )
    )
    out = tmp_path / "cal"
    argv = ["calibrate", str(p), "--param", "k10.stiffness_n_per_m+k11.stiffness_n_per_m=1e4:1e6",
            "--out", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["parameters"][0]["value"] == pytest.approx(2.0e5, rel=0.01)
    assert len(data["leave_one_out"]) == 3
    assert sorted(x.name for x in out.iterdir()) == [
        "calibrated_model.toml", "calibration.csv", "calibration.json", "calibration.png",
    ]  # fmt: skip
    # the calibrated model is a model file ride can use
    assert main(["ride", "--model", str(out / "calibrated_model.toml"), "--road", "flat",
                 "--duration", "2"]) == 0  # fmt: skip
    capsys.readouterr()
    # a failing calibration (unknown parameter) leaves nothing behind
    bad = tmp_path / "bad"
    assert (
        main(["calibrate", str(p), "--param", "k99.stiffness_n_per_m=1:2", "--out", str(bad)]) == 2
    )
    assert "k99" in capsys.readouterr().err and not bad.exists()


HERL_RIDES = "herl2014_rides.csv"


@pytest.fixture(scope="module")
def herl_rides():
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[2]
    return read_rides(root / "examples" / "data" / HERL_RIDES)


def _shipped(folder):
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[2]
    return json.loads((root / "examples" / folder / "calibration.json").read_text())


@pytest.mark.parametrize(
    ("preset", "base", "folder"),
    [
        ("paper13_herl2014", "paper13", "herl2014_calibration"),
        ("herl2014_iso5982", "paper13_iso5982", "herl2014_iso5982_calibration"),
    ],
)
def test_herl_training_calibration_reproduces_the_shipped_preset(herl_rides, preset, base, folder):
    """The shipped HERL presets are today's calibration of the shipped training rides:

    * the preset predicts every ride as its calibration reported (``calibration.json``), to
      1e-6 relative: the objective (rides, inputs, time route) is the one it was fitted on;
    * a refit started at the preset's values (unilateral contact, the law the two-law choice
      kept) stays there to 1e-5 relative (the optimiser's xtol is 1e-8 in log coordinates):
      the preset is the fit's minimum. Started at the optimum, it costs a Jacobian or two
      (about 10 evaluations of the five rides) instead of the whole fit from ``base``.
    """
    from wheelvib.model.io import read_model

    model = read_model(preset)
    shipped = _shipped(folder)
    assert shipped["base_model"] == base
    expected = {(r["ride_id"], r["body"]): r["predicted_a_w_m_s2"] for r in shipped["rides"]}
    for r, p in zip(herl_rides, predict_rides(model, herl_rides), strict=True):
        assert p.a_w_m_s2 == pytest.approx(expected[(r.ride_id, r.body)], rel=1e-6), r.ride_id
    res = calibrate(model, herl_rides, contact="unilateral", leave_one_out=False,
                    max_evaluations=40)  # fmt: skip
    for name, value in res.fit.value_map().items():
        target = name.split("+")[0]
        assert value == pytest.approx(model.get_parameter(target), rel=1e-5), name


def test_leave_one_out_in_workers_equals_in_process(paper_model_module, synthetic):
    """The refits in worker processes give the same numbers as in this process."""
    spec = [make_spec("k10.stiffness_n_per_m+k11.stiffness_n_per_m", 2e4, 1e6)]
    kw = {"contact": None, "max_evaluations": 8}
    one = calibrate(paper_model_module, synthetic, spec, workers=1, **kw)
    two = calibrate(paper_model_module, synthetic, spec, workers=2, **kw)
    assert [x.to_dict() for x in one.leave_one_out] == [x.to_dict() for x in two.leave_one_out]
    assert one.fit.value_map() == two.fit.value_map()


def test_logged_metrics_equal_the_verdicts_bit_for_bit(herl_rides):
    """The fit's a_w and VDV of a logged ride (:func:`logged_a_w_vdv`, no band-limit
    assessment) are those of ``BodyVerdict.from_record(..., band_limited=True)`` exactly."""
    from wheelvib.comfort.band_limited import record_as_logged
    from wheelvib.comfort.verdict import BodyVerdict
    from wheelvib.fitting.calibration import logged_a_w_vdv, ride_plans
    from wheelvib.model.io import read_model

    model = read_model("paper13_herl2014")
    for r, plan in zip(herl_rides[1:3], ride_plans(model, herl_rides[1:3]), strict=True):
        res = plan.response()
        acc = res.acceleration_m_s2[:, res.body(r.body)]
        rec, rate = record_as_logged(acc, 1.0 / plan.dt_s, r.sample_rate_hz)
        v = BodyVerdict.from_record(rec, rate, "Wk", band_limited=True)
        assert logged_a_w_vdv(rec, rate, "Wk") == (v.a_w_m_s2, v.vdv_m_s1_75)
        assert v.a_w_m_s2 > 0.1
