"""The shipped calibrated planar preset (docs/planar.md): its predictions of the HERL 2014
training rides at all three sensors, and a load split that calibration did not move."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wheelvib.fitting.calibration import predict_rides, read_rides
from wheelvib.model import read_model, static_equilibrium

RIDES = Path(__file__).resolve().parents[2] / "examples" / "data" / "herl2014_planar_rides.csv"


def test_load_split_not_calibrated():
    a = static_equilibrium(read_model("manual_planar")).static_load
    b = static_equilibrium(read_model("manual_planar_herl2014")).static_load
    for name in a:
        assert b[name]["share"] == pytest.approx(a[name]["share"], rel=1e-9)


@pytest.fixture(scope="module")
def predictions():
    """The preset's predictions of the 15 training rides, made once for the module."""
    model = read_model("manual_planar_herl2014")
    rides = read_rides(RIDES, model=model)
    return rides, predict_rides(model, rides)


def test_calibrated_preset_reproduces_its_calibration(predictions):
    """The preset predicts the 15 training rides (seat, footplate, backrest x 5 surfaces)
    as its calibration reported (examples/herl2014_planar_calibration/calibration.json), to
    1e-6 relative: the preset is today's calibration of the shipped rides (the inputs, the
    footprint of the unevenness, the time route it was fitted with)."""
    import json

    rides, preds = predictions
    shipped = json.loads(
        (RIDES.parents[1] / "herl2014_planar_calibration" / "calibration.json").read_text()
    )
    # fitted from manual_planar, or (to save time) from the previous calibration of it,
    # whose uncalibrated values are manual_planar's (the preset's header says which)
    assert shipped["base_model"] in ("manual_planar", "manual_planar_herl2014")
    expected = {(r["ride_id"], r["body"]): r["predicted_a_w_m_s2"] for r in shipped["rides"]}
    for r, p in zip(rides, preds, strict=True):
        assert p.a_w_m_s2 == pytest.approx(expected[(r.ride_id, r.body)], rel=1e-6)


def test_calibrated_preset_predicts_the_training_rides(predictions):
    """All 15 training rides within the riders' SD and a geometric-mean ratio within 5 %
    of 1 (the calibration's own criterion, docs/planar.md)."""
    rides, preds = predictions
    inside = sum(
        abs(p.a_w_m_s2 - r.a_w_m_s2) <= r.a_w_sd_m_s2 for r, p in zip(rides, preds, strict=True)
    )
    assert inside == 15
    ratios = np.array([p.a_w_m_s2 / r.a_w_m_s2 for r, p in zip(rides, preds, strict=True)])
    assert np.exp(np.mean(np.log(ratios))) == pytest.approx(1.0, abs=0.05)


@pytest.mark.xfail(
    strict=True,
    reason="the recalibration with the footplate mount's bound at 5 kN/m (docs/planar.md) "
    "gives a rear tyre of 29.5 kN/m, a 10.1 mm sag under its 299 N: just over this test's "
    "10 mm (the rear tyre is not identified by the rides, 1.2-722 kN/m); the threshold is "
    "kept, not loosened. Strict: a calibration that meets it again makes this fail, so the "
    "mark is removed then.",
)
def test_rear_tyre_is_a_tyre_now():
    """With the unevenness felt through each tyre's footprint the fit no longer needs a rear
    tyre soft enough to low-pass it (6.9 kN/m, a 43 mm sag, before): the calibrated rear
    tyre sags less than 10 mm under its geometry-fixed static load."""
    model = read_model("manual_planar_herl2014")
    load = static_equilibrium(model).static_load["rear_right"]["newtons"]
    assert load / model.get_parameter("k12.stiffness_n_per_m") < 0.010


def test_the_three_statements_of_the_bounds_agree():
    """The bounds the preset was fitted with are stated three times: the example's
    PARAMETERS (what its leave-one-surface-out refits use), the docs' command and the
    preset's header. They agree, and every calibrated value of the preset lies within them
    (the footplate mount's lower bound, 5e3 N/m, from the hangers' bending: docs/planar.md)."""
    import re
    import runpy

    root = RIDES.parents[2]
    params = runpy.run_path(str(root / "examples" / "herl2014_planar_calibrate.py"))["PARAMETERS"]
    docs = (root / "docs" / "planar.md").read_text(encoding="utf-8")
    section = docs[docs.index("## Calibrated on the three HERL sensors") :]
    header = root / "src" / "wheelvib" / "model" / "presets" / "manual_planar_herl2014.toml"
    header = header.read_text(encoding="utf-8").split("[model]")[0]
    pattern = r"--param (\S+=\S+)"
    in_docs = re.findall(pattern, section[: section.index("```", section.index("```") + 3)])
    assert list(params) == in_docs == re.findall(pattern, header)
    model = read_model("manual_planar_herl2014")
    for spec in params:
        names, bounds = spec.split("=")
        lo, hi = (float(b) for b in bounds.split(":"))
        for name in names.split("+"):
            assert lo * (1 - 1e-9) <= model.get_parameter(name) <= hi * (1 + 1e-9), name
