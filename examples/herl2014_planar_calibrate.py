"""Calibrate the planar chair on the shipped HERL 2014 training surfaces, all three sensors,
and test it by leaving one surface out (docs/planar.md).

The fit is ``wheelvib calibrate`` (:func:`wheelvib.fitting.calibration.calibrate`) of
:data:`PARAMETERS` to the 15 rides of ``examples/data/herl2014_planar_rides.csv`` (5
surfaces x seat, footplate, backrest; ``herl2014_planar_make_rides.py``). The load split is
not among them: it follows from the preset's geometry and does not move with any fitted
stiffness (tests/model/test_planar.py).

Leave-one-surface-out: for each surface the model is refitted on the other four (12 rides)
and predicts the held-out surface's three sensors. This is stricter than leaving out one
row (the other two sensors of the same surface would stay in the fit).

Run: ``python examples/herl2014_planar_calibrate.py [--start MODEL] [--law unilateral]
[--max-evaluations N] [--json FILE] [--surfaces ID,ID] [--quick]``
(``--surfaces``: hold out only these ride ids, e.g. one per process). By default each
refit starts from the calibrated preset ``manual_planar_herl2014`` (at most 40 evaluations
of 12 rides each); ``--start manual_planar`` refits from the uncalibrated preset (much
longer). The table goes to ``--json FILE``, or to ``herl2014_planar_loso.json`` in
``WHEELVIB_EXAMPLE_OUT``.

``--quick`` (what ``tests/test_examples.py`` runs, seconds instead of minutes): one surface
held out (surface 2), one parameter refitted (the frame's pitch inertia) with at most two
evaluations; the whole path runs (rides, refit, prediction of the held-out sensors) and the
script fails if a prediction is not a positive finite number or the refit is not a
calibration of the other 12 rides.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import numpy as np

from wheelvib.fitting.calibration import calibrate, predict_rides, read_rides
from wheelvib.fitting.parameters import parse_parameter_spec
from wheelvib.model.io import read_model

HERE = Path(__file__).resolve().parent
RIDES = HERE / "data" / "herl2014_planar_rides.csv"
PARAMETERS = (
    "k10.stiffness_n_per_m+k11.stiffness_n_per_m=1e4:1e6",  # caster tyres
    "k12.stiffness_n_per_m+k13.stiffness_n_per_m=3e3:1e6",  # rear tyres
    "front_right.wheel_radius_m+front_left.wheel_radius_m=0.038:0.102",  # 3-8 in casters
    "unevenness.gd_n0_m3=1e-8:1e-3",  # residual unevenness of every surface
    "k9f_right.stiffness_n_per_m+k9f_left.stiffness_n_per_m=1e4:2e6",  # caster forks/stems
    "footplate_mount.stiffness_n_per_m=5e3:2e6",  # both hangers + footplates (docs/planar.md)
    "frame.pitch_inertia_kg_m2=0.3:10",  # what pitches with the chair (docs/planar.md)
)


#: The ``--quick`` run: the surface held out and the one parameter refitted.
QUICK_SURFACE = "herl2014_surface_2"
QUICK_PARAMETERS = ("frame.pitch_inertia_kg_m2=0.3:10",)


def leave_one_surface_out(model, rides, specs, law, max_evaluations=40, surfaces=None):
    out = []
    surfaces = sorted({r.ride_id for r in rides}) if surfaces is None else surfaces
    for s in surfaces:
        train = [r for r in rides if r.ride_id != s]
        test = [r for r in rides if r.ride_id == s]
        res = calibrate(
            model, train, specs, leave_one_out=False, contact=law, max_evaluations=max_evaluations
        )
        assert len(res.rides) == len(train) == len(rides) - len(test)
        for r, p in zip(test, predict_rides(res.model, test), strict=True):
            out.append(
                {
                    "ride_id": r.ride_id,
                    "body": r.body,
                    "measured_a_w_m_s2": r.a_w_m_s2,
                    "sd_m_s2": r.a_w_sd_m_s2,
                    "predicted_a_w_m_s2": p.a_w_m_s2,
                    "within_sd": abs(p.a_w_m_s2 - r.a_w_m_s2) <= r.a_w_sd_m_s2,
                    "values": res.fit.value_map(),
                }
            )
        print(f"left out {s}: " + ", ".join(
            f"{o['body']} {o['predicted_a_w_m_s2']:.3f} ({o['measured_a_w_m_s2']:.2f})"
            for o in out[-len(test):]), flush=True)  # fmt: skip
    return out


def main(argv):
    quick = "--quick" in argv
    argv = [a for a in argv if a != "--quick"]
    options = {"--start": "manual_planar_herl2014", "--law": "unilateral",
               "--max-evaluations": "2" if quick else "40", "--json": None,
               "--surfaces": None}  # fmt: skip
    for flag in list(options):
        if flag in argv:
            i = argv.index(flag)
            options[flag] = argv[i + 1]
            argv = argv[:i] + argv[i + 2 :]
    out = options["--json"]
    if out is None and os.environ.get("WHEELVIB_EXAMPLE_OUT"):
        out = str(Path(os.environ["WHEELVIB_EXAMPLE_OUT"]) / "herl2014_planar_loso.json")
    model = read_model(options["--start"])
    rides = read_rides(RIDES, model=model)
    specs = [parse_parameter_spec(t) for t in (QUICK_PARAMETERS if quick else PARAMETERS)]
    surfaces = options["--surfaces"] and options["--surfaces"].split(",")
    loso = leave_one_surface_out(
        model, rides, specs, options["--law"], int(options["--max-evaluations"]),
        surfaces=[QUICK_SURFACE] if quick else surfaces,
    )  # fmt: skip
    ratios = np.array([o["predicted_a_w_m_s2"] / o["measured_a_w_m_s2"] for o in loso])
    if not (ratios.size and np.all(np.isfinite(ratios)) and np.all(ratios > 0)):
        raise SystemExit(f"leave-one-surface-out gave unusable predictions: {ratios}")
    summary = {
        "within_sd": int(sum(o["within_sd"] for o in loso)),
        "n": len(loso),
        "geometric_mean_ratio": float(np.exp(np.mean(np.log(ratios)))),
        "rms_log_ratio": float(np.sqrt(np.mean(np.log(ratios) ** 2))),
    }
    print(json.dumps(summary))
    if out:
        with open(out, "w", encoding="utf-8") as fh:
            json.dump({"leave_one_surface_out": loso, "summary": summary}, fh, indent=1)


if __name__ == "__main__":
    main(["--quick"] if os.environ.get("WHEELVIB_EXAMPLE_OUT") else sys.argv[1:])
