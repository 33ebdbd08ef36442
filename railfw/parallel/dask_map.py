"""The Dask backend: a map's chunks as tasks of a Dask distributed cluster. The only module importing dask.

:func:`connect` reaches a running scheduler (``parallel.address``); :func:`local_cluster` starts
one on 127.0.0.1 with one single-threaded worker process per job, once per process (reused by
later runs with as many workers, closed at exit). Either gives a :class:`DaskRunner`, which
:func:`railfw.parallel.sweep.map_chunks` hands every chunk of a parallel map to.

Nothing is shared through files: each task carries the picklable ``func`` (a ``functools.partial``
of the study's plan) and its chunk of values, and its result comes back to this process, so the
workers need railfw (the same version, with the same numpy) installed, nothing else. A chunk is
computed under :func:`railfw.parallel.sweep.computing` (one BLAS thread, the same ufunc buffer)
and :func:`~railfw.parallel.sweep.serial_inside` (maps inside it stay serial), which is why the
results are bitwise those of joblib and of ``n_jobs=1``.

Failures: a worker lost mid-run (killed, out of memory) has its chunks run again elsewhere by the
scheduler (up to its ``distributed.scheduler.allowed-failures``, 3 by default); past that, a
scheduler that goes away, or a cluster left without any worker for :data:`NO_WORKER_SECONDS`,
the run stops with one line (:class:`~railfw.errors.RailfwError`). Connecting waits at most
:data:`CONNECT_SECONDS`, a scheduler without workers :data:`WORKER_WAIT_SECONDS`; a map polls its
tasks every :data:`POLL_SECONDS`, so nothing waits for ever. An error raised by ``func`` itself
(e.g. a :class:`~railfw.errors.ModelDomainError`) is raised here as it is, as with joblib.
"""

from __future__ import annotations

import atexit
import concurrent.futures
import functools
import logging
import os
import queue
import time
import uuid
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw.errors import ConfigError, RailfwError
from railfw.parallel import sweep

__all__ = ["DaskRunner", "MapRecord", "connect", "local_cluster", "close_local_cluster", "close", "run_chunk",
           "CONNECT_SECONDS", "WORKER_WAIT_SECONDS", "NO_WORKER_SECONDS", "POLL_SECONDS"]

log = logging.getLogger(__name__)

#: seconds to reach a scheduler (``parallel.address``) before giving up
CONNECT_SECONDS = 10.0
#: seconds a scheduler without workers is waited for before giving up
WORKER_WAIT_SECONDS = 30.0
#: seconds a running map goes on without any worker in the cluster before it stops
NO_WORKER_SECONDS = 60.0
#: seconds between the health checks of a running map
POLL_SECONDS = 1.0
#: seconds to start a local cluster before giving up
START_SECONDS = 60.0


def run_chunk(func: Callable[[NDArray], Any], chunk: NDArray) -> tuple[str, Any]:
    """One task: ``func(chunk)`` as :func:`railfw.parallel.sweep.map_chunks` computes it, with the
    address of the worker that ran it."""
    from distributed import get_worker

    with sweep.serial_inside(), sweep.computing():
        result = func(chunk)
    try:
        address = get_worker().address
    except ValueError:  # not on a worker (called directly)
        address = f"pid {os.getpid()}"
    return address, result


@dataclass
class MapRecord:
    """The last map of a runner: its chunk count and the addresses of the workers that computed them."""

    tasks: int = 0
    workers: set[str] = field(default_factory=set)


class DaskRunner:
    """A Dask client that runs a map's chunks (the :class:`railfw.parallel.backend.Runner` of the Dask backend)."""

    def __init__(self, client: Any, where: str, key: str, value: Any) -> None:
        self.client, self.where = client, where
        self.key, self.value = key, value  # the config key behind it, for error lines
        self.last_map = MapRecord()

    def running(self) -> bool:
        """True while the client is connected to its scheduler."""
        return self.client.status == "running"

    def workers(self) -> int:
        """Worker threads of the cluster now (at least 1)."""
        return max(1, sum(self._nthreads().values()))

    def _nthreads(self) -> dict[str, int]:
        try:
            return dict(self.client.nthreads())
        except (OSError, TimeoutError) as exc:
            raise self._lost(f"the scheduler does not answer ({type(exc).__name__})") from None

    def _lost(self, what: str) -> RailfwError:
        return RailfwError(f"{self.key}={self.value}: {what}; the run is stopped ({self.where})")

    def map(self, func: Callable[[NDArray], Any], values: NDArray, chunks: Sequence[slice],
            done: Callable[[int], None]) -> list[Any]:
        """``[func(values[c]) for c in chunks]`` as tasks of the cluster; ``done(n)`` as each chunk of n items
        returns."""
        from distributed import KilledWorker

        tag = uuid.uuid4().hex[:12]
        finished: queue.SimpleQueue[Any] = queue.SimpleQueue()  # futures as they finish (the client's thread puts them)
        futures = self.client.map(functools.partial(run_chunk, func), [np.asarray(values[c]) for c in chunks],
                                  key=[f"railfw-chunk-{tag}-{i}" for i in range(len(chunks))], pure=False)
        order = {future.key: i for i, future in enumerate(futures)}
        for future in futures:
            future.add_done_callback(finished.put)
        results: list[Any] = [None] * len(chunks)
        record = MapRecord(len(chunks))
        pending = set(order)
        alone_since: float | None = None  # when the cluster was first seen without a worker
        try:
            while pending:
                try:
                    future = finished.get(timeout=POLL_SECONDS)
                except queue.Empty:
                    if not self.running():
                        raise self._lost("the connection to the scheduler was lost") from None
                    if self._nthreads():
                        alone_since = None
                    elif alone_since is None:
                        alone_since = time.monotonic()
                    elif time.monotonic() - alone_since > NO_WORKER_SECONDS:
                        raise self._lost(f"no worker in the cluster for {NO_WORKER_SECONDS:g} s") from None
                    continue
                i = order[future.key]
                pending.discard(future.key)
                try:
                    address, results[i] = future.result()
                except KilledWorker:
                    raise self._lost(f"chunk {i + 1} of {len(chunks)} was lost with every worker that ran it "
                                     "(killed or out of memory, each time)") from None
                except concurrent.futures.CancelledError:
                    raise self._lost(f"chunk {i + 1} of {len(chunks)} was cancelled (the scheduler restarted "
                                     "or went away)") from None
                record.workers.add(address)
                done(chunks[i].stop - chunks[i].start)
        finally:
            if pending and self.running():
                # an error or interrupt: nothing computes on for nothing
                self.client.cancel([f for f in futures if f.key in pending])
            self.last_map = record
        return results


def _scheduler_hint(address: str) -> str:
    return f"start one with: dask scheduler --host HOST --port PORT, then dask worker {address} --nthreads 1"


#: address -> its runner (one client per scheduler and process)
_CLIENTS: dict[str, DaskRunner] = {}


def connect(address: str) -> DaskRunner:
    """The runner on the scheduler at ``address`` (``parallel.address``), connected once per process.

    Refused in one line (:class:`~railfw.errors.ConfigError` on ``parallel.address``): no scheduler
    answers within :data:`CONNECT_SECONDS`, or it has no worker within :data:`WORKER_WAIT_SECONDS`.
    """
    runner = _CLIENTS.get(address)
    if runner is not None and runner.running():
        return runner
    from distributed import Client

    try:
        client = Client(address, timeout=CONNECT_SECONDS, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise ConfigError("parallel.address", address, f"no Dask scheduler answered within {CONNECT_SECONDS:g} s "
                          f"({type(exc).__name__}); {_scheduler_hint(address)}") from None
    try:
        client.wait_for_workers(1, timeout=WORKER_WAIT_SECONDS)
    except (OSError, TimeoutError):
        client.close()
        raise ConfigError("parallel.address", address, f"the Dask scheduler has no worker (waited "
                          f"{WORKER_WAIT_SECONDS:g} s); start one with: dask worker {address} --nthreads 1") from None
    runner = DaskRunner(client, f"the Dask cluster at {address}", "parallel.address", address)
    _CLIENTS[address] = runner
    _close_at_exit()
    return runner


#: the local cluster of this process: "cluster", "runner", "workers"
_LOCAL: dict[str, Any] = {}


def local_cluster(jobs: int) -> DaskRunner:
    """The runner on this process's local cluster of ``jobs`` single-threaded worker processes on 127.0.0.1.

    Started on first use (a few seconds) and kept for later runs; another worker count replaces it.
    The workers get the environment of this process (Dask's own ``MALLOC_TRIM_THRESHOLD_`` is not
    set, so that :func:`railfw.parallel.allocator.tune` applies in them as in joblib's workers),
    and starting them leaves this process's environment as it was.
    """
    runner = _LOCAL.get("runner")
    if runner is not None and _LOCAL["workers"] == jobs and runner.running():
        return runner
    close_local_cluster()
    import dask
    from distributed import Client, LocalCluster

    for name in ["distributed", *[n for n in logging.root.manager.loggerDict if n.startswith("distributed.")]]:
        quiet = logging.getLogger(name)  # its INFO lines (state start, workers joining) are not the run's news
        if quiet.getEffectiveLevel() < logging.WARNING:
            quiet.setLevel(logging.WARNING)
    saved = dict(os.environ)  # a nanny writes its pre-spawn environment into this process's
    settings = {"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}
    try:
        with dask.config.set(settings), warnings.catch_warnings():
            # its HTTP server (health, no dashboard) takes another port when 8787 is in use: nothing to report
            warnings.filterwarnings("ignore", message="Port .* is already in use", category=UserWarning)
            cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   scheduler_port=0, dashboard_address=None, silence_logs=logging.ERROR,
                                   timeout=START_SECONDS)
    except (OSError, TimeoutError) as exc:
        raise RailfwError(f"parallel.backend=dask: the local Dask cluster of {jobs} workers did not start "
                          f"({type(exc).__name__}: {exc})") from None
    finally:
        for key in set(os.environ) - set(saved):
            del os.environ[key]
        os.environ.update({key: value for key, value in saved.items() if os.environ.get(key) != value})
    for nanny in cluster.workers.values():
        nanny.pre_spawn_env = {}  # a worker restarted after a crash must not change this environment either
    client = Client(cluster, timeout=CONNECT_SECONDS, set_as_default=False)
    runner = DaskRunner(client, f"a local Dask cluster of {jobs} workers at {cluster.scheduler_address}",
                        "parallel.backend", "dask")
    _LOCAL.update(cluster=cluster, runner=runner, workers=jobs)
    _close_at_exit()
    log.debug("started %s", runner.where)
    return runner


def close_local_cluster() -> None:
    """Close this process's local cluster, if any (its workers end)."""
    runner, cluster = _LOCAL.pop("runner", None), _LOCAL.pop("cluster", None)
    _LOCAL.pop("workers", None)
    if runner is not None:
        runner.client.close()
    if cluster is not None:
        cluster.close()


def close() -> None:
    """Close every client of this process and its local cluster (at exit, or by a test)."""
    for runner in _CLIENTS.values():
        runner.client.close()
    _CLIENTS.clear()
    close_local_cluster()


_AT_EXIT: list[bool] = []


def _close_at_exit() -> None:
    if not _AT_EXIT:
        atexit.register(close)
        _AT_EXIT.append(True)
