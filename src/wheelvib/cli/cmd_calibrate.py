"""``wheelvib calibrate``: fit a model's physical chair parameters to measured rides."""

from __future__ import annotations

import argparse

from wheelvib.cli._common import (
    POSITIVE_S,
    Progress,
    add_verb,
    emit,
    format_table,
    load_model,
)
from wheelvib.errors import ParameterError
from wheelvib.fitting.calibration import (
    calibrate,
    calibration_cost,
    default_parameters,
    read_rides,
)
from wheelvib.fitting.parameters import parse_parameter_spec
from wheelvib.limits import CLI_LIMITS, require_cost
from wheelvib.outputs import write_calibration_outputs


def register(sub: argparse._SubParsersAction) -> None:
    p = add_verb(
        sub,
        "calibrate",
        help="calibrate the model to measured rides (RIDES.csv); writes a calibrated model",
        description="Fits physical parameters of the model (default: caster and rear tyre "
        "stiffness and caster radius, tied per axle; never a gain factor) so that the time "
        "route of `wheelvib ride` predicts the measured a_w (and VDV) of each ride, by bounded "
        "least squares with residuals in units of the riders' SD. Reports values, 95 percent "
        "intervals, identifiability, measured vs predicted per ride and leave-one-out "
        "prediction errors (docs/calibration.md).",
    )
    p.add_argument("rides", metavar="RIDES.csv", help="measured rides (docs/calibration.md)")
    p.add_argument(
        "--param",
        action="append",
        default=None,
        metavar="NAME[+NAME...]=LO:HI",
        help="parameter(s) and bounds; NAME+NAME ties parameters to one value (both casters); "
        "repeat; default: the documented chair set",
    )
    p.add_argument(
        "--contact",
        choices=("linear", "unilateral", "both", "model"),
        default="both",
        help="contact law to calibrate under: both (default: each is fitted, the smaller "
        "misfit kept), linear, unilateral, or the model file's own",
    )
    p.add_argument(
        "--route",
        choices=("time",),
        default="time",
        help="the predictions' route: time (the only one: rides over events, joints and "
        "profiles, with unilateral contact, need it)",
    )
    p.add_argument("--seed", type=int, default=1, help="random-road seed of the predictions")
    p.add_argument("--name", default=None, help="name of the calibrated model (MODEL-calibrated)")
    p.add_argument("--dt", type=POSITIVE_S, default=None, metavar="S", help="time step (0.001)")
    p.add_argument("--no-loo", action="store_true", help="skip the leave-one-out refits (faster)")
    p.add_argument(
        "--max-evaluations",
        type=int,
        default=200,
        metavar="N",
        help="function evaluations per fit (default 200)",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="processes for the independent fits (one per contact law, one per "
        "leave-one-out refit): this one and N - 1 workers; default: the machine's cores when "
        "the rides are long enough, 1: all in this process. The calibrated values do not "
        "depend on it",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        required=True,
        help="write calibrated_model.toml, calibration.json, calibration.csv, calibration.png",
    )
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    if args.max_evaluations < 1:
        raise ParameterError(f"--max-evaluations must be >= 1, got {args.max_evaluations}")
    model = load_model(args)
    rides = read_rides(args.rides, model=model)
    specs = None if not args.param else [parse_parameter_spec(s) for s in args.param]
    laws = {"both": 2}.get(args.contact, 1)
    n_params = len(default_parameters(model) if specs is None else specs)
    require_cost(
        calibration_cost(model, rides, n_params, args.dt, laws),
        CLI_LIMITS,
        what="calibrate",
        hint="use fewer or shorter rides (RIDES.csv duration_s), --contact linear or fewer --param",
    )
    res = calibrate(
        model,
        rides,
        specs,
        seed=args.seed,
        dt_s=args.dt,
        leave_one_out=not args.no_loo,
        source=str(args.rides),
        progress=Progress(args, "calibrate"),
        max_evaluations=args.max_evaluations,
        contact={"both": ("linear", "unilateral"), "model": None}.get(args.contact, args.contact),
        name=args.name,
        workers=args.workers,
    )
    data = res.to_dict()
    data["files"] = write_calibration_outputs(res, args.out, data)

    def text() -> str:
        rows = [
            [p["name"], p["initial"], p["value"], p["ci95_lower"], p["ci95_upper"]]
            for p in data["parameters"]
        ]
        loo = {x["ride_id"]: x["predicted_a_w_m_s2"] for x in data["leave_one_out"]}
        ride_rows = [
            [
                r["ride_id"],
                r["a_w_m_s2"],
                "-" if r["a_w_sd_m_s2"] is None else r["a_w_sd_m_s2"],
                r["predicted_initial_a_w_m_s2"],
                r["predicted_a_w_m_s2"],
                loo.get(r["ride_id"], "-"),
                {True: "yes", False: "no", None: "-"}[r["within_sd"]],
            ]
            for r in data["rides"]
        ]
        s = data["summary"]
        lines = [
            f"Calibration of {res.base_model} on {len(res.rides)} rides of {args.rides}",
            format_table(["parameter", "initial", "calibrated", "95% low", "95% high"], rows),
            "",
            format_table(
                [
                    "ride",
                    "measured a_w",
                    "SD",
                    "before",
                    "calibrated",
                    "leave-one-out",
                    "within 1 SD",
                ],
                ride_rows,
            ),
            f"calibrated: {s['within_sd']} of {s['with_sd']} rides within 1 SD; geometric-mean "
            f"predicted/measured {s['geometric_mean_ratio'] or float('nan'):.3g}",
        ]
        lo = data["leave_one_out_summary"]
        if lo:
            lines.append(
                f"leave-one-out: {lo['within_sd']} of {lo['with_sd']} within 1 SD; geometric-mean "
                f"ratio {lo['geometric_mean_ratio'] or float('nan'):.3g}"
            )
        lines += [f"not identified by these rides: {n}" for n in data["not_identified"]]
        lines += [f"warning: {w}" for w in data["warnings"]]
        lines += [f"note: {n}" for n in data["notes"]]
        lines.append("wrote " + ", ".join(data["files"]))
        return "\n".join(lines)

    emit(args, data, text)
    return 0
