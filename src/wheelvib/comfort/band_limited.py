"""Band-limited evaluation of records sampled below the ISO 8041 record minimum, stated honestly.

ISO 8041 asks a vibration meter to respond up to ft4 = 10^2.2 Hz = 158 Hz (Table 4; Wf 1 Hz),
so a record must be sampled at more than 2 ft4 for its evaluation to be conformant
(:func:`~wheelvib.comfort.weighting.min_record_rate_hz`: 350 Hz for Wk). Many loggers and
phone apps run at 100-256 Hz; the largest public study of wheelchair users' vibration (HERL
2014, 76 riders: University of Pittsburgh Human Engineering Research Laboratories for the
U.S. Access Board, "Development of Surface Roughness Standards for Pathways Used by Wheelchair
Users: Final Report", December 2014) logged at 100 and 102.4 Hz. This module evaluates such
records **on request only** (``evaluate(..., band_limited=True)``, CLI ``--band-limited``),
marks every result as not ISO 8041 conformant, and states how much a_w and VDV can be
understated.

1. **Weighting up to f_max.** The record is upsampled by the smallest integer L with
   L fs >= :func:`~wheelvib.comfort.weighting.min_sample_rate_hz` and weighted by the direct
   bilinear filter at L fs: the chain that conformant 350-900 Hz records go through
   (:func:`~wheelvib.comfort.weighting.apply_weighting_upsampled`). The result is stated as
   weighted up to ``band_limited_to_hz`` = f_max = 0.4 fs (:data:`BAND_LIMIT_FRACTION`; or a
   lower frequency given by the user). Up to f_max the chain is within the ISO 8041:2005
   Table 5 tolerances of ISO 2631-1 Annex A (within 0.5 % up to 40 Hz at 100 Hz; checked in
   tests/comfort/test_band_limited.py at every weighting's rates from its band-limited
   minimum to its record minimum); from f_max to fs/2 it passes what the record holds with a
   response that falls to zero near fs/2; above fs/2 the record holds nothing. Why 0.4 fs:
   it is the passband edge of ``scipy.signal.decimate``'s anti-alias filter (0.8 of the new
   Nyquist frequency) and leaves the top fifth of the band to a filter's transition; the
   level just below f_max can then be measured (item 2). Whether a logger is faithful up to
   0.4 fs is for its datasheet to say: some MEMS accelerometers low-pass at a quarter of
   their output rate (ADXL355: a 62.5 Hz corner at 250 Hz, Analog Devices support forum), and
   a logger without a filter aliases. The bounds need the record to be faithful up to
   f_max; a logger whose filter cuts lower must be described with ``band_limit_hz`` (CLI
   ``--band-limit-hz``), which may also band-limit a record sampled fast enough for
   conformance.

2. **The understatement bound, a_w.** With S the record's one-sided acceleration PSD, H the
   chain's response and W the Annex A weighting, the band-limited a_w^2 = int_0^(fs/2)
   |H|^2 S df >= int_0^f_max |H|^2 S df, while the evaluation with the missing band weighted
   by Annex A ("full band") has a_full^2 = int_0^f_max |H|^2 S df + int_f_max^inf |W|^2 S df.
   The class of spectra: **above f_max the acceleration PSD is nowhere higher than P**, the
   highest mean PSD of the three one-third-octave sub-bands of [f_max/2, f_max] measured in
   the record (:func:`tail_psd_level`; flat continuation of the loudest part of the top
   octave the record holds). On that class
   a_full^2 <= a_w^2 + P I(f_max), I(f_max) = int_f_max^inf |W|^2 df
   (:func:`tail_weighting_integral_hz`), so
   ``a_w_understatement_bound`` = 1 - a_w / sqrt(a_w^2 + P I(f_max)) >= 1 - a_w / a_full.
   It is the largest understatement on the class: a record whose PSD above f_max equals P
   and which holds nothing between f_max and fs/2 (white noise behind an anti-alias filter
   that cuts at f_max) attains it. Spectra that rise above f_max (a resonance just above the
   limit) are outside the class, and the bound does not hold for them.

3. **The understatement bound, VDV.** The full-band weighted signal is y + d, with y the
   band-limited one and d what is missing; d has no content below f_max and, on the class of
   item 2, a mean square of at most M = P I(f_max) (|W - H| <= |W| above f_max: the
   interpolator's amplitude lies in [0, 1] and the bilinear phase is within a few degrees of
   Annex A; checked in the tests). With V = VDV of y and T the duration, VDV_full^4 =
   int (y + d)^4 dt = V^4 + 4 int y^3 d + 6 int y^2 d^2 + 4 int y d^3 + int d^4. The
   first-order term needs no assumption: d lives above f_max, so
   |int y^3 d| <= c (T M)^(1/2), c the r.m.s. norm of the part of y^3 above f_max, measured
   on the record (:func:`cubic_cross_norm`; Cauchy-Schwarz). The others need one on d's
   peakiness: **the missing band is no more impulsive than the retained signal**,
   kurtosis(d) = mean(d^4)/mean(d^2)^2 <= kappa = max(3, V^4 / (T a_w^4)) (3: Gaussian), so
   that (int d^4)^(1/4) <= X = (kappa T)^(1/4) M^(1/2), and Hoelder's inequality bounds
   them by 6 V^2 X^2 + 4 V X^3 + X^4. Hence ``vdv_understatement_bound`` =
   1 - V / (V^4 + min(4 c (T M)^(1/2), 4 V^3 X) + 6 V^2 X^2 + 4 V X^3 + X^4)^(1/4), never
   above Minkowski's X / (V + X). This is a proof under that assumption, and the assumption
   can fail: the missing high-frequency part of sharp impacts is shorter, so more peaked,
   than the retained part (in the validation of docs/iso2631.md kurtosis(d) exceeded kappa
   in 24 of the 35 rows, by up to 2.4 times, and 10 times where d is nearly empty).
   Hoelder's inequalities assume that d and y line up at every instant, which
   band-separated signals do not, and that slack covered every validation record (random,
   impulsive, simulated rides; the actual VDV error was at most 0.6 of the bound plus the
   allowance): for
   impulsive records the VDV bound is validated empirically, not proved. For stationary
   Gaussian rides it is several times the actual error (which is then close to the a_w
   error).
   MTVV and the peak get no bound: one window or one sample can hold all the missing energy.

4. **Minimum rates** (:func:`min_band_limited_rate_hz`). The bound of item 2 depends on the
   record; a floor independent of it is set by a white (flat) acceleration spectrum, for
   which the understatement is 1 - sqrt(1 - I(f_max) / I(0))
   (:func:`flat_spectrum_understatement`). The minimum rate is the lowest at which that is at
   most 6 % (:data:`FLAT_SPECTRUM_LIMIT`, about half the -11 % that ISO 8041 Table 5 allows a
   conformant instrument between ft2 and ft3; a choice of this library, not a rule of any
   standard), rounded up to a multiple of 5 Hz (0.1 Hz for Wf): Wk 100 Hz (computed 95.6 Hz),
   Wb 120 (117.5), Wc 70 (67.0), Wd 25 (22.5), We 15 (13.4), Wj 335 (332.1), Wf 0.9 Hz
   (0.87). A band limit set by hand must not go below 0.4 times the minimum rate.

The PSD level P is estimated from the record itself, so for random records it scatters by a
few per cent; white noise behind ``scipy.signal.decimate`` (whose anti-alias filter cuts at
0.4 fs) came within 5 % of the a_w bound at 100 Hz. What the logger did before sampling is
outside both bounds: the in-band ripple of its anti-alias filter (+-1.2 % for
``scipy.signal.decimate``) adds to them, and aliasing (no filter) can make a_w read high.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from wheelvib.comfort.weighting import (
    ResampledWeighting,
    apply_weighting_resampled,
    apply_weighting_upsampled,
    get_parameters,
    min_record_rate_hz,
    reaches_rate,
    tolerance_transitions_hz,
    upsampling_factor,
    weighting_magnitude,
)
from wheelvib.errors import InputDataError, ParameterError


def _signal():
    """:mod:`scipy.signal`, imported on first use (as in :mod:`wheelvib.comfort.weighting`):
    the verdicts that import this module on a ride's path do not need it (issue 24)."""
    import scipy.signal

    return scipy.signal


#: f_max = BAND_LIMIT_FRACTION * fs: the default upper frequency of a band-limited evaluation.
BAND_LIMIT_FRACTION = 0.4
#: The flat-spectrum understatement of a_w allowed at the minimum band-limited rate (item 4).
FLAT_SPECTRUM_LIMIT = 0.06
#: Gaussian kurtosis, the floor of the VDV bound's kurtosis assumption (item 3).
GAUSSIAN_KURTOSIS = 3.0

# Lowest record rate [Hz] of a band-limited evaluation: the lowest rate at which the
# flat-spectrum understatement of a_w, with f_max = 0.4 fs, is at most 6 %, rounded up to a
# multiple of 5 Hz (0.1 Hz for Wf). Computed lowest rates: Wb 117.454, Wc 67.022, Wd 22.493,
# We 13.366, Wf 0.867, Wj 332.144, Wk 95.558 Hz (checked in tests/comfort/test_band_limited.py).
_MIN_BAND_LIMITED_RATE_HZ: dict[str, float] = {
    "Wb": 120.0,
    "Wc": 70.0,
    "Wd": 25.0,
    "We": 15.0,
    "Wf": 0.9,
    "Wj": 335.0,
    "Wk": 100.0,
}

# The tail integral int_f^inf |W|^2 df runs on a log grid (Simpson, 400 points per decade)
# up to _TAIL_END_FACTOR * max(f, f2): beyond the band-limiting low pass at f2, |W|^2 falls
# at least as f^-4, so the rest is below 1e-11 of the integral (checked against
# scipy.integrate.quad in the tests, to 1e-8).
_TAIL_END_FACTOR = 1e4
_TAIL_POINTS_PER_DECADE = 400


def min_band_limited_rate_hz(name: str) -> float:
    """Lowest record rate [Hz] that a band-limited evaluation accepts for weighting ``name``.

    The lowest rate at which a flat acceleration spectrum loses at most
    :data:`FLAT_SPECTRUM_LIMIT` (6 %) of a_w to the band above f_max = 0.4 fs
    (:func:`flat_spectrum_understatement`), rounded up to a multiple of 5 Hz (0.1 Hz for
    Wf): Wk 100 Hz, Wb 120 Hz, Wc 70 Hz, Wd 25 Hz, We 15 Hz, Wj 335 Hz, Wf 0.9 Hz. A choice
    of this library (module docstring, item 4), not a rule of ISO 2631-1 or ISO 8041.

    Parameters
    ----------
    name : str
        Name of the weighting (ISO 2631-1:1997 Annex A; "Wb" of BS 6841).
    """
    get_parameters(name)
    return _MIN_BAND_LIMITED_RATE_HZ[name]


def min_band_limit_hz(name: str) -> float:
    """Lowest upper frequency f_max [Hz] of a band-limited evaluation: 0.4 x the minimum rate."""
    return BAND_LIMIT_FRACTION * min_band_limited_rate_hz(name)


def default_band_limit_hz(sample_rate_hz: float) -> float:
    """f_max = 0.4 fs [Hz], the default upper frequency of a band-limited evaluation."""
    return BAND_LIMIT_FRACTION * _rate(sample_rate_hz)


def _rate(sample_rate_hz: float) -> float:
    fs = float(sample_rate_hz)
    if not (math.isfinite(fs) and fs > 0):
        raise ParameterError(f"sample rate must be > 0 Hz, got {fs:g}")
    return fs


@functools.lru_cache(maxsize=256)
def _log_integral(name: str, f_lo: float, f_hi: float) -> float:
    """int_{f_lo}^{f_hi} |W|^2 df on a log grid (Simpson's rule in ln f); a pure function of
    the weighting and the band, kept (a calibration evaluates it for every ride and trial)."""
    decades = math.log10(f_hi / f_lo)
    n = 2 * max(int(math.ceil(decades * _TAIL_POINTS_PER_DECADE / 2)), 8) + 1  # odd
    u = np.linspace(math.log(f_lo), math.log(f_hi), n)
    f = np.exp(u)
    import scipy.integrate  # on first use: 0.6 s of a verb's start (issue 24)

    return float(scipy.integrate.simpson(weighting_magnitude(name, f) ** 2 * f, x=u))


def tail_weighting_integral_hz(name: str, f_max_hz: float) -> float:
    """I(f_max) = int_{f_max}^inf |W(f)|^2 df [Hz] of the Annex A weighting (band limiting
    included; ISO 2631-1:1997 Annex A eqs. A.1-A.4).

    Times a flat acceleration PSD P [(m/s^2)^2/Hz] this is the weighted mean square above
    f_max [(m/s^2)^2]. ``f_max_hz`` = 0 gives the whole integral I(0).
    """
    p = get_parameters(name)
    f = float(f_max_hz)
    if not (math.isfinite(f) and f >= 0):
        raise ParameterError(f"band limit must be a frequency >= 0 Hz, got {f:g}")
    f_end = _TAIL_END_FACTOR * max(f, p.f2_hz)
    # below 1e-4 f1 the high pass makes |W|^2 ~ f^4: that part is < 1e-20 of the whole
    f_start = max(f, 1e-4 * p.f1_hz)
    return _log_integral(name, f_start, f_end)


def flat_spectrum_understatement(name: str, f_max_hz: float) -> float:
    """Understatement of a_w, 1 - sqrt(1 - I(f_max) / I(0)), for a flat acceleration spectrum.

    The fraction of a_w that a white record loses when nothing above ``f_max_hz`` is weighted
    (module docstring, item 4). A property of the weighting and f_max only; e.g. Wk at
    40 Hz: 5.5 %.

    Parameters
    ----------
    name : str
        Name of the weighting (ISO 2631-1:1997 Annex A; "Wb" of BS 6841).
    f_max_hz : float
        The upper frequency of the evaluation f_max [Hz].
    """
    return 1.0 - math.sqrt(
        max(
            1.0
            - tail_weighting_integral_hz(name, f_max_hz) / tail_weighting_integral_hz(name, 0.0),
            0.0,
        )
    )


def _sub_band_edges_hz(f_max_hz: float) -> np.ndarray:
    """The three one-third-octave sub-bands of [f_max/2, f_max] (exact ratio 2^(1/3))."""
    return f_max_hz * 2.0 ** (-np.array([1.0, 2.0 / 3.0, 1.0 / 3.0, 0.0]))


def tail_psd_level(acceleration_m_s2, sample_rate_hz: float, f_max_hz: float) -> float:
    """P: the highest mean acceleration PSD [(m/s^2)^2/Hz] of the three one-third-octave
    sub-bands of [f_max/2, f_max] of a record.

    From the periodogram of the whole record (linear trend removed, rectangular window, so
    that the band powers add up to the record's mean square, as Parseval has it for
    impulses as for noise): band mean square / band width. Leakage of strong low-frequency
    content can only raise P, which makes the bound of :func:`understatement_bounds` more
    conservative.

    Parameters
    ----------
    acceleration_m_s2 : array_like, shape (N,)
        Unweighted acceleration record [m/s^2].
    sample_rate_hz : float
        Sample rate of the record [Hz], > 0.
    f_max_hz : float
        The upper frequency of the evaluation [Hz].

    Raises
    ------
    InputDataError
        When a sub-band holds no FFT bin (record too short).
    """
    x = np.asarray(acceleration_m_s2, float)
    fs = _rate(sample_rate_hz)
    if x.ndim != 1 or x.size < 2:
        raise InputDataError("the band-limit level needs a 1-D record of >= 2 samples")
    if not np.all(np.isfinite(x)):
        raise InputDataError("signal contains NaN or infinite values")
    if not (0 < f_max_hz <= fs / 2):
        raise ParameterError(
            f"band limit {f_max_hz:g} Hz must lie between 0 and the Nyquist frequency {fs / 2:g} Hz"
        )
    x = _signal().detrend(x, type="linear")
    n = x.size
    p = np.abs(np.fft.rfft(x)) ** 2 / n**2
    p[1:] *= 2.0
    if n % 2 == 0:
        p[-1] /= 2.0
    f = np.fft.rfftfreq(n, 1.0 / fs)
    edges = _sub_band_edges_hz(f_max_hz)
    levels = []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        inside = (f >= lo) & (f < hi)
        if not np.any(inside):
            raise InputDataError(
                f"record of {n / fs:g} s is too short to measure its level below the band limit "
                f"{f_max_hz:g} Hz (one-third-octave sub-band {lo:.3g}-{hi:.3g} Hz holds no "
                f"frequency line; needs at least {1.0 / (hi - lo):.3g} s)"
            )
        levels.append(float(np.sum(p[inside])) / (hi - lo))
    return max(levels)


def cubic_cross_norm(weighted_m_s2, sample_rate_hz: float, f_max_hz: float) -> float:
    """c = (int (P y^3)^2 dt)^(1/2): the part of y^3 above f_max, y the weighted record.

    P keeps the frequencies above ``f_max_hz`` (periodogram of y^3 over the whole record,
    Parseval). Since the missing band d of a band-limited evaluation has no content below
    f_max, |int y^3 d dt| <= c (int d^2 dt)^(1/2) (Cauchy-Schwarz): the first-order term of
    the VDV bound (module docstring, item 3) without any assumption on d's peakiness.
    Units (m/s^2)^3 s^(1/2). ``weighted_m_s2`` must be sampled fast enough to hold y^3
    (3 f_max below its Nyquist frequency; the band-limited weighting runs at >= 900 Hz for
    Wk).
    """
    y = np.asarray(weighted_m_s2, float)
    fs = _rate(sample_rate_hz)
    if y.ndim != 1 or y.size < 2:
        raise InputDataError("the VDV bound needs a 1-D weighted record of >= 2 samples")
    n = y.size
    power = np.abs(np.fft.rfft(y**3)) ** 2
    power[1:] *= 2.0
    if n % 2 == 0:
        power[-1] /= 2.0
    f = np.fft.rfftfreq(n, 1.0 / fs)
    return math.sqrt(float(np.sum(power[f > f_max_hz])) / (n * fs))


def understatement_bounds(
    a_w_m_s2: float,
    vdv_m_s1_75: float,
    duration_s: float,
    missing_mean_square_m2_s4: float,
    cross_norm: float | None = None,
) -> tuple[float, float, float]:
    """(a_w bound, VDV bound, kurtosis used) of a band-limited evaluation (module docstring).

    Parameters
    ----------
    a_w_m_s2, vdv_m_s1_75 : float
        The band-limited a_w and VDV V (not scaled by a health factor, not a daily VDV).
    duration_s : float
        T, the evaluated duration.
    missing_mean_square_m2_s4 : float
        M = P I(f_max), the bound on the weighted mean square of the missing band.
    cross_norm : float, optional
        c of :func:`cubic_cross_norm`; without it the first-order term is Hoelder's
        4 V^3 X and the VDV bound is Minkowski's X / (V + X).

    Returns
    -------
    a_w_bound : float
        1 - a_w / sqrt(a_w^2 + M) (item 2): the largest fraction by which a_w can be low.
    vdv_bound : float
        1 - V / (V^4 + min(4 c (T M)^(1/2), 4 V^3 X) + 6 V^2 X^2 + 4 V X^3 + X^4)^(1/4)
        with X = (kappa T)^(1/4) M^(1/2) (item 3).
    kappa : float
        max(3, V^4 / (T a_w^4)).
    """
    a = float(a_w_m_s2)
    v = float(vdv_m_s1_75)
    T = float(duration_s)
    m = float(missing_mean_square_m2_s4)
    for label, val in (("a_w", a), ("VDV", v), ("missing mean square", m)):
        if not (math.isfinite(val) and val >= 0):
            raise ParameterError(f"{label} must be finite and >= 0, got {val:g}")
    if not (math.isfinite(T) and T > 0):
        raise ParameterError(f"duration must be > 0 s, got {T:g}")
    kappa = max(GAUSSIAN_KURTOSIS, v**4 / (T * a**4)) if a > 0 else GAUSSIAN_KURTOSIS
    if m == 0.0:
        return 0.0, 0.0, kappa
    a_bound = 1.0 - a / math.sqrt(a * a + m)
    x = (kappa * T) ** 0.25 * math.sqrt(m)
    first = 4.0 * v**3 * x
    if cross_norm is not None:
        c = float(cross_norm)
        if not (math.isfinite(c) and c >= 0):
            raise ParameterError(f"cross norm must be finite and >= 0, got {c:g}")
        first = min(first, 4.0 * c * math.sqrt(T * m))
    full4 = v**4 + first + 6.0 * v**2 * x**2 + 4.0 * v * x**3 + x**4
    return a_bound, 1.0 - v / full4**0.25, kappa


@dataclass(frozen=True)
class BandLimit:
    """How a band-limited evaluation was made and how far it can be low (module docstring).

    Attributes
    ----------
    weighting : str
    record_rate_hz : float
    band_limited_to_hz : float
        f_max: the weighting is that of ISO 2631-1 Annex A (within ISO 8041 Table 5) up to
        here; nothing above is counted on purpose.
    a_w_understatement_bound : float
        Largest fraction by which a_w can be low, over spectra whose PSD above f_max does
        not exceed ``tail_psd_m2_s4_per_hz`` (item 2). The full-band a_w is at most
        a_w / (1 - bound).
    vdv_understatement_bound : float
        The same for VDV, under the kurtosis assumption of item 3.
    tail_psd_m2_s4_per_hz : float
        P, the assumed ceiling of the acceleration PSD above f_max (:func:`tail_psd_level`).
    tail_weighting_integral_hz : float
        I(f_max) = int_{f_max}^inf |W|^2 df.
    missing_rms_bound_m_s2 : float
        sqrt(P I(f_max)): the largest r.m.s. of the missing weighted band on the class.
    kurtosis_assumed : float
        kappa = max(3, kurtosis of the band-limited weighted signal) (item 3).
    flat_spectrum_a_w_understatement : float
        :func:`flat_spectrum_understatement` at f_max, for reference (record-independent).
    """

    weighting: str
    record_rate_hz: float
    band_limited_to_hz: float
    a_w_understatement_bound: float
    vdv_understatement_bound: float
    tail_psd_m2_s4_per_hz: float
    tail_weighting_integral_hz: float
    missing_rms_bound_m_s2: float
    kurtosis_assumed: float
    flat_spectrum_a_w_understatement: float

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def band_limit_for(
    name: str,
    sample_rate_hz: float,
    band_limited: bool = False,
    band_limit_hz: float | None = None,
) -> float | None:
    """The upper frequency f_max of an evaluation, or ``None`` when it is ISO 8041 conformant.

    * ``band_limit_hz`` given (which implies ``band_limited``): that frequency, checked to lie
      between :func:`min_band_limit_hz` and 0.4 fs, at any record rate at or above
      :func:`min_band_limited_rate_hz`.
    * ``band_limited`` and fs below :func:`~wheelvib.comfort.weighting.min_record_rate_hz`:
      0.4 fs, if fs >= :func:`min_band_limited_rate_hz`.
    * Otherwise ``None``: the record is evaluated by the ISO 8041 rule (conformant), and a
      record below the record minimum is refused with a message that names ``--band-limited``
      and what it costs.
    """
    get_parameters(name)
    fs = _rate(sample_rate_hz)
    frec = min_record_rate_hz(name)
    fbl = min_band_limited_rate_hz(name)
    if band_limit_hz is None and (not band_limited or reaches_rate(fs, frec)):
        if not reaches_rate(fs, frec):
            raise InputDataError(_refusal(name, fs))
        return None
    if not reaches_rate(fs, fbl):
        raise InputDataError(
            f"sample rate {fs:g} Hz is too low for weighting {name} even band-limited: "
            f"at least {fbl:g} Hz is needed (below it a flat spectrum would lose more than "
            f"{100 * FLAT_SPECTRUM_LIMIT:g} % of a_w above 0.4 fs); use a faster logger"
        )
    f_top = default_band_limit_hz(fs)
    if band_limit_hz is None:
        return f_top
    f = float(band_limit_hz)
    f_low = min_band_limit_hz(name)
    if not (math.isfinite(f) and f_low <= f <= f_top * (1 + 1e-12)):
        raise ParameterError(
            f"band limit {f:g} Hz for weighting {name} at {fs:g} Hz must lie between "
            f"{f_low:g} Hz (below it a flat spectrum would lose more than "
            f"{100 * FLAT_SPECTRUM_LIMIT:g} % of a_w) and 0.4 fs = {f_top:g} Hz"
        )
    return min(f, f_top)


def _refusal(name: str, fs: float) -> str:
    ft4 = tolerance_transitions_hz(name)[3]
    frec = min_record_rate_hz(name)
    fbl = min_band_limited_rate_hz(name)
    head = (
        f"sample rate {fs:g} Hz is too low for weighting {name}: at least {frec:g} Hz is needed "
        f"for an ISO 8041 conformant evaluation (the record must hold frequencies up to "
        f"ft4 = {ft4:.3g} Hz); use a faster logger"
    )
    if not reaches_rate(fs, fbl):
        return f"{head} (band-limited evaluation needs at least {fbl:g} Hz for {name})"
    f_max = default_band_limit_hz(fs)
    flat = flat_spectrum_understatement(name, f_max)
    return (
        f"{head}, or pass --band-limited (library: band_limited=True) to weight it up to "
        f"{f_max:g} Hz only: the result is then not ISO 8041 conformant and a_w and VDV "
        f"can read low (a_w by {100 * flat:.1f} % for a flat spectrum; each result states "
        "its own bound)"
    )


def apply_weighting_band_limited(signal, sample_rate_hz: float, name: str) -> ResampledWeighting:
    """Weight a record sampled below the ISO 8041 record minimum (module docstring, item 1).

    Upsampling by L = :func:`~wheelvib.comfort.weighting.upsampling_factor` and the direct
    filter at L fs (:func:`~wheelvib.comfort.weighting.apply_weighting_upsampled`), for
    :func:`min_band_limited_rate_hz` <= fs. The weighted signal is accurate up to 0.4 fs;
    what it is worth is said by :func:`assess_band_limit`.

    Parameters
    ----------
    signal : array_like, shape (N,) or (N, k)
        Unweighted acceleration record [m/s^2].
    sample_rate_hz : float
        Sample rate of the record [Hz], > 0.
    name : str
        Name of the weighting (ISO 2631-1:1997 Annex A; "Wb" of BS 6841).
    """
    fs = _rate(sample_rate_hz)
    fbl = min_band_limited_rate_hz(name)
    if not reaches_rate(fs, fbl):
        raise InputDataError(
            f"sample rate {fs:g} Hz is too low for weighting {name} even band-limited: "
            f"at least {fbl:g} Hz is needed"
        )
    return apply_weighting_upsampled(signal, fs, name, upsampling_factor(name, fs))


def weight_for_evaluation(
    signal,
    sample_rate_hz: float,
    name: str,
    band_limited: bool = False,
    band_limit_hz: float | None = None,
) -> tuple[ResampledWeighting, float | None]:
    """(weighted record, f_max or ``None``) as :func:`wheelvib.comfort.verdict.evaluate` uses it.

    f_max comes from :func:`band_limit_for` (which refuses what cannot be evaluated);
    records at or above the record minimum go through
    :func:`~wheelvib.comfort.weighting.apply_weighting_resampled` even when band-limited by
    hand (the chain is the same), slower ones through :func:`apply_weighting_band_limited`.
    """
    f_max = band_limit_for(name, sample_rate_hz, band_limited, band_limit_hz)
    if reaches_rate(sample_rate_hz, min_record_rate_hz(name)):
        return apply_weighting_resampled(signal, sample_rate_hz, name), f_max
    return apply_weighting_band_limited(signal, sample_rate_hz, name), f_max


def assess_band_limit(
    acceleration_m_s2,
    sample_rate_hz: float,
    name: str,
    band_limited_to_hz: float,
    weighted_m_s2,
    weighted_rate_hz: float,
    discard_s: float = 0.0,
) -> BandLimit:
    """The :class:`BandLimit` of a band-limited evaluation (module docstring, items 2 and 3).

    Parameters
    ----------
    acceleration_m_s2 : array_like, shape (N,)
        The unweighted record at ``sample_rate_hz`` (whole, before ``discard_s``).
    sample_rate_hz : float
    name : str
        Weighting.
    band_limited_to_hz : float
        f_max (from :func:`band_limit_for`).
    weighted_m_s2 : array_like
        The evaluated band-limited weighted signal (after ``discard_s``), at
        ``weighted_rate_hz`` (L fs); a_w, VDV and T are taken from it as
        :func:`~wheelvib.comfort.verdict.evaluate_weighted` takes them.
    weighted_rate_hz : float
    discard_s : float
        The start the evaluation left out; the PSD level is measured on the same span.
    """
    fs = _rate(sample_rate_hz)
    rate = _rate(weighted_rate_hz)
    x = np.asarray(acceleration_m_s2, float)
    y = np.asarray(weighted_m_s2, float)
    n0 = int(round(float(discard_s) * fs))
    level = tail_psd_level(x[n0:], fs, band_limited_to_hz)
    integral = tail_weighting_integral_hz(name, band_limited_to_hz)
    missing = level * integral
    duration = y.size / rate
    a_w = math.sqrt(float(np.mean(y**2)))
    vdv = (float(np.sum(y**4)) / rate) ** 0.25
    cross = cubic_cross_norm(y, rate, band_limited_to_hz)
    a_bound, v_bound, kappa = understatement_bounds(a_w, vdv, duration, missing, cross)
    return BandLimit(
        weighting=name,
        record_rate_hz=fs,
        band_limited_to_hz=float(band_limited_to_hz),
        a_w_understatement_bound=a_bound,
        vdv_understatement_bound=v_bound,
        tail_psd_m2_s4_per_hz=level,
        tail_weighting_integral_hz=integral,
        missing_rms_bound_m_s2=math.sqrt(missing),
        kurtosis_assumed=kappa,
        flat_spectrum_a_w_understatement=flat_spectrum_understatement(name, band_limited_to_hz),
    )


__all__ = [
    "BAND_LIMIT_FRACTION",
    "FLAT_SPECTRUM_LIMIT",
    "GAUSSIAN_KURTOSIS",
    "BandLimit",
    "apply_weighting_band_limited",
    "assess_band_limit",
    "band_limit_for",
    "cubic_cross_norm",
    "default_band_limit_hz",
    "flat_spectrum_understatement",
    "min_band_limit_hz",
    "min_band_limited_rate_hz",
    "tail_psd_level",
    "tail_weighting_integral_hz",
    "understatement_bounds",
    "weight_for_evaluation",
]


def record_as_logged(
    acceleration_m_s2, sample_rate_hz: float, logger_rate_hz: float, max_denominator: int = 4096
) -> tuple[np.ndarray, float]:
    """A record as a logger sampling at ``logger_rate_hz`` would have recorded it.

    Polyphase resampling by the rational factor up/down nearest ``logger_rate_hz / fs``
    (:func:`scipy.signal.resample_poly`, Kaiser-windowed anti-alias FIR, cut-off at the
    new Nyquist frequency), so that a simulated record can be evaluated the way a measured
    one was (e.g. the HERL 2014 100-102.4 Hz loggers, then :func:`evaluate` with
    ``band_limited=True``). Models a logger whose own anti-alias filter is flat to about
    0.4 of its rate; a logger that cuts earlier needs ``band_limit_hz`` too.

    Returns
    -------
    record : ndarray
    rate_hz : float
        The rate actually obtained (``fs up / down``).
    """
    fs = _rate(sample_rate_hz)
    target = _rate(logger_rate_hz)
    if target >= fs:
        raise ParameterError(
            f"logger rate {target:g} Hz must be below the record's {fs:g} Hz to be emulated"
        )
    ratio = Fraction(target / fs).limit_denominator(max_denominator)
    if ratio.numerator < 1:
        raise ParameterError(f"logger rate {target:g} Hz is too low for a {fs:g} Hz record")
    x = np.asarray(acceleration_m_s2, float)
    up, down = ratio.numerator, ratio.denominator
    # scipy's own default filter (firwin of 20 max(up, down) + 1 taps, cut-off 1 / max(up,
    # down), Kaiser beta 5), designed once per ratio: the same taps, so the same record
    y = _signal().resample_poly(x, up, down, axis=0, window=_logger_fir(up, down))
    return y, fs * up / down


@functools.lru_cache(maxsize=32)
def _logger_fir(up: int, down: int) -> np.ndarray:
    """The anti-alias FIR :func:`scipy.signal.resample_poly` designs by default for up/down
    (coprime), kept (resample_poly copies the window it is given)."""
    max_rate = max(up, down)
    return _signal().firwin(2 * 10 * max_rate + 1, 1.0 / max_rate, window=("kaiser", 5.0))
