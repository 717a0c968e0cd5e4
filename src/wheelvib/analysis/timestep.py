"""Time-step advice for Newmark integration: the paper's rule, true stability and accuracy.

The seed paper (eqs. 5-7) picks dt = 1/(alpha f_max) with alpha = 2 from the highest natural
frequency f_max. With the linear-acceleration scheme (beta = 1/6, gamma = 1/2) that gives
Omega = omega_max dt = pi, just under the stability limit Omega_crit = sqrt(12) = 3.46, and a
period error of about 20 % in the highest mode (and about 8 % at 30 Hz for the paper's model).
Stability alone is not accuracy. This module reports

* the paper's dt (eq. 7),
* the exact stability limit of the scheme (Omega_crit = 1/sqrt(gamma/2 - beta), or none when
  2 beta >= gamma >= 1/2), checked on the damped MDOF system by the spectral radius of the
  recurrence matrix,
* an accuracy limit: the largest dt whose relative period error at the highest frequency of
  interest stays below a tolerance (1 % by default).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from wheelvib.analysis.modal import as_system, undamped_modes
from wheelvib.analysis.newmark import (
    NewmarkScheme,
    get_scheme,
    recurrence_matrices,
    spectral_radius,
)
from wheelvib.comfort.weighting import min_sample_rate_hz
from wheelvib.errors import ParameterError, TimeStepError
from wheelvib.excitation.base import DEFAULT_CHUNK_SAMPLES
from wheelvib.excitation.events import shortest_piece_m
from wheelvib.excitation.road_spec import RoadSpec, road_event, time_route_record
from wheelvib.excitation.wheels import (
    DEFAULT_BAND_HZ,
    RANDOM_ROAD_MAX_POINTS,
    WheelLayout,
    check_band,
    delay_time_step,
    wheel_layout,
)
from wheelvib.limits import Cost, plain, require_number
from wheelvib.model.assembly import SystemMatrices
from wheelvib.model.topology import Model


def paper_time_step(
    model_or_system: Model | SystemMatrices, alpha: float = 2.0
) -> tuple[float, float]:
    """The seed paper's time step, eqs. (5)-(7): dt = 1 / (alpha f_max).

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
        The model, or its assembled matrices (seed paper eqs. 34-60).
    alpha : float
        The factor of eq. (7), dt = 1 / (alpha f_max). 2 is the paper's value: omega_max dt = pi, a
        period error of about 20 % at f_max (README, Errata); :func:`advise_time_step` gives a
        usable dt.

    Returns
    -------
    dt_s : float
    f_max_hz : float
        Highest undamped natural frequency (eq. 6).
    """
    modes = undamped_modes(model_or_system)
    f_max = float(modes.natural_frequencies_hz.max())
    return 1.0 / (alpha * f_max), f_max


def sdof_amplification(
    omega_dt: float, method: str | NewmarkScheme = "average", zeta: float = 0.0
) -> np.ndarray:
    """2x2 amplification matrix of the scheme for an SDOF with omega = 1 rad/s."""
    A, _, _ = recurrence_matrices(
        np.array([[1.0]]), np.array([[2.0 * zeta]]), np.array([[1.0]]), omega_dt, method
    )
    return A


def period_elongation(omega_dt: float, method: str | NewmarkScheme = "average") -> float:
    """Relative period error (T_numerical / T - 1) of the undamped SDOF at Omega = omega dt.

    For the average-acceleration scheme this equals Omega / (2 arctan(Omega/2)) - 1 (exact).
    Returns ``inf`` where the scheme has no oscillatory solution (Omega beyond the limit).
    """
    lam = np.linalg.eigvals(sdof_amplification(omega_dt, method))
    lam = lam[np.argmax(lam.imag)]
    if abs(lam.imag) < 1e-14 or np.abs(lam) > 1 + 1e-12:
        return float("inf")
    return float(omega_dt / abs(np.angle(lam)) - 1.0)


def numerical_damping_ratio(omega_dt: float, method: str | NewmarkScheme = "average") -> float:
    """Algorithmic damping ratio -ln|lambda| / arg(lambda) of the undamped SDOF."""
    lam = np.linalg.eigvals(sdof_amplification(omega_dt, method))
    lam = lam[np.argmax(lam.imag)]
    if abs(lam.imag) < 1e-14:
        return float("inf")
    return float(-math.log(abs(lam)) / abs(np.angle(lam)))


def max_omega_dt_for_period_error(
    method: str | NewmarkScheme = "average", tolerance: float = 0.01
) -> float:
    """Largest Omega = omega dt whose period error is <= ``tolerance`` (bisection)."""
    lo, hi = 1e-6, 3.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if period_elongation(mid, method) <= tolerance:
            lo = mid
        else:
            hi = mid
    return lo


@dataclass(frozen=True)
class TimeStepAdvice:
    """Time-step advice for one model and one scheme.

    Attributes
    ----------
    scheme : NewmarkScheme
    f_max_hz : float
        Highest undamped natural frequency of the model (seed paper eq. 6).
    paper_dt_s : float
        dt of seed paper eq. (7) with alpha = 2.
    paper_omega_dt : float
        omega_max * paper_dt_s (= pi for alpha = 2).
    stability_dt_s : float
        Largest stable dt for the highest mode (``inf`` if unconditionally stable).
    accuracy_dt_s : float
        Largest dt keeping the period error <= ``period_error_tolerance`` at
        ``f_interest_hz``.
    recommended_dt_s : float
        min(stability, accuracy), rounded down to 3 significant figures.
    f_interest_hz : float
    period_error_tolerance : float
    paper_period_error_at_f_max : float
        Relative period error of the highest mode with the paper's dt.
    paper_period_error_at_interest : float
    """

    scheme: NewmarkScheme
    f_max_hz: float
    paper_dt_s: float
    paper_omega_dt: float
    stability_dt_s: float
    accuracy_dt_s: float
    recommended_dt_s: float
    f_interest_hz: float
    period_error_tolerance: float
    paper_period_error_at_f_max: float
    paper_period_error_at_interest: float

    def to_dict(self) -> dict:
        return {
            "method": self.scheme.name,
            "beta": self.scheme.beta,
            "gamma": self.scheme.gamma,
            "alpha": self.scheme.alpha,
            "f_max_hz": self.f_max_hz,
            "paper_dt_s": self.paper_dt_s,
            "paper_omega_dt": self.paper_omega_dt,
            "stability_dt_s": self.stability_dt_s,
            "accuracy_dt_s": self.accuracy_dt_s,
            "recommended_dt_s": self.recommended_dt_s,
            "f_interest_hz": self.f_interest_hz,
            "period_error_tolerance": self.period_error_tolerance,
            "paper_period_error_at_f_max": self.paper_period_error_at_f_max,
            "paper_period_error_at_interest": self.paper_period_error_at_interest,
        }


def _round_down(x: float, digits: int = 3) -> float:
    if not math.isfinite(x) or x <= 0:
        return x
    e = math.floor(math.log10(x)) - digits + 1
    return float(round(math.floor(x / 10**e) * 10**e, -e + 2))


def _check_accuracy_target(f_interest_hz: float, period_error: float) -> None:
    """A frequency of interest > 0 Hz and a period-error tolerance in (0, 0.5]: beyond 50 %
    a "period" is no longer tracked (the bisection of
    :func:`max_omega_dt_for_period_error` spans Omega < 3)."""
    require_number(f_interest_hz, "frequency of interest (--f-interest)", "Hz", gt=0)
    require_number(period_error, "period-error tolerance (--period-error)", gt=0, le=0.5)


def advise_time_step(
    model_or_system: Model | SystemMatrices,
    method: str | NewmarkScheme = "average",
    f_interest_hz: float = 30.0,
    period_error: float = 0.01,
) -> TimeStepAdvice:
    """Advise a time step: paper rule vs stability vs accuracy.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
    method : str or NewmarkScheme
    f_interest_hz : float
        Highest frequency whose response must be accurate [Hz] (30 Hz: the paper's band
        and the top of the ISO 2631-1 health/comfort range of interest for seats).
    period_error : float
        Tolerated relative period error at ``f_interest_hz``.
    """
    _check_accuracy_target(f_interest_hz, period_error)
    s = get_scheme(method)
    system = as_system(model_or_system)
    paper_dt, f_max = paper_time_step(system)
    w_max = 2 * math.pi * f_max
    crit = s.critical_omega_dt
    stability_dt = float(crit / w_max) if math.isfinite(crit) else float("inf")
    omega_ok = max_omega_dt_for_period_error(s, period_error)
    accuracy_dt = omega_ok / (2 * math.pi * f_interest_hz)
    rec = _round_down(min(stability_dt * 0.9, accuracy_dt))
    return TimeStepAdvice(
        scheme=s,
        f_max_hz=f_max,
        paper_dt_s=paper_dt,
        paper_omega_dt=w_max * paper_dt,
        stability_dt_s=stability_dt,
        accuracy_dt_s=accuracy_dt,
        recommended_dt_s=rec,
        f_interest_hz=f_interest_hz,
        period_error_tolerance=period_error,
        paper_period_error_at_f_max=period_elongation(w_max * paper_dt, s),
        paper_period_error_at_interest=period_elongation(2 * math.pi * f_interest_hz * paper_dt, s),
    )


def check_time_step(
    model_or_system: Model | SystemMatrices,
    dt: float,
    method: str | NewmarkScheme = "average",
    f_interest_hz: float = 30.0,
    period_error: float = 0.01,
) -> list[str]:
    """Check ``dt``: raise if unstable, return warnings if inaccurate.

    Stability is checked exactly, on the damped MDOF system, by the spectral radius of the
    recurrence matrix (must be <= 1), unless the scheme is unconditionally stable
    (2 beta >= gamma >= 1/2, HHT with -1/3 <= alpha <= 0), which it is for every dt on the
    symmetric positive semi-definite M, C, K of a model of springs and dampers with
    non-negative values (Hughes, *The Finite Element Method*, 2000, section 9.1); accuracy by
    the period error at ``f_interest_hz``.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
        The model, or its assembled matrices (seed paper eqs. 34-60).
    dt : float
        The time step [s].
    method : str or NewmarkScheme
        The Newmark scheme (``average``, ``linear``, ``fox-goodwin``, ``hht``, ``hht:ALPHA``,
        ``newmark:BETA,GAMMA``; :func:`get_scheme`).
    f_interest_hz : float
        Highest frequency of interest [Hz], for the accuracy (period error) check.
    period_error : float
        Tolerated relative period error at ``f_interest_hz`` (0.01: 1 %).

    Raises
    ------
    TimeStepError
        If ``dt`` is not positive or the scheme is unstable at this ``dt``.
    """
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
        raise TimeStepError(f"dt must be a positive number of seconds, got {plain(dt)}")
    _check_accuracy_target(f_interest_hz, period_error)
    s = get_scheme(method)
    system = as_system(model_or_system)
    rho = (
        0.0
        if s.unconditionally_stable
        else spectral_radius(system.mass, system.damping, system.stiffness, dt, s)
    )
    if rho > 1.0 + 1e-9:
        _, f_max = paper_time_step(system)
        crit = s.critical_omega_dt
        limit = crit / (2 * math.pi * f_max)
        raise TimeStepError(
            f"dt = {dt:g} s is unstable for the {s.name} scheme (beta = {s.beta:g}, "
            f"gamma = {s.gamma:g}): spectral radius {rho:.6g} > 1; the highest mode "
            f"({f_max:.4g} Hz) needs dt < {limit:.4g} s (Omega_crit = {crit:.4g})"
        )
    warnings: list[str] = []
    _, f_top = paper_time_step(system)
    omega_top = 2 * math.pi * f_top * dt
    if omega_top > math.pi:
        warnings.append(
            f"dt = {dt:g} s does not resolve the highest mode ({f_top:.4g} Hz, omega dt = "
            f"{omega_top:.3g} > pi): the response of the bodies that mode moves (their "
            "accelerations above all) is not accurate"
            + (
                "; with this scheme it is not damped out either — use hht, or "
                if s.alpha == 0.0 and abs(s.gamma - 0.5) < 1e-12
                else "; use "
            )
            + f"dt <= {math.pi / (2 * math.pi * f_top):.3g} s to resolve it"
        )
    err = period_elongation(2 * math.pi * f_interest_hz * dt, s)
    if err > period_error:
        adv = advise_time_step(system, s, f_interest_hz, period_error)
        warnings.append(
            f"dt = {dt:g} s is inaccurate: period error {100 * err:.3g} % at "
            f"{f_interest_hz:g} Hz (tolerance {100 * period_error:g} %); use dt <= "
            f"{adv.accuracy_dt_s:.3g} s"
        )
    return warnings


# ------------------------------------------------------------ the default step of a ride
#: The time route's default step [s] on stationary roads (sines, random roads, profiles).
DEFAULT_RIDE_DT_S = 1e-3
#: Steps per period of the highest natural frequency on a road with vertical edges.
EDGE_STEPS_PER_PERIOD = 12
#: Samples across the shortest level piece between two edges (a joint's width).
EDGE_SAMPLES_PER_PIECE = 40
#: The default step is DEFAULT_RIDE_DT_S / k for the smallest k of these that meets both
#: rules (round steps: 1, 0.5, 0.25, 0.2, 0.1, 0.05 ms), never below the last.
_DIVISORS = (1, 2, 4, 5, 10, 20)


@dataclass(frozen=True)
class RideTimeStep:
    """The time step a ride uses when none is given, and why (ride JSON ``time_step``).

    Attributes
    ----------
    dt_s : float
        The step requested of the ride (before the front-rear delay shortens it to a whole
        number of samples).
    default_dt_s : float
        The stationary-road default (1 ms).
    given : bool
        True if the user gave the step (then ``reason`` says so).
    f_max_hz : float or None
        Highest undamped natural frequency (roads with vertical edges only).
    shortest_piece_m : float or None
        Shortest level piece between two edges [m] (``inf`` for a single step).
    reason : str
    """

    dt_s: float
    default_dt_s: float
    given: bool
    f_max_hz: float | None
    shortest_piece_m: float | None
    reason: str

    def to_dict(self) -> dict:
        return {
            "dt_s": self.dt_s,
            "default_dt_s": self.default_dt_s,
            "given": self.given,
            "f_max_hz": self.f_max_hz,
            "shortest_piece_m": (
                None
                if self.shortest_piece_m is None or not math.isfinite(self.shortest_piece_m)
                else self.shortest_piece_m
            ),
            "reason": self.reason,
        }


def ride_time_step(
    model: Model,
    spec: RoadSpec,
    speed_m_s: float,
    dt_s: float | None = None,
    *,
    system: SystemMatrices | None = None,
) -> RideTimeStep:
    """The time step of a time-route ride: ``dt_s`` if given, else a default chosen from the
    road's features (docs/contact.md, "Time step over edges").

    On stationary roads (sines, random roads, measured profiles, smooth events) the default
    is 1 ms. A road with vertical edges (curbs, drops, joints, rectangular bumps, potholes,
    thresholds) strikes the wheels with a kink of their path (a jump of y0') at every edge
    and at the middle of every bridged joint, which excites every mode of the chair up to
    the highest, the wheel hop, and switches the contact. There the default is the largest
    of 1, 0.5, 0.25, 0.2, 0.1, 0.05 ms that

    * resolves the highest natural frequency f_max with :data:`EDGE_STEPS_PER_PERIOD`
      steps (omega dt <= pi / 6: period error 2.3 % in that mode, under 0.1 % at 30 Hz),
    * and crosses the shortest level piece l (a joint's width) in at least
      :data:`EDGE_SAMPLES_PER_PIECE` samples (v dt <= l / 40), so that the dip of a wheel
      over a joint is resolved at any speed.

    Measured against a stiff-ODE solution of the same unilateral law on the HERL 2014
    joints at 0.5-2 m/s (paper13_herl2014: f_max = 165 Hz), 1 ms errs by up to 4 % on
    occupant peak accelerations, the default by at most 0.6 %
    (tests/verification/test_verif_contact_joints.py).

    ``system``: ``assemble(model)``, if the caller holds it (not assembled again).
    """
    if dt_s is not None:
        dt = require_number(dt_s, "dt", "s", gt=0)
        return RideTimeStep(dt, DEFAULT_RIDE_DT_S, True, None, None, "given (--dt)")
    if not spec.is_event:
        return RideTimeStep(
            DEFAULT_RIDE_DT_S, DEFAULT_RIDE_DT_S, False, None, None, "default (1 ms)"
        )
    ev = road_event(spec)
    if not ev.level_pieces:
        return RideTimeStep(
            DEFAULT_RIDE_DT_S, DEFAULT_RIDE_DT_S, False, None, None,
            "default (1 ms): a smooth event",
        )  # fmt: skip
    f_max = highest_natural_frequency_hz(model if system is None else system)
    piece = shortest_piece_m([ev])
    limit_mode = 1.0 / (EDGE_STEPS_PER_PERIOD * f_max)
    limit_piece = piece / (EDGE_SAMPLES_PER_PIECE * speed_m_s)
    limit = min(limit_mode, limit_piece)
    dt = DEFAULT_RIDE_DT_S / _DIVISORS[-1]
    for k in _DIVISORS:
        if DEFAULT_RIDE_DT_S / k <= limit * (1 + 1e-9):
            dt = DEFAULT_RIDE_DT_S / k
            break
    why = [
        f"{EDGE_STEPS_PER_PERIOD} steps per period of the highest mode, {f_max:.4g} Hz "
        f"(dt <= {limit_mode * 1e3:.3g} ms)"
    ]
    if math.isfinite(piece):
        why.append(
            f"{EDGE_SAMPLES_PER_PIECE} samples across the shortest piece, "
            f"{piece * 1e3:.4g} mm at {speed_m_s:g} m/s (dt <= {limit_piece * 1e3:.3g} ms)"
        )
    floor = "" if dt <= limit * (1 + 1e-9) else f"; floor {dt * 1e3:g} ms (not resolved)"
    reason = (
        f"default over vertical edges ({spec.kind}): {dt * 1e3:g} ms for "
        + " and ".join(why)
        + floor
        + " (docs/contact.md)"
    )
    return RideTimeStep(dt, DEFAULT_RIDE_DT_S, False, f_max, piece, reason)


#: :func:`highest_natural_frequency_hz` of the latest systems, by their matrices' bytes
_F_MAX: dict[bytes, float] = {}


def highest_natural_frequency_hz(model_or_system: Model | SystemMatrices) -> float:
    """The highest undamped natural frequency [Hz]: ``undamped_modes(...)
    .natural_frequencies_hz.max()`` bit for bit (the same generalised symmetric eigenproblem,
    K phi = omega^2 M phi, seed paper eqs. 4-6, by the same LAPACK call), without the mode
    shapes' signs and modal damping, and computed once per stiffness and mass matrices (an
    optimiser's trial models that change only a wheel radius or the unevenness keep them;
    issue 24, tests/analysis/test_timestep_fmax.py)."""
    s = as_system(model_or_system)
    key = s.stiffness.tobytes() + s.mass.tobytes()
    f = _F_MAX.pop(key, None)
    if f is None:
        if s.n_bodies > 64:  # the modal analysis' own checks and messages
            f = float(undamped_modes(s).natural_frequencies_hz.max())
        else:
            lam = scipy.linalg.eigh(s.stiffness, s.mass)[0]
            f = float((np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi)).max())
    _F_MAX[key] = f
    while len(_F_MAX) > 16:
        del _F_MAX[next(iter(_F_MAX))]
    return f


@dataclass(frozen=True)
class RideTimeBase:
    """The time base of a time-route ride (:func:`ride_time_base`).

    Attributes
    ----------
    time_step : RideTimeStep
        The step asked for or chosen, and why (:func:`ride_time_step`).
    dt_s : float
        The step ridden: ``time_step.dt_s`` shortened so that the front-rear delay is a
        whole number of samples (:func:`wheelvib.excitation.wheels.delay_time_step`).
    duration_s : float
        The ride's duration (the road's default if none was given).
    cost : Cost
        The estimate of its record (:func:`wheelvib.excitation.road_spec.record_cost`).
    notes : tuple of str
        What was changed or assumed (a shortened step, a repeating random road).
    """

    time_step: RideTimeStep
    dt_s: float
    duration_s: float
    cost: Cost
    notes: tuple[str, ...] = ()


def ride_time_base(
    model: Model,
    spec: RoadSpec,
    speed_m_s: float,
    duration_s: float | None = None,
    dt_s: float | None = None,
    *,
    weighting: str = "Wk",
    band_hz=DEFAULT_BAND_HZ,
    summary_only: bool = False,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    system: SystemMatrices | None = None,
    layout: WheelLayout | None = None,
    whole_max_points: int | None = None,
) -> RideTimeBase:
    """The step, duration and cost of a time-route ride, checked against the sample rate the
    weighting needs (ISO 8041 tolerances, :func:`wheelvib.comfort.weighting.
    min_sample_rate_hz`) and, for a random road, the band (Nyquist).

    Parameters
    ----------
    model : Model
    spec : RoadSpec
    speed_m_s : float
    duration_s, dt_s : float, optional
        As asked (None: the road's default duration; the step of :func:`ride_time_step`).
    weighting : str
        ISO 2631-1 weighting the record is judged with.
    band_hz : (float, float)
        Temporal band of random roads.
    summary_only, chunk_samples : optional
        The streamed route and its chunk (for the cost).
    system, layout : optional
        ``assemble(model)`` and ``wheel_layout(model)``, if the caller holds them.
    whole_max_points : int, optional
        A random road's whole-period bound (:func:`wheelvib.excitation.road_spec.record_cost`).

    Raises
    ------
    ParameterError
        A sample rate too low for the weighting or the band.
    """
    layout = wheel_layout(model) if layout is None else layout
    notes: list[str] = []
    step = ride_time_step(model, spec, speed_m_s, dt_s, system=system)  # 1 ms, finer over edges
    if not step.given and step.dt_s != DEFAULT_RIDE_DT_S:
        notes.append(f"time step: {step.reason}")
    dt = delay_time_step(model, speed_m_s, step.dt_s, layout=layout)
    if dt != step.dt_s:
        notes.append(
            f"dt shortened from {step.dt_s:.9g} s to {dt:.9g} s so that the front-rear delay "
            "is a whole number of samples"
        )
    fmin = min_sample_rate_hz(weighting)
    if 1.0 / dt < fmin:
        raise ParameterError(
            f"sample rate {1.0 / dt:g} Hz (dt = {dt:g} s) is too low for the {weighting} "
            f"weighting, which needs at least {fmin:g} Hz (ISO 8041 tolerances); use --dt <= "
            f"{1 / fmin:.4g}"
        )
    if spec.kind == "iso8608":
        check_band(band_hz, dt)
    T, cost = time_route_record(model, spec, speed_m_s, duration_s, dt, layout=layout,
                                summary_only=summary_only, chunk_samples=chunk_samples,
                                whole_max_points=whole_max_points)  # fmt: skip
    if spec.kind == "iso8608":
        note = _repeat_note(layout, speed_m_s, T, dt)
        if note:
            notes.append(note)
    return RideTimeBase(step, dt, T, cost, tuple(notes))


def _repeat_note(layout: WheelLayout, speed_m_s: float, duration_s: float, dt: float) -> str | None:
    """The note of a random road longer than its largest period (it repeats)."""
    period_m = RANDOM_ROAD_MAX_POINTS * speed_m_s * dt
    road_m = speed_m_s * duration_s + float(layout.lag_m.max(initial=0.0))
    if road_m <= period_m:
        return None
    return (
        f"the random road repeats every {period_m:.4g} m ({period_m / speed_m_s:.4g} s): its "
        "largest period (memory and cost stay bounded); a_w and VDV are those of the "
        "stationary road, the MTVV, peaks and crest factor those of one period"
    )
