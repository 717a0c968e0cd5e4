"""Calibration of a model to measured rides: RIDES.csv in, a calibrated model out.

A rehabilitation engineer's measurements are rides: a surface, a speed, a duration, and the
frequency-weighted r.m.s. (and perhaps the VDV) measured on one body -- usually the seat or
the frame -- as a mean over riders with its standard deviation. :func:`calibrate` fits chosen
physical parameters of a model so that its ride predictions (:func:`wheelvib.ride.ride`,
time route, the same call a user makes) match those means, by bounded least squares
(:func:`wheelvib.fitting.parameters.least_squares_fit`, log coordinates):

    r_i = sqrt(w_i) (a_w,pred,i - a_w,meas,i) / s_i           (and the same for the VDV)

with s_i the riders' standard deviation when given (so a residual of 1 is one SD: the
between-rider spread the prediction should fall within), else the measured value itself (a
relative error). The 95 % intervals, correlations and identifiability warnings are those of
the linearised fit; with as many parameters as rides the intervals are wide, and the result
says which parameters the rides do not identify. Leave-one-out: each ride is predicted by a
model refitted without it (from the full fit as start), the honest estimate of how well the
calibration predicts a surface it has not seen.

RIDES.csv (header row first; ``#`` comment lines allowed):

==================  ==================================================================
``ride_id``         a label (text)
``road``            any ``wheelvib ride --road`` specification, or ``flat``
``speed_m_s``       > 0
``duration_s``      > 0, the length of the measured record
``body``            a body of the model (e.g. ``seat``)
``a_w_m_s2``        measured weighted r.m.s. (ISO 2631-1 clause 6.1), >= 0
``a_w_sd_m_s2``     optional, its standard deviation (> 0)
``vdv_m_s1_75``     optional, measured VDV (clause 6.3.2)
``vdv_sd_m_s1_75``  optional, its standard deviation
``weight``          optional, >= 0 (default 1)
``sample_rate_hz``  optional, the rate the measurement was logged at: the prediction is
                    then evaluated as that logger records it
                    (:func:`wheelvib.comfort.band_limited.record_as_logged`, then the
                    band-limited evaluation of issue 16), like for like
==================  ==================================================================

Errors name the file, row (line), column and value. Predictions use the ride's own weighting
(Wk, the vertical seat weighting) and a fixed random-road seed, so a calibration is
reproducible.
"""

from __future__ import annotations

import concurrent.futures
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import IO, Any

import numpy as np

from wheelvib.comfort.band_limited import record_as_logged, weight_for_evaluation
from wheelvib.comfort.verdict import BodyVerdict
from wheelvib.errors import InputDataError, ParameterError
from wheelvib.excitation.road_spec import RoadSpec, implausible, parse_road
from wheelvib.fitting.parameters import (
    LeastSquaresFit,
    ParameterSpec,
    check_parameters,
    expand_values,
    least_squares_fit,
    make_spec,
    model_with_provenance,
)
from wheelvib.io import rides as _rides
from wheelvib.limits import Cost, plain, require_number
from wheelvib.model.topology import Model, Unevenness
from wheelvib.processes import run_tasks, watched_process_pool, worker_count
from wheelvib.ride import DEFAULT_DT_S, RidePlan, plan_ride

# RIDES.csv's columns, row limit and plausible bounds live with its reader (wheelvib.io.rides)
REQUIRED_COLUMNS, OPTIONAL_COLUMNS, MAX_RIDES = (
    _rides.REQUIRED_COLUMNS,
    _rides.OPTIONAL_COLUMNS,
    _rides.MAX_RIDES,
)
#: Largest recorded duration of one ride [s] (a calibration simulates it many times).
MAX_RIDE_DURATION_S = 600.0
#: Relative finite-difference step of the Jacobian (the predictions are simulations: round-off
#: of about 1e-12 relative, so a 1e-4 step gives derivatives to about 1e-8).
DIFF_STEP = 1e-4


@dataclass(frozen=True)
class MeasuredRide:
    """One row of RIDES.csv (module docstring).

    Attributes
    ----------
    ride_id : str
    road : RoadSpec
    speed_m_s, duration_s : float
    body : str
    a_w_m_s2 : float
    a_w_sd_m_s2, vdv_m_s1_75, vdv_sd_m_s1_75 : float or None
    weight : float
    sample_rate_hz : float or None
        The logger's rate (predictions evaluated as that logger records).
    line : int
        Line of the file (for messages).
    """

    ride_id: str
    road: RoadSpec
    speed_m_s: float
    duration_s: float
    body: str
    a_w_m_s2: float
    a_w_sd_m_s2: float | None = None
    vdv_m_s1_75: float | None = None
    vdv_sd_m_s1_75: float | None = None
    weight: float = 1.0
    sample_rate_hz: float | None = None
    line: int = 0

    def to_dict(self) -> dict[str, Any]:
        return {
            "ride_id": self.ride_id,
            "road": self.road.text,
            "speed_m_s": self.speed_m_s,
            "duration_s": self.duration_s,
            "body": self.body,
            "a_w_m_s2": self.a_w_m_s2,
            "a_w_sd_m_s2": self.a_w_sd_m_s2,
            "vdv_m_s1_75": self.vdv_m_s1_75,
            "vdv_sd_m_s1_75": self.vdv_sd_m_s1_75,
            "weight": self.weight,
            "sample_rate_hz": self.sample_rate_hz,
        }


_RIDE_BOUNDS = _rides.RIDE_BOUNDS


def _number(src: str, line: int, col: str, cell: str, *, positive: bool, optional: bool):
    return _rides.ride_number(src, line, col, cell, positive=positive, optional=optional)


def read_rides(
    source: str | os.PathLike[str] | IO[str] | IO[bytes],
    *,
    name: str | None = None,
    model: Model | None = None,
) -> tuple[MeasuredRide, ...]:
    """Read and check RIDES.csv (a path or an in-memory buffer): the table by
    :func:`wheelvib.io.read_rides_table`, then each row's road and body.

    With ``model``, every ``body`` must be one of its bodies. A (ride_id, body) pair may
    appear once.

    Raises
    ------
    InputDataError
        Naming the file, line, column and value of the first problem.
    """
    table = _rides.read_rides_table(source, name=name)
    src = table.source
    out: list[MeasuredRide] = []
    seen: dict[tuple[str, str], int] = {}
    for line, c in table.rows:
        ride_id = c["ride_id"].strip()
        if not ride_id:
            raise InputDataError(f"{src}: line {line}, column 'ride_id': blank cell")
        try:
            road = parse_road(c["road"].strip())
            why = implausible(road)
            if why:
                raise ParameterError(why)
        except ParameterError as exc:
            raise InputDataError(f"{src}: line {line}, column 'road': {exc}") from None
        body = c["body"].strip()
        if model is not None and body not in model.body_names:
            raise InputDataError(
                f"{src}: line {line}, column 'body': {body[:30]!r} is not a body of model "
                f"{model.name} ({', '.join(model.body_names)})"
            )
        key = (ride_id, body)
        if key in seen:
            raise InputDataError(
                f"{src}: line {line}: ride {ride_id!r} on body {body!r} already given on line "
                f"{seen[key]}"
            )
        seen[key] = line

        def num(col, positive=False, optional=False, c=c, line=line):
            return _number(src, line, col, c.get(col, ""), positive=positive, optional=optional)

        duration = num("duration_s", positive=True)
        if duration > MAX_RIDE_DURATION_S:
            raise InputDataError(
                f"{src}: line {line}, column 'duration_s': {duration:g} s is longer than the "
                f"{MAX_RIDE_DURATION_S:g} s a calibration simulates per ride"
            )
        vdv = num("vdv_m_s1_75", optional=True)
        vdv_sd = num("vdv_sd_m_s1_75", positive=True, optional=True)
        if vdv_sd is not None and vdv is None:
            raise InputDataError(
                f"{src}: line {line}, column 'vdv_sd_m_s1_75': a VDV SD without a VDV"
            )
        w = num("weight", optional=True)
        rate = num("sample_rate_hz", positive=True, optional=True)
        out.append(
            MeasuredRide(
                ride_id=ride_id,
                road=road,
                speed_m_s=num("speed_m_s", positive=True),
                duration_s=duration,
                body=body,
                a_w_m_s2=num("a_w_m_s2"),
                a_w_sd_m_s2=num("a_w_sd_m_s2", positive=True, optional=True),
                vdv_m_s1_75=vdv,
                vdv_sd_m_s1_75=vdv_sd,
                weight=1.0 if w is None else w,
                sample_rate_hz=rate,
                line=line,
            )
        )
    if not any(r.weight > 0 for r in out):
        raise InputDataError(f"{src}: every ride has weight 0: nothing to calibrate on")
    return tuple(out)


def calibration_cost(
    model: Model,
    rides: Sequence[MeasuredRide],
    n_parameters: int,
    dt_s: float | None = None,
    n_laws: int = 1,
) -> Cost:
    """The work of one Jacobian of a calibration, before anything runs: every ride
    simulated once per parameter plus once (forward differences), under each contact law,
    ``n_steps x bodies^2`` each (:func:`wheelvib.limits.time_route_cost`). A calibration
    takes several Jacobians (and one fit per ride left out); this is the least it costs,
    which is what a refusal needs."""
    dt = 1e-3 if dt_s is None else float(dt_s)
    n = len(model.bodies)
    steps = sum(int(r.duration_s / dt) + 1 for r in rides)
    runs = (1 + max(0, int(n_parameters))) * max(1, int(n_laws))
    return Cost(
        step_work=float(steps) * n * n * runs,
        streamed_body_steps=float(steps) * n * runs,
        description=(
            f"{len(rides)} rides, {plain(steps)} time steps in all, x {runs} simulations per "
            f"Jacobian ({n_parameters} parameters, {n_laws} contact law(s))"
        ),
    )


# --------------------------------------------------------------------------- predictions
@dataclass(frozen=True)
class RidePrediction:
    """A model's prediction of one measured ride (time route, summary only)."""

    ride_id: str
    body: str
    a_w_m_s2: float
    vdv_m_s1_75: float

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


def ride_plans(
    model: Model,
    rides: Sequence[MeasuredRide],
    *,
    seed: int = 1,
    dt_s: float | None = None,
) -> tuple[RidePlan, ...]:
    """The prepared ride (:class:`wheelvib.ride.RidePlan`) of each measured ride, as
    ``wheelvib ride`` would run it (time route, fixed seed), judging only the measured body;
    streamed unless the ride was logged at a given rate (its record is then needed)."""
    return tuple(
        plan_ride(
            model,
            r.road,
            r.speed_m_s,
            r.duration_s,
            seed=seed,
            route="time",
            dt_s=dt_s,
            summary_only=r.sample_rate_hz is None,
            bodies=[r.body],
        )
        for r in rides
    )


def plans_with(plans: Sequence[RidePlan], values: Mapping[str, float]) -> list[RidePlan]:
    """Each plan's :meth:`~wheelvib.ride.RidePlan.with_parameters` of ``values``, the same
    plans: plans of one model (:func:`ride_plans`) share one trial model, made once and so
    prepared once (:func:`wheelvib.analysis.prepared.prepare_model`), not once per ride."""
    plans = list(plans)
    if plans and all(p.model is plans[0].model for p in plans):
        trial, prepared = plans[0].model.with_parameters(values), {}
        return [p.with_model(trial, prepared) for p in plans]
    return [p.with_parameters(values) for p in plans]


def predict_planned(
    plans: Sequence[RidePlan], rides: Sequence[MeasuredRide], check: bool = True
) -> tuple[RidePrediction, ...]:
    """:func:`predict_rides` of prepared plans (:func:`ride_plans`, or their
    :meth:`~wheelvib.ride.RidePlan.with_parameters`); ``check=False`` skips the time-step
    check of the logged rides' records (:meth:`~wheelvib.ride.RidePlan.response`)."""
    out = []
    for plan, r in zip(plans, rides, strict=True):
        if r.sample_rate_hz is None:
            v = plan.run().bodies[r.body]
            out.append(RidePrediction(r.ride_id, r.body, v.a_w_m_s2, v.vdv_m_s1_75))
            continue
        response = plan.response(check=check)
        acc = response.acceleration_m_s2[:, response.body(r.body)]
        rec, rate = record_as_logged(acc, 1.0 / plan.dt_s, r.sample_rate_hz)
        a_w, vdv = logged_a_w_vdv(rec, rate, plan.options.weighting)
        out.append(RidePrediction(r.ride_id, r.body, a_w, vdv))
    return tuple(out)


def logged_a_w_vdv(record: np.ndarray, rate_hz: float, weighting: str) -> tuple[float, float]:
    """a_w and VDV of a logged record evaluated band-limited (issue 16), as
    ``BodyVerdict.from_record(record, rate_hz, weighting, band_limited=True)`` gives them,
    bit for bit (the same weighting chain, :func:`~wheelvib.comfort.band_limited.
    weight_for_evaluation`, and the same sums: ISO 2631-1 clause 6.1 eq. 1 and clause 6.3.2
    eq. 3), without what a calibration does not read: the band-limit assessment
    (:meth:`~wheelvib.comfort.verdict.BodyVerdict.mark_band_limited`, a spectral fit of the
    record's tail, about a fifth of an evaluation), the MTVV's running r.m.s., the comfort
    and health verdicts (tests/fitting/test_calibration.py compares the two)."""
    rw, _ = weight_for_evaluation(record, rate_hz, weighting, True, None)
    a = np.asarray(rw.weighted, float)
    if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)):
        # the verdict's own checks and messages
        v = BodyVerdict.from_record(record, rate_hz, weighting, band_limited=True)
        return v.a_w_m_s2, v.vdv_m_s1_75
    fs = float(rw.sample_rate_hz)
    return float(np.sqrt(np.mean(a**2))), float((np.sum(a**4) / fs) ** 0.25)


def predict_rides(
    model: Model,
    rides: Sequence[MeasuredRide],
    *,
    seed: int = 1,
    dt_s: float | None = None,
) -> tuple[RidePrediction, ...]:
    """Each ride as ``wheelvib ride`` predicts it (time route, fixed seed); with the ride's
    ``sample_rate_hz``, the predicted record of the body as that logger records it, evaluated
    band-limited (issue 16), as the measurement was."""
    return predict_planned(ride_plans(model, rides, seed=seed, dt_s=dt_s), rides)


def ride_residuals(
    rides: Sequence[MeasuredRide], predictions: Sequence[RidePrediction]
) -> np.ndarray:
    """Residuals of the module docstring: a_w for every ride, then VDV where measured."""
    r = []
    for m, p in zip(rides, predictions, strict=True):
        sw = math.sqrt(m.weight)
        s = m.a_w_sd_m_s2 if m.a_w_sd_m_s2 is not None else max(m.a_w_m_s2, 1e-12)
        r.append(sw * (p.a_w_m_s2 - m.a_w_m_s2) / s)
    for m, p in zip(rides, predictions, strict=True):
        if m.vdv_m_s1_75 is None:
            continue
        sw = math.sqrt(m.weight)
        s = m.vdv_sd_m_s1_75 if m.vdv_sd_m_s1_75 is not None else max(m.vdv_m_s1_75, 1e-12)
        r.append(sw * (p.vdv_m_s1_75 - m.vdv_m_s1_75) / s)
    return np.asarray(r, float)


# --------------------------------------------------------------------------- parameters
#: Bounds of the default calibration parameters (SI), with where they come from.
DEFAULT_BOUNDS: dict[str, tuple[float, float, str]] = {
    "front_tyre_stiffness": (
        1.0e4,
        1.0e6,
        "caster tyre radial stiffness, soft pneumatic to hard polyurethane casters",
    ),
    "rear_tyre_stiffness": (
        3.0e3,
        1.0e6,
        "rear tyre radial stiffness, from the seed paper's 3 kN/m up to solid tyres",
    ),
    "caster_radius": (0.038, 0.102, "caster radius, 3 in to 8 in casters"),
    "unevenness": (
        1.0e-8,
        1.0e-3,
        "residual unevenness Gd(n0) of every surface, from well below ISO 8608 class A "
        "(1.6e-5 m^3) to class D",
    ),
}
#: Start value of the unevenness level when the model has none [m^3].
UNEVENNESS_START_M3 = 1.0e-6
#: Contact laws :func:`calibrate` chooses between by default.
CONTACT_CHOICES = ("linear", "unilateral")


def ground_links(model: Model, axle: str) -> tuple[str, ...]:
    """Names of the links between a body and a wheel input of ``axle`` ('front', 'rear')."""
    inputs = {w.name for w in model.inputs if w.axle == axle}
    return tuple(ln.name for ln in model.links if ln.a in inputs or ln.b in inputs)


def default_parameters(model: Model) -> list[ParameterSpec]:
    """The physical chair parameters that real rides identify, tied per axle (both casters
    one value): caster and rear tyre stiffness, caster radius, and the level of the
    residual unevenness every surface carries (:class:`~wheelvib.model.topology.Unevenness`,
    added by :func:`calibrate` when the model has none). Bounds: :data:`DEFAULT_BOUNDS`.

    Parameters the model cannot carry (no front or rear inputs, no caster radius) are left
    out; no gain factor is ever fitted.
    """
    specs = []
    for axle, key in (("front", "front_tyre_stiffness"), ("rear", "rear_tyre_stiffness")):
        links = ground_links(model, axle)
        if links:
            lo, hi, _ = DEFAULT_BOUNDS[key]
            specs.append(make_spec("+".join(f"{ln}.stiffness_n_per_m" for ln in links), lo, hi))
    casters = [w.name for w in model.inputs if w.axle == "front" and w.wheel_radius_m]
    if casters:
        lo, hi, _ = DEFAULT_BOUNDS["caster_radius"]
        specs.append(make_spec("+".join(f"{c}.wheel_radius_m" for c in casters), lo, hi))
    lo, hi, _ = DEFAULT_BOUNDS["unevenness"]
    specs.append(make_spec("unevenness.gd_n0_m3", lo, hi))
    if not specs:
        raise ParameterError(
            f"model {model.name} has no wheel inputs with an axle (front/rear): give the "
            "parameters to calibrate with --param NAME=LO:HI"
        )
    return specs


# --------------------------------------------------------------------------- calibration
@dataclass(frozen=True)
class LeaveOneOut:
    """Prediction of a ride by the model refitted without it."""

    ride_id: str
    body: str
    measured_a_w_m_s2: float
    measured_sd_m_s2: float | None
    predicted_a_w_m_s2: float
    values: dict[str, float]

    @property
    def ratio(self) -> float:
        return self.predicted_a_w_m_s2 / self.measured_a_w_m_s2

    @property
    def within_sd(self) -> bool | None:
        if self.measured_sd_m_s2 is None:
            return None
        return abs(self.predicted_a_w_m_s2 - self.measured_a_w_m_s2) <= self.measured_sd_m_s2

    def to_dict(self) -> dict[str, Any]:
        return {
            "ride_id": self.ride_id,
            "body": self.body,
            "measured_a_w_m_s2": self.measured_a_w_m_s2,
            "measured_sd_m_s2": self.measured_sd_m_s2,
            "predicted_a_w_m_s2": self.predicted_a_w_m_s2,
            "ratio": self.ratio,
            "within_sd": self.within_sd,
            "parameters": dict(self.values),
        }


def _summary(rides, preds) -> dict[str, Any]:
    ratios = [
        p.a_w_m_s2 / m.a_w_m_s2
        for m, p in zip(rides, preds, strict=True)
        if m.a_w_m_s2 > 0 and p.a_w_m_s2 > 0
    ]
    inside = [
        abs(p.a_w_m_s2 - m.a_w_m_s2) <= m.a_w_sd_m_s2
        for m, p in zip(rides, preds, strict=True)
        if m.a_w_sd_m_s2 is not None
    ]
    return {
        "geometric_mean_ratio": float(np.exp(np.mean(np.log(ratios)))) if ratios else None,
        "zero_predictions": sum(p.a_w_m_s2 == 0 for p in preds),
        "within_sd": int(sum(inside)),
        "with_sd": len(inside),
    }


@dataclass(frozen=True)
class CalibrationResult:
    """Outcome of :func:`calibrate`.

    Attributes
    ----------
    model : Model
        The calibrated model (provenance in each changed record's ``source``).
    base_model : str
        Name of the model calibrated.
    rides : tuple of MeasuredRide
    fit : LeastSquaresFit
        Values, 95 % intervals, correlations, warnings.
    initial, predicted : tuple of RidePrediction
        Predictions before and after calibration.
    leave_one_out : tuple of LeaveOneOut
        Empty when skipped.
    not_identified : tuple of str
        Parameters the rides do not determine (interval spans more than a factor
        :data:`IDENTIFIED_RATIO`, or the Jacobian is rank-deficient along them).
    source : str
        The RIDES file.
    seed : int
    """

    model: Model
    base_model: str
    rides: tuple[MeasuredRide, ...]
    fit: LeastSquaresFit
    initial: tuple[RidePrediction, ...]
    predicted: tuple[RidePrediction, ...]
    leave_one_out: tuple[LeaveOneOut, ...]
    not_identified: tuple[str, ...]
    source: str
    seed: int
    notes: tuple[str, ...] = field(default_factory=tuple)

    def to_dict(self) -> dict[str, Any]:
        rides = []
        for m, p0, p in zip(self.rides, self.initial, self.predicted, strict=True):
            rides.append(
                {
                    **m.to_dict(),
                    "predicted_initial_a_w_m_s2": p0.a_w_m_s2,
                    "predicted_a_w_m_s2": p.a_w_m_s2,
                    "predicted_vdv_m_s1_75": p.vdv_m_s1_75,
                    "ratio": p.a_w_m_s2 / m.a_w_m_s2 if m.a_w_m_s2 else None,
                    "within_sd": (
                        abs(p.a_w_m_s2 - m.a_w_m_s2) <= m.a_w_sd_m_s2
                        if m.a_w_sd_m_s2 is not None
                        else None
                    ),
                }
            )
        loo = [x.to_dict() for x in self.leave_one_out]
        loo_summary = None
        if self.leave_one_out:
            ratios = [x.ratio for x in self.leave_one_out if x.ratio > 0]
            inside = [x.within_sd for x in self.leave_one_out if x.within_sd is not None]
            loo_summary = {
                "geometric_mean_ratio": float(np.exp(np.mean(np.log(ratios)))) if ratios else None,
                "rms_log_ratio": float(np.sqrt(np.mean(np.log(ratios) ** 2))) if ratios else None,
                "within_sd": int(sum(inside)),
                "with_sd": len(inside),
            }
        return {
            "model": self.model.name,
            "base_model": self.base_model,
            "rides_file": self.source,
            "seed": self.seed,
            "parameters": self.fit.parameters_dict(),
            "correlation": self.fit.correlation,
            "warnings": list(self.fit.warnings),
            "not_identified": list(self.not_identified),
            "success": self.fit.success,
            "message": self.fit.message,
            "n_function_evaluations": self.fit.n_function_evaluations,
            "residuals": self.fit.residuals,
            "rides": rides,
            "initial_summary": _summary(self.rides, self.initial),
            "summary": _summary(self.rides, self.predicted),
            "leave_one_out": loo,
            "leave_one_out_summary": loo_summary,
            "notes": list(self.notes),
        }


#: A parameter whose 95 % interval spans more than this factor (upper / lower) is reported
#: as not identified by the rides.
IDENTIFIED_RATIO = 10.0


def _not_identified(fit: LeastSquaresFit, specs: Sequence[ParameterSpec]) -> tuple[str, ...]:
    out = []
    rank_deficient = any("rank-deficient" in w for w in fit.warnings)
    for i, s in enumerate(specs):
        lo, hi = fit.ci_lower[i], fit.ci_upper[i]
        wide = (not np.isfinite(lo) or not np.isfinite(hi) or lo <= 0) or (
            hi / lo > IDENTIFIED_RATIO if s.log else False
        )
        if wide or rank_deficient:
            out.append(s.name)
    return tuple(out)


def _fit_on(
    model: Model,
    rides: Sequence[MeasuredRide],
    specs: Sequence[ParameterSpec],
    start: Sequence[float],
    seed: int,
    dt_s: float | None,
    max_evaluations: int,
    plans: Sequence[RidePlan] | None = None,
    warm: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> LeastSquaresFit:
    """The least-squares fit of ``specs`` to ``rides`` (module docstring); every evaluation
    re-runs the rides' prepared plans with the trial values (``plans``: those of ``model``
    for ``rides``, default built here; ``warm``: as :func:`~wheelvib.fitting.parameters.
    least_squares_fit`'s)."""
    plans = ride_plans(model, rides, seed=seed, dt_s=dt_s) if plans is None else tuple(plans)

    def residuals(values):
        # the trial models' records are not checked again for the time step: the scheme
        # (average acceleration) is unconditionally stable, and a fit keeps no accuracy
        # notes; the initial and calibrated predictions are checked (predict_rides)
        values = expand_values(values)
        trial = plans_with(plans, values)
        return ride_residuals(rides, predict_planned(trial, rides, check=False))

    return least_squares_fit(residuals, specs, start, max_nfev=max_evaluations, tolerance=1e-8,
                             diff_step=DIFF_STEP, warm=warm)  # fmt: skip


def residual_rows(rides: Sequence[MeasuredRide], keep: Sequence[int]) -> np.ndarray:
    """Indices, in :func:`ride_residuals` of ``rides``, of the residuals of the rides
    ``keep`` (in order): the residuals of those rides alone."""
    vdv_row = {}
    for j, r in enumerate(rides):
        if r.vdv_m_s1_75 is not None:
            vdv_row[j] = len(rides) + len(vdv_row)
    kept = list(keep)
    return np.array(kept + [vdv_row[j] for j in kept if j in vdv_row], dtype=np.int64)


def _refit_without(
    model: Model,
    rides: Sequence[MeasuredRide],
    i: int,
    specs: Sequence[ParameterSpec],
    start: Sequence[float],
    seed: int,
    dt_s: float | None,
    max_evaluations: int,
    warm: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> LeaveOneOut:
    """Ride ``i`` predicted by the model refitted without it (one leave-one-out task),
    started at the full fit's optimum; ``warm`` = (its internal coordinates, residuals,
    Jacobian) of all the rides, whose rows of the other rides the refit starts with."""
    r = rides[i]
    rest = tuple(rides[:i]) + tuple(rides[i + 1 :])
    if warm is not None:
        rows = residual_rows(rides, [j for j in range(len(rides)) if j != i])
        warm = (warm[0], np.asarray(warm[1])[rows], np.asarray(warm[2])[rows])
    f_i = _fit_on(model, rest, specs, start, seed, dt_s, max_evaluations, warm=warm)
    m_i = model.with_parameters(expand_values(f_i.value_map()))
    (p_i,) = predict_rides(m_i, [r], seed=seed, dt_s=dt_s)
    return LeaveOneOut(r.ride_id, r.body, r.a_w_m_s2, r.a_w_sd_m_s2, p_i.a_w_m_s2, f_i.value_map())


def _leave_one_out(
    model: Model,
    rides: Sequence[MeasuredRide],
    specs: Sequence[ParameterSpec],
    fit: LeastSquaresFit,
    seed: int,
    dt_s: float | None,
    max_evaluations: int,
    progress: Callable[[int, int], None] | None,
    workers: int | concurrent.futures.Executor = 1,
) -> tuple[LeaveOneOut, ...]:
    """Each ride predicted by the model refitted without it, warm-started at ``fit``'s
    optimum: its values, and its residuals and Jacobian there (the other rides' rows), so a
    refit's first Jacobian is not computed again. The refits are independent, so with
    ``workers`` > 1 they run in worker processes."""
    start = tuple(float(v) for v in fit.values)
    warm = None
    if fit.internal is not None and fit.jacobian is not None:
        warm = (fit.internal, fit.residuals, fit.jacobian)
    order = refit_order(rides, fit)
    tasks = [(model, tuple(rides), i, specs, start, seed, dt_s, max_evaluations, warm)
             for i in order]  # fmt: skip
    done = run_tasks(_refit_without, tasks, workers, preload=_PRELOAD, progress=progress,
                     caller=_is_own_pool(workers))  # fmt: skip
    out: list[LeaveOneOut | None] = [None] * len(rides)
    for i, res in zip(order, done, strict=True):
        out[i] = res
    return tuple(out)  # type: ignore[arg-type]


def refit_order(rides: Sequence[MeasuredRide], fit: LeastSquaresFit) -> list[int]:
    """The leave-one-out refits, longest expected first (issue 24: the longest refit last
    left a worker idle for seconds; the results are the same in any order). The refit
    without ride i is expected to take the longer, the farther its optimum lies from the
    full fit's: the Gauss-Newton step from the full optimum on the other rides' rows of
    the full fit's residuals and Jacobian, whose length orders the refits (on the HERL
    rides it picks the two longest of five, 7.9 and 5.3 s of 21.7). Without a Jacobian:
    the rides' order."""
    n = len(rides)
    if fit.jacobian is None or fit.residuals is None:
        return list(range(n))
    J, r = np.asarray(fit.jacobian, float), np.asarray(fit.residuals, float)
    size = []
    for i in range(n):
        rows = residual_rows(rides, [j for j in range(n) if j != i])
        try:
            step = np.linalg.lstsq(J[rows], -r[rows], rcond=None)[0]
            size.append(float(np.linalg.norm(step)) if np.all(np.isfinite(step)) else 0.0)
        except (np.linalg.LinAlgError, ValueError):
            size.append(0.0)
    return sorted(range(n), key=lambda i: -size[i])  # stable: ties in the rides' order


def _is_own_pool(workers) -> bool:
    """Whether ``workers`` is the pool :func:`calibrate` started (N - 1 workers, the
    caller working beside them: :func:`wheelvib.processes.run_tasks`' ``caller``)."""
    return bool(getattr(workers, "_wheelvib_calibration_pool", False))


#: Modules a calibration worker imports once (wheelvib.processes.watched_process_pool).
_PRELOAD = ("wheelvib.fitting.calibration",)
#: A calibration runs in worker processes (``workers=None``) when its rides hold at least
#: this many time steps in all: each fit evaluates them about a hundred times (seconds of
#: work), against about a second to start a worker.
PARALLEL_MIN_STEPS = 20_000


def calibration_workers(
    rides: Sequence[MeasuredRide], workers: int | None, dt_s: float | None = None
) -> int:
    """Worker processes of a calibration: ``workers`` (>= 1), or, for None, the machine's
    cores when the rides are long enough to be worth it (:data:`PARALLEL_MIN_STEPS`)."""
    if workers is not None:
        return int(require_number(workers, "workers (--workers)", integer=True, ge=1))
    steps = sum(r.duration_s / (dt_s or DEFAULT_DT_S) for r in rides)
    return worker_count(None, 8) if steps >= PARALLEL_MIN_STEPS else 1


def _calibrate_under(
    model: Model,
    law: str,
    rides: Sequence[MeasuredRide],
    specs: Sequence[ParameterSpec],
    seed: int,
    dt_s: float | None,
    source: str,
    max_evaluations: int,
    name: str | None,
) -> CalibrationResult:
    """The calibration under one contact law (one task of the choice between laws)."""
    return calibrate(
        model.with_contact(law, source="chosen by wheelvib calibrate"),
        rides,
        specs,
        seed=seed,
        dt_s=dt_s,
        leave_one_out=False,
        source=source,
        max_evaluations=max_evaluations,
        contact=None,
        name=name,
        workers=1,
    )


def calibrate(
    model: Model,
    rides: Sequence[MeasuredRide],
    parameters: Sequence[ParameterSpec] | None = None,
    *,
    seed: int = 1,
    dt_s: float | None = None,
    leave_one_out: bool = True,
    source: str = "",
    progress: Callable[[int, int], None] | None = None,
    max_evaluations: int = 200,
    contact: str | Sequence[str] | None = CONTACT_CHOICES,
    name: str | None = None,
    workers: int | None | concurrent.futures.Executor = 1,
) -> CalibrationResult:
    """Fit ``parameters`` of ``model`` to measured ``rides`` (module docstring).

    Parameters
    ----------
    model : Model
    rides : sequence of MeasuredRide
        From :func:`read_rides`.
    parameters : sequence of ParameterSpec, optional
        Default :func:`default_parameters`.
    seed : int
        Random-road seed of every prediction.
    dt_s : float, optional
        Time step of the predictions (default the ride's 1 ms).
    leave_one_out : bool
        Refit without each ride in turn and predict it.
    source : str
        Label of the rides (the file), for provenance.
    progress : callable, optional
        ``progress(done, total)`` over the leave-one-out refits.
    max_evaluations : int
        Function evaluations per fit.
    contact : str, sequence of str or None
        Contact law(s) to calibrate under (``"linear"``, ``"unilateral"``); with several,
        each is fitted and the one with the smaller misfit is kept (both reported in
        ``notes``); None: the model's own law.
    name : str, optional
        Name of the calibrated model (default ``<model>-calibrated``).
    workers : int, None or Executor
        Worker processes for the independent fits (one per contact law, one per
        leave-one-out refit), started once for all of them: N processes in all, this one
        (taking tasks in a thread as a worker does) and N - 1 workers; 1: all in this
        process; None: the machine's cores when the rides are long enough
        (:func:`calibration_workers`); or a running process pool to use (this process then
        waits). The values do not depend on it.
    """
    if not isinstance(workers, concurrent.futures.Executor):
        n = calibration_workers(tuple(rides), workers, dt_s)
        several = (contact is not None and not isinstance(contact, str)) or leave_one_out
        if n > 1 and several:
            # n - 1 workers and this process (run_tasks' caller): this process starts
            # computing at once, while the workers' fork server imports the package
            with watched_process_pool(n - 1, preload=_PRELOAD) as pool:
                pool._wheelvib_calibration_pool = True  # type: ignore[attr-defined]
                return calibrate(model, rides, parameters, seed=seed, dt_s=dt_s,
                                 leave_one_out=leave_one_out, source=source,
                                 progress=progress, max_evaluations=max_evaluations,
                                 contact=contact, name=name, workers=pool)  # fmt: skip
        workers = 1
    rides = tuple(rides)
    if not rides:
        raise ParameterError("no rides to calibrate on")
    for r in rides:
        model.body_index(r.body)
    specs = list(default_parameters(model) if parameters is None else parameters)
    if model.unevenness is None and any(
        t.startswith("unevenness.") for sp in specs for t in sp.targets
    ):
        model = model.with_unevenness(
            Unevenness(UNEVENNESS_START_M3, source="start value of wheelvib calibrate")
        )
    laws: list[str | None]
    if contact is None or isinstance(contact, str):
        laws = [contact]
    else:
        laws = list(dict.fromkeys(contact))
    for law in laws:
        if law is not None and law not in CONTACT_CHOICES:
            raise ParameterError(f"contact law {law!r}: use one of {', '.join(CONTACT_CHOICES)}")
    n_workers = workers
    if len(laws) > 1:
        tasks = [(model, law, rides, specs, seed, dt_s, source, max_evaluations, name)
                 for law in laws]  # fmt: skip
        results = run_tasks(_calibrate_under, tasks, n_workers, preload=_PRELOAD,
                            caller=_is_own_pool(n_workers))  # fmt: skip
        costs = [float(np.sum(r.fit.residuals**2)) for r in results]
        i_best = int(np.argmin(costs))
        chosen = results[i_best]
        text = "; ".join(
            f"{law}: sum of squared residuals {c:.4g}" for law, c in zip(laws, costs, strict=True)
        )
        loo = ()
        if leave_one_out and len(rides) > 1:
            base = model.with_contact(laws[i_best], source="chosen by wheelvib calibrate")
            loo = _leave_one_out(
                base, rides, specs, chosen.fit, seed, dt_s, max_evaluations, progress, n_workers
            )
        law_source = (
            f"chosen by wheelvib calibrate on {source or 'measured rides'}: the smaller "
            f"misfit ({text})"
        )
        return replace(
            chosen,
            model=chosen.model.with_contact(laws[i_best], source=law_source),
            leave_one_out=loo,
            notes=(
                *chosen.notes,
                f"contact law chosen by misfit ({text}): {laws[i_best]}",
            ),
        )
    if laws[0] is not None:
        model = model.with_contact(laws[0], source=f"{laws[0]} (wheelvib calibrate)")
    if not specs:
        raise ParameterError("no parameters to calibrate")
    check_parameters(model, specs)
    n_res = len(rides) + sum(r.vdv_m_s1_75 is not None for r in rides)
    notes = []
    if n_res < len(specs):
        notes.append(
            f"{n_res} measured values for {len(specs)} parameters: the calibration cannot "
            "determine them all (see not_identified)"
        )
    start = [model.get_parameter(s.targets[0]) for s in specs]
    # one set of plans for the initial predictions, the fit and the calibrated predictions
    # (the same numbers as fresh plans: a plan's inputs are those of its model; its road
    # inputs are then built once and shared where the wheels and unevenness are unchanged)
    plans = ride_plans(model, rides, seed=seed, dt_s=dt_s)
    initial = predict_planned(plans, rides)
    fit = _fit_on(model, rides, specs, start, seed, dt_s, max_evaluations, plans=plans)
    values = fit.value_map()
    predicted = predict_planned(plans_with(plans, expand_values(values)), rides)
    loo: tuple[LeaveOneOut, ...] = ()
    if leave_one_out and len(rides) > 1:
        loo = _leave_one_out(
            model, rides, specs, fit, seed, dt_s, max_evaluations, progress, n_workers
        )
    what = source or "measured rides"
    calibrated = model_with_provenance(
        model,
        values,
        f"calibrated on {what} by wheelvib calibrate",
        name=name or f"{model.name}-calibrated",
        description=f"{model.name} with {', '.join(s.name for s in specs)} calibrated on "
        f"{what} ({len(rides)} rides) by wheelvib calibrate; other values as in {model.name}",
        details={
            s.name: f" (95 % CI {fit.ci_lower[i]:.4g} to {fit.ci_upper[i]:.4g})"
            for i, s in enumerate(specs)
        },
    )
    law = sorted({calibrated.contact.law_of(p) for p in calibrated.input_names})
    calibrated = replace(
        calibrated,
        calibration=f"{len(rides)} measured rides of {what} (wheelvib calibrate, "
        f"{'/'.join(law)} tyre contact)",
    )
    return CalibrationResult(
        model=calibrated,
        base_model=model.name,
        rides=rides,
        fit=fit,
        initial=initial,
        predicted=predicted,
        leave_one_out=loo,
        not_identified=_not_identified(fit, specs),
        source=what,
        seed=int(seed),
        notes=tuple(notes),
    )


__all__ = [
    "CalibrationResult",
    "LeaveOneOut",
    "MeasuredRide",
    "RidePrediction",
    "calibrate",
    "default_parameters",
    "predict_rides",
    "read_rides",
    "ride_residuals",
]
