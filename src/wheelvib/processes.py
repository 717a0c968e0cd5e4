"""Worker processes that never outlive the process that started them.

A local process pool (``concurrent.futures.ProcessPoolExecutor`` with the ``forkserver``
start method) has three kinds of helper: the fork server, the workers (children of the fork
server, not of the caller) and multiprocessing's resource tracker. When the caller dies
without running its clean-up -- SIGKILL, the OOM killer, a closed terminal -- a worker in
the middle of a long task keeps computing, and every helper keeps the caller's standard
output open, so a program reading that output waits for ever.

:func:`watched_process_pool` gives each worker a watchdog (:func:`watch_parent`, its pool
initializer): a thread that waits on a ``pidfd`` of the caller (Linux >= 5.3; elsewhere it
polls every half second) and ends the worker at once when the caller is gone, and, on Linux,
``prctl(PR_SET_PDEATHSIG, SIGKILL)`` so that a worker also dies with its fork server. The
fork server leaves when the caller's end of its "alive" pipe closes, and the resource
tracker when the last of them has gone. On an exception in the caller (Ctrl-C, SIGTERM
turned into ``SystemExit`` by the CLI) the workers are killed rather than waited for.

Workers start once. The pool's workers are forked from one fork server that has already
imported the modules the tasks need (``preload``), so that a worker does not import the
package again; an ``initializer`` runs once per worker (e.g. to load compiled kernels), and
the workers serve every task of the pool, not one task each. :func:`run_tasks` runs a list of
tasks in such a pool, or in this process when there are too few to be worth a worker.
"""

from __future__ import annotations

import concurrent.futures
import ctypes
import multiprocessing
import os
import select
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

#: prctl option of Linux <sys/prctl.h>: signal sent to this process when its parent dies.
PR_SET_PDEATHSIG = 1
#: Polling interval of the parent watch where no pidfd is available [s].
POLL_INTERVAL_S = 0.5


def _set_parent_death_signal() -> None:
    """Linux: have the kernel send SIGKILL to this process when its parent exits."""
    if not sys.platform.startswith("linux"):
        return
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):  # pragma: no cover - no prctl: the watchdog remains
        pass


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a zombie (dead, not yet reaped) still answers kill(pid, 0)
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            return fh.read().rsplit(")", 1)[-1].split()[0] != "Z"
    except (OSError, IndexError):
        return True


def watch_parent(pid: int) -> None:
    """End this process as soon as process ``pid`` has exited (pool initializer).

    Uses ``os.pidfd_open`` (the pidfd becomes readable when the process exits, zombie or
    not) where available, else polls :func:`_alive` every :data:`POLL_INTERVAL_S`.
    """
    _set_parent_death_signal()
    try:
        fd = os.pidfd_open(pid)
    except (AttributeError, OSError):
        fd = None
    if fd is None and not _alive(pid):
        os._exit(1)

    def wait() -> None:
        if fd is not None:
            select.select([fd], [], [])
            os._exit(1)
        while _alive(pid):
            time.sleep(POLL_INTERVAL_S)
        os._exit(1)

    threading.Thread(target=wait, name="wheelvib-parent-watch", daemon=True).start()


def kill_workers(pool: concurrent.futures.ProcessPoolExecutor) -> None:
    """Kill the pool's workers now and drop its pending tasks (no waiting for running
    tasks to finish)."""
    # ``_processes`` is the executor's own table of workers (CPython 3.8-3.13); there is no
    # public way to stop a running task before Python 3.14's terminate_workers()
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for p in procs:
        try:
            p.kill()
        except (OSError, ValueError, AttributeError):
            pass
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        try:
            p.join(timeout=2.0)
        except (OSError, ValueError, AssertionError):
            pass


def _start_worker(pid: int, initializer: Callable[..., Any] | None, initargs: tuple) -> None:
    """Pool initializer: the parent watch (:func:`watch_parent`), then ``initializer``."""
    watch_parent(pid)
    if initializer is not None:
        initializer(*initargs)


@contextmanager
def watched_process_pool(
    max_workers: int | None,
    *,
    preload: Sequence[str] = (),
    initializer: Callable[..., Any] | None = None,
    initargs: tuple = (),
) -> Iterator[concurrent.futures.Executor]:
    """A ``ProcessPoolExecutor`` (forkserver start method: safe when the caller already runs
    threads, e.g. a Dask client) whose workers die with the caller (module docstring).

    Parameters
    ----------
    max_workers : int or None
    preload : sequence of str
        Modules the fork server imports before it forks the workers (each worker starts with
        them imported). Takes effect when this process starts its fork server (its first
        pool); later pools fork from the same server, and import what it lacks themselves.
    initializer : callable, optional
        Run once in each worker after the parent watch (``initializer(*initargs)``).

    On an exception in the ``with`` block (including ``KeyboardInterrupt`` and
    ``SystemExit``) the workers are killed instead of being waited for.
    """
    ctx = multiprocessing.get_context("forkserver")
    if preload:
        ctx.set_forkserver_preload(["wheelvib.processes", *preload])
    pool = concurrent.futures.ProcessPoolExecutor(
        max_workers=max_workers,
        mp_context=ctx,
        initializer=_start_worker,
        initargs=(os.getpid(), initializer, tuple(initargs)),
    )
    try:
        yield pool
    except BaseException:
        kill_workers(pool)
        raise
    pool.shutdown(wait=True)


def available_cpus() -> int:
    """CPUs this process may run on (its affinity mask on Linux, else ``os.cpu_count()``),
    at least 1: the one count of threads a computation may use (the random road's
    transforms, ``excitation.roads._workers``; a streamed ride's overlap,
    ``analysis.streaming.default_overlap``)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # not on Linux
        return max(1, os.cpu_count() or 1)


def worker_count(workers: int | None, n_tasks: int) -> int:
    """Workers to use for ``n_tasks`` tasks: ``workers`` (default the machine's cores), at
    most one per task, at least 1."""
    n = workers if workers is not None else (os.cpu_count() or 1)
    return max(1, min(int(n), int(n_tasks)))


def run_tasks(
    fn: Callable[..., Any],
    tasks: Sequence[tuple],
    workers: int | None | concurrent.futures.Executor = 1,
    *,
    preload: Sequence[str] = (),
    progress: Callable[[int, int], None] | None = None,
    caller: bool = False,
) -> list[Any]:
    """``[fn(*task) for task in tasks]``, in order: in this process when one worker would do
    (``workers`` <= 1 or a single task), else in a :func:`watched_process_pool` of
    :func:`worker_count` workers, or in ``workers`` itself when it is an executor already
    running (so that several rounds of tasks share its workers; ``fn`` and the tasks must
    pickle). ``progress(done, total)`` after each task, in completion order.

    ``caller=True`` (with an executor): this process works too, in a thread, taking the
    next task whenever it is free, as the executor's workers do (at most as many tasks in
    the executor as it has workers). A pool of N - 1 workers and the caller then keep N
    cores busy, and the caller starts at once, while its workers are still starting
    (:func:`watched_process_pool`'s fork server importing the package). ``fn`` must then be
    safe to run in a thread beside the caller (numba's compiled kernels release the GIL)."""
    if isinstance(workers, concurrent.futures.Executor):
        if caller:
            return _collect_with_caller(workers, fn, tasks, progress)
        return _collect(workers, fn, tasks, progress)
    n = worker_count(workers, len(tasks))
    out: list[Any] = [None] * len(tasks)
    if n <= 1:
        for i, task in enumerate(tasks):
            out[i] = fn(*task)
            if progress is not None:
                progress(i + 1, len(tasks))
        return out
    with watched_process_pool(n, preload=preload) as pool:
        return _collect(pool, fn, tasks, progress)


def _collect(pool, fn, tasks, progress) -> list[Any]:
    out: list[Any] = [None] * len(tasks)
    futs = {pool.submit(fn, *task): i for i, task in enumerate(tasks)}
    for done, fut in enumerate(concurrent.futures.as_completed(futs), 1):
        out[futs[fut]] = fut.result()
        if progress is not None:
            progress(done, len(tasks))
    return out


def _collect_with_caller(pool, fn, tasks, progress) -> list[Any]:
    """:func:`run_tasks` with the caller as one more worker (``caller=True``)."""
    n_pool = max(1, int(getattr(pool, "_max_workers", 1) or 1))
    out: list[Any] = [None] * len(tasks)
    lock = threading.Lock()
    state = {"next": 0, "done": 0, "failed": False}
    errors: list[BaseException] = []

    def take() -> int | None:
        with lock:
            if state["failed"] or state["next"] >= len(tasks):
                return None
            state["next"] += 1
            return state["next"] - 1

    def finished(i: int, value: Any) -> None:
        with lock:
            out[i] = value
            state["done"] += 1
            if progress is not None:
                progress(state["done"], len(tasks))

    def local(i: int | None) -> None:
        while i is not None:
            try:
                value = fn(*tasks[i])
            except BaseException as exc:  # re-raised in the caller's thread below
                with lock:
                    state["failed"] = True
                errors.append(exc)
                return
            finished(i, value)
            i = take()

    # the caller's first task is its own (the first), the pool's workers take the next ones
    thread = threading.Thread(target=local, args=(take(),), name="wheelvib-caller-worker",
                              daemon=True)  # fmt: skip
    pending: dict[concurrent.futures.Future, int] = {}

    def fill() -> None:
        while len(pending) < n_pool and (i := take()) is not None:
            pending[pool.submit(fn, *tasks[i])] = i

    fill()
    thread.start()
    try:
        while pending:
            done, _ = concurrent.futures.wait(
                pending, return_when=concurrent.futures.FIRST_COMPLETED
            )
            for fut in done:
                i = pending.pop(fut)
                finished(i, fut.result())
            fill()
    except BaseException:
        with lock:
            state["failed"] = True
        raise
    thread.join()
    if errors:
        raise errors[0]
    return out
