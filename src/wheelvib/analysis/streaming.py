"""Chunked, constant-memory Newmark simulation of rides of any length.

When only metrics are wanted (peaks, r.m.s., ISO 2631-1 a_w, VDV, MTVV, or the history of a
few bodies), there is no need to hold the whole time history. The wheel inputs arrive as an
iterator of :class:`~wheelvib.excitation.base.WheelInputs` chunks (consecutive pieces of one
uniformly sampled record); each chunk is advanced by the compiled kernel of
:mod:`wheelvib.analysis.fast` from the state (x, v, a, r) left by the previous chunk, and the
chunk's responses are handed to *consumers* that reduce them. Memory is then bounded by the
chunk size, whatever the duration, and the results equal those of the all-in-memory path
(the recurrence is the same; only the summation order of the reductions differs).

A consumer is any object with ``update(time_s, displacement_m, velocity_m_s,
acceleration_m_s2)`` (arrays of shape (n_chunk,) and (n_chunk, n_bodies) for every body of
the model, in model order) and ``result()``.

Fused path. When every consumer is a :class:`PeakRmsConsumer`, a :class:`ComfortConsumer`
or a :class:`WelchConsumer` (the summary-only case, with or without streamed spectra),
:func:`simulate_stream` (and :func:`wheelvib.analysis.contact.simulate_contact_stream`) runs
:class:`wheelvib.analysis.fused.FusedStream` instead: the weighting and the reductions happen
inside the compiled step loop and no chunk of outputs is written (but the acceleration,
when a :class:`WelchConsumer` takes it). The reducing consumers are then
loaded with the fused accumulators and report through their own ``result()``; the figures
equal those of this module's reference path (``fused=False``) to 1e-10 relative (tested).
"""

from __future__ import annotations

import math
import multiprocessing
import os
import queue
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from typing import Any, NamedTuple, Protocol

import numpy as np

from wheelvib._compat import renamed_keywords
from wheelvib.analysis.fast import NUMBA_AVAILABLE, base_kernel, call_newmark, check_state
from wheelvib.analysis.fused import FusedAccumulators, FusedStream, check_chunk
from wheelvib.analysis.modal import as_system
from wheelvib.analysis.newmark import NewmarkScheme, get_scheme, scheme_argument
from wheelvib.analysis.spectral import StreamingWelch
from wheelvib.analysis.timestep import check_time_step
from wheelvib.comfort.metrics import StreamingMetrics
from wheelvib.comfort.weighting import WeightingFilter
from wheelvib.errors import InputDataError, ParameterError
from wheelvib.excitation.base import DEFAULT_CHUNK_SAMPLES, WheelInputs, split_inputs
from wheelvib.excitation.sines import sine_chunks
from wheelvib.model.assembly import SystemMatrices
from wheelvib.model.topology import Model
from wheelvib.processes import available_cpus

__all__ = [
    "Background",
    "ComfortConsumer",
    "Consumer",
    "HistoryConsumer",
    "NewmarkStream",
    "PeakRmsConsumer",
    "Prefetch",
    "WelchConsumer",
    "drive_chunks",
    "simulate_stream",
    "simulate_summary",
    "sine_chunks",
    "split_inputs",
]

DEFAULT_CHUNK = DEFAULT_CHUNK_SAMPLES


# ------------------------------------------------------------- overlap on two cores (issue 24)
#: Environment variable that sets the default of every ``overlap`` switch: ``0``/``off``/
#: ``false``/``no`` (never), anything else (always); unset: :func:`default_overlap`'s rule.
OVERLAP_ENV = "WHEELVIB_OVERLAP"


def default_overlap() -> bool:
    """Whether a streamed ride overlaps its stages in threads when ``overlap=None``.

    :data:`OVERLAP_ENV` when set; otherwise on when this process may run on two or more CPUs
    (its affinity, and a cgroup CPU quota of two or more where one is set:
    :func:`cpu_quota`), and off inside a worker process (a sweep's, a calibration's or a
    Dask worker: ``multiprocessing.parent_process()`` is set there), whose siblings already
    use the cores.
    """
    env = os.environ.get(OVERLAP_ENV, "").strip().lower()
    if env:
        return env not in ("0", "off", "false", "no")
    if multiprocessing.parent_process() is not None:
        return False
    return available_cpus() >= 2 and cpu_quota() >= 2.0


def cpu_quota() -> float:
    """The CPUs this process's cgroup may use at once (its CFS quota over its period: cgroup v2
    ``cpu.max``, v1 ``cpu.cfs_quota_us`` / ``cpu.cfs_period_us``, read at the cgroup mount's
    root, which is the process's own cgroup inside a container's cgroup namespace; a quota
    set on a parent cgroup outside one, e.g. systemd's ``CPUQuota``, is not seen); ``inf``
    without a quota or off Linux. A container limited to one CPU on a many-core host reports
    every core in ``sched_getaffinity``, but two threads there only share that one CPU.
    """
    for path, split in (
        ("/sys/fs/cgroup/cpu.max", None),
        ("/sys/fs/cgroup/cpu/cpu.cfs_quota_us", "/sys/fs/cgroup/cpu/cpu.cfs_period_us"),
    ):
        try:
            with open(path) as f:
                text = f.read().split()
            if split is not None:
                with open(split) as f:
                    text += f.read().split()
            quota, period = text[0], float(text[1])
        except (OSError, IndexError, ValueError):
            continue
        if quota == "max" or quota.startswith("-") or period <= 0:
            return math.inf
        try:
            return float(quota) / period
        except ValueError:
            return math.inf
    return math.inf


def resolve_overlap(overlap: bool | None) -> bool:
    """``overlap``, or :func:`default_overlap` for None."""
    return default_overlap() if overlap is None else bool(overlap)


def weighting_overlap(overlap: bool | None) -> bool:
    """Whether a ride without spectra runs its weighting pass in a thread: only when asked.

    ``overlap=True``, or None with :data:`OVERLAP_ENV` set to something other than
    ``0``/``off``/``false``/``no``. Unlike the spectra's thread, not on by default: it saves
    wall time only while a second core is free (sine summary ride 0.149 against 0.196
    us/step one thread, idle) and costs 1.4-1.9x the CPU; with the core half taken by
    another job it measured slower than one thread (0.249; docs/performance.md, "Weighting
    on the second core (`wkt`)").
    """
    if overlap is not None:
        return bool(overlap)
    env = os.environ.get(OVERLAP_ENV, "").strip().lower()
    return bool(env) and env not in ("0", "off", "false", "no")


#: The spectra's thread (:class:`Background` ``adapt=True``) is judged every ADAPT_WINDOW
#: calls from the second on: when the caller waited in :meth:`Background.submit` longer
#: than running the thread's calls of the window itself would have taken it (their CPU
#: time over the caller's own share of the wall time while it did not wait), the two
#: threads run as a convoy (each waits for the other to be scheduled) and the rest of the
#: calls run in the caller's thread (:meth:`Background._starved`; docs/performance.md,
#: "Loaded machine (`loaded`)").
ADAPT_WINDOW = 2

_END = object()  # the end of a thread's queue
_POLL_S = 0.05  # how often a blocked put looks at the stop flag


class _Worker:
    """One daemon thread and the queue it reads (the machinery of :class:`Prefetch` and
    :class:`Background`): puts wait while the queue is full but give up once ``stop`` is
    set, and :meth:`close` stops and joins the thread whatever it was doing."""

    def __init__(self, target: Callable[[], None], name: str, size: int) -> None:
        self.queue: queue.Queue = queue.Queue(maxsize=size)
        self.stop = threading.Event()
        self.thread = threading.Thread(target=target, name=name, daemon=True)

    def put(self, item) -> bool:
        """Put ``item``, waiting for room; False (not put) once stopped."""
        while not self.stop.is_set():
            try:
                self.queue.put(item, timeout=_POLL_S)
                return True
            except queue.Full:
                continue
        return False

    def close(self) -> None:
        """Stop the thread and wait for it (its current item finishes; nothing after)."""
        self.stop.set()
        if not self.thread.is_alive():
            return
        while True:  # room for the end mark, so a thread waiting on get() wakes
            try:
                self.queue.get_nowait()
            except queue.Empty:
                break
        try:
            self.queue.put_nowait(_END)
        except queue.Full:  # the thread refilled it meanwhile: it sees the stop flag
            pass
        self.thread.join()


class Prefetch:
    """An iterator of a chunk source advanced one chunk ahead in a thread.

    Not used by the ride routes: with the road generators of this version (about 0.03
    us/step for a sine, joints or a curb) the chunks' transfer to the kernel's core cost
    more than building them (docs/performance.md, "Spectra and chunks beside the kernel");
    for an expensive source of your own it may pay.

    While the caller integrates chunk i, a producer thread builds chunk i + 1 (the road
    inputs: numpy and compiled loops that release the GIL). The chunks and their order are
    those of the source, so the results are bit for bit those without the thread. The
    source must yield chunks that stay valid after the next one is built (every wheelvib
    generator gives each chunk arrays of its own: new arrays or consecutive views of an
    :class:`~wheelvib.excitation.base.OutputArena`, never written twice; a source that
    refills one buffer must not be prefetched). An exception raised by the source is
    raised by :meth:`__next__` in the caller's thread, the source's own exception (type,
    message and traceback). Use it as a context manager (or call :meth:`close`): on
    leaving, the thread is stopped and joined, so none is left running after an error or
    ``KeyboardInterrupt``.

    Parameters
    ----------
    chunks : iterable
    overlap : bool or None
        False: no thread (iterates ``chunks`` directly); None: :func:`default_overlap`.
    ahead : int
        Chunks built ahead of the caller (1: the next one).
    """

    def __init__(self, chunks: Iterable, overlap: bool | None = None, ahead: int = 1) -> None:
        self._source = iter(chunks)
        self.overlap = resolve_overlap(overlap)
        self._worker = _Worker(self._produce, "wheelvib-prefetch", max(1, int(ahead)))
        self._done = False

    def _produce(self) -> None:
        w = self._worker
        while not w.stop.is_set():
            try:
                item = next(self._source)
            except StopIteration:
                w.put((_END, None))
                return
            except BaseException as exc:  # handed to the caller's thread
                w.put((_END, exc))
                return
            if not w.put((item, None)):
                return

    def __iter__(self) -> Prefetch:
        return self

    def __next__(self):
        if self._done:
            raise StopIteration
        if not self.overlap:
            return next(self._source)
        if self._worker.thread.ident is None:  # started by the first chunk asked for
            self._worker.thread.start()
        item, exc = self._worker.queue.get()
        if item is _END:
            self._done = True
            self._worker.thread.join()
            if exc is not None:
                raise exc
            raise StopIteration
        return item

    def close(self) -> None:
        """Stop and join the producer thread (idempotent)."""
        self._done = True
        self._worker.close()

    def __enter__(self) -> Prefetch:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class Background:
    """Calls run in order in one thread beside the caller's (:meth:`submit`), e.g. the
    streamed spectra of chunk i while the kernel advances chunk i + 1.

    The calls run one after another in the order submitted, on the arguments given (the
    caller must not change them afterwards): the same arithmetic in the same order as
    calling them in place, so the results are bit for bit the same. At most ``backlog``
    calls wait (``submit`` then blocks): memory stays bounded. The first exception a call
    raises stops the later ones and is raised in the caller's thread by the next
    :meth:`submit` or by :meth:`finish` (the call's own exception). Use it as a context
    manager: :meth:`finish` waits for the calls (call it before reading their results);
    leaving the block on an exception stops and joins the thread without running the
    calls still waiting.

    With ``adapt``, the thread gives the calls back to the caller when the caller's waits
    for it cost more than its calls would in place (:data:`ADAPT_WINDOW`,
    :meth:`_starved`): the calls queued are finished, the thread is joined and the later
    calls run in place (:attr:`fell_back`); the calls, their order and arguments are the
    same either way, so the results are bit for bit the same.

    Parameters
    ----------
    overlap : bool or None
        False: :meth:`submit` calls at once, in the caller's thread; None:
        :func:`default_overlap`.
    backlog : int
    adapt : bool
        Judge the thread while it runs and fall back to the caller's thread (above).
    """

    def __init__(self, overlap: bool | None = None, backlog: int = 2, adapt: bool = False) -> None:
        self.overlap = resolve_overlap(overlap)
        self.backlog = max(1, int(backlog))
        self.adapt = bool(adapt)
        #: Whether the calls went back to the caller's thread (``adapt``), and after how
        #: many submitted calls.
        self.fell_back = False
        self.fell_back_after: int | None = None
        self._worker = _Worker(self._work, "wheelvib-background", self.backlog)
        self._error: BaseException | None = None
        self._submitted = 0
        self._waited_s = 0.0  # the caller's time blocked in submit
        self._ran_s = 0.0  # the thread's CPU time in the calls (its own clock)
        self._took_s = 0.0  # the calls' wall time in the thread
        self._window: tuple | None = None

    def _work(self) -> None:
        w = self._worker
        while True:
            item = w.queue.get()
            if item is _END:
                return
            if self._error is not None or w.stop.is_set():
                continue  # after an error or a stop: drain, run nothing
            fn, args = item
            t0, c0 = time.perf_counter(), time.thread_time()
            try:
                fn(*args)
            except BaseException as exc:  # raised in the caller's thread
                self._error = exc
            self._ran_s += time.thread_time() - c0
            self._took_s += time.perf_counter() - t0

    def _clocks(self) -> tuple[float, float, float, float, float, int]:
        """(wall, caller's wait, thread's CPU in calls, calls' wall, caller's CPU, calls
        submitted), read in the caller's thread."""
        return (time.perf_counter(), self._waited_s, self._ran_s, self._took_s,
                time.thread_time(), self._submitted)  # fmt: skip

    @staticmethod
    def _starved(window: tuple, now: tuple) -> bool:
        """Whether, between the clocks ``window`` and ``now`` (:meth:`_clocks`), the caller
        waited for the thread longer than running the thread's calls itself would have
        taken it: ``waited * share > ran``, where ``ran`` is the thread's CPU time in its
        calls and ``share`` the caller's CPU time over the wall time it did not wait (the
        part of a core it gets; a one-thread run would get about as much). Then the
        hand-overs cost more than the overlap gives.

        Not a fall-back merely because the cores are taken: with other CPU-bound jobs of
        the same priority, two threads get two shares of the cores where one thread gets
        one, and the threaded spectra ride stays faster than the one-thread ride as long
        as the caller seldom waits (measured, docs/performance.md "Loaded machine
        (`loaded`)")."""
        wall = now[0] - window[0]
        waited = now[1] - window[1]
        ran = now[2] - window[2]
        mine = now[4] - window[4]
        busy = wall - waited
        if waited <= 0.0 or busy <= 0.0 or mine <= 0.0:
            return False
        return waited * min(1.0, mine / busy) > ran

    def _judge(self) -> None:
        """After a threaded submit (``adapt``): start a window at the second call, judge
        it every :data:`ADAPT_WINDOW` calls, fall back when :meth:`_starved`."""
        if self._window is None:
            if self._submitted >= 2:  # the thread's start is not judged
                self._window = self._clocks()
            return
        if self._submitted - self._window[5] < ADAPT_WINDOW:
            return
        now = self._clocks()
        window, self._window = self._window, now
        if self._starved(window, now):
            self.adapt = False  # judged once for all (drain submits a call of its own)
            after = self._submitted  # (drain submits a call of its own)
            self.drain()  # the calls queued run first, in order (raises their error)
            self.fell_back_after = after
            self._worker.close()
            self.overlap = False
            self.fell_back = True

    def _raise(self) -> None:
        if self._error is not None:
            exc, self._error = self._error, None
            self._worker.close()
            raise exc

    def submit(self, fn: Callable[..., Any], *args) -> None:
        """Run ``fn(*args)`` after the calls submitted before (in the thread)."""
        if not self.overlap:
            fn(*args)
            return
        self._raise()
        if self._worker.thread.ident is None:
            self._worker.thread.start()
        t0 = time.perf_counter()
        self._worker.put((fn, args))
        self._waited_s += time.perf_counter() - t0
        self._submitted += 1
        if self.adapt:
            self._judge()

    def drain(self) -> None:
        """Wait for the calls submitted so far, keeping the thread for later calls (unlike
        :meth:`finish`, which ends it); raise the first exception one raised."""
        if not self.overlap or self._worker.thread.ident is None:
            self._raise()
            return
        done = threading.Event()
        self.submit(done.set)
        while not done.wait(_POLL_S):  # an error or a stop drains the queue unrun
            if self._error is not None or not self._worker.thread.is_alive():
                break
        self._raise()

    def finish(self) -> None:
        """Wait for every submitted call; raise the first exception one raised."""
        w = self._worker
        if self.overlap and w.thread.ident is not None and w.thread.is_alive():
            w.put(_END)
            w.thread.join()
        self._raise()

    def close(self) -> None:
        """Stop and join the thread, dropping the calls not yet run (idempotent)."""
        self._worker.close()

    def __enter__(self) -> Background:
        return self

    def __exit__(self, exc_type, *exc) -> None:
        if exc_type is None:
            self.finish()
        else:
            self.close()


# ----------------------------------------------------------------------------- the stream
class NewmarkStream:
    """Chunk-by-chunk Newmark/HHT integration carrying the state between chunks.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
    dt_s : float
        Time step of the chunks that will be fed [s].
    method : str or NewmarkScheme
    x0, v0 : array_like, optional
        Initial displacement [m] and velocity [m/s] (rest by default).

    Notes
    -----
    ``advance(chunk)`` returns the displacement, velocity and acceleration of every body at
    the chunk's samples. The first chunk must start at the initial state's sample; each next
    chunk must start one ``dt`` after the previous one ended.
    """

    def __init__(
        self,
        model_or_system: Model | SystemMatrices,
        dt_s: float,
        method: str | NewmarkScheme = "average",
        x0=None,
        v0=None,
    ) -> None:
        self.system = as_system(model_or_system)
        self.scheme = get_scheme(method)
        self.dt_s = float(dt_s)
        self.kernel = base_kernel(self.system, self.dt_s, self.scheme)
        self._maps = self.kernel.padded()
        self._coef = self.kernel.coefficients
        self._x0 = x0
        self._v0 = v0
        self._state: tuple[np.ndarray, ...] | None = None
        self._next_time: float | None = None
        self._sel = np.arange(self.system.n_bodies)
        self.n_samples = 0

    def advance(self, chunk: WheelInputs) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Integrate over ``chunk``; returns (x, v, a), each (n_chunk, n_bodies)."""
        check_chunk(chunk, self.system, self.dt_s, self._next_time)
        Y = np.ascontiguousarray(chunk.displacement_m, dtype=float)
        Yd = np.ascontiguousarray(chunk.velocity_m_s, dtype=float)
        n_chunk = Y.shape[0]
        X = np.empty((n_chunk, self.system.n_bodies))
        V = np.empty_like(X)
        A = np.empty_like(X)
        if self._state is None:
            self._state = self.kernel.padded_state(
                *self.kernel.initial_state(np.concatenate([Y[0], Yd[0]]), self._x0, self._v0)
            )
            start = 1
        else:
            start = 0
        call_newmark(*self._maps, self._coef, Y, Yd, start, *self._state, self._sel, X, V, A)
        check_state(self._state, self.kernel)
        self._next_time = float(chunk.time_s[-1]) + self.dt_s
        self.n_samples += n_chunk
        return X, V, A


class Consumer(Protocol):
    def update(self, time_s: np.ndarray, x: np.ndarray, v: np.ndarray, a: np.ndarray) -> None: ...

    def result(self) -> Any: ...


class PeakRmsConsumer:
    """Per-body peak |.| and r.m.s. of displacement and acceleration from ``start_s`` on.

    ``result()`` has the keys of :meth:`wheelvib.analysis.transient.TimeResponse.summary`.
    """

    def __init__(self, body_names: Sequence[str], start_s: float = 0.0) -> None:
        self.body_names = tuple(body_names)
        self.start_s = float(start_s)
        n = len(self.body_names)
        self._peak_d = np.zeros(n)
        self._peak_a = np.zeros(n)
        self._ss_d = np.zeros(n)
        self._ss_a = np.zeros(n)
        self._count = 0

    def update(self, time_s, x, v, a) -> None:
        sel = time_s >= self.start_s
        if not np.any(sel):
            return
        if not np.all(sel):
            x, a = x[sel], a[sel]
        self._peak_d = np.maximum(self._peak_d, np.max(np.abs(x), axis=0))
        self._peak_a = np.maximum(self._peak_a, np.max(np.abs(a), axis=0))
        self._ss_d += np.einsum("ij,ij->j", x, x)
        self._ss_a += np.einsum("ij,ij->j", a, a)
        self._count += x.shape[0]

    def _load_fused(self, acc: FusedAccumulators) -> None:
        """Take the reductions of a fused run (all bodies, model order) as this consumer's."""
        self._peak_d = acc.peak_displacement.copy()
        self._peak_a = acc.peak_acceleration.copy()
        self._ss_d = acc.sum2_displacement.copy()
        self._ss_a = acc.sum2_acceleration.copy()
        self._count = acc.n_stat

    def result(self) -> dict[str, dict[str, float]]:
        if self._count == 0:
            raise ParameterError(f"no samples at or after start_s = {self.start_s:g} s")
        out = {}
        for k, b in enumerate(self.body_names):
            out[b] = {
                "peak_displacement_m": float(self._peak_d[k]),
                "rms_displacement_m": float(math.sqrt(self._ss_d[k] / self._count)),
                "peak_acceleration_m_s2": float(self._peak_a[k]),
                "rms_acceleration_m_s2": float(math.sqrt(self._ss_a[k] / self._count)),
            }
        return out


class HistoryConsumer:
    """Keep the full histories of selected bodies (memory grows with the record length).

    Parameters
    ----------
    body_names : sequence of str
        All bodies of the model, in model order.
    bodies : sequence of str
        The bodies to keep.
    outputs : sequence of str
        Any of ``displacement``, ``velocity``, ``acceleration``.
    """

    def __init__(
        self,
        body_names: Sequence[str],
        bodies: Sequence[str],
        outputs: Sequence[str] = ("acceleration",),
    ) -> None:
        names = tuple(body_names)
        for b in bodies:
            if b not in names:
                raise ParameterError(f"unknown body {b!r}; bodies are: {', '.join(names)}")
        for o in outputs:
            if o not in ("displacement", "velocity", "acceleration"):
                raise ParameterError(f"unknown output {o!r}")
        self.bodies = tuple(bodies)
        self.outputs = tuple(outputs)
        self._idx = [names.index(b) for b in self.bodies]
        self._parts: dict[str, list[np.ndarray]] = {o: [] for o in self.outputs}
        self._time: list[np.ndarray] = []

    def update(self, time_s, x, v, a) -> None:
        arrays = {"displacement": x, "velocity": v, "acceleration": a}
        self._time.append(np.array(time_s))
        for o in self.outputs:
            self._parts[o].append(arrays[o][:, self._idx].copy())

    def result(self) -> dict[str, Any]:
        """``{"time_s": (N,), "bodies": names, "<output>": (N, n_selected)}``."""
        out: dict[str, Any] = {"time_s": np.concatenate(self._time), "bodies": self.bodies}
        for o in self.outputs:
            out[o] = np.concatenate(self._parts[o], axis=0)
        return out


class ComfortConsumer:
    """ISO 2631-1 a_w, VDV and MTVV of each body's acceleration, weighted chunk by chunk.

    Uses :class:`wheelvib.comfort.weighting.WeightingFilter` (stateful) and
    :class:`wheelvib.comfort.metrics.StreamingMetrics`, so the figures equal those of the
    in-memory :func:`wheelvib.comfort.verdict.evaluate` on the whole weighted record.

    Parameters
    ----------
    body_names : sequence of str
        All bodies of the model, in model order.
    sample_rate_hz : float
    weighting : str
        ISO 2631-1 weighting name (``"Wk"`` for vertical seat/whole-body, Table 3).
    bodies : sequence of str, optional
        Bodies to evaluate (default: all).
    start_s : float
        Metrics from this time on (the weighting filter runs from the first sample, so its
        state at ``start_s`` is that of the whole record, as ``iso2631 evaluate --discard``).
    """

    def __init__(
        self,
        body_names: Sequence[str],
        sample_rate_hz: float,
        weighting: str = "Wk",
        bodies: Sequence[str] | None = None,
        start_s: float = 0.0,
    ) -> None:
        names = tuple(body_names)
        sel = names if bodies is None else tuple(bodies)
        for b in sel:
            if b not in names:
                raise ParameterError(f"unknown body {b!r}; bodies are: {', '.join(names)}")
        self.bodies = sel
        self.weighting = weighting
        self.sample_rate_hz = float(sample_rate_hz)
        self.start_s = float(start_s)
        self._idx = [names.index(b) for b in sel]
        self._filter = WeightingFilter(weighting, self.sample_rate_hz, n_channels=len(sel))
        self._metrics = [StreamingMetrics(self.sample_rate_hz) for _ in sel]

    def update(self, time_s, x, v, a) -> None:
        weighted = self._filter.process(a[:, self._idx])
        if self.start_s > 0:
            sel = np.asarray(time_s) >= self.start_s
            if not np.any(sel):
                return
            weighted = weighted[sel]
        for k, m in enumerate(self._metrics):
            m.update(weighted[:, k])

    @property
    def tau_s(self) -> float:
        """Running r.m.s. integration time of the MTVV [s] (ISO 2631-1 clause 6.3.1)."""
        return self._metrics[0].tau_s if self._metrics else 1.0

    def _load_fused(self, acc: FusedAccumulators) -> None:
        """Take the reductions of a fused run (all bodies, model order) as this consumer's.

        The :class:`~wheelvib.comfort.metrics.StreamingMetrics` of each body get the sums,
        the peak and the largest window mean square; their ``result()`` does the rest.
        """
        for m, i in zip(self._metrics, self._idx, strict=True):
            m.n = acc.n_samples
            m.sum2 = float(acc.sum2[i])
            m.sum4 = float(acc.sum4[i])
            m.peak = float(acc.peak_weighted[i])
            m.max_ms = float(acc.max_window_mean_square[i])

    def result(self) -> dict[str, dict[str, Any]]:
        out = {}
        for b, m in zip(self.bodies, self._metrics, strict=True):
            res = m.result()
            out[b] = res.to_dict() if hasattr(res, "to_dict") else dict(res)
        return out


class FusionPlan(NamedTuple):
    """How the fused kernel serves a set of consumers (:func:`fusion_plan`)."""

    weighting: str | None
    sample_rate_hz: float | None
    tau_s: float
    start_s: float
    acceleration: bool  # some consumer takes the acceleration history (streamed spectra)


def fusion_plan(consumers: Mapping[str, Consumer], n_bodies: int) -> FusionPlan | None:
    """The :class:`FusionPlan` when the fused kernel can serve ``consumers``, else None.

    Fusable: numba is available and every consumer is exactly a :class:`PeakRmsConsumer`
    over all bodies, a :class:`ComfortConsumer` or a :class:`WelchConsumer`, the first
    sharing one ``start_s``, the second one weighting, sample rate and tau; a
    :class:`WelchConsumer` is fed the acceleration the fused kernel writes out per chunk.
    Anything else (custom consumers, histories) takes the reference path.
    """
    if not NUMBA_AVAILABLE or not consumers:
        return None
    starts, comfort = set(), set()
    acceleration = False
    for c in consumers.values():
        if type(c) is PeakRmsConsumer:
            if len(c.body_names) != n_bodies:
                return None
            starts.add(c.start_s)
        elif type(c) is ComfortConsumer:
            if c.start_s > 0:  # the fused accumulators start with the record
                return None
            comfort.add((c.weighting, c.sample_rate_hz, c.tau_s))
        elif type(c) is WelchConsumer:
            acceleration = True
        else:
            return None
    if len(starts) > 1 or len(comfort) > 1:
        return None
    weighting, rate, tau = comfort.pop() if comfort else (None, None, 1.0)
    return FusionPlan(weighting, rate, tau, (starts.pop() if starts else 0.0), acceleration)


_fusion_plan = fusion_plan  # earlier name


def fused_stream(
    system: SystemMatrices, dt_s: float, scheme, plan: FusionPlan, x0, v0, contact=None
) -> FusedStream:
    """The :class:`~wheelvib.analysis.fused.FusedStream` of a :class:`FusionPlan`."""
    return FusedStream(
        system, dt_s, scheme, plan.weighting, plan.tau_s, x0, v0, plan.start_s,
        sample_rate_hz=plan.sample_rate_hz, contact=contact,
        record_acceleration=plan.acceleration,
    )  # fmt: skip


def fused_update(consumers: Mapping[str, Consumer], chunk: WheelInputs, acc) -> None:
    """Hand the fused kernel's acceleration of a chunk to the consumers that take it."""
    if acc is None:
        return
    for c in consumers.values():
        if type(c) is WelchConsumer:
            c.update(chunk.time_s, None, None, acc)


def fused_load(consumers: Mapping[str, Consumer], stream: FusedStream) -> None:
    """Load the fused accumulators into the reducing consumers (after the last chunk)."""
    acc = stream.accumulators()
    for c in consumers.values():
        if type(c) is not WelchConsumer:
            c._load_fused(acc)


class WelchConsumer:
    """Welch PSDs of every body's acceleration, segment by segment
    (:class:`wheelvib.analysis.spectral.StreamingWelch`): the same as
    :func:`wheelvib.analysis.spectral.welch_psd` of the whole acceleration history.

    Parameters
    ----------
    n_total : int
        Samples the streamed record will have.
    dt_s : float
    """

    def __init__(self, n_total: int, dt_s: float) -> None:
        self._welch = StreamingWelch(n_total, dt_s)

    def update(self, time_s, x, v, a) -> None:
        self._welch.update(a)

    def result(self) -> tuple[np.ndarray, np.ndarray]:
        """(frequency_hz, psd (nf, n_bodies))."""
        return self._welch.result()


def _plan_or_refuse(
    consumers: Mapping[str, Consumer], n_bodies: int, fused: bool | None
) -> FusionPlan | None:
    plan = None if fused is False else fusion_plan(consumers, n_bodies)
    if fused is True and plan is None:
        raise ParameterError(
            "the fused kernel serves only PeakRmsConsumer (all bodies, one start_s), "
            "ComfortConsumer (one weighting) and WelchConsumer consumers, with numba "
            "available"
        )
    return plan


def drive_chunks(
    chunks: Iterable[WheelInputs],
    begin: Callable[[float], Any],
    plan: FusionPlan | None,
    consumers: Mapping[str, Consumer],
    overlap: bool | None,
    progress: Callable[[int, int], None] | None,
) -> Any:
    """The chunk loop of :func:`simulate_stream` and
    :func:`wheelvib.analysis.contact.simulate_contact_stream`: ``begin(dt_s)`` makes the
    stream at the first chunk, every chunk is advanced and handed to the consumers (the
    reference path: its outputs; the fused path, ``plan`` given: :func:`fused_update`),
    then ``progress(done_samples, 0)``. A :class:`Background` thread takes, on the fused
    path, the Welch segments of a plan that streams spectra (the weighting stays in the
    kernel; ``overlap`` as :func:`resolve_overlap`), else, only when asked
    (:func:`weighting_overlap`), the weighting and its metrics
    (:class:`~wheelvib.analysis.fused.FusedStream` ``advance(chunk, background)``: the
    deferred pass of :mod:`wheelvib.analysis.weigh_pass`). The spectra's thread is
    ``Background(adapt=True)``: it gives the Welch calls back to this thread mid-ride when
    waiting for it costs more than the calls would here (:meth:`Background._starved`).
    Returns the stream; refuses an empty ``chunks``."""
    run = None
    if plan is None:
        side_on = False
    elif plan.acceleration:  # the spectra's thread: on by default (default_overlap)
        side_on = resolve_overlap(overlap)
    else:  # the weighting's thread: only when asked (weighting_overlap)
        side_on = plan.weighting is not None and weighting_overlap(overlap)
    # the spectra's thread adapts (Background adapt: back to this thread when waiting for
    # it costs more than its calls would here); the weighting's has its own rule
    # (FusedStream._behind)
    with Background(side_on, adapt=plan is not None and plan.acceleration) as side:
        for chunk in chunks:
            if run is None:
                run = begin(chunk.dt_s)
            if plan is None:
                X, V, A = run.advance(chunk)
                for c in consumers.values():
                    c.update(chunk.time_s, X, V, A)
            elif plan.acceleration:
                side.submit(fused_update, consumers, chunk, run.advance(chunk))
            else:
                run.advance(chunk, side)
            if progress is not None:
                progress(run.n_samples, 0)
    if run is None:
        raise InputDataError("no input chunks were given")
    return run


@renamed_keywords(method="scheme")
def simulate_stream(
    model_or_system: Model | SystemMatrices,
    chunks: Iterable[WheelInputs],
    scheme: str | NewmarkScheme = "average",
    consumers: Mapping[str, Consumer] | None = None,
    x0=None,
    v0=None,
    f_interest_hz: float = 30.0,
    check: bool = True,
    progress=None,
    fused: bool | None = None,
    *,
    method: str | NewmarkScheme | None = None,
    overlap: bool | None = None,
) -> dict[str, Any]:
    """Run a chunked simulation and return each consumer's ``result()``.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
    chunks : iterable of WheelInputs
        Consecutive chunks of one record (any length, generated lazily if wished).
    scheme : str or NewmarkScheme
    consumers : mapping of name to consumer
        Default: ``{"summary": PeakRmsConsumer(all bodies)}``.
    x0, v0 : array_like, optional
    f_interest_hz : float
        For the time-step check of the first chunk's dt.
    check : bool
        Check the time step first (raises if unstable; warnings returned under ``warnings``).
    progress : callable, optional
        ``progress(done_samples, 0)`` after each chunk (the total is unknown).
    fused : bool, optional
        None (default): use the fused kernel (:mod:`wheelvib.analysis.fused`) when the
        consumers allow it (module docstring), the reference path otherwise. False: always
        the reference path (each chunk's outputs handed to the consumers). True: require the
        fused kernel (:class:`~wheelvib.errors.ParameterError` if the consumers do not allow
        it).

    method : str or NewmarkScheme, optional
        Earlier name of ``scheme`` (deprecated: warns).
    overlap : bool, optional
        On the fused path with streamed spectra, run each chunk's Welch segments
        (:class:`WelchConsumer`) in a thread while the kernel advances the next chunk;
        without spectra, and only when True (:func:`weighting_overlap`), the weighting and
        its metrics (:mod:`wheelvib.analysis.weigh_pass`) while the kernel steps the next
        piece (:class:`Background`: the same results bit for bit). None (default): the
        spectra's thread by :func:`default_overlap` (on with two or more CPUs, off in
        worker processes), no weighting thread.

    Returns
    -------
    dict
        ``{consumer name: result, "n_samples": int, "duration_s": float, "dt_s": float,
        "method": str, "warnings": [str], "fused": bool}``.
    """
    method = scheme_argument(scheme, method)
    s = as_system(model_or_system)
    scheme = get_scheme(method)
    cons = dict(consumers) if consumers is not None else {"summary": PeakRmsConsumer(s.body_names)}
    plan = _plan_or_refuse(cons, s.n_bodies, fused)
    warns: list[str] = []

    def begin(dt_s: float) -> NewmarkStream | FusedStream:
        if check:
            warns.extend(check_time_step(s, dt_s, scheme, f_interest_hz))
        if plan is None:
            return NewmarkStream(s, dt_s, scheme, x0=x0, v0=v0)
        return fused_stream(s, dt_s, scheme, plan, x0, v0)

    stream = drive_chunks(chunks, begin, plan, cons, overlap, progress)
    if plan is not None:
        fused_load(cons, stream)
    out: dict[str, Any] = {name: c.result() for name, c in cons.items()}
    out["n_samples"] = stream.n_samples
    out["dt_s"] = stream.dt_s
    out["duration_s"] = (stream.n_samples - 1) * stream.dt_s
    out["method"] = scheme.name
    out["warnings"] = warns
    out["fused"] = plan is not None
    return out


@renamed_keywords(method="scheme")
def simulate_summary(
    model_or_system: Model | SystemMatrices,
    chunks: Iterable[WheelInputs],
    scheme: str | NewmarkScheme = "average",
    weighting: str | None = "Wk",
    bodies: Sequence[str] | None = None,
    start_s: float = 0.0,
    fused: bool | None = None,
    *,
    method: str | NewmarkScheme | None = None,
) -> dict[str, Any]:
    """Summary-only simulation (``--summary-only``): metrics per body, no time history.

    Parameters
    ----------
    model_or_system : Model or SystemMatrices
    chunks : iterable of WheelInputs
        Consecutive chunks of the ride (e.g. :func:`split_inputs` of an in-memory record, a
        chunked road generator, :func:`sine_chunks`).
    scheme : str or NewmarkScheme
    weighting : str or None
        ISO 2631-1 weighting of the accelerations for a_w, VDV and MTVV (``None``: skip).
    bodies : sequence of str, optional
        Bodies to report (default: all).
    start_s : float
        Statistics (peaks, r.m.s. and the weighted metrics) from this time on; the
        simulation and the weighting filter run from the start.
    fused : bool, optional
        Passed to :func:`simulate_stream`: None runs the fused kernel (numba available),
        False the reference path of separate weighting and reductions.

    method : str or NewmarkScheme, optional
        Earlier name of ``scheme`` (deprecated: warns).

    Returns
    -------
    dict
        ``{"bodies": {name: {"peak_displacement_m", "rms_displacement_m",
        "peak_acceleration_m_s2", "rms_acceleration_m_s2", and with a weighting the keys of
        the comfort metrics (e.g. a_w_m_s2, vdv_m_s1_75, mtvv_m_s2)}}, "weighting": str|None,
        "n_samples", "duration_s", "dt_s", "method", "warnings"}``.
    """
    method = scheme_argument(scheme, method)
    s = as_system(model_or_system)
    names = s.body_names if bodies is None else tuple(bodies)
    for b in names:
        if b not in s.body_names:
            raise ParameterError(f"unknown body {b!r}; bodies are: {', '.join(s.body_names)}")
    it = iter(chunks)
    first = next(it, None)
    if first is None:
        raise InputDataError("no input chunks were given")
    cons: dict[str, Consumer] = {"peaks": PeakRmsConsumer(s.body_names, start_s)}
    if weighting is not None:
        cons["comfort"] = ComfortConsumer(
            s.body_names, 1.0 / first.dt_s, weighting, names, start_s=start_s
        )

    def chained() -> Iterator[WheelInputs]:
        yield first
        yield from it

    res = simulate_stream(s, chained(), method, cons, fused=fused)
    per_body: dict[str, dict[str, Any]] = {}
    for b in names:
        entry: dict[str, Any] = dict(res["peaks"][b])
        if weighting is not None:
            entry.update(res["comfort"][b])
        per_body[b] = entry
    return {
        "bodies": per_body,
        "weighting": weighting,
        "n_samples": res["n_samples"],
        "duration_s": res["duration_s"],
        "dt_s": res["dt_s"],
        "method": res["method"],
        "warnings": res["warnings"],
    }
