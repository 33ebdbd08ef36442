"""The measures that make a single run of ``railfw`` start and end sooner, in one place.

Each one changes how the command gets its work done, never what it computes or reports; each
has a fallback where its precondition is missing (no ``os.fork``, another Hydra layout, a
sweep). The timings behind them are in docs/performance.md ("The command line's critical path").

- :class:`Helpers`: the plot and tracking workers, forked first thing, import matplotlib and
  MLflow on the other core while the main process composes, validates and computes.
- :func:`import_results`: xarray and pandas imported before the second fork, without pyarrow.
- :func:`composed_once`: Hydra composes a single run's configuration once, not twice.
- :func:`leave`: a single run leaves by ``os._exit`` once everything is written and flushed.
"""

from __future__ import annotations

import logging
import os
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any, NoReturn

__all__ = ["UNUSED_AT_IMPORT", "Helpers", "import_results", "composed_once", "leave", "is_multirun",
           "override_value", "tracking_off", "sqlite_likely"]

#: optional modules that pandas imports when installed and that a run never uses
UNUSED_AT_IMPORT = ("pyarrow",)


def is_multirun(argv: Sequence[str]) -> bool:
    """The command line asks for a sweep (``-m`` / ``--multirun``)."""
    return bool({"-m", "--multirun"} & set(argv))


def override_value(argv: Sequence[str], key: str) -> str | None:
    """The last value the command line gives ``key`` (``key=``, ``+key=`` or ``++key=``), else None."""
    value = None
    for arg in argv:
        name, sep, text = arg.lstrip("+").partition("=")
        if sep and name == key:
            value = text.strip().strip("'\"")
    return value


def tracking_off(argv: Sequence[str]) -> bool:
    """The command line itself turns tracking off (then no tracking worker is started)."""
    return (override_value(argv, "tracking.enabled") or "").lower() == "false"


def sqlite_likely(argv: Sequence[str]) -> bool:
    """The run will most likely use the embedded sqlite store (a hint: the worker imports it early)."""
    uri = override_value(argv, "tracking.uri")
    if uri is None:
        uri = os.environ.get("MLFLOW_TRACKING_URI", "")
    return uri.lower() in ("", "null", "none") or uri.startswith("sqlite:")


class Helpers:
    """The worker processes of a single run, forked at start-up (none in a sweep or without ``os.fork``).

    Why: the plot worker's imports (xarray, matplotlib) and the tracking worker's (MLflow, its
    store) would otherwise add up with the main process's own chain. Each is used once and then
    closed; a run that never needs one (an error, ``--cfg``, tracking turned off by the config)
    closes it unused.
    """

    def __init__(self, plotter: Any = None, tracker: Any = None) -> None:
        #: :class:`~railfw.app.plot_worker.PlotWorker` until the run hands it its result
        self.plotter = plotter
        #: :class:`~railfw.app.tracking_worker.TrackingWorker` until the run ends or needs none
        self.tracker = tracker

    @classmethod
    def start(cls, argv: Sequence[str]) -> Helpers:
        """Fork the plot worker, import the results layer (:func:`import_results`), then fork the
        tracking worker unless ``argv`` turns tracking off. In this order: the tracking worker,
        forked second, closes the plot worker's pipe ends it inherits and inherits xarray and
        pandas, which MLflow needs, already imported."""
        from railfw.app.plot_worker import PlotWorker

        helpers = cls(plotter=PlotWorker.start())
        import_results()
        if not tracking_off(argv):
            from railfw.app.tracking_worker import TrackingWorker

            helpers.tracker = TrackingWorker.start(sqlite_likely(argv))
        return helpers

    def take_plotter(self) -> Any:
        """The plot worker, handed over once (None afterwards, in a sweep, or without fork)."""
        plotter, self.plotter = self.plotter, None
        return plotter

    def close_tracker(self) -> None:
        """End the tracking worker (at once if it was never asked for a run): frees its core."""
        tracker, self.tracker = self.tracker, None
        if tracker is not None:
            tracker.close()

    def close(self) -> None:
        """End whatever was never used (an error, ``--cfg``, ...)."""
        plotter = self.take_plotter()
        if plotter is not None:
            plotter.close()
        self.close_tracker()


def import_results() -> None:
    """Import :mod:`railfw.results.netcdf` (xarray, pandas) as if :data:`UNUSED_AT_IMPORT` were not installed.

    Why: pandas imports pyarrow when it is installed, on the main process's critical path, and no
    run uses it. Afterwards the names are unmarked, so MLflow or a plugin can still import them;
    pandas in this process just behaves as without pyarrow (numpy-backed strings).
    """
    hidden = [name for name in UNUSED_AT_IMPORT if name not in sys.modules]
    for name in hidden:
        sys.modules[name] = None  # type: ignore[assignment] - an import of it raises ImportError
    try:
        import railfw.results.netcdf  # noqa: F401
    finally:
        for name in hidden:
            if sys.modules.get(name, False) is None:
                del sys.modules[name]


@contextmanager
def composed_once(argv: Sequence[str]) -> Iterator[None]:
    """A single run composes its configuration once.

    Why: Hydra composes the whole configuration a first time only to read ``hydra.mode`` (a run
    or a sweep), then again for the run. Inside the block Hydra's ``get_mode`` (internal API of
    Hydra 1.3) answers "not set", so Hydra runs with ``hydra.mode=RUN``: railfw takes the mode
    from the command line instead (``-m`` / ``--multirun``; a ``hydra.mode=`` override keeps
    Hydra's own reading). A ``hydra.mode`` set inside a config file is not consulted.
    """
    try:
        from hydra._internal.hydra import Hydra
    except ImportError:  # pragma: no cover - another Hydra layout: its own two compositions
        Hydra = None
    hydra_reads_mode = is_multirun(argv) or override_value(argv, "hydra.mode") is not None
    if hydra_reads_mode or Hydra is None or not hasattr(Hydra, "get_mode"):
        yield
        return
    original = Hydra.get_mode
    Hydra.get_mode = lambda self, config_name, overrides: None
    try:
        yield
    finally:
        Hydra.get_mode = original


def _worker_pool_started() -> bool:
    """joblib's loky pool was started (its clean shutdown needs the interpreter's exit)."""
    pool = sys.modules.get("joblib.externals.loky.reusable_executor")
    return getattr(pool, "_executor", None) is not None


def leave(status: Any, argv: Sequence[str]) -> NoReturn:
    """End the process with exit ``status`` (an int, None for 0, or a message: printed, status 1).

    Why: the interpreter's teardown of the pandas, xarray, Hydra and h5py modules takes time after
    everything is done. A single run that started no joblib pool therefore flushes the logs and
    streams and leaves by ``os._exit``; a sweep, or a run whose loky pool needs a clean shutdown,
    exits normally.
    """
    if is_multirun(argv) or _worker_pool_started():
        raise SystemExit(status)
    logging.shutdown()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    if status is None:
        status = 0
    elif not isinstance(status, int):
        print(status, file=sys.stderr)
        sys.stderr.flush()
        status = 1
    os._exit(status)
