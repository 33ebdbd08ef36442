"""Which backend runs a study's maps: joblib on this machine's cores (the default) or a Dask cluster.

Studies map through :func:`railfw.parallel.policy.map_planned` and never know what runs it.
:func:`using` (entered by :func:`railfw.api.run_study` from ``parallel.backend``,
``parallel.address`` and ``n_jobs``) makes a backend the active one in the current context;
:func:`active` is what :mod:`~railfw.parallel.policy` (planning for the backend's worker count)
and :func:`railfw.parallel.sweep.map_chunks` (running the chunks) consult. None active: joblib
(:mod:`~railfw.parallel.sweep`: this process and ``n_jobs - 1`` loky workers). ``dask``: every
chunk of a parallel map is a task on a Dask distributed cluster (:mod:`~railfw.parallel.dask_map`,
the only module that imports dask): a local one of ``n_jobs`` worker processes on 127.0.0.1
(``parallel.address=null``, started once per process), or a running scheduler
(``parallel.address=tcp://host:port``, all its worker threads). A map of ``n_jobs=1``, or one inside
a worker, runs in its own process whatever the backend. Results are identical on every backend
(each item is computed alone, under :func:`railfw.parallel.sweep.computing`). docs/scaling.md.
"""

from __future__ import annotations

import contextlib
import contextvars
import importlib.util
from collections.abc import Callable, Iterator, Sequence
from typing import Any, Protocol

from numpy.typing import NDArray

from railfw.errors import ConfigError

__all__ = ["BACKENDS", "DASK_EXTRA", "Runner", "active", "using", "dask_installed"]

#: values of ``parallel.backend``
BACKENDS: tuple[str, ...] = ("joblib", "dask")
#: what installs the Dask backend
DASK_EXTRA = "pip install 'railfw[dask]'"


class Runner(Protocol):
    """A cluster that runs the chunks of a map (the Dask backend's :class:`~railfw.parallel.dask_map.DaskRunner`)."""

    #: where it runs, for log lines (e.g. "the Dask cluster at tcp://10.0.0.5:8786")
    where: str

    def workers(self) -> int:
        """Tasks it runs at once (its worker threads); the policy plans the chunks for as many."""
        ...

    def map(self, func: Callable[[NDArray], Any], values: NDArray, chunks: Sequence[slice],
            done: Callable[[int], None]) -> list[Any]:
        """``[func(values[c]) for c in chunks]``; ``done(n)`` after each chunk of ``n`` items."""
        ...


_ACTIVE: contextvars.ContextVar[Runner | None] = contextvars.ContextVar("railfw_parallel_runner", default=None)


def active() -> Runner | None:
    """The runner of the current context's maps (None: joblib on this machine)."""
    return _ACTIVE.get()


def dask_installed() -> bool:
    """True if dask and distributed can be imported (the ``dask`` extra); imports neither."""
    return all(importlib.util.find_spec(name) is not None for name in ("dask", "distributed"))


@contextlib.contextmanager
def using(backend: str = "joblib", address: str | None = None, n_jobs: int = 1) -> Iterator[Runner | None]:
    """Run the maps inside the block on ``backend``; yields its runner (None for joblib or a serial run).

    ``dask`` with ``address`` None: the local cluster of ``n_jobs`` workers (-1: one per core; the
    same cluster for every later block of this process with as many workers; none for one job);
    with an address: that scheduler's workers. Refused in one line (:class:`~railfw.errors.ConfigError`
    naming ``parallel.*``): an unknown backend, dask not installed, a scheduler that does not answer.
    """
    if backend not in BACKENDS:
        raise ConfigError("parallel.backend", backend, f"one of {', '.join(BACKENDS)}")
    runner: Runner | None = None
    if backend == "dask":
        if not dask_installed():
            raise ConfigError("parallel.backend", backend, f"needs the dask extra: {DASK_EXTRA}")
        from railfw.parallel import dask_map, sweep  # sweep imports this module

        if address:
            runner = dask_map.connect(address)
        elif (jobs := sweep.effective_jobs(n_jobs)) > 1:
            runner = dask_map.local_cluster(jobs)
    token = _ACTIVE.set(runner)
    try:
        yield runner
    finally:
        _ACTIVE.reset(token)
