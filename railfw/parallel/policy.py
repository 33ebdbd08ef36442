"""The one rule for where a study's map runs and how it is cut into chunks.

Every map of a study (over frequencies, or over random-track samples) is planned by
:func:`plan_map` from the solver's own estimates: its one-core run time
(:meth:`railfw.solvers.base.TrackSolver.estimated_seconds`) and its working memory per item
(:meth:`~railfw.solvers.base.TrackSolver.bytes_per_frequency`):

1. Serial for short runs: a map estimated below :data:`SERIAL_BELOW` s on one core stays in this
   process, below :data:`COLD_POOL_BELOW` s while no worker of the pool has answered in this
   process yet (:func:`railfw.parallel.sweep.pool_is_warm`). Starting workers costs CPU that a
   short run does not win back, and a cold worker's start-up slows this process too.
2. Chunks: as few as the memory allows (:data:`MEMORY_BUDGET` per chunk, :func:`frequency_chunks`),
   since each chunk pays the solver's per-chunk steps once; a serial run is one chunk, a parallel
   one at least :data:`CHUNKS_PER_PROCESS` per process (this process and the workers claim them
   from both ends and meet within one chunk), and a run estimated above
   :data:`PROGRESS_CHUNKS_AFTER` s per process :data:`PROGRESS_CHUNKS_PER_PROCESS` per process
   (progress, and balance on long runs).
3. A run estimated above :data:`LONG_RUN_WARNING` s per process logs a WARNING before it starts.

Under the Dask backend (:func:`railfw.parallel.backend.active`) "process" reads "worker of the
cluster": a parallel map (``n_jobs`` other than 1) is planned for the cluster's worker count, which
this machine's cores do not bound, and only the warm threshold :data:`SERIAL_BELOW` applies (the
cluster's workers are running already).

The plan never changes a result: every item is computed independently (tested bitwise for any
``n_jobs``, chunking and backend). The measurements behind the numbers are in docs/performance.md
and docs/scaling.md.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

from numpy.typing import NDArray

from railfw.parallel import backend, sweep

__all__ = [
    "MapPlan", "plan_map", "map_planned", "per_item_seconds", "frequency_chunks", "MEMORY_BUDGET", "SERIAL_BELOW",
    "COLD_POOL_BELOW", "CHUNKS_PER_PROCESS", "PROGRESS_CHUNKS_AFTER", "PROGRESS_CHUNKS_PER_PROCESS", "LONG_RUN_WARNING",
]

T = TypeVar("T")

log = logging.getLogger(__name__)

#: working memory (bytes) of one chunk, per process, as estimated by the solver
MEMORY_BUDGET = 256 * 2**20
#: estimated one-core run time (s) below which a map stays in this process (the pool has answered)
SERIAL_BELOW = 0.3
#: the same while no worker of the pool has answered in this process (a fresh command line)
COLD_POOL_BELOW = 2.0
#: chunks per process of a parallel map, at least
CHUNKS_PER_PROCESS = 2
#: estimated run time per process (s) above which a map is cut into more chunks (progress, balance)
PROGRESS_CHUNKS_AFTER = 10.0
#: chunks per process of such a long map
PROGRESS_CHUNKS_PER_PROCESS = 10
#: estimated run time per process (s) above which a WARNING is logged before the map starts
LONG_RUN_WARNING = 60.0


def frequency_chunks(num_frequencies: int, bytes_per_frequency: float, parts: int = 1) -> list[slice]:
    """Contiguous slices covering ``num_frequencies`` items: the fewest within :data:`MEMORY_BUDGET`, >= ``parts``.

    Chunk sizes differ by at most one item (balanced processes); never an empty chunk.
    """
    if num_frequencies <= 0:
        return []
    by_memory = max(1, int(MEMORY_BUDGET // max(float(bytes_per_frequency), 1.0)))
    count = min(num_frequencies, max(int(parts), 1, math.ceil(num_frequencies / by_memory)))
    bounds = [i * num_frequencies // count for i in range(count + 1)]
    return [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]


@dataclass(frozen=True)
class MapPlan:
    """Where a map runs: ``jobs`` processes (or cluster workers), its ``chunks`` of the items, the
    estimated wall time (s), and ``where`` (``"this machine"`` or the Dask cluster's description)."""

    jobs: int
    chunks: list[slice]
    seconds: float
    where: str = "this machine"


def plan_map(
    count: int,
    seconds: Callable[[list[slice]], float],
    bytes_per_item: float = 0.0,
    n_jobs: int = 1,
    description: str = "map",
    unit: str = "frequencies",
) -> MapPlan:
    """The plan (module docstring) for ``count`` items over ``n_jobs`` (-1: all cores).

    ``seconds(chunks)``: the one-core run time (s) of computing ``chunks``, from the solver's cost
    model (per-chunk steps included); ``bytes_per_item``: working memory per item (0: none worth
    bounding). ``description`` and ``unit`` name the map in the long-run WARNING.
    """
    runner = None if n_jobs == 1 or sweep.serial_here() else backend.active()
    if runner is None:
        jobs, where = sweep.effective_jobs(n_jobs), "this machine"
        short = SERIAL_BELOW if sweep.pool_is_warm(jobs) else COLD_POOL_BELOW
    else:
        jobs, where, short = runner.workers(), runner.where, SERIAL_BELOW
    if jobs > 1 and seconds([slice(0, count)]) < short:
        jobs = 1  # starting worker processes (or tasks) would cost more than it saves
    if jobs == 1:
        where = "this machine"  # (a cluster of one worker thread gains nothing over this process either)
    chunks = frequency_chunks(count, bytes_per_item, 1 if jobs == 1 else CHUNKS_PER_PROCESS * jobs)
    estimate = seconds(chunks) / jobs
    if estimate > PROGRESS_CHUNKS_AFTER:
        chunks = frequency_chunks(count, bytes_per_item, PROGRESS_CHUNKS_PER_PROCESS * jobs)
        estimate = seconds(chunks) / jobs
    if estimate > LONG_RUN_WARNING:
        log.warning("%s, %d %s in %d chunks on %d process(es) of %s: estimated run time %.0f s", description, count,
                    unit, len(chunks), jobs, where, estimate)
    return MapPlan(jobs, chunks, estimate, where)


def map_planned(
    func: Callable[[NDArray], T],
    values: NDArray,
    seconds: Callable[[list[slice]], float],
    bytes_per_item: float = 0.0,
    n_jobs: int = 1,
    progress: bool = False,
    description: str = "map",
    unit: str = "frequencies",
) -> list[T]:
    """``[func(values[c]) for c in chunks]`` by :func:`plan_map` and :func:`railfw.parallel.sweep.map_chunks`.

    ``func`` must be picklable (a module-level function or a ``functools.partial`` of one).
    """
    plan = plan_map(len(values), seconds, bytes_per_item, n_jobs, description, unit)
    return sweep.map_chunks(func, values, plan.chunks, plan.jobs, progress, description=description, unit=unit)


def per_item_seconds(item_seconds: float) -> Callable[[list[slice]], float]:
    """``seconds(chunks)`` for items of equal cost ``item_seconds`` (s) and no per-chunk steps (e.g. samples)."""
    return lambda chunks: item_seconds * sum(c.stop - c.start for c in chunks)
