"""Frequency-chunked evaluation over joblib worker processes.

The only module that imports joblib. Chunks are fixed by the frequency count and a memory
budget, never by ``n_jobs``, and every frequency is computed independently, so results are
identical for any ``n_jobs``. BLAS is held to one thread per process (threadpoolctl): stacked
small solves are faster that way, and parallelism comes from the processes (ECOSYSTEM.md).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

__all__ = ["frequency_chunks", "map_chunks", "effective_jobs"]

T = TypeVar("T")

#: target size (bytes) of the largest per-chunk array
MEMORY_BUDGET = 64 * 2**20
#: at most this many chunks' worth of frequencies per chunk when memory allows (progress granularity)
MIN_CHUNKS = 8


def frequency_chunks(num_frequencies: int, bytes_per_frequency: float) -> list[slice]:
    """Contiguous slices covering ``num_frequencies``, each within :data:`MEMORY_BUDGET`."""
    by_memory = max(1, int(MEMORY_BUDGET // max(bytes_per_frequency, 1.0)))
    by_count = max(1, math.ceil(num_frequencies / MIN_CHUNKS))
    size = min(by_memory, by_count)
    return [slice(i, min(i + size, num_frequencies)) for i in range(0, num_frequencies, size)]


def effective_jobs(n_jobs: int) -> int:
    """Worker count: ``n_jobs`` (-1 = all cores), 1 inside a worker process (no oversubscription).

    ``RAILFW_INNER_SERIAL=1`` forces serial evaluation (for other process pools).
    """
    if os.environ.get("RAILFW_INNER_SERIAL") == "1" or _inside_worker():
        return 1
    cores = os.cpu_count() or 1
    return cores if n_jobs == -1 else max(1, min(int(n_jobs), cores))


def _inside_worker() -> bool:
    """True inside a joblib/loky worker process (e.g. a job of Hydra's joblib launcher)."""
    try:
        from joblib.externals.loky.process_executor import _CURRENT_DEPTH
    except ImportError:  # private name moved: fall back to "not the main process"
        import multiprocessing

        return multiprocessing.parent_process() is not None
    return _CURRENT_DEPTH > 0


def _run_single_threaded(func: Callable[[NDArray], T], chunk: NDArray) -> T:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return func(chunk)


def map_chunks(
    func: Callable[[NDArray], T],
    values: NDArray,
    chunks: Sequence[slice],
    n_jobs: int = 1,
    progress: bool = False,
    description: str = "frequencies",
) -> list[T]:
    """``[func(values[c]) for c in chunks]``, over ``n_jobs`` processes, with an optional progress bar.

    ``func`` must be picklable (a module-level function or a ``functools.partial`` of one).
    """
    jobs = effective_jobs(n_jobs)
    bar: Any = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(values), desc=description, unit="Hz-pt", leave=False)
    results: list[T] = []
    try:
        if jobs == 1 or len(chunks) == 1:
            for c in chunks:
                results.append(_run_single_threaded(func, values[c]))
                if bar is not None:
                    bar.update(c.stop - c.start)
        else:
            from joblib import Parallel, delayed

            parallel = Parallel(n_jobs=jobs, return_as="generator")
            outputs = parallel(delayed(_run_single_threaded)(func, np.asarray(values[c])) for c in chunks)
            for c, out in zip(chunks, outputs, strict=True):
                results.append(out)
                if bar is not None:
                    bar.update(c.stop - c.start)
    finally:
        if bar is not None:
            bar.close()
    return results
