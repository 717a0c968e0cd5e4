"""Sinusoidal wheel inputs: the seed paper's case (one sine per wheel, Table 2)."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from wheelvib.errors import ParameterError
from wheelvib.excitation.base import (
    DEFAULT_CHUNK_SAMPLES,
    OutputArena,
    WheelInputs,
    chunk_ranges,
    generated_inputs,
)
from wheelvib.model.topology import Model


def n_time_samples(duration_s: float, dt_s: float) -> int:
    """Samples of :func:`time_vector` (0, dt, ..., ``duration_s`` rounded to whole steps),
    counted without allocating them (streamed rides of any length)."""
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ParameterError(f"duration must be > 0 s, got {duration_s:g}")
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ParameterError(f"dt must be > 0 s, got {dt_s:g}")
    steps = duration_s / dt_s
    if not math.isfinite(steps) or steps > 1e18:
        raise ParameterError(f"duration {duration_s:g} s at dt = {dt_s:g} s is too many steps")
    n = int(round(steps)) + 1
    if n < 2:
        raise ParameterError(f"duration {duration_s:g} s is shorter than one step dt = {dt_s:g}")
    return n


def time_vector(duration_s: float, dt_s: float) -> np.ndarray:
    """Uniform samples 0, dt, ..., up to ``duration_s`` inclusive (rounded to whole steps).

    Parameters
    ----------
    duration_s : float
        Duration of the record [s], > 0.
    dt_s : float
        Time step [s], > 0.
    """
    n = n_time_samples(duration_s, dt_s)
    if n > 200_000_000:
        raise ParameterError(f"{n} time steps requested; reduce duration or increase dt")
    return dt_s * np.arange(n)


def sine_inputs(
    model: Model,
    frequency_hz: float,
    duration_s: float,
    dt_s: float,
    amplitudes_m=None,
    phases_deg=None,
) -> WheelInputs:
    """One sine per wheel, y0_p(t) = A_p sin(omega t + phi_p), with its exact derivative.

    Default amplitudes and phases are the model's (seed paper Table 2: 5, 8, 10, 15 mm, in
    phase). The velocity is A_p omega cos(omega t + phi_p): this is the input the paper's
    eqs. (61)-(64) should have used (see the README errata).

    Note the phasor convention of :mod:`wheelvib.analysis.harmonic` is y = Re{Y exp(j w t)};
    a sine A sin(w t + phi) has phasor A exp(j (phi - 90 deg)). Amplitude ratios are
    unaffected.

    Parameters
    ----------
    model : Model
        The model (its wheel inputs, geometry and parameters).
    frequency_hz : float
        Frequency of the sines [Hz], > 0.
    duration_s : float
        Duration of the record [s], > 0.
    dt_s : float
        Time step [s], > 0.
    amplitudes_m : array_like, shape (m,), optional
        A_p per wheel [m] (default: the model's, seed paper Table 2).
    phases_deg : array_like, shape (m,), optional
        phi_p per wheel [deg] (default: the model's).
    """
    if not (math.isfinite(frequency_hz) and frequency_hz > 0):
        raise ParameterError(f"sine frequency must be > 0 Hz, got {frequency_hz:g}")
    t = time_vector(duration_s, dt_s)
    if frequency_hz >= 0.5 / dt_s:
        raise ParameterError(
            f"sine frequency {frequency_hz:g} Hz is at or above the Nyquist frequency "
            f"{0.5 / dt_s:g} Hz of dt = {dt_s:g} s"
        )
    a = np.asarray(model.input_amplitudes_m if amplitudes_m is None else amplitudes_m, float)
    ph = np.deg2rad(np.asarray(model.input_phases_deg if phases_deg is None else phases_deg, float))
    if a.shape != (len(model.inputs),) or ph.shape != a.shape:
        raise ParameterError(f"expected {len(model.inputs)} amplitudes and phases")
    w = 2 * np.pi * frequency_hz
    d, v = _sine_values(w, dt_s, a, ph, 0, t.size)
    return WheelInputs(
        time_s=t,
        displacement_m=d,
        velocity_m_s=v,
        input_names=model.input_names,
        description=f"sine {frequency_hz:g} Hz, amplitudes "
        + ", ".join(f"{x * 1e3:g}" for x in a)
        + " mm",
        dt_s=dt_s,
    )


#: Samples per anchor of :func:`_sine_values` (a power of two: every chunk size of the
#: streamed route that is a multiple of it starts on an anchor).
SINE_ANCHOR_SAMPLES = 256


def sine_table(w: float, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(cos psi_j, sin psi_j), psi_j = w (j dt) for j < :data:`SINE_ANCHOR_SAMPLES`: the
    table of :func:`_sine_values` (``w`` rad/s, ``dt_s`` s)."""
    psi = w * (dt_s * np.arange(SINE_ANCHOR_SAMPLES))
    return np.cos(psi), np.sin(psi)


def _sine_values(
    w: float,
    dt_s: float,
    a: np.ndarray,
    ph: np.ndarray,
    k0: int,
    k1: int,
    arena=None,
    table: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """y0_p = A_p sin(w t_k + phi_p) and y0'_p = A_p w cos(w t_k + phi_p) for samples
    k0 <= k < k1 (t_k = k dt), shape (k1 - k0, m), C order.

    Two transcendentals per anchor and distinct phase, none per sample: the samples are
    cut into blocks of :data:`SINE_ANCHOR_SAMPLES` = K aligned on the global sample index
    (k = b K + j), and by angle addition

        sin(theta_b + psi_j) = sin(theta_b) cos(psi_j) + cos(theta_b) sin(psi_j),
        cos(theta_b + psi_j) = cos(theta_b) cos(psi_j) - sin(theta_b) sin(psi_j),

    with theta_b = w (b K dt) + phi_p (the anchor's argument formed exactly as the
    sample-by-sample formula forms it: the anchor samples are that formula's, bit for bit)
    and the table psi_j = w (j dt), j < K, evaluated once. Nothing recurs, so the error
    does not grow along the record: each value is within a few ulp of the amplitude of
    sin evaluated at theta_b + psi_j, and theta_b + psi_j differs from the exact argument
    w k dt + phi_p by the rounding of theta_b and psi_j, about eps |w t_k + phi_p|, i.e.
    the rounding the sample-by-sample argument fl(w fl(k dt)) + phi_p has itself. The
    bound tested (``tests/excitation/test_road_inputs_margin.py``), against both that formula and
    an extended-precision reference: |difference| <= A_p eps (4 (|w t_k| + |phi_p|) + 16)
    (2e-13 A_p after 2 min at 2 Hz). The two magnitudes are added, not the argument taken
    whole: the rounding of w t_k and of phi_p does not cancel where a large phase brings
    w t_k + phi_p near zero (a phase of -3600 deg exceeds the argument's form 2.6x).
    ``table`` = (cos psi_j, sin psi_j) of an earlier call with the same w and dt (a
    generator computes it once, :func:`sine_table`). The blocks are aligned on the global index, so
    chunks of any size and the whole record give the same numbers bit for bit.
    """
    K = SINE_ANCHOR_SAMPLES
    b0, b1 = k0 // K, -(-k1 // K)
    ct, st = sine_table(w, dt_s) if table is None else table
    phases, column = np.unique(ph, return_inverse=True)
    theta = w * (dt_s * (K * np.arange(b0, b1, dtype=np.int64)))[:, None] + phases[None, :]
    sa, ca = np.sin(theta), np.cos(theta)
    lo, hi = k0 - b0 * K, k1 - b0 * K
    n, m = k1 - k0, a.size
    alloc = np.empty if arena is None else arena.empty
    d, v = alloc((n, m)), alloc((n, m))
    aw = a * w
    for p in range(phases.size):
        s_p, c_p = sa[:, p, None], ca[:, p, None]
        sin = (s_p * ct + c_p * st).ravel()[lo:hi]
        cos = (c_p * ct - s_p * st).ravel()[lo:hi]
        for j in np.flatnonzero(column == p):
            np.multiply(sin, a[j], out=d[:, j])
            np.multiply(cos, aw[j], out=v[:, j])
    return d, v


def sine_chunks(
    model: Model,
    frequency_hz: float,
    duration_s: float,
    dt_s: float,
    chunk_samples: int = DEFAULT_CHUNK_SAMPLES,
    amplitudes_m=None,
    phases_deg=None,
) -> Iterator[WheelInputs]:
    """The record of :func:`wheelvib.excitation.sines.sine_inputs`, generated chunk by chunk.

    y0_p(t) = A_p sin(omega t + phi_p), y0'_p = A_p omega cos(omega t + phi_p), with
    t_k = k dt, computed as ``sine_inputs`` does (:func:`_sine_values`, anchors on the global
    sample index), so the samples are identical bit for bit.
    """
    if not (math.isfinite(frequency_hz) and frequency_hz > 0):
        raise ParameterError(f"sine frequency must be > 0 Hz, got {frequency_hz:g}")
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise ParameterError(f"duration must be > 0 s, got {duration_s:g}")
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ParameterError(f"dt must be > 0 s, got {dt_s:g}")
    if frequency_hz >= 0.5 / dt_s:
        raise ParameterError(
            f"sine frequency {frequency_hz:g} Hz is at or above the Nyquist frequency "
            f"{0.5 / dt_s:g} Hz of dt = {dt_s:g} s"
        )
    if not isinstance(chunk_samples, (int, np.integer)) or chunk_samples < 2:
        raise ParameterError(f"chunk_samples must be an integer >= 2, got {chunk_samples!r}")
    N = n_time_samples(duration_s, dt_s)
    a = np.asarray(model.input_amplitudes_m if amplitudes_m is None else amplitudes_m, float)
    ph = np.deg2rad(np.asarray(model.input_phases_deg if phases_deg is None else phases_deg, float))
    if a.shape != (len(model.inputs),) or ph.shape != a.shape:
        raise ParameterError(f"expected {len(model.inputs)} amplitudes and phases")
    w = 2 * np.pi * frequency_hz
    arena = OutputArena(N * (1 + 2 * a.size) + 64)
    table = sine_table(w, dt_s)  # once per generator: small chunks do not recompute it
    for k0, k1 in chunk_ranges(N, int(chunk_samples)):
        d, v = _sine_values(w, dt_s, a, ph, k0, k1, arena, table)
        yield generated_inputs(
            arena.arange_times(k0, k1, dt_s), d, v, model.input_names,
            f"sine {frequency_hz:g} Hz", dt_s,
        )  # fmt: skip
