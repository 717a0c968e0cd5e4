"""Comfort optimisation of cushion and seat/frame suspension parameters (spectral route).

Spectral route: the one of :mod:`wheelvib.analysis.random_response` (the ride's), with its
inputs :class:`~wheelvib.analysis.random_response.RideSpec` (an ISO 8608 road at a speed) or
a fixed :class:`~wheelvib.analysis.random_response.SpectralInput` (e.g.
:func:`~wheelvib.analysis.random_response.white_noise_acceleration_input`), body PSDs
:func:`~wheelvib.analysis.random_response.acceleration_psd` and r.m.s. values by
:func:`wheelvib.comfort.metrics.rms_from_psd`.

Outputs (names used by ``optimize`` and ``sweep``), for a body name B:

* ``B_a_w``: frequency-weighted r.m.s. acceleration [m/s^2], a_w = sqrt(int |W(f)|^2 S_a df),
  weighting Wk (ISO 2631-1:1997, Table 3, vertical) from :mod:`wheelvib.comfort.weighting`;
* ``B_rms_acceleration``: unweighted r.m.s. acceleration [m/s^2];
* ``B_peak_transmissibility``, ``B_peak_frequency_hz``: harmonic, seed paper eqs. (71)-(72);
* ``static_deflection_m``: cushion compression under the occupant's weight (gravity);
* ``cushion_relative_displacement_3sigma_m``: 3 x r.m.s. relative displacement across the
  cushion link (bottoming-out check against the cushion thickness).

Optimisation: ``scipy.optimize.differential_evolution`` (global, seeded, constraints as
``NonlinearConstraint``, L-BFGS-B/trust-constr polish) in log coordinates of the parameters;
the Pareto front (comfort vs. static deflection) by the epsilon-constraint method.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import optimize

from wheelvib.analysis.harmonic import harmonic_response
from wheelvib.analysis.random_response import (
    RideSpec,
    SpectralInput,
    acceleration_psd,
    relative_displacement_psd,
)
from wheelvib.comfort.metrics import rms_from_psd
from wheelvib.design.occupant import find_cushion_link, static_deflection_m
from wheelvib.errors import ParameterError
from wheelvib.excitation.road_spec import parse_road
from wheelvib.fitting.parameters import ParameterSpec, check_parameters, model_with_provenance
from wheelvib.model.topology import Model
from wheelvib.ride import RidePlan, RideResult, plan_ride

# --------------------------------------------------------------------------- outputs
_BODY_OUTPUTS = (
    "a_w",
    "rms_acceleration",
    "peak_transmissibility",
    "peak_frequency_hz",
    "vdv",
    "mtvv",
)
#: Outputs of a ride on the time route only (a spectrum has no VDV of its own or MTVV).
_TIME_ONLY = ("vdv", "mtvv")
#: Per-body outputs that need a ride (either route).
RIDE_OUTPUTS = ("a_w", "rms_acceleration", "vdv", "mtvv")


@dataclass(frozen=True)
class TimeRideSpec:
    """A ride for the time route of the design tools (picklable; ridden per model).

    Any road of the road language (:mod:`wheelvib.excitation.road_spec`: events, joints,
    profiles, ISO 8608, ``flat``), ridden by :func:`wheelvib.ride.ride` with
    ``route="time"`` and ``summary_only=True``, the model's contact law and unevenness
    applied; so a design output equals ``wheelvib ride`` of the same model to round-off.

    Attributes
    ----------
    road : str
    speed_m_s : float
    duration_s : float or None
        Default: the road's (:func:`wheelvib.excitation.road_spec.default_duration_s`).
    seed : int
        Random-road seed.
    dt_s : float or None
    contact : {"linear", "unilateral"} or None
        Overrides the model's contact law.
    """

    road: str = "iso8608:C"
    speed_m_s: float = 1.0
    duration_s: float | None = None
    seed: int = 1
    dt_s: float | None = None
    contact: str | None = None

    def __post_init__(self) -> None:
        parse_road(self.road)
        if not (math.isfinite(self.speed_m_s) and self.speed_m_s > 0):
            raise ParameterError(f"speed must be > 0 m/s, got {self.speed_m_s!r}")
        if self.duration_s is not None and not (
            math.isfinite(self.duration_s) and self.duration_s > 0
        ):
            raise ParameterError(f"duration must be > 0 s, got {self.duration_s!r}")

    #: A time-route ride solves no frequency grid (the budget of its steps is checked by
    #: :func:`wheelvib.ride.check_ride` when it is ridden).
    n_frequencies = 0

    def to_dict(self) -> dict[str, Any]:
        return {"route": "time", **self.__dict__}

    def describe(self) -> str:
        length = (
            "the road's default length" if self.duration_s is None else f"{self.duration_s:g} s"
        )
        return f"{self.road} at {self.speed_m_s:g} m/s, {length} (time route)"

    def plan(self, model: Model) -> RidePlan:
        """The prepared ride of ``model`` (:class:`wheelvib.ride.RidePlan`, summary only).
        The plans of one spec share their road's inputs in this process (a design evaluates
        the same road for many models; the inputs are rebuilt only for models whose wheels,
        geometry or unevenness differ)."""
        with _TIME_PLANS_LOCK:
            base = _TIME_PLANS.get(self)
        if base is None:
            base = plan_ride(
                model,
                self.road,
                self.speed_m_s,
                self.duration_s,
                seed=self.seed,
                route="time",
                dt_s=self.dt_s,
                summary_only=True,
                contact=self.contact,
            )
            with _TIME_PLANS_LOCK:
                while len(_TIME_PLANS) >= _TIME_PLANS_KEPT:
                    _TIME_PLANS.pop(next(iter(_TIME_PLANS)))
                _TIME_PLANS[self] = base
            return base
        return base if base.model is model else base.with_model(model)

    def ride(self, model: Model) -> RideResult:
        """The ride of ``model`` (summary only): ``wheelvib ride --summary-only``'s."""
        return self.plan(model).run()


#: Prepared rides of the time-route specs used in this process (TimeRideSpec.plan), a few.
_TIME_PLANS: dict[TimeRideSpec, RidePlan] = {}
_TIME_PLANS_KEPT = 4
_TIME_PLANS_LOCK = threading.Lock()


_GLOBAL_OUTPUTS = ("static_deflection_m", "cushion_relative_displacement_3sigma_m")


@dataclass(frozen=True)
class OutputContext:
    """What outputs are computed on: a ride (spectral) and a harmonic frequency grid.

    Attributes
    ----------
    ride : RideSpec, TimeRideSpec or None
        The spectral route's ISO 8608 ride, or any ride on the time route.
    sinput : SpectralInput or None
        Used instead of ``ride`` when given (fixed inputs, e.g. white noise).
    harmonic_frequency_hz : tuple of float
    weighting : str
        Weighting of ``*_a_w`` outputs (default ``"Wk"``).
    cushion_link : str or None
        Link of ``static_deflection_m`` and ``cushion_relative_*`` (default:
        :func:`wheelvib.design.occupant.find_cushion_link`).
    batch_layout : str or None
        Layout of the batch kernel for time-route rows stepped together
        (:func:`wheelvib.analysis.batch_time.batch_ride_metrics` ``layout``); a sweep sets
        it once for all its chunks, so that a row's numbers do not depend on the rows it
        is stepped with. None: the batch's default.
    """

    ride: RideSpec | TimeRideSpec | None = field(default_factory=RideSpec)
    sinput: SpectralInput | None = None
    harmonic_frequency_hz: tuple[float, ...] = tuple(np.round(np.arange(0.5, 30.0001, 0.05), 6))
    weighting: str = "Wk"
    cushion_link: str | None = None
    batch_layout: str | None = None

    @property
    def time_route(self) -> bool:
        return isinstance(self.ride, TimeRideSpec) and self.sinput is None

    def spectral(self, model: Model) -> SpectralInput:
        if self.sinput is not None:
            return self.sinput
        if isinstance(self.ride, TimeRideSpec):
            raise ParameterError(
                "cushion_relative_displacement_3sigma_m is a spectral output; use --route "
                "spectral for it"
            )
        if self.ride is None:
            raise ParameterError("this output needs a ride (spectral input); none was given")
        return self.ride.input_for(model)


def check_outputs(model: Model, outputs: Sequence[str]) -> None:
    """Raise :class:`ParameterError` naming an unknown output."""
    if not outputs:
        raise ParameterError("no outputs requested")
    for name in outputs:
        if name in _GLOBAL_OUTPUTS:
            continue
        for suffix in _BODY_OUTPUTS:
            if name.endswith("_" + suffix) and name[: -len(suffix) - 1] in model.body_names:
                break
        else:
            raise ParameterError(
                f"unknown output {name!r}; use <body>_{{{','.join(_BODY_OUTPUTS)}}} with a body "
                f"of the model ({', '.join(model.body_names[:3])}, ...) or one of "
                f"{', '.join(_GLOBAL_OUTPUTS)}"
            )


def evaluate_outputs(model: Model, outputs: Sequence[str], context: OutputContext) -> dict:
    """Values of ``outputs`` for ``model`` (names: module docstring)."""
    check_outputs(model, outputs)
    res: dict[str, float] = {}
    cache: dict[str, Any] = {}

    def spec():
        if "si" not in cache:
            cache["si"] = context.spectral(model)
        return cache["si"]

    def apsd():
        if "apsd" not in cache:
            cache["apsd"] = acceleration_psd(model, spec())
        return cache["apsd"]

    def timed():
        if "ride" not in cache:
            cache["ride"] = context.ride.ride(model)
        return cache["ride"]

    def harm():
        if "peaks" not in cache:
            cache["peaks"] = harmonic_response(
                model, np.array(context.harmonic_frequency_hz)
            ).peaks("paper")
        return cache["peaks"]

    for name in outputs:
        if name == "static_deflection_m":
            res[name] = static_deflection_m(model, context.cushion_link)
            continue
        if name == "cushion_relative_displacement_3sigma_m":
            ln = model.link(find_cushion_link(model, context.cushion_link))
            s = relative_displacement_psd(model, spec(), ln.a, ln.b)
            res[name] = 3.0 * rms_from_psd(spec().frequency_hz, s)
            continue
        for suffix in _BODY_OUTPUTS:
            if name.endswith("_" + suffix):
                body = name[: -len(suffix) - 1]
                break
        k = model.body_index(body)
        if suffix in _TIME_ONLY and not context.time_route:
            raise ParameterError(
                f"output {name!r} needs the time route (--route time): a spectrum has no "
                "VDV of its own or MTVV"
            )
        if context.time_route and suffix in RIDE_OUTPUTS:
            v = timed().bodies[body]
            res[name] = {
                "a_w": v.a_w_m_s2,
                "vdv": v.vdv_m_s1_75,
                "mtvv": v.mtvv_m_s2,
                "rms_acceleration": v.response.get("rms_acceleration_m_s2", math.nan),
            }[suffix]
            continue
        if suffix == "a_w":
            res[name] = rms_from_psd(spec().frequency_hz, apsd()[:, k], context.weighting)
        elif suffix == "rms_acceleration":
            res[name] = rms_from_psd(spec().frequency_hz, apsd()[:, k])
        elif suffix == "peak_transmissibility":
            res[name] = harm()[body][1]
        else:
            res[name] = harm()[body][0]
    return res


# --------------------------------------------------------------------------- optimisation
@dataclass(frozen=True)
class DesignProblem:
    """A single-objective design problem.

    Attributes
    ----------
    parameters : list of ParameterSpec
        Design variables with bounds (e.g. k7, c7, k8, c8).
    objective : str
        An output name (e.g. ``"pelvis_a_w"``) to minimise.
    context : OutputContext
    max_static_deflection_m : float or None
        Constraint static_deflection_m <= limit.
    max_relative_displacement_m : float or None
        Constraint 3-sigma cushion relative displacement <= limit (e.g. cushion thickness).
    """

    parameters: list[ParameterSpec]
    objective: str
    context: OutputContext = field(default_factory=OutputContext)
    max_static_deflection_m: float | None = None
    max_relative_displacement_m: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "parameters": [p.to_dict() for p in self.parameters],
            "objective": self.objective,
            "max_static_deflection_m": self.max_static_deflection_m,
            "max_relative_displacement_m": self.max_relative_displacement_m,
            "ride": None if self.context.ride is None else self.context.ride.to_dict(),
        }


@dataclass(frozen=True)
class OptimizationResult:
    """Optimum of a :class:`DesignProblem`.

    Attributes
    ----------
    names : tuple of str
    values : ndarray
    objective : float
    outputs : dict
        Objective and constraint outputs at the optimum.
    feasible : bool
    model : Model
    n_evaluations : int
    message : str
    """

    names: tuple[str, ...]
    values: np.ndarray
    objective: float
    outputs: dict[str, float]
    feasible: bool
    model: Model = field(repr=False)
    n_evaluations: int = 0
    message: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "parameters": dict(zip(self.names, map(float, self.values), strict=True)),
            "objective": self.objective,
            "outputs": self.outputs,
            "feasible": self.feasible,
            "n_evaluations": self.n_evaluations,
            "message": self.message,
        }


def _problem_functions(model: Model, problem: DesignProblem):
    check_parameters(model, problem.parameters)
    wanted = [problem.objective]
    if problem.max_static_deflection_m is not None:
        wanted.append("static_deflection_m")
    if problem.max_relative_displacement_m is not None:
        wanted.append("cushion_relative_displacement_3sigma_m")
    check_outputs(model, wanted)
    if len(wanted) > 1:
        find_cushion_link(model, problem.context.cushion_link)  # fail now, not mid-run
    specs = problem.parameters
    cache: dict[bytes, dict[str, float]] = {}

    def values(t) -> dict[str, float]:
        return {p.name: float(p.from_internal(ti)) for p, ti in zip(specs, t, strict=True)}

    def outputs(t) -> dict[str, float]:
        key = np.asarray(t, float).tobytes()
        if key not in cache:
            cache[key] = evaluate_outputs(model.with_parameters(values(t)), wanted, problem.context)
        return cache[key]

    return values, outputs, wanted


def _constraints(problem: DesignProblem, outputs: Callable, eps: float | None = None):
    cons = []
    limit_sd = problem.max_static_deflection_m if eps is None else eps
    if limit_sd is not None:
        cons.append(
            optimize.NonlinearConstraint(
                lambda t: outputs(t)["static_deflection_m"] / limit_sd,
                -np.inf,
                1.0,
            )
        )
    if problem.max_relative_displacement_m is not None:
        lim = problem.max_relative_displacement_m
        cons.append(
            optimize.NonlinearConstraint(
                lambda t: outputs(t)["cushion_relative_displacement_3sigma_m"] / lim, -np.inf, 1.0
            )
        )
    return cons


def optimize_design(
    model: Model,
    problem: DesignProblem,
    seed: int = 0,
    maxiter: int = 60,
    popsize: int = 10,
    tol: float = 1e-7,
    _eps: float | None = None,
) -> OptimizationResult:
    """Minimise ``problem.objective`` under the problem's constraints.

    Differential evolution over log-parameters (seeded: the same inputs give the same
    answer), polished by a local gradient method.
    """
    if _eps is not None and problem.max_static_deflection_m is None:
        problem = DesignProblem(
            problem.parameters,
            problem.objective,
            problem.context,
            _eps,
            problem.max_relative_displacement_m,
        )
    for lim in (problem.max_static_deflection_m, problem.max_relative_displacement_m):
        if lim is not None and not (math.isfinite(lim) and lim > 0):
            raise ParameterError(f"constraint limits must be > 0 m, got {lim!r}")
    values, outputs, wanted = _problem_functions(model, problem)
    bounds = [(p.to_internal(p.lower), p.to_internal(p.upper)) for p in problem.parameters]
    cons = _constraints(problem, outputs, _eps)
    obj = problem.objective
    res = optimize.differential_evolution(
        lambda t: outputs(t)[obj],
        bounds,
        constraints=cons,
        seed=seed,
        maxiter=maxiter,
        popsize=popsize,
        tol=tol,
        polish=True,
        init="sobol",
    )
    out = outputs(res.x)
    feasible = True
    if problem.max_static_deflection_m is not None:
        feasible &= out["static_deflection_m"] <= problem.max_static_deflection_m * (1 + 1e-6)
    if problem.max_relative_displacement_m is not None:
        feasible &= out[
            "cushion_relative_displacement_3sigma_m"
        ] <= problem.max_relative_displacement_m * (1 + 1e-6)
    v = values(res.x)
    cons_text = ", ".join(
        f"{k} <= {lim:g} m"
        for k, lim in (
            ("static_deflection_m", problem.max_static_deflection_m),
            ("cushion_relative_displacement_3sigma_m", problem.max_relative_displacement_m),
        )
        if lim is not None
    )
    ride = problem.context.ride if problem.context.sinput is None else None
    on = f" on {ride.describe()}" if ride is not None else ""
    how = f"optimised by wheelvib optimize (objective {obj} = {out[obj]:.6g}{on}" + (
        f"; {cons_text})" if cons_text else ")"
    )
    optimised = model_with_provenance(
        model,
        v,
        how,
        name=f"{model.name}-optimised",
        description=f"{model.name} with {', '.join(v)} {how}; other values as in {model.name}",
    )
    return OptimizationResult(
        names=tuple(v),
        values=np.array(list(v.values())),
        objective=float(out[obj]),
        outputs=dict(out),
        feasible=bool(feasible),
        model=optimised,
        n_evaluations=int(res.nfev),
        message=str(res.message),
    )


@dataclass(frozen=True)
class ParetoFront:
    """Comfort-vs-static-deflection trade-off (epsilon-constraint method).

    Attributes
    ----------
    epsilon_m : ndarray
        Static-deflection limits imposed.
    points : list of OptimizationResult
        The optimum under each limit (``feasible`` False where none was found).
    objective : str
    """

    epsilon_m: np.ndarray
    points: list[OptimizationResult]
    objective: str

    def table(self) -> dict[str, np.ndarray]:
        names = self.points[0].names
        cols: dict[str, Any] = {"epsilon_static_deflection_m": self.epsilon_m}
        cols["static_deflection_m"] = np.array(
            [p.outputs["static_deflection_m"] for p in self.points]
        )
        cols[self.objective] = np.array([p.objective for p in self.points])
        for i, n in enumerate(names):
            cols[n] = np.array([p.values[i] for p in self.points])
        cols["feasible"] = np.array([int(p.feasible) for p in self.points])
        return cols

    def to_dict(self) -> dict[str, Any]:
        return {"objective": self.objective, "points": [p.to_dict() for p in self.points]}


def pareto_front(
    model: Model,
    problem: DesignProblem,
    n_points: int = 6,
    epsilon_m: Sequence[float] | None = None,
    seed: int = 0,
    maxiter: int = 40,
    popsize: int = 8,
    progress: Callable[[int, int], None] | None = None,
) -> ParetoFront:
    """Minimise the objective under static deflection <= eps for a range of eps.

    Default eps: ``n_points`` values geometrically spaced between the deflection at the
    stiffest and at the softest cushion allowed by the bounds of the cushion stiffness (or
    ``max_static_deflection_m``, whichever is smaller).
    """
    link = find_cushion_link(model, problem.context.cushion_link)
    name = f"{link}.stiffness_n_per_m"
    if epsilon_m is None:
        spec = next((p for p in problem.parameters if p.name == name), None)
        if spec is None:
            raise ParameterError(
                f"the Pareto front trades comfort against static deflection, so {name} must be "
                "one of the design parameters (or give epsilon_m)"
            )
        lo = static_deflection_m(model.with_parameters({name: spec.upper}), link)
        hi = static_deflection_m(model.with_parameters({name: spec.lower}), link)
        if problem.max_static_deflection_m is not None:
            hi = min(hi, problem.max_static_deflection_m)
        if n_points < 2 or hi <= lo:
            raise ParameterError("need n_points >= 2 and a non-empty deflection range")
        eps = np.geomspace(lo * 1.02, hi, n_points)  # 2 % margin: a non-empty feasible set
    else:
        eps = np.asarray(epsilon_m, float)
    base = DesignProblem(
        problem.parameters,
        problem.objective,
        problem.context,
        None,
        problem.max_relative_displacement_m,
    )
    points = []
    for i, e in enumerate(eps):
        points.append(
            optimize_design(model, base, seed=seed, maxiter=maxiter, popsize=popsize, _eps=float(e))
        )
        if progress is not None:
            progress(i + 1, eps.size)
    return ParetoFront(eps, points, problem.objective)
