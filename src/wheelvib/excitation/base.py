"""The common container of per-wheel base inputs."""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from wheelvib.errors import InputDataError, ParameterError

#: Samples per chunk of the chunked (constant-memory) input generators.
DEFAULT_CHUNK_SAMPLES = 16_384


#: Samples compared at a time by the uniform-time check (bounds its temporaries).
_CHECK_BLOCK = 1 << 20


def chunk_ranges(n: int, chunk: int) -> Iterator[tuple[int, int]]:
    """Consecutive ``(start, stop)`` sample ranges of ``chunk`` samples covering ``n``,
    generated lazily (any ``n``); a 1-sample tail is merged into the last range (a
    :class:`WheelInputs` needs two samples)."""
    if not isinstance(chunk, (int, np.integer)) or chunk < 2:
        raise ParameterError(f"chunk_samples must be an integer >= 2, got {chunk}")
    n, chunk = int(n), int(chunk)
    start = 0
    while start < n:
        stop = min(n, start + chunk)
        if n - stop < 2:
            stop = n
        yield start, stop
        start = stop


def check_uniform_time(time_s: np.ndarray, dt_s: float) -> None:
    """Raise unless ``time_s[k] == time_s[0] + k dt_s`` up to rounding.

    The tolerance is 1e-6 dt plus 8 ulp of the largest time: exact records built as
    ``dt * arange(k0, k1)`` pass at any length (each sample is within half an ulp of its
    exact value), a sample off by a millionth of a step does not. Differences of consecutive
    samples are never compared: at t = 10^4 s and dt = 1 ms their rounding alone is 2e-9 dt,
    which is why a relative check of ``diff(t)`` refused rides of a few hours.
    """
    t = np.asarray(time_s, float)
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise InputDataError(f"time step must be > 0 s, got {dt_s}")
    if not np.all(np.isfinite(t[[0, -1]])):
        raise InputDataError("time_s contains non-finite values")
    scale = max(abs(float(t[0])), abs(float(t[-1])))
    tol = 1e-6 * dt_s + 8.0 * np.finfo(float).eps * scale
    t0 = float(t[0])
    for k0 in range(0, t.size, _CHECK_BLOCK):
        k1 = min(t.size, k0 + _CHECK_BLOCK)
        dev = np.abs(t[k0:k1] - (t0 + dt_s * np.arange(k0, k1)))
        if not np.all(dev <= tol):  # also catches NaN
            i = k0 + int(np.flatnonzero(~(dev <= tol))[0])
            raise InputDataError(
                "time_s must be uniformly spaced and increasing: sample "
                f"{i} is at {float(t[i]):.12g} s, expected {t0 + dt_s * i:.12g} s "
                f"(t0 = {t0:.12g} s, dt = {dt_s:.12g} s)"
            )


@dataclass(frozen=True)
class WheelInputs:
    """Sampled base displacement and velocity at each wheel contact.

    The time base is (t0, dt, n): ``time_s[0]``, ``dt_s`` and ``n_samples``. Give ``dt_s``
    when the record is built from a nominal step (every generator does); without it, it is
    the mean step ``(t[-1] - t[0]) / (n - 1)``, never a difference of two neighbouring
    samples (which loses digits late in a long record).

    Attributes
    ----------
    time_s : ndarray, shape (N,)
        Uniform sample times [s] (``time_s[k] = t0 + k dt`` up to rounding).
    displacement_m : ndarray, shape (N, m)
        y0(t) per input [m].
    velocity_m_s : ndarray, shape (N, m)
        y0'(t) per input [m/s] (analytic where the excitation allows, not differenced).
    input_names : tuple of str
    description : str
    dt_s : float, optional
        The nominal time step [s].
    """

    time_s: np.ndarray
    displacement_m: np.ndarray
    velocity_m_s: np.ndarray
    input_names: tuple[str, ...]
    description: str = ""
    dt_s: float | None = None

    def __post_init__(self) -> None:
        t = np.asarray(self.time_s, float)
        d = np.asarray(self.displacement_m, float)
        v = np.asarray(self.velocity_m_s, float)
        if t.ndim != 1 or t.size < 2:
            raise InputDataError("time_s must be 1-D with at least two samples")
        if d.shape != (t.size, len(self.input_names)) or v.shape != d.shape:
            raise InputDataError(
                f"displacement/velocity must have shape ({t.size}, {len(self.input_names)}), "
                f"got {d.shape} and {v.shape}"
            )
        if not (np.all(np.isfinite(d)) and np.all(np.isfinite(v))):
            raise InputDataError("wheel inputs contain NaN or infinite values")
        if self.dt_s is None:
            dt = (float(t[-1]) - float(t[0])) / (t.size - 1)
        else:
            dt = float(self.dt_s)
        if not (math.isfinite(dt) and dt > 0):
            raise InputDataError("time_s must be uniformly spaced and increasing")
        check_uniform_time(t, dt)
        object.__setattr__(self, "dt_s", dt)

    @property
    def t0_s(self) -> float:
        return float(self.time_s[0])

    @property
    def n_samples(self) -> int:
        return int(self.time_s.size)


#: Values (float64) of one buffer of :class:`OutputArena`: 8 MB, so that numpy asks the
#: kernel for transparent huge pages (it does for arrays of 4 MB and more).
ARENA_VALUES = 1 << 20


class OutputArena:
    """The output arrays of one chunk generator, carved as consecutive views out of buffers
    of :data:`ARENA_VALUES` values (or of the whole record's values, if fewer).

    A chunk's fresh arrays are most of a road generator's cost on a machine where first
    touching memory is dear (measured on the 2-core VM: 0.6 ms a MB in 4 kB pages, 0.13 ms
    a MB in 2 MB pages): a buffer of 4 MB or more is backed by huge pages (numpy's
    madvise), so writing the chunks costs a fifth. A buffer lives while any view of it
    does: a consumer keeping one chunk keeps at most one buffer (8 MB), but one keeping
    every k-th chunk of a long ride keeps a buffer per kept chunk (measured: 32 kept chunks
    of 1.1 MB held 250 MB instead of 38 MB). **A consumer that keeps chunks apart from
    each other should keep copies** (``np.copy`` of the arrays, or
    :func:`copy.deepcopy` of the :class:`WheelInputs`); consecutive chunks share buffers
    and cost nothing extra. One arena per generator (no state shared between generators
    or threads)."""

    def __init__(self, total_values: int | None = None) -> None:
        size = ARENA_VALUES if total_values is None else min(ARENA_VALUES, int(total_values))
        self._size = max(8, size)
        self._buf: np.ndarray | None = None
        self._pos = 0

    def empty(self, shape: tuple[int, ...]) -> np.ndarray:
        """An uninitialised C-ordered float64 array of ``shape`` (a view of a buffer)."""
        n = math.prod(shape)
        if n > self._size:
            return np.empty(shape)
        if self._buf is None or self._pos + n > self._buf.size:
            self._buf = np.empty(self._size)
            self._pos = 0
        out = self._buf[self._pos : self._pos + n].reshape(shape)
        self._pos += -(-n // 8) * 8  # 64-byte aligned views
        return out

    def arange_times(self, k0: int, k1: int, dt_s: float) -> np.ndarray:
        """``dt_s * np.arange(k0, k1)`` (the same numbers) in the arena."""
        t = self.empty((k1 - k0,))
        np.multiply(np.arange(k0, k1), dt_s, out=t)
        return t


def generated_inputs(
    time_s: np.ndarray,
    displacement_m: np.ndarray,
    velocity_m_s: np.ndarray,
    input_names: tuple[str, ...],
    description: str,
    dt_s: float,
) -> WheelInputs:
    """A :class:`WheelInputs` of a generator whose time base is ``dt_s * np.arange(k0, k1)``
    by construction (the chunked road generators): the shapes and finiteness are checked as
    by the constructor, the uniform-time check (which such a record passes at any length,
    :func:`check_uniform_time`) is skipped: it cost a third of a sine chunk's time. Only
    for such generators: a hand-made time base goes through :class:`WheelInputs`, which
    checks it. ``dt_s`` is checked (finite, > 0)."""
    t, d, v = time_s, displacement_m, velocity_m_s
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ParameterError(f"time step dt_s must be a finite number > 0 s, got {dt_s!r}")
    if t.ndim != 1 or t.size < 2 or d.shape != (t.size, len(input_names)) or v.shape != d.shape:
        return WheelInputs(t, d, v, input_names, description, dt_s=dt_s)  # its message
    if not (np.isfinite(d).all() and np.isfinite(v).all()):
        raise InputDataError("wheel inputs contain NaN or infinite values")
    out = object.__new__(WheelInputs)
    for name, value in (("time_s", t), ("displacement_m", d), ("velocity_m_s", v),
                        ("input_names", input_names), ("description", description),
                        ("dt_s", float(dt_s))):  # fmt: skip
        object.__setattr__(out, name, value)
    return out


def split_inputs(
    inputs: WheelInputs, chunk_samples: int = DEFAULT_CHUNK_SAMPLES
) -> Iterator[WheelInputs]:
    """Split an in-memory record into consecutive chunks of ``chunk_samples`` samples.

    A remainder shorter than two samples (a :class:`WheelInputs` needs two) is appended to
    the last chunk. The chunks are views of the arrays where possible and carry the
    record's time step.
    """
    if not isinstance(chunk_samples, (int, np.integer)) or chunk_samples < 2:
        raise ParameterError(f"chunk_samples must be an integer >= 2, got {chunk_samples!r}")
    for k0, k1 in chunk_ranges(inputs.n_samples, int(chunk_samples)):
        yield WheelInputs(
            inputs.time_s[k0:k1],
            inputs.displacement_m[k0:k1],
            inputs.velocity_m_s[k0:k1],
            tuple(inputs.input_names),
            inputs.description,
            dt_s=inputs.dt_s,
        )


def superpose_inputs(a: WheelInputs, b: WheelInputs, description: str | None = None) -> WheelInputs:
    """The sum of two records of the same wheels on the same time base (a road and the
    model's unevenness): displacements and velocities add (the model is linear in its
    inputs; the contact law acts on the sum)."""
    if tuple(a.input_names) != tuple(b.input_names) or a.n_samples != b.n_samples:
        raise InputDataError(
            f"cannot add inputs of {list(b.input_names)} ({b.n_samples} samples) to inputs of "
            f"{list(a.input_names)} ({a.n_samples} samples)"
        )
    return WheelInputs(
        a.time_s,
        a.displacement_m + b.displacement_m,
        a.velocity_m_s + b.velocity_m_s,
        tuple(a.input_names),
        a.description if description is None else description,
        dt_s=a.dt_s,
    )
