"""Fourier analysis of time histories (seed paper eq. 28) and Welch PSD estimates.

The paper writes the transform with exp(+j omega t); numpy and this module use the usual
engineering sign exp(-j omega t). Amplitudes (what the paper uses) do not depend on the sign.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import scipy.fft

from wheelvib.errors import InputDataError, ParameterError
from wheelvib.jit import NUMBA_AVAILABLE, njit_exact


def _signal():
    """:mod:`scipy.signal`, imported on first use: the ride kernels import this module for
    the streaming spectra but a ride that asks for none does not need it (issue 24)."""
    import scipy.signal

    return scipy.signal


def amplitude_spectrum(
    signal, dt_s: float, window: str = "rectangular"
) -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum.

    A sine of amplitude A whose frequency falls on a bin shows amplitude A at that bin
    (rectangular window); with ``window="hann"`` the amplitude is corrected for the window's
    coherent gain (0.5).

    Parameters
    ----------
    signal : array_like, shape (N,) or (N, k)
    dt_s : float
        Sample interval [s].
    window : {"rectangular", "hann"}

    Returns
    -------
    frequency_hz : ndarray, shape (N//2 + 1,)
    amplitude : ndarray, shape (N//2 + 1,) or (N//2 + 1, k)
        In the signal's unit.
    """
    x = np.asarray(signal, float)
    if x.shape[0] < 2:
        raise ParameterError("need at least two samples for a spectrum")
    if not (np.isfinite(dt_s) and dt_s > 0):
        raise ParameterError(f"dt must be > 0 s, got {dt_s!r}")
    n = x.shape[0]
    if window == "rectangular":
        w = np.ones(n)
    elif window == "hann":
        w = np.hanning(n)
    else:
        raise ParameterError(f"unknown window {window!r}; use 'rectangular' or 'hann'")
    gain = w.sum()
    shape = (n,) + (1,) * (x.ndim - 1)
    X = np.fft.rfft(x * w.reshape(shape), axis=0)
    amp = np.abs(X) / gain
    amp[1:] *= 2.0
    if n % 2 == 0:
        amp[-1] /= 2.0
    return np.fft.rfftfreq(n, dt_s), amp


def steady_state_phasor(
    time_s, signal, frequency_hz: float, periods: int | None = None
) -> np.ndarray:
    """Complex amplitude X of x(t) ~ Re{X exp(j omega t)} over the last whole periods.

    The signal is projected on exp(-j omega t) over the last ``periods`` complete periods
    (all that fit by default) by a plain sum over the samples of the window: when the window
    holds a whole number of samples this is exactly the DFT bin at ``frequency_hz``, otherwise
    a least-squares fit of cos and sin over the window is used.

    Parameters
    ----------
    time_s : array_like, shape (N,)
    signal : array_like, shape (N,) or (N, k)
    frequency_hz : float
    periods : int, optional

    Returns
    -------
    complex or ndarray of complex, shape (k,)
    """
    t = np.asarray(time_s, float)
    x = np.asarray(signal, float)
    dt = t[1] - t[0]
    period = 1.0 / frequency_hz
    steps_per_period = period / dt
    total_periods = int(np.floor((t[-1] - t[0]) / period + 1e-9))
    if total_periods < 1:
        raise ParameterError(
            f"record of {t[-1] - t[0]:g} s is shorter than one period ({period:g} s)"
        )
    p = total_periods if periods is None else min(periods, total_periods)
    n_win = int(round(p * steps_per_period))
    if abs(n_win - p * steps_per_period) > 1e-6 * steps_per_period:
        # window not an integer number of samples: fall back to least squares on cos/sin
        sel = t >= t[-1] - p * period - 1e-12
        tt = t[sel]
        basis = np.column_stack(
            [np.cos(2 * np.pi * frequency_hz * tt), np.sin(2 * np.pi * frequency_hz * tt)]
        )
        coef, *_ = np.linalg.lstsq(basis, x[sel], rcond=None)
        return coef[0] - 1j * coef[1]
    seg_t = t[-n_win:]
    seg_x = x[-n_win:]
    e = np.exp(-1j * 2 * np.pi * frequency_hz * seg_t)
    if seg_x.ndim > 1:
        e = e[:, None]
    return 2.0 * np.sum(seg_x * e, axis=0) / n_win


def welch_psd(signal, dt_s: float, band_hz=(0.5, 80.0), max_segment: int = 8192):
    """Welch estimate of one-sided PSDs of the columns of ``signal`` [unit^2/Hz], in a band.

    Segments of min(N, ``max_segment``) samples, Hann window, 50 % overlap, mean removed
    (scipy.signal.welch defaults otherwise); only frequencies inside ``band_hz`` are returned.
    For display and band values of a simulated record (the spectral route has exact PSDs).

    Returns
    -------
    frequency_hz : ndarray, shape (nf,)
    psd : ndarray, shape (nf,) + signal.shape[1:]
    """
    x = np.asarray(signal, float)
    if x.shape[0] < 2:
        raise InputDataError("a PSD needs at least two samples")
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ParameterError(f"dt must be > 0 s, got {dt_s!r}")
    nper = int(min(x.shape[0], max_segment))
    f, p = _signal().welch(x, fs=1.0 / dt_s, nperseg=nper, axis=0, detrend="constant")
    sel = (f >= band_hz[0]) & (f <= band_hz[1])
    return f[sel], p[sel]


@functools.cache
def _pocketfft_r2c(nper: int):
    """The transform :func:`scipy.fft.rfft` calls (scipy's pocketfft ``r2c``), taken
    directly, with an ``out`` array: none of rfft's per-call checks, dispatch and output
    allocation (about 20 us of a segment's 360 us at 13 x 8192). A private scipy module:
    it is used only after it was found and gave rfft's result bit for bit on a test array
    of this length (once per process and segment length); otherwise None (rfft is called)."""
    try:
        from scipy.fft._pocketfft import pypocketfft

        r2c = pypocketfft.r2c
        x = np.random.default_rng(0).normal(size=(2, nper))
        out = np.empty((2, nper // 2 + 1), complex)
        got = r2c(x, (1,), True, 0, out, 1)
        if got is out and np.array_equal(out, scipy.fft.rfft(x, axis=-1)):
            return r2c
    except Exception:  # noqa: BLE001 - scipy's internals moved: call rfft
        pass
    return None


@njit_exact
def _welch_rows(a, b, k, nper, win, out):  # pragma: no cover - compiled
    """out[c, i] = win[i] (r[k + i, c] - m_c) for the segment r[k:k + nper] of the (time,
    channel) record r = a followed by b (the samples kept from the last chunk, then this
    chunk: no joined copy), mean removed and Hann-windowed, one row per channel (the layout
    the transform runs fastest on). m_c is summed in time order and divided by nper, the
    operations of ``np.mean(segment, axis=0)`` (numpy's reduction along the first axis),
    so the rows are bit for bit those of :func:`scipy.signal.welch`'s detrend and window."""
    nc = out.shape[0]
    na = a.shape[0]
    m = np.empty(nc)
    for c in range(nc):
        m[c] = a[k, c] if k < na else b[k - na, c]
    for i in range(1, nper):
        r = k + i
        if r < na:
            for c in range(nc):
                m[c] += a[r, c]
        else:
            for c in range(nc):
                m[c] += b[r - na, c]
    for c in range(nc):
        m[c] = m[c] / nper
    for i in range(nper):
        r = k + i
        wi = win[i]
        if r < na:
            for c in range(nc):
                out[c, i] = wi * (a[r, c] - m[c])
        else:
            for c in range(nc):
                out[c, i] = wi * (b[r - na, c] - m[c])


@njit_exact
def _welch_add(X, lo, scale, total):  # pragma: no cover - compiled
    """total[c, f] += (Re X[c, lo + f]^2 + Im X[c, lo + f]^2) scale[f] for the bins
    lo .. lo + total.shape[1] - 1 (the band the result reports): one segment's one-sided
    density periodogram added to the sum, rounded as numpy's ``p = X.real * X.real; p +=
    X.imag * X.imag; p *= scale`` (IEEE arithmetic, no contraction)."""
    for c in range(X.shape[0]):
        for f in range(total.shape[1]):
            xr = X[c, lo + f].real
            xi = X[c, lo + f].imag
            total[c, f] += (xr * xr + xi * xi) * scale[f]


def _channel_indices(columns) -> np.ndarray:
    """``columns`` as channel indices, refused by name unless whole numbers (not floats,
    not booleans, whose masks would silently select channels 0 and 1)."""
    arr = np.asarray(columns).ravel()
    if arr.size and arr.dtype.kind not in "iu":  # (empty: refused by update, by name)
        raise ParameterError(
            f"columns must be channel indices (whole numbers), got {list(arr.tolist())!r}"
        )
    return arr.astype(np.intp)


class StreamingWelch:
    """:func:`welch_psd` of a record that arrives in consecutive pieces, in bounded memory.

    The segments are those of :func:`welch_psd` on the whole record (``min(n_total,
    max_segment)`` samples, 50 % overlap, starting at sample 0, the last one that fits
    ending at or before ``n_total``), each a Hann-windowed, mean-removed periodogram
    (:func:`scipy.signal.welch` of that one segment), averaged at the end: the result equals
    :func:`welch_psd` of the whole record to rounding (the mean is summed in another order).

    Parameters
    ----------
    n_total : int
        Samples the record will have (fixes the segment length, as for the whole record).
    dt_s : float
    band_hz, max_segment
        As :func:`welch_psd`.
    columns : sequence of int, optional
        Estimate only these channels of each chunk (in this order; the result has their
        columns): the Welch pass costs about the same per channel (the transform of each
        channel's segments, docs/performance.md "The Welch pass"), so spectra nobody reads
        are best not computed. Each column's PSD is bit for bit that column of the PSD of
        all channels. None (default): every channel.
    """

    def __init__(
        self,
        n_total: int,
        dt_s: float,
        band_hz=(0.5, 80.0),
        max_segment: int = 8192,
        columns=None,
    ):
        if int(n_total) < 2:
            raise InputDataError("a PSD needs at least two samples")
        if not (math.isfinite(dt_s) and dt_s > 0):
            raise ParameterError(f"dt must be > 0 s, got {dt_s!r}")
        self.n_total = int(n_total)
        self.dt_s = float(dt_s)
        self.band_hz = band_hz
        self.nper = int(min(self.n_total, max_segment))
        self.step = self.nper - self.nper // 2  # scipy's default noverlap = nper // 2
        self.columns = None if columns is None else _channel_indices(columns)
        self._buffer: np.ndarray | None = None  # samples not yet in a finished segment
        self._buffer_start = 0  # record index of the buffer's first sample
        self._next = 0  # record index where the next segment starts
        self._seen = 0
        self._ndim: int | None = None
        self._sum: np.ndarray | None = None  # (channels, nf): sum of the periodograms
        self._count = 0
        self._win: np.ndarray | None = None
        self._scale: np.ndarray | None = None
        self._freq: np.ndarray | None = None
        self._band = slice(0, 0)  # the bins inside band_hz (a contiguous range)
        self._rows: np.ndarray | None = None  # (channels, nper): the segment being done
        self._r2c = None  # scipy's pocketfft transform, called directly (or None)
        self._X: np.ndarray | None = None  # (channels, nper // 2 + 1): its output

    def update(self, chunk) -> None:
        """Add the next samples (shape (n,) or (n, channels))."""
        x = np.asarray(chunk, float)
        if self._ndim is None:
            self._ndim = x.ndim
        if x.shape[0] == 0:  # an empty chunk adds nothing
            return
        x = x.reshape(x.shape[0], -1)
        if self.columns is not None:
            bad = (self.columns < 0) | (self.columns >= x.shape[1])
            if bad.any() or self.columns.size == 0:
                raise ParameterError(
                    f"columns {self.columns.tolist()} do not select from {x.shape[1]} channels"
                )
            x = x[:, self.columns]  # a copy
        x = np.ascontiguousarray(x)
        left = self._buffer if self._buffer is not None else x[:0]
        self._seen += x.shape[0]
        while self._next + self.nper <= min(self._seen, self.n_total):
            self._add_segment(left, x, self._next - self._buffer_start)
            self._count += 1
            self._next += self.step
        keep = self._next - self._buffer_start
        if keep >= left.shape[0]:  # what is left lies in this chunk (a copy: the caller
            self._buffer = x[keep - left.shape[0] :].copy()  # may refill its buffer)
        else:
            self._buffer = np.concatenate([left[keep:], x], axis=0)
        self._buffer_start = self._next

    def _add_segment(self, left: np.ndarray, right: np.ndarray, k: int) -> None:
        """Add the periodogram of the segment [k, k + nper) of the record ``left`` followed
        by ``right`` (time, channels) to the sum: what :func:`scipy.signal.welch` does to
        that one segment (Hann window, constant detrend, density scaling, one-sided),
        without its per-call set-up and copies. The transform runs along rows (channels,
        nper), written by the compiled :func:`_welch_rows` with the mean removed and the
        window applied, and the density is added to the sum by :func:`_welch_add`: the same
        operations in the same order as the numpy expressions (the fallback without numba),
        bit for bit for records of two or more channels (one channel: to about 2e-14, numpy's
        mean of a 1-D segment sums pairwise; tested against :func:`welch_psd` of the whole
        record to 1e-12). The
        one-sided factor 2 is folded into the scale (a product by 2 is exact). Only the
        bins inside ``band_hz`` (what :meth:`result` reports) are squared and summed."""
        nc = right.shape[1]
        if self._win is None:
            self._win = _signal().get_window("hann", self.nper)
            scale = 1.0 / ((1.0 / self.dt_s) * (self._win * self._win).sum())
            nf = self.nper // 2 + 1
            self._scale = np.full(nf, 2.0 * scale)
            self._scale[0] = scale
            if self.nper % 2 == 0:
                self._scale[-1] = scale
            self._freq = scipy.fft.rfftfreq(self.nper, self.dt_s)
            # only the band's bins are summed (what result() reports; the frequencies
            # increase, so they are one range)
            inside = np.flatnonzero(
                (self._freq >= self.band_hz[0]) & (self._freq <= self.band_hz[1])
            )
            lo, hi = (int(inside[0]), int(inside[-1]) + 1) if inside.size else (0, 0)
            self._band = slice(lo, hi)
            self._scale = self._scale[lo:hi].copy()
            self._sum = np.zeros((nc, hi - lo))
            # rows of nper + 8 values: rows 2^k values apart fall on the same cache sets
            # (the transposing write of _welch_rows was 5x slower at nper = 8192)
            self._rows = np.empty((nc, self.nper + 8))[:, : self.nper]
            self._r2c = _pocketfft_r2c(self.nper)
            self._X = np.empty((nc, nf), complex)
        if NUMBA_AVAILABLE:
            _welch_rows(left, right, k, self.nper, self._win, self._rows)
            if self._r2c is not None:
                X = self._r2c(self._rows, (1,), True, 0, self._X, 1)
            else:
                X = scipy.fft.rfft(self._rows, n=self.nper, axis=-1)
            _welch_add(X, self._band.start, self._scale, self._sum)
        else:
            na = left.shape[0]
            parts = [
                left[min(k, na) : k + self.nper],
                right[max(k - na, 0) : max(k + self.nper - na, 0)],
            ]
            seg = np.concatenate(parts, axis=0)
            y = self._win[:, None] * (seg - np.mean(seg, axis=0))
            X = scipy.fft.rfft(y, n=self.nper, axis=0)[self._band]
            p = X.real * X.real
            p += X.imag * X.imag
            p *= self._scale[:, None]
            self._sum += p.T

    def result(self) -> tuple[np.ndarray, np.ndarray]:
        """(frequency_hz, psd) as :func:`welch_psd` returns them (psd: the ``columns``
        only, when given)."""
        if self._count == 0:
            raise InputDataError(
                f"a PSD needs {self.nper} samples; {self._seen} of {self.n_total} were given"
            )
        f, p = self._freq[self._band], (self._sum / self._count).T
        return f, (p[:, 0].copy() if self._ndim == 1 else np.ascontiguousarray(p))
