"""Ride verdicts: on this surface, at this speed, for this long, what does each body feel?

The orchestration of a ride, in the manner of pvlib's ModelChain. A ride is first a
**plan** (:class:`RidePlan`, :func:`plan_ride`): the checked road, speed, duration and time
step (:func:`check_ride`: plausibility, sample rate, work budget), the assembled system, the
wheel layout, the contact law of every input and the judged bodies, built once. A plan then
runs as a short chain -- inputs -> response -> verdicts -- by one of three routes, each a
function of the plan: :func:`spectral_route` (the stationary response,
:func:`wheelvib.analysis.stationary.stationary_response`), :func:`time_route` (the road's
inputs, :mod:`wheelvib.excitation.road_spec`, and the Newmark simulation,
:func:`wheelvib.analysis.transient.simulate`, in memory) and :func:`streamed_route` (chunk by
chunk, :mod:`wheelvib.analysis.streaming`), ending in the verdict of every body
(:class:`wheelvib.comfort.verdict.BodyVerdict`: a_w, VDV, the Annex C comfort reactions and
the Annex B health assessment). The chain computes nothing of its own. :func:`ride` is
``plan_ride(...).run()``; a calibration, a sweep or an optimiser re-runs one plan with new
parameter values (:meth:`RidePlan.with_parameters`: re-assembled, the road not parsed again,
its inputs reused while the wheels, geometry and unevenness are unchanged). Files are
written by :func:`wheelvib.outputs.write_ride_outputs`.

Routes. ``route="time"`` (default) simulates and weights each body's acceleration;
``route="spectral"`` is defined for ``iso8608``, ``sine`` and ``multisine`` (stationary inputs
whose spectrum is known exactly) and refused for events, sweeps and measured profiles, which
are transient or non-stationary. VDV on the spectral route is exact for line spectra
(:func:`wheelvib.analysis.lines.line_vdv`) and, for random roads, the estimated eVDV
(:func:`wheelvib.comfort.metrics.estimated_vdv`); each is labelled in ``vdv_kind``. A spectrum
has no crest factor or MTVV, so the spectral route cannot check whether a_w alone suffices
(clauses 6.2.1, 6.3.3): both routes give the same a_w, but the time route's health zone can be
worse where it finds the ride too jolty for a_w alone; ``health.zone_basis`` says so.

Long rides: ``ride(..., summary_only=True)`` (``wheelvib ride --summary-only``) streams the
time route in memory that does not grow with the duration and returns the same verdicts
without the time histories.

The time route starts from :func:`wheelvib.analysis.lines.initial_state`: the exact steady
state for line spectra, quasi-static and at rest otherwise.
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from itertools import chain
from typing import Any

import numpy as np

from wheelvib._compat import renamed_keywords
from wheelvib._results import ResultMixin
from wheelvib.analysis.contact import (
    ContactElements,
    ContactStatistics,
    contact_elements,
    simulate_contact,
    simulate_contact_stream,
)
from wheelvib.analysis.lines import initial_state
from wheelvib.analysis.prepared import PreparedModel, prepare_model
from wheelvib.analysis.random_response import RandomResponse
from wheelvib.analysis.responses import TimeResponse
from wheelvib.analysis.spectral import welch_psd
from wheelvib.analysis.stationary import stationary_response
from wheelvib.analysis.streaming import (
    ComfortConsumer,
    PeakRmsConsumer,
    WelchConsumer,
    resolve_overlap,
    simulate_stream,
    weighting_overlap,
)
from wheelvib.analysis.timestep import RideTimeStep, ride_time_base
from wheelvib.analysis.transient import simulate
from wheelvib.comfort.measuring_point import point_verdict
from wheelvib.comfort.verdict import BodyVerdict
from wheelvib.errors import ParameterError
from wheelvib.excitation.base import DEFAULT_CHUNK_SAMPLES, WheelInputs
from wheelvib.excitation.road_spec import (
    DEFAULT_DURATION_S,
    SPECTRAL_KINDS,
    RoadChunks,
    RoadInputStore,
    RoadSpec,
    implausible,
    iter_road_inputs,
    parse_road,
    ride_duration_s,
    road_inputs,
    spectral_cost,
)
from wheelvib.excitation.roads import RandomProfile
from wheelvib.excitation.wheels import (
    DEFAULT_BAND_HZ,
    RANDOM_WHOLE_BUDGET_POINTS,
    WheelLayout,
    check_band,
    check_duration,
    wheel_layout,
)
from wheelvib.limits import (
    DEFAULT_LIMITS,
    PLAUSIBLE,
    Cost,
    Limits,
    plain,
    require_cost,
    require_number,
)
from wheelvib.model.assembly import SystemMatrices
from wheelvib.model.seat_point import SeatPoint, occupant_for_person
from wheelvib.model.statics import StaticEquilibrium
from wheelvib.model.topology import Model

__all__ = [
    "DEFAULT_DT_S",
    "PLAN_SIGNATURE",
    "ROUTES",
    "ROUTE_FUNCTIONS",
    "RideOptions",
    "RidePlan",
    "RideResult",
    "RoadSpec",
    "check_ride",
    "parse_road",
    "plan_ride",
    "ride",
    "spectral_route",
    "streamed_route",
    "time_route",
]

#: Default time step [s]: 1 kHz, above the 900 Hz the sampled Wk weighting needs
#: (wheelvib.comfort.weighting.min_sample_rate_hz) and fine enough for Newmark at 80 Hz.
DEFAULT_DT_S = 1e-3
#: Routes of :func:`ride`.
ROUTES = ("time", "spectral")
#: Largest streamed record (samples x inputs) whose chunks a plan keeps for re-runs
#: (:meth:`RidePlan.road_chunks`; 2^20 values: 17 min of a 4-wheel chair at 1 kHz, 16 MB).
CHUNK_CACHE_MAX_VALUES = 1 << 20


@dataclass(frozen=True)
class RideResult(ResultMixin):
    """A ride verdict.

    Attributes
    ----------
    model_name : str
    road : RoadSpec
    route : {"time", "spectral"}
    speed_m_s, duration_s, dt_s : float
    seed : int or None
    weighting : str
    bodies : dict of str to BodyVerdict
        Per body, in model order.
    inputs : WheelInputs or None
    response : TimeResponse or None
    spectral : RandomResponse or None
    profile : RandomProfile or None
    notes : list of str
    wheelbase_m : float
        Front-rear distance used for the rear-wheel delay [m].
    summary_only : bool
        Streamed time route: metrics only, ``inputs`` and ``response`` are None.
    description : str
        The inputs' description (kept when ``inputs`` is None).
    scheme : str
        Newmark scheme of the time route.
    contact_law : dict of str to str
        Contact law of every input that produced the numbers (``linear``: the tyres may pull,
        the seed paper's; ``unilateral``: wheels can leave the ground, docs/contact.md).
    contact : ContactStatistics or None
        Airborne time, lift-offs, forces per input and cushion bottoming, when the run used
        the contact route (a unilateral law or a cushion thickness).
    calibration : str
        What real rides the model was calibrated on ("" when it was not).
    unevenness : dict or None
        The model's own unevenness ridden with the road (``[unevenness]``).
    events_per_day : float or None
        The record is one transient event happening this many times a day (the verdicts'
        daily VDV is (N VDV^4)^(1/4), ISO 2631-1:1997 clause 6.3.2).
    psd : (ndarray, ndarray) or None
        (frequency_hz, acceleration PSD (nf, n_bodies)) of a streamed time route, the Welch
        estimate of :func:`wheelvib.analysis.spectral.welch_psd` computed chunk by chunk.
    body_names : tuple of str
        Every simulated body, in model order: the columns of ``response``, ``spectral`` and
        ``psd``; :attr:`bodies` may hold fewer (``ride(bodies=...)``), and
        :meth:`spectra` returns the columns of those.
    time_step : RideTimeStep or None
        The time step of the time route and why it was chosen
        (:func:`wheelvib.analysis.timestep.ride_time_step`).
    static_load : dict or None
        Static load on each wheel input, ``{input: {"newtons", "share"}}`` (docs/planar.md).
    seat_point : SeatPoint or None
        Where ISO 2631-1 judges the person (:func:`wheelvib.model.seat_point.seat_point`).
    occupant : dict or None
        ``{body_weight_kg, seated_mass_kg, rule}`` of the person ridden.
    """

    model_name: str
    road: RoadSpec
    route: str
    speed_m_s: float
    duration_s: float
    dt_s: float | None
    seed: int | None
    weighting: str
    bodies: dict[str, BodyVerdict]
    inputs: WheelInputs | None = None
    response: TimeResponse | None = None
    spectral: RandomResponse | None = None
    profile: RandomProfile | None = None
    notes: list[str] = field(default_factory=list)
    wheelbase_m: float = 0.0
    summary_only: bool = False
    description: str = ""
    scheme: str | None = None
    contact_law: dict[str, str] = field(default_factory=dict)
    contact: ContactStatistics | None = None
    calibration: str = ""
    unevenness: dict | None = None
    events_per_day: float | None = None
    psd: tuple[np.ndarray, np.ndarray] | None = None
    body_names: tuple[str, ...] = ()
    time_step: RideTimeStep | None = None
    #: Static load on each wheel input, ``{input: {"newtons", "share"}}`` (docs/planar.md).
    static_load: dict | None = None
    seat_point: SeatPoint | None = None
    occupant: dict | None = None

    def verdict(self) -> dict | None:
        """The verdict at the ISO 2631-1 measuring point: at the seat surface where the
        model has one, else the seat pan / pelvis bracket
        (:func:`wheelvib.comfort.measuring_point.point_verdict`); None when its bodies were
        not judged."""
        sp = self.seat_point
        if sp is None:
            return None
        return point_verdict(
            sp.kind, self.bodies, body=sp.person_body, below=sp.below, above=sp.above
        )

    @property
    def method(self) -> str:
        """The route (the name the JSON has always used)."""
        return self.route

    def spectra(self) -> tuple[np.ndarray, np.ndarray, str] | None:
        """(frequency_hz, acceleration PSD (nf, n_judged) [(m/s^2)^2/Hz], source) of the
        judged bodies, columns in the order of :attr:`bodies`: the exact response PSD of the
        spectral route of a random road, or a Welch estimate
        (:func:`wheelvib.analysis.spectral.welch_psd`, 0.5-80 Hz) of the simulated record
        (streamed chunk by chunk on the summary-only route); None for line spectra."""
        if self.spectral is not None:
            sp = self.spectral
            f, p = sp.frequency_hz, sp.acceleration_psd_m2_s4_hz
            source = "response PSD (spectral route)"
        elif self.response is not None:
            f, p = welch_psd(self.response.acceleration_m_s2, self.response.dt_s)
            source = "Welch estimate of the simulated accelerations (time route)"
        elif self.psd is not None:
            f, p = self.psd
            source = "Welch estimate of the simulated accelerations (time route, streamed)"
        else:
            return None
        judged = list(self.bodies)
        if self.body_names and judged != list(self.body_names):
            # ride(bodies=...): every body was simulated, only these were judged
            p = p[:, [self.body_names.index(b) for b in judged]]
        return f, p, source

    def to_dict(self) -> dict:
        return {
            "model": self.model_name,
            "road": self.road.text,
            "road_assumed": self.road.assumed,
            "road_notes": self.road.notes,
            "road_kind": self.road.kind,
            "route": self.route,
            "method": self.route,
            "scheme": self.scheme,
            "speed_m_s": self.speed_m_s,
            "duration_s": self.duration_s,
            "dt_s": self.dt_s,
            "time_step": None if self.time_step is None else self.time_step.to_dict(),
            "seed": self.seed,
            "weighting": self.weighting,
            "description": (
                self.inputs.description if self.inputs is not None else self.description
            ),
            "summary_only": self.summary_only,
            "events_per_day": self.events_per_day,
            "notes": list(self.notes),
            "road_profile": self.profile.to_dict() if self.profile is not None else None,
            "bodies": {b: v.to_dict() for b, v in self.bodies.items()},
            "verdict": self.verdict(),
            "occupant": self.occupant,
            "contact_law": dict(self.contact_law),
            "contact": (None if self.contact is None else self.contact.to_dict()["contact"]),
            "bottoming": (
                None
                if self.contact is None or self.contact.bottoming is None
                else self.contact.bottoming.to_dict()
            ),
            "unevenness": self.unevenness,
            "static_load": self.static_load,
            "validity": self.validity(),
        }

    def validity(self) -> dict:
        """Which model and contact law produced the numbers, and whether the model was
        calibrated on real rides (issue 11 item 6)."""
        laws = sorted(set(self.contact_law.values())) or ["linear"]
        calibrated = bool(self.calibration)
        return {
            "model": self.model_name,
            "contact_law": laws[0] if len(laws) == 1 else "mixed",
            "calibrated": calibrated,
            "calibration": self.calibration or None,
            "statement": (
                f"model {self.model_name}, {' / '.join(laws)} tyre contact, "
                + (
                    f"calibrated on {self.calibration}"
                    if calibrated
                    else "not calibrated on real rides: a model prediction, not a measurement"
                )
            ),
        }

    def _table(self) -> list[dict]:
        """One row per judged body: ``body``, then its verdict's scalars (``a_w_m_s2``,
        ``vdv_m_s1_75``, ``health_zone``, ...; :meth:`BodyVerdict._row`)."""
        return [{"body": b, **v._row()} for b, v in self.bodies.items()]


@dataclass(frozen=True)
class RideOptions:
    """What a ride was asked for beyond the road, speed and duration (see :func:`ride`,
    whose keywords these are), checked and carried by its :class:`RidePlan`."""

    route: str = "time"
    seed: int | None = None
    coherence: str = "isotropic"
    weighting: str = "Wk"
    scheme: str = "average"
    band_hz: tuple[float, ...] = DEFAULT_BAND_HZ
    summary_only: bool = False
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES
    contact: str | None = None
    daily_exposure_s: float | None = None
    events_per_day: float | None = None
    bodies: tuple[str, ...] | None = None
    spectra: bool = False
    #: streamed route: each chunk's Welch segments (with spectra; None:
    #: :func:`wheelvib.analysis.streaming.default_overlap`) or its weighting and metrics
    #: (without; only when True: :func:`wheelvib.analysis.streaming.weighting_overlap`) in a
    #: thread beside the kernel
    overlap: bool | None = None
    #: the requested duration and time step (the plan holds the resolved ones)
    duration_s: float | None = None
    dt_s: float | None = None
    limits: Limits | None = DEFAULT_LIMITS
    force: bool = False


def _nbytes(value) -> int:
    """Bytes of the arrays of a cached entry (WheelInputs, or a list of them, and metadata)."""
    if isinstance(value, WheelInputs):
        return int(value.time_s.nbytes + value.displacement_m.nbytes + value.velocity_m_s.nbytes)
    if isinstance(value, (list, tuple)):
        return sum(_nbytes(v) for v in value)
    return 0


class _InputCache:
    """Road inputs of the time routes, shared by a plan and the plans derived from it
    (:meth:`RidePlan.with_parameters`, :meth:`RidePlan.with_model`), keyed by what they
    depend on in the model: its wheels, geometry and unevenness (the road, speed, duration,
    seed and band are the family's own). A few entries, at most :attr:`MAX_BYTES` in all: a
    finite-difference Jacobian perturbs one parameter at a time, and only those of the
    wheels or the unevenness change the inputs."""

    SIZE = 6
    MAX_BYTES = 64 * 2**20

    def __init__(self) -> None:
        self._entries: list[tuple[tuple, Any, int]] = []
        #: the in-memory inputs' parts (road, unevenness profile, per-wheel samples)
        self.parts = RoadInputStore()

    def lookup(self, key: tuple):
        """The entry of ``key``, or None."""
        for k, value, _ in self._entries:
            if k == key:
                return value
        return None

    def get(self, key: tuple, build):
        value = self.lookup(key)
        if value is None:
            value = build()
            self.store(key, value)
        return value

    def store(self, key: tuple, value) -> None:
        """Keep ``value`` under ``key`` (the newest first, within :attr:`MAX_BYTES`)."""
        kept, total = [(key, value, _nbytes(value))], _nbytes(value)
        for entry in self._entries[: self.SIZE - 1]:
            if total + entry[2] <= self.MAX_BYTES:
                kept.append(entry)
                total += entry[2]
        self._entries = kept


@dataclass(frozen=True)
class RidePlan:
    """A prepared ride: what :func:`check_ride` established and, once prepared
    (:func:`plan_ride`), everything a ride needs, built once.

    A prepared plan runs (:meth:`run`: plan -> inputs -> response -> verdicts, by one of
    the routes :func:`spectral_route`, :func:`time_route`, :func:`streamed_route`), and
    re-runs with new parameter values (:meth:`with_parameters`) without re-parsing the road
    or regenerating the inputs that did not change.

    Attributes
    ----------
    spec : RoadSpec
        The road (a measured profile read once and carried).
    speed_m_s : float
    duration_s : float or None
        The ride's duration where it is fixed (spectral route: the default 60 s if none was
        given; time route: None means the road's default, :func:`ride_duration_s`).
    dt_s : float or None
        The time route's step (shortened for the front-rear delay); None on the spectral
        route.
    cost : Cost
        The estimate checked against the budget.
    notes : tuple of str
    model : Model or None
        The model ridden (None: checked only, not prepared).
    options : RideOptions
    system : SystemMatrices or None
        ``assemble(model)`` (seed paper eqs. 34-60).
    layout : WheelLayout or None
        Where each wheel sits (front-rear delay, tracks, radii).
    contact_laws : dict of str to str
        Contact law of every input.
    with_contact : bool
        The time route goes through :mod:`wheelvib.analysis.contact` (a unilateral law or a
        cushion thickness).
    judged : tuple of str
        Bodies that get a verdict, in model order.
    statics : StaticEquilibrium or None
        ``static_equilibrium(model, system=system)``: the static loads of the result.
    elements : ContactElements or None
        ``contact_elements(model, options.contact)`` of a contact ride (None otherwise).
    parts : PreparedModel or None
        Everything above (and the measuring point and occupant), derived from the model in
        one call (:func:`wheelvib.analysis.prepared.prepare_model`).
    ride_duration : float or None
        The time route's resolved duration (:attr:`duration_s` or the road's default).
    random_whole_max_points : int or None
        A streamed random road's whole-period bound when its whole period would exceed the
        ride's memory budget (``RANDOM_WHOLE_BUDGET_POINTS``: longer periods take the
        chirp-z blocks); None: the default bound.

    The stages below the plan are handed ``system``, ``layout`` and ``elements`` (optional
    keywords of the functions they call), so a ride assembles its model once, lays out its
    wheels once and builds its contact elements once (tests/test_ride_plan.py counts them),
    and the model itself goes down once per stage (tests/test_ride_path.py traces it).
    """

    spec: RoadSpec
    speed_m_s: float
    duration_s: float | None
    dt_s: float | None
    cost: Cost
    notes: tuple[str, ...] = ()
    time_step: RideTimeStep | None = None
    model: Model | None = None
    options: RideOptions = field(default_factory=RideOptions)
    system: SystemMatrices | None = None
    layout: WheelLayout | None = None
    contact_laws: dict[str, str] = field(default_factory=dict)
    with_contact: bool = False
    judged: tuple[str, ...] = ()
    statics: StaticEquilibrium | None = None
    elements: ContactElements | None = None
    parts: PreparedModel | None = None
    ride_duration: float | None = None
    random_whole_max_points: int | None = None
    _inputs: _InputCache = field(default_factory=_InputCache, compare=False, repr=False)

    @property
    def prepared(self) -> bool:
        """True when the plan can run (built by :func:`plan_ride`)."""
        return self.system is not None

    @property
    def route(self) -> str:
        """``"spectral"``, ``"time"`` (in memory) or ``"streamed"`` (summary only)."""
        if self.options.route == "spectral":
            return "spectral"
        return "streamed" if self.options.summary_only else "time"

    @property
    def contact_elements(self):
        """The contact elements of the time route
        (:func:`wheelvib.analysis.contact.contact_elements`; held by a contact ride's plan)."""
        if self._need().elements is not None:
            return self.elements
        return contact_elements(self.model, self.options.contact, system=self.system)

    def _need(self) -> RidePlan:
        if not self.prepared:
            raise ParameterError("this ride plan was only checked: prepare it with plan_ride()")
        return self

    def with_parameters(self, values: Mapping[str, float]) -> RidePlan:
        """The same ride of the model with ``values`` replaced
        (:meth:`wheelvib.model.topology.Model.with_parameters`): re-checked and re-assembled;
        the road is not parsed again and its inputs are reused while the wheels, geometry
        and unevenness are unchanged."""
        return self.with_model(self._need().model.with_parameters(values))

    def with_model(self, model: Model, prepared: dict | None = None) -> RidePlan:
        """The same ride (road, speed, options) of another ``model``, sharing this plan's
        road inputs where they are the same (:meth:`with_parameters`); ``prepared``: a dict
        {contact law: ``prepare_model(model, law)``} that rides of the same ``model`` share
        (read, and filled where missing: the model is then prepared once for them all)."""
        return _plan(model, self.spec, self.speed_m_s, self.options, self._inputs, prepared)

    def _input_key(self, *extra) -> tuple:
        m = self.model
        return (m.inputs, m.geometry, m.unevenness, self.duration_s, self.dt_s, *extra)

    def road_inputs(self) -> tuple[WheelInputs, RandomProfile | None]:
        """The in-memory time route's per-wheel inputs and random profile (built once per
        wheels, geometry and unevenness)."""
        m, o = self._need().model, self.options
        return self._inputs.get(
            self._input_key(),
            lambda: road_inputs(m, self.spec, self.speed_m_s, self.duration_s, self.dt_s,
                                o.seed, o.coherence, o.band_hz, layout=self.layout,
                                store=self._inputs.parts),
        )  # fmt: skip

    def road_chunks(self) -> RoadChunks:
        """The streamed route's inputs, chunk by chunk: built as they are consumed (memory
        that does not grow with the duration), or, for a record of at most
        :data:`CHUNK_CACHE_MAX_VALUES` input values, built once and shared like
        :meth:`road_inputs` (a sweep or an optimiser rides the same road many times): also
        built as consumed (not all before the ride starts), and kept
        once the last chunk was built."""
        m, o = self._need().model, self.options

        def build() -> RoadChunks:
            return iter_road_inputs(m, self.spec, self.speed_m_s, self.duration_s, self.dt_s,
                                    o.seed, o.chunk_samples, o.coherence, o.band_hz,
                                    layout=self.layout,
                                    whole_max_points=self.random_whole_max_points)  # fmt: skip

        T = self.ride_duration
        if T is None:
            T = ride_duration_s(m, self.spec, self.speed_m_s, self.duration_s, self.dt_s,
                                layout=self.layout)  # fmt: skip
        if (T / self.dt_s + 1) * len(m.inputs) > CHUNK_CACHE_MAX_VALUES:
            return build()
        key = self._input_key("chunks", o.chunk_samples)
        hit = self._inputs.lookup(key)
        if hit is not None:
            chunks, n_samples, dt, profile, constant = hit
            return RoadChunks(iter(chunks), n_samples, dt, profile, constant)
        rc = build()
        meta = (rc.n_samples, rc.dt_s, rc.profile, rc.constant_memory)

        def kept():  # built as consumed, kept once complete
            done = []
            for chunk in rc:
                done.append(chunk)
                yield chunk
            self._inputs.store(key, (done, *meta))

        return RoadChunks(kept(), *meta)

    def consumers(self, n_samples: int) -> dict[str, Any]:
        """The streamed route's consumers of a record of ``n_samples`` samples."""
        names, o = self._need().system.body_names, self.options
        out: dict[str, Any] = {
            "peaks": PeakRmsConsumer(names),
            "comfort": ComfortConsumer(names, 1.0 / self.dt_s, o.weighting, bodies=self.judged),
        }
        if o.spectra:
            out["psd"] = WelchConsumer(n_samples, self.dt_s)
        return out

    def response(self, progress=None, check: bool = True) -> TimeResponse:
        """The in-memory time route's response (no verdicts): what a calibration needs.
        ``check=False`` skips the time-step check (:func:`wheelvib.analysis.timestep.
        check_time_step`: its accuracy warnings, and its error for an unstable step of a
        conditionally stable scheme) for a caller that has checked the plan's step once."""
        inputs, _ = self.road_inputs()
        return _simulate_in_memory(self, inputs, progress, check)[0]

    def run(self, progress=None) -> RideResult:
        """The ride's verdicts by its route (:data:`ROUTE_FUNCTIONS`)."""
        return ROUTE_FUNCTIONS[self._need().route](self, progress)


def check_ride(
    model: Model,
    road: str | RoadSpec,
    speed_m_s: float = 1.0,
    duration_s: float | None = None,
    route: str = "time",
    dt_s: float | None = None,
    *,
    weighting: str = "Wk",
    band_hz=DEFAULT_BAND_HZ,
    summary_only: bool = False,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    limits: Limits | None = DEFAULT_LIMITS,
    force: bool = False,
    system: SystemMatrices | None = None,
    layout: WheelLayout | None = None,
) -> RidePlan:
    """Validate a ride and estimate its cost, allocating nothing large (:func:`plan_ride`
    calls it first; the web server calls it while validating a form, so that a request
    beyond the budget is answered 422 at once). The plan returned is checked, not prepared.

    Checks: the route, speed, duration and time step; plausibility
    (:data:`wheelvib.limits.PLAUSIBLE`, unless ``force``); the sample rate the weighting
    needs; the band; the work budget ``limits`` (:func:`~wheelvib.excitation.road_spec.
    record_cost`, :func:`~wheelvib.excitation.road_spec.spectral_cost`). A measured profile
    is read here, with the profile limits (rows, heights), and carried in the returned spec.
    ``system`` and ``layout``: ``assemble(model)`` and ``wheel_layout(model)``, if the
    caller holds them (:func:`plan_ride`: not derived again).

    Raises
    ------
    ParameterError, InputDataError
        Naming the offending value and, for the budget, the estimate, the limit and how to
        change the request.
    """
    spec = parse_road(road) if isinstance(road, str) else road
    if route not in ROUTES:
        raise ParameterError(f"unknown route {route!r}; use 'time' or 'spectral'")
    if summary_only and route != "time":
        raise ParameterError(
            "summary-only streams the time route; the spectral route keeps no time history "
            "anyway: drop --summary-only or use --method time"
        )
    speed_m_s = require_number(speed_m_s, "speed", "m/s", gt=0)
    if duration_s is not None:
        duration_s = require_number(duration_s, "duration", "s", gt=0)
    if not force:
        _check_plausible(spec, speed_m_s)
    if spec.kind == "profile" and spec.profile is None:
        # read once (with the plausibility and row limits), then carried
        prof = spec.measured_profile(
            max_height_m=None if force else PLAUSIBLE.max_profile_height_m,
            max_rows=None if limits is None else limits.max_profile_rows,
        )
        spec = replace(spec, profile=prof)
    layout = wheel_layout(model) if layout is None else layout
    if route == "spectral":
        return _check_spectral(model, spec, speed_m_s, duration_s, dt_s, band_hz, limits, layout)
    return _check_time(model, spec, speed_m_s, duration_s, dt_s, weighting, band_hz,
                       summary_only, chunk_samples, limits, system, layout)  # fmt: skip


def _check_plausible(spec: RoadSpec, speed_m_s: float) -> None:
    if speed_m_s > PLAUSIBLE.max_speed_m_s:
        raise ParameterError(
            f"speed {plain(speed_m_s)} m/s is beyond the plausible "
            f"{plain(PLAUSIBLE.max_speed_m_s)} m/s of a wheelchair (is the unit m/s?); "
            "if you mean it: wheelvib ride --force (force=True)"
        )
    why = implausible(spec)
    if why:
        raise ParameterError(f"{why}; if you mean it: wheelvib ride --force (force=True)")


def _check_spectral(model, spec, speed_m_s, duration_s, dt_s, band_hz, limits,
                    layout) -> RidePlan:  # fmt: skip
    if spec.kind not in SPECTRAL_KINDS:
        raise ParameterError(
            "--method spectral is defined for stationary inputs "
            f"({', '.join(SPECTRAL_KINDS)}); "
            f"'{spec.kind}' is a transient or non-stationary input: use --method time"
        )
    T = DEFAULT_DURATION_S if duration_s is None else float(duration_s)
    check_duration(model, speed_m_s, T, layout=layout)
    if spec.kind == "iso8608" and dt_s is not None:
        check_band(band_hz, dt_s)
    cost = spectral_cost(model, spec)
    require_cost(cost, limits, what=f"spectral ride on {spec.text}", hint="use a smaller model")
    return RidePlan(spec, speed_m_s, T, None, cost)


def _check_time(model, spec, speed_m_s, duration_s, dt_s, weighting, band_hz, summary_only,
                chunk_samples, limits, system=None, layout=None) -> RidePlan:  # fmt: skip
    base = ride_time_base(model, spec, speed_m_s, duration_s, dt_s, weighting=weighting,
                          band_hz=band_hz, summary_only=summary_only,
                          chunk_samples=chunk_samples, system=system, layout=layout)  # fmt: skip
    whole = None
    if summary_only and spec.kind == "iso8608" and not _within(base.cost, limits):
        # a random road's whole period beyond the budget: the chirp-z blocks instead
        # (memory bounded by the block, as before task `long`; equal to round-off)
        blocks = ride_time_base(model, spec, speed_m_s, duration_s, dt_s,
                                weighting=weighting, band_hz=band_hz, summary_only=True,
                                chunk_samples=chunk_samples, system=system, layout=layout,
                                whole_max_points=RANDOM_WHOLE_BUDGET_POINTS)  # fmt: skip
        if blocks.cost.memory_bytes < base.cost.memory_bytes:
            base, whole = blocks, RANDOM_WHOLE_BUDGET_POINTS
    require_cost(
        base.cost,
        limits,
        what=f"ride of {base.duration_s:g} s on {spec.text} at dt = {base.dt_s:.4g} s",
        hint=_budget_hint(summary_only, limits),
    )
    return RidePlan(spec, speed_m_s, duration_s, base.dt_s, base.cost, base.notes,
                    base.time_step, ride_duration=base.duration_s,
                    random_whole_max_points=whole)  # fmt: skip


def _within(cost: Cost, limits: Limits | None) -> bool:
    """Whether ``cost`` passes :func:`wheelvib.limits.require_cost` with ``limits``."""
    try:
        require_cost(cost, limits, what="")
    except ParameterError:
        return False
    return True


def check_options(
    model: Model,
    road: str | RoadSpec,
    speed_m_s: float,
    options: RideOptions,
    *,
    system: SystemMatrices | None = None,
    layout: WheelLayout | None = None,
) -> RidePlan:
    """:func:`check_ride` of a ride described by its :class:`RideOptions` (``system``,
    ``layout``: as for :func:`check_ride`)."""
    return check_ride(
        model,
        road,
        speed_m_s,
        options.duration_s,
        options.route,
        options.dt_s,
        weighting=options.weighting,
        band_hz=options.band_hz,
        summary_only=options.summary_only,
        chunk_samples=options.chunk_samples,
        limits=options.limits,
        force=options.force,
        system=system,
        layout=layout,
    )


def ride_options(
    route: str = "time",
    *,
    daily_exposure_s: float | None = None,
    events_per_day: float | None = None,
    bodies: Sequence[str] | None = None,
    band_hz=DEFAULT_BAND_HZ,
    **keywords,
) -> RideOptions:
    """The checked :class:`RideOptions` of :func:`ride`'s keywords (the ones checked
    without the model here; :func:`check_ride` checks the rest)."""
    if daily_exposure_s is not None:
        daily_exposure_s = require_number(daily_exposure_s, "daily exposure", "s", gt=0)
    if events_per_day is not None:
        if route != "time":
            raise ParameterError(
                "events per day count a transient event's record: use the time route"
            )
        events_per_day = require_number(events_per_day, "events per day", "", gt=0)
    return RideOptions(
        route=route,
        daily_exposure_s=daily_exposure_s,
        events_per_day=events_per_day,
        bodies=None if bodies is None else tuple(bodies),
        band_hz=tuple(band_hz),
        **keywords,
    )


def descent_contact(
    spec: RoadSpec, model: Model, options: RideOptions
) -> tuple[RideOptions, str | None]:
    """The contact law of a curb descent: a wheel leaves the edge and falls (issue 22, E5).

    Over a step down of height H the enveloping path of a wheel of radius R
    (:func:`wheelvib.excitation.enveloping.envelope`) rounds the edge and, when H >= R, ends in
    a vertical drop; a linear tyre (the seed paper's, which can pull) then pulls the wheel,
    and the chair, down that edge in one time step. A real wheel is not pulled: it leaves
    the edge and falls under gravity and its suspension until it lands. So a ``drop`` at
    least as deep as the smallest wheel radius rides with the ``unilateral`` law (tyres only
    push; docs/contact.md) unless a law was asked for (``contact=``), and a note says so.
    On the seed paper's chair (``paper13``, casters R = 63.5 mm) a 0.15 m descent at 1 m/s
    gives a seat a_w of 1.37 m/s^2 so, against 6.46 m/s^2 with the pulling linear tyre
    (tests/test_ride.py). Ascents (``curb``) keep the linear law: a wheel rolls up an edge
    lower than its radius, pushed, not pulled.
    """
    if spec.kind != "drop" or options.contact is not None:
        return options, None
    radii = [w.wheel_radius_m for w in model.inputs if w.wheel_radius_m]
    height = float(spec.params["height"])
    if not radii or height < min(radii):
        return options, None
    return replace(options, contact="unilateral"), (
        f"curb descent of {plain(height)} m, not less than the smallest wheel radius "
        f"({plain(min(radii))} m): the wheels leave the edge and fall, so the tyres ride "
        "with the unilateral law (they only push; a linear tyre would pull the chair down "
        "the edge); give contact='linear' (--contact linear) to override"
    )


def prepare(
    checked: RidePlan,
    model: Model,
    options: RideOptions,
    inputs: _InputCache | None = None,
    *,
    system: SystemMatrices | None = None,
    layout: WheelLayout | None = None,
    parts: PreparedModel | None = None,
) -> RidePlan:
    """Prepare a checked plan: the model's parts (assembled system, wheel layout, static
    equilibrium, contact laws and elements, measuring point: ``parts``, if the caller holds
    them, else :func:`~wheelvib.analysis.prepared.prepare_model`), the judged bodies
    (``inputs``: a road-input cache to share; ``system``, ``layout``: earlier keywords,
    read only when ``parts`` is not given and then derived again with the rest)."""
    options, note = descent_contact(checked.spec, model, options)
    if note:
        checked = replace(checked, notes=(*checked.notes, note))
    parts = prepare_model(model, options.contact) if parts is None else parts
    names = parts.system.body_names
    if options.bodies is not None:
        unknown = [b for b in options.bodies if b not in names]
        if unknown or not options.bodies:
            raise ParameterError(
                f"unknown body {unknown[0]!r}; bodies are: {', '.join(names)}"
                if unknown
                else "bodies must name at least one body"
            )
    # pitch DOFs (rad, rad/s^2) get no ISO 2631 verdict: it judges linear accelerations
    # (docs/planar.md); they are simulated and stay in the response
    pitch = set(model.pitch_dofs)
    if options.bodies is not None and pitch.intersection(options.bodies):
        raise ParameterError(
            f"{sorted(pitch.intersection(options.bodies))[0]!r} is a pitch DOF [rad]: ISO "
            "2631-1 judges linear accelerations, so it gets no verdict (its motion is in the "
            "response)"
        )
    if options.route == "spectral" and parts.with_contact:
        raise ParameterError(
            "the spectral route is linear: it cannot apply a unilateral contact law or "
            "cushion bottoming; use --route time (or --contact linear)"
        )
    return replace(
        checked,
        model=model,
        options=options,
        parts=parts,
        system=parts.system,
        layout=parts.layout,
        statics=parts.statics,
        elements=parts.elements,
        contact_laws=dict(parts.contact_laws),
        with_contact=parts.with_contact,
        judged=tuple(
            b for b in names if (options.bodies is None or b in options.bodies) and b not in pitch
        ),
        _inputs=_InputCache() if inputs is None else inputs,
    )


def plan_ride(*args, **keywords) -> RidePlan:
    """The prepared :class:`RidePlan` of a ride: checked (:func:`check_ride`), assembled and
    laid out, ready to :meth:`~RidePlan.run`.

    The parameters are those of :func:`ride` (same names, order and defaults; the signature
    is :data:`PLAN_SIGNATURE`) but for the ``progress`` callback (:meth:`RidePlan.run`
    takes it), the earlier names ``method``, ``integrator`` and the person
    (``body_weight_kg``, ``seated_mass_kg``: scale the model first,
    :func:`wheelvib.model.seat_point.occupant_for_person`).
    """
    given = PLAN_SIGNATURE.bind(*args, **keywords)
    given.apply_defaults()
    k = dict(given.arguments)
    model, road, speed_m_s = k.pop("model"), k.pop("road"), k.pop("speed_m_s")
    return _plan(model, road, speed_m_s, ride_options(**k))  # route and RideOptions fields


def _plan(model: Model, road, speed_m_s, options: RideOptions, inputs=None,
          prepared: dict | None = None) -> RidePlan:  # fmt: skip
    """Plan stage: the model's parts in one call (with the contact law a curb descent
    implies, :func:`descent_contact`; ``prepared``: as :meth:`RidePlan.with_model`'s), the
    checks with them, the prepared plan."""
    spec = parse_road(road) if isinstance(road, str) else road
    law = descent_contact(spec, model, options)[0].contact
    parts = None if prepared is None else prepared.get(law)
    if parts is None:
        parts = prepare_model(model, law)
        if prepared is not None:
            prepared[law] = parts
    checked = check_options(model, spec, speed_m_s, options, system=parts.system,
                            layout=parts.layout)  # fmt: skip
    return prepare(checked, model, options, inputs, parts=parts)


@renamed_keywords(method="route", integrator="scheme")
def ride(
    model: Model,
    road: str | RoadSpec,
    speed_m_s: float = 1.0,
    duration_s: float | None = None,
    seed: int | None = None,
    route: str = "time",
    dt_s: float | None = None,
    daily_exposure_s: float | None = None,
    coherence: str = "isotropic",
    weighting: str = "Wk",
    scheme: str = "average",
    band_hz=DEFAULT_BAND_HZ,
    progress=None,
    summary_only: bool = False,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    *,
    contact: str | None = None,
    limits: Limits | None = DEFAULT_LIMITS,
    force: bool = False,
    events_per_day: float | None = None,
    bodies: Sequence[str] | None = None,
    spectra: bool = False,
    overlap: bool | None = None,
    method: str | None = None,
    integrator: str | None = None,
    body_weight_kg: float | None = None,
    seated_mass_kg: float | None = None,
) -> RideResult:
    """Ride verdict for every body (module docstring).

    Parameters
    ----------
    model : Model
    road : str or RoadSpec
    speed_m_s : float
        > 0.
    duration_s : float, optional
        Default: :func:`default_duration_s`.
    seed : int, optional
        Random road seed.
    route : {"time", "spectral"}
    dt_s : float, optional
        Requested time step (default 1 ms); shortened so that the front-rear delay is a whole
        number of samples (:func:`wheelvib.excitation.wheels.delay_time_step`).
    daily_exposure_s : float, optional
        Daily exposure for the health assessment (default: the ride duration).
    coherence : {"isotropic", "identical", "independent"}
        Left/right tracks of random roads.
    weighting : str
        ISO 2631-1 weighting (Wk: vertical, seat).
    scheme : str
        Newmark scheme of the time route (any name of
        :func:`wheelvib.analysis.newmark.get_scheme`; default average acceleration).
    band_hz : (float, float)
        Temporal band of random roads (default 0.5-80 Hz).
    progress : callable, optional
        ``progress(done, total)`` of the time route (per chunk when streamed, so a caller can
        stop the ride between chunks by raising from it).
    summary_only : bool
        Time route only: stream the ride in chunks (:func:`iter_road_inputs` into
        :func:`wheelvib.analysis.streaming.simulate_stream`) in memory that does not grow
        with the duration, and keep only the metrics; ``inputs`` and ``response`` of the
        result are None; the spectra (:meth:`RideResult.spectra`) are streamed too. The
        figures equal those of the in-memory route (same start,
        :func:`initial_state`, same weighting filter from rest, nothing discarded; tested to
        1e-9 relative). The spectral route holds no record: ``summary_only`` with
        ``method="spectral"`` is refused.
    chunk_samples : int
        Samples per chunk of the summary-only route.
    contact : {"linear", "unilateral"}, optional
        Contact law of every tyre (time route), overriding the model file's ``[contact]``;
        default the model's own. With a unilateral law (or a cushion thickness in the model)
        the time route goes through :mod:`wheelvib.analysis.contact`; the spectral route is
        linear and is refused with a unilateral law.
    limits : Limits or None
        Work budget (:mod:`wheelvib.limits`; default the command line's, the web server
        passes :data:`~wheelvib.limits.SERVER_LIMITS`, None: none). The ride's cost is
        estimated (:func:`wheelvib.excitation.road_spec.record_cost`,
        :func:`~wheelvib.excitation.road_spec.spectral_cost`) and refused beyond it before
        anything is allocated.
    force : bool
        Accept implausible inputs (:data:`wheelvib.limits.PLAUSIBLE`: speed, event sizes,
        amplitudes, profile heights), which are otherwise refused as a likely wrong unit.
    events_per_day : float, optional
        Time route: the ride is one transient event (a curb, a threshold) that happens N
        times a day. Each verdict's daily VDV is then the total VDV of N such events,
        (N VDV^4)^(1/4) (ISO 2631-1:1997 clause 6.3.2), and its daily exposure N times the
        record unless ``daily_exposure_s`` is given
        (:func:`wheelvib.comfort.health.assess_health`), instead of the record scaled to
        the day as if it were stationary.
    bodies : sequence of str, optional
        Judge only these bodies (default: all, in model order); the others are simulated
        but get no verdict, which saves their weighting and metrics.
    spectra : bool
        Streamed time route (``summary_only``): also estimate every body's acceleration PSD
        chunk by chunk (Welch, :class:`wheelvib.analysis.streaming.WelchConsumer`), kept in
        ``RideResult.psd``. Off by default: the fused kernel (:mod:`wheelvib.analysis.fused`)
        then writes every chunk's accelerations and each Welch segment is transformed, which
        adds 0.15-0.2 us of CPU per step, most of a summary ride's cost (on a second core
        with ``overlap``; docs/performance.md, "Spectra and chunks beside the kernel").
        The in-memory route always has its spectra.
    overlap : bool, optional
        Streamed time route (``summary_only``) over more than one chunk: transform the
        spectra of a chunk (with ``spectra``), or weight it and reduce its ISO metrics
        (without), in a thread (:class:`wheelvib.analysis.streaming.Background`) while the
        kernel advances the next, so the two share two cores: the same numbers bit for bit,
        less wall time while a core is free (more CPU time). None (default): the spectra's
        thread on with two or more CPUs, off inside worker processes and when
        ``WHEELVIB_OVERLAP=0`` (:func:`wheelvib.analysis.streaming.default_overlap`); the
        weighting's thread only with True or ``WHEELVIB_OVERLAP=1``
        (:func:`wheelvib.analysis.streaming.weighting_overlap`); docs/rides.md.
    method, integrator : str, optional
        Earlier names of ``route`` and ``scheme`` (still accepted).
    body_weight_kg, seated_mass_kg : float, optional
        The person: a body weight (converted to the seated mass by Dempster's rule) or the
        seated mass itself; the occupant is scaled to it
        (:func:`wheelvib.model.seat_point.occupant_for_person`; ``occupant`` in the JSON).

    The verdict at the ISO 2631-1 measuring point (``RideResult.verdict()``, ``verdict`` in
    the JSON) is judged at the model's seat surface, else bracketed between the seat pan and
    the pelvis (:func:`wheelvib.model.seat_point.seat_point`).

    The model's own ``[unevenness]`` is ridden with every road
    (:func:`wheelvib.excitation.road_spec.road_inputs`; on the spectral route its
    cross-spectral density is added to the road's).
    """
    arguments = locals()  # (a comprehension has its own locals before Python 3.12)
    given = {k: v for k, v in arguments.items() if k in PLAN_SIGNATURE.parameters}
    occupant = None
    if body_weight_kg is not None or seated_mass_kg is not None:
        model, occupant = occupant_for_person(model, body_weight_kg, seated_mass_kg)
    given.update(
        model=model,
        route=method if method is not None else route,
        scheme=integrator if integrator is not None else scheme,
    )
    plan = plan_ride(**given)
    result = plan.run(progress)
    return result if occupant is None else replace(result, occupant=occupant)


#: The parameters of :func:`plan_ride`: those of :func:`ride` but its progress callback, its
#: earlier names and the person (one list of a ride's arguments, not two).
PLAN_SIGNATURE = inspect.Signature(
    [
        p
        for p in inspect.signature(ride).parameters.values()
        if p.name not in ("progress", "method", "integrator", "body_weight_kg", "seated_mass_kg")
    ],
    return_annotation="RidePlan",
)
plan_ride.__signature__ = PLAN_SIGNATURE


# ------------------------------------------------------------------------------ routes
def spectral_route(plan: RidePlan, progress=None) -> RideResult:
    """The spectral route of a prepared plan: the stationary response
    (:func:`wheelvib.analysis.stationary.stationary_response`) and each body's verdict
    (:meth:`~wheelvib.comfort.verdict.BodyVerdict.from_spectrum`)."""
    o, T = plan.options, plan.duration_s
    st = stationary_response(plan.model, plan.system, plan.spec, plan.speed_m_s, T,
                             o.weighting, o.band_hz, o.coherence,
                             layout=plan.layout)  # fmt: skip
    bodies = {
        b: BodyVerdict.from_spectrum(
            float(st.a_w_m_s2[k]),
            T,
            o.weighting,
            daily_exposure_s=o.daily_exposure_s,
            vdv_m_s1_75=None if st.vdv_m_s1_75 is None else float(st.vdv_m_s1_75[k]),
            vdv_kind=st.vdv_kind,
        )
        for k, b in enumerate(plan.system.body_names)
        if b in plan.judged
    }
    return _result(plan, bodies, T, [*plan.notes, *st.notes], route="spectral",
                   dt_s=o.dt_s, spectral=st.spectral, scheme=None)  # fmt: skip


def time_route(plan: RidePlan, progress=None) -> RideResult:
    """The in-memory time route of a prepared plan: the road's inputs, the Newmark response
    (:func:`wheelvib.analysis.transient.simulate`, from :func:`initial_state`) and each
    body's verdict from its record (:meth:`~wheelvib.comfort.verdict.BodyVerdict.
    from_record`)."""
    o = plan.options
    inputs, profile = plan.road_inputs()
    response, start = _simulate_in_memory(plan, inputs, progress)
    peaks = response.summary(0.0)
    bodies = {
        b: BodyVerdict.from_record(
            response.acceleration_m_s2[:, k],
            1.0 / plan.dt_s,
            o.weighting,
            daily_exposure_s=o.daily_exposure_s,
            events_per_day=o.events_per_day,
            route="time",
            response=peaks[b],
        )
        for k, b in enumerate(plan.system.body_names)
        if b in plan.judged
    }
    return _result(plan, bodies, float(inputs.time_s[-1]),
                   [*plan.notes, start, *response.warnings], inputs=inputs,
                   response=response, profile=profile, contact=response.contact)  # fmt: skip


def streamed_route(plan: RidePlan, progress=None) -> RideResult:
    """The time route of a prepared plan streamed chunk by chunk (``summary_only``): the
    same start and verdicts as :func:`time_route` in memory that does not grow with the
    duration (:func:`wheelvib.analysis.streaming.simulate_stream`, or
    :func:`wheelvib.analysis.contact.simulate_contact_stream`), without time histories."""
    o = plan.options
    chunks = plan.road_chunks()
    notes = list(plan.notes)
    if not chunks.constant_memory:
        notes.append(
            f"{plan.spec.kind}: the input record is built in memory and split into chunks "
            "(only the response is streamed)"
        )
    first = next(chunks)
    # the same start as the in-memory route (initial_state)
    x0, v0, start = initial_state(plan.model, plan.system, plan.spec, first.displacement_m[0])
    total = chunks.n_samples
    # the second thread (the spectra's Welch pass, or without spectra the weighting pass)
    # only pays off over several chunks (it starts in about 0.1 ms); the road's chunks are
    # not prefetched (Prefetch): measured, it cost more than the inputs' 0.03 us/step
    # (docs/performance.md, "Spectra and chunks beside the kernel", "Weighting on the
    # second core")
    pick = resolve_overlap if o.spectra else weighting_overlap  # the weighting's: if asked
    overlap = total > first.n_samples and pick(o.overlap)
    description = first.description
    # the first chunk is handed over, not held: kept here it would pin its arena buffer
    # (8 MB, excitation.base.OutputArena) for the whole ride
    source, first = chain([first], chunks), None

    def report(done: int, _total: int) -> None:
        if progress is not None:
            progress(done, total)

    run, target, extra = (
        (
            simulate_contact_stream,
            plan.system,  # with the plan's system and elements (the model is not read)
            {"contact": o.contact, "system": plan.system, "elements": plan.elements},
        )
        if plan.with_contact
        else (simulate_stream, plan.system, {})
    )
    res = run(target, source, o.scheme, consumers=plan.consumers(total),
              x0=x0, v0=v0, f_interest_hz=30.0, progress=report, overlap=overlap,
              **extra)  # fmt: skip
    notes += [start, *res["warnings"]]
    notes.append(
        f"summary only: {res['n_samples']} samples streamed in chunks of {o.chunk_samples}; "
        "no time histories kept"
    )
    bodies = {b: _metric_verdict(plan, res["comfort"][b], res["peaks"][b]) for b in plan.judged}
    return _result(plan, bodies, float(res["duration_s"]), notes, profile=chunks.profile,
                   summary_only=True, description=description,
                   contact=res.get("contact"), psd=res.get("psd"))  # fmt: skip


#: The route of each :attr:`RidePlan.route`.
ROUTE_FUNCTIONS = {"spectral": spectral_route, "time": time_route, "streamed": streamed_route}


def _simulate_in_memory(
    plan: RidePlan, inputs: WheelInputs, progress=None, check: bool = True
) -> tuple[TimeResponse, str]:
    """(response, start note) of the in-memory time route over ``inputs``."""
    x0, v0, start = initial_state(plan.model, plan.system, plan.spec, inputs.displacement_m[0])
    o = plan.options
    if plan.with_contact:  # what simulate() calls for a contact run, with the plan's own parts
        response = simulate_contact(plan.system, inputs, o.scheme, x0=x0, v0=v0,
                                    f_interest_hz=30.0, check=check, progress=progress,
                                    contact=o.contact, system=plan.system,
                                    elements=plan.elements)  # fmt: skip
    else:
        response = simulate(plan.system, inputs, o.scheme, x0=x0, v0=v0, f_interest_hz=30.0,
                            check=check, progress=progress)  # fmt: skip
    return response, start


def _metric_verdict(plan: RidePlan, c: Mapping[str, Any], peaks) -> BodyVerdict:
    """A body's verdict of the streamed route from its streamed metrics."""
    o = plan.options
    return BodyVerdict.from_metrics(
        c["a_w_m_s2"],
        c["vdv_m_s1_75"],
        c["mtvv_m_s2"],
        c["peak_m_s2"],
        c["duration_s"],
        o.weighting,
        daily_exposure_s=o.daily_exposure_s,
        events_per_day=o.events_per_day,
        route="time",
        response=peaks,
    )


def _result(
    plan: RidePlan,
    bodies: dict[str, BodyVerdict],
    duration_s: float,
    notes: list[str],
    *,
    route: str = "time",
    **fields,
) -> RideResult:
    """The :class:`RideResult` of a plan's verdicts (what every route shares)."""
    m, o = plan.model, plan.options
    u = m.unevenness
    if route == "time":
        fields = {"dt_s": plan.dt_s, "scheme": str(o.scheme), "time_step": plan.time_step,
                  "events_per_day": o.events_per_day, **fields}  # fmt: skip
    return RideResult(
        model_name=m.name,
        road=plan.spec,
        route=route,
        speed_m_s=float(plan.speed_m_s),
        duration_s=duration_s,
        seed=o.seed,
        weighting=o.weighting,
        bodies=bodies,
        notes=notes,
        body_names=tuple(plan.system.body_names),
        wheelbase_m=float(plan.layout.wheelbase_m),
        contact_law=dict(plan.contact_laws),
        calibration=m.calibration,
        static_load=plan.statics.static_load,
        seat_point=plan.parts.seat_point,
        occupant=plan.parts.occupant,  # ride() names the body weight it was given
        unevenness=None
        if u is None
        else {
            "gd_n0_m3": u.gd_n0_m3,
            "waviness": u.waviness,
            "coherence": u.coherence,
            "source": u.source,
        },
        **fields,
    )


def _budget_hint(summary_only: bool, limits: Limits | None) -> str:
    if limits is not None and limits.scope == "server":
        return "shorten the ride (a shorter profile or a higher speed) or use the command line"
    if summary_only:
        return "shorten the ride (--duration) or use a larger time step (--dt)"
    return (
        "shorten the ride (--duration), use a larger time step (--dt), or stream it "
        "(--summary-only: constant memory)"
    )
