"""ISO 8608:2016 random road profiles: class values, the displacement PSD, generation.

The standard fits measured profiles to the displacement power spectral density

    Gd(n) = Gd(n0) (n / n0)^-w,   n0 = 0.1 cycles/m, w = 2        (ISO 8608:2016, 5.3)

and classes A to H by Gd(n0). The class *value* used here is the geometric mean of the class,
the column "geometric mean" of ISO 8608:2016 Table 1 (16e-6 m^3 for class A, then x 4 per
class); the class *bounds* are a factor 2 either side (A: below 32e-6, B: 32e-6 to 128e-6, ...).
Some published generators use the upper bound as the class value, which is 3 dB too rough.
The table is transcribed in ``tests/data/iso8608_classes.csv`` with its source.

Generation ("random phase", Shinozuka & Jan 1972; Cebon & Newland 1983): the profile over one
period L_p is the finite Fourier series

    h(x) = sum_k A_k cos(2 pi n_k x + phi_k),   n_k = k / L_p,
    A_k = sqrt(2 Gd(n_k) dn),   dn = 1 / L_p,   phi_k ~ U(0, 2 pi) from a seeded generator,

for n_k inside the spatial band [n_min, n_max] (zero outside), evaluated on the grid
x = i dx by an inverse real FFT (:meth:`RandomProfile.sample`), or block by block as a
chirp-z transform of the band's lines (:meth:`RandomProfile.sample_block`, for long rides in
bounded memory; equal to round-off). Every line carries exactly the target power, so the
one-sided PSD of the profile equals Gd(n) in the band (no spectral scatter across seeds), and
the profile is stationary and close to Gaussian (central limit over many lines). Its slope
dh/dx is the exact derivative of the same series (spectral differentiation), and so is its
value at any shifted position x - a (Fourier shift), which is how rear wheels get the front
track delayed by the wheelbase without interpolation.

Band: a seated occupant is judged over 0.5-80 Hz (ISO 2631-1:1997, frequency weighting
band). At speed v the temporal frequency is f = v n, so the band that matters is
n = 0.5/v ... 80/v: at 0.5-2 m/s, 0.25-160 cycles/m (wavelengths 6 mm to 4 m). The default
band is therefore ``DEFAULT_BAND_CYCLES_PER_M = (0.25, 160)``; resolving 160 cycles/m needs
dx < 1/(2 * 160) = 3.1 mm (the Nyquist condition is enforced). Shorter waves than about the
contact-patch length are in reality filtered by the tyre (ISO 8608:2016, 6, Note 3): the rides
pass each wheel's lines through its footprint
(:func:`wheelvib.excitation.enveloping.enveloped_profile`); the profile itself is the road.

Left and right tracks: ``"identical"``, ``"independent"`` or ``"isotropic"`` (default). The
isotropic model (Dodds & Robson 1973, "The description of road surface roughness", J. Sound
Vib. 31(2)) assumes a statistically isotropic surface; for a line spectrum ~ n^-w the
coherence of two parallel tracks a distance B apart is real and equals

    rho(n) = 2 (z/2)^nu K_nu(z) / Gamma(nu),   z = 2 pi n B,  nu = w/2,

which for w = 2 is z K_1(z): tracks are fully coherent for long waves (n B << 1) and
independent for short ones.
"""

from __future__ import annotations

import functools
import math
import threading
from dataclasses import dataclass

import numpy as np
import scipy.fft
import scipy.special

from wheelvib.errors import ParameterError
from wheelvib.processes import available_cpus

#: Reference spatial frequency n0 [cycles/m] (ISO 8608:2016, 5.3).
N0_CYCLES_PER_M = 0.1
#: Default waviness w (ISO 8608:2016, 5.3).
DEFAULT_WAVINESS = 2.0
#: Default spatial band [cycles/m]: 0.5-80 Hz at 0.5-2 m/s (module docstring).
DEFAULT_BAND_CYCLES_PER_M = (0.25, 160.0)

#: Geometric-mean class values Gd(n0) [m^3] (ISO 8608:2016, Table 1, "geometric mean").
ISO8608_CLASS_MEAN_M3 = {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}

COHERENCE_MODELS = ("isotropic", "identical", "independent")


def class_value_m3(road_class: str) -> float:
    """Geometric-mean Gd(n0) [m^3] of an ISO 8608 class ``"A"`` ... ``"H"`` (Table 1).

    Parameters
    ----------
    road_class : str
        ISO 8608:2016 road class, "A" ... "H" (Table 1).
    """
    key = str(road_class).strip().upper()
    if key not in ISO8608_CLASS_MEAN_M3:
        raise ParameterError(
            f"unknown ISO 8608 road class {road_class!r}; use one of A, B, C, D, E, F, G, H"
        )
    return ISO8608_CLASS_MEAN_M3[key]


def class_bounds_m3(road_class: str) -> tuple[float, float]:
    """(lower, upper) bounds of a class [m^3]: geometric mean / 2 and x 2 (Table 1).

    Class A has no lower bound in the standard (returned as 0) and class H no upper bound
    (returned as ``inf``).

    Parameters
    ----------
    road_class : str
        ISO 8608:2016 road class, "A" ... "H" (Table 1).
    """
    g = class_value_m3(road_class)
    key = road_class.strip().upper()
    lower = 0.0 if key == "A" else g / 2.0
    upper = math.inf if key == "H" else 2.0 * g
    return lower, upper


def displacement_psd(
    n_cycles_per_m, gd_n0_m3: float, waviness: float = DEFAULT_WAVINESS
) -> np.ndarray:
    """One-sided displacement PSD Gd(n) = Gd(n0) (n/n0)^-w [m^3] (ISO 8608:2016, 5.3).

    Parameters
    ----------
    n_cycles_per_m : array_like
        Spatial frequencies n [cycles/m], > 0.
    gd_n0_m3 : float
        Gd(n0), displacement PSD at n0 = 0.1 cycles/m [m^3] (ISO 8608:2016, 5.3;
        :func:`wheelvib.excitation.class_value_m3`).
    waviness : float
        Waviness w, the exponent of Gd(n) = Gd(n0) (n/n0)^-w (ISO 8608:2016, 5.3; 2).
    """
    n = np.asarray(n_cycles_per_m, float)
    with np.errstate(divide="ignore"):
        return gd_n0_m3 * (n / N0_CYCLES_PER_M) ** (-waviness)


def track_coherence(
    n_cycles_per_m, track_width_m: float, model: str, waviness: float = 2.0
) -> np.ndarray:
    """Coherence rho(n) (real, in [0, 1]) between the left and right tracks.

    Parameters
    ----------
    n_cycles_per_m : array_like
    track_width_m : float
        Distance B between the wheel tracks [m].
    model : {"isotropic", "identical", "independent"}
        See the module docstring (isotropic: Dodds & Robson 1973).
    waviness : float
        w of the line spectrum (isotropic model only).
    """
    n = np.asarray(n_cycles_per_m, float)
    if model == "identical":
        return np.ones_like(n)
    if model == "independent":
        return np.zeros_like(n)
    if model != "isotropic":
        raise ParameterError(
            f"unknown track coherence model {model!r}; use one of {', '.join(COHERENCE_MODELS)}"
        )
    if not (np.isfinite(track_width_m) and track_width_m >= 0):
        raise ParameterError(f"track width must be >= 0 m, got {track_width_m!r}")
    nu = waviness / 2.0
    z = 2 * np.pi * np.abs(n) * track_width_m
    out = np.ones_like(z)
    pos = z > 0
    zp = z[pos]
    out[pos] = 2.0 * (zp / 2.0) ** nu * scipy.special.kv(nu, zp) / scipy.special.gamma(nu)
    # nan_to_num(nan=0) then clip to [0, 1], in place (+-inf clip to 1 and 0 either way)
    out[np.isnan(out)] = 0.0
    return np.clip(out, 0.0, 1.0, out=out)


def _check_band(band, dx_m: float) -> tuple[float, float]:
    n_lo, n_hi = (float(band[0]), float(band[1]))
    if not (math.isfinite(n_lo) and math.isfinite(n_hi) and 0 < n_lo < n_hi):
        raise ParameterError(
            f"spatial band must satisfy 0 < n_min < n_max, got ({n_lo!r}, {n_hi!r}) cycles/m"
        )
    nyq = 0.5 / dx_m
    if n_hi > nyq * (1 + 1e-12):
        raise ParameterError(
            f"dx = {dx_m:g} m is too coarse for the band up to {n_hi:g} cycles/m: the Nyquist "
            f"frequency is {nyq:g} cycles/m; use dx <= {0.5 / n_hi:.4g} m or lower n_max"
        )
    return n_lo, n_hi


@dataclass(frozen=True)
class RandomProfile:
    """A random-phase road profile as a Fourier series over one period, two tracks.

    Evaluate it with :meth:`sample` (the whole period, inverse FFT) or :meth:`sample_block`
    (any run of consecutive grid points, chirp-z transform, constant memory); the series is
    exact, so heights and slopes at any shifted position follow without interpolation.

    Only the lines inside the band are stored (``band_spectra``), so the object stays small
    for long roads (an hour at 1 m/s and a 1 mm grid: 2 x 0.29 M complex lines, 9 MB).

    Attributes
    ----------
    period_m : float
        L_p [m]; the profile repeats with this period.
    dx_m : float
        Grid spacing [m] of :meth:`sample`.
    band_spectra : ndarray of complex, shape (2, n_band)
        One-sided complex line amplitudes c_k of the right (0) and left (1) tracks for the
        lines k = k_first ... k_first + n_band - 1, with h(x) = sum_k Re{c_k exp(j 2 pi n_k x)};
        every other line is zero.
    k_first : int
    gd_n0_m3, waviness : float
    band_cycles_per_m : tuple of float
    coherence : str
    track_width_m : float
    seed : int or None
    description : str
    """

    period_m: float
    dx_m: float
    band_spectra: np.ndarray
    k_first: int
    gd_n0_m3: float
    waviness: float
    band_cycles_per_m: tuple[float, float]
    coherence: str
    track_width_m: float
    seed: int | None
    description: str = ""

    @property
    def n_points(self) -> int:
        return int(round(self.period_m / self.dx_m))

    @property
    def n_bins(self) -> int:
        """Number of one-sided lines N // 2 + 1 of the period."""
        return self.n_points // 2 + 1

    @property
    def n_cycles_per_m(self) -> np.ndarray:
        return np.arange(self.n_bins) / self.period_m

    @property
    def spectra(self) -> np.ndarray:
        """All one-sided lines, shape (2, N // 2 + 1) (zero outside the band)."""
        full = np.zeros((2, self.n_bins), dtype=complex)
        k0 = self.k_first
        full[:, k0 : k0 + self.band_spectra.shape[1]] = self.band_spectra
        return full

    def sample(self, shift_m: float = 0.0, track: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Heights h(x_i + shift) [m] and slopes dh/dx [-] on the grid x_i = i dx.

        The slope is the exact derivative of the Fourier series (multiplication of every line
        by j 2 pi n_k), not a finite difference.
        """
        c = self.spectra[track]
        n = self.n_cycles_per_m
        if shift_m != 0.0:
            c = c * np.exp(2j * np.pi * n * shift_m)
        N = self.n_points
        # h(x_i) = sum Re{c_k e^{j 2 pi k i / N}} = irfft(X) with X_k = c_k N / 2 (k > 0).
        X = c * (N / 2.0)
        h = scipy.fft.irfft(X, n=N)
        dh = scipy.fft.irfft(X * (2j * np.pi * n), n=N)
        return h, dh

    def sample_block(
        self, start: int, count: int, track: int = 0, shift_m: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """Heights and slopes at the grid points i = start, ..., start + count - 1 (mod N).

        Equal to ``sample(shift_m, track)`` at those points to round-off (about 1e-15 of the
        r.m.s. height), in memory proportional to ``count`` + the number of band lines: the
        partial sum is a chirp-z transform (Bluestein 1970), evaluated with two FFTs of length
        >= n_band + count per output. Phases are reduced modulo N in integers, so they stay
        exact for any ``start``.
        """
        return BlockSampler(self).sample(start, count, track, shift_m)

    def heights(self, track: int = 0) -> np.ndarray:
        """Heights [m] of track 0 (right) or 1 (left) on the grid."""
        return self.sample(0.0, track)[0]

    def distance_m(self) -> np.ndarray:
        """Grid distances i dx [m]."""
        return self.dx_m * np.arange(self.n_points)

    def to_dict(self) -> dict:
        """Metadata (not the spectra)."""
        return {
            "period_m": self.period_m,
            "dx_m": self.dx_m,
            "gd_n0_m3": self.gd_n0_m3,
            "waviness": self.waviness,
            "band_cycles_per_m": list(self.band_cycles_per_m),
            "coherence": self.coherence,
            "track_width_m": self.track_width_m,
            "seed": self.seed,
            "description": self.description,
        }


def sample_many(requests, workers: int | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """:meth:`RandomProfile.sample` of several ``(profile, shift_m, track)`` requests (the
    profiles of one period and grid: a road's tracks and footprint radii), bit for bit.

    The spectra are written into one array and transformed by one batched ``irfft``:
    pocketfft transforms rows in SIMD lanes with the operations of one row at a time (the
    same numbers, tested), and one large buffer in place of two fresh arrays per
    transform is most of the saving where first touching memory is dear (a random road's
    inputs: 0.22 -> 0.13 us/step on the 2-core VM, docs/performance.md). ``workers``:
    threads of the batched transform (default :data:`FFT_WORKERS`); each row is the same
    pocketfft call on either thread, so the numbers do not depend on it (tested)."""
    requests = list(requests)
    if not requests:
        return []
    N = requests[0][0].n_points
    if any(p.n_points != N for p, _, _ in requests):
        return [p.sample(shift, track) for p, shift, track in requests]
    nb = N // 2 + 1
    per = max(1, SAMPLE_MANY_BYTES // (2 * nb * 16))  # requests a batch (its spectra)
    if per < len(requests):
        return [got for i in range(0, len(requests), per)
                for got in sample_many(requests[i : i + per], workers)]  # fmt: skip
    # Without a shift, the lines above the band are +0 in sample() (zeros times N / 2 and
    # times j 2 pi n): irfft pads a shorter input with +0, so only the lines up to the
    # band's end are written. A shift keeps every line (0 exp(j phi) may be -0).
    top = max(p.k_first + p.band_spectra.shape[1] for p, _, _ in requests)
    width = nb if any(shift != 0.0 for _, shift, _ in requests) else min(nb, top)
    # the lines above ``width`` are the +0 irfft would pad with, written here: irfft's
    # padding (scipy's ``_fix_shape``) copied the spectra into fresh zeroed pages, which
    # cost more than the transforms (docs/performance.md, "Random road inputs")
    X = np.empty((2 * len(requests), nb), dtype=complex)
    X[:, width:] = 0.0
    full: dict[int, np.ndarray] = {}
    tw = (2j * np.pi * requests[0][0].n_cycles_per_m)[:width]
    for r, (p, shift_m, track) in enumerate(requests):
        if id(p) not in full:
            full[id(p)] = _spectra_to(p, width)
        c = full[id(p)][track]
        if shift_m != 0.0:
            c = c * np.exp(2j * np.pi * p.n_cycles_per_m * shift_m)
        np.multiply(c, N / 2.0, out=X[2 * r, :width])
        np.multiply(X[2 * r, :width], tw, out=X[2 * r + 1, :width])
    hd = _irfft_rows_over(X, N, fft_workers(workers))
    return [(hd[2 * r], hd[2 * r + 1]) for r in range(len(requests))]


def sample_many_into(requests, outs, workers: int | None = None) -> None:
    """:func:`sample_many` of ``(profile, shift_m, track)`` requests of one period, each
    request's (heights, slopes) written into ``outs[i]``, a float64 view of shape (2, N)
    with any strides (the columns of a chunked ride's inputs), bit for bit: the spectra of
    every row are :func:`sample_many`'s and each is transformed by the same pocketfft call,
    a request at a time through a reused work array of two rows (above
    :data:`SPLIT_MIN_POINTS`, 2 D rows of N / D points: :func:`_sample_into_split`; the
    whole period's spectra of a ride are never held at once). ``workers`` (default
    :data:`FFT_WORKERS`): threads, each with its own work array and requests (pocketfft
    releases the GIL; each call's numbers do not depend on the thread). Without scipy's
    private ``pypocketfft``, :func:`sample_many`'s rows are copied in."""
    requests, outs = list(requests), list(outs)
    if not requests:
        return
    N = requests[0][0].n_points
    # pocketfft does not check the shape of its output: a short one is written past its
    # end (the review of ``hour``), so every output is checked first
    if len(outs) != len(requests):
        raise ValueError(f"{len(requests)} requests, {len(outs)} outputs")
    for i, ((p, _, _), out) in enumerate(zip(requests, outs, strict=True)):
        if out.shape != (2, p.n_points) or out.dtype != np.float64:
            raise ValueError(f"output {i} of sample_many_into: {out.dtype} {out.shape}, "
                             f"not float64 (2, {p.n_points})")  # fmt: skip
    if _pocketfft_c2r() is None or any(p.n_points != N for p, _, _ in requests):
        for (h, dh), out in zip(sample_many(requests), outs, strict=True):
            out[0], out[1] = h, dh
        return
    if fft_workers(workers) < 2 or len(requests) < 2:
        _sample_into(requests, outs)
        return
    errors: list[BaseException] = []

    def half() -> None:  # the other thread's error is raised here, not printed and lost
        try:
            _sample_into(requests[1::2], outs[1::2])
        except BaseException as exc:  # noqa: BLE001 - re-raised in the caller below
            errors.append(exc)

    other = threading.Thread(target=half, name="wheelvib-fft")
    other.start()
    try:
        _sample_into(requests[::2], outs[::2])
    finally:
        other.join()
    if errors:
        raise errors[0]


#: Periods [grid points] above which :func:`sample_many_into` transforms a request as D
#: interleaved transforms of N / D points (:func:`_split_factor`; task ``long``): at most
#: 2^19, the periods of main's chunked whole route, keep the one transform of N points.
SPLIT_MIN_POINTS = 1 << 19


def _split_factor(N: int, top: int) -> int:
    """D of the split transform of a period of N points whose lines end below ``top``:
    the largest D <= 6 dividing N with every line below the sub-transforms' Nyquist line
    (top <= (N / D) // 2, so that each sub-spectrum is the lines themselves, no alias);
    1 (one transform) for a period of at most :data:`SPLIT_MIN_POINTS`. At 1 kHz the
    0.5-80 Hz band ends at 0.08 N: D up to 6."""
    if N <= SPLIT_MIN_POINTS:
        return 1
    for d in (6, 5, 4, 3, 2):
        if N % d == 0 and top <= (N // d) // 2:
            return d
    return 1


#: Residues of the split transform given to one pocketfft call (:func:`_sample_into_split`,
#: task ``hour``): 6, every residue of a request in one call (D <= 6). Each call of
#: scipy's pocketfft allocates work buffers of 4 rows of the sub-transform (19 MB at
#: 1 h), which glibc maps afresh and faults in on every call once they exceed its
#: (dynamic) mmap threshold: about 4,700 page faults a call, 5-6 us each on the 2-core
#: VM. A call a request instead of a call a residue: 4 calls an hour instead of 24, the
#: 60-min inputs' page faults 115,000 -> 8,000 and the bench's 10-60 min inputs 0.26-0.29
#: -> 0.14-0.15 us/step (docs/performance.md, "The hour's inputs (`hour`)"). The price:
#: the work array of every residue (16 bytes a point of the period) and the D residues'
#: phase factors, partly paid back by building a request's lines at its call: traced
#: 93 -> 103 bytes a point, resident 96 -> 100, within ``road_spec.record_cost``'s 117.
SPLIT_RESIDUES = 6


def _sample_into_split(requests, outs, D: int) -> None:
    """:func:`_sample_into` of a long period as D interleaved transforms: with M = N / D
    and every line k below M / 2, the samples i = D j + r are

        h_{Dj+r} = (1/N) sum_k X_k w_N^{k (Dj + r)} = (1/D) irfft_M(X_k w_N^{k r})_j,

    one inverse real FFT of M points per residue r. The same finite Fourier series as the
    one transform of N points, to round-off (5e-16 to 7.5e-16 of the largest value), at about 0.7 of
    its time on the 2-core VM (docs/performance.md, "Long random rides (`long`)").

    :data:`SPLIT_RESIDUES` residues r0 ... r0 + R - 1 go through one pocketfft call: the
    work array Y of shape (2, R, M / 2 + 1) (heights, slopes x residues) and the output
    ``out[:, r0 + i + Dj]`` as a (2, R, M) strided view of the same memory
    (:func:`_residue_view`). Fewer calls, fewer of pocketfft's per-call work buffers
    faulted in (the 60-min ride's inputs: docs/performance.md, "The hour's inputs
    (`hour`)"); neighbouring samples are written by one call. pocketfft's rows are the same
    numbers in any SIMD lane or alone (:func:`_pocketfft_c2r` checks 2-D calls of 2 and 8
    rows; this 3-D form of up to 12 rows into a strided view is checked by the tests), so
    the samples are those of one call a residue bit for bit."""
    p0 = requests[0][0]
    N = p0.n_points
    M = N // D
    mb = M // 2 + 1
    tops = [p.k_first + p.band_spectra.shape[1] for p, _, _ in requests]
    top = max(tops)
    n = np.arange(top) / p0.period_m
    tw = 2j * np.pi * n
    R = max(1, min(SPLIT_RESIDUES, D))
    Y = np.empty((2, R, mb), dtype=complex)
    Y[:, :, top:] = 0.0
    c2r = _pocketfft_c2r()
    k = np.arange(top, dtype=np.int64)
    for r0 in range(0, D, R):
        rs = range(r0, min(r0 + R, D))
        W = Y[:, : len(rs)]
        phases = []
        for r in rs:
            phase = _cis(((k * r) % N) * (2.0 * np.pi / N))  # w_N^{k r}, reduced modulo N
            phase *= 1.0 / D
            phases.append(phase)
        for (p, shift_m, track), t, out in zip(requests, tops, outs, strict=True):
            # a request's heights' and slopes' lines, built where they are used (one block
            # of residues: once, and not held for the other requests' transforms)
            h, dh = _split_lines(p, shift_m, track, t, n, tw, N)
            for i, phase in enumerate(phases):
                np.multiply(h, phase[:t], out=W[0, i, :t])
                np.multiply(dh, phase[:t], out=W[1, i, :t])
            del h, dh
            if t < top:
                W[:, :, t:top] = 0.0
            c2r(W, (2,), M, False, 2, _residue_view(out, D, r0, len(rs)), 1)


def _split_lines(p, shift_m, track, t, n, tw, N):
    """The lines below ``t`` of a request's heights and slopes, times N / 2 (irfft's
    scale): the lines above the band are zero (any shift), so only the band's are built."""
    c = _spectra_to(p, t)[track]
    if shift_m != 0.0:
        c = c * np.exp(2j * np.pi * n[:t] * shift_m)
    h = c * (N / 2.0)
    return h, h * tw[:t]


def _residue_view(out: np.ndarray, D: int, r0: int, R: int) -> np.ndarray:
    """The samples r0 + i + D j (i < R, j < N / D) of a (2, N) float64 view ``out`` (any
    strides) as a (2, R, N / D) view of its memory (never a copy): ``[h, i, j]`` is
    ``out[h, r0 + i + D j]``. as_strided checks nothing, so the bounds are checked here
    (the review of ``hour``: a wrong view is written past its array by pocketfft)."""
    if out.ndim != 2 or out.shape[0] != 2 or out.shape[1] % D or not 0 <= r0 <= r0 + R <= D:
        raise ValueError(f"residues {r0}..{r0 + R - 1} of {D} of an array of shape {out.shape}")
    s0, s1 = out.strides
    view = np.lib.stride_tricks.as_strided(
        out[:, r0:], shape=(2, R, out.shape[1] // D), strides=(s0, s1, D * s1)
    )
    return view


def _sample_into(requests, outs) -> None:
    """:func:`sample_many_into`'s loop on one thread (one work array); a period above
    :data:`SPLIT_MIN_POINTS` as :func:`_sample_into_split`."""
    N = requests[0][0].n_points
    top = max(p.k_first + p.band_spectra.shape[1] for p, _, _ in requests)
    D = _split_factor(N, top)
    if D > 1:
        _sample_into_split(requests, outs, D)
        return
    nb = N // 2 + 1
    X = np.empty((2, nb), dtype=complex)
    # sample_many's rows: their lines up to the band's end (every line if shifted), +0 above
    widths = [nb if shift_m != 0.0 else min(nb, p.k_first + p.band_spectra.shape[1])
              for p, shift_m, _ in requests]  # fmt: skip
    # j 2 pi n_k of the lines written, elementwise those of 2j pi n_cycles_per_m (the
    # lines above the band are not built: 12 bytes a grid point less of a long period)
    tw = 2j * np.pi * (np.arange(max(widths)) / requests[0][0].period_m)
    c2r = _pocketfft_c2r()
    written = 0  # X[:, :written] may hold an earlier request's lines
    for (p, shift_m, track), out, width in zip(requests, outs, widths, strict=True):
        c = _spectra_to(p, width)[track]
        if shift_m != 0.0:
            c = c * np.exp(2j * np.pi * p.n_cycles_per_m * shift_m)
        np.multiply(c, N / 2.0, out=X[0, :width])
        np.multiply(X[0, :width], tw[:width], out=X[1, :width])
        if not written:
            X[:, width:] = 0.0
        elif written > width:
            X[:, width:written] = 0.0
        written = max(written, width)
        c2r(X, (1,), N, False, 2, out, 1)


@functools.cache
def _pocketfft_c2r():
    """The transform :func:`scipy.fft.irfft` calls (scipy's pocketfft ``c2r``, the norm of
    irfft), taken directly with an output array: a private scipy module, used only after
    it was found and gave irfft's numbers bit for bit, once per process, into a strided
    output and over its own input, for an even and an odd length; otherwise None (the
    callers use irfft and copy)."""
    try:
        from scipy.fft._pocketfft import pypocketfft

        c2r = pypocketfft.c2r
        rng = np.random.default_rng(0)
        for N in (270, 135):
            X = rng.normal(size=(2, N // 2 + 1)) + 1j * rng.normal(size=(2, N // 2 + 1))
            ref = scipy.fft.irfft(X, n=N, axis=-1)
            cols = np.full((N, 3), np.nan)
            if c2r(X, (1,), N, False, 2, cols[:, ::2].T, 1) is None:
                return None
            over = X.copy()
            c2r(over, (1,), N, False, 2, over.view(np.float64)[:, :N], 1)
            if not (np.array_equal(cols[:, ::2].T, ref)
                    and np.array_equal(over.view(np.float64)[:, :N], ref)):  # fmt: skip
                return None
            # the rows of two-row calls (sample_many_into) equal those of one call over
            # all rows (sample_many, irfft of a ride's 8 rows): pocketfft's multi-row
            # vector path computes each row as a single row, on this build
            many = rng.normal(size=(8, N // 2 + 1)) + 1j * rng.normal(size=(8, N // 2 + 1))
            whole = scipy.fft.irfft(many, n=N, axis=-1)
            pairs = np.empty_like(whole)
            for r in range(0, 8, 2):
                c2r(many[r : r + 2], (1,), N, False, 2, pairs[r : r + 2], 1)
            over8 = many.copy()  # and written over its own input (_irfft_rows_over)
            c2r(over8, (1,), N, False, 2, over8.view(np.float64)[:, :N], 1)
            if not (np.array_equal(pairs, whole)
                    and np.array_equal(over8.view(np.float64)[:, :N], whole)):  # fmt: skip
                return None
        return c2r
    except Exception:  # noqa: BLE001 - scipy's internals moved: irfft is called
        return None


def _irfft_rows_over(X: np.ndarray, N: int, workers: int) -> np.ndarray:
    """``scipy.fft.irfft(X, n=N, axis=-1)`` of the rows of ``X`` (C-ordered, N // 2 + 1
    columns), written over ``X``: the same pocketfft call (``c2r``, the norm of irfft) with
    its output given as the rows' first N doubles, so the period takes one buffer of fresh
    pages, not two (first touching memory is dear on the 2-core VM, docs/performance.md).
    pocketfft copies a row's input to its work buffer before it writes that row's output,
    and no row's output overlaps another row's input, so the numbers are those of irfft
    (tested). Without scipy's private ``pypocketfft`` (:func:`_pocketfft_c2r`), irfft."""
    c2r = _pocketfft_c2r()
    if c2r is None:
        return scipy.fft.irfft(X, n=N, axis=-1, workers=workers)
    return c2r(X, (X.ndim - 1,), N, False, 2, X.view(np.float64)[:, :N], workers)


def _spectra_to(p: RandomProfile, width: int) -> np.ndarray:
    """``p.spectra[:, :width]`` (the lines below ``width``), built without the others."""
    full = np.zeros((2, width), dtype=complex)
    k0 = p.k_first
    k1 = min(width, k0 + p.band_spectra.shape[1])
    full[:, k0:k1] = p.band_spectra[:, : k1 - k0]
    return full


#: Largest spectra array of one batch of :func:`sample_many` [bytes] (32 MB: the four
#: requests of a chunked ride's whole period of 2^19 points; longer in-memory periods are
#: transformed a request at a time, as :meth:`RandomProfile.sample` does).
SAMPLE_MANY_BYTES = 1 << 25

#: Threads of a random road's whole-period transforms (:func:`sample_many`, in memory:
#: pocketfft's threads over the batch's rows; :func:`sample_many_into`, chunked: the
#: requests shared between two threads), at most the CPUs this process may use. Each row
#: is the same pocketfft computation on any thread, so the realisation does not depend on
#: it (tested). 1 by default: a second thread cut no wall time on the shared 2-core VM
#: and cost CPU (docs/performance.md, "Random road inputs (`rnd`)"); for the hour's
#: split transforms (task ``hour``) it cut the inputs' wall time by 10-30 % with the other
#: core half busy, at 10-30 % more CPU, nothing measurable with both cores busy, and it
#: holds a second work array and phase factors (29-32 bytes a point more than one thread,
#: the review of ``hour``; ``road_spec.record_cost`` adds 32 a point for every thread
#: beyond the first): not the default.
FFT_WORKERS = 1


def fft_workers(workers: int | None = None) -> int:
    """The threads a random road's period is transformed on: ``workers``, or
    :data:`FFT_WORKERS`, bounded by the CPUs available (at least 1;
    :func:`wheelvib.processes.available_cpus`, the count ``analysis.streaming`` takes)."""
    want = FFT_WORKERS if workers is None else workers
    return max(1, min(int(want), available_cpus()))


def _cis(theta: np.ndarray) -> np.ndarray:
    """exp(j theta) filled into one complex array (fewer temporaries than np.exp(1j theta))."""
    out = np.empty(theta.shape, dtype=complex)
    np.cos(theta, out=out.real)
    np.sin(theta, out=out.imag)
    return out


class BlockSampler:
    """Evaluates consecutive grid blocks of a :class:`RandomProfile` (chirp-z transform).

    With N grid points per period, lines k = k0 + l (l < K) and w = exp(j 2 pi / N), the
    samples i = s + q (q < B) are

        h_{s+q} = Re{ w^{k0 q} sum_l a_l w^{l q} },   a_l = c_{k0+l} w^{(k0+l) s},

    and l q = (l^2 + q^2 - (q - l)^2) / 2 turns the sum into a convolution with the chirp
    w^{-m^2/2} (Bluestein), done by FFT. The chirp's FFT is cached per block length.
    """

    def __init__(self, profile: RandomProfile) -> None:
        self.profile = profile
        self.N = profile.n_points
        self.k0 = int(profile.k_first)
        self.K = int(profile.band_spectra.shape[1])
        self._kernel: dict[int, tuple[int, np.ndarray, np.ndarray]] = {}
        # chirp w^{l^2/2} = exp(j pi (l^2 mod 2N) / N) on the lines
        self._chirp_l = self._chirp(np.arange(self.K, dtype=np.int64))
        self._a = np.empty(self.K, dtype=complex)
        self._u = np.empty(0, dtype=complex)

    def _two_pi_n(self, b0: int, b1: int) -> np.ndarray:
        """2 pi n_k [rad/m] of the lines k0 + b0 ... k0 + b1 - 1."""
        return 2.0 * np.pi * (np.arange(self.k0 + b0, self.k0 + b1) / self.profile.period_m)

    def _chirp(self, m: np.ndarray, sign: float = 1.0) -> np.ndarray:
        """exp(sign j pi (m^2 mod 2N) / N) = w^{sign m^2 / 2}."""
        r = np.multiply(m, m)
        r %= np.int64(2 * self.N)
        theta = r.astype(float)
        del r
        theta *= sign * np.pi / self.N
        return _cis(theta)

    def _kernel_fft(self, count: int) -> tuple[int, np.ndarray, np.ndarray]:
        """(L, FFT of the chirp kernel, outer factor) for blocks of ``count`` points.

        One length is kept; the work buffers are allocated once (repeated allocation and
        release of blocks of megabytes fragments the heap and grows the resident memory).
        """
        if count not in self._kernel:
            self._kernel = {}
            L = scipy.fft.next_fast_len(self.K + count - 1)
            v = np.zeros(L, dtype=complex)
            v[:count] = self._chirp(np.arange(count, dtype=np.int64), -1.0)
            if self.K > 1:  # v[L - n] = w^{-n^2/2}, n = 1 ... K - 1
                v[L - self.K + 1 :] = self._chirp(
                    np.arange(self.K - 1, 0, -1, dtype=np.int64), -1.0
                )
            V = scipy.fft.fft(v, overwrite_x=True)
            del v
            q = np.arange(count, dtype=np.int64)
            # outer factor w^{q^2/2} w^{k0 q} = exp(j pi ((q^2 + 2 k0 q) mod 2N) / N)
            outer = _cis(np.pi * (((q * q + 2 * self.k0 * q) % (2 * self.N)) / self.N))
            self._kernel = {count: (L, V, outer)}
            self._u = np.empty(L, dtype=complex)
        return self._kernel[count]

    def sample(
        self, start: int, count: int, track: int = 0, shift_m: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """(h, dh/dx) at grid points start ... start + count - 1 (see the class docstring)."""
        if count < 1:
            raise ParameterError(f"block length must be >= 1, got {count!r}")
        L, V, outer = self._kernel_fft(int(count))
        K = self.K
        # a_l = c_{k0+l} w^{(k0+l) start} w^{l^2/2}, phases reduced modulo N in integers;
        # computed in sub-blocks of lines so that the temporaries stay small
        a = self._a
        s0 = np.int64(int(start) % self.N)
        c = self.profile.band_spectra[track]
        for b0 in range(0, K, _LINE_BLOCK):
            b1 = min(K, b0 + _LINE_BLOCK)
            r = np.arange(self.k0 + b0, self.k0 + b1, dtype=np.int64)
            r *= s0
            r %= np.int64(self.N)
            seg = _cis(r * (2.0 * np.pi / self.N))
            seg *= c[b0:b1]
            seg *= self._chirp_l[b0:b1]
            if shift_m != 0.0:
                seg *= _cis(self._two_pi_n(b0, b1) * shift_m)
            a[b0:b1] = seg
        out = []
        u = self._u
        for deriv in (False, True):
            u[:K] = a
            u[K:] = 0.0
            if deriv:  # d/dx: every line times j 2 pi n_k
                for b0 in range(0, K, _LINE_BLOCK):
                    b1 = min(K, b0 + _LINE_BLOCK)
                    u[b0:b1] *= 1j * self._two_pi_n(b0, b1)
            U = scipy.fft.fft(u, overwrite_x=True)
            U *= V
            S = scipy.fft.ifft(U, overwrite_x=True)
            res = S[:count]
            res *= outer
            out.append(res.real.copy())
            del U, S, res
        return out[0], out[1]


class MultiBlockSampler:
    """:meth:`BlockSampler.sample` of several ``(profile, track, shift_m)`` requests at once
    (a road's tracks and footprint radii: profiles of one period, grid and band), bit for
    bit.

    What the requests share is computed once: the chirp kernel and its FFT, the phase
    factors w^{(k0+l) start} of a block. Each request's two rows (heights, slopes) fill
    pocketfft's SIMD lanes in one transform and one inverse (the same numbers as one row at
    a time, tested), in one work array of 2 x L values (L >= lines + block) kept from block
    to block. Batching more rows (for a second thread) would hold 2 x L values more a
    request, which a 27-min ride's chunked memory test does not allow
    (tests/test_ride_streaming.py)."""

    def __init__(self, requests) -> None:
        self.requests = list(requests)
        if not self.requests:
            raise ParameterError("no profile to sample")
        first = self.requests[0][0]
        shape = (first.n_points, first.k_first, first.band_spectra.shape[1])
        for p, _, _ in self.requests:
            if (p.n_points, p.k_first, p.band_spectra.shape[1]) != shape:
                raise ParameterError("the profiles of one batch need one period, grid and band")
        self._one = BlockSampler(first)
        self._per = 1  # requests a transform
        self._rows = np.empty((0, 0), dtype=complex)

    def sample(self, start: int, count: int) -> list[tuple[np.ndarray, np.ndarray]]:
        """[(h, dh/dx)] at grid points start ... start + count - 1, one pair per request
        (:meth:`BlockSampler.sample` of each)."""
        if count < 1:
            raise ParameterError(f"block length must be >= 1, got {count!r}")
        one = self._one
        L, V, outer = one._kernel_fft(int(count))
        K = one.K
        if self._rows.shape != (2 * self._per, L):
            self._rows = np.empty((2 * self._per, L), dtype=complex)
        s0 = np.int64(int(start) % one.N)
        phase = np.empty(K, dtype=complex)
        for b0 in range(0, K, _LINE_BLOCK):  # w^{(k0+l) start}, phases reduced modulo N
            b1 = min(K, b0 + _LINE_BLOCK)
            r = np.arange(one.k0 + b0, one.k0 + b1, dtype=np.int64)
            r *= s0
            r %= np.int64(one.N)
            phase[b0:b1] = _cis(r * (2.0 * np.pi / one.N))
        out = []
        for g0 in range(0, len(self.requests), self._per):
            batch = self.requests[g0 : g0 + self._per]
            U = self._rows[: 2 * len(batch)]
            for i, (p, track, shift_m) in enumerate(batch):
                for b0 in range(0, K, _LINE_BLOCK):  # BlockSampler.sample's a_l
                    b1 = min(K, b0 + _LINE_BLOCK)
                    seg = U[2 * i, b0:b1]
                    np.multiply(phase[b0:b1], p.band_spectra[track, b0:b1], out=seg)
                    seg *= one._chirp_l[b0:b1]
                    two_pi_n = one._two_pi_n(b0, b1)
                    if shift_m != 0.0:
                        seg *= _cis(two_pi_n * shift_m)
                    U[2 * i + 1, b0:b1] = seg
                    U[2 * i + 1, b0:b1] *= 1j * two_pi_n  # d/dx: each line times j 2 pi n_k
            U[:, K:] = 0.0
            U = scipy.fft.fft(U, axis=-1, overwrite_x=True)  # in place
            U *= V
            U = scipy.fft.ifft(U, axis=-1, overwrite_x=True)
            res = U[:, :count]
            res *= outer
            out += [(res[2 * i].real.copy(), res[2 * i + 1].real.copy()) for i in range(len(batch))]
        return out


#: Lines drawn per call of the random generator while building a profile (bounds memory).
_DRAW_BLOCK = 1 << 18
#: Lines whose amplitude and coherence are computed at once (bounds the temporaries).
_LINE_BLOCK = 1 << 15


def _draw_band(rng: np.random.Generator, n_total: int, k0: int, k1: int, high: float):
    """Draws ``rng.uniform(0, high, n_total)`` in blocks and keeps elements k0..k1-1.

    A Generator's stream does not depend on how the draws are split into calls, so this
    equals slicing the single big draw (tested) without holding it.
    """
    bg = rng.bit_generator
    if type(bg) is np.random.PCG64:
        # PCG64 gives a double from one 64-bit output: the draws outside the band are
        # skipped by advancing the stream past them (the same numbers, fewer draws)
        bg.advance(k0)
        kept = [rng.uniform(0.0, high, size=min(_DRAW_BLOCK, k1 - b0)) for b0 in
                range(k0, k1, _DRAW_BLOCK)]  # fmt: skip
        bg.advance(n_total - k1)
        return np.concatenate(kept) if kept else np.zeros(0)
    kept = []
    for b0 in range(0, n_total, _DRAW_BLOCK):
        b1 = min(n_total, b0 + _DRAW_BLOCK)
        block = rng.uniform(0.0, high, size=b1 - b0)
        lo, hi = max(k0, b0), min(k1, b1)
        if lo < hi:
            kept.append(block[lo - b0 : hi - b0].copy())
    return np.concatenate(kept) if kept else np.zeros(0)


#: Lines of one bound of :func:`_same_phase`.
_COHERENCE_GROUP = 32


def _same_phase(n, pick, track_width_m: float, coherence: str, waviness: float) -> np.ndarray:
    """``pick < track_coherence(n, ...)`` for ascending ``n`` (the left track's lines that
    take the right track's phase), the coherence evaluated only where that can hold.

    rho(n) = 2 (z/2)^nu K_nu(z) / Gamma(nu) decreases with z = 2 pi n B
    (d/dz z^nu K_nu(z) = -z^nu K_{nu-1}(z) < 0), so rho at the first line of a group of
    :data:`_COHERENCE_GROUP` lines bounds the group's (with a margin of 1e-9, far above the
    rounding of K_nu): a line whose draw is above the bound is not coherent, and the others
    are compared with their own rho, computed element by element as over the whole band
    (the same numbers, tested). The Bessel function was half a random profile's cost; few
    lines need it (rho < 0.02 above z = 5 while the draws are uniform on [0, 1))."""
    if coherence != "isotropic":
        return pick < track_coherence(n, track_width_m, coherence, waviness)
    G = _COHERENCE_GROUP
    bound = np.repeat(track_coherence(n[::G], track_width_m, coherence, waviness), G)
    cand = np.flatnonzero(pick < bound[: n.size] * (1.0 + 1e-9) + np.finfo(float).tiny)
    same = np.zeros(n.size, dtype=bool)
    if cand.size:
        same[cand] = pick[cand] < track_coherence(n[cand], track_width_m, coherence, waviness)
    return same


def generate_profile(
    gd_n0_m3: float,
    length_m: float,
    dx_m: float,
    seed: int | None = None,
    waviness: float = DEFAULT_WAVINESS,
    band_cycles_per_m=DEFAULT_BAND_CYCLES_PER_M,
    coherence: str = "isotropic",
    track_width_m: float = 0.56,
    description: str = "",
) -> RandomProfile:
    """Generate a two-track random-phase ISO 8608 profile (module docstring).

    Parameters
    ----------
    gd_n0_m3 : float
        Gd(n0) [m^3] (see :func:`class_value_m3`).
    length_m : float
        Length needed [m]; the period is the next FFT-friendly multiple of ``dx_m`` at or
        above it.
    dx_m : float
        Grid spacing [m]; must resolve the band (dx <= 1 / (2 n_max)).
    seed : int, optional
        Seed of ``numpy.random.default_rng``: same seed, same profile.
    waviness : float
        w (ISO 8608:2016, 5.3; 2 by default).
    band_cycles_per_m : (float, float)
        Lines outside [n_min, n_max] are zero.
    coherence : {"isotropic", "identical", "independent"}
        Left/right track model (:func:`track_coherence`).
    track_width_m : float
        Distance between the tracks [m] (isotropic model).
    description : str
        Text kept in the profile (its provenance).

    Returns
    -------
    RandomProfile

    Notes
    -----
    The random numbers are those of ``rng.uniform(0, 2 pi, (2, N // 2 + 1))`` (right and
    left phases of every line) followed by ``rng.uniform(0, 1, N // 2 + 1)`` (the coherence
    draw), as in one call each; they are drawn in blocks and only the band's lines kept.
    """
    for name, v in (("length", length_m), ("dx", dx_m), ("Gd(n0)", gd_n0_m3)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ParameterError(f"{name} must be > 0, got {v}")
    if not (math.isfinite(waviness) and waviness > 0):
        raise ParameterError(f"waviness w must be > 0, got {waviness:g}")
    n_lo, n_hi = _check_band(band_cycles_per_m, dx_m)
    if coherence not in COHERENCE_MODELS:
        raise ParameterError(
            f"unknown track coherence model {coherence!r}; use one of {', '.join(COHERENCE_MODELS)}"
        )
    N = scipy.fft.next_fast_len(int(math.ceil(length_m / dx_m - 1e-9)), real=True)
    if N > 400_000_000:
        raise ParameterError(
            f"a road of {length_m:g} m at dx = {dx_m:g} m needs {N} profile points (over 4e8); "
            "reduce the length (for a ride: speed x duration) or increase dx"
        )
    period = N * dx_m
    n_bins = N // 2 + 1
    # in-band lines: the same floating-point test on n_k = k / L_p as over the whole grid
    k_est_lo = max(1, int(math.floor(n_lo * period)) - 2)
    k_est_hi = min(n_bins - 1, int(math.ceil(n_hi * period)) + 2)
    k = np.arange(k_est_lo, k_est_hi + 1)
    n = k / period
    sel = (n >= n_lo) & (n <= n_hi) & (n > 0)
    if N % 2 == 0:
        sel &= k != N // 2  # the Nyquist line cannot carry a random phase
    if not np.any(sel):
        raise ParameterError(
            f"no spectral line of the {period:g} m profile falls in the band "
            f"[{n_lo:g}, {n_hi:g}] cycles/m; lengthen the profile"
        )
    k = k[sel]
    k0, k1 = int(k[0]), int(k[-1]) + 1
    n = k / period
    rng = np.random.default_rng(seed)
    phase_right = _draw_band(rng, n_bins, k0, k1, 2.0 * np.pi)
    phase_other = _draw_band(rng, n_bins, k0, k1, 2.0 * np.pi)
    pick = _draw_band(rng, n_bins, k0, k1, 1.0)
    spectra = np.empty((2, k.size), dtype=complex)
    for b0 in range(0, k.size, _LINE_BLOCK):  # in blocks of lines: bounded temporaries
        sl = slice(b0, b0 + _LINE_BLOCK)
        nb = n[sl]
        amp = np.sqrt(2.0 * displacement_psd(nb, gd_n0_m3, waviness) / period)
        # Partial coherence with exact line power on both tracks: line k of the left track
        # takes the right track's phase with probability rho(n_k), else an independent
        # phase, so that E[c_left c_right*] = rho Gd dn: the cross-spectrum of the model.
        same = _same_phase(nb, pick[sl], track_width_m, coherence, waviness)
        phase_left = np.where(same, phase_right[sl], phase_other[sl])
        spectra[0, sl] = amp * np.exp(1j * phase_right[sl])
        spectra[1, sl] = amp * np.exp(1j * phase_left)
    del phase_right, phase_other, pick
    return RandomProfile(
        period_m=period,
        dx_m=dx_m,
        band_spectra=spectra,
        k_first=k0,
        gd_n0_m3=gd_n0_m3,
        waviness=waviness,
        band_cycles_per_m=(n_lo, n_hi),
        coherence=coherence,
        track_width_m=track_width_m,
        seed=seed,
        description=description
        or f"ISO 8608 Gd(n0) = {gd_n0_m3:.4g} m^3, w = {waviness:g}, band "
        f"{n_lo:g}-{n_hi:g} cycles/m, seed {seed}",
    )


def iso8608_profile(
    road_class: str,
    length_m: float,
    dx_m: float,
    seed: int | None = None,
    **kwargs,
) -> RandomProfile:
    """:func:`generate_profile` for an ISO 8608 class (geometric-mean value, Table 1).

    Parameters
    ----------
    road_class : str
        ISO 8608:2016 road class, "A" ... "H" (Table 1).
    length_m : float
        Length needed [m] (:func:`generate_profile`).
    dx_m : float
        Grid spacing [m].
    seed : int, optional
        Seed of ``numpy.random.default_rng``: same seed, same profile.
    """
    g = class_value_m3(road_class)
    desc = (
        f"ISO 8608:2016 class {road_class.strip().upper()} (Gd(n0) = {g:.4g} m^3, geometric "
        f"mean of Table 1), seed {seed}"
    )
    return generate_profile(g, length_m, dx_m, seed=seed, description=desc, **kwargs)
