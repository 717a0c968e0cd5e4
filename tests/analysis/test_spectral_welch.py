"""The Welch pass of the streamed spectra (``StreamingWelch``): its shortcuts give the
spectra of the plain calls bit for bit (docs/performance.md, "The Welch pass")."""

from __future__ import annotations

import numpy as np
import scipy.fft


def _psd(x, chunk):
    from wheelvib.analysis.spectral import StreamingWelch

    w = StreamingWelch(x.shape[0], 1e-3)
    for i in range(0, x.shape[0], chunk):
        w.update(x[i : i + chunk])
    return w.result()[1]


def test_direct_transform_is_rfft_bit_for_bit(monkeypatch):
    """scipy's pocketfft transform called directly into a kept output array gives what
    scipy.fft.rfft gives (the same transform), for the segment lengths of a long ride
    (8192) and of a short one (any length: here 3001 = 3 x 1000 + 1, and an odd prime)."""
    from wheelvib.analysis import spectral

    rng = np.random.default_rng(7)
    for n, nc in ((20_001, 3), (3_001, 2), (997, 1)):
        x = rng.normal(size=(n, nc)) + 0.1
        r2c = spectral._pocketfft_r2c(min(n, 8192))
        if r2c is not None:
            rows = np.ascontiguousarray(x[: min(n, 8192)].T)
            out = np.empty((nc, rows.shape[1] // 2 + 1), complex)
            np.testing.assert_array_equal(
                r2c(rows, (1,), True, 0, out, 1), scipy.fft.rfft(rows, axis=-1)
            )
        direct = _psd(x, 4_000)
        with monkeypatch.context() as m:
            m.setattr(spectral, "_pocketfft_r2c", lambda nper: None)
            plain = _psd(x, 4_000)
        np.testing.assert_array_equal(direct, plain)


def test_columns_are_those_columns_of_every_channel_bit_for_bit():
    """StreamingWelch(columns=...) transforms only the chunks' chosen channels (the pass
    costs about the same per channel): each is bit for bit that column of the PSD of all
    channels, in the order asked; columns that select nothing are refused."""
    import pytest

    from wheelvib.analysis.spectral import StreamingWelch
    from wheelvib.errors import ParameterError

    rng = np.random.default_rng(3)
    n = 20_001
    x = rng.normal(size=(n, 5)) + 0.2
    full = _psd(x, 3_000)
    w = StreamingWelch(n, 1e-3, columns=[4, 1])
    for i in range(0, n, 3_000):
        w.update(x[i : i + 3_000])
    f, p = w.result()
    np.testing.assert_array_equal(p, full[:, [4, 1]])
    for bad in ([5], [-1], []):
        with pytest.raises(ParameterError, match="do not select"):
            StreamingWelch(n, 1e-3, columns=bad).update(x[:10])
    for bad in ([0.7, 2.2], [True, False], "ab"):  # not silently channels 0, 2 or 1, 0
        with pytest.raises(ParameterError, match="channel indices"):
            StreamingWelch(n, 1e-3, columns=bad)
