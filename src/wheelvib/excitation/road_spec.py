"""The road language: ``KIND:PARAMS`` specifications and the wheel inputs they stand for.

Road specifications (``KIND:PARAMS``, parameters ``key=value`` separated by commas, SI units):

============================================  ==================================================
``iso8608:C``                                 ISO 8608 random road, class A-H (geometric-mean
                                              Gd(n0)); or ``iso8608:gd=2.56e-4``; optional
                                              ``w=2`` (waviness)
``bump:height=0.02,length=0.1``               bump; ``shape=halfsine`` (default), ``cosine``,
                                              ``rectangle``; ``at=0.5`` (start, m)
``pothole:depth=0.03,length=0.2``             pothole; ``shape=rectangle`` (default), ``at``
``curb:height=0.05``                          step up; ``at``
``drop:height=0.05``                          step down; ``at``
``threshold:height=0.02,length=0.05``         door threshold; ``shape=rectangle``, ``at``
``joints:width=0.01,spacing=0.3,depth=0.005`` paving joints; ``depth`` defaults to 5 mm (an
                                              assumption, shown as ``assumed``), ``at``;
                                              ``lippage=0.002``: pavers alternately raised
                                              by it (a step up or down at every joint)
``profile:FILE.csv``                          measured profile (``distance_m, height_m``)
``sine:f=3``                                  one sine per wheel at the model's amplitudes and
                                              phases (seed paper Table 2); or
                                              ``amplitude=0.005`` for all wheels
``multisine:f=2+4+8,amplitude=0.002``         sum of sines; ``phases=zero|schroeder``
``sweep:f0=1,f1=20,amplitude=0.005``          swept sine; ``law=log|linear``
``flat``                                      a smooth surface: no road input (only what the
                                              model itself adds, e.g. its unevenness floor)
============================================  ==================================================

Events are positioned from the front wheels' start (x = 0); ``at`` defaults to 0.5 m. A
:class:`RoadSpec` of kind ``profile`` may carry the measured profile itself
(:func:`road_from_profile`, e.g. an upload read from memory) instead of a file name.

:func:`road_inputs` builds the whole record in memory; :func:`iter_road_inputs` the same
record as consecutive chunks, in memory that does not grow with the duration (except
``multisine`` and ``sweep``, which are built in memory and split).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field, replace

import numpy as np

from wheelvib.errors import ParameterError
from wheelvib.excitation import events as ev
from wheelvib.excitation.base import (
    DEFAULT_CHUNK_SAMPLES,
    WheelInputs,
    split_inputs,
    superpose_inputs,
)
from wheelvib.excitation.multisine import (
    MULTISINE_BLOCK_ELEMENTS,
    multisine_inputs,
    swept_sine_inputs,
)
from wheelvib.excitation.roads import (
    DEFAULT_WAVINESS,
    SPLIT_MIN_POINTS,
    RandomProfile,
    class_value_m3,
    fft_workers,
)
from wheelvib.excitation.sines import n_time_samples, sine_chunks, sine_inputs, time_vector
from wheelvib.excitation.wheels import (
    DEFAULT_BAND_HZ,
    RANDOM_BLOCK_MAX_POINTS,
    RANDOM_ROAD_MAX_POINTS,
    RANDOM_WHOLE_MAX_POINTS,
    WheelLayout,
    check_duration,
    event_inputs,
    iso8608_inputs,
    iso8608_profile_for,
    iter_event_inputs,
    iter_measured_inputs,
    iter_random_road_inputs,
    measured_inputs,
    measured_setup,
    random_road_inputs,
    wheel_layout,
)
from wheelvib.io.profiles import MAX_PROFILE_HEIGHT_M, MeasuredProfile, read_profile
from wheelvib.limits import PLAUSIBLE, Cost, frequency_cost, plain, time_route_cost
from wheelvib.model.topology import Model

ROAD_KINDS = (
    "iso8608",
    "bump",
    "pothole",
    "curb",
    "drop",
    "threshold",
    "joints",
    "profile",
    "sine",
    "multisine",
    "sweep",
    "flat",
)
SPECTRAL_KINDS = ("iso8608", "sine", "multisine", "flat")
EVENT_KINDS = ("bump", "pothole", "curb", "drop", "threshold", "joints")

# required and optional keys of each kind
_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "iso8608": ((), ("class", "gd", "w")),
    "bump": (("height", "length"), ("shape", "at")),
    "pothole": (("depth", "length"), ("shape", "at")),
    "curb": (("height",), ("at",)),
    "drop": (("height",), ("at",)),
    "threshold": (("height", "length"), ("shape", "at")),
    "joints": (("width", "spacing"), ("depth", "at", "lippage")),
    "profile": (("file",), ()),
    "sine": (("f",), ("amplitude",)),
    "multisine": (("f", "amplitude"), ("phases",)),
    "sweep": (("f0", "f1", "amplitude"), ("law",)),
    "flat": ((), ()),
}
_TEXT_KEYS = ("class", "shape", "file", "phases", "law")

#: Default ride duration for stationary inputs [s].
DEFAULT_DURATION_S = 60.0
#: Time allowed after the rear wheels leave an event [s].
EVENT_SETTLE_S = 3.0
#: Depth of paving joints when ``joints:`` does not give ``depth=`` [m]: an assumption, shown
#: as such beside every result (``RoadSpec.assumed``).
DEFAULT_JOINT_DEPTH_M = 0.005
#: The large sensitivity of paving joints (issue 22, E4; docs/rides.md).
JOINTS_SENSITIVITY_NOTE = (
    "paving joints: a caster bridges a joint narrower than its contact and dips into it only "
    "by the depth its radius reaches (joint depth {depth:.3g} mm), so the seat's a_w is very "
    "sensitive to the joint width (a 170-fold change between 5 and 40 mm widths was found "
    "in the issue 22 trial): measure the client's joints' width and depth "
    "(joints:width=...,depth=...)"
)


@dataclass(frozen=True)
class RoadSpec:
    """A parsed road specification (module docstring).

    ``profile`` holds the measured profile of a ``profile`` road given in memory
    (:func:`road_from_profile`); otherwise the file named in ``params["file"]`` is read.

    Attributes
    ----------
    kind : str
    params : dict
        Numbers as floats (``f`` of a multisine as a tuple), text values as str.
    text : str
        The specification as given.
    profile : MeasuredProfile or None
        The measured profile of a ``profile`` road given in memory (:func:`road_from_profile`);
        None otherwise.
    """

    kind: str
    params: dict
    text: str
    profile: MeasuredProfile | None = field(default=None, compare=False, repr=False)

    @property
    def is_event(self) -> bool:
        return self.kind in EVENT_KINDS

    @property
    def is_line_spectrum(self) -> bool:
        """Sines and multi-sines: a steady state exists and its spectrum is exact."""
        return self.kind in ("sine", "multisine")

    def measured_profile(
        self,
        *,
        max_height_m: float | None = MAX_PROFILE_HEIGHT_M,
        max_rows: int | None = None,
    ) -> MeasuredProfile:
        """The measured profile of a ``profile`` road: the one carried, or read from the file
        (:func:`~wheelvib.excitation.profiles.read_profile` with ``max_height_m`` and
        ``max_rows``)."""
        if self.kind != "profile":
            raise ParameterError(f"road {self.text!r} is not a measured profile")
        if self.profile is not None:
            return self.profile
        return read_profile(self.params["file"], max_height_m=max_height_m, max_rows=max_rows)

    @property
    def assumed(self) -> dict:
        """The dimensions the specification did not give and the road takes by default,
        e.g. ``{"depth_m": 0.005}`` for ``joints:width=0.01,spacing=0.3``: shown beside a
        ride's result and in its JSON (issue 22, E4)."""
        out = {}
        if self.kind == "joints" and "depth" not in self.params:
            out["depth_m"] = DEFAULT_JOINT_DEPTH_M
        if self.is_event and "at" not in self.params:
            out["at_m"] = 0.5
        return out

    @property
    def notes(self) -> list[str]:
        """What the result is sensitive to, where that is large."""
        if self.kind != "joints":
            return []
        return [
            JOINTS_SENSITIVITY_NOTE.format(
                depth=1e3 * self.params.get("depth", DEFAULT_JOINT_DEPTH_M)
            )
        ]

    def to_dict(self) -> dict:
        return {
            "kind": self.kind,
            "params": dict(self.params),
            "text": self.text,
            "assumed": self.assumed,
            "notes": self.notes,
        }


def road_from_profile(profile: MeasuredProfile) -> RoadSpec:
    """A ``profile`` road that carries ``profile`` in memory (e.g. an upload)."""
    if not isinstance(profile, MeasuredProfile):
        raise ParameterError("road_from_profile needs a MeasuredProfile")
    return RoadSpec("profile", {"file": profile.source}, f"profile:{profile.source}", profile)


def parse_road(spec: str) -> RoadSpec:
    """Parse ``KIND:key=value,...`` (module docstring); errors name the offending part.

    Parameters
    ----------
    spec : str
        The road, ``KIND:key=value,...`` (e.g. ``"iso8608:C"``, ``"bump:height=0.02,length=0.1"``).
    """
    if isinstance(spec, str) and spec.strip().lower() in ("flat", "flat:"):
        return RoadSpec("flat", {}, spec.strip())
    if not isinstance(spec, str) or ":" not in spec:
        raise ParameterError(
            f"road {spec!r} must look like KIND:PARAMS, e.g. 'iso8608:C' or "
            f"'bump:height=0.02,length=0.1'; kinds: {', '.join(ROAD_KINDS)}"
        )
    kind, _, rest = spec.partition(":")
    kind = kind.strip().lower()
    if kind not in _KEYS:
        raise ParameterError(
            f"unknown road kind {kind!r} in {spec!r}; use one of {', '.join(ROAD_KINDS)}"
        )
    params: dict = {}
    if kind == "profile":
        if not rest.strip():
            raise ParameterError(f"road {spec!r}: give the CSV file, e.g. 'profile:road.csv'")
        params["file"] = rest.strip()
        return RoadSpec(kind, params, spec)
    parts = [p.strip() for p in rest.split(",") if p.strip()]
    if kind == "iso8608" and parts and "=" not in parts[0]:
        params["class"] = parts.pop(0).upper()
    required, optional = _KEYS[kind]
    for part in parts:
        key, eq, value = part.partition("=")
        key = key.strip().lower()
        if not eq:
            raise ParameterError(f"road {spec!r}: {part!r} is not key=value")
        if key not in required + optional:
            raise ParameterError(
                f"road {spec!r}: unknown parameter {key!r} for {kind}; allowed: "
                f"{', '.join(required + optional)}"
            )
        value = value.strip()
        if key in params:
            raise ParameterError(
                f"road {spec!r}: parameter {key!r} is given twice (each parameter once)"
            )
        if key in _TEXT_KEYS:
            params[key] = value.upper() if key == "class" else value.lower()
            continue
        try:
            if kind == "multisine" and key == "f":
                params[key] = tuple(float(x) for x in value.split("+"))
            else:
                params[key] = float(value)
        except ValueError:
            raise ParameterError(f"road {spec!r}: {key}={value!r} is not a number") from None
        vals = params[key] if isinstance(params[key], tuple) else (params[key],)
        if not all(math.isfinite(x) for x in vals):
            raise ParameterError(f"road {spec!r}: {key}={value!r} is not finite")
    missing = [k for k in required if k not in params]
    if missing:
        raise ParameterError(f"road {spec!r}: missing parameter {missing[0]!r} for {kind}")
    if kind == "iso8608":
        if ("class" in params) == ("gd" in params):
            raise ParameterError(
                f"road {spec!r}: give a class (A-H) or gd=VALUE (m^3), e.g. 'iso8608:C'"
            )
        if "class" in params:
            class_value_m3(params["class"])
        elif not params["gd"] > 0:
            raise ParameterError(f"road {spec!r}: gd must be > 0 m^3")
    return RoadSpec(kind, params, spec)


def road_event(spec: RoadSpec) -> ev.RoadEvent:
    """The :class:`~wheelvib.excitation.events.RoadEvent` of an event road."""
    if not spec.is_event:
        raise ParameterError(f"road {spec.text!r} is not an event ({', '.join(EVENT_KINDS)})")
    p = spec.params
    at = p.get("at", 0.5)
    if spec.kind == "bump":
        return ev.bump(p["height"], p["length"], p.get("shape", "halfsine"), at)
    if spec.kind == "pothole":
        return ev.pothole(p["depth"], p["length"], p.get("shape", "rectangle"), at)
    if spec.kind == "curb":
        return ev.curb(p["height"], at)
    if spec.kind == "drop":
        return ev.drop(p["height"], at)
    if spec.kind == "threshold":
        return ev.threshold(p["height"], p["length"], p.get("shape", "rectangle"), at)
    return ev.joints(
        p["width"], p["spacing"], p.get("depth", DEFAULT_JOINT_DEPTH_M), at, p.get("lippage", 0.0)
    )


def default_duration_s(
    model: Model, spec: RoadSpec, speed_m_s: float, *, layout: WheelLayout | None = None
) -> float | None:
    """Default ride length: 60 s for stationary inputs, traversal + 3 s for single events,
    the whole profile for measured ones (``None``: decided by the reader; ``layout``: the
    model's :func:`wheel_layout`, if the caller holds it)."""
    if spec.kind == "profile":
        return None
    if spec.is_event and spec.kind != "joints":
        e = road_event(spec)
        lag = float((layout or wheel_layout(model)).lag_m.max(initial=0.0))
        r = max((w.wheel_radius_m or 0.0) for w in model.inputs)
        return (e.extent_m + lag + r) / speed_m_s + EVENT_SETTLE_S
    return DEFAULT_DURATION_S


def road_inputs(
    model: Model,
    spec: RoadSpec | str,
    speed_m_s: float,
    duration_s: float | None,
    dt_s: float,
    seed: int | None = None,
    coherence: str = "isotropic",
    band_hz=DEFAULT_BAND_HZ,
    *,
    layout: WheelLayout | None = None,
    store: RoadInputStore | None = None,
) -> tuple[WheelInputs, RandomProfile | None]:
    """Per-wheel inputs of a road specification (and the random profile, if any), with the
    model's own unevenness (:class:`~wheelvib.model.topology.Unevenness`) added when it has
    one (its seed: :func:`unevenness_seed` of ``seed``; ``layout``: the model's
    :func:`wheel_layout`, if the caller holds it, e.g. a :class:`wheelvib.ride.RidePlan`;
    ``store``: a :class:`RoadInputStore` of rides of this road and speed, whose parts are
    reused where they are the same)."""
    _check_dt(dt_s)
    spec = parse_road(spec) if isinstance(spec, str) else spec
    if store is not None:
        return store.road_inputs(model, spec, speed_m_s, duration_s, dt_s, seed, coherence,
                                 band_hz, layout or wheel_layout(model))  # fmt: skip
    inputs, profile = _road_only_inputs(
        model, spec, speed_m_s, duration_s, dt_s, seed, coherence, band_hz, layout
    )
    u = model.unevenness
    if u is None:
        return inputs, profile
    floor, _ = iso8608_inputs(
        model,
        None,
        speed_m_s,
        float(inputs.time_s[-1]),
        dt_s,
        seed=unevenness_seed(seed),
        gd_n0_m3=u.gd_n0_m3,
        waviness=u.waviness,
        band_hz=band_hz,
        coherence=u.coherence,
        layout=layout,
    )
    return superpose_inputs(inputs, floor, _with_unevenness(inputs.description, u)), profile


class RoadInputStore:
    """The parts of :func:`road_inputs` that a family of rides of one road and speed share
    (issue 24: an optimiser's trial models, :meth:`wheelvib.ride.RidePlan.with_parameters`),
    each built once and reused where what it depends on is unchanged:

    * the road's own inputs (:func:`_road_only_inputs`), per wheels and geometry;
    * the ISO 8608 profile of the model's unevenness, per geometry, waviness and coherence,
      at the first Gd(n0) asked for, g0: another level g is that profile's every line times
      sqrt(g / g0) (the lines' amplitudes are sqrt(2 Gd(n_k) / L), Gd linear in Gd(n0)),
      and so, sampled, its heights and slopes times the same factor, to round-off; at g0
      itself the inputs are :func:`road_inputs`' bit for bit;
    * the profile sampled under each wheel: per track, delay and footprint radius
      (:func:`~wheelvib.excitation.wheels.random_road_inputs`' ``samples``), so a change of
      the caster radius alone samples the rear wheels' series again not at all.

    Entries are kept most recent first, at most :attr:`SIZE` of each kind, and at most
    half of :attr:`MAX_BYTES` of samples and of road inputs each (a long ride's are not kept:
    they would outlive the ride's own arrays; tests/excitation/test_road_input_store.py).
    """

    SIZE = 8
    MAX_BYTES = 64 * 2**20

    def __init__(self) -> None:
        self._road: dict[tuple, tuple[WheelInputs, RandomProfile | None]] = {}
        self._profiles: dict[tuple, tuple[RandomProfile, dict]] = {}

    @staticmethod
    def _keep(entries: dict, key, value) -> None:
        entries.pop(key, None)
        entries[key] = value
        while len(entries) > RoadInputStore.SIZE:
            del entries[next(iter(entries))]

    def road_inputs(self, model, spec, speed_m_s, duration_s, dt_s, seed, coherence, band_hz,
                    layout) -> tuple[WheelInputs, RandomProfile | None]:  # fmt: skip
        """:func:`road_inputs` of ``model`` from the stored parts (module docstring)."""
        band = tuple(float(b) for b in band_hz)
        key = (model.inputs, model.geometry, speed_m_s, duration_s, dt_s, seed, coherence, band)
        got = self._road.get(key)
        if got is None:
            got = _road_only_inputs(model, spec, speed_m_s, duration_s, dt_s, seed, coherence,
                                    band_hz, layout)  # fmt: skip
        self._keep(self._road, key, got)
        total = 0
        for k in reversed(list(self._road)):  # newest first; a long ride's are not kept
            total += 2 * self._road[k][0].displacement_m.nbytes
            if total > self.MAX_BYTES // 2:
                del self._road[k]
        inputs, profile = got
        u = model.unevenness
        if u is None:
            return inputs, profile
        T, u_seed = float(inputs.time_s[-1]), unevenness_seed(seed)
        pkey = (layout.wheelbase_m, layout.track_width_m, speed_m_s, T, dt_s, u_seed,
                u.waviness, u.coherence, band)  # fmt: skip
        floor_profile, samples = self._profiles.get(pkey) or (None, {})
        if floor_profile is None:
            floor_profile = iso8608_profile_for(model, None, speed_m_s, T, dt_s, u_seed,
                                                u.gd_n0_m3, u.waviness, band_hz, u.coherence,
                                                layout=layout)  # fmt: skip
        self._keep(self._profiles, pkey, (floor_profile, samples))
        g0 = floor_profile.gd_n0_m3
        scale = None if u.gd_n0_m3 == g0 else math.sqrt(u.gd_n0_m3 / g0)
        floor = random_road_inputs(model, floor_profile, speed_m_s, T, dt_s, layout=layout,
                                   samples=samples, scale=scale)  # fmt: skip
        self._trim(samples)
        return superpose_inputs(inputs, floor, _with_unevenness(inputs.description, u)), profile

    def _trim(self, samples: dict) -> None:
        """Keep the most recently used samples (last in ``samples``) within the bounds."""
        total, kept = 0, 0
        for k in reversed(list(samples)):
            size = sum(a.nbytes for a in samples[k])
            if total + size > self.MAX_BYTES // 2 or kept >= 2 * self.SIZE:
                del samples[k]
            else:
                total, kept = total + size, kept + 1


def unevenness_seed(seed: int | None) -> int:
    """The random stream of the model's unevenness: distinct from the road's own (a random
    road and the unevenness with the same seed are independent), fixed for a given seed."""
    return int(
        np.random.SeedSequence([0 if seed is None else int(seed), 0x0E7E]).generate_state(1)[0]
    )


def _with_unevenness(description: str, u) -> str:
    return (
        f"{description} + model unevenness (ISO 8608 Gd(n0) = {u.gd_n0_m3:.3g} m^3, "
        f"w = {u.waviness:g})"
    )


def _road_only_inputs(
    model: Model,
    spec: RoadSpec,
    speed_m_s: float,
    duration_s: float | None,
    dt_s: float,
    seed: int | None = None,
    coherence: str = "isotropic",
    band_hz=DEFAULT_BAND_HZ,
    layout: WheelLayout | None = None,
) -> tuple[WheelInputs, RandomProfile | None]:
    """Per-wheel inputs of a road specification (and the random profile, if any)."""
    if duration_s is None:
        duration_s = default_duration_s(model, spec, speed_m_s, layout=layout)
    p = spec.params
    if spec.kind == "iso8608":
        return iso8608_inputs(
            model,
            p.get("class"),
            speed_m_s,
            duration_s,
            dt_s,
            seed=seed,
            gd_n0_m3=p.get("gd"),
            waviness=p.get("w", DEFAULT_WAVINESS),
            band_hz=band_hz,
            coherence=coherence,
            layout=layout,
        )
    if spec.is_event:
        ev_inputs = event_inputs(
            model, [road_event(spec)], speed_m_s, duration_s, dt_s, layout=layout
        )
        return ev_inputs, None
    if spec.kind == "profile":
        prof = spec.measured_profile()
        return measured_inputs(model, prof, speed_m_s, duration_s, dt_s, layout=layout), None
    check_duration(model, speed_m_s, duration_s, layout=layout)
    if spec.kind == "flat":
        return flat_inputs(model, duration_s, dt_s), None
    if spec.kind == "sine":
        amps = None
        if "amplitude" in p:
            amps = [p["amplitude"]] * len(model.inputs)
        return sine_inputs(model, p["f"], duration_s, dt_s, amplitudes_m=amps), None
    if spec.kind == "multisine":
        return (
            multisine_inputs(
                model, p["f"], p["amplitude"], duration_s, dt_s, p.get("phases", "zero")
            ),
            None,
        )
    return (
        swept_sine_inputs(
            model, p["f0"], p["f1"], p["amplitude"], duration_s, dt_s, p.get("law", "log")
        ),
        None,
    )


def flat_inputs(
    model: Model, duration_s: float, dt_s: float, n_samples: int | None = None
) -> WheelInputs:
    """Zero inputs at every wheel (a smooth surface) for ``duration_s``."""
    t = time_vector(duration_s, dt_s) if n_samples is None else dt_s * np.arange(n_samples)
    z = np.zeros((t.size, len(model.inputs)))
    return WheelInputs(t, z, z.copy(), model.input_names, "flat surface (no road input)", dt_s=dt_s)


def _flat_chunks(model: Model, n: int, dt_s: float, chunk_samples: int) -> Iterator[WheelInputs]:
    """Zero inputs, chunk by chunk (the chunking rule of :func:`split_inputs`)."""
    bounds = list(range(0, n, int(chunk_samples))) + [n]
    if len(bounds) > 2 and bounds[-1] - bounds[-2] < 2:
        bounds.pop(-2)
    m = len(model.inputs)
    for k0, k1 in zip(bounds[:-1], bounds[1:], strict=True):
        z = np.zeros((k1 - k0, m))
        yield WheelInputs(
            dt_s * np.arange(k0, k1),
            z,
            z.copy(),
            model.input_names,
            "flat surface (no road input)",
            dt_s=dt_s,
        )


class RoadChunks:
    """Consecutive :class:`WheelInputs` chunks of a ride's road (an iterator), with metadata.

    Attributes
    ----------
    profile : RandomProfile or None
        The random profile (random roads).
    n_samples : int
        Samples of the whole record.
    dt_s : float
    constant_memory : bool
        False for ``multisine`` and ``sweep``, whose record is built in memory and split.
    """

    def __init__(
        self,
        chunks: Iterator[WheelInputs],
        n_samples: int,
        dt_s: float,
        profile: RandomProfile | None = None,
        constant_memory: bool = True,
    ) -> None:
        self._it = iter(chunks)
        self.n_samples = int(n_samples)
        self.dt_s = float(dt_s)
        self.profile = profile
        self.constant_memory = bool(constant_memory)

    def __iter__(self) -> RoadChunks:
        return self

    def __next__(self) -> WheelInputs:
        return next(self._it)


def _check_dt(dt_s: float) -> None:
    """Refuse a time step that is not a finite number > 0 s before anything divides by it."""
    try:
        dt = float(dt_s)
    except (TypeError, ValueError):
        dt = math.nan
    if not (math.isfinite(dt) and dt > 0):
        raise ParameterError(f"dt must be > 0 s, got {dt_s!r}")


def iter_road_inputs(
    model: Model,
    spec_or_road: RoadSpec | str,
    speed_m_s: float,
    duration_s: float | None,
    dt_s: float,
    seed: int | None = None,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    coherence: str = "isotropic",
    band_hz=DEFAULT_BAND_HZ,
    *,
    layout: WheelLayout | None = None,
    whole_max_points: int | None = None,
) -> RoadChunks:
    """:func:`road_inputs` as an iterator of consecutive chunks of ``chunk_samples`` samples
    (see :func:`_iter_road_only_inputs`), the model's unevenness added chunk by chunk
    (``layout`` as for :func:`road_inputs`; ``whole_max_points``: a random road's
    whole-period bound, as for :func:`wheelvib.excitation.wheels.iter_random_road_inputs`)."""
    _check_dt(dt_s)
    road = _iter_road_only_inputs(
        model, spec_or_road, speed_m_s, duration_s, dt_s, seed, chunk_samples, coherence,
        band_hz, layout, whole_max_points,
    )  # fmt: skip
    u = model.unevenness
    if u is None:
        return road
    duration = (road.n_samples - 1) * road.dt_s
    profile = iso8608_profile_for(
        model, None, float(speed_m_s), duration, dt_s, unevenness_seed(seed), u.gd_n0_m3,
        u.waviness, band_hz, u.coherence, layout=layout,
    )  # fmt: skip
    floor = iter_random_road_inputs(
        model, profile, speed_m_s, duration, dt_s, chunk_samples, layout=layout,
        whole_max_points=whole_max_points,
    )  # fmt: skip
    chunks = (
        superpose_inputs(a, b, _with_unevenness(a.description, u))
        for a, b in zip(road, floor, strict=True)
    )
    return RoadChunks(chunks, road.n_samples, road.dt_s, road.profile, road.constant_memory)


def _iter_road_only_inputs(
    model: Model,
    spec_or_road: RoadSpec | str,
    speed_m_s: float,
    duration_s: float | None,
    dt_s: float,
    seed: int | None = None,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    coherence: str = "isotropic",
    band_hz=DEFAULT_BAND_HZ,
    layout: WheelLayout | None = None,
    whole_max_points: int | None = None,
) -> RoadChunks:
    """:func:`road_inputs` as an iterator of consecutive chunks of ``chunk_samples`` samples.

    Memory does not grow with the duration: random roads keep only the band's line spectrum
    (:class:`RandomProfile`) and evaluate the series block by block (chirp-z transform) --
    a period of at most ``RANDOM_WHOLE_MAX_POINTS`` grid points (70 min at 1 m/s and 1 kHz;
    about 100 bytes a point) is evaluated whole, once, as in memory --, events and
    measured profiles build the fine grid and the wheel envelopes per chunk with a halo of
    one wheel radius, sines are evaluated per chunk. The concatenated chunks equal
    :func:`road_inputs` bit for bit for events, measured profiles, sines and random roads
    of a whole-evaluated period, and to round-off (about 1e-15 of the r.m.s. height) for
    longer random roads (tested). ``multisine`` and ``sweep``
    are built in memory and split (``constant_memory`` False).
    """
    spec = parse_road(spec_or_road) if isinstance(spec_or_road, str) else spec_or_road
    if duration_s is None:
        duration_s = default_duration_s(model, spec, speed_m_s, layout=layout)
    p = spec.params
    if spec.kind == "iso8608":
        profile = iso8608_profile_for(
            model,
            p.get("class"),
            float(speed_m_s),
            duration_s,
            dt_s,
            seed,
            p.get("gd"),
            p.get("w", DEFAULT_WAVINESS),
            band_hz,
            coherence,
            layout=layout,
        )
        chunks = iter_random_road_inputs(
            model, profile, speed_m_s, duration_s, dt_s, chunk_samples, layout=layout,
            whole_max_points=whole_max_points,
        )  # fmt: skip
        return RoadChunks(chunks, n_time_samples(duration_s, dt_s), dt_s, profile)
    if spec.is_event:
        chunks = iter_event_inputs(
            model, [road_event(spec)], speed_m_s, duration_s, dt_s, chunk_samples, layout=layout
        )
        return RoadChunks(chunks, n_time_samples(duration_s, dt_s), dt_s)
    if spec.kind == "profile":
        prof = spec.measured_profile()
        _, duration_s, _, _ = measured_setup(
            model, prof, speed_m_s, duration_s, dt_s, layout=layout
        )
        chunks = iter_measured_inputs(
            model, prof, speed_m_s, duration_s, dt_s, chunk_samples, layout=layout
        )
        return RoadChunks(chunks, n_time_samples(duration_s, dt_s), dt_s)
    check_duration(model, speed_m_s, duration_s, layout=layout)
    n = n_time_samples(duration_s, dt_s)
    if spec.kind == "flat":
        return RoadChunks(_flat_chunks(model, n, dt_s, chunk_samples), n, dt_s)
    if spec.kind == "sine":
        amps = [p["amplitude"]] * len(model.inputs) if "amplitude" in p else None
        chunks = sine_chunks(model, p["f"], duration_s, dt_s, chunk_samples, amplitudes_m=amps)
        return RoadChunks(chunks, n, dt_s)
    inputs, _ = road_inputs(model, spec, speed_m_s, duration_s, dt_s, seed, coherence, band_hz)
    return RoadChunks(split_inputs(inputs, chunk_samples), n, dt_s, constant_memory=False)


# ------------------------------------------------------------------ plausibility and cost
#: Parameters of each kind checked against :data:`wheelvib.limits.PLAUSIBLE`:
#: (key, "size" | "length" | "amplitude").
_PLAUSIBLE_KEYS: dict[str, tuple[tuple[str, str], ...]] = {
    "bump": (("height", "size"), ("length", "length")),
    "pothole": (("depth", "size"), ("length", "length")),
    "curb": (("height", "size"),),
    "drop": (("height", "size"),),
    "threshold": (("height", "size"), ("length", "length")),
    "joints": (("width", "size"), ("depth", "size"), ("spacing", "length"), ("lippage", "size")),
    "sine": (("amplitude", "amplitude"),),
    "multisine": (("amplitude", "amplitude"),),
    "sweep": (("amplitude", "amplitude"),),
}


def implausible(spec: RoadSpec) -> str | None:
    """Why ``spec`` is implausible (a wrong unit or a typing slip), or None.

    Event heights, depths and widths are checked against
    ``PLAUSIBLE.max_event_size_m``, lengths and spacings against
    ``PLAUSIBLE.max_event_length_m``, input amplitudes against ``PLAUSIBLE.max_amplitude_m``
    (:class:`wheelvib.limits.Plausibility` gives the reasons for each bound).
    """
    bound = {
        "size": (PLAUSIBLE.max_event_size_m, "a wheelchair wheel cannot roll over it"),
        "length": (PLAUSIBLE.max_event_length_m, "longer features are roads, not events"),
        "amplitude": (PLAUSIBLE.max_amplitude_m, "amplitudes are in metres"),
    }
    gd = spec.params.get("gd") if spec.kind == "iso8608" else None
    if gd is not None and gd > PLAUSIBLE.max_gd_m3:
        return (
            f"road {spec.text!r}: gd={plain(gd)} m^3 is beyond the plausible "
            f"{plain(PLAUSIBLE.max_gd_m3)} m^3 (ISO 8608:2016 Table 1: the roughest class, H, "
            "starts at 1.31e-1 m^3, geometric mean 2.62e-1 m^3; is the unit right?)"
        )
    for key, what in _PLAUSIBLE_KEYS.get(spec.kind, ()):
        if key not in spec.params:
            continue
        v = spec.params[key]
        limit, why = bound[what]
        if spec.kind == "drop" and what == "size":
            # a descent is never rolled over: the wheel leaves the edge and falls (issue 22)
            why = "a descent that deep is a fall from a height, not a curb"
        if v > limit:  # negative values are the event's own error ("must be > 0")
            return (
                f"road {spec.text!r}: {key}={plain(v)} m is beyond the plausible "
                f"{plain(limit)} m ({why}; is the unit right?)"
            )
    return None


def ride_duration_s(
    model: Model,
    spec: RoadSpec,
    speed_m_s: float,
    duration_s: float | None,
    dt_s: float,
    *,
    layout: WheelLayout | None = None,
) -> float:
    """The duration a ride will have: ``duration_s``, or the default of the road
    (:func:`default_duration_s`; for a measured profile, the time for the front wheels to
    reach its end)."""
    if duration_s is not None:
        return float(duration_s)
    if spec.kind == "profile":
        _, d, _, _ = measured_setup(
            model, spec.measured_profile(), speed_m_s, None, dt_s, layout=layout
        )
        return float(d)
    return float(default_duration_s(model, spec, speed_m_s, layout=layout))


def time_route_record(
    model: Model,
    spec: RoadSpec,
    speed_m_s: float,
    duration_s: float | None,
    dt_s: float,
    *,
    summary_only: bool = False,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    layout: WheelLayout | None = None,
    whole_max_points: int | None = None,
) -> tuple[float, Cost]:
    """(:func:`ride_duration_s`, :func:`record_cost`) of a time-route ride at step ``dt_s``:
    its duration and the estimate of its record, in one call.

    Parameters
    ----------
    summary_only, chunk_samples : optional
        As for :func:`record_cost`.
    layout : WheelLayout, optional
        The model's :func:`wheel_layout`, if the caller holds it (not derived again).
    whole_max_points : int, optional
        A random road's whole-period bound (:func:`record_cost`).
    """
    T = ride_duration_s(model, spec, speed_m_s, duration_s, dt_s, layout=layout)
    cost = record_cost(model, spec, speed_m_s, T, dt_s, summary_only=summary_only,
                       chunk_samples=chunk_samples, layout=layout,
                       whole_max_points=whole_max_points)  # fmt: skip
    return T, cost


def _random_road_cost(model, n_t, m, speed_m_s, dt_s, summary_only, layout,
                      whole_max_points) -> tuple[float, float]:  # fmt: skip
    """(points, bytes a point) a random road of ``n_t`` samples holds (:func:`record_cost`)."""
    lag = float((layout or wheel_layout(model)).lag_m.max(initial=0.0))
    points = min(n_t + lag / (speed_m_s * dt_s) + 1, RANDOM_ROAD_MAX_POINTS)
    lines = (DEFAULT_BAND_HZ[1] - DEFAULT_BAND_HZ[0]) * points * dt_s
    bound = RANDOM_WHOLE_MAX_POINTS if whole_max_points is None else whole_max_points
    if summary_only and points > bound:
        block = min(RANDOM_BLOCK_MAX_POINTS, max(2**16, lines / 2))
        return lines + block, 8 * 16.0
    if summary_only:
        # the whole period streamed (wheels._whole_period_columns): every input's height
        # and slope columns of the period (2 m doubles a point: the chunks' memory) and
        # the line spectra (the road, its footprints, a request's lines, the draws).
        # One transform of the period (at most SPLIT_MIN_POINTS): its two-row work array
        # (16 bytes a point) and pocketfft's own buffer and plan (36: resident, not
        # traced), five spectra; default model traced 94 bytes a point, resident 128,
        # this 129. Split into D transforms (longer periods, roads._sample_into_split,
        # every residue of a request in one call since task ``hour``): the (2, D, M/2+1)
        # work array (about 16 bytes a point), the D residues' phase factors (about 8 at
        # D = 6) and one request's lines: traced 103 at 10-60 min (125 at 2.5 ms),
        # resident 100 at 35-60 min, within the 24 + 12 spectra below (117 at 1 ms, 163
        # at 2.5 ms; docs/performance.md, "Long random rides (`long`)", "The hour's
        # inputs (`hour`)")
        spectrum = 2 * 16.0 * lines / max(points, 1)
        # every FFT thread beyond the first holds its own work array and phase factors
        # (29-32 bytes a point measured by the review of ``hour``)
        threads = 32.0 * (fft_workers() - 1)
        if points > SPLIT_MIN_POINTS:
            # (with a margin found by the review: at coarser steps the split has fewer
            # sub-transforms (D = 2 at 2.5 ms: 8 x 6 / D bytes of work) and more wheel
            # groups hold more spectra; traced up to 138 against 134 before)
            return points, 2 * m * 8.0 + 24.0 + 12 * spectrum + threads
        return points, 2 * m * 8.0 + 16.0 + 36.0 + 5 * spectrum + threads
    return points, 4 * 2 * 8.0 + 2 * 16.0 * lines / max(points, 1)


def record_cost(
    model: Model,
    spec: RoadSpec,
    speed_m_s: float,
    duration_s: float,
    dt_s: float,
    *,
    summary_only: bool = False,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    layout: WheelLayout | None = None,
    whole_max_points: int | None = None,
) -> Cost:
    """Estimated cost of the time route of a ride (:class:`wheelvib.limits.Cost`), before
    anything is allocated (``layout``: the model's :func:`wheel_layout`, if the caller
    holds it).

    The record: ``n = duration / dt + 1`` samples of every body and input
    (:func:`wheelvib.limits.time_route_cost`); events and measured profiles add their fine
    spatial grid (``m = ceil(v dt / dx)`` points per sample, dx = min(0.5 mm, R / 50) as in
    :func:`wheelvib.excitation.wheels.spatial_inputs`, about 10 arrays); random roads their
    profile (4 arrays per track and delay group of the period, at most
    ``RANDOM_ROAD_MAX_POINTS`` points) and its line spectrum (about 80 lines per second of
    the 0.5-80 Hz band, complex, both tracks, and the chirp-z work arrays when streamed a
    period longer than ``RANDOM_WHOLE_MAX_POINTS``, or ``whole_max_points`` if given; a
    shorter one is evaluated whole).
    """
    n_t = n_time_samples(duration_s, dt_s)
    n, m = len(model.bodies), len(model.inputs)
    held = min(n_t, chunk_samples) if summary_only else n_t
    extra_points, per_point = 0.0, 10 * 8.0
    if spec.is_event or spec.kind == "profile":
        radii = [w.wheel_radius_m for w in model.inputs if w.wheel_radius_m]
        dx = min([5e-4] + [r / 50.0 for r in radii])
        extra_points = held * max(1, math.ceil(speed_m_s * dt_s / dx - 1e-9))
    elif spec.kind == "iso8608":
        extra_points, per_point = _random_road_cost(
            model, n_t, m, speed_m_s, dt_s, summary_only, layout, whole_max_points
        )
    elif spec.kind in ("multisine", "sweep"):
        extra_points, per_point = n_t, (1 + 2 * m) * 8.0  # built in memory and split
    if model.unevenness is not None:
        # the model's own unevenness is a second random road over the ride (its floor,
        # iter_road_inputs), held as the road itself is: its bytes added (found by the
        # review of task ``hour``: a herl2014 preset's server ride went over its budget)
        floor_points, floor_per_point = _random_road_cost(
            model, n_t, m, speed_m_s, dt_s, summary_only, layout, whole_max_points
        )
        extra_bytes = extra_points * per_point + floor_points * floor_per_point
        extra_points, per_point = 1.0, extra_bytes
    cost = time_route_cost(
        n_t,
        n,
        m,
        streamed=summary_only,
        chunk_samples=chunk_samples,
        extra_points=extra_points,
        extra_bytes_per_point=per_point,
    )
    if spec.kind == "multisine":
        # every line is a sine and a cosine at every sample (built in blocks of
        # MULTISINE_BLOCK_ELEMENTS, so memory does not grow with the lines)
        lines = len(np.atleast_1d(spec.params.get("f", 1)))
        cost = replace(
            cost,
            line_samples=float(lines) * n_t,
            memory_bytes=cost.memory_bytes + 3 * 8.0 * min(MULTISINE_BLOCK_ELEMENTS, lines * n_t),
            description=f"{cost.description}; {plain(lines)} multi-sine lines",
        )
    return cost


def spectral_cost(model: Model, spec: RoadSpec, n_frequencies: int = 4000) -> Cost:
    """Estimated cost of the spectral route: dense solves at the integration grid's
    ``n_frequencies`` (random roads; :func:`wheelvib.analysis.random_response.road_response`)
    or at the lines of a (multi)sine."""
    nf = n_frequencies if spec.kind == "iso8608" else len(np.atleast_1d(spec.params.get("f", 1)))
    return frequency_cost(nf, len(model.bodies), len(model.inputs), batch=nf)
