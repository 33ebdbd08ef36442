"""Frequency-chunked evaluation over joblib worker processes.

The only module that imports joblib. Which chunks a study maps and on how many processes is
decided by :mod:`railfw.parallel.policy`; this module runs them. Every frequency is computed
independently (numerics act per frequency), so results are identical for any ``n_jobs`` and any
chunking (tested bitwise).

BLAS is held to one thread per process: stacked small solves are faster that way
(docs/performance.md, "BLAS policy"), and parallelism comes from the processes. The BLAS
libraries are probed once per process (a cached :class:`threadpoolctl.ThreadpoolController`);
each chunk only sets the thread count. Chunks are
computed under :func:`computing`: that thread count, a small ufunc buffer, and the large
temporaries kept in the heap (:func:`railfw.parallel.allocator.tune`).

Parallel map (:func:`map_chunks`, ``n_jobs`` = k > 1): this process and k - 1 loky workers of
joblib's reusable pool (:func:`worker_pool`) share the chunks. The workers claim them from the
front of the list, one in flight each, the next one handed out the moment the previous answers
(a callback of its future, so a worker never waits for this process); this process claims them
from the end and computes them itself, so that both ends meet in the middle within one chunk. A
cold pool (a fresh worker's start-up before its first chunk) thus costs no wall time: this
process computes alone meanwhile, on its own core; if every chunk was claimed before any worker
answered, it also computes the chunks still in flight, newest first (the duplicate of a chunk
gives the same values). Workers idle for :data:`WORKER_TIMEOUT` s end. The designs measured for
this map: docs/performance.md, "n_jobs: this process and n_jobs − 1 workers share the chunks
(2026-12-17)".

Under the Dask backend (:func:`railfw.parallel.backend.using`) a parallel map's chunks all go to
the cluster instead (:mod:`railfw.parallel.dask_map`), with the same progress.

Progress: a tqdm bar on a terminal when asked for; otherwise INFO lines on the ``railfw.parallel.sweep``
logger at most every :data:`PROGRESS_INTERVAL` s (nothing for runs shorter than that).
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import contextvars
import functools
import logging
import os
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from railfw.parallel import allocator, backend

__all__ = ["map_chunks", "effective_jobs", "serial_here", "serial_inside", "worker_pool", "pool_is_warm", "warm_pool",
           "computing", "UFUNC_BUFFER"]

T = TypeVar("T")

log = logging.getLogger(__name__)

#: seconds between progress log lines when no progress bar is shown
PROGRESS_INTERVAL = 10.0
#: seconds an idle worker process waits for more chunks before it ends
WORKER_TIMEOUT = 300.0


def effective_jobs(n_jobs: int) -> int:
    """Worker count: ``n_jobs`` (-1 = all cores), 1 inside a worker (:func:`serial_here`: no oversubscription)."""
    if serial_here():
        return 1
    cores = os.cpu_count() or 1
    return cores if n_jobs == -1 else max(1, min(int(n_jobs), cores))


#: set while a chunk runs as a task of another pool (a Dask worker): maps inside it stay serial
_SERIAL_INSIDE: contextvars.ContextVar[bool] = contextvars.ContextVar("railfw_serial_inside", default=False)


def serial_here() -> bool:
    """True where every map must run serially: inside a joblib/loky worker, inside a chunk run by
    :func:`serial_inside` (a Dask task), or with ``RAILFW_INNER_SERIAL=1`` (for other process pools)."""
    return os.environ.get("RAILFW_INNER_SERIAL") == "1" or _SERIAL_INSIDE.get() or _inside_worker()


@contextlib.contextmanager
def serial_inside() -> Iterator[None]:
    """Within the block (a chunk computed as a task of a cluster), maps run serially in this thread."""
    token = _SERIAL_INSIDE.set(True)
    try:
        yield
    finally:
        _SERIAL_INSIDE.reset(token)


def worker_pool(n_jobs: int) -> Any:
    """The loky pool :func:`map_chunks` uses for ``n_jobs``: joblib's reusable executor of
    ``effective_jobs(n_jobs) - 1`` workers (this process is the other one); None when serial."""
    workers = effective_jobs(n_jobs) - 1
    if workers < 1:
        return None
    from joblib.executor import get_memmapping_executor

    return get_memmapping_executor(workers, timeout=WORKER_TIMEOUT)


#: n_jobs -> the pool of a map in which a worker answered (see pool_is_warm)
_ANSWERED: dict[int, Any] = {}


def pool_is_warm(n_jobs: int) -> bool:
    """True if a worker of the pool for ``n_jobs`` has answered in this process and all its
    workers are still alive (they end after :data:`WORKER_TIMEOUT` s idle). Starts nothing.

    A cold pool's worker costs the other core its start-up (and a little of this one's time),
    which only a long enough run wins back (:data:`railfw.parallel.policy.COLD_POOL_BELOW`; see
    docs/performance.md, "Run-time estimate, warning, progress").
    """
    executor = _ANSWERED.get(effective_jobs(n_jobs))
    processes = getattr(executor, "_processes", None)  # loky's table of its worker processes
    return bool(processes) and all(process.is_alive() for process in processes.values())


def warm_pool(n_jobs: int, task: Callable[[], Any] | None = None) -> Any:
    """Start the pool for ``n_jobs`` and wait until each of its workers has answered a trivial
    task (or run ``task``, a picklable callable, at least once); returns it (None when serial).
    Then :func:`pool_is_warm` holds, so that shorter runs use it too (estimated from
    :data:`railfw.parallel.policy.SERIAL_BELOW` up to ``COLD_POOL_BELOW`` s; e.g. before a
    series of short studies in a notebook, or a benchmark that clears every worker's caches)."""
    executor = worker_pool(n_jobs)
    if executor is None:
        return None
    job = os.getpid if task is None else functools.partial(_run_then_pid, task)
    workers = getattr(executor, "_max_workers", effective_jobs(n_jobs) - 1)
    for _ in range(10):  # tiny tasks until every worker has run one
        if len({f.result() for f in [executor.submit(job) for _ in range(8 * workers)]}) >= workers:
            break
    _ANSWERED[effective_jobs(n_jobs)] = executor
    return executor


def _run_then_pid(task: Callable[[], Any]) -> int:
    task()
    return os.getpid()


def _inside_worker() -> bool:
    """True inside a joblib/loky worker process (e.g. a job of Hydra's joblib launcher).

    A worker has imported joblib to run its task: where joblib is not imported this is no worker,
    and the import of loky's executor is not paid (docs/performance.md, "The command line, third
    pass (2026-12-17, third stop)").
    """
    if "joblib" not in sys.modules:
        return False
    try:
        from joblib.externals.loky.process_executor import _CURRENT_DEPTH
    except ImportError:  # private name moved: fall back to "not the main process"
        import multiprocessing

        return multiprocessing.parent_process() is not None
    return _CURRENT_DEPTH > 0


_BLAS: dict[str, Any] = {}


def _blas() -> Any:
    """This process's threadpoolctl controller, created (BLAS libraries probed) on first use."""
    if "controller" not in _BLAS:
        from threadpoolctl import ThreadpoolController

        _BLAS["controller"] = ThreadpoolController()
    return _BLAS["controller"]


#: elements of numpy's ufunc buffer while chunks are computed (numpy's default: 8192)
UFUNC_BUFFER = 1024


@contextlib.contextmanager
def computing() -> Iterator[None]:
    """The settings chunks are computed under: one BLAS thread, :data:`UFUNC_BUFFER`, and the
    heap kept (:func:`railfw.parallel.allocator.tune`, once per process).

    numpy buffers a whole operation on a strided view (``a[..., k, :]``) that fits in its ufunc
    buffer (8192 elements by default), copying it first, which makes the stacked products of a
    frequency chunk of that size slower per element than on a larger one. A smaller buffer lets
    them run strided, at the speed of contiguous arrays (see docs/performance.md, "Allocator and
    ufunc buffer (2026-12-17, second stop)").
    """
    allocator.tune()
    previous = np.setbufsize(UFUNC_BUFFER)
    try:
        with _blas().limit(limits=1):
            yield
    finally:
        np.setbufsize(previous)


def _compute_chunk(func: Callable[[NDArray], T], chunk: NDArray) -> T:
    with computing():
        return func(chunk)


class _Progress:
    """Progress of a sweep: a tqdm bar on a terminal (``bar=True``), else throttled INFO log lines."""

    def __init__(self, total: int, description: str, bar: bool, unit: str = "frequencies") -> None:
        self.total, self.description, self.done, self.unit = total, description, 0, unit
        self.start = self.last = time.perf_counter()
        self.logged = False
        self.bar: Any = None
        if bar and total and sys.stderr.isatty():
            from tqdm.auto import tqdm

            short = {"frequencies": "freq"}.get(unit, unit.removesuffix("s"))
            self.bar = tqdm(total=total, desc=description, unit=short, leave=False)

    def update(self, count: int) -> None:
        self.done += count
        if self.bar is not None:
            self.bar.update(count)
            return
        now = time.perf_counter()
        if now - self.last >= PROGRESS_INTERVAL and self.done < self.total:
            elapsed = now - self.start
            remaining = elapsed * (self.total - self.done) / max(self.done, 1)
            log.info("%s: %d/%d %s (%.0f %%), %.0f s elapsed, about %.0f s left", self.description, self.done,
                     self.total, self.unit, 100 * self.done / self.total, elapsed, remaining)
            self.last, self.logged = now, True

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.logged:
            log.info("%s: %d %s in %.1f s", self.description, self.total, self.unit, time.perf_counter() - self.start)


def map_chunks(
    func: Callable[[NDArray], T],
    values: NDArray,
    chunks: Sequence[slice],
    n_jobs: int = 1,
    progress: bool = False,
    description: str = "frequencies",
    unit: str = "frequencies",
) -> list[T]:
    """``[func(values[c]) for c in chunks]``, over ``n_jobs`` worker processes (this one helps while they start),
    or as tasks of the active Dask cluster (:func:`railfw.parallel.backend.active`; all on the cluster).

    ``progress``: a tqdm bar when stderr is a terminal; without a bar, runs longer than
    :data:`PROGRESS_INTERVAL` log INFO progress lines, counting ``unit`` (the elements of
    ``values``: frequencies, or e.g. random-track samples). ``func`` must be picklable (a
    module-level function or a ``functools.partial`` of one) and give the same result for a
    chunk wherever it runs.
    """
    runner = None if serial_here() else backend.active()
    # on a cluster: n_jobs tasks at once (-1: its worker count), not bounded by this machine's cores
    jobs = effective_jobs(n_jobs) if runner is None else runner.workers() if n_jobs == -1 else max(1, int(n_jobs))
    tracker = _Progress(sum(c.stop - c.start for c in chunks), description, bool(progress), unit)
    try:
        if jobs == 1 or len(chunks) == 1:
            results: list[T] = []
            with computing():
                for c in chunks:
                    results.append(func(values[c]))
                    tracker.update(c.stop - c.start)
            return results
        if runner is not None:
            return runner.map(func, values, list(chunks), tracker.update)
        return _map_over_workers(func, values, list(chunks), jobs, tracker)
    finally:
        tracker.close()


def _map_over_workers(func: Callable[[NDArray], T], values: NDArray, chunks: list[slice], jobs: int,
                      tracker: _Progress) -> list[T]:
    """:func:`map_chunks` over this process (from the end of ``chunks``) and ``jobs - 1`` workers (from the front)."""
    executor = worker_pool(jobs)  # a session mixing joblib.Parallel and this map shares one pool
    lock = threading.Lock()
    ends = {"front": 0, "back": len(chunks) - 1}
    futures: dict[int, Any] = {}  # chunk -> its future, for chunks handed to a worker
    answered = threading.Event()  # a worker has finished a chunk
    stopped = threading.Event()  # an error or interrupt: hand out nothing more
    results: dict[int, T] = {}
    broken: list[BaseException] = []  # an error handing out a chunk (in the pool's result thread)

    def claim(end: str) -> int | None:
        with lock:
            if stopped.is_set() or ends["front"] > ends["back"]:
                return None
            i = ends[end]
            ends[end] += 1 if end == "front" else -1
            return i

    def hand_out() -> None:
        i = claim("front")
        if i is None:
            return
        try:
            future = executor.submit(_compute_chunk, func, np.asarray(values[chunks[i]]))
        except BaseException as exc:  # a broken pool: this process raises it
            broken.append(exc)
            stopped.set()
            return
        with lock:
            futures[i] = future
        future.add_done_callback(finished)

    def finished(future: Any) -> None:  # in the pool's result thread
        if future.cancelled() or future.exception() is not None:
            return  # this process raises it when it collects
        answered.set()
        hand_out()

    def collect(block: bool = False) -> None:
        if broken:
            raise broken[0]
        with lock:
            pending = [(i, f) for i, f in futures.items() if i not in results]
        if block and pending:
            concurrent.futures.wait([f for _, f in pending], return_when=concurrent.futures.FIRST_COMPLETED)
        for i, future in pending:
            if future.done() and i not in results:
                results[i] = future.result()  # a worker's error is raised here
                tracker.update(chunks[i].stop - chunks[i].start)

    def local(i: int) -> None:
        results[i] = _compute_chunk(func, values[chunks[i]])
        tracker.update(chunks[i].stop - chunks[i].start)

    try:
        for _ in range(jobs - 1):
            hand_out()
        while (i := claim("back")) is not None:  # this process's share, from the end
            local(i)
            collect()
        if not answered.is_set():  # every chunk claimed, no worker up yet: compute theirs too, newest first
            with lock:
                waiting = sorted((i for i in futures if i not in results), reverse=True)
            for i in waiting:
                collect()
                if answered.is_set():
                    break
                if i not in results:
                    local(i)
        while len(results) < len(chunks):
            collect(block=True)
    except BaseException as exc:
        stopped.set()  # nothing more is handed out
        with lock:
            unfinished = any(not f.done() for f in futures.values())
        if unfinished and not isinstance(exc, Exception):  # Ctrl-C: no worker computes on for nothing
            executor.shutdown(wait=False, kill_workers=True)
        raise  # after an error a worker finishes its one chunk in flight and waits for the next map
    # chunks this process computed while a cold pool started may still be on their way to a worker:
    # left to run (at most one per worker), never cancelled, as loky's queue does not always
    # survive a cancelled future when its pool is shut down later
    if answered.is_set():
        _ANSWERED[jobs] = executor
    return [results[i] for i in range(len(chunks))]
