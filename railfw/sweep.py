"""Frequency-chunked evaluation over joblib worker processes.

The only module that imports joblib. Chunking rule (:func:`frequency_chunks`): as few chunks as
the chosen solver's working memory allows (:data:`MEMORY_BUDGET` per chunk), at least one per
worker, and about ten for long runs (progress); a serial short run is one chunk, so fixed
per-chunk costs (the solver's per-support steps, the waves) are paid once. Every frequency is
computed independently (numerics act per frequency), so results are identical for any
``n_jobs`` and any chunking (tested bitwise).

BLAS is held to one thread per process: stacked small solves are faster that way, and
parallelism comes from the processes. The BLAS libraries are probed once per process (a cached
:class:`threadpoolctl.ThreadpoolController`); each chunk only sets the thread count.

Parallel map (:func:`map_chunks`, ``n_jobs`` = k > 1): k loky workers of joblib's reusable pool
take chunks from the front of the list, two in flight each. A cold pool (:func:`pool_is_warm`
false: no worker of it has answered in this process within the last :data:`WARM_FOR` s) takes
0.3-0.6 s before its first answer; until then this process takes chunks from the end of the list
and computes them itself, so the start-up costs no wall time, and if everything was handed out
before any worker answered, it also computes the chunks still in flight (the duplicate of a
chunk gives the same values). A warm pool's workers compute everything and this process only
hands out and collects (a third computing process on two cores would only delay the last
chunk). Callers cut :func:`chunks_per_worker` chunks per worker: two for a warm pool (each chunk
pays the solver's fixed per-chunk steps), more for a cold one (this process's share is unknown).
Workers idle for :data:`WORKER_TIMEOUT` s end.

Progress: a tqdm bar on a terminal when asked for; otherwise INFO lines on the ``railfw.sweep``
logger at most every :data:`PROGRESS_INTERVAL` s (nothing for runs shorter than that).
"""

from __future__ import annotations

import concurrent.futures
import logging
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

__all__ = ["frequency_chunks", "map_chunks", "effective_jobs", "chunks_per_worker", "pool_is_warm", "MEMORY_BUDGET"]

T = TypeVar("T")

log = logging.getLogger(__name__)

#: working memory (bytes) of one chunk, per process, as estimated by the solver
MEMORY_BUDGET = 256 * 2**20
#: seconds between progress log lines when no progress bar is shown
PROGRESS_INTERVAL = 10.0
#: seconds an idle worker process waits for more chunks before it ends
WORKER_TIMEOUT = 300.0
#: chunks in flight per worker process (one computing, one queued: it never waits for this process)
IN_FLIGHT_PER_WORKER = 2
#: a pool whose worker answered within this many seconds counts as warm (well inside WORKER_TIMEOUT)
WARM_FOR = 0.5 * WORKER_TIMEOUT
#: chunks per worker for a cold pool (this process computes a share of unknown size while it starts)
COLD_CHUNKS_PER_WORKER = 4

#: the pool a worker of which last answered, and when (time.monotonic())
_LAST_ANSWER: dict[str, Any] = {}


def frequency_chunks(num_frequencies: int, bytes_per_frequency: float, parts: int = 1) -> list[slice]:
    """Contiguous slices covering ``num_frequencies``: the fewest within :data:`MEMORY_BUDGET`, at least ``parts``.

    Chunk sizes differ by at most one frequency (balanced workers).
    """
    if num_frequencies <= 0:
        return []
    by_memory = max(1, int(MEMORY_BUDGET // max(float(bytes_per_frequency), 1.0)))
    count = min(num_frequencies, max(int(parts), 1, math.ceil(num_frequencies / by_memory)))
    bounds = [i * num_frequencies // count for i in range(count + 1)]
    return [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]


def effective_jobs(n_jobs: int) -> int:
    """Worker count: ``n_jobs`` (-1 = all cores), 1 inside a worker process (no oversubscription).

    ``RAILFW_INNER_SERIAL=1`` forces serial evaluation (for other process pools).
    """
    if os.environ.get("RAILFW_INNER_SERIAL") == "1" or _inside_worker():
        return 1
    cores = os.cpu_count() or 1
    return cores if n_jobs == -1 else max(1, min(int(n_jobs), cores))


def _executor(workers: int) -> Any:
    """joblib's reusable pool of ``workers`` loky processes (what ``joblib.Parallel`` uses too)."""
    from joblib.executor import get_memmapping_executor

    return get_memmapping_executor(workers, timeout=WORKER_TIMEOUT)


def pool_is_warm(jobs: int) -> bool:
    """True if the pool that ``n_jobs = jobs`` uses answered recently and all its workers are alive.

    Reads only this module's record and the pool's process table: starts nothing.
    """
    workers = effective_jobs(jobs)
    executor = _LAST_ANSWER.get("executor")
    if workers == 1 or executor is None or time.monotonic() - _LAST_ANSWER["at"] > WARM_FOR:
        return False
    if getattr(executor, "_max_workers", None) != workers:
        return False
    processes = getattr(executor, "_processes", None) or {}  # loky's private table; absent: assume cold
    return len(processes) == workers and all(p.is_alive() for p in processes.values())


def chunks_per_worker(jobs: int) -> int:
    """Chunks to cut per worker for ``n_jobs = jobs``: 2 on a warm pool, :data:`COLD_CHUNKS_PER_WORKER` on a cold one."""
    return IN_FLIGHT_PER_WORKER if pool_is_warm(jobs) else COLD_CHUNKS_PER_WORKER


def _inside_worker() -> bool:
    """True inside a joblib/loky worker process (e.g. a job of Hydra's joblib launcher)."""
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


def _run_single_threaded(func: Callable[[NDArray], T], chunk: NDArray) -> T:
    with _blas().limit(limits=1):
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
    """``[func(values[c]) for c in chunks]``, over ``n_jobs`` worker processes (this one helps while they start).

    ``progress``: a tqdm bar when stderr is a terminal; without a bar, runs longer than
    :data:`PROGRESS_INTERVAL` log INFO progress lines, counting ``unit`` (the elements of
    ``values``: frequencies, or e.g. random-track samples). ``func`` must be picklable (a
    module-level function or a ``functools.partial`` of one) and give the same result for a
    chunk wherever it runs.
    """
    jobs = effective_jobs(n_jobs)
    tracker = _Progress(sum(c.stop - c.start for c in chunks), description, bool(progress), unit)
    try:
        if jobs == 1 or len(chunks) == 1:
            results: list[T] = []
            with _blas().limit(limits=1):
                for c in chunks:
                    results.append(func(values[c]))
                    tracker.update(c.stop - c.start)
            return results
        return _map_over_workers(func, values, list(chunks), jobs, tracker)
    finally:
        tracker.close()


def _map_over_workers(func: Callable[[NDArray], T], values: NDArray, chunks: list[slice], workers: int,
                      tracker: _Progress) -> list[T]:
    """:func:`map_chunks` over ``workers`` loky processes, this one helping while a cold pool starts."""
    warm = pool_is_warm(workers)
    executor = _executor(workers)  # a session mixing joblib.Parallel and this map shares one pool
    results: dict[int, T] = {}
    in_flight: dict[int, Any] = {}
    duplicated: list[Any] = []  # futures of chunks also computed here
    front, back = 0, len(chunks) - 1  # next chunk for the workers / for this process

    def local(i: int) -> None:
        results[i] = _run_single_threaded(func, values[chunks[i]])
        if i in in_flight:
            duplicated.append(in_flight.pop(i))
        tracker.update(chunks[i].stop - chunks[i].start)

    def harvest(block: bool = False) -> bool:
        """Take the finished chunks (waiting for one if ``block``), hand out more; True if any finished."""
        nonlocal front
        if block and in_flight:
            concurrent.futures.wait(list(in_flight.values()), return_when=concurrent.futures.FIRST_COMPLETED)
        finished = False
        for i, future in list(in_flight.items()):
            if future.done():
                results[i] = future.result()  # a worker's error is raised here
                _LAST_ANSWER.update(executor=executor, at=time.monotonic())
                del in_flight[i]
                tracker.update(chunks[i].stop - chunks[i].start)
                finished = True
        while len(in_flight) < IN_FLIGHT_PER_WORKER * workers and front <= back:
            in_flight[front] = executor.submit(_run_single_threaded, func, np.asarray(values[chunks[front]]))
            front += 1
        return finished

    try:
        warm = harvest() or warm
        while front <= back and not warm:  # until a worker has answered, this process computes too
            back -= 1
            local(back + 1)
            warm = harvest()
        if not warm:  # every chunk handed out before any worker answered: the workers may still start
            for i in sorted(in_flight, reverse=True):  # the last handed out is the least likely started
                if harvest():
                    break
                local(i)
        while in_flight or front <= back:  # the workers are up: they compute the rest
            harvest(block=True)
    except BaseException:
        for future in [*in_flight.values(), *duplicated]:
            future.cancel()
        if in_flight:
            executor.shutdown(wait=False, kill_workers=True)  # no worker computes on for nothing
        raise
    for future in duplicated:
        future.cancel()  # a worker that has not started one skips it
    return [results[i] for i in range(len(chunks))]
