"""Command line: ``railfw [overrides]``, ``railfw -m ...`` (Hydra multirun), ``railfw-plugins``.

The only module that imports Hydra's application machinery. Overrides are screened first
(:mod:`railfw.config.overrides`); each run then resolves and validates its configuration before anything
is tracked, computes, writes ``result.nc`` and ``result.png`` into its run directory under
``runs/`` and logs them to MLflow (see :mod:`railfw.app.tracking`). Exit status: 0 done, 1 a bug
(traceback) or failed sweep jobs (named), 2 bad input (one line naming the key), 128 + signal
when interrupted (one line; open MLflow runs end KILLED).
"""

from __future__ import annotations

import logging
import os
import re
import shutil
import sys
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from railfw.api import CONFIG_DIR, resolved_config, run_study
from railfw.errors import ConfigError, RailfwError

__all__ = ["main", "list_plugins_main"]

log = logging.getLogger("railfw")

#: top-level config nodes every study reads
REQUIRED_NODES = ("rail", "track", "frequency", "study")


class ResolutionError(RailfwError):
    """A config value could not be resolved (missing value, bad or recursive interpolation)."""


def _progress(setting: Any) -> bool:
    if isinstance(setting, bool):
        return setting
    return sys.stderr.isatty()


def _resolve(cfg: Any) -> dict[str, Any]:
    """The plain resolved config; OmegaConf resolution errors become one-line :class:`ResolutionError`."""
    from omegaconf.errors import OmegaConfBaseException

    try:
        return resolved_config(cfg)
    except OmegaConfBaseException as exc:
        key = getattr(exc, "full_key", None) or "config"
        reason = str(getattr(exc, "msg", None) or exc).strip().splitlines()[0]
        reason = re.sub(r"^\w+ raised while resolving interpolation: ", "", reason)
        raise ResolutionError(f"{key}: {reason}") from None


def validate(plain: Mapping[str, Any]) -> Any:
    """Everything checkable before computing: required nodes, the study, its ``prepare`` step if it has one.

    Returns the study instance. A study with ``prepare`` keeps its plan for this configuration
    (its ``run`` prepares nothing again); the log records of ``prepare`` (e.g. warnings) are held
    back and emitted once it succeeded, dropped (but errors) if it refused the configuration.
    """
    from railfw.registry import load

    for node in REQUIRED_NODES:
        if not isinstance(plain.get(node), Mapping):
            raise ConfigError(node, plain.get(node), "missing: every study needs this config node (do not delete it)")
    from railfw.config import validation  # numpy and the track modules: imported after the helpers are forked

    validation.validate(plain)  # unknown keys, n_jobs, seed, progress, tracking.enabled
    study = load("studies", str(plain["study"].get("name")), config_key="study.name")()
    prepare = getattr(study, "prepare", None)
    if prepare is not None:
        with _held_log_records():
            plan = prepare(plain)
        study.prepare = lambda cfg: plan if cfg is plain or cfg == plain else prepare(cfg)
    return study


@contextmanager
def _held_log_records() -> Iterator[None]:
    """Hold back the records reaching the root logger's handlers in the block; emit them after it,
    all of them if it succeeds, those above WARNING only if it raises."""
    held: list[logging.LogRecord] = []

    class _Hold(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            held.append(record)

    root = logging.getLogger()
    handlers = root.handlers[:]
    root.handlers[:] = [_Hold()]
    ok = False
    try:
        yield
        ok = True
    finally:
        root.handlers[:] = handlers
        for record in held:
            if ok or record.levelno > logging.WARNING:
                for handler in handlers:
                    if record.levelno >= handler.level:
                        handler.handle(record)


def _discard_run_dir(output_dir: Path) -> None:
    """Remove a run directory holding only Hydra's files (and its date folder, if left empty)."""
    if not output_dir.is_dir() or any(p.name != ".hydra" and p.suffix != ".log" for p in output_dir.iterdir()):
        return
    shutil.rmtree(output_dir, ignore_errors=True)
    try:
        output_dir.parent.rmdir()
    except OSError:
        pass  # not empty: other runs of the day


#: the forked plotting process of a single run (None in sweeps and where fork is missing)
_PLOTTER: Any = None


def _start_plot(ds: Any, png: Path) -> Any:
    """Start plotting ``ds`` into ``png``: by the forked worker, if there is one, while the caller
    saves the result; returns a callable that waits for the plot (or draws it in-process) and
    takes ``abort=True`` to drop it (the save failed)."""
    global _PLOTTER
    worker, _PLOTTER = _PLOTTER, None
    if worker is not None:
        worker.submit(ds, png)

    def finish(abort: bool = False) -> Path:
        if abort:  # the save failed: no plot
            if worker is not None:
                worker.abort()
            return png
        if worker is not None:
            from railfw.app.plot_worker import PlotError

            try:
                return worker.wait()
            except (OSError, PlotError) as exc:  # the in-process plot below raises any real error
                log.debug("plot worker failed (%s); plotting in-process", exc)
        from railfw.results.plots import plot_result

        return plot_result(ds, png)

    return finish


def _compute(plain: dict[str, Any], output_dir: Path, study: Any) -> tuple[dict[str, float], list[Path]]:
    """Run the (validated) ``study``, save ``result.nc`` and ``result.png`` (plotted meanwhile by the
    plot worker), log the headline metrics; return the metrics and the files to keep with the run
    (the result, its plot, Hydra's config)."""
    from railfw.config import validation
    from railfw.results.netcdf import save_result

    ds = run_study(plain, progress=_progress(validation.progress_setting(plain)), study=study)
    plotted = _start_plot(ds, output_dir / "result.png")
    try:
        artifacts = [save_result(ds, output_dir / "result.nc")]
    except BaseException:
        plotted(abort=True)
        raise
    log.info("result: %s", artifacts[0])
    metrics = study.summary(ds)  # while the plot is drawn
    artifacts.append(plotted())
    config_file = output_dir / ".hydra" / "config.yaml"
    if config_file.exists():
        artifacts.append(config_file)
    shown = list(metrics)[:8]  # the study's order: headline figures first, then bands by frequency
    for key in shown:
        log.info("  %s = %.6g", key, metrics[key])
    if len(metrics) > len(shown):
        log.info("  ... and %d more metrics (MLflow, or the study's summary of result.nc)", len(metrics) - len(shown))
    return metrics, artifacts


#: the forked tracking process of a single run (None in sweeps, where the command line turns
#: tracking off, and where fork is missing)
_TRACKER: Any = None


def _close_tracker() -> None:
    global _TRACKER
    worker, _TRACKER = _TRACKER, None
    if worker is not None:
        worker.close()


def _tracked(plain: dict[str, Any], study: Any, run_name: str, output_dir: Path, tags: dict[str, str]) -> None:
    """Compute inside an MLflow run: opened by the tracking worker meanwhile, else in-process."""
    from railfw.app import tracking

    worker = _TRACKER
    if worker is None:
        with tracking.tracked_run(plain, run_name, plain["paths"]["runs_dir"], tags=tags) as recorder:
            recorder.log(*_compute(plain, output_dir, study))
        return
    runs_dir = Path(plain["paths"]["runs_dir"]).resolve()
    tracking.check_store(tracking.resolve_uri(plain.get("tracking") or {}, runs_dir), runs_dir)  # bad store: exit 2
    worker.open(plain, run_name, runs_dir, {**tracking.process_tags(), **tags})
    try:
        metrics, artifacts = _compute(plain, output_dir, study)
    except KeyboardInterrupt:
        raise  # _interrupted ends the run KILLED
    except BaseException as exc:
        try:
            worker.end(exc)  # FAILED with the error
        except Exception as err:  # the study's error is the one to report
            log.error("could not end the MLflow run FAILED: %s: %s", type(err).__name__, err)
        raise
    worker.end(None, metrics, artifacts)  # FINISHED only now, with the results


def _run_name(hydra_cfg: Any) -> str:
    """Hydra's override_dirname (sorted ``key=value`` joined by commas), built unresolved: an override
    holding a bad interpolation must still name its run."""
    from omegaconf import OmegaConf

    overrides = OmegaConf.to_container(hydra_cfg.overrides.task, resolve=False) or []
    return ",".join(sorted(str(o) for o in overrides)) or "default"


def _execute(cfg: Any) -> None:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    from railfw.app import jobstatus

    hydra_cfg = HydraConfig.get()
    output_dir = Path(hydra_cfg.runtime.output_dir)
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    run_name = _run_name(hydra_cfg)

    def fail(exc: Exception, validating: bool) -> None:
        if multirun:  # the sweep goes on; SweepCallback reports failed jobs at the end
            log.error("job %s failed: %s", run_name, exc)
            jobstatus.record(output_dir, run_name, "FAILED", str(exc))
            return
        if validating:
            _discard_run_dir(output_dir)
        print(f"railfw: error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None

    try:
        plain = _resolve(cfg)
        study = validate(plain)
    except RailfwError as exc:
        return fail(exc, validating=True)
    if multirun:
        _close_tracker()  # a sweep's jobs run in-process, as children of the sweep's run
    try:
        from railfw.config import validation

        if validation.tracking_enabled(plain):
            tags = {"railfw.output_dir": str(output_dir), "railfw.config.overrides": run_name}
            _tracked(plain, study, run_name, output_dir, tags)
        else:
            _close_tracker()  # the config turned tracking off: free the worker's core at once
            _compute(plain, output_dir, study)
    except RailfwError as exc:
        return fail(exc, validating=False)
    except Exception as exc:
        if not multirun:
            raise  # a bug: Hydra prints the traceback, exit status 1
        log.exception("job %s failed", run_name)
        jobstatus.record(output_dir, run_name, "FAILED", f"{type(exc).__name__}: {exc}")
        return None
    if multirun:
        jobstatus.record(output_dir, run_name, "FINISHED")
    return None


def _interrupted(exc: KeyboardInterrupt) -> None:
    from railfw.app.signals import exit_status, ignore_interrupts

    ignore_interrupts()
    worker = _TRACKER
    if worker is not None and worker.opened and not worker.ended:
        from railfw.app.tracking_worker import INTERRUPT_WAIT_S

        try:
            worker.end(exc, timeout=INTERRUPT_WAIT_S)  # KILLED, tag railfw.error=interrupted
        except Exception as err:
            print(f"railfw: could not mark the MLflow run KILLED: {type(err).__name__}: {err}", file=sys.stderr)
    tracking = sys.modules.get("railfw.app.tracking")
    if tracking is not None:
        try:
            tracking.end_interrupted()
        except Exception as err:  # the store itself may be what was interrupted
            print(f"railfw: could not mark the open MLflow runs KILLED: {type(err).__name__}: {err}", file=sys.stderr)
    print("railfw: interrupted", file=sys.stderr)
    raise SystemExit(exit_status(exc))


def _override_value(argv: list[str], key: str) -> str | None:
    """The last value the command line gives ``key`` (``key=``, ``+key=`` or ``++key=``), else None."""
    value = None
    for arg in argv:
        name, sep, text = arg.lstrip("+").partition("=")
        if sep and name == key:
            value = text.strip().strip("'\"")
    return value


def _tracking_off(argv: list[str]) -> bool:
    """The command line itself turns tracking off (then no tracking worker is started)."""
    return (_override_value(argv, "tracking.enabled") or "").lower() == "false"


def _sqlite_likely(argv: list[str]) -> bool:
    """The run will most likely use the embedded sqlite store (a hint: the worker imports it early)."""
    uri = _override_value(argv, "tracking.uri")
    if uri is None:
        uri = os.environ.get("MLFLOW_TRACKING_URI", "")
    return uri.lower() in ("", "null", "none") or uri.startswith("sqlite:")


def _refuse(exc: Exception) -> None:
    print(f"railfw: error: {exc}", file=sys.stderr)
    raise SystemExit(2) from None


@contextmanager
def _composed_once(argv: list[str], multirun: bool) -> Iterator[None]:
    """A single run composes its configuration once.

    Hydra composes the whole configuration a first time only to read ``hydra.mode`` (a run or a
    sweep), then again for the run: a tenth to a fifth of a second each. railfw takes the mode from
    the command line (``-m`` / ``--multirun``, or a ``hydra.mode=`` override, which keeps Hydra's
    own reading); a ``hydra.mode`` set inside a config file is not consulted (docs/performance.md).
    """
    try:
        from hydra._internal.hydra import Hydra
    except ImportError:  # pragma: no cover - another Hydra layout: its own two compositions
        Hydra = None
    if multirun or Hydra is None or not hasattr(Hydra, "get_mode") or _override_value(argv, "hydra.mode") is not None:
        yield
        return
    original = Hydra.get_mode
    Hydra.get_mode = lambda self, config_name, overrides: None  # Hydra then runs with hydra.mode=RUN
    try:
        yield
    finally:
        Hydra.get_mode = original


def _worker_pool_started() -> bool:
    """joblib's loky pool was started (its clean shutdown needs the interpreter's exit)."""
    pool = sys.modules.get("joblib.externals.loky.reusable_executor")
    return getattr(pool, "_executor", None) is not None


def console_main() -> None:
    """The ``railfw`` command: :func:`main`, then, for a single run that started no joblib pool,
    leave without the interpreter's teardown of the pandas, xarray, Hydra and h5py modules (about
    0.2 s): everything is written, logged and flushed first."""
    status: Any = 0
    try:
        main()
    except SystemExit as exc:
        status = exc.code
    except BrokenPipeError:  # stdout's reader left (railfw --help | head): no traceback, nothing more written
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        status = 1
    if {"-m", "--multirun"} & set(sys.argv[1:]) or _worker_pool_started():
        raise SystemExit(status)  # the interpreter's exit shuts the pool down cleanly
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


#: optional modules pandas imports when installed that a run never uses: pyarrow (about 0.05-0.1 s
#: of the main process's imports, before the study can start)
UNUSED_AT_IMPORT = ("pyarrow",)


def _import_results() -> None:
    """Import :mod:`railfw.results.netcdf` (xarray, pandas) as if :data:`UNUSED_AT_IMPORT` were not
    installed; afterwards they import normally (MLflow, a plugin), pandas just does not use them."""
    hidden = [name for name in UNUSED_AT_IMPORT if name not in sys.modules]
    for name in hidden:
        sys.modules[name] = None  # type: ignore[assignment] - an import of it raises ImportError
    try:
        import railfw.results.netcdf  # noqa: F401
    finally:
        for name in hidden:
            if sys.modules.get(name, False) is None:
                del sys.modules[name]


def main() -> None:
    """Entry point of ``railfw`` and ``python -m railfw``: a Hydra application over ``conf/``."""
    from railfw.app import reaper
    from railfw.app.signals import interrupts_raise
    from railfw.config.overrides import screen_overrides
    from railfw.app.precheck import check_composition, composition_error

    reaper.start()
    global _PLOTTER, _TRACKER
    multirun = bool({"-m", "--multirun"} & set(sys.argv[1:]))
    if not multirun:
        from railfw.app.plot_worker import PlotWorker

        _PLOTTER = PlotWorker.start()  # loads xarray and matplotlib on the other core meanwhile
        _import_results()  # xarray and pandas (MLflow needs pandas): before the next fork

        if not _tracking_off(sys.argv[1:]):  # forked second: it closes the plot worker's pipe ends it inherits
            from railfw.app.tracking_worker import TrackingWorker

            _TRACKER = TrackingWorker.start(_sqlite_likely(sys.argv[1:]))  # imports MLflow meanwhile
    with interrupts_raise():
        try:
            try:
                screen_overrides(sys.argv[1:])
                if multirun:  # a sweep opens its parent run before composing its jobs: check first
                    check_composition(sys.argv[1:])
            except RailfwError as exc:
                _refuse(exc)
            import hydra
            from hydra.errors import HydraException
            from omegaconf.errors import OmegaConfBaseException

            logging.getLogger("alembic").setLevel(logging.WARNING)
            os.environ.setdefault("MLFLOW_LOGGING_LEVEL", "WARNING")  # no store-creation notices; warnings show
            # a single run's composition errors propagate to here (one line below), not Hydra's report
            os.environ.setdefault("HYDRA_FULL_ERROR", "1")
            task = hydra.main(version_base="1.3", config_path=str(CONFIG_DIR), config_name="config")(_execute)
            try:
                with _composed_once(sys.argv[1:], multirun):
                    task()
            except (HydraException, OmegaConfBaseException) as exc:
                _refuse(composition_error(exc, sys.argv[1:]))
        except KeyboardInterrupt as exc:
            _interrupted(exc)
        finally:
            if _PLOTTER is not None:  # never asked to plot (an error, --cfg, ...)
                _PLOTTER.close()
            _close_tracker()  # never asked for a run: ends at once
    from railfw.app.jobstatus import SWEEP_FAILURES

    if SWEEP_FAILURES:
        print(f"railfw: error: {len(SWEEP_FAILURES)} sweep job(s) failed: {'; '.join(SWEEP_FAILURES)} "
              "(see the jobs' cli.log files)", file=sys.stderr)
        raise SystemExit(1)


def list_plugins_main(argv: list[str] | None = None) -> int:
    """``railfw-plugins``: every registered plugin per entry-point group, with its source."""
    from railfw.registry import GROUPS, available, bundled_plugins, describe

    listing = {group: describe(kind) for kind, group in GROUPS.items()}
    width = max([22, *(len(name) + 1 for rows in listing.values() for name, _, _ in rows)])
    for group, rows in listing.items():
        print(f"{group} ({len(rows)})")
        for name, source, text in rows:
            print(f"  {name:<{width}} {text}")
            print(f"  {'':<{width}} [{source}]")
    missing = [(group, name, folder) for group, name, folder in bundled_plugins() if name not in available(group)]
    if missing:
        print("not installed, from this checkout's plugins/ folder")
        for group, name, folder in missing:
            print(f"  {name:<{width}} {group}: pip install -e {folder}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    main()
